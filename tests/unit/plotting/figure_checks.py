"""Checks on rendered figures, from the artists' extents (no pixel comparison)."""

from __future__ import annotations

from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg


def renderer(fig: Any) -> Any:
    """Lay ``fig`` out and draw it on an Agg canvas; returns the renderer."""
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def texts_outside(fig: Any) -> list[str]:
    """The axes of ``fig`` (titles, labels, tick labels drawn) that stick out of it."""
    r = renderer(fig)
    box = fig.bbox
    out = []
    for ax in fig.axes:
        e = ax.get_tightbbox(r)
        if e.x0 < box.x0 - 0.5 or e.y0 < box.y0 - 0.5 or e.x1 > box.x1 + 0.5 or e.y1 > box.y1 + 0.5:
            out.append(ax.get_ylabel() or ax.get_title())
    return out


def overlapping_ticks(ax: Any, which: str = "y") -> list[tuple[str, str]]:
    """Pairs of neighbouring tick labels of ``ax`` whose extents overlap."""
    r = renderer(ax.figure)
    labels = ax.get_yticklabels() if which == "y" else ax.get_xticklabels()
    shown = [t for t in labels if t.get_visible() and t.get_text()]
    boxes = [(t.get_text(), t.get_window_extent(r)) for t in shown]
    return [
        (a, b) for i, (a, ea) in enumerate(boxes) for b, eb in boxes[i + 1 :] if ea.overlaps(eb)
    ]
