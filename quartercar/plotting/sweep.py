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


#: Line style of weight set k (set 1 solid, set 2 dashed, ...).
SET_LINESTYLES = ("-", "--", "-.", (0, (5, 1, 1, 1, 1, 1)))


#: Marker of weight set k's optimum (set 1 circle, set 2 square, ...).
SET_MARKERS = ("o", "s", "^", "D")


#: The travel limit ``r_zg / 6`` drawn on the sigma_uz panels (in mm).
TRAVEL_LINE = {
    "color": "0.35",
    "linestyle": (0, (6, 3)),
    "linewidth": 1.0,
    "label": r"$r_{zg}/6$ (limit of $\sigma_{uz}$)",
}


#: How a stretch with ``6 sigma_uz > r_zg`` is drawn: thin, dotted, pale.
INFEASIBLE_STYLE = {"linestyle": ":", "linewidth": 0.9, "alpha": 0.65}


def plot_qz(
    ax: Axes,
    result: SweepResult,
    road_index: int,
    weights: Sequence[Sequence[float]],
    travel_limit: float,
    optima: Sequence[Optimum] = (),
    *,
    note: bool = True,
) -> list[Optimum]:
    """Plot Qz [%] vs gamma per speed and weight set (set 1 solid, set 2 dashed, ...).

    Stretches with ``6 sigma_uz > r_zg`` are drawn thin and dotted
    (:data:`INFEASIBLE_STYLE`); the optima in ``optima`` (for this road) are
    marked, a marker per weight set (:data:`SET_MARKERS`); an infeasible
    optimum (no gamma keeps ``6 sigma_uz <= r_zg``) is marked ``x`` at its
    closest gamma and, with ``note``, named in a note in the panel.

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
        Optima to mark (those of other roads are skipped).
    note : bool
        Write the note naming the infeasible cases.

    Returns
    -------
    list of Optimum
        The infeasible optima of this road.
    """
    from quartercar.criteria import qz_grid

    q = qz_grid(result, weights)[road_index]
    g = result.gammas
    road = result.roads[road_index].name
    for j, _v in enumerate(result.speeds_kmh):
        bad = TRAVEL_FACTOR * result.sigma[road_index, j, :, 2] > travel_limit
        # the dotted stretch reaches the neighbouring grid points, so that it joins the line
        near = bad | np.r_[bad[1:], False] | np.r_[False, bad[:-1]]
        for k, _w in enumerate(weights):
            ls = SET_LINESTYLES[k % len(SET_LINESTYLES)]
            ax.plot(g, np.where(~bad, q[j, k], np.nan), linestyle=ls, color=_colour(j), lw=1.6)
            if bad.any():
                ax.plot(g, np.where(near, q[j, k], np.nan), color=_colour(j), **INFEASIBLE_STYLE)
    sets = [tuple(w) for w in weights]
    infeasible = []
    for o in optima:
        if o.road != road:
            continue
        j = list(result.speeds_kmh).index(o.speed_kmh)
        if not o.feasible:
            infeasible.append(o)
            ax.plot(o.gamma, o.Qz, "x", color=_colour(j), ms=7, mew=1.8, zorder=4, clip_on=False)
            continue
        k = sets.index(tuple(o.weights)) if tuple(o.weights) in sets else 0
        marker = SET_MARKERS[k % len(SET_MARKERS)]
        ax.plot(o.gamma, o.Qz, marker, color=_colour(j), ms=5, mec="white", mew=0.6, zorder=3)
    if note and infeasible:
        ax.text(
            0.98,
            0.04,
            infeasible_note(infeasible, sets),
            transform=ax.transAxes,
            ha="right",
            va="bottom",
            multialignment="left",
            fontsize=7,
            color="#B00000",
            bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "#B00000", "lw": 0.6},
            zorder=5,
        )
    ax.set_xlabel(_GAMMA_LABEL)
    ax.set_ylabel(r"$Q_z$ [%]")
    ax.set_xlim(g[0], g[-1])
    ax.grid(True, alpha=0.3)
    return infeasible


