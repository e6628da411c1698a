"""Parameter files (TOML, docs/cli.md).

A file may hold the tables ``[vehicle]``, ``[nonlinear]``, ``[road]`` and
``[study]``. A table that is absent keeps the paper case. Within
``[vehicle]``, ``m1``, ``m2``, ``k1``, ``k2`` and ``c2`` are required; within
``[road]``, exactly one of ``class`` and ``sd0``. Every other key is optional
and defaults to the paper case. ``road.class`` also sets the study's roads
(``study.roads = [class]``) unless ``[study] roads`` names them; a
``road.class`` that is not among ``study.roads`` is an error naming both.
``[nonlinear] damper_table`` and
``spring_table`` name CSV files of measured characteristics (relative to the
TOML file's folder), read by :func:`quartercar.parameters.tables.read_table`.
Unknown keys, wrong types and non-physical values are errors that name the
file, the key, its line, and what is expected.
"""

from __future__ import annotations

import difflib
import hashlib
import math
import re
import tomllib
from dataclasses import replace
from pathlib import Path
from typing import Any

from quartercar.errors import InputFileError, ParameterError
from quartercar.parameters.assumed import paper_case
from quartercar.parameters.core import NonlinearParams, Params, Road, Study, Vehicle, field_names
from quartercar.parameters.tables import read_table

_REQUIRED_VEHICLE = ("m1", "m2", "k1", "k2", "c2")


_ROAD_KEYS = (
    "class",
    "sd0",
    "waviness",
    "wavelength_min",
    "wavelength_max",
    "band_hz",
    "length",
    "seed",
)


_TABLES: dict[str, list[str]] = {
    "vehicle": field_names(Vehicle),
    "nonlinear": field_names(NonlinearParams),
    "road": list(_ROAD_KEYS),
    "study": field_names(Study),
}


_FLOAT_KEYS = {"inf", "nan"}


def load_params(path: str | Path) -> Params:
    """Read a TOML parameter file.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    Params
        The paper case with the file's values in place.

    Raises
    ------
    InputFileError
        If the file is missing, unreadable or not valid TOML.
    ParameterError
        If a key is unknown, missing, of the wrong type or non-physical.
    """
    p = Path(path)
    data, text = read_toml(p, "parameter file")
    params = params_from_dict(data, source=str(p), text=text, base_dir=p.parent)
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
    return replace(params, source=str(p), source_sha256=digest)


