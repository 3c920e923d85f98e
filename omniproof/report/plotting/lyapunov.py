"""Figure of Sec. 3.1: law (9) with a positive but decaying gain ``k_x = exp(-t)`` against ``k_x = 1``
(:func:`omniproof.symbolic.lyapunov_tables.decaying_gain_demo`): V of eq. (10) decreases in both, but with
the decaying gain ``x_e`` tends to ``x_e(0)/e``, not to 0.
"""

from __future__ import annotations

from matplotlib.figure import Figure

from ...symbolic.lyapunov_tables import DecayingGainDemo

__all__ = ["FIGSIZE", "plot_decaying_gain"]

#: Fixed figure size (inches) so that notebook outputs reproduce.
FIGSIZE = (6.0, 3.5)


def plot_decaying_gain(demo: DecayingGainDemo, *, fig: Figure | None = None) -> Figure:
    """Draw ``x_e(t)`` of both runs and the limit ``x_e(0)/e`` of the decaying-gain run.

    Returns
    -------
    matplotlib.figure.Figure
        One Axes with three lines (decaying gain, constant gain, the dashed limit).
    """
    fig = Figure(figsize=FIGSIZE) if fig is None else fig
    ax = fig.subplots()
    ax.plot(demo.decaying.t, demo.decaying.x_e[:, 0], label=r"$k_x = e^{-t}$")
    ax.plot(demo.constant.t, demo.constant.x_e[:, 0], label=r"$k_x = 1$")
    ax.axhline(demo.limit, color="gray", linestyle="--", label=r"$x_e(0)/e$")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$x_e$ [m]")
    ax.set_title("Law (9), stationary reference: a positive gain that decays leaves x_e > 0", fontsize=9)
    ax.legend()
    fig.tight_layout()
    return fig
