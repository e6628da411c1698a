"""The figures a notebook user gets from a result's ``plot()`` and the commands' PNGs:
checked on their artists (extents, lines, legends, titles)."""

from __future__ import annotations

import numpy as np
import pytest
from figure_checks import renderer, texts_outside

from quartercar.criteria import TRAVEL_FACTOR
from quartercar.optimize import optimize, sweep
from quartercar.parameters import Road
from quartercar.plotting.base import figure_of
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


def test_pareto_legend_hides_no_label(paper) -> None:
    from quartercar.design.pareto import pareto_front
    from quartercar.parameters.settings import Settings

    # W_k weighting puts the gamma = 0.10 end at the top left, where a legend sat
    model = LinearSpectral(paper, Settings(weighting="iso2631"))
    fig = figure_of(pareto_front(model, Road.iso("C"), 60.0, 5).plot())
    r = renderer(fig)
    (ax,) = fig.axes
    legend = ax.get_legend().get_window_extent(r)
    labels = [t for t in ax.texts if t.get_text().startswith(r"$\gamma$")]
    assert any("0.10" in t.get_text() for t in labels)
    assert not any(legend.overlaps(t.get_window_extent(r)) for t in ax.texts)
    assert not legend.overlaps(ax.get_window_extent(r))
    assert texts_outside(fig) == []


@pytest.fixture(scope="module")
def heavy_design(tmp_path_factory):
    """A heavy car (c1 beyond 1e4 N s/m) over nine cases."""
    from quartercar.design.usage import design
    from quartercar.parameters.loader import params_from_dict
    from quartercar.parameters.usage import load_usage

    params = params_from_dict(
        {
            "vehicle": {"m1": 1500.0, "m2": 120.0, "k1": 1e5, "k2": 4e5},
            "nonlinear": {"spring_coeffs": [0.0, 0.0, 0.0, 0.0], "tyre_b3": 0.0},
        }
    )
    lines = ['[design]\nvariables = ["c1"]\nweights = [0.5, 0.5]\ntravel_limit = 0.12\n']
    for road in "BCD":
        for v in (30, 60, 90):
            lines.append(f'[[case]]\nroad = "{road}"\nspeed_kmh = {v}\nprobability = 0.1\n')
    path = tmp_path_factory.mktemp("usage") / "usage.toml"
    path.write_text("\n".join(lines))
    return design("linear", params, load_usage(path))


def test_design_figure_bars_from_zero_no_offset_no_overlap(heavy_design) -> None:
    from figure_checks import overlapping_ticks

    assert max(heavy_design.sections["c1"]["values"]) > 1e4  # an offset would be drawn
    fig = heavy_design.plot()
    renderer(fig)
    cases = fig.axes[-1]
    for ax in fig.axes:
        assert ax.xaxis.get_offset_text().get_text() == ""
        assert ax.yaxis.get_offset_text().get_text() == ""
        assert overlapping_ticks(ax, "x") == [] and overlapping_ticks(ax, "y") == []
    bars = cases.patches
    assert len(bars) == len(heavy_design.cases)
    assert cases.get_ylim()[0] == 0.0 and all(b.get_y() == 0.0 for b in bars)
    for b, c in zip(bars, heavy_design.cases, strict=True):  # the cost of the compromise
        assert b.get_height() == pytest.approx(max(c.own_Qz - c.Qz, 0.0), abs=1e-12)
    assert texts_outside(fig) == []
