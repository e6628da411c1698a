"""Where a result came from: the parameters, their file, the options and the
software, in one JSON-ready record that every output carries."""

from __future__ import annotations

import hashlib
import platform
from dataclasses import asdict
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from quartercar.io import to_jsonable
from quartercar.parameters.assumed import assumed_in_use, case_name
from quartercar.parameters.core import Params

__all__ = ["file_provenance", "provenance"]


def provenance(params: Params, options: Any = None) -> dict[str, Any]:
    """The record of a run, for results.json and every ``--json`` output.

    Parameters
    ----------
    params : Params
        The parameters used (with the file they were read from, if any).
    options : Settings, dict or None
        The numerical settings and model options the run used (the model,
        dt, settling time, comfort weighting); friction, road length and
        seed are in ``params``.

    Returns
    -------
    dict
        ``case`` (``"paper case"`` or ``"custom case"``), ``assumed`` (the
        assumed values in use), ``parameters`` (the full set: the vehicle
        with its non-linear characteristics, and the study with its roads,
        SI units), ``parameter_file`` (``path`` and
        ``sha256``, or None), ``model_options``, the quartercar, CasADi and
        numpy versions, and ``time_utc`` (ISO 8601).
    """
    if options is not None and hasattr(options, "to_dict"):
        options = options.to_dict()
    record = asdict(params)
    for key in ("source", "source_sha256"):
        record.pop(key, None)
    return {
        "case": case_name(params),
        "assumed": assumed_in_use(params),
        "parameters": to_jsonable(record),
        "parameter_file": None
        if params.source is None
        else {"path": params.source, "sha256": params.source_sha256},
        "model_options": to_jsonable(options),
        **_software(),
    }


def file_provenance(path: str | Path) -> dict[str, Any]:
    """The record of a run on an input file without parameters (``classify``).

    Parameters
    ----------
    path : path
        The input file.

    Returns
    -------
    dict
        ``input_file`` (``path`` and ``sha256``), the quartercar, CasADi,
        numpy and Python versions and ``time_utc``.
    """
    digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()
    return {"input_file": {"path": str(path), "sha256": digest}, **_software()}


def _software() -> dict[str, Any]:
    """The versions of the software and the time of the run."""
    import casadi
    import numpy

    from quartercar import __version__

    return {
        "quartercar_version": __version__,
        "casadi_version": casadi.__version__,
        "numpy_version": numpy.__version__,
        "python_version": platform.python_version(),
        "time_utc": datetime.now(UTC).isoformat(timespec="seconds"),
    }
