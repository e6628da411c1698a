"""Figures of a usage-profile design: J along each design variable through the
optimum (feasible region shaded), and each case's Qz at the design beside the
Qz of its own optimum.
"""

from __future__ import annotations

from typing import Any

import numpy as np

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
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 4))
        ax.set_ylabel("J [%]")
        ax.set_title(f"J along {name} (feasible shaded)", fontsize=9)
        ax.legend(fontsize=7)


def plot_cases(result: Any, ax: Any) -> None:
    """Each case's Qz at the design beside its own single-case optimum."""
    n = len(result.cases)
    idx = np.arange(n)
    at = [c.Qz for c in result.cases]
    own = [np.nan if c.own_Qz is None else c.own_Qz for c in result.cases]
    ax.bar(idx - 0.2, at, width=0.4, label="at the design", color="tab:blue")
    ax.bar(idx + 0.2, own, width=0.4, label="own optimum", color="tab:orange")
    labels = [
        f"{c.road} {c.speed_kmh:g}\n+{c.extra_mass:g} kg\np={c.probability:.2f}"
        for c in result.cases
    ]
    ax.set_xticks(idx, labels, fontsize=7)
    values = np.concatenate([at, own])
    lo, hi = np.nanmin(values), np.nanmax(values)
    ax.set_ylim(max(0.0, lo - 2.0), hi + 0.5)
    ax.set_ylabel("Qz [%]")
    ax.set_title("cost of the compromise per case", fontsize=9)
    ax.legend(fontsize=7)


def plot_design(result: Any, axes: Any = None) -> Any:
    """Both panels of a :class:`~quartercar.design.usage.DesignResult`; returns the figure.

    ``axes``: a sequence of ``len(result.sections) + 1`` axes, or None for a
    new figure.
    """
    n = len(result.sections) + 1
    if axes is None:
        fig, axes = new_figure(figsize=(4.2 * n, 3.6), ncols=n, squeeze=False)
        axes = axes[0]
    else:
        fig = np.ravel(axes)[0].figure
    axes = list(np.ravel(axes))
    plot_sections(result, axes[:-1])
    plot_cases(result, axes[-1])
    return fig
