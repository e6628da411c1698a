"""Property-based tests (hypothesis)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from quartercar.errors import QuartercarError
from quartercar.parameters import Road, Study, Vehicle, params_from_dict
from quartercar.response.spectral import spectral_sigmas

FAST = settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)

vehicles = st.builds(
    Vehicle,
    m1=st.floats(100, 3000),
    m2=st.floats(10, 300),
    k1=st.floats(5e3, 3e5),
    k2=st.floats(5e4, 2e6),
    c2=st.floats(0, 2000),
    contact_length=st.floats(0, 0.5),
)


@FAST
@given(
    vehicle=vehicles,
    sd0=st.floats(1e-8, 1e-2),
    speed_kmh=st.floats(3.6, 216.0),
    gamma=st.floats(0.05, 2.0),
)
def test_valid_parameters_never_give_nan(
    vehicle: Vehicle, sd0: float, speed_kmh: float, gamma: float
) -> None:
    s = spectral_sigmas(vehicle, Road(sd0=sd0), speed_kmh, [gamma])
    assert np.all(np.isfinite(s)) and np.all(s > 0)


@FAST
@given(vehicle=vehicles, factor=st.floats(1e-3, 1e3), speed_kmh=st.floats(3.6, 216.0))
def test_sigma_scales_with_sqrt_sd0(vehicle: Vehicle, factor: float, speed_kmh: float) -> None:
    base = spectral_sigmas(vehicle, Road(sd0=1e-5), speed_kmh, [0.3])
    scaled = spectral_sigmas(vehicle, Road(sd0=1e-5 * factor), speed_kmh, [0.3])
    np.testing.assert_allclose(scaled, math.sqrt(factor) * base, rtol=1e-10)


#: Values that are not a positive finite number, by construction.
not_positive_number = st.one_of(
    st.none(),
    st.booleans(),
    st.text(max_size=5),
    st.lists(st.floats(), max_size=3),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
    st.just(math.nan),
    st.just(math.inf),
    st.floats(max_value=0.0, allow_nan=False),
    st.integers(max_value=0),
)
VEHICLE = {"m1": 578.0, "m2": 69.5, "k1": 4e4, "k2": 2e5, "c2": 150.0}
KNOWN = {
    "vehicle": ("m1", "m2", "k1", "k2", "c2", "contact_length", "g"),
    "road": (
        "class",
        "sd0",
        "waviness",
        "wavelength_min",
        "wavelength_max",
        "band_hz",
        "length",
        "seed",
    ),
}


@settings(max_examples=150, deadline=None)
@given(key=st.sampled_from(["m1", "m2", "k1", "k2", "g"]), value=not_positive_number)
def test_a_vehicle_value_that_is_not_positive_is_rejected_by_name(key: str, value) -> None:
    with pytest.raises(QuartercarError, match=rf"vehicle\.{key}"):
        params_from_dict({"vehicle": {**VEHICLE, key: value}})


@settings(max_examples=100, deadline=None)
@given(
    table=st.sampled_from(sorted(KNOWN)),
    key=st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=12),
)
def test_an_unknown_key_is_rejected_by_name(table: str, key: str) -> None:
    assume(key not in KNOWN[table])
    data = {"vehicle": dict(VEHICLE)}
    data.setdefault(table, {})[key] = 1.0
    with pytest.raises(QuartercarError, match=f"{key}"):
        params_from_dict(data)


@settings(max_examples=150, deadline=None)
@given(
    field=st.sampled_from(["gamma_step", "travel_limit"]),
    value=st.one_of(st.just(math.nan), st.floats(max_value=0.0, allow_nan=False)),
)
def test_a_study_value_that_is_not_positive_is_rejected_by_name(field: str, value: float) -> None:
    with pytest.raises(QuartercarError, match=field):
        Study(**{field: value})


@settings(max_examples=100, deadline=None)
@given(
    good=st.lists(st.floats(1.0, 200.0), max_size=3),
    bad=st.one_of(st.just(math.nan), st.just(math.inf), st.floats(max_value=0.0, allow_nan=False)),
)
def test_a_speed_that_is_not_positive_is_rejected(good: list, bad: float) -> None:
    with pytest.raises(QuartercarError, match="speeds_kmh"):
        Study(speeds_kmh=(*good, bad))


@settings(max_examples=100, deadline=None)
@given(lo=st.floats(0.01, 1.0), gap=st.floats(0.0, 0.5))
def test_an_empty_gamma_domain_is_rejected(lo: float, gap: float) -> None:
    with pytest.raises(QuartercarError, match="gamma_max"):
        Study(gamma_min=lo, gamma_max=lo - gap)
