"""Measured damper and spring tables: interpolation, AD, refusal of bad tables,
and the simulations they give against the analytic characteristics."""

from __future__ import annotations

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from quartercar.errors import InputFileError, ParameterError
from quartercar.models.linear import critical_damping
from quartercar.models.nonlinear import NonlinearQuarterCar, nonlinear_model, structure_key
from quartercar.models.tables import pchip_slopes, table_capacity, table_function
from quartercar.parameters import Road, load_params, paper_case
from quartercar.parameters.tables import MeasuredTable, read_table
from quartercar.response.timedomain.run import simulate, simulate_sweep

ROAD = Road.iso("C", length=200.0, seed=3)
SPEED = 60.0
GAMMA = 0.3


def _c1(params) -> float:
    v = params.vehicle
    return GAMMA * float(critical_damping(v.m1, v.m2, v.k1, v.k2))


def _with(params, **changes):
    return _with_nonlinear(params, replace(params.nonlinear, **changes))


def _spring(params, s: np.ndarray) -> np.ndarray:
    a2, a3, a4, a5 = params.nonlinear.spring_coeffs
    return s * (params.vehicle.k1 + s * (a2 + s * (a3 + s * (a4 + s * a5))))


# --- the interpolant ---------------------------------------------------------


def test_slopes_are_scipys_pchip_on_monotone_data() -> None:
    x = np.array([-1.5, -1.0, -0.5, -0.2, 0.0, 0.1, 0.3, 0.8, 1.2])
    y = np.array([-5000, -4000, -2500, -1000, 0, 300, 800, 1500, 1800.0])
    ref = PchipInterpolator(x, y)
    assert np.allclose(pchip_slopes(x, y), ref.derivative()(x), rtol=1e-12)
    fn = table_function(MeasuredTable("damper", tuple(x), tuple(y)))
    xs = np.linspace(x[0], x[-1], 2001)
    assert np.max(np.abs(np.asarray(fn(xs)).ravel() - ref(xs))) < 1e-9


def test_interpolant_is_strictly_increasing_and_extrapolates_linearly() -> None:
    rng = np.random.default_rng(4)
    x = np.sort(np.concatenate([-rng.uniform(0.01, 2, 7), [0.0], rng.uniform(0.01, 2, 7)]))
    y = np.cumsum(rng.uniform(1, 500, x.size))
    y -= y[x == 0]
    fn = table_function(MeasuredTable("damper", tuple(x), tuple(y)))
    xs = np.linspace(-4, 4, 8001)
    f = np.asarray(fn(xs)).ravel()
    assert np.all(np.diff(f) > 0)
    d = pchip_slopes(x, y)
    for xe in (-4.0, -3.0, 3.0, 4.0):
        end = 0 if xe < 0 else -1
        expect = y[end] + d[end] * (xe - x[end])
        assert float(fn(xe)) == pytest.approx(expect, rel=1e-12)


def test_straight_line_table_is_exact() -> None:
    v = np.linspace(-2, 2, 9)
    fn = table_function(MeasuredTable("damper", tuple(v), tuple(1234.0 * v)))
    xs = np.linspace(-5, 5, 1001)
    assert np.max(np.abs(np.asarray(fn(xs)).ravel() - 1234.0 * xs)) < 1e-9


def test_ad_through_a_table_matches_finite_differences() -> None:
    x = np.array([-1.0, -0.4, -0.1, 0.0, 0.05, 0.3, 1.0])
    y = np.array([-3000.0, -1800, -600, 0, 150, 700, 1600])
    fn = table_function(MeasuredTable("damper", tuple(x), tuple(y)))
    v = ca.SX.sym("v")
    dfn = ca.Function("dF", [v], [ca.jacobian(fn(v), v)])
    h = 1e-6
    for vi in (-1.7, -0.7, -0.25, -0.03, 0.02, 0.17, 0.6, 1.4):
        fd = (float(fn(vi + h)) - float(fn(vi - h))) / (2 * h)
        assert float(dfn(vi)) == pytest.approx(fd, rel=1e-6)


def test_ad_through_the_model_with_respect_to_the_damper_scale(paper) -> None:
    v = np.linspace(-1, 1, 11)
    params = _with(paper, damper_table=MeasuredTable("damper", tuple(v), tuple(900 * v)))
    model = nonlinear_model(structure_key(params.nonlinear))
    p0 = NonlinearQuarterCar.params(params.vehicle)
    x = ca.SX.sym("x", 4)
    p = ca.SX.sym("p", p0.size)
    damper = model.forces(x, ca.DM([0.0, 0.0]), 0.0, p)[1]
    grad = ca.Function("g", [x, p], [ca.gradient(damper, p)])
    state = np.array([0.0, 0.0, -0.2, 0.1])  # compression velocity 0.3 m/s
    i_scale = len(model.param_names)
    assert float(grad(state, p0)[i_scale]) == pytest.approx(900 * 0.3, rel=1e-12)


