"""Figure of the Monte Carlo campaigns (eq. 3 and 15): the distribution of each trajectory's maximum
octahedron load ``(|v_x| + |v_y| + d|omega|)/V`` (:class:`omniproof.simulation.montecarlo.Campaign`), one
panel per campaign, with the boundary load 1 marked.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from ...simulation.montecarlo import LOAD_TOL, Campaign

__all__ = ["FIGSIZE", "plot_max_load_histograms"]

#: Fixed figure size (inches) for two campaigns side by side.
FIGSIZE = (10.0, 3.5)
_COLORS = {"derived": "tab:blue", "printed": "tab:red"}


def plot_max_load_histograms(
    campaigns: Sequence[Campaign], *, bins: int = 72, fig: Figure | None = None, figsize: tuple[float, float] = FIGSIZE
) -> Figure:
    """One histogram of per-trajectory max load per campaign, sharing the load axis and the y axis.

    Parameters
    ----------
    campaigns : sequence of Campaign
        At least one; each panel's title counts the trajectories above ``1 + LOAD_TOL``.
    bins : int
        Number of bins between 0 and the largest load (at least 1.8).
    fig : Figure, optional
        Figure to draw on; a new one of size ``figsize`` when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    camps = list(campaigns)
    if not camps or not all(isinstance(c, Campaign) for c in camps):
        raise ValueError(f"campaigns must be a non-empty sequence of Campaign; got {campaigns!r}")
    if not isinstance(bins, int) or bins < 1:
        raise ValueError(f"bins must be an integer >= 1; got {bins!r}")
    fig = Figure(figsize=figsize) if fig is None else fig
    axes = np.atleast_1d(fig.subplots(1, len(camps), sharey=True))
    top = max(1.8, *(float(np.max(c.array("max_load"))) for c in camps))
    edges = np.linspace(0.0, top, bins + 1)
    for ax, c in zip(axes, camps, strict=True):
        loads = c.array("max_load")
        ax.hist(loads, bins=edges, color=_COLORS.get(c.variant, "tab:gray"))
        ax.axvline(1.0, color="k", ls="--", lw=1)
        above = int(np.sum(loads > 1 + LOAD_TOL))
        ax.set_title(f"law (15) {c.variant}: {above} of {loads.size} above load 1")
        ax.set_xlabel("max load (|v_x| + |v_y| + d|omega|)/V")
    axes[0].set_ylabel("trajectories")
    fig.tight_layout()
    return fig
