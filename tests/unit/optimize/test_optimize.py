"""Grid sweep and Ipopt NLP: agreement, infeasibility, settings, gradients."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from quartercar.criteria import normalisation, qz
from quartercar.errors import ParameterError, SolverError
from quartercar.optimize import IpoptSettings, optimize, sweep
from quartercar.parameters import Road
from quartercar.response import LinearSpectral
from quartercar.response.spectral import spectral_params, spectral_sigmas
from quartercar.response.spectral import spectral_sigma_function as sigma_function


@pytest.fixture(scope="module")
def linear_study(paper):
    model = LinearSpectral(paper)
    result = sweep(model)
    return model, result, optimize(model, result)


def test_sweep_shape_and_values(paper, linear_study) -> None:
    _, result, _ = linear_study
    assert result.sigma.shape == (3, 4, 26, 3)
    assert result.gammas[0] == pytest.approx(0.10) and result.gammas[-1] == pytest.approx(0.60)
    # the batched sweep equals the per-case evaluation
    direct = spectral_sigmas(paper.vehicle, Road.iso("C"), 90.0, result.gammas)
    np.testing.assert_allclose(result.sigma[1, 2], direct, rtol=1e-12)


def test_nlp_agrees_with_grid(linear_study) -> None:
    _, _result, optima = linear_study
    step = 0.02
    for o in optima:
        assert o.agrees_with_grid
        assert abs(o.gamma - o.gamma_grid) <= step + 1e-12
        if o.feasible:
            assert o.Qz >= o.Qz_grid - 1e-6
            assert o.travel_margin >= -1e-9
        assert o.solver_status == "Solve_Succeeded"


def test_linear_optimum_independent_of_road(linear_study) -> None:
    """sigma scales with sqrt(sd0), so the normalised Qz and its optimum do not
    depend on the road class (wherever the travel constraint is inactive)."""
    _, _, optima = linear_study
    by_key: dict = {}
    for o in optima:
        if o.feasible and o.travel_margin > 1e-6:
            by_key.setdefault((o.speed_kmh, o.weights), []).append(o.gamma)
    assert by_key
    for gammas in by_key.values():
        np.testing.assert_allclose(gammas, gammas[0], atol=1e-6)


def test_nlp_is_a_maximum_on_a_fine_grid(paper, linear_study) -> None:
    _, result, optima = linear_study
    o = next(o for o in optima if o.road == "B" and o.speed_kmh == 60 and o.weights == (0.5, 0.5))
    norm = result.normalisations(0)[1]
    fine = np.linspace(0.1, 0.6, 5001)
    s = spectral_sigmas(paper.vehicle, Road.iso("B"), 60.0, fine)
    q = qz(s[:, 0], s[:, 1], norm, (0.5, 0.5))
    assert o.Qz >= q.max() - 1e-8
    assert abs(o.gamma - fine[np.argmax(q)]) <= 1e-4


def test_infeasible_case_is_reported(linear_study) -> None:
    _, result, optima = linear_study
    bad = [o for o in optima if not o.feasible]
    assert {(o.road, o.speed_kmh) for o in bad} == {
        (result.roads[i].name, v)
        for i in range(3)
        for j, v in enumerate(result.speeds_kmh)
        if np.all(6 * result.sigma[i, j, :, 2] > 0.12)
    }
    for o in bad:
        assert o.travel_margin < 0
        # the gamma that comes closest: sigma_uz falls with damping -> gamma_max
        assert o.gamma == pytest.approx(0.6)


def test_active_travel_constraint(paper) -> None:
    """With r_zg = 6 sigma_uz(0.4), the optimum sits on the constraint at 0.4."""
    road = Road.iso("D")
    s04 = spectral_sigmas(paper.vehicle, road, 90.0, [0.4])[0]
    model = LinearSpectral(paper)
    res = sweep(model, roads=[road], speeds_kmh=[90.0])
    (o,) = optimize(model, res, weights=[(0.5, 0.5)], travel_limit=6 * s04[2])
    assert o.feasible
    assert o.gamma == pytest.approx(0.4, abs=1e-6)
    assert o.Qz >= o.Qz_grid - 1e-6


def _ipopt_log(capfd, model, res, **settings) -> str:
    """Ipopt's own report (print level 5) of the optimum of ``res``, set 1."""
    capfd.readouterr()
    optimize(model, res, weights=[(0.5, 0.5)], settings=IpoptSettings(print_level=5, **settings))
    return capfd.readouterr().out


def _ipopt_number(log: str, key: str) -> float:
    """The last number Ipopt printed on the line starting with ``key`` (the unscaled one)."""
    (line,) = [x for x in log.splitlines() if x.startswith(key)]
    return float(line.split()[-1])


