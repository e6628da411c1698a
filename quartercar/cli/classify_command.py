"""``quartercar classify PROFILE``: ISO 8608 class, PSD fit and IRI of a measured profile."""

from __future__ import annotations

import argparse
import csv
import io
import json
from typing import Any

from quartercar.cli.output import _emit, _table
from quartercar.io import to_jsonable


def _text(result: Any) -> str:
    fit = result.fit
    pct = f"{100 * fit.level:g} %"
    lines = [
        f"profile {result.name}: {result.length:.6g} m, step {result.spacing:.4g} m; "
        f"fit band {result.band[0]:.3g}-{result.band[1]:.3g} cycles/m",
        f"ISO 8608 (w = 2): S_d(Omega0) = {result.sd0:.4g} m^3/rad, class {result.iso_class}",
        f"free fit: S_d(Omega0) = {fit.sd0:.4g} m^3/rad ({pct}: {fit.sd0_ci[0]:.4g} .. "
        f"{fit.sd0_ci[1]:.4g}), w = {fit.waviness:.3f} ({pct}: {fit.waviness_ci[0]:.3f} .. "
        f"{fit.waviness_ci[1]:.3f})",
        f"IRI = {result.iri:.3f} m/km",
        "",
    ]
    rows = [[s.start, s.end, s.sd0, s.iso_class, s.iri] for s in result.segments]
    table = _table(["start m", "end m", "sd0 m^3/rad", "class", "IRI m/km"], rows)
    return "\n".join(lines) + table


def _segments_csv(result: Any) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["start_m", "end_m", "sd0_m3_rad", "iso_class", "iri_m_km"])
    for s in result.segments:
        w.writerow([repr(s.start), repr(s.end), repr(s.sd0), s.iso_class, repr(s.iri)])
    return buf.getvalue().encode()


def cmd_classify(args: argparse.Namespace) -> int:
    """``quartercar classify``: read, classify, print, and optionally write files."""
    from quartercar.road.classify import classify
    from quartercar.road.readers import read_profile_data

    result = classify(read_profile_data(args.profile, args.height_unit))
    data = {**result.to_dict(), "units": result.units()}
    written: list[str] = []
    if args.out:
        from quartercar.io import write_files
        from quartercar.plotting.base import figure_bytes

        fig = result.plot()
        files = {
            "classify.json": (json.dumps(to_jsonable(data), indent=2) + "\n").encode(),
            "classify.csv": _segments_csv(result),
            "classify.png": figure_bytes(fig, "png"),
            "classify.pdf": figure_bytes(fig, "pdf"),
        }
        written = [str(p) for p in write_files(args.out, files)]
    text = _text(result)
    if written:
        text += "\nwrote " + ", ".join(written)
        data["written"] = written
    _emit(args, data, text)
    return 0