# --- refusing bad tables -----------------------------------------------------


def _csv(tmp_path, text: str, name: str = "t.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("velocity_m_s,force_N\n-1,-10\n0,0\n0.5,20\n1,15\n", ["t.csv:5", "increase strictly"]),
        ("-1,-10\n0,0\n", ["at least 3 rows"]),
        ("-1,-10\n0,0\nnan,5\n", ["t.csv:3", "finite"]),
        ("-1,-10\n0.5,20\n0,0\n", ["t.csv:3", "velocity_m_s must increase strictly"]),
        ("speed_kN,force_N\n-1,-1\n0,0\n1,1\n", ["t.csv:1", "unit", "m/s"]),
        ("-1,-10\n0,0\n1,10,3\n", ["t.csv:3", "2 columns"]),
        ("-1,-10\n0,5\n1,10\n", ["t.csv:2", "must be 0"]),
        ("-1,-10\n-0.5,-5\n1,10\n", ["row 0, 0"]),
        ("0,0\n0.5,5\n1,10\n", ["both directions"]),
    ],
)
def test_bad_damper_tables_are_refused(tmp_path, text: str, words: list[str]) -> None:
    with pytest.raises((InputFileError, ParameterError)) as info:
        read_table(_csv(tmp_path, text), "damper")
    for w in words:
        assert w in str(info.value)


def test_missing_file_and_bad_api_tables_are_refused(tmp_path) -> None:
    with pytest.raises(InputFileError, match="cannot read the spring table"):
        read_table(tmp_path / "absent.csv", "spring")
    with pytest.raises(ParameterError, match="row 3"):
        MeasuredTable("spring", (-0.1, 0.0, 0.05, 0.1), (-100.0, 0.0, -1.0, 300.0))
    with pytest.raises(ParameterError, match="damper MeasuredTable"):
        _with(paper_case(), damper_table=MeasuredTable("spring", (-1, 0, 1), (-1, 0, 1)))


def test_toml_tables_are_read_relative_to_the_file(tmp_path) -> None:
    _csv(tmp_path, "velocity_m_s, force_N\n-1,-2000\n0,0\n1,1500\n", "d.csv")
    _csv(tmp_path, "# spring\ndeflection_m, force_N\n-0.1,-4000\n0,0\n0.1,4000\n", "s.csv")
    toml = tmp_path / "p.toml"
    toml.write_text(
        '[nonlinear]\ndamper_table = "d.csv"\nspring_table = "s.csv"\ndamper_scale = 1.2\n'
    )
    nl = load_params(toml).nonlinear
    assert nl.damper_table.x == (-1.0, 0.0, 1.0)
    assert nl.damper_table.force == (-2000.0, 0.0, 1500.0)
    assert nl.spring_table.force == (-4000.0, 0.0, 4000.0)
    assert nl.damper_scale == 1.2
    assert hash(nl) == hash(load_params(toml).nonlinear)
    toml.write_text("[nonlinear]\ndamper_table = 3\n")
    with pytest.raises(ParameterError, match=r"damper_table \(line 2\) must be the path"):
        load_params(toml)


def test_capacity_keys_the_structure() -> None:
    assert [table_capacity(n) for n in (3, 8, 9, 31, 33)] == [8, 8, 16, 32, 64]
    t = MeasuredTable("damper", (-1.0, 0.0, 1.0), (-1.0, 0.0, 1.0))
    s = MeasuredTable("spring", tuple(np.linspace(-1, 1, 11)), tuple(np.linspace(-1, 1, 11)))
    nl = paper_case().nonlinear
    assert structure_key(nl) == "nonlinear_viscous"  # the paper case: no break in the line
    assert structure_key(replace(nl, damper_post_knee_ratio=0.5)) == "nonlinear"
    assert structure_key(replace(nl, compression_factor=1.2)) == "nonlinear"
    assert structure_key(replace(nl, damper_table=t, spring_table=s)) == "nonlinear_d8_s16"


# --- simulations against the analytic characteristics -------------------------


def test_straight_line_damper_table_reproduces_the_viscous_damper(paper) -> None:
    v = np.linspace(-2.0, 2.0, 9)
    table = MeasuredTable("damper", tuple(v), tuple(_c1(paper) * v))
    viscous = simulate(paper, ROAD, SPEED, GAMMA)
    tabled = simulate(_with(paper, damper_table=table), ROAD, SPEED)
    assert np.allclose(tabled.sigmas, viscous.sigmas, rtol=1e-9)
    assert tabled.vdv == pytest.approx(viscous.vdv, rel=1e-9)


