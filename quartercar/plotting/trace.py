"""Figure of a simulation's time histories: the first seconds of a trace."""

from __future__ import annotations

from typing import Any

import numpy as np

from quartercar.plotting.base import SPEED_COLOURS, new_figure


def plot_trace(trace: Any, seconds: float = 5.0, axes: Any = None) -> Any:
    """The first ``seconds`` [s] of a trace, four panels sharing the time axis.

    Panels: road height, wheel and body displacement [mm]; suspension travel
    ``u1 = z1 - z2`` [mm]; body acceleration [m/s^2] (W_k-weighted if the
    trace is, as its legend says); total tyre force [kN].

    Parameters
    ----------
    trace : quartercar.response.timedomain.trace.Trace
        The time histories (``simulate(..., trace=True).trace``).
    seconds : float
        Length of the time span shown [s], from the trace's first row.
    axes : sequence of four matplotlib.axes.Axes, optional
        Where to draw (default: a new figure).

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = np.asarray(trace.t)
    if t.size == 0:
        raise ValueError("the trace is empty")
    keep = t <= t[0] + seconds
    tt = t[keep]
    if axes is None:
        fig, axes = new_figure(nrows=4, sharex=True, figsize=(7.0, 7.5), layout="constrained")
    else:
        fig = axes[0].figure
    blue, green, orange, red = SPEED_COLOURS[:4]
    ax = axes[0]
    ax.plot(tt, 1e3 * trace.zeta[keep], color="0.5", lw=0.8, label=r"road $\zeta$")
    ax.plot(tt, 1e3 * trace.z2[keep], color=green, lw=1.0, label="wheel $z_2$")
    ax.plot(tt, 1e3 * trace.z1[keep], color=blue, lw=1.2, label="body $z_1$")
    ax.set_ylabel("displacement [mm]")
    ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), fontsize="small", ncol=3, frameon=False)
    axes[1].plot(tt, 1e3 * trace.travel[keep], color=orange, lw=1.0)
    axes[1].set_ylabel("travel $u_1$ [mm]")
    label = "$W_k$-weighted" if trace.weighted else "unweighted"
    axes[2].plot(tt, trace.body_acceleration[keep], color=blue, lw=0.8, label=label)
    axes[2].legend(loc="upper right", fontsize="small", frameon=False)
    axes[2].set_ylabel(r"body acc. $\ddot z_1$ [m/s$^2$]")
    axes[3].plot(tt, 1e-3 * trace.tyre_force[keep], color=red, lw=0.8)
    axes[3].axhline(0.0, color="0.3", lw=0.6, ls=":")
    axes[3].set_ylabel("tyre force $F_z$ [kN]")
    axes[3].set_xlabel("time [s]")
    for a in axes:
        a.grid(True, lw=0.3, alpha=0.5)
    fig.align_ylabels(axes)
    step = "" if trace.decimate == 1 else f" (decimated by {trace.decimate})"
    axes[0].set_title(f"first {tt[-1] - tt[0]:.3g} s{step}", loc="left", fontsize="medium")
    return fig
