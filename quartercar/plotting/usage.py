"""Figures of a usage-profile design: J along each design variable through the
optimum (feasible region shaded), and each case's Qz at the design beside the
Qz of its own optimum.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.ticker import MaxNLocator

from quartercar.plotting.base import new_figure
from quartercar.units import unit


def _shade(ax: Any, x: np.ndarray, ok: np.ndarray) -> None:
    """Shade the runs of feasible points of a section."""
    start = None
    for k, flag in enumerate(ok):
        if flag and start is None:
            start = k
        if start is not None and (not flag or k == len(ok) - 1):
            end = k if flag else k - 1
            ax.axvspan(x[start], x[end], color="tab:green", alpha=0.12, lw=0)
            start = None


def plot_sections(result: Any, axes: Any) -> None:
    """J [%] along each design variable through the design, one axis each."""
    for ax, (name, sec) in zip(np.ravel(axes), result.sections.items(), strict=False):
        x = np.asarray(sec["values"], dtype=float)
        ax.plot(x, sec["J"], color="tab:blue", lw=1.5, label="J")
        _shade(ax, x, np.asarray(sec["feasible"], dtype=bool))
        ax.plot([result.design[name]], [result.objective], "o", color="tab:red", label="design")
        ax.set_xlabel(f"{name} [{unit(name) or '-'}]")
        # plain numbers (no "1e4" offset to read off a corner), few enough not to touch
        ax.ticklabel_format(axis="x", style="plain", useOffset=False)
        ax.xaxis.set_major_locator(MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))
        ax.set_ylabel("J [%]")
        ax.set_title(f"J along {name} (feasible shaded)", fontsize=9)
        ax.legend(fontsize=7)


def plot_cases(result: Any, ax: Any) -> None:
    """The cost of the compromise per case: its own optimum's Qz less its Qz at the
    design [percentage points], as bars from zero (each case's Qz is in the table)."""
    n = len(result.cases)
    idx = np.arange(n)
    # a case's own optimum is at least as good as the design (to the NLP's tolerance)
    cost = np.array(
        [np.nan if c.own_Qz is None else max(c.own_Qz - c.Qz, 0.0) for c in result.cases]
    )
    bars = ax.bar(idx, np.nan_to_num(cost), width=0.6, color="tab:orange")
    ax.bar_label(bars, labels=["-" if np.isnan(c) else f"{c:.2f}" for c in cost], fontsize=7)
    labels = [
        f"{c.road} {c.speed_kmh:g}\n+{c.extra_mass:g} kg\np={c.probability:.2f}"
        for c in result.cases
    ]
    ax.set_xticks(idx, labels, fontsize=7)
    top = np.nanmax(cost) if np.isfinite(cost).any() else 0.0
    ax.set_ylim(0.0, max(top, 1e-3) * 1.25)  # bars start at zero: no truncated axis
    ax.set_xlim(-0.6, n - 0.4)
    ax.set_ylabel("Qz lost [% points]")
    ax.set_title(
        "cost of the compromise per case\n(own optimum's Qz less Qz at the design)", fontsize=9
    )


def plot_design(result: Any, axes: Any = None) -> Any:
    """Both panels of a :class:`~quartercar.design.usage.DesignResult`; returns the figure.

    ``axes``: a sequence of ``len(result.sections) + 1`` axes, or None for a
    new figure.
    """
    n = len(result.sections) + 1
    if axes is None:
        # the cases' panel widens with the cases, so that their labels never touch
        wide = max(4.2, 0.75 * len(result.cases))
        fig, axes = new_figure(
            figsize=(4.2 * (n - 1) + wide, 3.8),
            ncols=n,
            squeeze=False,
            width_ratios=[4.2] * (n - 1) + [wide],
            layout="constrained",
        )
        axes = axes[0]
    else:
        fig = np.ravel(axes)[0].figure
    axes = list(np.ravel(axes))
    plot_sections(result, axes[:-1])
    plot_cases(result, axes[-1])
    return fig
