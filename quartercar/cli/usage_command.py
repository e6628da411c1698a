"""``quartercar design``: one suspension for a whole usage profile."""

from __future__ import annotations

import argparse
import csv
import io
import json
from typing import Any

from quartercar.cli.output import _emit, _table


def _csv(result: Any) -> bytes:
    rows = [c.to_dict() for c in result.cases]
    buf = io.StringIO()
    keys = [k for k in rows[0] if k != "own_design"]
    writer = csv.DictWriter(buf, fieldnames=keys, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue().encode()


def _text(result: Any) -> str:
    design = ", ".join(f"{k} = {v:.6g}" for k, v in result.design.items())
    crit = f"c1kr = {result.c1kr:.1f} N s/m of the empty vehicle"
    if result.c_equivalent is None:
        gamma = f"gamma = {result.gamma:.4f} ({crit})"
    else:
        gamma = (
            f"equivalent gamma = {result.gamma:.4f} (the table's c_eq = "
            f"{result.c_equivalent:.1f} N s/m at scale 1, {crit})"
        )
    head = [
        f"{result.model} model: {design}; {gamma}",
        f"J = {result.objective:.4f} % ({result.solver_status}); {result.grid['kind']} best "
        f"J = {result.grid['objective']:.4f} % at "
        + ", ".join(f"{k} = {v:.6g}" for k, v in result.grid["design"].items()),
    ]
    m = result.multipliers
    if m["travel"]:
        head.append(f"travel limit active: J gains {m['travel_dJ_per_mm']:.4g} % per mm of r_zg")
    for b in m["bounds"]:
        head.append(f"bound active: {b['variable']} at its {b['side']} bound")
    rows = [
        [
            c.road,
            c.speed_kmh,
            c.extra_mass,
            round(c.probability, 4),
            c.sigma_a,
            c.sigma_F,
            c.sigma_uz,
            c.Qz,
            c.travel_ok,
            c.lift_off_probability,
            "-" if c.own_gamma is None else round(c.own_gamma, 4),
            "-" if c.own_Qz is None else c.own_Qz,
        ]
        for c in result.cases
    ]
    table = _table(
        [
            "road",
            "km/h",
            "+kg",
            "p",
            "sigma_a",
            "sigma_F",
            "sigma_uz",
            "Qz %",
            "travel",
            "P lift-off",
            "own gamma",
            "own Qz %",
        ],
        rows,
    )
    return "\n".join(head) + "\n" + table


def cmd_design(args: argparse.Namespace) -> int:
    """``quartercar design``: the usage-profile design and its cross-check."""
    import functools

    from quartercar.cli.commands import _components
    from quartercar.cli.inputs import _load, _refuse_time_domain_flags, _settings
    from quartercar.design.usage import design
    from quartercar.io import to_jsonable
    from quartercar.parameters.usage import load_usage
    from quartercar.response.factory import make_model

    params = _components(args, _load(args))
    usage = load_usage(args.usage)
    if args.model == "linear":
        _refuse_time_domain_flags(args)
    factory = functools.partial(make_model, args.model, settings=_settings(args))
    result = design(factory, params, usage)
    data = {**result.to_dict(), "units": result.units()}
    if args.out:
        from quartercar.io import write_files
        from quartercar.plotting.base import figure_bytes

        fig = result.plot()
        fig.tight_layout()
        files = {
            "design.json": (json.dumps(to_jsonable(data), indent=2) + "\n").encode(),
            "design.csv": _csv(result),
            "design.png": figure_bytes(fig, "png"),
            "design.pdf": figure_bytes(fig, "pdf"),
        }
        data["files"] = [str(p) for p in write_files(args.out, files)]
    _emit(args, data, _text(result))
    return 0
