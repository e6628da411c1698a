r"""The linear quarter-car (paper eq. 1-4) as CasADi expressions.

Equations of motion, ``q = [z1, z2]`` from static equilibrium, up positive:

.. math::

    M \ddot q + C \dot q + K q = C_\zeta \dot\zeta + K_\zeta \zeta,

``M = diag(m1, m2)``, ``C = [[c1, -c1], [-c1, c1 + c2]]``,
``K = [[k1, -k1], [-k1, k1 + k2]]``, ``C_zeta = [0, c2]^T``,
``K_zeta = [0, k2]^T``. Outputs: body acceleration ``z1''``, dynamic tyre
force ``F = k2 (zeta - z2) + c2 (zeta' - z2')`` and suspension deflection
``u1 = z1 - z2``.

State ``x = [z1, z2, z1', z2']``, input ``u = [zeta, zeta']``. The frequency
response ``H(i omega) = (-omega^2 M + i omega C + K)^-1 (i omega C_zeta +
K_zeta)`` is written with explicit real and imaginary parts (CasADi has no
complex type).
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from quartercar.parameters.core import Vehicle

__all__ = [
    "LINEAR_PARAMS",
    "natural_frequencies",
    "critical_damping",
    "LinearQuarterCar",
    "linear_model",
]

#: Names, in order, of the parameter vector ``p`` of the linear model.
LINEAR_PARAMS: tuple[str, ...] = ("m1", "m2", "k1", "k2", "c2")


def natural_frequencies(m1: Any, m2: Any, k1: Any, k2: Any) -> tuple[Any, Any]:
    """Undamped natural angular frequencies ``(omega01, omega02)`` [rad/s].

    The roots of ``det(K - omega^2 M) = 0``:
    ``m1 m2 l^2 - (m1 (k1 + k2) + m2 k1) l + k1 k2 = 0``, ``l = omega^2``.
    Accepts floats or CasADi symbols (so it can be differentiated).

    Parameters
    ----------
    m1, m2 : float or casadi symbol
        Sprung and unsprung mass [kg].
    k1, k2 : float or casadi symbol
        Suspension and tyre stiffness [N/m].
    """
    b = m1 * (k1 + k2) + m2 * k1
    disc = (b**2 - 4.0 * m1 * m2 * k1 * k2) ** 0.5
    a2 = 2.0 * m1 * m2
    # lower root written to avoid cancellation: l1 = 2 c / (b + disc)
    low = 2.0 * k1 * k2 / (b + disc)
    high = (b + disc) / a2
    return low**0.5, high**0.5


def critical_damping(m1: Any, m2: Any, k1: Any, k2: Any) -> Any:
    """``c1kr = 2 m1 omega01`` [N s/m] (paper eq. 14).

    Parameters
    ----------
    m1, m2 : float or casadi symbol
        Sprung and unsprung mass [kg].
    k1, k2 : float or casadi symbol
        Suspension and tyre stiffness [N/m].
    """
    return 2.0 * m1 * natural_frequencies(m1, m2, k1, k2)[0]


def _cmul(a: tuple, b: tuple) -> tuple:
    return (a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0])


def _cdiv(a: tuple, b: tuple) -> tuple:
    den = b[0] ** 2 + b[1] ** 2
    return ((a[0] * b[0] + a[1] * b[1]) / den, (a[1] * b[0] - a[0] * b[1]) / den)


def _cabs2(a: tuple) -> Any:
    return a[0] ** 2 + a[1] ** 2


class LinearQuarterCar:
    """The linear 2-DoF quarter-car, locked on construction.

    The damping ``c1`` [N s/m] is a symbolic argument of every Function, and
    so is the parameter vector ``p`` (:data:`LINEAR_PARAMS`), so everything
    can be differentiated with respect to both.

    Attributes
    ----------
    matrices : casadi.Function
        ``(c1, p) -> (M, C, K, C_zeta, K_zeta)``.
    state_space : casadi.Function
        ``(c1, p) -> (A, B)`` with ``x' = A x + B u``.
    ode : casadi.Function
        ``(x, u, c1, p) -> x'``.
    outputs : casadi.Function
        ``(x, u, c1, p) -> [z1'', F, u1]``.
    frequency_response : casadi.Function
        ``(omega, c1, p) -> [|H_a|^2, |H_F|^2, |H_u|^2]`` at angular frequency
        ``omega`` [rad/s] per unit road height (``|H_a|^2`` in s^-4,
        ``|H_F|^2`` in (N/m)^2, ``|H_u|^2`` dimensionless).
    """

    n_states = 4
    n_inputs = 2

    def __init__(self) -> None:
        c1 = ca.SX.sym("c1")
        p = ca.SX.sym("p", len(LINEAR_PARAMS))
        m1, m2, k1, k2, c2 = (p[i] for i in range(len(LINEAR_PARAMS)))
        M = ca.diag(ca.vertcat(m1, m2))
        C = ca.blockcat([[c1, -c1], [-c1, c1 + c2]])
        K = ca.blockcat([[k1, -k1], [-k1, k1 + k2]])
        Cz = ca.vertcat(0, c2)
        Kz = ca.vertcat(0, k2)
        self.matrices = ca.Function(
            "matrices", [c1, p], [M, C, K, Cz, Kz], ["c1", "p"], ["M", "C", "K", "Cz", "Kz"]
        )

        Minv = ca.diag(ca.vertcat(1 / m1, 1 / m2))
        A = ca.blockcat([[ca.SX.zeros(2, 2), ca.SX.eye(2)], [-Minv @ K, -Minv @ C]])
        B = ca.vertcat(ca.SX.zeros(2, 2), Minv @ ca.horzcat(Kz, Cz))
        self.state_space = ca.Function("state_space", [c1, p], [A, B], ["c1", "p"], ["A", "B"])

        x = ca.SX.sym("x", 4)
        u = ca.SX.sym("u", 2)
        xdot = A @ x + B @ u
        accel = xdot[2]
        force = k2 * (u[0] - x[1]) + c2 * (u[1] - x[3])
        travel = x[0] - x[1]
        self.ode = ca.Function("ode", [x, u, c1, p], [xdot], ["x", "u", "c1", "p"], ["xdot"])
        self.outputs = ca.Function(
            "outputs",
            [x, u, c1, p],
            [ca.vertcat(accel, force, travel)],
            ["x", "u", "c1", "p"],
            ["y"],
        )

        w = ca.SX.sym("omega")
        z11 = (k1 - w**2 * m1, w * c1)
        z12 = (-k1, -w * c1)
        z22 = (k1 + k2 - w**2 * m2, w * (c1 + c2))
        rhs2 = (k2, w * c2)
        d1, d2 = _cmul(z11, z22), _cmul(z12, z12)
        det = (d1[0] - d2[0], d1[1] - d2[1])
        h1 = _cdiv(_cmul((-z12[0], -z12[1]), rhs2), det)
        h2 = _cdiv(_cmul(z11, rhs2), det)
        h_a2 = w**4 * _cabs2(h1)
        h_u2 = _cabs2((h1[0] - h2[0], h1[1] - h2[1]))
        h_f2 = _cabs2(rhs2) * _cabs2((1 - h2[0], -h2[1]))
        self.frequency_response = ca.Function(
            "frequency_response",
            [w, c1, p],
            [ca.vertcat(h_a2, h_f2, h_u2)],
            ["omega", "c1", "p"],
            ["H2"],
        )

    @staticmethod
    def params(vehicle: Vehicle) -> np.ndarray:
        """The parameter vector ``p`` (:data:`LINEAR_PARAMS`) of ``vehicle``."""
        return np.array([getattr(vehicle, name) for name in LINEAR_PARAMS], dtype=float)


_MODEL: LinearQuarterCar | None = None


def linear_model() -> LinearQuarterCar:
    """The shared :class:`LinearQuarterCar` (its Functions are built once)."""
    global _MODEL
    if _MODEL is None:
        _MODEL = LinearQuarterCar()
    return _MODEL
