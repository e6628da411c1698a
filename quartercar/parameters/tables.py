"""Measured component characteristics as tables: a damper's force-velocity
curve and a spring's force-deflection curve (bump and rebound stops included).

Sign conventions (those of the non-linear model, ``s = z2 - z1`` the
suspension compression):

* damper: ``velocity_m_s`` is ``s' = z2' - z1'``, positive in compression
  (the wheel moving towards the body); ``force_N`` is positive when it
  resists compression, so the force has the sign of the velocity;
* spring: ``deflection_m`` is ``s``, positive in compression (towards the
  bump stop), measured from the static equilibrium; ``force_N`` is the force
  about the static load, positive when it pushes body and wheel apart.

Both curves must be strictly increasing, span both directions and pass
through ``(0, 0)``. :class:`MeasuredTable` holds the values themselves (the
file name only for messages), so a parameter set with a table is
self-contained and hashable. The smooth interpolation is
:mod:`quartercar.models.tables`; ``docs/components.md`` describes both.
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from quartercar.errors import InputFileError, ParameterError

__all__ = ["MAX_TABLE_POINTS", "TABLE_COLUMNS", "TABLE_POSITIVE", "MeasuredTable", "read_table"]

#: Column names of each kind of table, in order.
TABLE_COLUMNS: dict[str, tuple[str, str]] = {
    "damper": ("velocity_m_s", "force_N"),
    "spring": ("deflection_m", "force_N"),
}


#: Most points a table may hold (each point adds to the compiled step).
MAX_TABLE_POINTS = 256


def _expected(kind: str) -> str:
    return ", ".join(TABLE_COLUMNS[kind])


def _validate(
    kind: str, x: Sequence[float], f: Sequence[float], where: Callable[[int], str]
) -> None:
    """Raise ParameterError unless ``(x, f)`` is a usable table; ``where(i)`` names row ``i``."""
    xname, _ = TABLE_COLUMNS[kind]
    n = len(x)
    label = where(-1)
    if n < 3:
        raise ParameterError(
            f"{label}: a {kind} table needs at least 3 rows '{_expected(kind)}' "
            f"(one with {xname} < 0, the row 0, 0 and one with {xname} > 0), got {n}"
        )
    if n > MAX_TABLE_POINTS:
        raise ParameterError(
            f"{label}: a {kind} table may hold at most {MAX_TABLE_POINTS} rows, got {n}; "
            "resample it more coarsely"
        )
    for i in range(n):
        if not (math.isfinite(x[i]) and math.isfinite(f[i])):
            raise ParameterError(f"{where(i)}: expected two finite numbers, got {x[i]!r}, {f[i]!r}")
        if i and not x[i] > x[i - 1]:
            raise ParameterError(
                f"{where(i)}: {xname} must increase strictly, got {x[i]!r} after {x[i - 1]!r}"
            )
        if i and not f[i] > f[i - 1]:
            raise ParameterError(
                f"{where(i)}: the {kind} force must increase strictly with {xname} "
                f"(a monotone characteristic), got {f[i]!r} N after {f[i - 1]!r} N"
            )
    if not (x[0] < 0 < x[-1]):
        raise ParameterError(
            f"{label}: a {kind} table must span both directions, {xname} from below 0 "
            f"to above 0 (compression positive), got {x[0]!r} to {x[-1]!r}"
        )
    if 0.0 not in x:
        raise ParameterError(
            f"{label}: a {kind} table must hold the row 0, 0 (zero force at "
            f"{'zero velocity' if kind == 'damper' else 'the static equilibrium'})"
        )
    i0 = list(x).index(0.0)
    if f[i0] != 0.0:
        raise ParameterError(
            f"{where(i0)}: the force at {xname} = 0 must be 0 (force has the sign of "
            f"{xname}), got {f[i0]!r} N"
        )


@dataclass(frozen=True)
class MeasuredTable:
    """A measured characteristic ``force(x)`` (damper or spring).

    Parameters
    ----------
    kind : {"damper", "spring"}
        Damper: ``x`` is the compression velocity ``z2' - z1'`` [m/s]. Spring:
        ``x`` is the compression ``z2 - z1`` from the static equilibrium [m].
    x : tuple of float
        Strictly increasing abscissae [m/s or m], from below 0 to above 0,
        one of them 0.
    force : tuple of float
        Strictly increasing forces [N], 0 at ``x = 0`` (so a force has the
        sign of its ``x``).
    source : str
        Where the table came from (messages only; not compared).

    Raises
    ------
    ParameterError
        If the table is too short or too long, holds non-finite values, or is
        not strictly increasing, or does not pass through ``(0, 0)``.
    """

    kind: str
    x: tuple[float, ...]
    force: tuple[float, ...]
    source: str = field(default="<table>", compare=False)

    def __post_init__(self) -> None:
        if self.kind not in TABLE_COLUMNS:
            raise ParameterError(
                f"table kind must be one of {', '.join(TABLE_COLUMNS)}, got {self.kind!r}"
            )
        try:
            x = tuple(float(v) for v in self.x)
            f = tuple(float(v) for v in self.force)
        except (TypeError, ValueError):
            raise ParameterError(f"{self.source}: a {self.kind} table holds numbers only") from None
        if len(x) != len(f):
            raise ParameterError(
                f"{self.source}: {len(x)} values of {TABLE_COLUMNS[self.kind][0]} but "
                f"{len(f)} forces"
            )
        src = self.source
        _validate(self.kind, x, f, lambda i: src if i < 0 else f"{src}: row {i + 1}")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "force", f)

    def __len__(self) -> int:
        return len(self.x)


#: Which direction a table file lists positive: ``"compression"`` (the
#: model's convention) or ``"rebound"`` (the usual damper dyno layout: rebound,
#: i.e. extension, velocities and forces positive). A ``"rebound"`` table is
#: turned into the model's by negating both columns.
TABLE_POSITIVE: tuple[str, ...] = ("compression", "rebound")

#: Column names (lower case, unit removed) of each kind's abscissa, and of the force.
_X_NAMES: dict[str, tuple[str, ...]] = {
    "damper": ("velocity", "v", "speed", "vel"),
    "spring": ("deflection", "compression", "travel", "displacement", "x", "s"),
}
_F_NAMES = ("force", "f", "load")

#: Units a header may name, and their factor to SI, per column.
_X_UNITS: dict[str, dict[str, float]] = {
    "damper": {"m/s": 1.0, "m_s": 1.0, "mm/s": 1e-3, "mm_s": 1e-3},
    "spring": {"m": 1.0, "mm": 1e-3},
}
_F_UNITS = {"n": 1.0, "kn": 1e3}


def _header_cell(cell: str, units: dict[str, float]) -> tuple[str, float | None, str | None]:
    """``(name, factor, unit)`` of a header cell: ``force_kN``, ``velocity [mm/s]``, ``v (m/s)``."""
    c = cell.strip().strip("\"'").strip().lower()
    m = re.fullmatch(r"(.*?)\s*[\[(]\s*([a-z/_]+)\s*[\])]", c)
    if m:
        name, unit = m.group(1).strip(), m.group(2)
        return name, units.get(unit), unit
    for unit in sorted(units, key=len, reverse=True):
        for sep in ("_", " "):
            if c.endswith(sep + unit) and len(c) > len(unit) + 1:
                return c[: -len(unit) - 1].strip(), units[unit], unit
    return c, None, None


def _header(row: list[str], kind: str, where: str) -> tuple[bool, float, float] | None:
    """``(swapped, x factor, force factor)`` of a header row naming the columns, else None.

    Raises
    ------
    InputFileError
        If it names a unit this kind of table does not take.
    """
    cells = [_header_cell(c, {**_X_UNITS[kind], **_F_UNITS}) for c in row]
    names = [n for n, _, _ in cells]
    if names[0] in _X_NAMES[kind] and names[1] in _F_NAMES:
        swapped = False
    elif names[1] in _X_NAMES[kind] and names[0] in _F_NAMES:
        swapped = True
    else:
        return None
    (_, xf, xu), (_, ff, fu) = cells[::-1] if swapped else cells
    for unit, factor, allowed in ((xu, xf, _X_UNITS[kind]), (fu, ff, _F_UNITS)):
        if unit is not None and (factor is None or unit not in allowed):
            raise InputFileError(
                f"{where}: the header names the unit {unit!r}; expected one of "
                f"{', '.join(allowed)} for the {kind} table's "
                f"{'force' if allowed is _F_UNITS else TABLE_COLUMNS[kind][0]}"
            )
    return swapped, 1.0 if xf is None else xf, 1.0 if ff is None else ff


def read_table(path: str | Path, kind: str, positive: str = "compression") -> MeasuredTable:
    """Read a damper or spring table from a CSV file.

    The file holds two columns, ``velocity_m_s, force_N`` (damper) or
    ``deflection_m, force_N`` (spring), comma- or semicolon-separated;
    blank lines and lines starting with ``#`` are skipped. A header line may
    name the columns (``velocity``/``v``/``speed``, ``deflection``/``travel``
    /``x``, ``force``/``F``/``load``; either order) and their units
    (``velocity_mm_s``, ``velocity [mm/s]``, ``force_kN``, ``force (kN)``;
    m/s or mm/s, m or mm, N or kN), which are converted to SI.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    kind : {"damper", "spring"}
        Which table it holds.
    positive : {"compression", "rebound"}
        Which direction the file lists positive (:data:`TABLE_POSITIVE`):
        ``"rebound"`` is the usual dyno layout, negated into the model's
        compression-positive convention.

    Raises
    ------
    InputFileError
        If the file is missing or unreadable, a row is not two numbers, or
        the header names other columns or units. The message names the file
        and line.
    ParameterError
        If the values do not form a valid table (see :class:`MeasuredTable`),
        naming the file and line.
    """
    if kind not in TABLE_COLUMNS:
        raise ParameterError(f"table kind must be one of {', '.join(TABLE_COLUMNS)}, got {kind!r}")
    if positive not in TABLE_POSITIVE:
        raise ParameterError(
            f"the table's positive direction must be one of {', '.join(TABLE_POSITIVE)}, "
            f"got {positive!r}",
            path="nonlinear.damper_table_positive",
        )
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{p}: cannot read the {kind} table ({exc})") from None
    lines_text = text.splitlines()
    first = next((ln for ln in lines_text if ln.strip() and not ln.lstrip().startswith("#")), "")
    delimiter = ";" if ";" in first else ","
    xs: list[float] = []
    fs: list[float] = []
    lines: list[int] = []
    layout = (False, 1.0, 1.0)
    for lineno, row in enumerate(csv.reader(lines_text, delimiter=delimiter), start=1):
        if not row or all(not c.strip() for c in row) or row[0].lstrip().startswith("#"):
            continue
        if len(row) != 2:
            raise InputFileError(
                f"{p}:{lineno}: expected 2 columns '{_expected(kind)}', got {len(row)}"
            )
        try:
            x, f = float(row[0]), float(row[1])
        except ValueError:
            header = None if xs else _header(row, kind, f"{p}:{lineno}")
            if header is not None:
                layout = header
                continue
            what = "the header" if not xs else "two numbers"
            raise InputFileError(
                f"{p}:{lineno}: expected {what} '{_expected(kind)}' (or with units, e.g. "
                f"'{_UNIT_EXAMPLE[kind]}'), got {', '.join(row)!r}"
            ) from None
        xs.append(x)
        fs.append(f)
        lines.append(lineno)
    swapped, xscale, fscale = layout
    if swapped:
        xs, fs = fs, xs
    sign = -1.0 if positive == "rebound" else 1.0
    xs = [sign * xscale * v + 0.0 for v in xs]  # + 0.0: no -0.0
    fs = [sign * fscale * v + 0.0 for v in fs]
    if positive == "rebound":  # listed in the file's order: ascending again
        xs, fs, lines = xs[::-1], fs[::-1], lines[::-1]
    _validate(kind, xs, fs, lambda i: str(p) if i < 0 else f"{p}:{lines[i]}")
    return MeasuredTable(kind, tuple(xs), tuple(fs), str(p))


_UNIT_EXAMPLE = {"damper": "velocity_mm_s, force_kN", "spring": "deflection_mm, force_kN"}
