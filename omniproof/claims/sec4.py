"""Claims of Sec. 4 (simulation): the tracking errors (6) converge under the law (15), the inputs stay
in the octahedron of eq. (3), and the Lyapunov function (10) does not increase along the run.

Ids: ``sec4-errors-converge``, ``sec4-inputs-inside`` (the law (15) as derived),
``sec4-printed-errors-converge``, ``sec4-printed-inputs-inside`` (eq. (15) exactly as printed),
``sec4-lyapunov``.  Method: simulation (fixed-step RK4, :mod:`omniproof.simulation.closed_loop`), run for each of
the three shipped eta functions because the paper does not say which one it used.  Evidence, not proof.
"""

from __future__ import annotations

from ..model.constraints import octahedron_load
from ..model.controller import control
from ..model.eta import ETAS
from ..model.references import sec4_reference
from ..simulation.closed_loop import simulate
from ..simulation.sec4 import CONVERGENCE_TOL, LYAPUNOV_RTOL, SEC4, Sec4Summary, default_dt, run_sec4, summarize
from . import claim, decide

__all__ = ["replay_state"]

_STATEMENT = (
    "Fig.3 and Fig.4 show that the tracking errors will converge to zero with the control law (15), "
    "and the control inputs are always in the area of input constraints."
)
_CONVERGE = "Fig.3 and Fig.4 show that the tracking errors will converge to zero with the control law (15)"
_INSIDE = "the control inputs are always in the area of input constraints"
_LYAP = (
    "When the conditions k_x, k_y, k_theta, k_t > 0 are satisfied, we can infer Vdot <= 0 and V(t) <= V(0) "
    "(Sec. 3.1), shown along the Sec. 4 run"
)


def _assumptions(variant: str, extra: tuple[str, ...] = ()) -> tuple[str, ...]:
    law = "law (15) as derived (d|omega_B|, eta_3)" if variant == "derived" else "law (15) exactly as printed"
    return (
        law,
        "Sec. 4 setup: V = 2, d = 0.7, eps = 0.01, alpha = 1, mu = 0.99, pose (-0.5, 0.2, 0), k_t by eq. (14)",
        "eta_1 = eta_2 = eta_3 in {tanh (default), rational, exp}: the paper does not say which eta it used",
        "fixed-step RK4, dt = 2e-3 s (1e-2 s in fast mode); worst pose error vs cvodes 6e-9 (1.5e-7 at 1e-2)",
        "horizon T = 60 s (not stated in the paper)",
        "load checked at every RK4 step, not only at recorded times",
        *extra,
    )


def _runs(variant: str) -> list[Sec4Summary]:
    return [summarize(run_sec4(eta=e, variant=variant)) for e in ETAS]


def replay_state(variant: str, eta: str, t: float) -> dict:
    """Errors and reference inputs of the Sec. 4 run at step time ``t``, replayed through
    :func:`omniproof.control`; returns the concrete numbers and the load of eq. (3)."""
    dt = default_dt()
    ref = sec4_reference()
    kt = summarize(run_sec4(eta=eta, variant=variant)).kt
    if t > 0:
        r = simulate(
            ref, SEC4.pose0, V=SEC4.V, d=SEC4.d, kt=kt, eta=eta, variant=variant, dt=dt, T=t, record_every=None
        )
        xe, ye, te = (float(a[-1, 0]) for a in (r.x_e, r.y_e, r.theta_e))
        vxr, vyr, wr = (float(a[-1, 0]) for a in (r.v_xr, r.v_yr, r.omega_r))
    else:
        r = run_sec4(eta=eta, variant=variant)
        xe, ye, te = (float(a[0, 0]) for a in (r.x_e, r.y_e, r.theta_e))
        vxr, vyr, wr = (float(a[0, 0]) for a in (r.v_xr, r.v_yr, r.omega_r))
    c = control(xe, ye, te, vxr, vyr, wr, V=SEC4.V, d=SEC4.d, kt=kt, eta=eta, variant=variant)
    load = float(octahedron_load(c.vx, c.vy, c.omega, V=SEC4.V, d=SEC4.d))
    return {
        "t": t, "eta": eta, "variant": variant, "x_e": xe, "y_e": ye, "theta_e": te, "v_xr": vxr, "v_yr": vyr,
        "omega_r": wr, "V": SEC4.V, "d": SEC4.d, "kt": kt,
        "v_x": float(c.vx), "v_y": float(c.vy), "omega": float(c.omega), "load": load,
    }  # fmt: skip


