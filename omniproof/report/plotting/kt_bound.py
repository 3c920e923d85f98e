"""Figure of the k_t bound of Sec. 3.2: eq. (13) and the equation its closed form solves (eq. 14) have
different roots (:func:`omniproof.symbolic.kt_roots.kt_root_gap`).

Left: both residuals on a linear k_t axis around the roots, with the gap between the roots shaded and
labelled in percent.  Right: the relative gap ``(k14 - k13) / k13`` against alpha (Sec. 4's errors and
other parameters; log axes), which closes as alpha -> 0 and is 3.2 % at Sec. 4's alpha = 1.
"""

from __future__ import annotations

from matplotlib.figure import Figure

from ...symbolic.kt_roots import KtRootGap

__all__ = ["FIGSIZE", "plot_kt_roots"]

#: Fixed figure size (inches) so that notebook outputs reproduce.
FIGSIZE = (11.0, 3.8)


def plot_kt_roots(gap: KtRootGap, *, fig: Figure | None = None) -> Figure:
    """Draw the two residuals near their roots and the roots' relative gap against alpha.

    Parameters
    ----------
    gap : KtRootGap
        From :func:`omniproof.symbolic.kt_roots.kt_root_gap`.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on; a new one of size :data:`FIGSIZE` when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        Two Axes: residuals (two lines, the zero line, a vertical line at each root) and the gap in percent.
    """
    fig = Figure(figsize=FIGSIZE) if fig is None else fig
    ax1, ax2 = fig.subplots(1, 2)
    scale = 1e4  # k_t in units of 1e-4
    ax1.plot(gap.ks * scale, gap.residual13, "C0", label=r"(13): $k(2d\sqrt{V(0)}+\alpha)-\mu\varepsilon$")
    ax1.plot(gap.ks * scale, gap.residual14, "C1", label=r"closed form: $2dk\sqrt{V(0)+\alpha}-\mu\varepsilon$")
    ax1.axhline(0.0, color="k", lw=0.8)
    ax1.axvline(gap.root13 * scale, color="C0", ls=":")
    ax1.axvline(gap.root14 * scale, color="C1", ls=":")
    lo, hi = sorted((gap.root13 * scale, gap.root14 * scale))
    ax1.axvspan(lo, hi, color="0.85", zorder=0)
    ax1.set_xlabel(r"$k_t$ [$10^{-4}$]")
    ax1.set_ylabel("residual")
    ax1.set_title(
        f"Sec. 4: roots {gap.root13:.4e} (13) and {gap.root14:.4e} (closed form), {100 * gap.relative_gap:.1f} % apart",
        fontsize=9,
    )
    ax1.legend(fontsize=8, loc="upper left")
    ax2.loglog(gap.alphas, 100 * gap.relative_gaps, "C2")
    ax2.plot(
        [gap.alpha], [100 * gap.relative_gap], "ko", ms=5,
        label=f"Sec. 4: alpha = {gap.alpha:g}, gap {100 * gap.relative_gap:.1f} %",
    )  # fmt: skip
    ax2.set_xlabel(r"$\alpha$")
    ax2.set_ylabel(r"$(k_{14} - k_{13})/k_{13}$ [%]")
    ax2.set_title("gap between the roots against alpha (Sec. 4 errors, d, eps, mu)", fontsize=9)
    ax2.legend(fontsize=8, loc="upper left")
    fig.suptitle("eq. (13) and the closed form's equation have different roots", fontsize=10)
    fig.tight_layout()
    return fig
