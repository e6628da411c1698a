"""Every parameter has a plausible range, checked on construction (issue 11, bug 7),
by the one field schema (:mod:`quartercar.parameters.schema`)."""

from __future__ import annotations

import re

import pytest

from quartercar.errors import ParameterError, SimulationDivergedError
from quartercar.parameters import Settings, paper_case
from quartercar.parameters.core import FRICTION_MAX_FRACTION, SPRING_TERM_MAX, Study
from quartercar.parameters.schema import FIELDS, check

#: The bounded number fields, by path.
BOUNDED = sorted(
    p for p, f in FIELDS.items() if f.kind == "number" and f.high is not None and f.low is not None
)


def _with(path: str, value: object) -> object:
    """What takes the value at ``path``: a case's field through :meth:`Params.updated`
    (so the dataclasses check it), the settings, or the schema itself."""
    table, _, key = path.partition(".")
    if table in ("vehicle", "nonlinear", "road", "study"):
        return paper_case().updated({path: value})
    if table == "settings":
        return Settings(**{key: value})
    return check(path, value)


@pytest.mark.parametrize("path", BOUNDED)
def test_values_beyond_the_range_are_refused_by_name(path: str) -> None:
    f = FIELDS[path]
    with pytest.raises(ParameterError, match=re.escape(path)) as info:
        _with(path, 2 * f.high if f.high > 0 else f.high + 1)
    assert info.value.path == path
    if f.low > 0:
        with pytest.raises(ParameterError, match=re.escape(path)):
            _with(path, f.low / 2)


@pytest.mark.parametrize("path", BOUNDED)
def test_values_at_the_bounds_are_accepted(path: str) -> None:
    """The range is inclusive: both ends are plausible values, not typos."""
    f = FIELDS[path]
    for value in (f.low, f.high):
        if value == 0 and f.positive:
            continue
        if path == "vehicle.m1" and value < 1.0 / FRICTION_MAX_FRACTION:
            continue
        try:
            _with(path, value)
        except ParameterError as exc:  # only a check across fields may refuse it
            assert exc.path != path or "plausible range" not in str(exc), (path, value)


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
    assert base.updated({"nonlinear.friction": limit}).nonlinear.friction == limit
    with pytest.raises(ParameterError, match=re.escape("nonlinear.friction")) as info:
        base.updated({"nonlinear.friction": 1.01 * limit})
    assert info.value.path == "nonlinear.friction"


def test_friction_option_is_checked_and_the_dt_advice_stays_sane() -> None:
    from quartercar.parameters import Road
    from quartercar.response import simulate

    base = paper_case()
    limit = FRICTION_MAX_FRACTION * base.vehicle.m1 * base.vehicle.g
    road = Road.iso("B", length=200.0)
    with pytest.raises(ParameterError, match=re.escape("friction = 1e+12 N exceeds")):
        base.updated({"nonlinear.friction": 1e12})
    stiff = base.updated({"nonlinear.friction": limit})
    try:  # the stiffest friction allowed: the advised step must be a usable one
        simulate(stiff, road, 60.0, 0.3)
    except SimulationDivergedError as exc:
        advised = float(re.search(r"dt <= ([0-9.e+-]+) s", str(exc)).group(1))
        assert advised >= 1e-4
        simulate(stiff, road, 60.0, 0.3, settings=Settings(dt=advised))


def test_speed_is_bounded() -> None:
    high = FIELDS["study.speeds_kmh"].high
    Study(speeds_kmh=(high,))
    with pytest.raises(ParameterError, match="outside its plausible range"):
        Study(speeds_kmh=(30000.0,))