def test_damper_scale_sweep_of_a_straight_line_is_the_gamma_sweep(paper) -> None:
    # scale s on the line c v is the viscous damper s c: gamma = s c / c1kr
    from quartercar.response.timedomain import damper_scale_sweep

    c = _c1(paper)
    v = np.linspace(-2.0, 2.0, 9)
    tabled = _with(paper, damper_table=MeasuredTable("damper", tuple(v), tuple(c * v)))
    scales = np.array([0.5, 1.0, 2.0])
    by_scale = damper_scale_sweep(tabled, ROAD, SPEED, scales)
    by_gamma = simulate_sweep(paper, ROAD, SPEED, GAMMA * scales)
    np.testing.assert_allclose(by_scale, by_gamma, rtol=1e-9)
    with pytest.raises(ParameterError, match="damper_scale must be a positive"):
        damper_scale_sweep(tabled, ROAD, SPEED, [1.0, -1.0])
    with pytest.raises(ParameterError, match="scales must be a non-empty 1-D"):
        damper_scale_sweep(tabled, ROAD, SPEED, [])
    with pytest.raises(ParameterError, match="needs a damper table"):
        damper_scale_sweep(paper, ROAD, SPEED, [1.0])


def test_asymmetric_table_reproduces_the_broken_line_damper(paper) -> None:
    kc, kr = 0.6, 1.4
    c1 = _c1(paper)
    v = np.array([-2.0, -1.0, -0.5, -0.2, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0])
    force = np.where(v > 0, kc * c1 * v, kr * c1 * v)
    table = MeasuredTable("damper", tuple(v), tuple(force))
    broken = _with(paper, compression_factor=kc, rebound_factor=kr)
    tabled = _with(paper, damper_table=table)
    # the force functions, pointwise away from the rounded corner at v = 0
    vs = np.concatenate([np.linspace(-3, -0.05, 300), np.linspace(0.05, 3, 300)])
    states = np.zeros((4, vs.size))
    states[3] = vs  # z2' - z1' = v
    f_broken = nonlinear_model().forces
    f_table = nonlinear_model(structure_key(tabled.nonlinear)).forces
    p_b = NonlinearQuarterCar.params(broken.vehicle)
    p_t = NonlinearQuarterCar.params(tabled.vehicle)
    fb = np.asarray(f_broken(states, np.zeros((2, vs.size)), c1, p_b))[1]
    ft = np.asarray(f_table(states, np.zeros((2, vs.size)), 0.0, p_t))[1]
    assert np.max(np.abs(ft - fb)) < 1e-9 * np.max(np.abs(fb))
    # and the simulations closely (the corners are rounded differently)
    ref = simulate(broken, ROAD, SPEED, GAMMA)
    res = simulate(tabled, ROAD, SPEED)
    assert np.allclose(res.sigmas, ref.sigmas, rtol=5e-3)


def test_spring_table_sampled_from_the_polynomial_reproduces_it(paper) -> None:
    s = np.linspace(-0.15, 0.15, 31)
    table = MeasuredTable("spring", tuple(s), tuple(_spring(paper, s)))
    params = _with(paper, spring_table=table)
    ss = np.linspace(-0.05, 0.05, 401)
    fn = table_function(table)
    err = np.asarray(fn(ss)).ravel() - _spring(paper, ss)
    assert np.max(np.abs(err)) < 1e-3 * np.max(np.abs(_spring(paper, ss)))
    ref = simulate(paper, Road.iso("D", length=200.0, seed=3), SPEED, GAMMA)
    res = simulate(params, Road.iso("D", length=200.0, seed=3), SPEED, GAMMA)
    assert np.allclose(res.sigmas, ref.sigmas, rtol=1e-3)


def test_gamma_is_refused_with_a_damper_table(paper) -> None:
    table = MeasuredTable("damper", (-1.0, 0.0, 1.0), (-900.0, 0.0, 900.0))
    params = _with(paper, damper_table=table)
    with pytest.raises(ParameterError, match="gamma does not apply"):
        simulate(params, ROAD, SPEED, 0.3)
    with pytest.raises(ParameterError, match="damper_scale"):
        simulate_sweep(params, ROAD, SPEED, [0.2, 0.3])
    # the scale is the design variable: twice the force is twice c1
    double = simulate(_with(params, damper_scale=2.0), ROAD, SPEED)
    line = simulate(
        _with(paper, damper_table=replace(table, force=(-1800.0, 0.0, 1800.0))), ROAD, SPEED
    )
    assert np.allclose(double.sigmas, line.sigmas, rtol=1e-12)


