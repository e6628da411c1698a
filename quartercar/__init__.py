"""quartercar: optimal passive-suspension damping with quarter-car models.

After Z. Lozia and P. Zdanowicz (2016), *Optimization of damping in the
passive automotive suspension system with using two quarter-car models*,
IOP Conf. Ser.: Mater. Sci. Eng. 148.
"""

from .errors import (
    InputFileError,
    NumericsError,
    ParameterError,
    QuartercarError,
    SimulationDivergedError,
    SolverError,
)
from .parameters import ISO_CLASSES, NonlinearParams, Params, Road, Study, Vehicle, paper_case

__version__ = "0.1.0"

__all__ = [
    "ISO_CLASSES",
    "InputFileError",
    "NonlinearParams",
    "NumericsError",
    "ParameterError",
    "Params",
    "QuartercarError",
    "Road",
    "SimulationDivergedError",
    "SolverError",
    "Study",
    "Vehicle",
    "__version__",
    "paper_case",
]
