"""ISO 8608 classification: the PSD fits against profiles of known spectrum, the
class bounds against the standard's table, and the Welch scaling against a
periodogram and a sine of known amplitude."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from quartercar.errors import ParameterError
from quartercar.parameters.core import Road
from quartercar.road.classify import (
    class_bounds,
    classify,
    iso_class,
    profile_psd,
)
from quartercar.road.profiles import random_profile
from quartercar.road.readers import ProfileData

# The estimator's stated error (module docstring of quartercar.road.classify)
# for a 1 km profile sampled every 0.1 m: |log(sd0 / true)| <= 0.2, |w - true| <= 0.15.
SD0_LOG_TOL = 0.2
W_TOL = 0.15


def gaussian_profile(sd0: float, w: float, length: float, dx: float, seed: int) -> ProfileData:
    """A Gaussian random profile with one-sided PSD ``sd0 Omega^-w`` (inverse FFT).

    Each harmonic ``k`` at ``Omega_k = 2 pi k / L`` has independent normal real
    and imaginary parts with ``E|A_k|^2 = 2 S_d(Omega_k) dOmega``.
    """
    n = round(length / dx)
    rng = np.random.default_rng(seed)
    k = np.arange(n // 2 + 1)
    d_om = 2 * math.pi / length
    psd = np.zeros(k.size)
    psd[1:] = sd0 * (k[1:] * d_om) ** (-w)
    amp = np.sqrt(2 * psd * d_om)
    z = (rng.standard_normal(k.size) + 1j * rng.standard_normal(k.size)) / math.sqrt(2)
    coef = 0.5 * n * amp * z
    coef[-1] = coef[-1].real
    h = np.fft.irfft(coef, n)
    return ProfileData(dx * np.arange(n), h, dx, f"w={w}, seed {seed}")


@pytest.mark.parametrize("w", [1.5, 2.0, 2.5])
def test_known_spectrum_comes_back_within_the_stated_error(w):
    sd0 = 16e-6
    inside = 0
    for seed in range(6):
        res = classify(gaussian_profile(sd0, w, 1000.0, 0.1, seed))
        assert abs(math.log(res.fit.sd0 / sd0)) <= SD0_LOG_TOL
        assert abs(res.fit.waviness - w) <= W_TOL
        lo, hi = res.fit.sd0_ci
        inside += lo <= sd0 <= hi and res.fit.waviness_ci[0] <= w <= res.fit.waviness_ci[1]
        if w == 2.0:
            assert abs(math.log(res.sd0 / sd0)) <= SD0_LOG_TOL
    assert inside >= 3  # 95 % intervals; about 85 % cover both in trials


def test_longer_profiles_estimate_closer():
    errs = {}
    for length in (500.0, 4000.0):
        e = [
            math.log(classify(gaussian_profile(4e-6, 2.5, length, 0.1, s)).fit.sd0 / 4e-6)
            for s in range(4)
        ]
        errs[length] = math.sqrt(np.mean(np.square(e)))
    assert errs[4000.0] < errs[500.0]


def test_package_realisation_with_w2():
    for seed in range(3):
        prof = random_profile(Road.iso("D", length=1000.0, seed=seed), 72.0, 0.0)
        res = classify(prof)
        assert abs(math.log(res.sd0 / 64e-6)) <= SD0_LOG_TOL
        assert res.iso_class == "D"
        assert abs(res.fit.waviness - 2.0) <= W_TOL


# ISO 8608 table of S_d(Omega0) at Omega0 = 1 rad/m, in 1e-6 m^3/rad:
# A <= 2 < B <= 8 < C <= 32 < D <= 128 < E <= 512 < F <= 2048 < G <= 8192 < H
ISO_UPPER = {"A": 2.0, "B": 8.0, "C": 32.0, "D": 128.0, "E": 512.0, "F": 2048.0, "G": 8192.0}


def test_class_boundaries_where_iso_puts_them():
    letters = "ABCDEFGH"
    for i, (letter, upper) in enumerate(ISO_UPPER.items()):
        u = upper * 1e-6
        assert iso_class(u) == letter
        assert iso_class(u * (1 - 1e-9)) == letter
        assert iso_class(u * (1 + 1e-9)) == letters[i + 1]
    assert iso_class(8e-6) == "B" and iso_class(8.0000001e-6) == "C"
    assert iso_class(32e-6) == "C" and iso_class(32.000001e-6) == "D"
    assert iso_class(1e-9) == "A" and iso_class(1.0) == "H"
    bounds = class_bounds()
    assert bounds["C"] == pytest.approx((8e-6, 32e-6), rel=1e-15)
    for letter in "BCDEFG":  # each class a factor 4 wide
        lo, hi = bounds[letter]
        assert hi / lo == pytest.approx(4.0, rel=1e-15)
    with pytest.raises(ParameterError):
        iso_class(0.0)


def test_welch_scaling_of_a_sine():
    dx, length, amp = 0.05, 2048 * 0.05 * 16, 0.003
    x = dx * np.arange(round(length / dx))
    n0 = 0.5  # cycles/m, on a Welch bin
    h = amp * np.sin(2 * math.pi * n0 * x)
    psd = profile_psd(ProfileData(x, h, dx, "sine"))
    dn = psd.n[1] - psd.n[0]
    near = np.abs(psd.n - n0) < 4 * dn
    # the variance amp^2 / 2 is the integral of the PSD around the line
    assert np.sum(psd.g[near]) * dn == pytest.approx(amp**2 / 2, rel=1e-3)
    assert np.sum(psd.s[near]) * (2 * math.pi * dn) == pytest.approx(amp**2 / 2, rel=1e-3)
    assert np.allclose(psd.omega, 2 * math.pi * psd.n) and np.allclose(psd.s, psd.g / (2 * math.pi))


def test_welch_agrees_with_the_periodogram():
    prof = gaussian_profile(16e-6, 2.0, 2000.0, 0.1, seed=11)
    h = prof.height - prof.height.mean()
    n_pts, dx = h.size, prof.spacing
    per = 2 * np.abs(np.fft.rfft(h)) ** 2 * dx / n_pts  # one-sided periodogram [m^3]
    per[[0, -1]] /= 2  # zero and Nyquist (n even) bins are not doubled
    f = np.fft.rfftfreq(n_pts, dx)
    df = f[1]
    # Parseval: the periodogram integrates to the variance
    assert np.sum(per) * df == pytest.approx(np.var(h), rel=1e-9)
    psd = profile_psd(prof)
    edges = np.geomspace(0.05, 2.5, 9)
    for a, b in itertools.pairwise(edges):
        p_band = np.mean(per[(f >= a) & (f < b)])
        w_band = np.mean(psd.g[(psd.n >= a) & (psd.n < b)])
        assert w_band == pytest.approx(p_band, rel=0.25)


def test_result_dict_and_units():
    res = classify(gaussian_profile(64e-6, 2.0, 450.0, 0.1, seed=2))
    d = res.to_dict()
    assert {"sd0", "iso_class", "fit", "iri", "segments"} <= set(d)
    assert set(d["fit"]) >= {"sd0", "waviness", "sd0_ci", "waviness_ci"}
    assert [(s["start"], s["end"]) for s in d["segments"]] == [
        (0.0, 100.0),
        (100.0, 200.0),
        (200.0, 300.0),
        (300.0, pytest.approx(449.9)),
    ]
    assert all(s["iso_class"] in "ABCDEFGH" and s["iri"] > 0 for s in d["segments"])
    units = res.units()
    assert units["sd0"] == "m^3/rad" and units["iri"] == "m/km" and units["segments.start"] == "m"
    assert res.fit.sd0_ci[0] < res.fit.sd0 < res.fit.sd0_ci[1]
    assert res.fit.level == 0.95
    with pytest.raises(AttributeError):
        res.sd0 = 1.0  # frozen


def test_too_short_or_flat_profile_is_refused():
    with pytest.raises(ParameterError, match="third-octave"):
        classify(gaussian_profile(16e-6, 2.0, 6.0, 0.5, seed=0))
    flat = ProfileData(0.1 * np.arange(2000), np.zeros(2000), 0.1, "flat")
    with pytest.raises(ParameterError, match="no roughness"):
        classify(flat)


def test_segments_follow_a_change_of_road():
    good = gaussian_profile(4e-6, 2.0, 600.0, 0.1, seed=21)  # class B
    bad = gaussian_profile(256e-6, 2.0, 600.0, 0.1, seed=22)  # class E
    h = np.concatenate([good.height, bad.height + good.height[-1] - bad.height[0]])
    res = classify(ProfileData(0.1 * np.arange(h.size), h, 0.1, "B then E"))
    classes = [s.iso_class for s in res.segments]
    assert len(classes) == 11  # 1199.9 m: the last segment is 1000-1199.9 m
    assert classes[:6] == ["B"] * 6 and classes[6:] == ["E"] * 5
    # the IRI scales with the amplitude: sqrt(256 / 4) = 8 times rougher
    ratio = np.mean([s.iri for s in res.segments[7:]]) / np.mean([s.iri for s in res.segments[:5]])
    assert ratio == pytest.approx(8.0, rel=0.2)


def test_plot():
    res = classify(gaussian_profile(16e-6, 2.0, 300.0, 0.1, seed=3))
    fig = res.plot()
    assert len(fig.axes) == 3
