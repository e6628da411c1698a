r"""Road excitation: ISO 8608 spectra, band limits and the tyre enveloping filter.

Conventions (docs/model.md). All spectra are **one-sided**:

* spatial PSD ``S_d(Omega) = sd0 (Omega / Omega0)^-w`` [m^3/rad] with
  ``Omega = 2 pi / L`` [rad/m], ``Omega0 = 1 rad/m``, such that the height
  variance is :math:`\int_0^\infty S_d(\Omega)\,d\Omega`;
* at speed ``v`` [m/s], ``omega = v Omega`` [rad/s] and the temporal PSD is
  ``S_zeta(omega) = S_d(omega / v) / v`` [m^2 s/rad], variance
  :math:`\int_0^\infty S_\zeta(\omega)\,d\omega`;
* the fixed-footprint tyre averages the profile over its contact patch of
  length ``2 l_op``: ``|H_f(Omega)| = |sin(Omega l_op) / (Omega l_op)|``; the
  filtered spectrum is ``|H_f|^2 S_d``;
* the analysis keeps wavelengths in ``[wavelength_min, wavelength_max]`` and
  frequencies up to ``band_hz``, both limits together.

The functions here accept numpy arrays or CasADi symbols, so the spectral
statistics (:mod:`quartercar.response.spectral`) and the road realisations
(:mod:`quartercar.road.profiles`) use one set of equations.
"""

from __future__ import annotations

import math
from typing import Any

import casadi as ca
import numpy as np

from quartercar.errors import ParameterError
from quartercar.parameters.core import Road
from quartercar.units import kmh_to_ms

#: Reference spatial angular frequency Omega0 [rad/m] of ISO 8608.
OMEGA0 = 1.0


def _is_symbolic(*xs: Any) -> bool:
    return any(isinstance(x, (ca.SX, ca.MX, ca.DM)) for x in xs)


def spatial_psd(big_omega: Any, sd0: Any, waviness: Any = 2.0) -> Any:
    """ISO 8608 spatial PSD ``S_d(Omega) = sd0 (Omega/Omega0)^-w`` [m^3/rad].

    Parameters
    ----------
    big_omega : array_like or casadi symbol
        Spatial angular frequency Omega [rad/m], positive.
    sd0 : float or casadi symbol
        ``S_d(Omega0)`` [m^3/rad].
    waviness : float or casadi symbol
        Exponent ``w`` [-].
    """
    if _is_symbolic(big_omega, sd0, waviness):
        return sd0 * (big_omega / OMEGA0) ** (-waviness)
    return sd0 * (np.asarray(big_omega, dtype=float) / OMEGA0) ** (-waviness)


def tyre_filter_gain(big_omega: Any, contact_length: Any) -> Any:
    """Gain ``H_f(Omega) = sin(Omega l_op) / (Omega l_op)`` of the fixed-footprint
    tyre [-], real and signed (``l_op = contact_length / 2``; 1 for a point contact).

    Parameters
    ----------
    big_omega : array_like or casadi symbol
        Spatial angular frequency Omega [rad/m].
    contact_length : float or casadi symbol
        Tyre contact length ``2 l_op`` [m].
    """
    if _is_symbolic(big_omega, contact_length):
        x = 0.5 * big_omega * contact_length
        small = ca.fabs(x) < 1e-4
        return ca.if_else(small, 1.0 - x**2 / 6.0, ca.sin(x) / ca.if_else(small, 1.0, x))
    x = 0.5 * np.asarray(big_omega, dtype=float) * contact_length
    return np.sinc(x / np.pi)  # numpy's sinc is sin(pi t)/(pi t)


def tyre_filter(big_omega: Any, contact_length: Any) -> Any:
    """Squared gain ``|H_f(Omega)|^2`` of the fixed-footprint tyre [-]
    (:func:`tyre_filter_gain`, squared).

    Parameters
    ----------
    big_omega : array_like or casadi symbol
        Spatial angular frequency Omega [rad/m].
    contact_length : float or casadi symbol
        Tyre contact length ``2 l_op`` [m].
    """
    return tyre_filter_gain(big_omega, contact_length) ** 2


