"""Figures of the design studies and the sensitivity analysis."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from quartercar.design.asymmetric import AsymmetricGrid, AsymmetricOptimum
    from quartercar.design.friction import FrictionSweep
    from quartercar.design.pareto import ParetoFront
    from quartercar.design.spread import OptimumSpread
    from quartercar.optimize.sensitivity import Sensitivity


def plot_pareto(fronts: Sequence[ParetoFront], ax: Any = None) -> Any:
    """sigma_F against sigma_a for each front, optima marked and labelled by w_k.

    Parameters
    ----------
    fronts : sequence of ParetoFront
        The fronts to draw.
    ax : matplotlib.axes.Axes, optional
        Default: a new figure.
    """
    if ax is None:
        from quartercar.plotting.base import new_figure

        _, ax = new_figure(figsize=(6.5, 4.5))
    for front, style in zip(fronts, ("-", "--", "-.", ":") * 4, strict=False):
        (line,) = ax.plot(
            front.sigma_a,
            front.sigma_F,
            style,
            label=f"{front.model}, road {front.road}, {front.speed_kmh:g} km/h",
        )
        xs = [o.sigma_a for o in front.optima]
        ys = [o.sigma_F for o in front.optima]
        ax.plot(xs, ys, "o", color=line.get_color(), ms=4)
        for o, dy in ((front.optima[0], -12), (front.optima[-1], 6)):
            ax.annotate(
                f"$w_k$={o.weights[0]:g}",
                (o.sigma_a, o.sigma_F),
                fontsize=7,
                xytext=(6, dy),
                textcoords="offset points",
                color=line.get_color(),
            )
        for g_mark in (front.gammas[0], front.gammas[len(front.gammas) // 2], front.gammas[-1]):
            k = int(np.argmin(np.abs(front.gammas - g_mark)))
            ax.annotate(
                f"$\\gamma$={front.gammas[k]:.2f}",
                (front.sigma_a[k], front.sigma_F[k]),
                fontsize=7,
                xytext=(4, -10),
                textcoords="offset points",
                color="0.3",
            )
    ax.set_xlabel(r"$\sigma_a$ [m/s$^2$]")
    ax.set_ylabel(r"$\sigma_F$ [N]")
    ax.set_title("Comfort-safety trade-off over $\\gamma$ (dots: optima of $Q_z$)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def plot_friction_sweep(fs: FrictionSweep, axes: Any = None) -> Any:
    """gamma* against F_T, one panel per road, one line per speed.

    Parameters
    ----------
    fs : FrictionSweep
        The sweep.
    axes : sequence of matplotlib.axes.Axes, optional
        One per road; default: a new figure.
    """
    if axes is None:
        from quartercar.plotting.base import new_figure

        _, axes = new_figure(figsize=(4 * len(fs.roads), 3.6), ncols=len(fs.roads), sharey=True)
    axes = np.atleast_1d(axes)
    for r, (ax, road) in enumerate(zip(axes, fs.roads, strict=True)):
        for v, speed in enumerate(fs.speeds_kmh):
            ok = fs.feasible[:, r, v]
            (line,) = ax.plot(fs.friction, fs.gamma[:, r, v], "-", label=f"{speed:g} km/h")
            if not ok.all():
                ax.plot(fs.friction[~ok], fs.gamma[~ok, r, v], "x", color=line.get_color())
        ax.set_title(f"road {road}")
        ax.set_xlabel(r"dry friction $F_T$ [N]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(r"optimum $\gamma^*$ [-]")
    axes[-1].legend(fontsize=8, title=f"w = {fs.weights[0]:g}/{fs.weights[1]:g}")
    return axes


def plot_spread(spread: OptimumSpread, ax: Any = None) -> Any:
    """gamma* per realisation, mean and 95 % intervals against road length.

    Parameters
    ----------
    spread : OptimumSpread
        The spread.
    ax : matplotlib.axes.Axes, optional
        Default: a new figure.
    """
    if ax is None:
        from quartercar.plotting.base import new_figure

        _, ax = new_figure(figsize=(6, 4))
    for j in range(spread.gammas.shape[1]):
        ax.plot(spread.lengths, spread.gammas[:, j], ".", color="0.6", ms=4)
    ax.plot(spread.lengths, spread.mean, "k-", label="mean")
    ax.fill_between(
        spread.lengths,
        spread.interval[:, 0],
        spread.interval[:, 1],
        alpha=0.2,
        label="95 % interval, one realisation",
    )
    ax.fill_between(
        spread.lengths,
        spread.ci_mean[:, 0],
        spread.ci_mean[:, 1],
        alpha=0.4,
        label="95 % CI of the mean",
    )
    ax.set_xscale("log")
    ax.set_xlabel("road length [m]")
    ax.set_ylabel(r"optimum $\gamma^*$ [-]")
    ax.set_title(
        f"road {spread.road}, {spread.speed_kmh:g} km/h, {spread.gammas.shape[1]} realisations"
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def plot_tornado(sens: Sensitivity, ax: Any = None) -> Any:
    """Horizontal bar chart of the elasticities of gamma*, largest on top.

    Parameters
    ----------
    sens : Sensitivity
        The sensitivity of the optimum.
    ax : matplotlib.axes.Axes, optional
        Default: a new figure.
    """
    if ax is None:
        from quartercar.plotting.base import new_figure

        _, ax = new_figure(figsize=(6, 4))
    items = sorted(sens.elasticity.items(), key=lambda kv: abs(kv[1]))
    labels = [k for k, _ in items]
    values = [v for _, v in items]
    colors = ["tab:red" if v < 0 else "tab:blue" for v in values]
    ax.barh(labels, values, color=colors)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel(r"elasticity $(\theta/\gamma^*)\,\partial\gamma^*/\partial\theta$ [-]")
    opt = sens.optimum
    ax.set_title(
        f"{opt.model}, road {opt.road}, {opt.speed_kmh:g} km/h, "
        f"w = {opt.weights[0]:g}/{opt.weights[1]:g}: $\\gamma^*$ = {sens.gamma:.3f}"
    )
    ax.grid(axis="x", alpha=0.3)
    return ax


def plot_asymmetric(
    grid: AsymmetricGrid, optimum: AsymmetricOptimum | None = None, ax: Any = None
) -> Any:
    """Qz over ``(gamma, r)`` (log r axis), the infeasible region hatched, the optima marked.

    Parameters
    ----------
    grid : AsymmetricGrid
        The 2-D grid.
    optimum : AsymmetricOptimum, optional
        Marked with the grid optimum.
    ax : matplotlib.axes.Axes, optional
        Default: a new figure.
    """
    if ax is None:
        from quartercar.plotting.base import new_figure

        _, ax = new_figure(figsize=(6.4, 4.6))
    gg, rr = np.meshgrid(grid.gammas, grid.ratios, indexing="ij")
    cs = ax.contourf(gg, rr, grid.qz, levels=20, cmap="viridis")
    ax.figure.colorbar(cs, ax=ax, label="$Q_z$ [%]")
    if not grid.feasible.all():
        ax.contourf(
            gg, rr, (~grid.feasible).astype(float), levels=[0.5, 1.5], colors="none", hatches=["//"]
        )
        ax.contour(gg, rr, grid.feasible.astype(float), levels=[0.5], colors="w", linewidths=1.0)
    i, j = grid.best()
    ax.plot(
        grid.gammas[i], grid.ratios[j], "s", mfc="none", mec="w", ms=10, label="2-D grid optimum"
    )
    if optimum is not None:
        ax.plot(optimum.gamma, optimum.ratio, "r*", ms=12, label="NLP optimum")
        if math.isfinite(optimum.gamma_symmetric):
            ax.plot(optimum.gamma_symmetric, 1.0, "wo", ms=6, label="symmetric optimum")
    ax.axhline(1.0, color="w", lw=0.6, ls=":")
    ax.set_yscale("log")
    ax.set_yticks(grid.ratios, [f"{r:.3g}" for r in grid.ratios])
    ax.minorticks_off()
    ax.set_xlabel(r"relative damping $\gamma$ (mean slope) [-]")
    ax.set_ylabel(r"rebound/compression ratio $r = \kappa_r/\kappa_c$ [-]")
    ax.set_title(
        f"non-linear, $F_T$ = {grid.friction:g} N, road {grid.road}, {grid.speed_kmh:g} km/h, "
        f"w = {grid.weights[0]:g}/{grid.weights[1]:g}"
    )
    ax.legend(loc="upper right", fontsize=8)
    return ax
