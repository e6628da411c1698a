"""Axis helpers for a sweep: sigma and Qz against gamma on any axes."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from quartercar.criteria import TRAVEL_FACTOR
from quartercar.plotting.base import _GAMMA_LABEL, _SIGMA, _colour

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from quartercar.optimize.optimum import Optimum
    from quartercar.optimize.sweep import SweepResult


def plot_sigma(
    ax: Axes,
    result: SweepResult,
    road_index: int,
    column: int,
    *,
    linestyle: str = "-",
    mark_minimum: bool = False,
    filled: bool = True,
) -> None:
    """Plot one sigma (0: sigma_a, 1: sigma_F, 2: sigma_uz in mm) vs gamma, per speed.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    result : SweepResult
        The sweep.
    road_index : int
        Index of the road in ``result.roads``.
    column : int
        0: sigma_a, 1: sigma_F, 2: sigma_uz (drawn in mm).
    linestyle : str
        Line style.
    mark_minimum : bool
        Mark each curve's interior minimum.
    filled : bool
        Filled (True) or open minimum markers.
    """
    label, scale = _SIGMA[column]
    g = result.gammas
    for j, _v in enumerate(result.speeds_kmh):
        y = result.sigma[road_index, j, :, column] * scale
        ax.plot(g, y, linestyle=linestyle, color=_colour(j), linewidth=1.6)
        if mark_minimum:
            k = int(np.argmin(y))
            if 0 < k < len(g) - 1:
                ax.plot(
                    g[k],
                    y[k],
                    "o",
                    color=_colour(j),
                    markerfacecolor=_colour(j) if filled else "white",
                    markersize=5,
                    zorder=3,
                )
    ax.set_xlabel(_GAMMA_LABEL)
    ax.set_ylabel(label)
    ax.set_xlim(g[0], g[-1])
    ax.grid(True, alpha=0.3)


def plot_qz(
    ax: Axes,
    result: SweepResult,
    road_index: int,
    weights: Sequence[Sequence[float]],
    travel_limit: float,
    optima: Sequence[Optimum] = (),
) -> None:
    """Plot Qz [%] vs gamma per speed and weight set (set 1 solid, set 2 dashed, ...).

    Stretches with ``6 sigma_uz > r_zg`` are faded; the feasible optima in
    ``optima`` (for this road) are marked with dots.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    result : SweepResult
        The sweep.
    road_index : int
        Index of the road in ``result.roads``.
    weights : sequence of (float, float)
        The weight sets.
    travel_limit : float
        ``r_zg`` [m].
    optima : sequence of Optimum
        Optima to mark (those of this road).
    """
    from quartercar.criteria import qz_grid

    styles = ("-", "--", ":", "-.")
    q = qz_grid(result, weights)[road_index]
    g = result.gammas
    road = result.roads[road_index].name
    for j, _v in enumerate(result.speeds_kmh):
        ok = TRAVEL_FACTOR * result.sigma[road_index, j, :, 2] <= travel_limit
        for k, _w in enumerate(weights):
            ls = styles[k % len(styles)]
            ax.plot(g, q[j, k], linestyle=ls, color=_colour(j), linewidth=1.4, alpha=0.3)
            ax.plot(g, np.where(ok, q[j, k], np.nan), linestyle=ls, color=_colour(j), lw=1.6)
    for o in optima:
        if o.road != road or not o.feasible:
            continue
        j = list(result.speeds_kmh).index(o.speed_kmh)
        ax.plot(o.gamma, o.Qz, "o", color=_colour(j), markersize=4.5, zorder=3)
    ax.set_xlabel(_GAMMA_LABEL)
    ax.set_ylabel(r"$Q_z$ [%]")
    ax.set_xlim(g[0], g[-1])
    ax.grid(True, alpha=0.3)


def plot_sweep(result: SweepResult, road: str | None = None, axes: Any = None) -> Any:
    """sigma_a, sigma_F and sigma_uz against gamma for one road, one line per speed.

    ``road`` is the road's name (default: the sweep's first); ``axes`` three
    axes to draw on (default: a new figure). Returns the figure.

    Parameters
    ----------
    result : SweepResult
        The sweep.
    road : str, optional
        The road's name (default: the first).
    axes : sequence of three matplotlib.axes.Axes, optional
        Default: a new figure.
    """
    from quartercar.plotting.base import new_figure

    names = [r.name for r in result.roads]
    i = names.index(road) if road is not None else 0
    if axes is None:
        fig, axes = new_figure(figsize=(12.0, 3.6), ncols=3)
    else:
        fig = axes[0].figure
    for column, ax in enumerate(axes):
        plot_sigma(ax, result, i, column)
        ax.set_title(f"road {names[i]}, {result.model} model")
    axes[-1].legend([f"{v:g} km/h" for v in result.speeds_kmh], fontsize=8)
    return fig