def _table(rows: list[Sec4Summary]) -> str:
    lines = [
        "| eta | max load (every step) | at t [s] | max abs final error | t to 1e-3 [s] | max V increase / V(0) |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        fe = max(abs(v) for v in r.final_error)
        lines.append(
            f"| {r.eta} | {r.max_load:.6f} | {r.max_load_time:.3f} | {fe:.2e} | {r.time_to_tol:.2f} | "
            f"{r.lyapunov_max_increase / r.lyapunov_0:.1e} |"
        )
    return "\n".join(lines)


def _data(rows: list[Sec4Summary]) -> dict:
    return {"dt": rows[0].dt, "T": rows[0].T, "runs": {r.eta: r.to_dict() for r in rows}}


def _converge(variant: str):
    rows = _runs(variant)
    ok = all(r.converged for r in rows)
    worst = max(rows, key=lambda r: max(abs(v) for v in r.final_error))
    fe = max(abs(v) for v in worst.final_error)
    slowest = max(rows, key=lambda r: r.time_to_tol if r.time_to_tol == r.time_to_tol else float("inf"))
    evidence = (
        f"{variant} law, RK4 dt {rows[0].dt:g} s, T {rows[0].T:g} s, eta tanh/rational/exp: max |error| at T "
        f"{fe:.1e} ({'<=' if ok else '>'} {CONVERGENCE_TOL:g}); all errors below 1e-3 after {slowest.time_to_tol:.2f} s"
    )
    details = (
        f"Sec. 4 simulated with the {variant} law for each eta; convergence means "
        f"max(|x_e|, |y_e|, |theta_e|) <= {CONVERGENCE_TOL:g} at T.  A finite horizon cannot refute an "
        "asymptotic statement: errors still above the tolerance at T make the check inconclusive.\n\n" + _table(rows)
    )
    data = _data(rows)
    if not ok:
        bad = next(r for r in rows if not r.converged)
        data["not_converged"] = {"eta": bad.eta, "variant": variant, "T": bad.T, "final_error": list(bad.final_error)}
    return decide(True if ok else None, evidence, details=details, data=data)


def _inside(variant: str):
    rows = _runs(variant)
    ok = all(r.inside for r in rows)
    worst = max(rows, key=lambda r: r.max_load)
    evidence = (
        f"{variant} law, every RK4 step (dt {rows[0].dt:g} s, T {rows[0].T:g} s), eta tanh/rational/exp: max load "
        f"(|v_x|+|v_y|+d|omega|)/V = {worst.max_load:.4f} (eta {worst.eta}, t = {worst.max_load_time:.3f} s), "
        f"max wheel speed {worst.max_wheel_speed:.4f} <= V = {SEC4.V:g}"
        if ok
        else f"{variant} law leaves the octahedron: load {worst.max_load:.4f} > 1 at t = {worst.max_load_time:.3f} s "
        f"(eta {worst.eta})"
    )
    cex = None
    if not ok:
        cex = replay_state(variant, worst.eta, worst.max_load_time)
        if not cex["load"] > 1.0:  # the violation must show through omniproof.control, else no counterexample
            evidence += f"; the state at t = {worst.max_load_time:.3f} s did not replay (load {cex['load']:.4f})"
            ok, cex = None, None
    wB = [run_sec4(eta=r.eta, variant=variant).omega_B[:, 0] for r in rows]
    lo, hi = min(float(w.min()) for w in wB), max(float(w.max()) for w in wB)
    details = (
        f"Load of eq. (3) tracked at every RK4 step of the Sec. 4 run ({variant} law).  omega_B (eq. 11) ranges over "
        f"[{lo:.4f}, {hi:.4f}] on the records: where omega_B < 0 the printed d[omega_B] differs from the derived "
        f"d|omega_B|; in this run the load {'stays within' if ok else 'leaves'} the octahedron.\n\n" + _table(rows)
    )
    return decide(ok, evidence, counterexample=cex, details=details, data=_data(rows))


@claim(
    "sec4-errors-converge",
    section="4",
    statement=_CONVERGE,
    method="simulation",
    assumptions=_assumptions("derived", (f"converged: max |error| <= {CONVERGENCE_TOL:g} at T",)),
)
def check_sec4_errors_converge():
    return _converge("derived")


@claim(
    "sec4-inputs-inside",
    section="4",
    statement=_INSIDE,
    method="simulation",
    assumptions=_assumptions("derived", ("inside: load <= 1 at every step",)),
)
def check_sec4_inputs_inside():
    return _inside("derived")


@claim(
    "sec4-printed-errors-converge",
    section="4",
    statement=_CONVERGE,
    method="simulation",
    assumptions=_assumptions("printed", (f"converged: max |error| <= {CONVERGENCE_TOL:g} at T",)),
)
def check_sec4_printed_errors_converge():
    return _converge("printed")


@claim(
    "sec4-printed-inputs-inside",
    section="4",
    statement=_INSIDE,
    method="simulation",
    assumptions=_assumptions("printed", ("inside: load <= 1 at every step",)),
)
def check_sec4_printed_inputs_inside():
    return _inside("printed")


@claim(
    "sec4-lyapunov",
    section="4",
    statement=_LYAP,
    method="simulation",
    assumptions=_assumptions(
        "derived",
        (f"non-increasing up to integration and rounding error: no step raises V by more than {LYAPUNOV_RTOL:g} V(0)",),
    ),
)
def check_sec4_lyapunov():
    rows = _runs("derived")
    ok = all(r.lyapunov_nonincreasing for r in rows)
    worst = max(rows, key=lambda r: r.lyapunov_max_increase / r.lyapunov_0)
    mins = [min(r.min_gains) for r in rows]
    evidence = (
        "derived law, every RK4 step, eta tanh/rational/exp: largest one-step increase of V "
        f"{worst.lyapunov_max_increase:.1e} = {worst.lyapunov_max_increase / worst.lyapunov_0:.1e} V(0) "
        f"(tolerance {LYAPUNOV_RTOL:g} V(0)); "
        f"V(0) = {worst.lyapunov_0:.2f}, V(T) = {max(r.lyapunov_T for r in rows):.1e}; min gain {min(mins):.3f} > 0"
    )
    cex = None
    if not ok:
        bad = next(r for r in rows if not r.lyapunov_nonincreasing)
        # RK4 error in V shrinks like dt^5 when dt is halved, a real increase (Vdot > 0) does not vanish
        half = summarize(run_sec4(eta=bad.eta, variant="derived", dt=bad.dt / 2))
        cex = {
            "eta": bad.eta, "variant": "derived", "dt": bad.dt, "max_increase": bad.lyapunov_max_increase,
            "V0": bad.lyapunov_0, "max_increase_at_half_dt": half.lyapunov_max_increase,
        }  # fmt: skip
        if half.lyapunov_nonincreasing:
            evidence += f"; gone at dt/2 ({half.lyapunov_max_increase:.1e}): integration error, not Vdot > 0"
            ok, cex = None, None
    details = (
        "V(t) = (x_e^2 + y_e^2 + theta_e^2/k_t)/2 (eq. 10) evaluated at every RK4 step; the largest difference "
        "V(t_{k+1}) - V(t_k) is reported.  The gains k_x, k_y, k_theta stay above the minima shown "
        f"({', '.join(f'{r.eta}: ' + '/'.join(f'{g:.3f}' for g in r.min_gains) for r in rows)}).\n\n" + _table(rows)
    )
    return decide(ok, evidence, counterexample=cex, details=details, data=_data(rows))


# The two figure captions and the sentences of Sec. 4 that cite them, as printed.
_CAPTIONS = ("Fig. 4. Tracking trajectory and tracking errors.", "Fig. 4. Tracking velocity and control inputs.")
_CITATIONS = (
    "The simulation results are presented in Fig.3 and Fig.4.",
    "Fig.3 and Fig.4 show that the tracking errors will converge to zero with the control law (15)",
)


@claim(
    "sec4-figure-labels",
    section="4",
    statement="Captions: " + " / ".join(_CAPTIONS) + " Text: " + " ".join(_CITATIONS),
    method="text consistency",
    assumptions=("captions and citations as in the text we have (converted from the typeset paper)",),
)
def check_sec4_figure_labels():
    import re

    numbers = [int(re.match(r"Fig\. (\d+)\.", c).group(1)) for c in _CAPTIONS]
    cited = sorted({int(n) for s in _CITATIONS for n in re.findall(r"Fig\.\s?(\d+)", s)})
    labels_ok = len(set(numbers)) == len(numbers) and sorted(numbers) == cited
    corrected_numbers = cited if len(cited) == len(_CAPTIONS) else None
    corrected = None
    if corrected_numbers:
        corrected = "; ".join(
            f"Fig. {n}. {c.split('. ', 2)[2]}" for n, c in zip(corrected_numbers, _CAPTIONS, strict=True)
        )
    return decide(
        labels_ok,
        f"caption numbers {numbers} vs figures cited {cited}: "
        + ("consistent" if labels_ok else f"the first caption should read Fig. {cited[0]}"),
        corrected_holds=corrected is not None and not labels_ok,
        corrected=corrected,
        details=(
            "The trajectory/errors figure is cited as Fig. 3 (Figs. 3-4 of the text), but both captions read "
            "'Fig. 4.'. `omniproof reproduce` names its files `sec4_fig3_trajectory_errors_*.png` and "
            "`sec4_fig4_inputs_*.png`."
        ),
        data={"caption_numbers": numbers, "cited": cited},
    )
