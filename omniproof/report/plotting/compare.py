"""Figures of the comparison (findings beyond the paper): errors and wheel load over time per law, the
constant-gain sweep, time_to_tol against the control period, and degradation under noise and motor lag.

The laws: the construction of eq. (15) (derived, printed), law (9) with constant gains and clipping or
scaling, and the NMPC (:mod:`omniproof.simulation.compare`).  Every function draws on a given
:class:`matplotlib.figure.Figure` (or makes one of the fixed size :data:`FIGSIZE`) and returns it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from ...simulation.compare import Row, gain_label
from ...simulation.sampled import SampledResult

__all__ = ["FIGSIZE", "COLORS", "plot_traces", "plot_gain_sweep", "plot_period", "plot_degradation", "save_figures"]

#: Fixed figure sizes (inches) so that notebook outputs reproduce.
FIGSIZE = {"traces": (10.0, 6.0), "sweep": (10.0, 4.0), "period": (10.0, 4.0), "degradation": (10.0, 4.0)}
#: One colour per law.
COLORS = {"derived": "C0", "printed": "C1", "eq9-clip": "C2", "eq9-scale": "C3", "nmpc": "C4"}


def _fig(fig: Figure | None, key: str) -> Figure:
    return Figure(figsize=FIGSIZE[key]) if fig is None else fig


def _color(label: str) -> str:
    return COLORS.get(label.split()[0], "C7")


def plot_traces(traces: Mapping[str, SampledResult], *, fig: Figure | None = None, title: str = "") -> Figure:
    """``max(|x_e|, |y_e|, |theta_e|)`` (log scale) and the wheel load ``max_i |w_i| / V_i`` over time per law.

    ``traces`` maps a label (``"derived"``, ``"eq9-clip 50"``) to a one-robot run recorded at its samples
    (:func:`omniproof.simulation.compare.run_traces`).  Solid: load of the wheel speeds sent; dashed: the
    command before limiting (where it differs).
    """
    if not traces:
        raise ValueError("traces must hold at least one run")
    fig = _fig(fig, "traces")
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    for label, r in traces.items():
        c = _color(label)
        err = np.maximum(np.maximum(np.abs(r.x_e[:, 0]), np.abs(r.y_e[:, 0])), np.abs(r.theta_e[:, 0]))
        ax1.semilogy(r.t, np.maximum(err, 1e-12), color=c, lw=1.3, label=label)
        ax2.plot(r.t[:-1], r.load[:-1, 0], color=c, lw=1.2, label=label)
        if np.nanmax(np.abs(r.command_load[:-1, 0] - r.load[:-1, 0])) > 1e-9:
            ax2.plot(r.t[:-1], r.command_load[:-1, 0], color=c, lw=0.8, ls="--")
    ax1.axhline(next(iter(traces.values())).tol, color="0.5", lw=0.8, ls=":")
    ax1.set_ylabel("max |error| [m, rad]")
    ax1.legend(fontsize=8, ncol=3, loc="upper right")
    ax2.axhline(1.0, color="k", lw=0.8)
    ax2.set_ylabel("wheel load")
    ax2.set_xlabel("t [s]")
    top = max(float(np.nanmax(r.load[:-1, 0])) for r in traces.values())
    ax2.set_ylim(0.0, max(1.1, min(top * 1.05, 3.0)))
    r0 = next(iter(traces.values()))
    fig.suptitle(title or f"errors (6) and wheel load, control period h = {r0.h * 1e3:g} ms (dashed: command)")
    fig.tight_layout()
    return fig


def _single(rows: Sequence[Row], law: str) -> list[Row]:
    out = [r for r in rows if r.law == law and r.gain is not None and r.gain[0] == r.gain[1] == r.gain[2]]
    return sorted(out, key=lambda r: r.gain[0])


def plot_gain_sweep(rows: Sequence[Row], *, fig: Figure | None = None, best: Mapping | None = None) -> Figure:
    """Mean IAE and converged runs against the single gain ``k_x = k_y = k_theta`` for eq9-clip and eq9-scale.

    Hollow markers: gains that did not converge in every run.  Horizontal lines: the other laws' IAE.
    Stars: the best admissible gains (``best``).
    """
    fig = _fig(fig, "sweep")
    ax1, ax2 = fig.subplots(1, 2)
    for law in ("eq9-clip", "eq9-scale"):
        rs = _single(rows, law)
        if not rs:
            continue
        k = np.array([r.gain[0] for r in rs])
        iae = np.array([r.iae for r in rs])
        ok = np.array([r.converged for r in rs])
        c = COLORS[law]
        ax1.loglog(k, iae, color=c, lw=1.2, label=law)
        ax1.scatter(k[ok], iae[ok], color=c, s=18, zorder=3)
        ax1.scatter(k[~ok], iae[~ok], facecolors="none", edgecolors=c, s=24, zorder=3)
        ax2.semilogx(k, [r.converged_runs / r.runs for r in rs], color=c, marker="o", ms=4, label=law)
        if best and best.get(law) is not None:
            b = [r for r in rs if r.gain == tuple(best[law])]
            if b:
                ax1.scatter([b[0].gain[0]], [b[0].iae], marker="*", s=140, color=c, edgecolors="k", zorder=4)
    for r in rows:
        if r.gain is None and np.isfinite(r.iae):
            ax1.axhline(r.iae, color=COLORS.get(r.law, "C7"), lw=0.9, ls="--", label=r.law)
    ax1.set_xlabel("gain k = k_x = k_y = k_theta")
    ax1.set_ylabel("mean IAE")
    ax1.legend(fontsize=8)
    ax2.set_xlabel("gain k")
    ax2.set_ylabel("fraction of runs converged")
    ax2.set_ylim(-0.05, 1.05)
    r0 = rows[0]
    fig.suptitle(f"law (9), constant gains: {r0.scenario}, {r0.runs} run(s), h = {r0.period * 1e3:g} ms (star: best)")
    fig.tight_layout()
    return fig


def plot_period(rows: Sequence[Row], *, fig: Figure | None = None) -> Figure:
    """Worst ``time_to_tol`` and the fraction of converged runs against the control period, per law.

    A period where some run never reached the tolerance is drawn as a cross at the top ("never").
    """
    fig = _fig(fig, "period")
    ax1, ax2 = fig.subplots(1, 2)
    laws = list(dict.fromkeys(r.law for r in rows))
    finite = [r.time_to_tol for r in rows if np.isfinite(r.time_to_tol)]
    top = 1.15 * max(finite) if finite else 1.0
    for law in laws:
        rs = sorted((r for r in rows if r.law == law), key=lambda r: r.period)
        h = np.array([r.period * 1e3 for r in rs])
        t = np.array([r.time_to_tol for r in rs])
        c = COLORS.get(law, "C7")
        ok = np.isfinite(t)
        ax1.semilogx(h[ok], t[ok], color=c, marker="o", ms=4, label=law)
        ax1.scatter(h[~ok], np.full((~ok).sum(), top), color=c, marker="x", s=40)
        ax2.semilogx(h, [r.converged_runs / r.runs for r in rs], color=c, marker="o", ms=4, label=law)
    ax1.axhline(top, color="0.6", lw=0.6, ls=":")
    ax1.text(0.01, 0.97, "x: never (inf)", transform=ax1.transAxes, fontsize=8, va="top")
    ax1.set_xlabel("control period h [ms]")
    ax1.set_ylabel("worst time_to_tol [s]")
    ax1.legend(fontsize=8)
    ax2.set_xlabel("control period h [ms]")
    ax2.set_ylabel("fraction of runs converged")
    ax2.set_ylim(-0.05, 1.05)
    fig.suptitle(f"zero-order hold: {rows[0].scenario}, tolerance {1e-3:g} (worst run over the runs of each law)")
    fig.tight_layout()
    return fig


def plot_degradation(
    noise_rows: Sequence[Row], lag_rows: Sequence[Row], *, fig: Figure | None = None,
    noise_tuned: Sequence[Row] = (), lag_tuned: Sequence[Row] = (),
) -> Figure:  # fmt: skip
    """Largest final error against the pose-noise sigma and against the motor time constant, per law.

    Solid: the eq9 laws at the main period's gain; dashed (``*_tuned``): at the gain chosen again for each
    level.
    """
    fig = _fig(fig, "degradation")
    axes = fig.subplots(1, 2)
    panels = ((axes[0], noise_rows, noise_tuned, "noise", "pose noise sigma [m, rad]"),
              (axes[1], lag_rows, lag_tuned, "lag", "motor time constant tau [s]"))  # fmt: skip
    for ax, rows, tuned, attr, label in panels:
        for style, group in (("-", rows), ("--", tuned)):
            for law in dict.fromkeys(r.law for r in group):
                rs = sorted((r for r in group if r.law == law), key=lambda r: getattr(r, attr))
                x = [getattr(r, attr) for r in rs]
                y = [r.final_error for r in rs]
                lab = law if rs[0].gain is None else f"{law} {gain_label(rs[0].gain)}"
                lab = lab if style == "-" else f"{law} (gain chosen per level)"
                ax.loglog(x, y, color=COLORS.get(law, "C7"), marker="o", ms=4, ls=style, label=lab)
        ax.axhline(1e-3, color="0.5", lw=0.8, ls=":")
        ax.set_xlabel(label)
        ax.set_ylabel("largest final error")
        ax.legend(fontsize=7)
    fig.suptitle("degradation under pose noise and motor lag (dotted: the tolerance 1e-3)")
    fig.tight_layout()
    return fig


def save_figures(study, traces: Mapping[str, SampledResult], outdir) -> list[tuple[str, str]]:
    """Write the four figures of a :class:`omniproof.simulation.study.Study` as PNG into ``outdir``.

    Returns ``(file name, caption)`` pairs.  Parts the study did not run are skipped.
    """
    from pathlib import Path

    out = Path(outdir)
    made = []
    main = study.part("main")
    items = [
        ("compare_traces.png", f"{study.scenario}: errors and wheel load over time per law",
         lambda: plot_traces(traces)),
        ("compare_sweep.png", f"{study.scenario}: the constant-gain sweep of law (9)",
         lambda: plot_gain_sweep(main, best=study.best)),
    ]  # fmt: skip
    per = study.head_to_head() + study.part("period")
    if study.part("period"):
        items.append(("compare_period.png", f"{study.scenario}: time_to_tol against the control period",
                      lambda: plot_period(per)))  # fmt: skip
    if study.part("noise") and study.part("lag"):
        items.append(("compare_degradation.png", f"{study.scenario}: degradation under noise and motor lag",
                      lambda: plot_degradation(study.part("noise"), study.part("lag"),
                                               noise_tuned=study.part("noise-tuned"),
                                               lag_tuned=study.part("lag-tuned"))))  # fmt: skip
    for fname, caption, make in items:
        fig = make()
        fig.savefig(out / fname, dpi=100)
        made.append((fname, caption))
    return made
