r"""ISO 8608 classification and IRI of a road profile.

Spectrum
--------
:func:`profile_psd` estimates the one-sided displacement PSD by Welch's method
(:func:`scipy.signal.welch`): Hann-windowed segments of :func:`segment_points`
samples, overlapping by half, each with its linear trend removed. Reported per
cycle/m, ``G_d(n)`` [m^3], and per rad/m, ``S_d(Omega) = G_d(n) / (2 pi)``
[m^3/rad] with ``Omega = 2 pi n``, so that the height variance is
``int G_d dn = int S_d dOmega``.

Fits
----
The Welch estimate is averaged in third-octave bands (centres ``2^(j/3)``
cycles/m, each band's value at the geometric mean of its bins' ``n``) over the
fit band: the ISO 8608 range ``n = 0.011 .. 2.83`` cycles/m, narrowed to what
the profile resolves (from :data:`LOWEST_BIN` Welch bins up, as the lowest bins
are biased by the window and the trend removal, to half the Nyquist
frequency). A straight line is fitted to ``log S_d`` against ``log Omega`` by
least squares:

* **ISO fit**, waviness fixed at ``w = 2``: ``log S_d(Omega0)`` is the mean of
  ``log S_d + 2 log(Omega / Omega0)``, ``Omega0 = 1 rad/m``; its class letter
  follows the ISO 8608 bounds (:func:`iso_class`);
* **free fit**: intercept and slope give ``S_d(Omega0)`` and ``w``, with
  confidence intervals (default 95 %) from the regression's standard errors
  and Student's t with ``bands - 2`` degrees of freedom (the ``S_d(Omega0)``
  interval is that of its logarithm, mapped back).

The log of an average of a few Welch bins is biased low (the log of a scaled
chi-square variable); each band's log is corrected by ``log(nu/2) - psi(nu/2)``
with ``nu`` the band's equivalent degrees of freedom (two per segment and bin,
times 0.9 for the half overlap of Hann windows).

Accuracy
--------
On Gaussian profiles generated with a known ``(S_d(Omega0), w)``, 1 km long
and sampled every 0.1 m, the free fit's ``log S_d(Omega0)`` has an rms error
of 0.06 (about 6 %) and ``w`` one of 0.04, for ``w`` from 1.5 to 2.5 (40
realisations each; largest errors 0.16 and 0.11). The stated error of the
estimator for such a profile is three rms errors: ``S_d(Omega0)`` within a
factor ``exp(0.2)`` and ``w`` within 0.15. The error shrinks roughly as the
inverse square root of the length (4 km: 0.03 and 0.024; 300 m: 0.12 and
0.07). The 95 % intervals are those of an ordinary regression, which treats
the band values as independent; they held the true value in about 80-90 % of
the trials, so read them as somewhat optimistic. The ``w = 2`` level equals the
free fit's only when ``w = 2``; otherwise it is the ISO convention's value,
which depends on the fit band.

Segments
--------
The profile is also cut into consecutive segments of ``segment_length``
(100 m by default; the remainder joins the last segment), each with its own
ISO fit and class and its IRI (the mean of the whole run's rectified slope,
:func:`quartercar.road.iri.rectified_slope`, over the segment's steps, so the
car is not restarted at each segment).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from quartercar.errors import ParameterError
from quartercar.parameters.core import ISO_CLASSES
from quartercar.results import Result, text_table
from quartercar.road.iri import rectified_slope
from quartercar.road.readers import uniform_samples
from quartercar.road.spectrum import OMEGA0

__all__ = [
    "ISO_BAND",
    "LOWEST_BIN",
    "Classification",
    "FreeFit",
    "ProfilePSD",
    "Segment",
    "class_bounds",
    "classify",
    "fit_psd",
    "iso_class",
    "profile_psd",
    "segment_points",
]

#: The ISO 8608 range of spatial frequency for the fit [cycles/m].
ISO_BAND = (0.011, 2.83)

#: The lowest Welch bin (counting the zero frequency as 0) used in a fit.
LOWEST_BIN = 4

#: Fewest third-octave bands in a fit.
MIN_BANDS = 3


@dataclass(frozen=True, eq=False)
class ProfilePSD:
    """A Welch estimate of a profile's one-sided displacement PSD.

    Attributes
    ----------
    n : numpy.ndarray
        Spatial frequency [cycles/m], from 0 to the Nyquist frequency.
    g : numpy.ndarray
        ``G_d(n)`` [m^3] (m^2 per cycle/m).
    segment_length : float
        Length of one Welch segment [m]; the bin width is its inverse.
    segments : int
        Number of Welch segments averaged [-].
    """

    n: np.ndarray
    g: np.ndarray
    segment_length: float
    segments: int

    @property
    def omega(self) -> np.ndarray:
        """Spatial angular frequency ``Omega = 2 pi n`` [rad/m]."""
        return 2 * math.pi * self.n

    @property
    def s(self) -> np.ndarray:
        """``S_d(Omega) = G_d(n) / (2 pi)`` [m^3/rad]."""
        return self.g / (2 * math.pi)

    @property
    def dof(self) -> float:
        """Equivalent degrees of freedom of one bin [-] (Hann, half overlap)."""
        return 2.0 * self.segments * (0.9 if self.segments > 1 else 1.0)


def segment_points(n_points: int, spacing: float) -> int:
    """Samples per Welch segment [-].

    A quarter of the profile, but no longer than needed to put the
    :data:`LOWEST_BIN`-th bin at the ISO band's lower end (about 364 m).
    """
    longest = math.ceil(LOWEST_BIN / (ISO_BAND[0] * spacing))
    return max(8, min(n_points // 4, longest))


def profile_psd(profile: Any, nperseg: int | None = None) -> ProfilePSD:
    """Welch estimate of the displacement PSD of a profile.

    Parameters
    ----------
    profile : RoadProfile or ProfileData
        The profile (:func:`uniform_samples`).
    nperseg : int, optional
        Samples per segment; default :func:`segment_points`.

    Returns
    -------
    ProfilePSD
        ``G_d(n)`` [m^3] on ``n`` [cycles/m]; ``.s`` gives ``S_d(Omega)``
        [m^3/rad] on ``.omega`` [rad/m].
    """
    _, h, dx = uniform_samples(profile)
    return _welch(h, dx, nperseg, _source(profile))


def _source(profile: Any) -> str:
    """The profile's file (or name), for messages."""
    return str(getattr(profile, "source", None) or getattr(profile, "name", "the profile"))


