"""Simulated sigma's of several design variables with their exact Jacobian.

For the time-domain model with design variables beyond ``c1`` (entries of
the non-linear model's parameter vector, such as the damper's compression
and rebound factors), :class:`JetSigma` is a CasADi callback
``[c1, theta_1, ...] -> [sigma_a, sigma_F, sigma_uz]``. Its Jacobian comes
from forward-mode AD through the compiled simulation
(:class:`~quartercar.response.timedomain.jet.SigmaJet`): one run per
parameter direction gives the sigma's, their derivative along that
parameter and along gamma. Values and Jacobians are memoised per point, so
Ipopt's calls at one point cost ``len(theta)`` runs.
"""

from __future__ import annotations

import numpy as np

from quartercar.models.nonlinear import NONLINEAR_PARAMS
from quartercar.parameters.core import Road
from quartercar.response.timedomain.callback import MemoisedSigma
from quartercar.response.timedomain.jet import JetDirection, SigmaJet
from quartercar.response.timedomain.model import SimulatedModel
from quartercar.road.profiles import RoadProfile

#: Non-linear parameters the time-domain design can vary besides c1: they
#: enter the model's parameter vector alone (not c1kr, the tyre's b1, b2 or
#: the static equilibrium).
JET_VARIABLES: tuple[str, ...] = (
    "c2",
    "friction",
    "damper_knee",
    "damper_post_knee_ratio",
    "compression_factor",
    "rebound_factor",
)


class JetSigma(MemoisedSigma):
    """``x = [c1, theta...] -> sigma's`` of one case, Jacobian by forward AD.

    Parameters
    ----------
    model : SimulatedModel
        The case's (laden) non-linear model; its simulation options are used.
    road : Road or RoadProfile
    speed_kmh : float
        [km/h]
    names : sequence of str
        The variables after ``c1``, each in :data:`JET_VARIABLES`.
    c1kr : float
        ``c1kr`` [N s/m] of the model's vehicle (its gamma unit).
    """

    def __init__(
        self,
        model: SimulatedModel,
        road: Road | RoadProfile,
        speed_kmh: float,
        names: tuple[str, ...],
        c1kr: float,
    ) -> None:
        self._jet = SigmaJet(model.params, road, speed_kmh, model=model.name, options=model.options)
        self._index = [NONLINEAR_PARAMS.index(n) for n in names]
        self._c1kr = float(c1kr)
        self._dirs = []
        for i in self._index:
            dp = np.zeros(self._jet.p.size)
            dp[i] = 1.0
            self._dirs.append(JetDirection(dp))
        self.n_x = 1 + len(names)
        MemoisedSigma.__init__(self, "usage_sigma_jet")

    def base(self) -> np.ndarray:
        """The model's values of the variables after ``c1``."""
        return self._jet.p[self._index].copy()

    def compute(self, x: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
        gamma = x[0] / self._c1kr
        p = self._jet.p.copy()
        p[self._index] = x[1:]
        jac = np.zeros((3, self.n_x))
        sig = np.zeros(3)
        for k, d in enumerate(self._dirs):
            sig, dgamma, dtheta, _ = self._jet.evaluate(gamma, d, p)
            jac[:, k + 1] = dtheta
        jac[:, 0] = dgamma / self._c1kr
        return np.asarray(sig, dtype=float), jac
