"""Claims of Sec. 2.3 (error model, eq. 7-8) and Sec. 3.1 (the law (9) and the Lyapunov argument, eq. 10).

Ids: ``eq7``, ``eq8``, ``sec3.1-sinc``, ``eq10``, ``sec3.1-conditions``, ``sec3.1-convergence``,
``sec3.1-convergence-time-varying``.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from ..model.controller import sinc
from ..model.error_model import derive_error_dynamics, error_dynamics, tracking_errors
from ..model.gains import lyapunov
from ..model.kinematics import body_to_world
from ..model.paper import SEC4, sec4_reference_sympy
from ..symbolic.lyapunov import (
    CONDITIONS,
    check_conditions,
    decay_bound,
    decaying_gain,
    derive_vdot,
    derive_vdot_time_varying_kt,
    simulate_eq9,
    sinc_bound_certificate,
    vdot_numeric,
)
from ..util.config import pick
from . import claim, decide

__all__ = ["SEC4_POSE0", "sec4_initial_errors"]

#: Sec. 4 initial robot pose (x(0), y(0), theta(0)).
SEC4_POSE0 = SEC4.pose0

_SEED = 20240602


def sec4_initial_errors():
    """Eq. (6) at t = 0 for the Sec. 4 reference and initial pose: (x_e(0), y_e(0), theta_e(0)) = (0.5, -0.2, pi/4).

    The numeric route, through :func:`omniproof.model.error_model.tracking_errors` (claim ``eq8`` replays its
    counterexample there); the exact values are :func:`omniproof.model.paper.sec4_initial_errors`.
    """
    t = sp.Symbol("t", real=True)
    ref0 = [float(e.subs(t, 0)) for e in sec4_reference_sympy(t)]
    return tracking_errors(*SEC4_POSE0, *ref0)


# --------------------------------------------------------------------------------------------------
# eq. (7)
# --------------------------------------------------------------------------------------------------


@claim(
    "eq7",
    section="2.3",
    statement="Combining the equation (1) and (4) with differentiating both side of (6), error model can be "
    "expressed as xdot_e = v_xr cos theta_e - v_yr sin theta_e + omega y_e - v_x, ydot_e = v_xr sin theta_e + "
    "v_yr cos theta_e - omega x_e - v_y, thetadot_e = omega_r - omega (7)",
    method="symbolic identity",
    assumptions=("robot obeys (1)", "reference obeys (4)", "errors defined by (6)"),
)
def check_eq7():
    der = derive_error_dynamics()
    sym_ok = der.holds
    s = der.symbols
    # numeric 1: the derived rates (pose variables) vs printed (7) evaluated on tracking_errors
    rng = np.random.default_rng(_SEED)
    n = 400
    args = (s.x, s.y, s.theta, s.x_r, s.y_r, s.theta_r, s.v_x, s.v_y, s.omega, s.v_xr, s.v_yr, s.omega_r)
    P = rng.uniform(-2, 2, size=(12, n))
    f = sp.lambdify(args, der.derived_pose, "numpy")
    dpose = np.asarray(f(*P), dtype=float).reshape(3, n)
    te = tracking_errors(*P[:6])
    r = error_dynamics(te.x_e, te.y_e, te.theta_e, P[9], P[10], P[11], P[6], P[7], P[8])
    dev_sym = float(np.max(np.abs(dpose - np.stack([r.xe_dot, r.ye_dot, r.theta_e_dot]))))
    # numeric 2 (independent of sympy): central difference of (6) along (1) and (4)
    h = 1e-5
    rob = body_to_world(P[2], P[6], P[7], P[8])
    ref = body_to_world(P[5], P[9], P[10], P[11])
    ep = tracking_errors(*(P[:3] + h * rob), *(P[3:6] + h * ref))
    em = tracking_errors(*(P[:3] - h * rob), *(P[3:6] - h * ref))
    fd = np.stack([ep.x_e - em.x_e, ep.y_e - em.y_e, ep.theta_e - em.theta_e]) / (2 * h)
    dev_fd = float(np.max(np.abs(fd - np.stack([r.xe_dot, r.ye_dot, r.theta_e_dot]))))
    num_ok = dev_sym < 1e-12 and dev_fd < 1e-6
    holds = bool(sym_ok and num_ok)
    details = (
        "Differentiating $e = R(\\theta)^T (p_r - p)$ with $\\dot p = R(\\theta) u$ and "
        "$\\dot p_r = R(\\theta_r) u_r$ gives, in the pose variables,\n\n$$\\dot e = "
        + sp.latex(der.derived_pose)
        + "$$\n\nand after eliminating $p_r = p + R(\\theta) e$:\n\n$$\\dot e = "
        + sp.latex(der.derived)
        + "$$\n\nPrinted (7):\n\n$$"
        + sp.latex(der.printed)
        + "$$\n\n"
        + f"`simplify(derived - printed)` = {list(der.difference)} ({sym_ok}).\n\n"
        f"Numeric, {n} seeded points: derived vs `error_dynamics` max dev {dev_sym:.1e}; central difference of "
        f"`tracking_errors` along (1), (4) (h = {h:g}) vs `error_dynamics` max dev {dev_fd:.1e}."
    )
    return decide(
        holds,
        f"d/dt (6) along (1),(4) - printed (7) simplifies to 0; numeric dev < 1e-12 (sympy), < 1e-6 "
        f"(finite difference), {n} points",
        details=details,
        data={"n_points": n, "max_dev_sympy": dev_sym, "max_dev_fd": dev_fd},
    )


# --------------------------------------------------------------------------------------------------
# eq. (8)
# --------------------------------------------------------------------------------------------------


@claim(
    "eq8",
    section="2.3",
    statement="The destination of control law design is to find the appropriate inputs (v_x, v_y, omega) which "
    "are subject to the input constraints (3) to meet the desired outcome: lim_{t->0} x_e -> 0, "
    "lim_{t->0} y_e -> 0, lim_{t->0} theta_e -> 0 (8)",
    method="text consistency",
    assumptions=("errors are continuous in t (solutions of (7))", "Sec. 4 reference and initial pose"),
)
def check_eq8():
    e0 = sec4_initial_errors()
    e0v = (float(e0.x_e), float(e0.y_e), float(e0.theta_e))
    # by continuity lim_{t->0} e(t) = e(0); the printed goal needs e(0) = 0, false in Sec. 4
    printed_holds = all(abs(v) < 1e-12 for v in e0v)
    # the corrected goal t -> inf is what Sec. 3.1 proves: with constant gains |e|^2 <= 2 V(0) exp(-2 m t)
    t, m, V0 = sp.Symbol("t", positive=True), sp.Symbol("m", positive=True), sp.Symbol("V_0", positive=True)
    env = sp.sqrt(2 * V0 * sp.exp(-2 * m * t))
    lim_inf = sp.limit(env, t, sp.oo)
    lim_0 = sp.limit(env, t, 0)
    kt = 1.6203e-4
    v0 = float(lyapunov(*e0v, kt=kt))
    corrected_holds = lim_inf == 0 and sp.simplify(lim_0 - sp.sqrt(2 * V0)) == 0
    details = (
        "By continuity of the error trajectory, $\\lim_{t \\to 0} e(t) = e(0)$, so printed (8) demands zero initial "
        "error. Sec. 4 has $x_r(0) = 0$, $y_r(0) = 0$, $\\theta_r(0) = \\pi/4$ and $(x, y, \\theta)(0) = "
        "(-0.5, 0.2, 0)$; eq. (6) gives "
        f"$e(0) = ({e0v[0]:.4g}, {e0v[1]:.4g}, {e0v[2]:.4g})$ (with Sec. 4's $k_t$, $V(0) = {v0:.5g}$).\n\n"
        "Corrected: $\\lim_{t \\to \\infty} x_e = \\lim_{t \\to \\infty} y_e = \\lim_{t \\to \\infty} \\theta_e = 0$, "
        "the conclusion Sec. 3.1 draws ('as $t \\to \\infty$'). With constant gains (claim `sec3.1-convergence`) "
        "the envelope $\\sqrt{2 V(0) e^{-2 m t}}$ has limit "
        f"${sp.latex(lim_inf)}$ as $t \\to \\infty$ and ${sp.latex(lim_0)}$ as $t \\to 0$."
    )
    return decide(
        printed_holds,
        f"lim_(t->0) e = e(0) = ({e0v[0]:.3g}, {e0v[1]:.3g}, {e0v[2]:.4g}) != 0 in Sec. 4; corrected t->inf "
        f"(envelope limit {lim_inf})",
        corrected_holds=bool(corrected_holds),
        corrected="lim_{t->inf} x_e = lim_{t->inf} y_e = lim_{t->inf} theta_e = 0",
        counterexample={"xe0": e0v[0], "ye0": e0v[1], "theta_e0": e0v[2], "pose0": list(SEC4_POSE0)},
        details=details,
        data={"e0": list(e0v), "V0_sec4_kt": v0},
    )


# --------------------------------------------------------------------------------------------------
# sinc in (9)
# --------------------------------------------------------------------------------------------------


@claim(
    "sec3.1-sinc",
    section="3.1",
    statement="In order to ensure the continuity of the robot inputs, we define sin theta_e / theta_e = 1 when "
    "theta_e = 0. And it's noticeable that sin theta_e / theta_e is bounded.",
    method="symbolic identity",
    assumptions=("theta_e real",),
)
def check_sinc():
    cert = sinc_bound_certificate()
    rng = np.random.default_rng(_SEED)
    x = np.concatenate([rng.normal(scale=10, size=2000), np.linspace(-1e-6, 1e-6, 101), [0.0]])
    sv = sinc(x)
    bound_dev = float(np.max(np.abs(sv)) - 1.0)
    cont_dev = float(np.max(np.abs(sinc(np.array([1e-8, -1e-8, 1e-12])) - 1.0)))
    num_ok = bound_dev <= 0.0 and cont_dev < 1e-15 and float(sinc(np.array(0.0))) == 1.0
    holds = bool(cert.holds and num_ok)
    details = (
        f"$\\lim_{{x \\to 0}} \\sin x / x = {sp.latex(cert.limit_at_0)}$, so defining the value 1 at 0 makes it "
        "continuous. Bound $|\\sin x / x| \\le 1$: $f(x) = x - \\sin x$ and $g(x) = x + \\sin x$ vanish at 0 and "
        "have $f' = 2\\sin^2(x/2) \\ge 0$, $g' = 2\\cos^2(x/2) \\ge 0$, so $|\\sin x| \\le x$ for $x \\ge 0$; "
        f"sinc is even ({cert.even}).\n\nNumeric: `omniproof.model.controller.sinc` at {x.size} seeded points: "
        f"max |sinc| - 1 = {bound_dev:.1e}; sinc(0) = 1, |sinc(1e-8) - 1| = {cont_dev:.1e}."
    )
    return decide(
        holds,
        f"limit at 0 is {cert.limit_at_0}; |sin x| <= |x| by monotonicity certificate; numeric max|sinc| <= 1 "
        f"at {x.size} points",
        details=details,
        data={"n_points": int(x.size), "max_abs_minus_1": bound_dev},
    )


# --------------------------------------------------------------------------------------------------
# eq. (10)
# --------------------------------------------------------------------------------------------------


def _random_loop_points(rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    names = ("xe", "ye", "theta_e", "vxr", "vyr", "wr")
    pts = {k: rng.uniform(-2, 2, n) for k in names}
    pts["theta_e"] = rng.uniform(-3, 3, n)
    pts["theta_e"][:5] = 0.0  # include the sinc point theta_e = 0
    return pts


@claim(
    "eq10",
    section="3.1",
    statement="Let Lyapunov function be V = (x_e^2 + y_e^2 + theta_e^2/k_t)/2 (10). Considering the tracking error "
    "system (7) and the controller (9), the derivative of this Lyapunov function can be expressed as "
    "Vdot = -k_x x_e^2 - k_y y_e^2 - (k_theta/k_t) theta_e^2",
    method="symbolic identity",
    assumptions=("k_t constant", "sin(theta_e)/theta_e = 1 at theta_e = 0"),
)
def check_eq10():
    der = derive_vdot()
    sym_ok = der.holds
    tv = derive_vdot_time_varying_kt()
    rng = np.random.default_rng(_SEED)
    n = 1000
    p = _random_loop_points(rng, n)
    kx, ky, kth, kt = (float(k) for k in rng.uniform(0.1, 3.0, 4))
    num = vdot_numeric(p["xe"], p["ye"], p["theta_e"], p["vxr"], p["vyr"], p["wr"], kx=kx, ky=ky, k_theta=kth, kt=kt)
    printed = -kx * p["xe"] ** 2 - ky * p["ye"] ** 2 - kth / kt * p["theta_e"] ** 2
    dev = float(np.max(np.abs(num - printed)))
    holds = bool(sym_ok and dev < 1e-10)
    details = (
        "Eq. (7) closed with (9):\n\n$$\\dot e = "
        + sp.latex(der.closed_loop)
        + "$$\n\n$\\dot V = x_e \\dot x_e + y_e \\dot y_e + \\theta_e \\dot\\theta_e / k_t$ simplifies to"
        + "\n\n$$\\dot V = "
        + sp.latex(der.vdot)
        + f"$$\n\n(difference to the printed form: {sp.latex(der.difference)}). If $k_t$ varied in time an extra "
        "term would appear:\n\n$$\\dot V - \\dot V_{\\text{printed}} = "
        + sp.latex(tv.extra)
        + f"$$\n\nNumeric: `vdot_numeric` (`control_eq9` + `error_dynamics`) vs the printed form at {n} seeded "
        f"points (5 with theta_e = 0), gains ({kx:.3g}, {ky:.3g}, {kth:.3g}, {kt:.3g}): max dev {dev:.1e}."
    )
    return decide(
        holds,
        f"Vdot along (7)+(9) - printed simplifies to 0 (k_t constant); numeric dev < 1e-10 at {n} points; "
        "varying k_t adds -theta_e^2 kdot_t/(2 k_t^2)",
        details=details,
        data={"n_points": n, "max_dev": dev, "extra_term_time_varying_kt": sp.sstr(tv.extra)},
    )


# --------------------------------------------------------------------------------------------------
# the conditions of the stability argument
# --------------------------------------------------------------------------------------------------


@claim(
    "sec3.1-conditions",
    section="3.1",
    statement="When the conditions k_x, k_y, k_theta, k_t > 0 are satisfied, we can infer Vdot <= 0 and V(t) <= V(0). "
    "Furthermore, it's convenient to get the conclusion that x_e, y_e, theta_e -> 0 as t -> inf with Barbalat's lemma.",
    method="text consistency",
    assumptions=("gains read as positive constants (the time-varying reading: sec3.1-convergence-time-varying)",),
)
def check_conditions_claim():
    checks = check_conditions()
    conds = {c.id: c for c in CONDITIONS}
    rows = []
    for ch in checks:
        c = conds[ch.id]
        src = f'stated: "{c.quote}"' if c.stated else "implicit"
        rows.append(
            f"| {c.id} | {c.text} | {c.needed_for} | {src} | {ch.constant_gains} | {ch.time_varying_gains} | {ch.how} |"
        )
    suffices_const = all(ch.constant_gains for ch in checks)
    suffices_tv = all(ch.time_varying_gains for ch in checks)
    n_stated = sum(c.stated for c in CONDITIONS)
    implicit = [c.id for c in CONDITIONS if not c.stated]
    failing_tv = [ch.id for ch in checks if not ch.time_varying_gains]
    details = (
        "| condition | text | needed for | source | guaranteed (constant gains) | guaranteed (time-varying gains) | "
        "computed |\n|---|---|---|---|---|---|---|\n" + "\n".join(rows) + "\n\n"
        f"With constant positive gains the stated conditions guarantee every needed one ({suffices_const}); "
        "Barbalat's lemma is not even needed since $\\dot V \\le -2\\min(k)V$. With merely positive time-varying "
        f"gains they do not ({suffices_tv}): {', '.join(failing_tv)}."
    )
    return decide(
        suffices_const,
        f"{n_stated} conditions stated, {len(implicit)} implicit; stated ones suffice for constant gains "
        f"({suffices_const}), not for time-varying gains (missing: {', '.join(failing_tv)})",
        corrected_holds=None,
        counterexample=None
        if suffices_const
        else {"not_guaranteed": [ch.id for ch in checks if not ch.constant_gains]},
        details=details,
        data={
            "conditions": [
                {
                    "id": ch.id,
                    "stated": ch.stated,
                    "quote": conds[ch.id].quote,
                    "constant_gains": ch.constant_gains,
                    "time_varying_gains": ch.time_varying_gains,
                }
                for ch in checks
            ]
        },
    )


# --------------------------------------------------------------------------------------------------
# convergence
# --------------------------------------------------------------------------------------------------


@claim(
    "sec3.1-convergence",
    section="3.1",
    statement="The tracking errors x_e, y_e and theta_e will converge to zero under the control law (9) ... "
    "When the conditions k_x, k_y, k_theta, k_t > 0 are satisfied, we can infer Vdot <= 0 and V(t) <= V(0)",
    method="symbolic identity",
    assumptions=("k_x, k_y, k_theta, k_t positive constants",),
)
def check_convergence():
    b = decay_bound()
    rng = np.random.default_rng(_SEED + 1)
    n = 2000
    worst = -np.inf
    for _ in range(5):
        p = _random_loop_points(rng, n // 5)
        kx, ky, kth, kt = (float(k) for k in rng.uniform(0.05, 3.0, 4))
        m = min(kx, ky, kth)
        vd = vdot_numeric(p["xe"], p["ye"], p["theta_e"], p["vxr"], p["vyr"], p["wr"], kx=kx, ky=ky, k_theta=kth, kt=kt)
        V = lyapunov(p["xe"], p["ye"], p["theta_e"], kt=kt)
        scale = np.maximum(1.0, np.abs(vd))
        worst = max(worst, float(np.max((vd + 2 * m * V) / scale)))
    num_ok = worst <= 1e-12
    holds = bool(b.holds and num_ok)
    details = (
        "With $m = \\min(k_x, k_y, k_\\theta)$:\n\n$$\\dot V + 2 m V = "
        + sp.latex(b.sum_of_squares)
        + "$$\n\n(identity residual "
        + sp.latex(b.identity_difference)
        + f"); each coefficient $k_i - m \\ge 0$ (case split on the minimum: {b.coefficients_nonnegative}). Hence "
        "$\\dot V \\le -2 m V \\le 0$, $V(t) \\le V(0)$ and by Grönwall $V(t) \\le "
        + sp.latex(b.grönwall)
        + "$, so $|e(t)|$ decays exponentially to 0.\n\n"
        f"Numeric: `vdot_numeric` at {n} seeded points, 5 random gain sets: max $(\\dot V + 2mV)/\\max(1, |\\dot V|)$ "
        f"= {worst:.1e}."
    )
    return decide(
        holds,
        f"Vdot + 2 min(k) V = -sum (k_i - min k) e_i^2 <= 0 (symbolic); V(t) <= V(0) exp(-2 min(k) t); numeric max "
        f"{worst:.1e} at {n} points",
        details=details,
        data={"n_points": n, "max_scaled_residual": worst},
    )


@claim(
    "sec3.1-convergence-time-varying",
    section="3.1",
    statement="Where k_x, k_y, k_theta are positive time-varying parameters and k_t is positive constants. ... "
    "The tracking errors x_e, y_e and theta_e will converge to zero under the control law (9)",
    method="symbolic identity",
    assumptions=("k_x(t), k_y(t), k_theta(t) > 0 for all t (nothing more)", "k_t constant"),
)
def check_convergence_time_varying():
    # symbolic counterexample: k_x = exp(-t), stationary reference, y_e = theta_e = 0
    der = derive_vdot()
    s = derive_error_dynamics().symbols
    t = sp.Symbol("t", nonnegative=True)
    x0 = sp.Symbol("x_e0", positive=True)
    kx_t = sp.exp(-t)
    loop = der.closed_loop.subs({s.v_xr: 0, s.v_yr: 0, s.omega_r: 0, s.y_e: 0})
    loop = sp.Matrix([sp.limit(e, s.theta_e, 0) for e in loop])  # theta_e = 0, sinc(0) = 1
    kx_sym = sp.Symbol("k_x", positive=True)
    reduced_ok = sp.simplify(loop[1]) == 0 and sp.simplify(loop[2]) == 0 and sp.simplify(loop[0] + kx_sym * s.x_e) == 0
    xe_t = x0 * sp.exp(-(1 - sp.exp(-t)))
    ode_res = sp.simplify(xe_t.diff(t) + kx_t * xe_t)
    ic_ok = sp.simplify(xe_t.subs(t, 0) - x0) == 0
    lim = sp.limit(xe_t, t, sp.oo)
    lim_ok = sp.simplify(lim - x0 / sp.E) == 0
    positive_gain = bool(kx_t.is_positive)
    sym_cex = reduced_ok and ode_res == 0 and ic_ok and lim_ok and positive_gain
    # numeric replay: RK4 on eq. (7) with control_eq9, k_x(t) = exp(-t), k_y = k_theta = 1, k_t = 1
    xe0 = 0.5
    T = float(pick(30.0, 15.0))
    dt = 0.01

    traj = simulate_eq9(np.array([xe0]), 0.0, 0.0, kx=decaying_gain, ky=1.0, k_theta=1.0, kt=1.0, t_end=T, dt=dt)
    xT = float(traj.x_e[-1, 0])
    exact_T = xe0 * math.exp(-(1 - math.exp(-T)))
    limit_val = xe0 / math.e
    rel = abs(xT - exact_T) / exact_T
    Vs = 0.5 * traj.x_e[:, 0] ** 2
    v_decreasing = bool(np.all(np.diff(Vs) < 0))
    replay_ok = rel < 1e-8 and abs(xT - limit_val) < 1e-3 * xe0 + 2 * xe0 * math.exp(-T) and v_decreasing
    printed_holds = False if (sym_cex and replay_ok) else None
    cex = {
        "k_x": "exp(-t)",
        "k_y": 1.0,
        "k_theta": 1.0,
        "k_t": 1.0,
        "reference": "v_xr = v_yr = omega_r = 0",
        "xe0": xe0,
        "ye0": 0.0,
        "theta_e0": 0.0,
        "T": T,
        "dt": dt,
        "xe_T": xT,
        "xe0_over_e": limit_val,
    }
    details = (
        "Take $v_{xr} = v_{yr} = \\omega_r = 0$, $y_e(0) = \\theta_e(0) = 0$, $k_x(t) = e^{-t} > 0$ "
        "(any positive $k_y$, $k_\\theta$). The closed loop (7)+(9) reduces to $\\dot y_e = \\dot\\theta_e = 0$, "
        f"$\\dot x_e = -k_x x_e$ ({reduced_ok}); its solution\n\n$$x_e(t) = {sp.latex(xe_t)}$$\n\n"
        f"satisfies the ODE (residual {ode_res}) and the initial value ({ic_ok}), and "
        f"$\\lim_{{t\\to\\infty}} x_e = {sp.latex(lim)} \\ne 0$. $\\dot V = -e^{{-t}} x_e^2 < 0$ throughout, yet "
        "the error does not converge: $\\int_0^\\infty k_x\\,dt = 1 < \\infty$.\n\n"
        f"Replay (`simulate_eq9`: RK4 on `error_dynamics` with `control_eq9`, dt = {dt}, T = {T:g}): "
        f"$x_e(T) = {xT:.6f}$, "
        f"$x_e(0)/e = {limit_val:.6f}$, relative error to the exact solution {rel:.1e}; V strictly decreasing: "
        f"{v_decreasing}.\n\nFix: gains bounded below, $k_i(t) \\ge k_{{min}} > 0$, give "
        "$\\dot V \\le -2 k_{min} V$ (claim `sec3.1-convergence` with $m = k_{min}$)."
    )
    return decide(
        printed_holds,
        f"k_x = exp(-t) > 0, stationary reference: x_e(t) -> x_e(0)/e; RK4 replay x_e({T:g}) = {xT:.4f} vs "
        f"x_e(0)/e = {limit_val:.4f} (x_e(0) = {xe0})",
        counterexample=cex,
        details=details,
        data={"xe_T": xT, "xe0_over_e": limit_val, "rel_err_exact": rel, "T": T, "dt": dt},
    )
