"""Property-based tests (hypothesis)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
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
    speed=st.floats(1.0, 60.0),
    gamma=st.floats(0.05, 2.0),
)
def test_valid_parameters_never_give_nan(
    vehicle: Vehicle, sd0: float, speed: float, gamma: float
) -> None:
    s = spectral_sigmas(vehicle, Road(sd0=sd0), speed, [gamma])
    assert np.all(np.isfinite(s)) and np.all(s > 0)


@FAST
@given(vehicle=vehicles, factor=st.floats(1e-3, 1e3), speed=st.floats(1.0, 60.0))
def test_sigma_scales_with_sqrt_sd0(vehicle: Vehicle, factor: float, speed: float) -> None:
    base = spectral_sigmas(vehicle, Road(sd0=1e-5), speed, [0.3])
    scaled = spectral_sigmas(vehicle, Road(sd0=1e-5 * factor), speed, [0.3])
    np.testing.assert_allclose(scaled, math.sqrt(factor) * base, rtol=1e-10)


junk = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True),
    st.text(max_size=5),
    st.lists(st.floats(), max_size=5),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
)


@settings(max_examples=200, deadline=None)
@given(
    table=st.sampled_from(["vehicle", "nonlinear", "road", "study", "bogus"]),
    key=st.sampled_from(
        [
            "m1",
            "m2",
            "k1",
            "k2",
            "c2",
            "contact_length",
            "g",
            "friction",
            "spring_coeffs",
            "tyre_b3",
            "class",
            "sd0",
            "seed",
            "length",
            "speeds_kmh",
            "weights",
            "gamma_min",
            "gamma_step",
            "roads",
            "unknown",
        ]
    ),
    value=junk,
)
def test_invalid_files_always_raise_quartercar_errors(table: str, key: str, value) -> None:
    data = {table: {key: value}}
    if table == "vehicle":
        base = {"m1": 578.0, "m2": 69.5, "k1": 4e4, "k2": 2e5, "c2": 150.0}
        data = {"vehicle": {**base, key: value}}
    if table == "road" and key not in ("class", "sd0"):
        data = {"road": {"class": "C", key: value}}
    try:
        params_from_dict(data)
    except QuartercarError:
        pass  # the only acceptable failure


@settings(max_examples=100, deadline=None)
@given(
    kwargs=st.fixed_dictionaries(
        {},
        optional={
            "speeds_kmh": st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=3),
            "gamma_min": st.floats(allow_nan=True),
            "gamma_max": st.floats(allow_nan=True),
            "gamma_step": st.floats(allow_nan=True),
            "weights": st.lists(st.lists(st.floats(allow_nan=True), max_size=3), max_size=2),
            "travel_limit": st.floats(allow_nan=True),
        },
    )
)
def test_invalid_study_always_raises_quartercar_errors(kwargs: dict) -> None:
    try:
        Study(**kwargs)
    except QuartercarError:
        pass
