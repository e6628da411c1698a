"""The figures a notebook user gets from a result's ``plot()`` and the commands' PNGs:
checked on their artists (extents, lines, legends, titles)."""

from __future__ import annotations

import numpy as np
import pytest
from figure_checks import renderer, texts_outside

from quartercar.criteria import TRAVEL_FACTOR
from quartercar.optimize import optimize, sweep
from quartercar.parameters import Road
from quartercar.response import LinearSpectral


@pytest.fixture(scope="module")
def swept(paper):
    model = LinearSpectral(paper)
    res = sweep(model, roads=[Road.iso("B"), Road.iso("C")], speeds_kmh=[60.0, 90.0])
    return model, res, optimize(model, res)


def test_sweep_plot_shows_every_road_with_qz_and_fits_a_plain_savefig(swept) -> None:
    _, res, _ = swept
    fig = res.plot()
    assert len(fig.axes) == 4 * len(res.roads)
    assert [ax.get_ylabel() for ax in fig.axes].count(r"$Q_z$ [%]") == len(res.roads)
    titles = " ".join(ax.get_title(loc="left") for ax in fig.axes)
    assert all(f"road {r.name}" in titles for r in res.roads)
    assert texts_outside(fig) == []  # nothing cut off by savefig without bbox_inches
    assert texts_outside(res.sel(road="C").plot()) == []  # one row: the tightest


def test_optimize_figure_legend_travel_line_and_title(swept) -> None:
    _, res, optima = swept
    fig = optima.plot()
    r = renderer(fig)
    # one legend, outside every axes: it covers no curve
    assert not any(ax.get_legend() for ax in fig.axes)
    (legend,) = fig.legends
    box = legend.get_window_extent(r)
    assert not any(box.overlaps(ax.get_window_extent(r)) for ax in fig.axes)
    labels = [t.get_text() for t in legend.get_texts()]
    assert any("r_{zg}/6" in t for t in labels)
    # r_zg / 6 [mm] on each sigma_uz panel
    limit_mm = 1000.0 * res.travel_limit / TRAVEL_FACTOR
    uz = [ax for ax in fig.axes if ax.get_ylabel().startswith(r"$\sigma_{uz}$")]
    assert len(uz) == len(res.roads)
    for ax in uz:
        flat = [ln for ln in ax.lines if np.allclose(ln.get_ydata(), limit_mm, rtol=1e-12)]
        assert len(flat) == 1
    title = fig.get_suptitle()
    assert "paper case" in title and "m1 = 578 kg" in title and "k2 = 200000 N/m" in title
    assert texts_outside(fig) == []
