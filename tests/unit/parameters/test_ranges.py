"""Every parameter has a plausible range, checked on construction (issue 11, bug 7)."""

from __future__ import annotations

import re
from dataclasses import replace

import pytest

from quartercar.errors import ParameterError, SimulationDivergedError
from quartercar.parameters import paper_case
from quartercar.parameters.core import (
    FRICTION_MAX_FRACTION,
    RANGES,
    SPEED_MAX_KMH,
    SPRING_TERM_MAX,
    Params,
    Study,
)


def _with(key: str, value: float) -> object:
    """The paper case with ``key`` (``table.name``) set to ``value``."""
    base = paper_case()
    table, _, name = key.partition(".")
    return replace(getattr(base, table), **{name: value})


@pytest.mark.parametrize("key", sorted(RANGES))
def test_values_beyond_the_range_are_refused_by_name(key: str) -> None:
    low, high, _ = RANGES[key]
    with pytest.raises(ParameterError, match=re.escape(key)):
        _with(key, 2 * high if high > 0 else high + 1)
    if low > 0:
        with pytest.raises(ParameterError, match=re.escape(key)):
            _with(key, low / 2)


def test_the_paper_case_lies_inside_every_range() -> None:
    base = paper_case()
    for key, (low, high, _) in RANGES.items():
        table, _, name = key.partition(".")
        assert low <= getattr(getattr(base, table), name) <= high, key


def test_issue_cases_are_refused() -> None:
    with pytest.raises(ParameterError, match=re.escape("vehicle.m1 = 1e+30 kg is outside")):
        _with("vehicle.m1", 1e30)
    with pytest.raises(ParameterError, match=re.escape("vehicle.k1 = 1e-09 N/m is outside")):
        _with("vehicle.k1", 1e-9)


@pytest.mark.parametrize("n", [2, 3, 4, 5])
def test_spring_terms_are_bounded(n: int) -> None:
    limit = SPRING_TERM_MAX / 0.1**n
    coeffs = [0.0, 0.0, 0.0, 0.0]
    coeffs[n - 2] = -limit  # the bound holds for either sign
    _with("nonlinear.spring_coeffs", tuple(coeffs))
    coeffs[n - 2] = 1.01 * limit
    with pytest.raises(ParameterError, match=rf"spring_coeffs\[{n - 2}\]"):
        _with("nonlinear.spring_coeffs", tuple(coeffs))


def test_friction_is_at_most_a_fraction_of_the_static_load() -> None:
    base = paper_case()
    limit = FRICTION_MAX_FRACTION * base.vehicle.m1 * base.vehicle.g
    Params(base.vehicle, replace(base.nonlinear, friction=limit))
    with pytest.raises(ParameterError, match=re.escape("nonlinear.friction")):
        Params(base.vehicle, replace(base.nonlinear, friction=1.01 * limit))


def test_friction_option_is_checked_and_the_dt_advice_stays_sane() -> None:
    from quartercar.parameters import Road
    from quartercar.response import simulate

    base = paper_case()
    limit = FRICTION_MAX_FRACTION * base.vehicle.m1 * base.vehicle.g
    road = Road.iso("B", length=200.0)
    with pytest.raises(ParameterError, match=re.escape("friction = 1e+12 N exceeds")):
        simulate(base, road, 60.0, 0.3, friction=1e12)
    try:  # the stiffest friction allowed: the advised step must be a usable one
        simulate(base, road, 60.0, 0.3, friction=limit)
    except SimulationDivergedError as exc:
        advised = float(re.search(r"dt <= ([0-9.e+-]+) s", str(exc)).group(1))
        assert advised >= 1e-4
        simulate(base, road, 60.0, 0.3, friction=limit, dt=advised)


def test_speed_is_bounded() -> None:
    Study(speeds_kmh=(SPEED_MAX_KMH,))
    with pytest.raises(ParameterError, match="outside the plausible range"):
        Study(speeds_kmh=(30000.0,))
