"""Plotting helpers; matplotlib is imported only when a figure is made."""

from __future__ import annotations

from typing import Any

__all__ = ["new_figure"]


def new_figure(**kwargs: Any) -> tuple[Any, Any]:
    """A figure and axes without pyplot's global state (safe headless)."""
    from matplotlib.figure import Figure

    nrows = kwargs.pop("nrows", 1)
    ncols = kwargs.pop("ncols", 1)
    fig = Figure(**kwargs)
    axes = fig.subplots(nrows, ncols)
    return fig, axes
