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
from quartercar.plotting.sweep import (
    INFEASIBLE_STYLE,
    SET_LINESTYLES,
    SET_MARKERS,
    plot_qz,
    plot_sigma,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from quartercar.paper.study import PaperStudy


def _speed_handles(speeds: Sequence[float]) -> list[Any]:
    from matplotlib.lines import Line2D

    return [
        Line2D([], [], color=_colour(j), lw=2, label=f"V = {v:g} km/h")
        for j, v in enumerate(speeds)
    ]


#: Heights [in] of the figure title and of each legend row above the panels.
_TITLE_IN, _ROW_IN = 0.34, 0.25


#: Panel letters, row by row.
_LETTERS = "abcdefghijklmnopqrstuvwxyz"


def _style_handle(linestyle: Any = "-", label: str = "", **kw: Any) -> Any:
    from matplotlib.lines import Line2D

    kw = {"color": "0.2", "linestyle": linestyle, "lw": 1.6, **kw}
    return Line2D([], [], label=label, **kw)


def _footer(fig: Figure, ps: PaperStudy) -> None:
    text = (
        f"quartercar {__version__}: paper case with assumed parameter values "
        "(docs/model.md; listed in report.md)"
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


def _legend(fig: Figure, ps: PaperStudy, title: str, *rows: list[Any]) -> None:
    """Title and one legend line per row of handles, above the panels.

    Each row is its own legend, centred, so that its entries are evenly
    spaced (one legend of several rows aligns them in columns, as wide as
    the widest entry of each). The panels are laid out below (the
    constrained layout's rectangle is lowered to leave the strip free).
    """
    height = fig.get_figheight()
    top = _TITLE_IN + _ROW_IN * len(rows) + 0.06
    engine = fig.get_layout_engine()
    left, bottom, width, _ = engine.get()["rect"]
    engine.set(rect=(left, bottom, width, 1.0 - bottom - top / height))
    fig.text(
        0.5,
        1.0 - 0.06 / height,
        ("[QUICK RUN] " if ps.quick else "") + title,
        ha="center",
        va="top",
        fontsize=11,
    )
    for n, row in enumerate(rows):
        fig.legend(
            handles=row,
            loc="upper center",
            bbox_to_anchor=(0.5, 1.0 - (_TITLE_IN + _ROW_IN * n) / height),
            ncol=len(row),
            frameon=False,
            fontsize=9,
            borderaxespad=0.0,
            borderpad=0.2,
            handlelength=2.4,
            columnspacing=2.2,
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
    for i, (ax, road) in enumerate(zip(axes, roads, strict=True)):
        top = 0.0
        for key, ls in (("linear", "-"), ("nonlinear", "--")):
            if ps.has(key):
                plot_sigma(ax, ps.sweeps[key], i, 2, linestyle=ls)
                top = max(top, 1000.0 * float(ps.sweeps[key].sigma[i, :, :, 2].max()))
        # the y-range fits the data; a limit above it is pointed at, not drawn
        ax.set_ylim(0.0, 1.08 * top)
        if limit_mm <= 1.08 * top:
            ax.axhline(limit_mm, color="black", linestyle="-.", linewidth=1.2)
        else:
            _limit_above(ax, limit_mm)
        ax.set_title(_road_title(_LETTERS[i], road), fontsize=10)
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


def _limit_above(ax: Any, limit_mm: float) -> None:
    """An arrow at the top of ``ax`` pointing at the limit r_zg/6, above the y-range."""
    ax.annotate(
        f"limit $r_{{zg}}/6$ = {limit_mm:.0f} mm\n(above the range)",
        xy=(0.8, 1.0),
        xycoords="axes fraction",
        xytext=(0.8, 0.8),
        textcoords="axes fraction",
        ha="center",
        va="center",
        fontsize=8,
        arrowprops={"arrowstyle": "-|>", "color": "black", "lw": 1.2, "linestyle": "-."},
        bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": "none"},
    )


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


def _zoom_inset(ax: Any, result: Any, i: int, ps: PaperStudy, optima: Sequence[Any]) -> Any:
    """An inset zoomed on the curves' peaks when they crowd within the panel, else None.

    The peaks crowd when their spread is under a sixth of the panel's
    y-range: then the curves merge at the panel's scale. The inset spans the
    peaks' and the optima's gamma range (two grid steps either side) and
    their Qz values.
    """
    from quartercar.criteria import qz_grid

    q = qz_grid(result, ps.study.weights)[i]  # (speeds, sets, gammas)
    lo, hi = ax.get_ylim()
    peaks = q.max(axis=-1)
    if float(peaks.max() - peaks.min()) >= (hi - lo) / 6.0:
        return None
    g = result.gammas
    step = float(g[1] - g[0]) if len(g) > 1 else 0.05
    road = result.roads[i].name
    at = np.r_[
        g[q.argmax(axis=-1)].ravel(), [o.gamma for o in optima if o.road == road and o.feasible]
    ]
    x0, x1 = max(g[0], float(at.min()) - 2 * step), min(g[-1], float(at.max()) + 2 * step)
    # from the lowest peak or marked optimum, less half their spread (at least 0.5 %), to
    # the top: the peaks fill the inset
    y1 = float(peaks.max())
    base = min([float(peaks.min())] + [o.Qz for o in optima if o.road == road and o.feasible])
    y0 = base - max(0.5 * (y1 - base), 0.5)
    pad = 0.08 * (y1 - y0)
    inset = ax.inset_axes((0.2, 0.07, 0.36, 0.45))
    feasible = [o for o in optima if o.feasible]  # the x of the others is in the panel
    plot_qz(inset, result, i, ps.study.weights, ps.study.travel_limit, feasible, note=False)
    inset.set_xlim(x0, x1)
    inset.set_ylim(y0 - pad, y1 + pad)
    inset.set_xlabel("")
    inset.set_ylabel("")
    inset.tick_params(labelsize=7, pad=1)
    ax.indicate_inset_zoom(inset, edgecolor="0.4")
    return inset


def _qz_figure(ps: PaperStudy, key: str, number: int) -> Figure:
    roads = ps.roads
    cols = [k for k in ("linear", key) if ps.has(k)]
    fig = _new_figure(4.8 * len(cols) + 0.6, 3.1 * len(roads) + 1.4, ps.quick)
    axes = fig.subplots(len(roads), len(cols), squeeze=False, sharex=True)
    w = ps.study.weights
    infeasible = False
    for i, road in enumerate(roads):
        lo = np.inf
        for c, k in enumerate(cols):
            ax = axes[i, c]
            bad = plot_qz(ax, ps.sweeps[k], i, w, ps.study.travel_limit, ps.optima.get(k, ()))
            infeasible = infeasible or bool(bad)
            lo = min(lo, float(np.nanmin(ax.get_ylim()[0])))
            model = "linear model" if k == "linear" else _tex(ps.variant(k).label)
            letter = _LETTERS[i * len(cols) + c]  # row by row: a, b in the first row, ...
            ax.set_title(f"{_road_title(letter, road)}: {model}", fontsize=10)
            if i < len(roads) - 1:
                ax.set_xlabel("")
        for c, k in enumerate(cols):
            axes[i, c].set_ylim(lo, 101.0)
            _zoom_inset(axes[i, c], ps.sweeps[k], i, ps, ps.optima.get(k, ()))
    sets = [
        _style_handle(
            SET_LINESTYLES[n % len(SET_LINESTYLES)],
            f"set {n + 1}: $w_k$ = {ws[0]:g}, $w_b$ = {ws[1]:g}",
        )
        for n, ws in enumerate(w)
    ]
    sets += [
        _style_handle("none", f"optimum (NLP), set {n + 1}", marker=SET_MARKERS[n % 4], ms=6)
        for n in range(len(w))
    ]
    thin = INFEASIBLE_STYLE
    limits = [
        _style_handle(
            thin["linestyle"],
            r"thin dotted: $6\sigma_{uz} > r_{zg}$ (travel limit exceeded)",
            lw=thin["linewidth"] + 0.3,
            alpha=thin["alpha"],
        )
    ]
    if infeasible:
        limits.append(
            _style_handle(
                "none", r"no feasible $\gamma$: closest $\gamma$", marker="x", ms=6, mew=1.8
            )
        )
    what = "with friction" if number == 4 else "friction off in the non-linear model"
    _legend(
        fig,
        ps,
        f"Fig. {number}: objective $Q_z$ vs relative damping ({what})",
        _speed_handles(ps.study.speeds_kmh),
        sets,
        limits,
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
