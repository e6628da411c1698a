"""The design figures read as a reviewer would: properties of the figure objects.

The results are built by hand (small, fast) or from the linear model.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from matplotlib.colors import to_hex
from matplotlib.text import Text

from quartercar import make_model
from quartercar.design.asymmetric import AsymmetricGrid
from quartercar.design.friction import FrictionSweep
from quartercar.design.pareto import pareto_front
from quartercar.design.spread import OptimumSpread
from quartercar.plotting import SPEED_COLOURS, new_figure
from quartercar.plotting.design import (
    plot_asymmetric,
    plot_friction_sweep,
    plot_pareto,
    plot_spread,
)

DOMAIN = (0.1, 0.6)


def _draw(fig) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig).draw()


def _legend_texts(ax) -> list[str]:
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_pareto_labels_do_not_overlap(paper) -> None:
    front = pareto_front(
        make_model("linear", paper), paper.study.roads[0].with_class("C"), 60.0, 11
    )
    fig, ax = new_figure(figsize=(6.5, 4.5))
    plot_pareto([front], ax)
    fig.tight_layout()
    _draw(fig)
    # the labels' own boxes (an annotation's extent also holds its leader line)
    boxes = [Text.get_window_extent(t) for t in ax.texts]
    assert len(boxes) == 5  # w_k = 0 and 1, gamma at both ends and at the least sigma_F
    for a, b in itertools.combinations(boxes, 2):
        assert not a.overlaps(b)
    frame = fig.bbox
    assert all(frame.x0 <= b.x0 and b.x1 <= frame.x1 for b in boxes)  # none cut off


def _friction_sweep(feasible_last: bool) -> FrictionSweep:
    f = np.array([0.0, 100.0, 200.0])
    gamma = np.array([0.3, 0.18, 0.1]).reshape(3, 1, 1) * np.ones((3, 1, 2))
    feasible = np.ones((3, 1, 2), dtype=bool)
    feasible[-1, 0, 1] = feasible_last
    return FrictionSweep(f, ("B",), (30.0, 60.0), (0.5, 0.5), gamma, gamma, feasible, 2900.0)


def test_friction_sweep_legend_bound_and_palette() -> None:
    _fig, axes = new_figure(ncols=1, squeeze=False)
    plot_friction_sweep(_friction_sweep(False), axes[0], domain=DOMAIN)
    ax = axes[0][0]
    texts = _legend_texts(ax)
    assert any(t.startswith("infeasible") for t in texts)
    assert any("bound" in t and "0.1" in t for t in texts)
    bound = [ln for ln in ax.lines if "bound" in ln.get_label()]
    assert bound and np.allclose(bound[0].get_ydata(), 0.1)
    curves = [ln for ln in ax.lines if ln.get_label().endswith("km/h")]
    assert [to_hex(ln.get_color()) for ln in curves] == [c.lower() for c in SPEED_COLOURS[:2]]


def test_friction_sweep_no_infeasible_entry_when_all_feasible() -> None:
    _fig, axes = new_figure(ncols=1, squeeze=False)
    plot_friction_sweep(_friction_sweep(True), axes[0], domain=DOMAIN)
    assert not any(t.startswith("infeasible") for t in _legend_texts(axes[0][0]))


def _spread() -> OptimumSpread:
    g = np.array([[0.10, 0.11, 0.12, 0.10], [0.11, 0.12, 0.115, 0.118]])
    mean, std = g.mean(axis=1), g.std(axis=1, ddof=1)
    ci = np.c_[mean - 0.01, mean + 0.01]
    interval = np.c_[mean - 0.03, mean + 0.03]  # below 0.1 at the first length
    return OptimumSpread(
        "B", 30.0, (0.5, 0.5), np.array([200.0, 400.0]), g, mean, std, ci, interval
    )


def test_confidence_band_within_the_domain_and_colours_match_the_legend() -> None:
    spread = _spread()
    assert spread.interval.min() < DOMAIN[0]
    _fig, ax = new_figure()
    plot_spread(spread, ax, domain=DOMAIN)
    bands = ax.collections
    for band in bands:
        for path in band.get_paths():
            y = path.vertices[:, 1]
            assert DOMAIN[0] - 1e-12 <= y.min() and y.max() <= DOMAIN[1] + 1e-12
    # each band is drawn in one opaque colour, the one its legend entry shows
    legend = ax.get_legend()
    for patch, text in zip(legend.get_patches(), legend.get_texts(), strict=False):
        drawn = {to_hex(b.get_facecolor()[0], keep_alpha=True) for b in bands if b.get_label()}
        assert to_hex(patch.get_facecolor(), keep_alpha=True) in drawn, text.get_text()
    assert all(b.get_facecolor()[0][3] == 1.0 for b in bands)  # no blend of overlapping fills


def test_asymmetric_colour_bar_spans_the_qz_reached() -> None:
    gammas, ratios = np.array([0.1, 0.2, 0.3]), np.array([0.5, 1.0, 2.0])
    qz = np.array([[90.0, 91.0, 89.5], [96.5, 97.25, 96.0], [93.0, 94.0, 92.0]])
    grid = AsymmetricGrid(
        gammas=gammas,
        ratios=ratios,
        sigma=np.full((3, 3, 3), 0.001),
        norm=None,
        qz=qz,
        feasible=np.ones((3, 3), dtype=bool),
        road="C",
        speed_kmh=60.0,
        weights=(0.5, 0.5),
        travel_limit=0.12,
        normalisation="symmetric",
        friction=150.0,
    )
    fig, ax = new_figure()
    plot_asymmetric(grid, None, ax)
    (cbar_ax,) = [a for a in fig.axes if a is not ax]
    assert cbar_ax.get_ylim() == pytest.approx((qz.min(), qz.max()))