def read_toml(path: Path, what: str) -> tuple[dict[str, Any], str]:
    """``(data, text)`` of a TOML file; errors name the file and ``what`` it is.

    Parameters
    ----------
    path : Path
        The file.
    what : str
        What the file is, for the messages (``"parameter file"``, ...).

    Raises
    ------
    InputFileError
        If the file is missing, unreadable or not valid TOML.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputFileError(f"{path}: {what} not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{path}: cannot read {what} ({exc})") from None
    try:
        return tomllib.loads(text), text
    except tomllib.TOMLDecodeError as exc:
        raise InputFileError(f"{path}: invalid TOML: {exc}") from None


def _line_of(text: str | None, table: str, key: str) -> str:
    """' (line N)' for ``key`` inside ``[table]`` of ``text``, or ''."""
    if not text:
        return ""
    current = None
    for n, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        m = re.match(r"^\[\s*([A-Za-z0-9_.-]+)\s*\]", stripped)
        if m:
            current = m.group(1)
            continue
        if current == table and re.match(rf"^{re.escape(key)}\s*=", stripped):
            return f" (line {n})"
    return ""


def params_from_dict(
    data: dict[str, Any],
    source: str = "<dict>",
    text: str | None = None,
    base_dir: str | Path | None = None,
) -> Params:
    """Build :class:`Params` from a dictionary shaped like the TOML file.

    Parameters
    ----------
    data : dict
        Tables ``vehicle``, ``nonlinear``, ``road``, ``study``.
    source : str
        Name shown in error messages.
    text : str, optional
        The file's text, to give line numbers in error messages.
    base_dir : str or Path, optional
        Folder that relative table paths (``nonlinear.damper_table``,
        ``nonlinear.spring_table``) start from (default: the working folder).
    """
    if not isinstance(data, dict):
        raise ParameterError(f"{source}: expected tables [vehicle], [nonlinear], [road], [study]")
    for table, value in data.items():
        if table not in _TABLES:
            raise ParameterError(
                f"{source}: unknown table [{table}]{_suggest(table, list(_TABLES))}; "
                f"expected one of {', '.join('[' + t + ']' for t in _TABLES)}"
            )
        if not isinstance(value, dict):
            raise ParameterError(f"{source}: {table} must be a table [{table}]")
        for key in value:
            if key not in _TABLES[table]:
                raise ParameterError(
                    f"{source}: unknown key {table}.{key}{_line_of(text, table, key)}"
                    f"{_suggest(key, _TABLES[table])}; expected one of "
                    f"{', '.join(_TABLES[table])}"
                )

    base = paper_case()

    def build(table: str, make):
        try:
            return make()
        except ParameterError as exc:
            msg = str(exc)
            if msg.startswith(f"{source}: "):  # already names the file and the line
                raise
            key = msg.split(" ", 1)[0].split(".", 1)[-1].split("[", 1)[0]
            raise ParameterError(f"{source}: {msg}{_line_of(text, table, key)}") from None
        except TypeError as exc:
            raise ParameterError(f"{source}: [{table}]: {exc}") from None

    vehicle = base.vehicle
    if "vehicle" in data:
        tab = data["vehicle"]
        missing = [k for k in _REQUIRED_VEHICLE if k not in tab]
        if missing:
            raise ParameterError(
                f"{source}: missing required key vehicle.{missing[0]} "
                f"(the [vehicle] table needs {', '.join(_REQUIRED_VEHICLE)})"
            )
        vehicle = build("vehicle", lambda: Vehicle(**_numbers(tab, "vehicle", source, text)))

    nonlinear = base.nonlinear
    if "nonlinear" in data:
        tab = dict(data["nonlinear"])
        tables = _tables(tab, source, text, base_dir)
        nonlinear = build(
            "nonlinear",
            lambda: replace(base.nonlinear, **_numbers(tab, "nonlinear", source, text), **tables),
        )

    road = base.road
    if "road" in data:
        tab = dict(data["road"])
        has_class, has_sd0 = "class" in tab, "sd0" in tab
        if has_class == has_sd0:
            raise ParameterError(
                f"{source}: [road] needs exactly one of road.class (an ISO class A-H) "
                "and road.sd0 (S_d(Omega0) in m^3/rad)"
            )
        kwargs = _numbers({k: v for k, v in tab.items() if k != "class"}, "road", source, text)
        if "seed" in kwargs:
            kwargs["seed"] = _integer(tab["seed"], "road", "seed", source, text)
        if has_class:
            cls = tab["class"]
            if not isinstance(cls, str):
                raise ParameterError(
                    f"{source}: road.class{_line_of(text, 'road', 'class')} must be a string "
                    f"'A'..'H', got {cls!r}"
                )
            road = build("road", lambda: Road.iso(cls, **kwargs))
        else:
            road = build("road", lambda: Road(**kwargs))

    study = base.study
    tab = dict(data.get("study", {}))
    if "class" in data.get("road", {}) and "roads" not in tab:
        tab["roads"] = [road.name]  # [road] sets the study's road
    if tab:
        study = build("study", lambda: replace(base.study, **tab))
    if "class" in data.get("road", {}) and road.name not in study.roads:
        raise ParameterError(
            f"{source}: road.class{_line_of(text, 'road', 'class')} = {road.name!r} disagrees "
            f"with study.roads{_line_of(text, 'study', 'roads')} = {list(study.roads)}; "
            "drop one of them or make them agree"
        )

    try:
        return Params(vehicle=vehicle, nonlinear=nonlinear, road=road, study=study)
    except ParameterError as exc:
        raise ParameterError(f"{source}: {exc}") from None


def _tables(
    tab: dict[str, Any], source: str, text: str | None, base_dir: str | Path | None
) -> dict[str, Any]:
    """Pop ``damper_table`` and ``spring_table`` from ``tab`` and read their CSV files."""
    out: dict[str, Any] = {}
    for key, kind in (("damper_table", "damper"), ("spring_table", "spring")):
        if key not in tab:
            continue
        value = tab.pop(key)
        if not isinstance(value, str) or not value.strip():
            raise ParameterError(
                f"{source}: nonlinear.{key}{_line_of(text, 'nonlinear', key)} must be the "
                f"path of a CSV file '{'velocity_m_s' if kind == 'damper' else 'deflection_m'}, "
                f"force_N', got {value!r}"
            )
        path = Path(value).expanduser()
        if not path.is_absolute() and base_dir is not None:
            path = Path(base_dir) / path
        out[key] = read_table(path, kind)
    return out


def _numbers(tab: dict[str, Any], table: str, source: str, text: str | None) -> dict:
    """Check that scalar values are numbers (not strings or booleans)."""
    out: dict[str, Any] = {}
    for key, value in tab.items():
        if isinstance(value, list):
            out[key] = value
            continue
        if isinstance(value, str) and value.strip().lower() in _FLOAT_KEYS:
            value = float(value)
        if key == "seed":
            out[key] = value
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(
                f"{source}: {table}.{key}{_line_of(text, table, key)} must be a number, "
                f"got {value!r}"
            )
        out[key] = float(value)
    return out


def _integer(value: Any, table: str, key: str, source: str, text: str | None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        if isinstance(value, float) and math.isfinite(value) and value.is_integer():
            return int(value)
        raise ParameterError(
            f"{source}: {table}.{key}{_line_of(text, table, key)} must be an integer, got {value!r}"
        )
    return value


def _suggest(word: str, choices: list[str]) -> str:
    close = difflib.get_close_matches(word, choices, n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""
