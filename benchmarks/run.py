"""Benchmarks: ``python benchmarks/run.py`` prints one table.

Wall-clock timings on this machine; nothing here is a test, and CI times
nothing. Rows:

* the whole linear study (3 roads x 4 speeds x 26 gamma + 24 NLPs);
* non-linear RK4 steps per second on one core, all overheads counted
  (road generation and sampling, call overhead, statistics);
* the 26-gamma non-linear sweep (road B, 30 km/h, 2 km) with 1 and 2 jobs;
* that sweep as a whole command run twice (process start included, the
  second run compile-free) against a plain C pipeline doing the same
  (``benchmarks/baseline.c``, built here with ``cc -O3``);
* a usage-profile design (non-linear, 2 cases x c1) against the 26-gamma
  sweep of its cases, and 4 cases x 2 variables (non-linear and linear);
* ``quartercar paper`` wall time (compiled code cached);
* compile times of the plain, tangent and jet chunks in an empty cache, and
  the cost of a tangent and a jet run against a plain one;
* the time-step convergence behind the default dt (2 ms -> 1 ms);
* the same simulation through ``scipy.integrate.solve_ivp`` (RK45, a Python
  right-hand side, rtol 1e-6, max_step = dt) on a short road, and the
  speed-up per simulated second.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROWS: list[tuple[str, str, str]] = []


def row(name: str, value: str, note: str = "") -> None:
    ROWS.append((name, value, note))
    print(f"  {name}: {value} {note}", file=sys.stderr)


def linear_study() -> None:
    from quartercar.optimize import optimize, sweep
    from quartercar.parameters import paper_case
    from quartercar.response import LinearSpectral

    t0 = time.perf_counter()
    params = paper_case()
    model = LinearSpectral(params)
    optima = optimize(model, sweep(model))
    first = time.perf_counter() - t0
    t0 = time.perf_counter()
    optimize(model, sweep(model))
    again = time.perf_counter() - t0
    row("linear full study", f"{first:.3f} s", f"({again:.3f} s repeated; {len(optima)} NLPs)")


def nonlinear_steps() -> None:
    from quartercar.parameters import Road, paper_case
    from quartercar.response import simulate

    params = paper_case()
    simulate(params, Road.iso("B", seed=99), 30.0, 0.3)  # load the compiled code
    t0 = time.perf_counter()
    res = simulate(params, Road.iso("B", seed=12345), 30.0, 0.3)  # a road never seen
    new_road = time.perf_counter() - t0
    reps = 20
    t0 = time.perf_counter()
    for _ in range(reps):
        res = simulate(params, Road.iso("B", seed=12345), 30.0, 0.3)
    shared = (time.perf_counter() - t0) / reps
    row(
        "non-linear steps/s, one core (new road)",
        f"{res.steps / new_road / 1e6:.2f} M",
        f"({res.steps} steps, dt {res.dt:g} s, road generation included, {new_road:.3f} s)",
    )
    row(
        "non-linear steps/s, one core (road shared)",
        f"{res.steps / shared / 1e6:.2f} M",
        f"({shared * 1e3:.1f} ms per simulation)",
    )
    t0 = time.perf_counter()
    simulate(params, Road.iso("B", seed=12345), 30.0, 0.3, gradient=True)
    row("  with d sigma/d gamma (forward AD)", f"{time.perf_counter() - t0:.3f} s", "")


def nonlinear_sweep() -> None:
    from quartercar.optimize import sweep
    from quartercar.parameters import Road, paper_case
    from quartercar.response import make_model

    params = paper_case()
    roads = [Road.iso("B", seed=777)]
    t0 = time.perf_counter()
    sweep(make_model("nonlinear", params), roads=roads, speeds_kmh=[30.0])
    one = time.perf_counter() - t0
    with ProcessPoolExecutor(2) as ex:
        ex.submit(math.sqrt, 1.0).result()  # start the workers
        t0 = time.perf_counter()
        sweep(
            make_model("nonlinear", params, executor=ex),
            roads=[Road.iso("B", seed=778)],
            speeds_kmh=[30.0],
        )
        two = time.perf_counter() - t0
    row("26-gamma non-linear sweep, 1 job", f"{one:.3f} s", "(road B, 30 km/h, 2 km)")
    row("26-gamma non-linear sweep, 2 jobs", f"{two:.3f} s", "")


def whole_command() -> None:
    exe = shutil.which("quartercar") or ""
    cmd = ([exe] if exe else [sys.executable, "-m", "quartercar.cli"]) + [
        "sweep",
        "--model",
        "nonlinear",
        "--road",
        "B",
        "--speed",
        "30",
        "--jobs",
        "1",
        "--json",
    ]
    subprocess.run(cmd, check=True, capture_output=True)  # compile-free after this
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    ours = time.perf_counter() - t0
    cc = shutil.which(os.environ.get("CC") or "gcc")
    if not cc:
        row("sweep command vs plain C", f"{ours:.3f} s", "(no C compiler for the baseline)")
        return
    with tempfile.TemporaryDirectory() as tmp:
        binary = Path(tmp) / "baseline"
        subprocess.run([cc, "-O3", "-o", str(binary), str(HERE / "baseline.c"), "-lm"], check=True)
        t0 = time.perf_counter()
        subprocess.run([str(binary)], check=True, capture_output=True)
        plain = time.perf_counter() - t0
    row(
        "sweep command (2nd run) / plain C",
        f"{ours / plain:.2f} x",
        f"({ours:.3f} s vs {plain:.3f} s)",
    )


def paper() -> None:
    exe = shutil.which("quartercar") or ""
    cmd = [exe] if exe else [sys.executable, "-m", "quartercar.cli"]
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(
            [*cmd, "paper", "--quick", "--out", tmp], check=False, capture_output=True
        )  # warm the compile cache
        t0 = time.perf_counter()
        proc = subprocess.run(
            [*cmd, "paper", "--out", tmp], capture_output=True, text=True, check=False
        )
        wall = time.perf_counter() - t0
    note = (
        "(2 cores, compiled code cached)"
        if proc.returncode == 0
        else (f"(failed: {proc.stderr.strip()[:80]})")
    )
    row("quartercar paper", f"{wall:.1f} s", note)


def solve_ivp_baseline() -> None:
    import numpy as np
    from scipy.integrate import solve_ivp

    from quartercar.models import critical_damping
    from quartercar.parameters import Road, paper_case
    from quartercar.response import simulate
    from quartercar.response.timedomain import DEFAULT_DT
    from quartercar.road import random_profile

    params = paper_case()
    veh, nl = params.vehicle, params.nonlinear
    v = 30 / 3.6
    road = Road.iso("B", length=50.0, seed=5)
    prof = random_profile(road, v, veh.contact_length)
    b1, b2, b3 = nl.tyre_coeffs(veh)
    a2, a3, a4, a5 = nl.spring_coeffs
    c1 = 0.3 * critical_damping(veh.m1, veh.m2, veh.k1, veh.k2)
    m1, m2, g = veh.m1, veh.m2, veh.g

    def rhs(t: float, x: np.ndarray) -> list[float]:
        pos = v * t
        zeta = float(prof.height(pos))
        zdot = v * float(prof.slope(pos))
        s, sd = x[1] - x[0], x[3] - x[2]
        susp = (
            veh.k1 * s
            + a2 * s**2
            + a3 * s**3
            + a4 * s**4
            + a5 * s**5
            + c1 * sd
            + nl.friction * math.tanh(sd / nl.friction_smoothing)
        )
        d = nl.tyre_static_deflection + zeta - x[1]
        fz = max(0.0, b1 * d + b2 * d * d + b3 * d**3 + veh.c2 * (zdot - x[3])) if d > 0 else 0.0
        return [x[2], x[3], susp / m1, (fz - (m1 + m2) * g - susp) / m2]

    t_end = road.length / v
    t0 = time.perf_counter()
    solve_ivp(rhs, (0.0, t_end), np.zeros(4), method="RK45", rtol=1e-6, max_step=DEFAULT_DT)
    ivp = (time.perf_counter() - t0) / t_end
    res = simulate(params, Road.iso("B", length=2000.0, seed=5), 30.0, 0.3)
    t0 = time.perf_counter()
    res = simulate(params, Road.iso("B", length=2000.0, seed=5), 30.0, 0.3)
    ours = (time.perf_counter() - t0) / (res.steps * res.dt)
    row(
        "solve_ivp (RK45, Python rhs) per simulated s",
        f"{ivp * 1e3:.1f} ms",
        f"(quartercar {ours * 1e6:.1f} us: {ivp / ours:.0f}x faster)",
    )


_COMPILE_SCRIPT = """
import time
from quartercar import paper_case, Road
from quartercar.response.timedomain.jet import SigmaJet
from quartercar.response import simulate
params, road = paper_case(), Road.iso("B", length=100.0)
for label, call in (
    ("plain", lambda: simulate(params, road, 30.0, 0.3)),
    ("tangent", lambda: simulate(params, road, 30.0, 0.3, gradient=True)),
    ("jet", lambda: SigmaJet(params, road, 30.0).evaluate(0.3)),
):
    t0 = time.perf_counter()
    call()
    print(label, time.perf_counter() - t0)