def _welch(
    h: np.ndarray, dx: float, nperseg: int | None = None, source: str = "the profile"
) -> ProfilePSD:
    from scipy.signal import welch

    if nperseg is None and h.size < 8:
        raise ParameterError(
            f"{source}: {h.size} samples ({(h.size - 1) * dx:.4g} m at a {dx:.4g} m step) are "
            f"too few for a spectrum, which needs at least 8 ({7 * dx:.4g} m); expected a "
            "longer profile"
        )
    m = segment_points(h.size, dx) if nperseg is None else int(nperseg)
    if m < 8 or m > h.size:
        raise ParameterError(
            f"{source}: a Welch segment needs 8 to {h.size} samples (the profile's), got {m}"
        )
    n, g = welch(h, fs=1.0 / dx, window="hann", nperseg=m, noverlap=m // 2, detrend="linear")
    segments = 1 + (h.size - m) // (m - m // 2)
    return ProfilePSD(n, g, m * dx, segments)


@dataclass(frozen=True)
class FreeFit:
    """Free log-log fit ``S_d(Omega) = sd0 (Omega / Omega0)^-w``.

    Attributes
    ----------
    sd0 : float
        ``S_d(Omega0)`` at ``Omega0 = 1 rad/m`` [m^3/rad].
    waviness : float
        ``w`` [-].
    sd0_ci, waviness_ci : tuple of float
        Confidence intervals [m^3/rad] and [-] at ``level``.
    level : float
        Confidence level of the intervals [-], e.g. 0.95.
    """

    sd0: float
    waviness: float
    sd0_ci: tuple[float, float]
    waviness_ci: tuple[float, float]
    level: float


def class_bounds() -> dict[str, tuple[float, float]]:
    """ISO 8608 bounds ``(lower, upper]`` of ``S_d(Omega0)`` [m^3/rad] per class.

    Each class spans a factor 4, from half to twice its mean
    (:data:`quartercar.parameters.core.ISO_CLASSES`); A starts at 0 and H has
    no upper bound.
    """
    letters = list(ISO_CLASSES)
    out = {}
    for i, k in enumerate(letters):
        lo = 0.0 if i == 0 else ISO_CLASSES[k] / 2
        hi = math.inf if i == len(letters) - 1 else ISO_CLASSES[k] * 2
        out[k] = (lo, hi)
    return out


def iso_class(sd0: float) -> str:
    """ISO 8608 class letter of ``S_d(Omega0)`` [m^3/rad] (``lower < sd0 <= upper``).

    Parameters
    ----------
    sd0 : float
        Displacement PSD at ``Omega0 = 1 rad/m`` [m^3/rad].
    """
    if not (math.isfinite(sd0) and sd0 > 0):
        raise ParameterError(f"sd0 must be a positive number [m^3/rad], got {sd0!r}")
    for k, (lo, hi) in class_bounds().items():
        if lo < sd0 <= hi:
            return k
    raise AssertionError("unreachable")  # pragma: no cover


def fit_band(psd: ProfilePSD) -> tuple[float, float]:
    """Fit band ``(n_lo, n_hi)`` [cycles/m]: the ISO range, narrowed to what resolves."""
    lo = max(ISO_BAND[0], LOWEST_BIN / psd.segment_length)
    hi = min(ISO_BAND[1], 0.5 * psd.n[-1])
    return lo, hi


def _bands(psd: ProfilePSD) -> tuple[np.ndarray, np.ndarray]:
    """Third-octave band averages: ``log Omega`` [log rad/m] and bias-corrected ``log S_d``."""
    from scipy.special import digamma

    lo, hi = fit_band(psd)
    j = np.arange(math.floor(3 * math.log2(lo)), math.ceil(3 * math.log2(hi)) + 1)
    edges_lo = 2.0 ** (j / 3 - 1 / 6)
    edges_hi = 2.0 ** (j / 3 + 1 / 6)
    keep = (edges_lo >= lo * (1 - 1e-9)) & (edges_hi <= hi * (1 + 1e-9))
    log_om, log_s = [], []
    for a, b in zip(edges_lo[keep], edges_hi[keep], strict=True):
        sel = (psd.n >= a) & (psd.n < b)
        count = int(np.count_nonzero(sel))
        if count == 0:
            continue
        mean = float(np.mean(psd.s[sel]))
        if not mean > 0:
            raise ParameterError(
                f"the profile has no roughness between {a:.3g} and {b:.3g} cycles/m "
                "(a zero spectrum); expected a measured, non-flat profile"
            )
        nu = psd.dof * count
        log_om.append(math.log(2 * math.pi) + float(np.mean(np.log(psd.n[sel]))))
        bias = float(digamma(nu / 2) - math.log(nu / 2))
        log_s.append(math.log(mean) - bias)
    if len(log_om) < MIN_BANDS:
        raise ParameterError(
            f"the profile resolves only {len(log_om)} third-octave band(s) between "
            f"{lo:.3g} and {hi:.3g} cycles/m; a fit needs {MIN_BANDS}: expected a longer "
            "or more finely sampled profile"
        )
    return np.array(log_om), np.array(log_s)


def fit_psd(psd: ProfilePSD, level: float = 0.95) -> tuple[float, FreeFit]:
    """ISO (``w = 2``) level and free fit of a Welch PSD.

    Parameters
    ----------
    psd : ProfilePSD
        From :func:`profile_psd`.
    level : float
        Confidence level of the free fit's intervals [-].

    Returns
    -------
    sd0 : float
        ``S_d(Omega0)`` of the fit with ``w = 2`` [m^3/rad].
    fit : FreeFit
        The free fit.
    """
    from scipy.stats import t as student

    if not 0 < level < 1:
        raise ParameterError(f"level must be in (0, 1), got {level!r}")
    x, y = _bands(psd)
    x = x - math.log(OMEGA0)
    sd0_iso = math.exp(float(np.mean(y + 2.0 * x)))
    m = x.size
    xm = float(np.mean(x))
    sxx = float(np.sum((x - xm) ** 2))
    slope = float(np.sum((x - xm) * (y - np.mean(y)))) / sxx
    icpt = float(np.mean(y)) - slope * xm
    resid = y - (icpt + slope * x)
    dof = m - 2
    s2 = float(np.sum(resid**2)) / dof if dof > 0 else math.nan
    se_w = math.sqrt(s2 / sxx)
    se_a = math.sqrt(s2 * (1.0 / m + xm**2 / sxx))
    q = float(student.ppf(0.5 + level / 2, dof)) if dof > 0 else math.inf
    fit = FreeFit(
        sd0=math.exp(icpt),
        waviness=-slope,
        sd0_ci=(math.exp(icpt - q * se_a), math.exp(icpt + q * se_a)),
        waviness_ci=(-slope - q * se_w, -slope + q * se_w),
        level=level,
    )
    return sd0_iso, fit


@dataclass(frozen=True)
class Segment:
    """One segment of a classified profile.

    Attributes
    ----------
    start, end : float
        Distances [m] of the segment's ends.
    sd0 : float
        ISO (``w = 2``) ``S_d(Omega0)`` of the segment [m^3/rad].
    iso_class : str
        Its ISO 8608 class letter.
    iri : float
        Its IRI [m/km].
    """

    start: float
    end: float
    sd0: float
    iso_class: str
    iri: float


_UNITS = {
    "sd0": "m^3/rad",
    "iso_class": "-",
    "fit.sd0": "m^3/rad",
    "fit.waviness": "-",
    "fit.sd0_ci": "m^3/rad",
    "fit.waviness_ci": "-",
    "fit.level": "-",
    "iri": "m/km",
    "segments.start": "m",
    "segments.end": "m",
    "segments.sd0": "m^3/rad",
    "segments.iso_class": "-",
    "segments.iri": "m/km",
    "length": "m",
    "spacing": "m",
    "band": "cycles/m",
}


@dataclass(frozen=True, eq=False, repr=False)
class Classification(Result):
    """ISO 8608 class, free PSD fit and IRI of a profile.

    Attributes
    ----------
    sd0 : float
        ``S_d(Omega0)`` of the ISO fit with ``w = 2`` [m^3/rad].
    iso_class : str
        ISO 8608 class letter of ``sd0``.
    fit : FreeFit
        Free fit ``(sd0 [m^3/rad], w [-])`` with confidence intervals.
    iri : float
        IRI of the whole profile [m/km].
    segments : tuple of Segment
        The same per segment.
    psd : ProfilePSD
        The Welch estimate of the whole profile.
    band : tuple of float
        Fit band ``(n_lo, n_hi)`` [cycles/m].
    length, spacing : float
        Profile length and grid step [m].
    name : str
        The profile's name (its file).
    """

    sd0: float
    iso_class: str
    fit: FreeFit
    iri: float
    segments: tuple[Segment, ...]
    psd: ProfilePSD
    band: tuple[float, float]
    length: float
    spacing: float
    name: str

    _hidden: ClassVar[tuple[str, ...]] = ("psd", "name")

    def _extra(self) -> dict[str, Any]:
        return {"profile": self.name}

    def units(self) -> dict[str, str]:
        """Unit of each key of :meth:`to_dict` (nested keys joined by ``.``) and column."""
        return {**super().units(), **_UNITS}

    def table(self) -> list[dict[str, Any]]:
        """One row per segment: ``start``, ``end`` [m], ``sd0``, ``iso_class``, ``iri``."""
        return [
            {"start": s.start, "end": s.end, "sd0": s.sd0, "iso_class": s.iso_class, "iri": s.iri}
            for s in self.segments
        ]

    def _summary_head(self) -> list[str]:
        fit = self.fit
        pct = f"{100 * fit.level:g} %"
        return [
            f"profile {self.name}: {self.length:.6g} m, step {self.spacing:.4g} m; "
            f"fit band {self.band[0]:.3g}-{self.band[1]:.3g} cycles/m",
            f"ISO 8608 (w = 2): S_d(Omega0) = {self.sd0:.4g} m^3/rad, class {self.iso_class}",
            f"free fit: S_d(Omega0) = {fit.sd0:.4g} m^3/rad ({pct}: {fit.sd0_ci[0]:.4g} .. "
            f"{fit.sd0_ci[1]:.4g}), w = {fit.waviness:.3f} ({pct}: {fit.waviness_ci[0]:.3f} .. "
            f"{fit.waviness_ci[1]:.3f})",
            f"IRI = {self.iri:.3f} m/km",
        ]

    def summary(self, context: Sequence[str] = ()) -> str:
        """The profile, both fits, the IRI, then the segments' table (:meth:`Result.summary`)."""
        rows = [[s.start, s.end, s.sd0, s.iso_class, s.iri] for s in self.segments]
        table = text_table(["start m", "end m", "sd0 m^3/rad", "class", "IRI m/km"], rows)
        return "\n".join([*self._summary_head(), *context, ""]) + table

    @property
    def class_bounds(self) -> dict[str, tuple[float, float]]:
        """The ISO 8608 class bounds of ``S_d(Omega0)`` [m^3/rad] (:func:`class_bounds`)."""
        return class_bounds()

    def plot(self, ax: Any = None) -> Any:
        """The figure of the classification (matplotlib ``Figure``).

        It lays out its own three panels: a given ``ax`` must be None.

        The PSD over the ISO class bands with both fits, and the class and IRI
        along the distance: :func:`quartercar.plotting.road.plot_classification`.
        """
        from quartercar.plotting.road import plot_classification

        if ax is not None:
            raise ParameterError("Classification.plot lays out its own figure: call plot()")
        return plot_classification(self)


def _segment_edges(start: float, length: float, segment_length: float) -> list[float]:
    count = max(1, math.floor(length / segment_length + 1e-9))
    edges = [start + i * segment_length for i in range(count)]
    return [*edges, start + length]


def classify(profile: Any, segment_length: float = 100.0, level: float = 0.95) -> Classification:
    """ISO 8608 class, free PSD fit and IRI of a profile, whole and per segment.

    Parameters
    ----------
    profile : RoadProfile or ProfileData
        The profile on a uniform grid (:func:`uniform_samples`).
    segment_length : float
        Length of the segments [m]; the remainder joins the last one.
    level : float
        Confidence level of the free fit's intervals [-].

    Returns
    -------
    Classification
        See the module docstring for the method.

    Raises
    ------
    ParameterError
        A profile too short for a fit (fewer than three third-octave bands
        resolved) or for the IRI (11 m), or a bad ``segment_length``.
    """
    if not (math.isfinite(segment_length) and segment_length > 0):
        raise ParameterError(
            f"segment_length must be a positive number [m], got {segment_length!r}"
        )
    x, h, dx = uniform_samples(profile)
    psd = _welch(h, dx, source=_source(profile))
    sd0, fit = fit_psd(psd, level)
    stroke = rectified_slope(h, dx)
    k = h.size - stroke.size
    centre = x[0] + (np.arange(stroke.size) + 0.5 * k + 0.5) * dx
    length = float(x[-1] - x[0])
    edges = _segment_edges(float(x[0]), length, segment_length)
    segments = []
    for a, b in itertools.pairwise(edges):
        i0, i1 = np.searchsorted(x, [a - 1e-9 * dx, b + 1e-9 * dx])  # x sorted
        seg_sd0, _ = fit_psd(_welch(h[i0:i1], dx), level)
        j0, j1 = np.searchsorted(centre, [a, b if b < edges[-1] else math.inf])
        seg_iri = 1000.0 * float(np.mean(stroke[j0:j1])) if j1 > j0 else math.nan
        segments.append(Segment(a, b, seg_sd0, iso_class(seg_sd0), seg_iri))
    return Classification(
        sd0=sd0,
        iso_class=iso_class(sd0),
        fit=fit,
        iri=1000.0 * float(np.mean(stroke)),
        segments=tuple(segments),
        psd=psd,
        band=fit_band(psd),
        length=length,
        spacing=dx,
        name=str(getattr(profile, "name", getattr(profile, "source", "profile"))),
    )