def temporal_psd(
    omega: Any, speed_kmh: Any, sd0: Any, waviness: Any = 2.0, contact_length: Any = 0.0
) -> Any:
    """Temporal PSD of the tyre-filtered road height [m^2 s/rad], one-sided.

    ``S_zeta(omega) = |H_f(omega/v)|^2 S_d(omega/v) / v`` with ``v`` in m/s.

    Parameters
    ----------
    omega : array_like or casadi symbol
        Angular frequency [rad/s], positive.
    speed_kmh : float or casadi symbol
        Vehicle speed [km/h].
    sd0, waviness : float or casadi symbol
        ISO 8608 roughness [m^3/rad] and waviness [-].
    contact_length : float or casadi symbol
        Contact-patch length ``2 l_op`` [m].
    """
    return _temporal_psd(omega, kmh_to_ms(speed_kmh), sd0, waviness, contact_length)


def _temporal_psd(
    omega: Any, speed: Any, sd0: Any, waviness: Any = 2.0, contact_length: Any = 0.0
) -> Any:
    """:func:`temporal_psd` at ``speed`` [m/s]."""
    big_omega = omega / speed
    return spatial_psd(big_omega, sd0, waviness) * tyre_filter(big_omega, contact_length) / speed


def spatial_band(road: Road, speed_kmh: float) -> tuple[float, float]:
    """Band ``(Omega_lo, Omega_hi)`` [rad/m] kept at ``speed_kmh`` [km/h].

    Both the wavelength limits and the frequency limit ``band_hz`` apply.

    Parameters
    ----------
    road : Road
        The road (wavelength limits, band).
    speed_kmh : float
        Vehicle speed [km/h].
    """
    return _spatial_band(road, kmh_to_ms(speed_kmh))


def _spatial_band(road: Road, speed: float) -> tuple[float, float]:
    """:func:`spatial_band` at ``speed`` [m/s]."""
    lo = 2.0 * math.pi / road.wavelength_max if math.isfinite(road.wavelength_max) else 0.0
    hi = 2.0 * math.pi / road.wavelength_min if road.wavelength_min > 0 else math.inf
    hi = min(hi, 2.0 * math.pi * road.band_hz / speed)
    return lo, hi


def temporal_band(road: Road, speed_kmh: float) -> tuple[float, float]:
    """Band ``(omega_lo, omega_hi)`` [rad/s] kept at ``speed_kmh`` [km/h].

    Parameters
    ----------
    road : Road
        The road (wavelength limits, band).
    speed_kmh : float
        Vehicle speed [km/h].
    """
    return _temporal_band(road, kmh_to_ms(speed_kmh))


def _temporal_band(road: Road, speed: float) -> tuple[float, float]:
    """:func:`temporal_band` at ``speed`` [m/s]."""
    lo, hi = _spatial_band(road, speed)
    return speed * lo, speed * hi


def height_variance(road: Road, speed_kmh: float, contact_length: float = 0.0) -> float:
    """Variance [m^2] of the band-limited, tyre-filtered road height.

    The integral of the spatial PSD over :func:`spatial_band`, by adaptive
    quadrature in ``log Omega``. Used to check road realisations.

    Parameters
    ----------
    road : Road
        The road.
    speed_kmh : float
        Vehicle speed [km/h].
    contact_length : float
        Tyre contact length ``2 l_op`` [m] (0: no filter).
    """
    from scipy.integrate import quad

    lo, hi = spatial_band(road, speed_kmh)
    if lo <= 0 or not math.isfinite(hi):
        raise ParameterError("height_variance needs finite wavelength and frequency limits")

    def integrand(log_om: float) -> float:
        om = math.exp(log_om)
        return float(
            om * spatial_psd(om, road.sd0, road.waviness) * tyre_filter(om, contact_length)
        )

    val, _ = quad(integrand, math.log(lo), math.log(hi), limit=500, epsabs=0, epsrel=1e-10)
    return val
