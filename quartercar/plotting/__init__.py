"""Figures. matplotlib is imported only when a figure is made; figures are plain
:class:`matplotlib.figure.Figure` objects (no pyplot state). Result objects
offer the same figures through their ``.plot()``."""

from quartercar.plotting.base import SPEED_COLOURS, figure_bytes, new_figure
from quartercar.plotting.design import (
    plot_asymmetric,
    plot_friction_sweep,
    plot_pareto,
    plot_spread,
    plot_tornado,
)
from quartercar.plotting.figures import (
    FIGURES,
    fig2_travel,
    fig3_sigmas,
    fig4_qz,
    fig5_qz_no_friction,
)
from quartercar.plotting.sweep import plot_qz, plot_sigma, plot_sweep, plot_sweep_qz

__all__ = [
    "FIGURES",
    "SPEED_COLOURS",
    "fig2_travel",
    "fig3_sigmas",
    "fig4_qz",
    "fig5_qz_no_friction",
    "figure_bytes",
    "new_figure",
    "plot_asymmetric",
    "plot_friction_sweep",
    "plot_pareto",
    "plot_qz",
    "plot_sigma",
    "plot_sweep",
    "plot_sweep_qz",
    "plot_spread",
    "plot_tornado",
]
