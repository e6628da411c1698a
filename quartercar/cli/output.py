"""What the commands print and write: text tables, headers, JSON."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import Any

from quartercar.io import to_jsonable
from quartercar.parameters.assumed import assumed_in_use
from quartercar.parameters.core import Params


def _table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    def fmt(v: Any) -> str:
        if isinstance(v, bool):
            return "yes" if v else "NO"
        if isinstance(v, float):
            return f"{v:.4g}" if abs(v) < 1e5 else f"{v:.4e}"
        return str(v)

    cells = [[fmt(v) for v in row] for row in rows]
    widths = [
        max(len(h), *(len(r[i]) for r in cells)) if cells else len(h) for i, h in enumerate(headers)
    ]
    lines = ["  ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join(lines)


def _header(params: Params, result: Any) -> str:
    lines = [
        f"omega01 = {result.omega01:.4f} rad/s, f01 = {result.f01:.4f} Hz, "
        f"c1kr = {result.c1kr:.1f} N s/m"
    ]
    if getattr(result, "weighting", "none") != "none":
        lines.append("sigma_a is the ISO 2631-1 W_k-weighted body acceleration (--comfort iso2631)")
    if result.model == "nonlinear":
        road = params.study.roads[0]
        b1, b2, _ = params.nonlinear.tyre_coeffs(params.vehicle)
        lines.append(f"tyre b1 = {b1:.0f} N/m, b2 = {b2:.0f} N/m^2")
        lines.append(
            f"dry friction F_T = {result.friction:g} N; road realisations of {road.length:g} m, "
            f"seed {road.seed}"
        )
    assumed = assumed_in_use(params)
    if assumed:
        lines.append("assumed values in use (docs/model.md): " + ", ".join(assumed))
    lines.append(_source_line(params))
    return "\n".join(lines)


def _source_line(params: Params) -> str:
    """Which parameters a run used, in one line (the paper case or a file)."""
    from quartercar.parameters.assumed import case_name

    if params.source is None:
        return f"parameters: {case_name(params)}"
    return (
        f"parameters: {case_name(params)} from {params.source} "
        f"(sha256 {params.source_sha256[:12]}...)"
    )


def _with_provenance(args: argparse.Namespace, data: dict[str, Any]) -> dict[str, Any]:
    """``data`` with the run's ``provenance`` when the command loaded parameters."""
    params = getattr(args, "loaded_params", None)
    if params is None or "provenance" in data:
        return data
    from quartercar.parameters.provenance import provenance

    return {**data, "provenance": provenance(params, getattr(args, "model_options", None))}


def _emit(args: argparse.Namespace, data: dict[str, Any], text: str) -> None:
    """Print ``data`` as one JSON object (``--json``) or ``text``.

    The JSON gains the run's ``provenance`` (parameters, their file, the
    model options, versions, time) when the command loaded parameters.
    """
    data = _with_provenance(args, data)
    if args.json:
        sys.stdout.write(json.dumps(to_jsonable(data)) + "\n")
    else:
        sys.stdout.write(text + "\n")


def csv_with_units(rows: Sequence[dict[str, Any]]) -> bytes:
    """A CSV of ``rows``: the header, then a row of units (``-`` where none), then the data."""
    import csv
    import io

    from quartercar.units import unit

    if not rows:
        return b""
    keys = list(rows[0])
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(keys)
    writer.writerow([unit(k) or "" for k in keys])
    for row in rows:
        writer.writerow([_cell(row.get(k)) for k in keys])
    return buf.getvalue().encode()


def _cell(value: Any) -> Any:
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return " ".join(str(v) for v in value)
    return value


def _write_study(
    args: argparse.Namespace,
    stem: str,
    fig: Any,
    data: dict[str, Any],
    table: Sequence[dict[str, Any]] | None = None,
) -> list:
    """Figure, JSON (with provenance) and, given ``table``, CSV into ``--out``.

    ``fig`` is a figure or a function that draws it, called only with
    ``--out`` (drawing costs more than a short command's computing). All or
    nothing (:func:`quartercar.io.write_files`); returns the paths.
    """
    if not getattr(args, "out", None):
        return []
    from quartercar.io import write_files
    from quartercar.plotting.base import figure_bytes

    data = _with_provenance(args, data)
    if callable(fig):
        fig = fig()
    fig.tight_layout()
    files = {
        f"{stem}.png": figure_bytes(fig, "png"),
        f"{stem}.pdf": figure_bytes(fig, "pdf"),
        f"{stem}.json": (json.dumps(to_jsonable(data), indent=2) + "\n").encode(),
    }
    if table:
        files[f"{stem}.csv"] = csv_with_units(table)
    return [str(p) for p in write_files(args.out, files)]


def _files_line(files: Sequence[str]) -> str:
    """``wrote: a, b, ...`` (empty without files)."""
    return ("\nwrote: " + ", ".join(files)) if files else ""


def _optimum_rows(optima: Sequence[Any]) -> list[list[Any]]:
    return [
        [
            o.road,
            o.speed_kmh,
            f"{o.weights[0]:g}/{o.weights[1]:g}",
            round(o.gamma, 4),
            o.gamma_grid,
            o.c1,
            o.Qz,
            o.feasible,
            o.solver_status,
        ]
        for o in optima
    ]


def _optimum_record(o: Any) -> dict[str, Any]:
    """An optimum as the JSON shows it: every field of :class:`~quartercar.optimize.Optimum`
    (the same keys as the optima of results.json)."""
    return o.to_dict()