def test_ipopt_settings_reach_nlpsol(paper, capfd) -> None:
    """Each setting is seen in what Ipopt itself reports, not in the options dictionary."""
    model = LinearSpectral(paper)
    res = sweep(model, roads=[Road.iso("B")], speeds_kmh=[60.0])
    # print_level: silent at 0, Ipopt's report at 5
    capfd.readouterr()
    optimize(model, res, weights=[(0.5, 0.5)], settings=IpoptSettings(print_level=0))
    assert "EXIT:" not in capfd.readouterr().out
    # tol: Ipopt stops once its overall NLP error is below tol, so a tighter tol
    # gives a smaller error (and no fewer iterations)
    loose = _ipopt_log(capfd, model, res, tol=1e-4)
    tight = _ipopt_log(capfd, model, res, tol=1e-11)
    assert "EXIT: Optimal Solution Found." in loose and "EXIT: Optimal Solution Found." in tight
    assert _ipopt_number(loose, "Overall NLP error") <= 1e-4
    assert _ipopt_number(tight, "Overall NLP error") <= 1e-11
    assert _ipopt_number(tight, "Number of Iterations") >= _ipopt_number(
        loose, "Number of Iterations"
    )
    # hessian_approximation: the exact Hessian is evaluated, the limited-memory one never
    exact_log = _ipopt_log(capfd, model, res)
    lbfgs_log = _ipopt_log(capfd, model, res, hessian_approximation="limited-memory")
    assert _ipopt_number(exact_log, "Number of Lagrangian Hessian evaluations") > 0
    assert _ipopt_number(lbfgs_log, "Number of Lagrangian Hessian evaluations") == 0
    # one iteration cannot converge: the option must have reached Ipopt
    with pytest.raises(SolverError, match=r"Maximum_Iterations_Exceeded.*grid optimum"):
        optimize(model, res, weights=[(0.5, 0.5)], settings=IpoptSettings(max_iter=1))
    # a limited-memory Hessian finds the same optimum as the exact one
    exact = optimize(model, res, weights=[(0.5, 0.5)])[0]
    lbfgs = optimize(
        model,
        res,
        weights=[(0.5, 0.5)],
        settings=IpoptSettings(hessian_approximation="limited-memory"),
    )[0]
    assert lbfgs.gamma == pytest.approx(exact.gamma, abs=1e-5)


def test_qz_gradient_matches_finite_differences(paper, linear_study) -> None:
    _, result, _ = linear_study
    norm = result.normalisations(1)[0]
    fn = sigma_function()
    p = spectral_params(paper.vehicle, Road.iso("C"), 30.0)
    g = ca.MX.sym("g")
    s = fn(g, p)
    q = qz(s[0], s[1], norm.as_array(), (0.4, 0.6))
    f = ca.Function("q", [g], [q, ca.gradient(q, g)])
    for x in (0.15, 0.3, 0.5):
        h = 1e-6
        fd = (float(f(x + h)[0]) - float(f(x - h)[0])) / (2 * h)
        assert float(f(x)[1]) == pytest.approx(fd, rel=1e-5, abs=1e-6)


def test_normalisation_definitions() -> None:
    rng = np.random.default_rng(3)
    sa = rng.uniform(0.5, 2.0, (4, 26))
    sf = rng.uniform(100, 900, (4, 26))
    norms = normalisation(sa, sf)
    sau = 100 * sa / sa.max(axis=1, keepdims=True)
    for j, n in enumerate(norms):
        assert n.sigma_a_max == sa[j].max()
        assert n.shift_a == pytest.approx(sau.min())
        wp1 = qz(sa[j], sf[j], n, (1.0, 0.0))
        # WP1 = 100 - sigma_au + min sigma_au: 100 at the best point of all V
        assert wp1.max() <= 100 + 1e-12
        assert wp1.min() >= sau.min() - 1e-12
    best = np.unravel_index(np.argmin(sau), sau.shape)
    assert qz(sa[best], sf[best], norms[best[0]], (1.0, 0.0)) == pytest.approx(100.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"tol": 0.0}, "tol"),
        ({"max_iter": 0}, "max_iter"),
        ({"hessian_approximation": "bfgs"}, "hessian_approximation"),
    ],
)
def test_bad_ipopt_settings(kwargs, match) -> None:
    with pytest.raises(ParameterError, match=match):
        IpoptSettings(**kwargs)


def test_optimize_rejects_bad_weights(paper) -> None:
    model = LinearSpectral(paper.updated({"study.gamma_step": 0.1}))
    res = sweep(model, roads=[Road.iso("B")], speeds_kmh=[60.0])
    with pytest.raises(ParameterError, match="weights"):
        optimize(model, res, weights=[(1.5, 0.5)])


def test_jet_and_plain_ad_nlps_agree(paper) -> None:
    """Ipopt with the chain-rule derivatives and with CasADi's own AD: same optima."""

    class PlainAD(LinearSpectral):
        def jet_function(self):  # no jet: optimize lets CasADi differentiate
            return None

    res = sweep(LinearSpectral(paper), roads=[Road.iso("C")], speeds_kmh=[30.0, 120.0])
    with_jet = optimize(LinearSpectral(paper), res)
    plain = optimize(PlainAD(paper), res)
    for a, b in zip(with_jet, plain, strict=True):
        assert a.gamma == pytest.approx(b.gamma, abs=1e-8)
