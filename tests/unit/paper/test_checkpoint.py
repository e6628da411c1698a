"""The study's checkpoint: the sweeps kept by one run are taken, not computed
again, by the next run of the same inputs, with the same numbers."""

from __future__ import annotations

import numpy as np
import pytest

from quartercar.io import CHECKPOINT_DIR, Checkpoint
from quartercar.paper.study import checkpoint_inputs, run_study
from quartercar.parameters.assumed import paper_case


def _small():
    return paper_case().updated({"study.roads": ("C",), "study.speeds_kmh": (60.0,)})


def _optima(ps):
    return [
        (o.road, o.speed_kmh, o.weights, o.gamma, o.gamma_grid, o.Qz, o.sigma_a, o.sigma_uz)
        for opts in ps.optima.values()
        for o in opts
    ]


@pytest.mark.parametrize(
    ("keys", "drop_optima"),
    [(("linear",), False), (("nonlinear",), False), (("nonlinear",), True)],
)
def test_a_rerun_takes_the_kept_pieces_and_finds_the_same_numbers(
    tmp_path, keys, drop_optima
) -> None:
    params = _small()
    clean = run_study(params, quick=True, variant_keys=keys)
    first = Checkpoint(tmp_path, checkpoint_inputs(params, True))
    run_study(params, quick=True, variant_keys=keys, checkpoint=first)
    assert first.resumed == 0 and first.asked == 2  # the sweep and its optima
    kept = sorted(p.name for p in (tmp_path / CHECKPOINT_DIR).rglob("*.npz"))
    assert kept == [f"optima-{keys[0]}-road0.npz", f"sweep-{keys[0]}-road0.npz"]
    if drop_optima:  # interrupted while optimising: the NLP runs on the kept sweep
        next((tmp_path / CHECKPOINT_DIR).rglob("optima-*.npz")).unlink()
    again = Checkpoint(tmp_path, checkpoint_inputs(params, True))
    resumed = run_study(params, quick=True, variant_keys=keys, checkpoint=again)
    n = 1 if drop_optima else 2
    assert again.note("pieces").startswith(f"resumed {n} of 2 pieces from ")
    for k in keys:
        np.testing.assert_array_equal(resumed.sweeps[k].sigma, clean.sweeps[k].sigma)
    assert _optima(resumed) == _optima(clean)


def test_other_inputs_or_fresh_do_not_resume(tmp_path) -> None:
    params = _small()
    kept = Checkpoint(tmp_path, checkpoint_inputs(params, True))
    run_study(params, quick=True, variant_keys=("linear",), checkpoint=kept)
    other = params.updated({"vehicle.m1": params.vehicle.m1 * 1.1})
    for ck in (
        Checkpoint(tmp_path, checkpoint_inputs(other, True)),
        Checkpoint(tmp_path, checkpoint_inputs(params, False)),
        Checkpoint(tmp_path, checkpoint_inputs(params, True), fresh=True),
    ):
        assert ck.load("sweep-linear-road0") is None
    kept.clear()
    assert not (tmp_path / CHECKPOINT_DIR).exists()
