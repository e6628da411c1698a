"""Meta-test of the speed unit at the public surface: every public function or
method that takes a vehicle speed takes it in km/h, as ``speed_kmh`` (one speed)
or ``speeds_kmh`` (several). The m/s form lives only in private helpers
(leading underscore), and :func:`quartercar.units.kmh_to_ms` /
:func:`~quartercar.units.ms_to_kmh` are the one place the units meet.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from collections.abc import Callable, Iterator

import pytest

import quartercar
from quartercar.units import kmh_to_ms, ms_to_kmh

#: The names a speed may have at the public surface.
SPEED_NAMES = frozenset({"speed_kmh", "speeds_kmh"})

#: Names that mean a vehicle speed in some unit (checked in lower case).
SPEED_LIKE = frozenset(
    {"v", "u", "vel", "velocity", "velocities", "v_ms", "v_kmh", "kmh", "kph", "mps"}
)

#: Velocities that are not the vehicle's speed: suspension (damper) velocities
#: ``z1' - z2'`` in m/s, the natural unit of a damper characteristic.
NOT_VEHICLE_SPEEDS = frozenset(
    {
        "rms_velocity",  # models.tables.equivalent_damping: RMS damper velocity [m/s]
        "suspension_velocity",  # response.timedomain.trace.Trace: z1' - z2' [m/s]
    }
)

#: The converters themselves: ``ms_to_kmh`` takes m/s by definition.
CONVERTERS = frozenset({"quartercar.units.ms_to_kmh"})


def is_misnamed_speed(name: str) -> bool:
    """Whether a parameter named ``name`` is a vehicle speed not named ``speed(s)_kmh``."""
    low = name.lower()
    if name in SPEED_NAMES or low in NOT_VEHICLE_SPEEDS:
        return False
    return low in SPEED_LIKE or "speed" in low or "veloc" in low


def _modules() -> Iterator:
    for info in pkgutil.walk_packages(quartercar.__path__, "quartercar."):
        if info.name.rsplit(".", 1)[-1] == "__main__":
            continue
        yield importlib.import_module(info.name)
    yield quartercar


def _public_callables() -> dict[str, Callable]:
    """Every public function, class and public method defined in the package."""
    out: dict[str, Callable] = {}
    for mod in _modules():
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj):
                out[f"{mod.__name__}.{name}"] = obj
            elif inspect.isclass(obj):
                out[f"{mod.__name__}.{name}"] = obj
                for attr, member in vars(obj).items():
                    if attr.startswith("_"):
                        continue
                    if isinstance(member, (staticmethod, classmethod)):
                        member = member.__func__
                    if inspect.isfunction(member):
                        out[f"{mod.__name__}.{name}.{attr}"] = member
    return out


def _misnamed(qualname: str, obj: Callable) -> list[str]:
    if qualname in CONVERTERS:
        return []
    try:
        params = inspect.signature(obj).parameters
    except (TypeError, ValueError):  # builtins without a signature
        return []
    return [f"{qualname}({p})" for p in params if is_misnamed_speed(p)]


CALLABLES = _public_callables()


def test_the_walk_sees_the_speed_parameters() -> None:
    """The walk reaches the functions that take a speed (it cannot pass by seeing none)."""
    for name in (
        "quartercar.response.spectral.spectral_sigmas",
        "quartercar.response.spectral.spectral_params",
        "quartercar.road.profiles.random_profile",
        "quartercar.road.profiles.RoadProfile.samples",
        "quartercar.road.spectrum.spatial_band",
        "quartercar.road.iri.iri",
        "quartercar.optimize.sweep.sweep",
        "quartercar.response.timedomain.run.simulate",
    ):
        assert name in CALLABLES, name
        params = inspect.signature(CALLABLES[name]).parameters
        assert SPEED_NAMES & set(params), f"{name}{inspect.signature(CALLABLES[name])}"


@pytest.mark.parametrize(
    "name",
    ["v", "speed", "speeds", "speed_ms", "velocity", "v_ms", "speed_m_s", "V", "vehicle_speed"],
)
def test_the_rule_catches_a_speed_in_another_name(name: str) -> None:
    src = f"def spectral_sigmas(vehicle, road, {name}, gammas): ..."
    space: dict = {}
    exec(src, space)
    assert _misnamed("quartercar.x.spectral_sigmas", space["spectral_sigmas"])


@pytest.mark.parametrize("name", ["speed_kmh", "speeds_kmh", "vehicle", "rms_velocity", "gammas"])
def test_the_rule_passes_the_allowed_names(name: str) -> None:
    assert not is_misnamed_speed(name)


def test_every_public_speed_is_in_kmh() -> None:
    bad = [m for q, obj in sorted(CALLABLES.items()) for m in _misnamed(q, obj)]
    assert not bad, (
        "public functions must take a vehicle speed as speed_kmh / speeds_kmh [km/h] "
        f"(m/s only in private helpers): {', '.join(bad)}"
    )


@pytest.mark.parametrize("speed_kmh", [0.0, 3.6, 36.0, 60.0, 123.4])
def test_the_conversion_is_1000_m_per_3600_s(speed_kmh: float) -> None:
    assert kmh_to_ms(speed_kmh) == pytest.approx(speed_kmh * 1000.0 / 3600.0, rel=1e-15)
    assert ms_to_kmh(kmh_to_ms(speed_kmh)) == pytest.approx(speed_kmh, rel=1e-15)