"""


def compile_times() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "QUARTERCAR_CACHE_DIR": tmp}
        out = subprocess.run(
            [sys.executable, "-c", _COMPILE_SCRIPT],
            env=env,
            check=True,
            capture_output=True,
            text=True,
        ).stdout.split()
    secs = dict(zip(out[::2], (float(x) for x in out[1::2]), strict=True))
    row(
        "compile, empty cache (plain / tangent / jet)",
        f"{secs['plain']:.1f} s",
        f"/ {secs['tangent']:.1f} s / {secs['jet']:.1f} s (once)",
    )


def derivative_costs() -> None:
    from quartercar.parameters import Road, paper_case
    from quartercar.response import simulate
    from quartercar.response.timedomain.jet import SigmaJet

    params, road = paper_case(), Road.iso("B", seed=31)
    jet = SigmaJet(params, road, 30.0)
    simulate(params, road, 30.0, 0.3, gradient=True)
    jet.evaluate(0.3)
    timings = []
    for call in (
        lambda: simulate(params, road, 30.0, 0.3),
        lambda: simulate(params, road, 30.0, 0.3, gradient=True),
        lambda: jet.evaluate(0.3),
    ):
        t0 = time.perf_counter()
        for _ in range(5):
            call()
        timings.append((time.perf_counter() - t0) / 5)
    plain, tangent, second = timings
    row(
        "tangent / jet run vs plain run",
        f"{tangent / plain:.1f} x",
        f"/ {second / plain:.1f} x ({plain * 1e3:.0f} ms plain, road B, 30 km/h, 2 km)",
    )


def dt_convergence() -> None:
    import numpy as np

    from quartercar.parameters import Road, paper_case
    from quartercar.response import simulate

    params = paper_case()
    worst = 0.0
    for cls, speed, gamma in (("B", 30.0, 0.1), ("C", 90.0, 0.3), ("D", 120.0, 0.1)):
        road = Road.iso(cls)
        a = simulate(params, road, speed, gamma, dt=2e-3).sigmas
        b = simulate(params, road, speed, gamma, dt=1e-3).sigmas
        worst = max(worst, float(np.max(np.abs(b / a - 1))))
    row(
        "dt 2 ms -> 1 ms, largest change of a sigma",
        f"{worst:.1e}",
        "(non-linear, F_T = 150 N: B 30, C 90, D 120 km/h; the test's limit is 5e-3)",
    )


def usage_design() -> None:
    """Usage-profile design: non-linear, 2 cases x c1, against the plain 26-gamma
    sweep of the same cases (which the design contains: its normalisation); and
    the linear model with 4 cases x (c1, k1)."""
    from quartercar.design.usage import design
    from quartercar.parameters import paper_case
    from quartercar.parameters.laden import laden
    from quartercar.parameters.usage import UsageCase, UsageProfile
    from quartercar.response import make_model

    def replace_usage(usage: UsageProfile) -> UsageProfile:
        """The same cases with the damper's rebound factor as second variable."""
        return UsageProfile(
            cases=usage.cases,
            variables=("c1", "rebound_factor"),
            bounds={"rebound_factor": (0.6, 2.0)},
        )

    params = paper_case()
    two = UsageProfile(cases=(UsageCase("C", 60.0, 0.0, 0.5), UsageCase("C", 90.0, 200.0, 0.5)))
    design("nonlinear", params, two)  # compile outside the timing
    road = params.road.with_class("C")
    t0 = time.perf_counter()
    make_model("nonlinear", params).grid([road], [60.0], params.study.gammas)
    make_model("nonlinear", laden(params, 200.0)).grid([road], [90.0], params.study.gammas)
    plain = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = design("nonlinear", params, two)
    wall = time.perf_counter() - t0
    row(
        "usage design, non-linear, 2 cases x c1",
        f"{wall:.3f} s",
        f"({wall / plain:.2f}x the 26-gamma sweep of its cases, {plain:.3f} s; target <= 3x; "
        f"gamma {res.gamma:.4f})",
    )
    four = UsageProfile(
        cases=(
            UsageCase("B", 90.0, 0.0, 0.3),
            UsageCase("C", 60.0, 0.0, 0.3),
            UsageCase("C", 60.0, 200.0, 0.2),
            UsageCase("D", 30.0, 200.0, 0.2),
        ),
        variables=("c1", "k1"),
        bounds={"k1": (30000.0, 55000.0)},
    )
    t0 = time.perf_counter()
    res = design("nonlinear", params, replace_usage(four))
    wall = time.perf_counter() - t0
    row(
        "usage design, non-linear, 4 cases x (c1, rebound_factor)",
        f"{wall:.3f} s",
        f"(11 x 11 grid check by plain sweeps, Ipopt through forward-AD jets; J "
        f"{res.objective:.3f} % vs grid {res.grid['objective']:.3f} %)",
    )
    t0 = time.perf_counter()
    design("linear", params, four)
    row(
        "usage design, linear, 4 cases x (c1, k1)",
        f"{time.perf_counter() - t0:.3f} s",
        "(11 x 11 grid check; the time-domain model designs c1 only)",
    )


def main() -> None:
    print("running benchmarks ...", file=sys.stderr)
    for bench in (
        linear_study,
        nonlinear_steps,
        nonlinear_sweep,
        whole_command,
        solve_ivp_baseline,
        usage_design,
        paper,
    ):
        bench()
    width = max(len(r[0]) for r in ROWS)
    vwidth = max(len(r[1]) for r in ROWS)
    print(f"{'benchmark':<{width}}  {'result':>{vwidth}}  note")
    print(f"{'-' * width}  {'-' * vwidth}  ----")
    for name, value, note in ROWS:
        print(f"{name:<{width}}  {value:>{vwidth}}  {note}")


if __name__ == "__main__":
    main()
