"""Compare the paper study's sigma's and optima between two code versions.

``python benchmarks/compare_optima.py save FILE`` runs the full paper study
(every variant, both weight sets) and writes its sweep sigma's and optima to
``FILE`` (JSON); ``python benchmarks/compare_optima.py compare FILE`` runs it
again with the code on ``PYTHONPATH`` and prints the largest relative change
of a sigma on the grid, the largest change of gamma*, and whether every
NLP-vs-grid check still holds. Nothing here is a test; run it by hand around
a change that may move the numbers.
"""

from __future__ import annotations

import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any


def study_numbers() -> dict[str, Any]:
    """Sigma's and optima of the full paper study (2 worker processes)."""
    from quartercar.paper.study import run_study

    t0 = time.perf_counter()
    with ProcessPoolExecutor(2) as ex:
        st = run_study(executor=ex)
    out: dict[str, Any] = {"wall_s": time.perf_counter() - t0, "sigma": {}, "optima": {}}
    for key, sw in st.sweeps.items():
        out["sigma"][key] = sw.sigma.tolist()
        out["optima"][key] = [
            {"gamma": o.gamma, "gamma_grid": o.gamma_grid, "agrees": o.agrees_with_grid}
            for o in st.optima[key]
        ]
    return out


def compare(before: dict[str, Any], after: dict[str, Any]) -> None:
    """Print the largest changes between two :func:`study_numbers` results."""
    import numpy as np

    for key in before["sigma"]:
        a, b = np.array(before["sigma"][key]), np.array(after["sigma"][key])
        rel = float(np.max(np.abs(b / a - 1)))
        ga = np.array([o["gamma"] for o in before["optima"][key]])
        gb = np.array([o["gamma"] for o in after["optima"][key]])
        grid = all(
            o["gamma_grid"] == p["gamma_grid"]
            for o, p in zip(before["optima"][key], after["optima"][key], strict=True)
        )
        agrees = all(o["agrees"] for o in after["optima"][key])
        print(
            f"{key}: max |d sigma / sigma| {rel:.2e}, max |d gamma*| "
            f"{float(np.max(np.abs(gb - ga))):.2e}, grid optima unchanged {grid}, "
            f"every NLP agrees with its grid {agrees}"
        )
    print(f"wall {before['wall_s']:.1f} s -> {after['wall_s']:.1f} s")


def main() -> None:
    mode, path = sys.argv[1], Path(sys.argv[2])
    numbers = study_numbers()
    if mode == "save":
        path.write_text(json.dumps(numbers))
    else:
        compare(json.loads(path.read_text()), numbers)


if __name__ == "__main__":
    main()
