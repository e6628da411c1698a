"""Benchmarks: run ``python benchmarks/run.py``; prints one table.

Timings are wall-clock on this machine; nothing here is a test.
"""

from __future__ import annotations

import time


def linear_study() -> tuple[str, float, str]:
    """The whole linear study: 3 roads x 4 speeds x 26 gamma + 24 NLPs."""
    from quartercar.optimize import LinearSpectral, optimize, sweep
    from quartercar.parameters import paper_case

    t0 = time.perf_counter()
    params = paper_case()
    model = LinearSpectral(params)
    result = sweep(model, params)
    optima = optimize(model, result)
    first = time.perf_counter() - t0
    t0 = time.perf_counter()
    optimize(model, sweep(model, params))
    again = time.perf_counter() - t0
    return (
        "linear full study (first / repeat)",
        first,
        f"{again:.3f} s repeat, {len(optima)} NLPs",
    )


def main() -> None:
    rows = [linear_study()]
    width = max(len(r[0]) for r in rows)
    print(f"{'benchmark':<{width}}  {'wall s':>8}  note")
    print(f"{'-' * width}  {'-' * 8}  ----")
    for name, secs, note in rows:
        print(f"{name:<{width}}  {secs:8.3f}  {note}")


if __name__ == "__main__":
    main()