def test_equivalent_damping_closed_forms() -> None:
    # statistical linearisation E[F v] / E[v^2] for v ~ N(0, sigma^2):
    # F = c v gives c; F = c v + d v^3 gives c + 3 d sigma^2 (E[v^4] = 3 sigma^4),
    # up to the interpolation error of the table, which must shrink as it is refined
    from quartercar.models.tables import equivalent_damping

    v = np.linspace(-2.0, 2.0, 9)
    line = MeasuredTable("damper", tuple(v), tuple(1234.0 * v))
    for sigma in (0.05, 0.1, 0.4):
        assert equivalent_damping(line, sigma) == pytest.approx(1234.0, rel=1e-13)
    c, d, sigma = 1500.0, 4000.0, 0.2
    exact = c + 3 * d * sigma**2
    errors = []
    for n in (41, 81, 161):
        v = np.linspace(-2.0, 2.0, n)
        cubic = MeasuredTable("damper", tuple(v), tuple(c * v + d * v**3))
        errors.append(abs(equivalent_damping(cubic, sigma) / exact - 1))
    assert errors[-1] < 1e-5
    assert errors[1] < errors[0] / 8 and errors[2] < errors[1] / 8  # PCHIP: third order at least
    with pytest.raises(ValueError, match="damper table"):
        equivalent_damping(MeasuredTable("spring", tuple(v), tuple(v)))


def _with_nonlinear(params, nonlinear):
    """``params`` whose vehicle has the non-linear characteristics ``nonlinear``."""
    return replace(params, vehicle=params.vehicle.with_nonlinear(nonlinear))


# --- units in the header and the dyno's sign layout ---------------------------
#: The reference: a damper in the model's convention (compression positive), SI.
_SI = ((-1.0, -0.3, 0.0, 0.2, 0.8), (-2400.0, -900.0, 0.0, 500.0, 1300.0))


@pytest.mark.parametrize(
    ("text", "positive"),
    [
        ("velocity_m_s, force_N\n" + "".join(f"{v!r},{f!r}\n" for v, f in zip(*_SI, strict=True)),
         "compression"),
        ("velocity_mm_s, force_kN\n-1000,-2.4\n-300,-0.9\n0,0\n200,0.5\n800,1.3\n", "compression"),
        ("velocity [mm/s];force [kN]\n-1000;-2.4\n-300;-0.9\n0;0\n200;0.5\n800;1.3\n",
         "compression"),
        ("force (N), v (m/s)\n-2400,-1\n-900,-0.3\n0,0\n500,0.2\n1300,0.8\n", "compression"),
        # the dyno layout: rebound (extension) velocities and forces positive
        ("velocity_mm_s, force_N\n-800,-1300\n-200,-500\n0,0\n300,900\n1000,2400\n", "rebound"),
    ],
)  # fmt: skip
def test_damper_table_units_and_rebound_positive(tmp_path, text, positive) -> None:
    table = read_table(_csv(tmp_path, text, "d.csv"), "damper", positive)
    np.testing.assert_allclose(table.x, _SI[0], rtol=1e-15)
    np.testing.assert_allclose(table.force, _SI[1], rtol=1e-15)


def test_a_unit_the_table_does_not_take_is_refused(tmp_path) -> None:
    with pytest.raises(InputFileError, match=r"d\.csv:1: .*unit 'kn'.*m/s"):
        read_table(_csv(tmp_path, "velocity_kN, force_N\n-1,-1\n0,0\n1,1\n", "d.csv"), "damper")


def test_rebound_positive_in_toml_and_on_the_command_line(tmp_path, capsys) -> None:
    from quartercar.cli import main

    dyno = "velocity_m_s, force_N\n-0.8,-1300\n-0.2,-500\n0,0\n0.3,900\n1,2400\n"
    _csv(tmp_path, dyno, "dyno.csv")
    toml = tmp_path / "p.toml"
    toml.write_text('[nonlinear]\ndamper_table = "dyno.csv"\ndamper_table_positive = "rebound"\n')
    assert load_params(toml).nonlinear.damper_table.force == _SI[1]
    toml.write_text('[nonlinear]\ndamper_table_positive = "rebound"\n')
    with pytest.raises(ParameterError, match="add damper_table"):
        load_params(toml)
    # the CLI: the dyno file with the flag runs as the SI file without it
    si = _csv(tmp_path, "".join(f"{v!r},{f!r}\n" for v, f in zip(*_SI, strict=True)), "si.csv")
    flags = ["simulate", "--road", "C", "--length", "200", "--speed", "60", "--json"]
    assert main([*flags, "--damper-table", str(si)]) == 0
    ref = capsys.readouterr().out
    dyno_flags = ["--damper-table", str(tmp_path / "dyno.csv"), "--damper-table-positive"]
    assert main([*flags, *dyno_flags, "rebound"]) == 0
    import json

    assert json.loads(capsys.readouterr().out)["sigma_a"] == json.loads(ref)["sigma_a"]
