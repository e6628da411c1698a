"""Two-track roads: the coherence model's presets and limits, and realisations whose
estimated coherence follows the model within the estimator's error."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import coherence as msc_estimate

from quartercar.errors import ParameterError
from quartercar.parameters import Road
from quartercar.road.profiles import harmonics
from quartercar.road.twotrack import Coherence, two_track_heights

B = 1.57  # the full car's track [m]


def test_class_presets_and_limits() -> None:
    c = Coherence.of("C")
    assert (c.omega_p, c.p, c.a) == (3.0, 1.3, 1.0)
    assert c(1.0, B) == pytest.approx((1 + (B / 3.0) ** 2) ** -1.3, rel=1e-14)
    om = np.linspace(0.0, 20.0, 201)
    values = c(om, B)
    assert values[0] == 1.0 and np.all(np.diff(values) < 0)  # alike for long waves only
    assert np.all(Coherence.of("F")(om, B) == 0) and np.all(Coherence.of("independent")(om, B) == 0)
    assert np.all(Coherence.of("identical")(om, B) == 1)
    hw = Coherence.of("concrete_highway")
    assert (hw.omega_p, hw.p, hw.a) == (0.96, 0.47, 0.96)
    with pytest.raises(ParameterError, match="coherence must be"):
        Coherence.of("gravel")
    with pytest.raises(ParameterError, match=r"coherence\.track_width"):
        c(1.0, 0.0)


@pytest.mark.parametrize("name", ["B", "D", "concrete_highway"])
def test_realisations_reach_the_models_coherence(name: str) -> None:
    """scipy's magnitude-squared coherence of the two tracks against coh^2.

    4096-point segments of a 5 km road give about 195 (half-overlapping) segments:
    the estimator's standard deviation is about sqrt(2 / n) coh (1 - coh^2) <= 0.04,
    so the mean absolute error over the band 0.3-6 rad/m stays below 0.03.
    """
    c = Coherence.of(name)
    x, left, right = two_track_heights(Road.iso("C", length=5000.0), c, B)
    f, msc = msc_estimate(left, right, fs=1.0 / (x[1] - x[0]), nperseg=4096)
    om = 2 * np.pi * f
    band = (om > 0.3) & (om < 6.0)
    assert np.abs(msc[band] - c(om[band], B) ** 2).mean() < 0.03


def test_the_limits_realise_identical_and_independent_tracks() -> None:
    road = Road.iso("B", length=2000.0, seed=4)
    _, left, right = two_track_heights(road, Coherence.of("identical"), B)
    np.testing.assert_array_equal(left, right)
    x, left, right = two_track_heights(road, Coherence.of("independent"), B)
    f, msc = msc_estimate(left, right, fs=1.0 / (x[1] - x[0]), nperseg=2048)
    om = 2 * np.pi * f
    band = (om > 0.3) & (om < 6.0)
    # an estimate of a zero coherence is biased by about 1 / n_segments (~0.01)
    assert msc[band].mean() < 0.03


def test_the_left_track_has_the_roads_variance_exactly() -> None:
    """Parseval on the periodic realisation: var = sum A_k^2 / 2 of the road's harmonics."""
    road = Road.iso("D", length=500.0, seed=2)
    _, left, _ = two_track_heights(road, Coherence.of("C"), B)
    _, amp = harmonics(road, 3.6, 0.0)
    assert np.mean(left**2) == pytest.approx(0.5 * np.sum(amp**2), rel=1e-10)
    assert math.isclose(np.mean(left), 0.0, abs_tol=1e-15)
