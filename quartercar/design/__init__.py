"""Design studies beyond the paper: Pareto fronts, friction sweeps, the spread of
the optimum over road realisations, and the asymmetric damper."""

from quartercar.design.asymmetric import AsymmetricGrid, AsymmetricOptimum, optimize_asymmetric
from quartercar.design.friction import FrictionSweep, friction_sweep
from quartercar.design.pareto import ParetoFront, pareto_front
from quartercar.design.spread import OptimumSpread, optimum_spread

__all__ = [
    "AsymmetricGrid",
    "AsymmetricOptimum",
    "FrictionSweep",
    "OptimumSpread",
    "ParetoFront",
    "friction_sweep",
    "optimize_asymmetric",
    "optimum_spread",
    "pareto_front",
]
