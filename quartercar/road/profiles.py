r"""Road realisations: random profiles from the ISO 8608 PSD, and measured ones.

Random profile (docs/model.md, paper section 5)
------------------------------------------------------
A profile periodic over its length ``L`` is the sum of harmonics at
``Omega_k = k dOmega``, ``dOmega = 2 pi / L``:

.. math::

    h(x) = \sum_k A_k \cos(\Omega_k x + \varphi_k), \qquad
    A_k = \sqrt{2\, |H_f(\Omega_k)|^2 S_d(\Omega_k)\, \Delta\Omega_k},

with the one-sided spatial PSD ``S_d``, the tyre's fixed-footprint filter
``|H_f|^2`` (:func:`quartercar.road.spectrum.tyre_filter`), and ``dOmega_k`` the part
of the bin ``[Omega_k - dOmega/2, Omega_k + dOmega/2]`` inside the band
:func:`quartercar.road.spectrum.spatial_band` (wavelength and frequency limits, so the
band depends on the speed when ``band_hz`` is the tighter limit). The phases
``phi_k`` are uniform on ``[0, 2 pi)`` from ``numpy.random.default_rng(seed)``,
drawn for ``k = 1, 2, ...`` in order, so a seed gives the same road at every
speed (only the band edge moves). The height variance is ``sum A_k^2 / 2``,
the midpoint rule for the band integral of the filtered PSD.

The integrator needs ``h`` and ``h'`` on a uniform grid of spacing
``v dt / 2`` (:meth:`RoadProfile.samples`). When that spacing divides the
period (``L / (v dt / 2)`` an integer, as for round speeds, steps and
lengths), one inverse real FFT straight onto the grid gives both exactly
(``h'`` from ``i Omega_k`` times the coefficients): the realisation is the
Fourier series itself. Otherwise, and for heights at arbitrary distances
(:meth:`RoadProfile.height`), the sum is evaluated by an inverse FFT on a
uniform grid with at least :data:`POINTS_PER_WAVELENGTH` points per shortest
wavelength in the band and approximated by a periodic cubic spline (computed
by FFT, see :func:`_periodic_spline`, built on first use), so that
``zeta(t) = h(v t)`` and ``zeta'(t) = v h'(v t)`` are smooth at any time.
The two differ by the spline's interpolation error (at most 2e-6 of a
sigma on the paper case, far below its statistical error).

Measured profile
----------------
:meth:`RoadProfile.from_csv` reads ``distance, height`` rows and
:meth:`RoadProfile.from_file` also OpenCRG files, through
:mod:`quartercar.road.readers` (checks, units, and resampling of a
non-uniform grid onto a uniform one). The heights are taken relative to their
mean and interpolated by a not-a-knot cubic spline;
the profile is not periodic, so a simulation must fit within it. It is used
as given: no tyre filter is applied (a measured profile is taken to be the
road under the tyre).

Before its first sample a measured profile has a *flat lead-in* at its first
height ``h(x_0)`` (zero slope): :meth:`RoadProfile.samples` at negative times
gives ``[h(x_0), 0]``. A simulation starts on it at the static equilibrium
raised by ``h(x_0)`` and settles there, so the statistics cover the whole
profile (docs/roads.md).

Integrator samples
------------------
:meth:`RoadProfile.samples` gives ``[zeta, zeta']`` at ``t0 + j dt/2``,
``j = 0 .. 2 n``: the start, middle and end of every RK4 step (for a random
road by one inverse FFT onto that grid when ``v dt / 2`` divides its length,
see above). They are produced once per road and speed and shared by every
damping value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.fft import irfft

from quartercar.errors import ParameterError
from quartercar.parameters.core import Road
from quartercar.road.spectrum import _spatial_band, spatial_psd, tyre_filter
from quartercar.units import kmh_to_ms

#: Largest number of grid points of one random profile (memory guard).
MAX_PROFILE_POINTS = 50_000_000


#: Minimum number of grid points per shortest wavelength of a random profile.
POINTS_PER_WAVELENGTH = 10


@dataclass(frozen=True, eq=False)
class RoadProfile:
    """A road height profile ``h(x)`` [m] along the distance ``x`` [m].

    Attributes
    ----------
    spline : PeriodicCubic or scipy.interpolate.CubicSpline
        The cubic spline of the heights: periodic on uniform knots for random
        profiles, a not-a-knot ``CubicSpline`` for measured ones.
    start, length : float
        The profile covers ``[start, start + length]`` [m].
    periodic : bool
        Whether ``h`` repeats with period ``length`` (random profiles); a
        non-periodic profile (measured) cannot be evaluated outside its span.
    name : str
        A label for messages.
    """

    spline: Any
    start: float
    length: float
    periodic: bool
    name: str = "road"

    def height(self, x: np.ndarray) -> np.ndarray:
        """Height [m] at distances ``x`` [m]."""
        return self.spline(self._wrap(np.asarray(x, dtype=float)))

    def slope(self, x: np.ndarray) -> np.ndarray:
        """Slope ``dh/dx`` [-] at distances ``x`` [m]."""
        return self.spline(self._wrap(np.asarray(x, dtype=float)), 1)

    def _wrap(self, x: np.ndarray) -> np.ndarray:
        if self.periodic:
            return self.start + np.mod(x - self.start, self.length)
        lo, hi = self.start, self.start + self.length
        if x.size and (x.min() < lo - 1e-9 or x.max() > hi + 1e-9):
            raise ParameterError(
                f"the simulation needs the profile {self.name!r} on "
                f"[{x.min():.6g}, {x.max():.6g}] m, but it covers only [{lo:.6g}, {hi:.6g}] m; "
                "use a shorter length, a shorter settling time, or a longer profile"
            )
        return np.clip(x, lo, hi)

    def samples(self, speed_kmh: float, dt: float, n_steps: int, t0: float = 0.0) -> np.ndarray:
        """``[zeta, zeta']`` at ``t0 + j dt/2``, ``j = 0 .. 2 n_steps``.

        Parameters
        ----------
        speed_kmh : float
            Vehicle speed [km/h]; the wheel is at ``x = start + v t`` (``v`` in m/s).
        dt : float
            Integrator step [s].
        n_steps : int
            Number of steps.
        t0 : float
            Start time [s]. Negative times are allowed: a periodic road
            wraps, a measured profile is then on its flat lead-in at its
            first height (zero slope).

        Returns
        -------
        numpy.ndarray
            Shape ``(2 n_steps + 1, 2)``, C order: ``zeta`` [m] and ``zeta'``
            [m/s].
        """
        return self._samples(kmh_to_ms(speed_kmh), dt, n_steps, t0)

    def _samples(self, speed: float, dt: float, n_steps: int, t0: float = 0.0) -> np.ndarray:
        """:meth:`samples` at ``speed`` [m/s]."""
        if isinstance(self.spline, PeriodicCubic) and self.spline.harmonics is not None:
            x0 = self.start + speed * t0
            exact = self.spline.on_grid(x0, 0.5 * speed * dt, 2 * n_steps + 1, speed)
            if exact is not None:
                return exact
        t = t0 + 0.5 * dt * np.arange(2 * n_steps + 1)
        out = np.empty((t.size, 2))
        if isinstance(self.spline, PeriodicCubic):  # wraps by itself
            out[:, 0], slope = self.spline.value_and_slope(self.start + speed * t)
            out[:, 1] = speed * slope
        else:  # t < 0: the flat lead-in at the first height (see the module docstring)
            x = self._wrap(self.start + speed * np.maximum(t, 0.0))
            out[:, 0] = self.spline(x)
            out[:, 1] = np.where(t < 0, 0.0, speed * self.spline(x, 1))
        return out

    @property
    def first_height(self) -> float:
        """Height [m] at the profile's start (the level of a measured profile's lead-in)."""
        return float(self.spline(np.array([self.start]))[0])

    @classmethod
    def from_csv(cls, path: str | Path, height_unit: str | None = None) -> RoadProfile:
        """Read a measured profile from a CSV file of ``distance [m], height`` rows.

        Parsing, checks and resampling are those of
        :func:`quartercar.road.readers.read_csv`.

        Parameters
        ----------
        path : str or Path
            The file.
        height_unit : {"m", "mm"}, optional
            Unit of the height column (None: the unit the header names, else m).

        Raises
        ------
        InputFileError
            If the file is missing or unreadable, a row does not hold two
            finite numbers, the distance is not strictly increasing, or there
            are fewer than 4 points. The message names the file and line.
        """
        from quartercar.road.readers import read_csv

        return cls.from_data(read_csv(path, height_unit))

    @classmethod
    def from_file(cls, path: str | Path, height_unit: str | None = None) -> RoadProfile:
        """Read a measured profile: OpenCRG for a ``.crg`` file, else CSV.

        See :func:`quartercar.road.readers.read_profile_data`; ``height_unit``
        (``"m"``, ``"mm"``, or None for the header's unit, else m) applies to
        CSV heights.
        """
        from quartercar.road.readers import read_profile_data

        return cls.from_data(read_profile_data(path, height_unit))

    @classmethod
    def from_data(cls, data: Any) -> RoadProfile:
        """A measured profile from a :class:`quartercar.road.readers.ProfileData`.

        The heights [m] are taken relative to their mean and interpolated by a
        not-a-knot cubic spline on the data's uniform grid [m].
        """
        from scipy.interpolate import CubicSpline  # only measured profiles need scipy

        x = np.asarray(data.distance, dtype=float)
        h = np.asarray(data.height, dtype=float)
        h = h - h.mean()
        return cls(CubicSpline(x, h), float(x[0]), float(x[-1] - x[0]), False, str(data.source))


def harmonics(road: Road, speed_kmh: float, contact_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Bin frequencies ``Omega_k`` [rad/m] and amplitudes ``A_k`` [m], ``k = 0, 1, ...``.

    ``A_0 = 0``; the amplitudes are those of the module docstring, zero
    outside the band at ``speed_kmh`` [km/h].
    """
    return _harmonics(road, kmh_to_ms(speed_kmh), contact_length)


def _harmonics(road: Road, speed: float, contact_length: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`harmonics` at ``speed`` [m/s]."""
    lo, hi = _spatial_band(road, speed)
    if not math.isfinite(hi):
        raise ParameterError(
            "a road realisation needs a finite upper limit: set road.wavelength_min > 0 "
            "or a finite road.band_hz"
        )
    d_om = 2 * math.pi / road.length
    k_max = math.ceil(hi / d_om + 0.5)
    if POINTS_PER_WAVELENGTH * k_max > MAX_PROFILE_POINTS:
        raise ParameterError(
            f"a realisation of road.length = {road.length:g} m would need "
            f"{POINTS_PER_WAVELENGTH * k_max:.3g} grid points (at most "
            f"{MAX_PROFILE_POINTS:.0e}); expected a shorter road or a longer road.wavelength_min"
        )
    k = np.arange(k_max + 1)
    om = k * d_om
    width = np.clip(np.minimum(om + 0.5 * d_om, hi) - np.maximum(om - 0.5 * d_om, lo), 0, None)
    width[0] = 0.0
    psd = np.zeros_like(om)
    psd[1:] = spatial_psd(om[1:], road.sd0, road.waviness) * tyre_filter(om[1:], contact_length)
    return om, np.sqrt(2 * psd * width)


def random_profile(road: Road, speed_kmh: float, contact_length: float) -> RoadProfile:
    """The seeded random profile of ``road`` at ``speed_kmh`` [km/h] (cached).

    ``contact_length`` [m] is the tyre's ``2 l_op`` (0: no enveloping filter).

    Parameters
    ----------
    road : Road
        Class or S_d(Omega0), waviness, band, length and seed.
    speed_kmh : float
        Vehicle speed [km/h] (sets the temporal band limit).
    contact_length : float
        Tyre contact length ``2 l_op`` [m] (0: no enveloping filter).
    """
    if not (isinstance(speed_kmh, (int, float)) and math.isfinite(speed_kmh) and speed_kmh > 0):
        raise ParameterError(
            f"speed_kmh must be a positive finite number [km/h], got {speed_kmh!r}"
        )
    return _random_profile(road, kmh_to_ms(float(speed_kmh)), float(contact_length))


@lru_cache(maxsize=16)
def _random_profile(road: Road, speed: float, contact_length: float) -> RoadProfile:
    """:func:`random_profile` at ``speed`` [m/s], unchecked."""
    amp = _harmonics(road, speed, contact_length)[1]
    spline = _harmonic_spline(road, amp)
    return RoadProfile(spline, 0.0, road.length, True, f"road {road.name}, seed {road.seed}")


def _harmonic_spline(road: Road, amp: np.ndarray) -> PeriodicCubic:
    """Periodic spline of ``sum_k amp_k cos(Omega_k x + phi_k)`` with the road's phases.

    Linear in ``amp``; the grid depends only on the number of harmonics.
    """
    k_max = amp.size - 1
    rng = np.random.default_rng(road.seed)
    phases = rng.uniform(0.0, 2 * math.pi, k_max)
    # grid: >= POINTS_PER_WAVELENGTH points per shortest wavelength in the band
    n = _fast_len(max(POINTS_PER_WAVELENGTH * k_max, 2 * k_max + 2))
    n += n % 2
    harm = np.zeros(k_max + 1, dtype=complex)
    harm[1:] = amp[1:] * np.exp(1j * phases)
    return PeriodicCubic.from_harmonics(harm, n, road.length)


#: Parameters :func:`profile_derivative` differentiates the random profile by.
PROFILE_DERIVATIVES = ("contact_length", "speed")


def amplitude_derivative(
    road: Road, speed_kmh: float, contact_length: float, wrt: str
) -> np.ndarray:
    """``dA_k / d(wrt)`` of :func:`harmonics` (analytic), per m or per m/s.

    At ``speed_kmh`` [km/h]; the derivative by ``"speed"`` is per m/s of ``v``.

    * ``"contact_length"``: the tyre filter, ``A_k = sqrt(2 S_d width_k)
      |sinc(Omega_k l_op)|``, ``l_op = contact_length / 2``;
    * ``"speed"``: the band edge, when ``band_hz`` sets it
      (``Omega_hi = 2 pi band_hz / v``): only the partial width of the bin
      holding ``Omega_hi`` changes, ``dA/dv = A / (2 width) dwidth/dv``.
      (A bin that enters or leaves the band at a bin boundary is a kink of
      ``A`` (``A ~ sqrt(width)``); there the derivative is one-sided.)
    """
    return _amplitude_derivative(road, kmh_to_ms(speed_kmh), contact_length, wrt)


def _amplitude_derivative(road: Road, speed: float, contact_length: float, wrt: str) -> np.ndarray:
    """:func:`amplitude_derivative` at ``speed`` [m/s]."""
    om, amp = _harmonics(road, speed, contact_length)
    out = np.zeros_like(amp)
    if wrt == "contact_length":
        x = 0.5 * om[1:] * contact_length
        with np.errstate(divide="ignore", invalid="ignore"):
            sinc = np.where(x > 1e-8, np.sin(x) / np.where(x > 1e-8, x, 1.0), 1.0)
            dsinc = np.where(
                x > 1e-8, (x * np.cos(x) - np.sin(x)) / np.where(x > 1e-8, x, 1.0) ** 2, 0.0
            )
        base = np.zeros_like(x)  # sqrt(2 S_d width) = A / |sinc|
        nz = np.abs(sinc) > 0
        base[nz] = amp[1:][nz] / np.abs(sinc[nz])
        out[1:] = base * np.sign(sinc) * dsinc * 0.5 * om[1:]
        return out
    if wrt == "speed":
        lo, hi = _spatial_band(road, speed)
        hi_wave = 2.0 * math.pi / road.wavelength_min if road.wavelength_min > 0 else math.inf
        if not hi < hi_wave:  # the wavelength limit sets the edge: no speed dependence
            return out
        d_om = 2 * math.pi / road.length
        inside = (om - 0.5 * d_om < hi) & (hi < om + 0.5 * d_om) & (om - 0.5 * d_om >= lo)
        width = np.clip(np.minimum(om + 0.5 * d_om, hi) - np.maximum(om - 0.5 * d_om, lo), 0, None)
        k = np.flatnonzero(inside & (width > 0))
        k = k[k > 0]
        out[k] = amp[k] / (2 * width[k]) * (-hi / speed)
        return out
    raise ParameterError(f"wrt must be one of {', '.join(PROFILE_DERIVATIVES)}, got {wrt!r}")


def profile_derivative(
    road: Road, speed_kmh: float, contact_length: float, wrt: str
) -> RoadProfile:
    """The derivative ``dh/d(wrt)`` of the random profile at fixed ``x``, as a profile.

    The profile is linear in the amplitudes ``A_k`` (same phases, same grid),
    so its derivative is the spline of the amplitudes' derivatives
    (:func:`amplitude_derivative`): exact for the realised (spline) road.
    ``wrt`` is ``"contact_length"`` (per m) or ``"speed"`` (per m/s, the band
    edge's motion only; ``zeta' = v h'`` is differentiated by the caller), at
    ``speed_kmh`` [km/h].
    """
    return _profile_derivative(road, kmh_to_ms(speed_kmh), contact_length, wrt)


def _profile_derivative(road: Road, speed: float, contact_length: float, wrt: str) -> RoadProfile:
    """:func:`profile_derivative` at ``speed`` [m/s]."""
    damp = _amplitude_derivative(road, speed, contact_length, wrt)
    spline = _harmonic_spline(road, damp)
    return RoadProfile(spline, 0.0, road.length, True, f"d/d{wrt} of road {road.name}")


def _periodic_spline(coef: np.ndarray, n: int, length: float) -> PeriodicCubic:
    """Periodic cubic spline through the inverse FFT of ``coef`` on ``n`` knots.

    The knot values are ``y = irfft(coef, n)``. A periodic cubic spline's
    second derivatives ``M`` solve the circulant system
    ``M[j-1] + 4 M[j] + M[j+1] = 6 (y[j+1] - 2 y[j] + y[j-1]) / h^2``, which
    is diagonal in the Fourier basis: ``M^_k = 6/h^2 (2 cos t_k - 2) /
    (4 + 2 cos t_k) y^_k``, ``t_k = 2 pi k / n``. So the spline costs two
    inverse FFTs instead of a banded solve; it is the same spline as
    ``CubicSpline(..., bc_type="periodic")`` (a test checks this).
    """
    h = length / n
    theta = 2 * math.pi * np.arange(coef.size) / n
    cos = np.cos(theta)
    both = np.stack([coef, coef * ((6.0 / h**2) * (2 * cos - 2) / (4 + 2 * cos))])
    y, m = irfft(both, n, axis=1)  # one batched inverse FFT for y and M
    y1, m1 = np.roll(y, -1), np.roll(m, -1)
    c = np.empty((4, n))
    c[0] = (m1 - m) / (6 * h)
    c[1] = 0.5 * m
    c[2] = (y1 - y) / h - h * (2 * m + m1) / 6
    c[3] = y
    return PeriodicCubic(np.linspace(0.0, length, n + 1), c)


def _fast_len(n: int) -> int:
    """The smallest ``2^a 3^b 5^c >= n`` (a length the FFT handles fast)."""
    best = 1 << max(0, (n - 1).bit_length())
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            m = p35
            while m < n:
                m *= 2
            best = min(best, m)
            p35 *= 3
        p5 *= 5
    return best


class PeriodicCubic:
    """A periodic cubic spline on uniform knots (piecewise polynomial).

    On ``[x_j, x_j + h)``: ``c[0] d^3 + c[1] d^2 + c[2] d + c[3]``,
    ``d = x - x_j``, the layout of ``scipy.interpolate.PPoly``; evaluation
    wraps periodically and finds the interval by index arithmetic (uniform
    knots), not a search.

    Parameters
    ----------
    x : numpy.ndarray
        ``n + 1`` uniform knots [m], first to last = one period.
    c : numpy.ndarray
        Shape ``(4, n)``: coefficients per interval.

    Attributes
    ----------
    harmonics : numpy.ndarray or None
        For a spline of a Fourier series (:meth:`from_harmonics`), its
        complex amplitudes ``a_k`` [m], ``h(x) = sum_k Re(a_k exp(i Omega_k
        x))``; then :meth:`on_grid` evaluates the series itself.
    """

    def __init__(self, x: np.ndarray, c: np.ndarray | None) -> None:
        self.x = np.asarray(x, dtype=float)
        self._c = None if c is None else np.asarray(c, dtype=float)
        self._h = (self.x[-1] - self.x[0]) / (self.x.size - 1)
        self.harmonics: np.ndarray | None = None

    @classmethod
    def from_harmonics(cls, harmonics: np.ndarray, n: int, length: float) -> PeriodicCubic:
        """The spline on ``n`` knots over ``length`` [m] of a Fourier series.

        ``harmonics[k]`` is the complex amplitude [m] at ``Omega_k = 2 pi k /
        length``; the spline's coefficients are computed on first use.
        """
        out = cls(np.linspace(0.0, length, n + 1), None)
        out.harmonics = np.asarray(harmonics, dtype=complex)
        return out

    @property
    def c(self) -> np.ndarray:
        """Coefficients, shape ``(4, n)`` (built from the harmonics on first use)."""
        if self._c is None:
            n = self.x.size - 1
            coef = np.zeros(n // 2 + 1, dtype=complex)
            coef[: self.harmonics.size] = 0.5 * n * self.harmonics
            self._c = _periodic_spline(coef, n, self.x[-1] - self.x[0]).c
        return self._c

    def on_grid(self, x0: float, dx: float, m: int, slope_factor: float = 1.0) -> np.ndarray | None:
        """Height and slope of the Fourier series at ``x0 + j dx``, ``j < m``, exactly.

        One inverse FFT onto the grid; possible when ``dx`` [m] divides the
        period into at least ``2 k_max + 2`` points. Returns an ``(m, 2)``
        array ``[h, slope_factor h']`` [m, -] (a factor ``v`` gives the time
        derivative ``zeta'``), or None (no harmonics, or ``dx`` does not
        divide the period: use the spline).
        """
        if self.harmonics is None:
            return None
        period = self.x[-1] - self.x[0]
        n = round(period / dx)
        k_max = self.harmonics.size - 1
        if n < 2 * k_max + 2 or abs(n * dx - period) > 1e-9 * period:
            return None
        om = (2 * math.pi / period) * np.arange(k_max + 1)
        # the two series side by side (axis 0), so that the FFT writes the
        # (m, 2) layout of the result itself, without a transposing copy
        coef = np.zeros((n // 2 + 1, 2), dtype=complex)
        coef[: k_max + 1, 0] = (0.5 * n) * self.harmonics * np.exp(1j * (om * (x0 % period)))
        coef[: k_max + 1, 1] = (1j * slope_factor) * om * coef[: k_max + 1, 0]
        one = irfft(coef, n, axis=0)  # one period from x0: h, h'
        if m <= n:
            return one[:m]
        out = np.empty((m, 2))
        for start in range(0, m, n):  # the periods the grid spans (not a loop per step)
            stop = min(start + n, m)
            out[start:stop] = one[: stop - start]
        return out

    def _locate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        period = self.x[-1] - self.x[0]
        r = np.mod(np.asarray(x, dtype=float) - self.x[0], period) / self._h
        i = np.minimum(r.astype(np.intp), self.c.shape[1] - 1)
        return i, (r - i) * self._h

    def value_and_slope(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Height and slope at ``x`` in one pass."""
        i, d = self._locate(x)
        c = self.c
        c0, c1, c2, c3 = c[0, i], c[1, i], c[2, i], c[3, i]
        return ((c0 * d + c1) * d + c2) * d + c3, (3 * c0 * d + 2 * c1) * d + c2

    def __call__(self, x: np.ndarray, nu: int = 0) -> np.ndarray:
        """Value (``nu = 0``) or first derivative (``nu = 1``) at ``x``."""
        value, slope = self.value_and_slope(x)
        if nu == 0:
            return value
        if nu == 1:
            return slope
        raise ParameterError(f"nu must be 0 or 1, got {nu!r}")
