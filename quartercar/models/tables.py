r"""Measured characteristics as smooth CasADi expressions.

A :class:`~quartercar.parameters.tables.MeasuredTable` ``(x_i, F_i)`` becomes
a monotone, C1, piecewise-cubic Hermite interpolant:

* slopes ``d_i`` at the knots by Fritsch and Carlson's shape-preserving rule
  in the Fritsch-Butland form (PCHIP): the weighted harmonic mean of the
  neighbouring secants ``m_{i-1}, m_i`` (zero where they differ in sign),
  and a one-sided three-point slope at each end, limited to ``3 m`` of the
  end secant ``m``, and replaced by ``m`` where it would not have the
  secant's sign (PCHIP would take 0 there, which would make the
  extrapolation flat). A strictly increasing table thus gives a strictly
  increasing interpolant, extrapolation included (so a measured damper never
  changes the sign of its force);
* on ``[x_i, x_{i+1}]``, with ``t = x - x_i``,
  ``F = F_i + t (d_i + t (c2_i + t c3_i))``, ``c2 = (3 m - 2 d_i - d_{i+1})/h``,
  ``c3 = (d_i + d_{i+1} - 2 m)/h^2``;
* beyond the table, straight lines with the end slopes (the curve stays C1).

As an expression of ``x``, the interpolant is a chain of ``if_else`` over the
knots: each knot ``i`` holds ``(x_i, F_i, d_i, c2_i, c3_i)``, and the last
knot whose ``x_i <= x`` picks the local cubic (the final knot's is the
straight line of the right extrapolation; the left one uses the first knot's
value and slope). Forward and reverse AD go through it exactly.

Compiled code
-------------
The coefficients are *symbolic inputs* (part of the non-linear model's
parameter vector), so one compiled artefact serves every table with the same
*capacity*: the number of knots rounded up to a power of two, at least 8
(:func:`table_capacity`). Shorter tables are padded with copies of their last
knot, which change nothing. The model structure, and with it the
compiled-code cache, is thus keyed by the capacity, not by the values.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from quartercar.parameters.tables import MeasuredTable, read_table

__all__ = [
    "COEFFS_PER_KNOT",
    "EQUIVALENT_RMS_VELOCITY",
    "MeasuredTable",
    "equivalent_damping",
    "pchip_slopes",
    "read_table",
    "table_capacity",
    "table_coefficients",
    "table_expression",
    "table_function",
]

#: Numbers per knot in the parameter vector: ``x_i, F_i, d_i, c2_i, c3_i``.
COEFFS_PER_KNOT = 5


def table_capacity(n: int) -> int:
    """Knots the compiled code reserves for a table of ``n`` points (a power of two, >= 8)."""
    cap = 8
    while cap < n:
        cap *= 2
    return cap


def pchip_slopes(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Shape-preserving knot slopes (Fritsch-Carlson / Fritsch-Butland PCHIP).

    Parameters
    ----------
    x, y : numpy.ndarray
        Knots (strictly increasing) and values, at least 2 points.

    Returns
    -------
    numpy.ndarray
        ``dy/dx`` at each knot.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    h = np.diff(x)
    m = np.diff(y) / h
    n = x.size
    d = np.zeros(n)
    if n == 2:
        d[:] = m[0]
        return d
    # interior: weighted harmonic mean of the secants (0 at a local extremum)
    w1 = 2 * h[1:] + h[:-1]
    w2 = h[1:] + 2 * h[:-1]
    same = m[:-1] * m[1:] > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        hm = (w1 + w2) / (w1 / m[:-1] + w2 / m[1:])
    d[1:-1] = np.where(same, hm, 0.0)
    d[0] = _end_slope(h[0], h[1], m[0], m[1])
    d[-1] = _end_slope(h[-1], h[-2], m[-1], m[-2])
    return d


def _end_slope(h0: float, h1: float, m0: float, m1: float) -> float:
    """One-sided three-point end slope, limited so the end segment stays strictly monotone."""
    d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if np.sign(d) != np.sign(m0):
        return float(m0)
    if abs(d) > abs(3 * m0):
        return float(3 * m0)
    return float(d)


def table_coefficients(table: MeasuredTable, capacity: int | None = None) -> np.ndarray:
    """The interpolant's coefficients, ``COEFFS_PER_KNOT * capacity`` numbers.

    Knot ``i`` gives ``[x_i, F_i, d_i, c2_i, c3_i]`` (units: m/s or m, N,
    N/(m/s) or N/m, and so on); the last real knot carries the straight
    extrapolation line (``c2 = c3 = 0``) and pads the rest.

    Raises
    ------
    ValueError
        If ``capacity`` is smaller than the table.
    """
    x = np.asarray(table.x, dtype=float)
    y = np.asarray(table.force, dtype=float)
    n = x.size
    cap = table_capacity(n) if capacity is None else capacity
    if cap < n:
        raise ValueError(f"capacity {cap} is smaller than the table's {n} points")
    d = pchip_slopes(x, y)
    h = np.diff(x)
    m = np.diff(y) / h
    c2 = np.zeros(n)
    c3 = np.zeros(n)
    c2[:-1] = (3 * m - 2 * d[:-1] - d[1:]) / h
    c3[:-1] = (d[:-1] + d[1:] - 2 * m) / h**2
    knots = np.column_stack([x, y, d, c2, c3])
    pad = np.repeat(knots[-1:], cap - n, axis=0)
    return np.concatenate([knots, pad]).ravel()


def table_expression(x: Any, coeffs: Any, capacity: int) -> Any:
    """The interpolant at ``x`` (CasADi SX/MX, or a float) from its coefficients.

    Parameters
    ----------
    x : casadi.SX or float
        Where to evaluate (velocity [m/s] or deflection [m]).
    coeffs : casadi.SX or array-like
        ``COEFFS_PER_KNOT * capacity`` coefficients (:func:`table_coefficients`).
    capacity : int
        Number of knots in ``coeffs``.
    """
    k = COEFFS_PER_KNOT
    x0, y0, d0 = coeffs[0], coeffs[1], coeffs[2]
    value = y0 + d0 * (x - x0)  # left extrapolation
    for i in range(capacity):
        xi, yi, di, c2, c3 = (coeffs[k * i + j] for j in range(k))
        t = x - xi
        value = ca.if_else(x >= xi, yi + t * (di + t * (c2 + t * c3)), value)
    return value


def table_function(table: MeasuredTable, name: str | None = None) -> ca.Function:
    """``x -> F(x)`` of ``table`` as a CasADi Function (values embedded; AD works).

    ``x`` is the compression velocity [m/s] of a damper table or the
    compression [m] of a spring table; ``F`` is in N.
    """
    coeffs = table_coefficients(table)
    cap = coeffs.size // COEFFS_PER_KNOT
    x = ca.SX.sym("x")
    expr = table_expression(x, ca.DM(coeffs), cap)
    return ca.Function(name or f"{table.kind}_table", [x], [expr], ["x"], ["force"])


#: RMS compression velocity [m/s] at which :func:`equivalent_damping`
#: linearises a damper table (a typical figure on a random road).
EQUIVALENT_RMS_VELOCITY = 0.1


def equivalent_damping(
    table: MeasuredTable, rms_velocity: float = EQUIVALENT_RMS_VELOCITY
) -> float:
    r"""The viscous coefficient equivalent to a damper table [N s/m].

    Statistical linearisation for a Gaussian compression velocity ``v`` of
    RMS ``sigma_v``: the ``c`` that minimises ``E[(F(v) - c v)^2]``,

    .. math:: c_{eq} = \frac{E[F(v)\, v]}{E[v^2]}
              = \frac{1}{\sigma_v^2}\int F(v)\, v\, \varphi(v / \sigma_v)
              \frac{dv}{\sigma_v},

    with ``F`` the table's interpolant (extrapolation included). A straight
    line ``F = c v`` gives ``c``; compression and rebound slopes ``c_c``,
    ``c_r`` give their mean. The integral is taken by 20-point Gauss-Legendre
    on every stretch between knots within ``8 sigma_v`` (the rest weighs
    below 1e-14).

    Parameters
    ----------
    table : MeasuredTable
        A damper table (compression velocity [m/s] -> force [N]).
    rms_velocity : float
        ``sigma_v`` [m/s], positive.
    """
    if table.kind != "damper":
        raise ValueError(f"equivalent_damping takes a damper table, got a {table.kind} table")
    sv = float(rms_velocity)
    if not (np.isfinite(sv) and sv > 0):
        raise ValueError(f"rms_velocity must be a positive number [m/s], got {rms_velocity!r}")
    edges = np.asarray(table.x, dtype=float)
    edges = np.unique(np.clip(np.concatenate([[-8 * sv, 8 * sv], edges]), -8 * sv, 8 * sv))
    t, w = np.polynomial.legendre.leggauss(20)
    half = 0.5 * np.diff(edges)
    v = (0.5 * (edges[:-1] + edges[1:]))[:, None] + half[:, None] * t[None, :]
    weights = (half[:, None] * w[None, :]).ravel()
    v = v.ravel()
    force = np.asarray(table_function(table).map(v.size)(v[None, :])).ravel()
    density = np.exp(-0.5 * (v / sv) ** 2) / (sv * np.sqrt(2 * np.pi))
    return float(np.sum(weights * force * v * density) / sv**2)