def infeasible_note(infeasible: Sequence[Optimum], sets: Sequence[tuple[float, ...]]) -> str:
    """The note naming the infeasible cases of one panel, one line per speed.

    Parameters
    ----------
    infeasible : sequence of Optimum
        The infeasible optima (of one road).
    sets : sequence of tuple
        The weight sets, to number them.
    """
    by_speed: dict[float, list[Optimum]] = {}
    for o in infeasible:
        by_speed.setdefault(o.speed_kmh, []).append(o)
    lines = []
    for v, opts in by_speed.items():
        names = ", ".join(
            str(sets.index(tuple(o.weights)) + 1) if tuple(o.weights) in sets else "?" for o in opts
        )
        o = opts[0]
        lines.append(
            f"INFEASIBLE, {v:g} km/h (set {names}):\n"
            f"$6\\sigma_{{uz}} > r_{{zg}}$ for every $\\gamma$;\n"
            f"$\\times$: closest $\\gamma$ = {o.gamma:.2f} (by {-1000.0 * o.travel_margin:.1f} mm)"
        )
    return "\n".join(lines)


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
        fig, axes = new_figure(figsize=(12.0, 3.6), ncols=3, layout="constrained")
    else:
        fig = axes[0].figure
    for column, ax in enumerate(axes):
        plot_sigma(ax, result, i, column)
        ax.set_title(f"road {names[i]}, {result.model} model")
    axes[-1].legend([f"{v:g} km/h" for v in result.speeds_kmh], fontsize=8)
    return fig


def plot_optimum(optimum: Optimum, ax: Any = None, sweep: SweepResult | None = None) -> Any:
    """One optimum on Qz against gamma: the NLP's (circle) and the grid's (square).

    Parameters
    ----------
    optimum : Optimum
        The optimum.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default: a new figure).
    sweep : SweepResult, optional
        The sweep it came from: its Qz curves of the optimum's road and
        weight set are drawn too.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from quartercar.plotting.base import new_figure

    if ax is None:
        fig, ax = new_figure(figsize=(6.0, 4.0), layout="constrained")
    else:
        fig = ax.figure
    label = f"{optimum.road}, {optimum.speed_kmh:g} km/h, w = {optimum.weights[0]:g}/"
    label += f"{optimum.weights[1]:g}"
    if sweep is not None:
        names = [r.name for r in sweep.roads]
        i = names.index(optimum.road)
        j = next(k for k, v in enumerate(sweep.speeds_kmh) if v == optimum.speed_kmh)
        q = sweep.qz(optimum.weights)[i, j]
        ax.plot(sweep.gammas, q, color=_colour(j), lw=1.4, label=f"Qz, {label}")
    ax.plot(optimum.gamma, optimum.Qz, "o", color="k", ms=6, label="NLP optimum")
    ax.plot(optimum.gamma_grid, optimum.Qz_grid, "s", mfc="none", color="k", ms=7, label="grid")
    ax.set_xlabel(_GAMMA_LABEL)
    ax.set_ylabel(r"$Q_z$ [%]")
    ax.set_title(label, loc="left", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_sweep_qz(result: SweepResult, study: Any = None, optima: Sequence[Optimum] = ()) -> Any:
    """sigma_a, sigma_F, sigma_uz and Qz against gamma, one row per road (a new figure).

    Parameters
    ----------
    result : SweepResult
        The sweep.
    study : Study, optional
        Its weight sets and travel limit (for Qz and the infeasible stretches);
        default: the sweep's own (``result.weights``, ``result.travel_limit``).
    optima : sequence of Optimum
        Optima to mark on the Qz panels.
    """
    from quartercar.plotting.base import new_figure

    study = result if study is None else study

    n = len(result.roads)
    fig, axes = new_figure(
        figsize=(15.0, 3.4 * n + 0.8), nrows=n, ncols=4, squeeze=False, layout="constrained"
    )
    from matplotlib.lines import Line2D

    from quartercar.plotting.base import SPEED_COLOURS

    limit = study.travel_limit
    for i, road in enumerate(result.roads):
        for column in range(3):
            plot_sigma(axes[i][column], result, i, column)
        if limit is not None:  # the travel limit on sigma_uz: 6 sigma_uz <= r_zg
            axes[i][2].axhline(1000.0 * limit / TRAVEL_FACTOR, **TRAVEL_LINE)
        mine = [o for o in optima if o.road == road.name]
        plot_qz(axes[i][3], result, i, study.weights, limit, mine)
        axes[i][0].set_title(f"road {road.name}, {result.model} model", loc="left", fontsize=9)
    handles = [
        Line2D([], [], color=SPEED_COLOURS[j % len(SPEED_COLOURS)], label=f"{v:g} km/h")
        for j, v in enumerate(result.speeds_kmh)
    ] + [
        Line2D([], [], color="k", linestyle=style, label=f"Qz, w = {w[0]:g}/{w[1]:g}")
        for style, w in zip(SET_LINESTYLES, study.weights, strict=False)
    ]
    if limit is not None:
        handles.append(Line2D([], [], **TRAVEL_LINE))
    # one legend below the panels, outside every axes: it covers no curve
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize=8)
    title = f"{result.model} model" + (f"; {result.vehicle}" if result.vehicle else "")
    fig.suptitle(title, fontsize=10)
    return fig
