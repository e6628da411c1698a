"""Least-squares fits of measured spring and tyre characteristics (paper section 3).

The non-linear model's suspension spring is the degree-5 polynomial
``Fs1(s) = m1 g + k1 s + a2 s^2 + a3 s^3 + a4 s^4 + a5 s^5`` and its tyre the
degree-3 polynomial ``Fs2(delta) = b1 delta + b2 delta^2 + b3 delta^3``. From
measured force-deflection points these functions fit the coefficients by
linear least squares, as the paper did, and report the fit error, so the
result can go straight into :class:`~quartercar.parameters.NonlinearParams`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from quartercar.errors import ParameterError


@dataclass(frozen=True)
class PolynomialFit:
    """A least-squares polynomial fit.

    Attributes
    ----------
    coeffs : tuple of float
        Fitted coefficients (see the fitting function for which).
    rms_error : float
        Root-mean-square force residual [N].
    max_error : float
        Largest absolute force residual [N].
    """

    coeffs: tuple[float, ...]
    rms_error: float
    max_error: float


def _points(x: np.ndarray | list, f: np.ndarray | list, n_min: int, what: str) -> tuple:
    x = np.asarray(x, dtype=float)
    f = np.asarray(f, dtype=float)
    if x.ndim != 1 or x.shape != f.shape:
        raise ParameterError(f"{what}: deflections and forces must be 1-D of equal length")
    if x.size < n_min:
        raise ParameterError(f"{what}: need at least {n_min} points, got {x.size}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(f))):
        raise ParameterError(f"{what}: points must be finite numbers")
    return x, f


def _lstsq(basis: np.ndarray, target: np.ndarray, what: str) -> tuple[np.ndarray, np.ndarray]:
    coef, _, rank, _ = np.linalg.lstsq(basis, target, rcond=None)
    if rank < basis.shape[1]:
        raise ParameterError(f"{what}: the points do not determine the polynomial (rank {rank})")
    return coef, target - basis @ coef


def fit_spring(
    deflection: np.ndarray | list, force: np.ndarray | list, m1: float, k1: float, g: float = 9.81
) -> PolynomialFit:
    """Fit ``a2 ... a5`` of the suspension spring to measured points.

    Parameters
    ----------
    deflection : array_like
        Compression ``s = z2 - z1`` from static equilibrium [m].
    force : array_like
        Spring force [N] (``m1 g`` at ``s = 0``).
    m1 : float
        Sprung mass [kg].
    k1 : float
        The linear model's suspension stiffness [N/m], the slope at ``s = 0``
        (kept fixed so that the linear model stays the tangent model).
    g : float
        [m/s^2]

    Returns
    -------
    PolynomialFit
        ``coeffs = (a2, a3, a4, a5)`` in N/m^2 ... N/m^5.
    """
    s, f = _points(deflection, force, 4, "spring fit")
    target = f - m1 * g - k1 * s
    basis = np.stack([s**2, s**3, s**4, s**5], axis=1)
    coef, res = _lstsq(basis, target, "spring fit")
    return PolynomialFit(
        tuple(float(c) for c in coef), float(np.sqrt(np.mean(res**2))), float(np.max(np.abs(res)))
    )


@dataclass(frozen=True)
class TyreFit(PolynomialFit):
    """Tyre fit with the static point it implies.

    Attributes
    ----------
    static_deflection : float
        ``delta0`` [m] where ``Fs2 = (m1 + m2) g``.
    stiffness : float
        ``Fs2'(delta0)`` [N/m]: the linear model's tyre stiffness ``k2``.
    """

    static_deflection: float = math.nan
    stiffness: float = math.nan


def fit_tyre(deflection: np.ndarray | list, force: np.ndarray | list, load: float) -> TyreFit:
    """Fit ``b1, b2, b3`` of the tyre to measured points.

    Parameters
    ----------
    deflection : array_like
        Tyre deflection ``delta`` [m], positive in contact.
    force : array_like
        Radial tyre force [N].
    load : float
        Static wheel load ``(m1 + m2) g`` [N].

    Returns
    -------
    TyreFit
        ``coeffs = (b1, b2, b3)``; the static deflection ``delta0`` and the
        stiffness ``k2 = Fs2'(delta0)`` that go into the parameters
        (``tyre_b3``, ``tyre_static_deflection``, ``vehicle.k2``).
    """
    d, f = _points(deflection, force, 3, "tyre fit")
    if np.any(d <= 0):
        raise ParameterError("tyre fit: deflections must be positive (points in contact)")
    basis = np.stack([d, d**2, d**3], axis=1)
    coef, res = _lstsq(basis, f, "tyre fit")
    b1, b2, b3 = (float(c) for c in coef)

    def poly(x: float) -> float:
        return b1 * x + b2 * x * x + b3 * x**3 - load

    hi = float(d.max())
    if not (load > 0 and poly(hi) > 0):
        raise ParameterError("tyre fit: the static load lies outside the measured range")
    from scipy.optimize import brentq  # scipy is slow to import: only when fitting

    d0 = brentq(poly, 0.0, hi, xtol=1e-14)
    k2 = b1 + 2 * b2 * d0 + 3 * b3 * d0 * d0
    return TyreFit(
        (b1, b2, b3),
        float(np.sqrt(np.mean(res**2))),
        float(np.max(np.abs(res))),
        float(d0),
        float(k2),
    )
