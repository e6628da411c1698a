"""A fast stand-in for the non-linear model in tests of the study's plumbing.

``StandInNonlinear`` satisfies the SigmaModel interface that
``make_model("nonlinear", params.updated({"nonlinear.friction": F_T}), **options)`` will return
(``name``, ``friction``, ``grid``, ``submit_grid``, ``function``). It is the linear spectral
model with dry friction imitated as extra damping (``gamma + 0.1 F_T / 150``)
and sigma_uz scaled down, so that the figures and the report have two
distinguishable models. It says nothing about the real non-linear model.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from quartercar.parallel import Pending
from quartercar.response import LinearSpectral, make_model

_real_make_model = make_model


class StandInNonlinear:
    name = "nonlinear"
    time_domain = True
    weighting = "none"
    executor = None

    def jet_function(self):
        return None

    def case_jet_function(self, road, speed_kmh):
        return None

    def detached(self):
        return self

    def __init__(self, params, friction=None, **options):
        self.params = params
        self.friction = params.nonlinear.friction if friction is None else friction
        self.options = options
        self._lin = LinearSpectral(params)
        self._shift = 0.1 * self.friction / 150.0
        self._scale = np.array([1.0, 1.0, 0.85])

    def grid(self, roads, speeds_kmh, gammas):
        return self._lin.grid(roads, speeds_kmh, np.asarray(gammas) + self._shift) * self._scale

    def submit_grid(self, roads, speeds_kmh, gammas):
        return Pending.ready(self.grid(roads, speeds_kmh, gammas))

    def function(self, road, speed_kmh):
        fn, p, hess = self._lin.function(road, speed_kmh)
        g = ca.MX.sym("gamma")
        q = ca.MX.sym("p", fn.size1_in(1))
        out = fn(g + self._shift, q) * ca.DM(self._scale)
        return ca.Function("standin", [g, q], [out]), p, hess


def fake_make_model(name, params, friction=None, **options):
    """``make_model`` with the stand-in for ``"nonlinear"``."""
    if name == "nonlinear":
        return StandInNonlinear(params, friction=friction, **options)
    return _real_make_model(name, params, friction=friction, **options)
