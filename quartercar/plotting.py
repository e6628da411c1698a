"""Plotting helpers; matplotlib is imported only when a figure is made."""

from __future__ import annotations

from typing import Any

__all__ = ["new_figure"]

_SUBPLOT_KEYS = ("nrows", "ncols", "sharex", "sharey", "squeeze")


def new_figure(**kwargs: Any) -> tuple[Any, Any]:
    """A figure and its axes, without pyplot's global state (safe headless).

    ``nrows``, ``ncols``, ``sharex``, ``sharey`` and ``squeeze`` go to
    ``Figure.subplots``; everything else to ``Figure``.
    """
    from matplotlib.figure import Figure

    sub = {k: kwargs.pop(k) for k in _SUBPLOT_KEYS if k in kwargs}
    fig = Figure(**kwargs)
    return fig, fig.subplots(**sub)
