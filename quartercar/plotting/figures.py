"""Figures 2-5 of the paper, from a :class:`~quartercar.paper.PaperStudy`.

* Fig. 2: sigma_uz vs gamma, roads side by side, the four speeds, linear
  solid and non-linear (with friction) dashed, with the limit r_zg/6.
* Fig. 3: sigma_a and sigma_F vs gamma on road C (the middle road of the
  study), same line styles; the minimum of each curve is marked.
* Fig. 4: Qz vs gamma, linear model left, non-linear (with friction) right,
  one row per road; weight set 1 solid, set 2 dashed; the stretches where
  ``6 sigma_uz > r_zg`` are faded and each feasible optimum is marked.
* Fig. 5: as Fig. 4 with the non-linear model's friction off.

Every figure carries a footer saying that it was computed with assumed
parameters (and, in a quick run, that it is reduced). matplotlib is imported
only inside the functions, and figures are plain
:class:`matplotlib.figure.Figure` objects (no pyplot state, no GUI backend).
The axis helpers :func:`plot_sigma` and :func:`plot_qz` take a
:class:`~quartercar.optimize.SweepResult` and work on any axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from quartercar import __version__
from quartercar.criteria import TRAVEL_FACTOR
from quartercar.plotting.base import _ROAD_WORDS, _colour, _new_figure, _road_title, _tex
from quartercar.plotting.sweep import plot_qz, plot_sigma

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from quartercar.paper.study import PaperStudy


def _speed_handles(speeds: Sequence[float]) -> list[Any]:
    from matplotlib.lines import Line2D

    return [
        Line2D([], [], color=_colour(j), lw=2, label=f"V = {v:g} km/h")
        for j, v in enumerate(speeds)
    ]


def _style_handle(linestyle: str, label: str, **kw: Any) -> Any:
    from matplotlib.lines import Line2D

    return Line2D([], [], color="0.2", linestyle=linestyle, lw=1.6, label=label, **kw)


def _footer(fig: Figure, ps: PaperStudy) -> None:
    text = (
        f"quartercar {__version__}: paper case with assumed parameter values "
        "(DESIGN.md section 5; listed in report.md)"
        if ps.is_paper_case
        else f"quartercar {__version__}: custom case (parameters in results.json)"
    )
    fig.text(0.5, 0.004, text, ha="center", va="bottom", fontsize=7, color="0.35")
    if ps.quick:
        fig.text(
            0.5,
            0.2 / fig.get_figheight(),
            ps.quick_note,
            ha="center",
            va="bottom",
            fontsize=7.5,
            color="#B00000",
        )


def _legend(fig: Figure, ps: PaperStudy, title: str, row1: list[Any], row2: list[Any]) -> None:
    """Title and one legend above the panels: ``row1`` on its first line, ``row2`` below.

    The title is the legend's (constrained layout does not stack an outside
    legend below a suptitle).
    """
    from matplotlib.lines import Line2D

    n = max(len(row1), len(row2))
    blank = Line2D([], [], linestyle="none", label=" ")
    row1 = row1 + [blank] * (n - len(row1))
    row2 = row2 + [blank] * (n - len(row2))
    # matplotlib fills a legend column by column: interleave the two rows
    handles = [h for pair in zip(row1, row2, strict=True) for h in pair]
    fig.legend(
        handles=handles,
        loc="outside upper center",
        ncol=n,
        frameon=False,
        fontsize=9,
        title=("[QUICK RUN] " if ps.quick else "") + title,
        title_fontsize=11,
    )


def fig2_travel(ps: PaperStudy) -> Figure:
    """Fig. 2: sigma_uz vs gamma for each road, linear solid, non-linear dashed.

    Parameters
    ----------
    ps : PaperStudy
        The study run.
    """
    roads = ps.roads
    fig = _new_figure(3.6 * len(roads) + 0.6, 4.6, ps.quick)
    axes = fig.subplots(1, len(roads), squeeze=False)[0]
    limit_mm = 1000.0 * ps.study.travel_limit / TRAVEL_FACTOR
    letters = "abcdefgh"
    for i, (ax, road) in enumerate(zip(axes, roads, strict=True)):
        top = limit_mm
        for key, ls in (("linear", "-"), ("nonlinear", "--")):
            if ps.has(key):
                plot_sigma(ax, ps.sweeps[key], i, 2, linestyle=ls)
                top = max(top, 1000.0 * float(ps.sweeps[key].sigma[i, :, :, 2].max()))
        ax.axhline(limit_mm, color="black", linestyle="-.", linewidth=1.2)
        ax.set_ylim(0.0, 1.08 * top)
        ax.set_title(_road_title(letters[i], road), fontsize=10)
    styles = [_style_handle("-", "linear model")]
    if ps.has("nonlinear"):
        styles.append(_style_handle("--", _tex(ps.variant("nonlinear").label)))
    styles.append(
        _style_handle("-.", r"$r_{zg}/6$" + f" = {limit_mm:.0f} mm (limit of $6\\sigma_{{uz}}$)")
    )
    _legend(
        fig,
        ps,
        r"Fig. 2: standard deviation of suspension deflection $\sigma_{uz}$",
        _speed_handles(ps.study.speeds_kmh),
        styles,
    )
    _footer(fig, ps)
    return fig


def _middle_road(ps: PaperStudy) -> int:
    return ps.roads.index("C") if "C" in ps.roads else len(ps.roads) // 2


def fig3_sigmas(ps: PaperStudy) -> Figure:
    """Fig. 3: sigma_a and sigma_F vs gamma on road C, linear solid, non-linear dashed.

    Parameters
    ----------
    ps : PaperStudy
        The study run.
    """
    i = _middle_road(ps)
    road = ps.roads[i]
    fig = _new_figure(10.0, 4.8, ps.quick)
    axes = fig.subplots(1, 2)
    for ax, col, letter, what in zip(
        axes, (0, 1), "ab", ("sprung-mass acceleration", "dynamic tyre force"), strict=True
    ):
        for key, ls, filled in (("linear", "-", True), ("nonlinear", "--", False)):
            if ps.has(key):
                plot_sigma(
                    ax, ps.sweeps[key], i, col, linestyle=ls, mark_minimum=True, filled=filled
                )
        ax.set_title(f"({letter}) {what}, road {road}", fontsize=10)
    styles = [_style_handle("-", "linear model (minimum: filled dot)")]
    if ps.has("nonlinear"):
        styles.append(
            _style_handle("--", _tex(ps.variant("nonlinear").label) + " (minimum: open dot)")
        )
    _legend(
        fig,
        ps,
        r"Fig. 3: $\sigma_a$ and $\sigma_F$ vs relative damping, road "
        f"{road} ({_ROAD_WORDS.get(road, 'custom')})",
        _speed_handles(ps.study.speeds_kmh),
        styles,
    )
    _footer(fig, ps)
    return fig


def _qz_figure(ps: PaperStudy, key: str, number: int) -> Figure:
    roads = ps.roads
    cols = [k for k in ("linear", key) if ps.has(k)]
    fig = _new_figure(4.8 * len(cols) + 0.6, 3.1 * len(roads) + 1.4, ps.quick)
    axes = fig.subplots(len(roads), len(cols), squeeze=False, sharex=True)
    letters = "abcdefgh"
    w = ps.study.weights
    for i, road in enumerate(roads):
        lo = np.inf
        for c, k in enumerate(cols):
            ax = axes[i, c]
            plot_qz(ax, ps.sweeps[k], i, w, ps.study.travel_limit, ps.optima.get(k, ()))
            lo = min(lo, float(np.nanmin(ax.get_ylim()[0])))
            model = "linear model" if k == "linear" else _tex(ps.variant(k).label)
            ax.set_title(f"{_road_title(letters[i], road)}: {model}", fontsize=10)
            if i < len(roads) - 1:
                ax.set_xlabel("")
        for c in range(len(cols)):
            axes[i, c].set_ylim(lo, 101.0)
    line_styles = ("-", "--", ":", "-.")
    styles = [
        _style_handle(line_styles[n % 4], f"set {n + 1}: $w_k$ = {ws[0]:g}, $w_b$ = {ws[1]:g}")
        for n, ws in enumerate(w)
    ]
    styles.append(_style_handle("none", "optimum (NLP)", marker="o"))
    styles.append(_style_handle("-", r"faded: $6\sigma_{uz} > r_{zg}$", alpha=0.3))
    what = "with friction" if number == 4 else "friction off in the non-linear model"
    _legend(
        fig,
        ps,
        f"Fig. {number}: objective $Q_z$ vs relative damping ({what})",
        _speed_handles(ps.study.speeds_kmh),
        styles,
    )
    _footer(fig, ps)
    return fig


def fig4_qz(ps: PaperStudy) -> Figure:
    """Fig. 4: Qz vs gamma, linear left, non-linear with friction right.

    Parameters
    ----------
    ps : PaperStudy
        The study run.
    """
    return _qz_figure(ps, "nonlinear", 4)


def fig5_qz_no_friction(ps: PaperStudy) -> Figure:
    """Fig. 5: as Fig. 4, with the non-linear model's friction off.

    Parameters
    ----------
    ps : PaperStudy
        The study run.
    """
    return _qz_figure(ps, "nonlinear_no_friction", 5)


#: Output name to figure function.
FIGURES = {
    "fig2": fig2_travel,
    "fig3": fig3_sigmas,
    "fig4": fig4_qz,
    "fig5": fig5_qz_no_friction,
}
