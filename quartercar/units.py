"""One name, one unit: the unit table of every quantity quartercar reports, and
:class:`Result`, the base class of every result object (``to_dict()``,
``units()``, a readable ``repr``, ``plot()`` where a figure exists)."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

__all__ = ["KMH_PER_MS", "UNITS", "Result", "kmh_to_ms", "ms_to_kmh", "unit", "units_of"]

#: km/h in one m/s: public functions take speeds in km/h (``speed_kmh``), the
#: equations use m/s; these two functions are the only place the two meet.
KMH_PER_MS = 3.6

#: The unit of every reported quantity, by its key (SI; speeds in km/h).
UNITS: dict[str, str] = {
    # response statistics
    "sigma_a": "m/s^2",
    "sigma_F": "N",
    "sigma_uz": "m",
    "sigma": "m/s^2, N, m",
    "lift_off_fraction": "-",
    "min_tyre_force": "N",
    "dsigma_dgamma": "m/s^2, N, m",
    "gradient": "m/s^2, N, m (per unit gamma)",
    "feasible": "-",
    "travel_ok": "-",
    # shock metrics (ISO 2631-1 section 6.3) and time histories
    "vdv": "m/s^1.75",
    "mtvv": "m/s^2",
    "crest_factor": "-",
    "window_s": "s",
    "notes": "-",
    "decimate": "-",
    "t_s": "s",
    "zeta_m": "m",
    "z1_m": "m",
    "z2_m": "m",
    "travel_m": "m",
    "suspension_velocity_m_s": "m/s",
    "body_acceleration_m_s2": "m/s^2",
    "tyre_force_N": "N",
    # measured components
    "damper_scale": "-",
    "c_equivalent": "N s/m",
    # vehicle parameters (as design variables)
    "m1": "kg",
    "m2": "kg",
    "k1": "N/m",
    "k2": "N/m",
    "c2": "N s/m",
    "contact_length": "m",
    "damper_knee": "m/s",
    "damper_post_knee_ratio": "-",
    "compression_factor": "-",
    "rebound_factor": "-",
    # usage-profile design
    "objective": "%",
    "own_Qz": "%",
    "own_gamma": "-",
    "extra_mass": "kg",
    "probability": "-",
    "lift_off_probability": "-",
    "dJ_per_mm": "% per mm of r_zg",
    # damping and the optimum
    "gamma": "-",
    "gammas": "-",
    "gamma_grid": "-",
    "gamma_symmetric": "-",
    "gamma_min": "-",
    "gamma_max": "-",
    "gamma_step": "-",
    "c1": "N s/m",
    "c1kr": "N s/m",
    "c1_compression": "N s/m",
    "c1_rebound": "N s/m",
    "ratio": "-",
    "ratios": "-",
    "ratio_grid": "-",
    "kappa_c": "-",
    "kappa_r": "-",
    "Qz": "%",
    "Qz_grid": "%",
    "Qz_symmetric": "%",
    "qz": "%",
    "weights": "-",
    "travel_limit": "m",
    "travel_margin": "m",
    "omega01": "rad/s",
    "f01": "Hz",
    # conditions
    "speed_kmh": "km/h",
    "speeds_kmh": "km/h",
    "friction": "N",
    "sd0": "m^3/rad",
    "length": "m",
    "lengths": "m",
    "dt": "s",
    "settle": "s",
    "steps": "-",
    "wall_s": "s",
    # sensitivity
    "d_gamma_d": "1/unit of the parameter",
    "elasticity": "-",
    "theta": "SI unit of the parameter",
    # spread of the optimum
    "mean": "-",
    "std": "-",
    "ci_mean": "-",
    "interval": "-",
    "samples": "-",
}


def kmh_to_ms(speed_kmh: Any) -> Any:
    """A speed [km/h] in m/s (``speed_kmh / 3.6``; floats, arrays or CasADi symbols)."""
    return speed_kmh / KMH_PER_MS


def ms_to_kmh(speed_ms: Any) -> Any:
    """A speed [m/s] in km/h (``speed_ms * 3.6``; floats, arrays or CasADi symbols)."""
    return speed_ms * KMH_PER_MS


def unit(key: str) -> str | None:
    """The unit of ``key`` (``Qz_1``, ``Qz_2``, ... are Qz of a weight set, in %)."""
    if key in UNITS:
        return UNITS[key]
    if key.startswith("Qz_") and key[3:].isdigit():
        return "%"
    return None


def units_of(keys: Any) -> dict[str, str]:
    """The units of those ``keys`` that have one (:func:`unit`)."""
    return {k: u for k in keys if (u := unit(k)) is not None}


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as Python numbers and lists, recursively."""
    if isinstance(value, Result):
        return value.to_dict()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        name = getattr(value, "name", None)
        return name if isinstance(name, str) else _plain(dataclasses.asdict(value))
    return value


def _short(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, np.ndarray):
        return f"array{value.shape}"
    if isinstance(value, (list, tuple)) and len(value) > 4:
        return f"[{len(value)} items]"
    return repr(value)


class Result:
    """Base class of every result object (a frozen dataclass).

    ``to_dict()`` gives the JSON-ready fields (SI units, speeds in km/h),
    ``units()`` their units from :data:`UNITS`, ``repr`` a one-line summary
    and ``plot()`` the result's figure where it has one.
    """

    def _extra(self) -> dict[str, Any]:
        """Derived values added to :meth:`to_dict` (override)."""
        return {}

    def to_dict(self) -> dict[str, Any]:
        """The fields (and derived values) as a JSON-ready dict."""
        data = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}  # type: ignore[arg-type]
        data.update(self._extra())
        return _plain(data)

    def units(self) -> dict[str, str]:
        """The unit of each key of :meth:`to_dict` that carries one."""
        return units_of(self.to_dict())

    def __repr__(self) -> str:
        parts = [
            f"{f.name}={_short(getattr(self, f.name))}"
            for f in dataclasses.fields(self)  # type: ignore[arg-type]
            if f.repr
        ]
        return f"{type(self).__name__}({', '.join(parts)})"

    def plot(self, ax: Any = None) -> Any:
        """The result's figure; results without one say so."""
        raise NotImplementedError(f"{type(self).__name__} has no figure")
