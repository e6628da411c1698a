"""Design studies beyond the paper: Pareto fronts, friction sweeps, the spread of
the optimum over road realisations, the asymmetric damper, and one design for a
whole usage profile (:func:`design`)."""

from quartercar.design.asymmetric import AsymmetricGrid, AsymmetricOptimum, optimize_asymmetric
from quartercar.design.friction import FrictionSweep, friction_sweep
from quartercar.design.pareto import ParetoFront, pareto_front
from quartercar.design.spread import OptimumSpread, optimum_spread
from quartercar.design.usage import CaseDesign, DesignResult, design

__all__ = [
    "AsymmetricGrid",
    "AsymmetricOptimum",
    "CaseDesign",
    "DesignResult",
    "FrictionSweep",
    "OptimumSpread",
    "ParetoFront",
    "design",
    "friction_sweep",
    "optimize_asymmetric",
    "optimum_spread",
    "pareto_front",
]
