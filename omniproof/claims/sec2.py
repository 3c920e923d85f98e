"""Claims of Sec. 2 (problem statement): eq. (1)-(6) and the text around them.

Ids: ``eq1``, ``eq2-eq3``, ``eq3-octahedron``, ``eq4``, ``eq5``, ``sec2.3-desired-values``, ``eq6``.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import sympy as sp
import z3

from ..model.constraints import octahedron_load
from ..model.error_model import eq6_matrix, error_symbols, tracking_errors
from ..model.kinematics import (
    body_to_world,
    kinematic_model,
    octahedron_vertices,
    rotation,
    so3_residuals,
    wheel_matrix,
)
from ..model.kinematics import wheel_speeds as np_wheel_speeds
from ..model.paper import SEC4, sec4_reference_sympy
from ..proofs.smt import obligations_markdown, prove, solver_status, zabs
from . import claim, decide

__all__ = ["sec4_reference_sympy", "wheel_speed_exprs", "octahedron_facets", "SEC4_V", "SEC4_D", "SEC4_EPS"]

#: Sec. 4 parameters used for replays.
SEC4_V, SEC4_D, SEC4_EPS = SEC4.V, SEC4.d, SEC4.eps

_SEED = 20240601


def wheel_speed_exprs(vx: sp.Expr, vy: sp.Expr, omega: sp.Expr, d: sp.Expr) -> sp.Matrix:
    """Eq. (2) symbolically: ``W(d) (v_x, v_y, omega)``."""
    return wheel_matrix(d) * sp.Matrix([vx, vy, omega])


def octahedron_facets(V: sp.Expr, d: sp.Expr) -> list[tuple[tuple[int, int, int], sp.Matrix]]:
    """The 8 facet normals ``n_s = (s_1/V, s_2/V, s_3 d/V)`` of eq. (3), one per sign triple ``s``.

    Facet ``s`` is ``n_s . u = 1``.
    """
    return [(s, sp.Matrix([s[0] / V, s[1] / V, s[2] * d / V])) for s in itertools.product((1, -1), repeat=3)]


def _num_rng() -> np.random.Generator:
    return np.random.default_rng(_SEED)


# --------------------------------------------------------------------------------------------------
# eq. (1)
# --------------------------------------------------------------------------------------------------


@claim(
    "eq1",
    section="2.1",
    statement="The kinematic of omnidirectional mobile robots is (xdot, ydot, thetadot)^T = "
    "[[cos theta, -sin theta, 0], [sin theta, cos theta, 0], [0, 0, 1]] (v_x, v_y, omega)^T (1), "
    "(v_x, v_y) here denote robot's longitudinal velocity and transverse velocity",
    method="symbolic identity",
    assumptions=("theta real", "(v_x, v_y, omega) in the body frame"),
)
def check_eq1():
    th = sp.Symbol("theta", real=True)
    R = rotation(th)
    orth, det = so3_residuals(R)
    is_so3 = orth == sp.zeros(3, 3) and det == 0
    # v_x is longitudinal: body x axis maps to the heading (cos theta, sin theta)
    heading = sp.simplify(R * sp.Matrix([1, 0, 0]) - sp.Matrix([sp.cos(th), sp.sin(th), 0])) == sp.zeros(3, 1)
    # group property R(a) R(b) = R(a + b) (rotation about the vertical axis)
    a, b = sp.symbols("a b", real=True)
    group = sp.simplify(sp.expand_trig(rotation(a) * rotation(b) - rotation(a + b))) == sp.zeros(3, 3)
    # numeric: body_to_world agrees with R and preserves planar speed
    rng = _num_rng()
    n = 200
    thv, vx, vy, w = rng.uniform(-np.pi, np.pi, n), rng.normal(size=n), rng.normal(size=n), rng.normal(size=n)
    f = sp.lambdify((th,), R, "numpy")
    world = body_to_world(thv, vx, vy, w)
    ref = np.stack(
        [np.asarray(f(t), dtype=float) @ np.array([a_, b_, c_]) for t, a_, b_, c_ in zip(thv, vx, vy, w, strict=True)]
    )
    err_r = float(np.max(np.abs(world.T - ref)))
    err_speed = float(np.max(np.abs(np.hypot(world[0], world[1]) - np.hypot(vx, vy))))
    numeric_ok = err_r < 1e-12 and err_speed < 1e-12
    holds = bool(is_so3 and heading and group and numeric_ok)
    details = (
        "Eq. (1): $\\dot p = R(\\theta) u$ with\n\n$$R(\\theta) = " + sp.latex(R) + "$$\n\n"
        f"- $R^T R - I$ simplifies to zero and $\\det R - 1 = {sp.latex(det)}$: $R \\in SO(3)$ ({is_so3}).\n"
        f"- $R(\\theta) e_1 = (\\cos\\theta, \\sin\\theta, 0)^T$: $v_x$ is longitudinal ({heading}).\n"
        f"- $R(a) R(b) = R(a + b)$: rotation about the vertical axis ({group}).\n"
        f"- numeric, {n} seeded points: max |body_to_world - R u| = {err_r:.1e}, "
        f"max planar-speed change = {err_speed:.1e}.\n"
        "Eq. (4) uses the same $R$ at $\\theta_r$ (claim `eq4`)."
    )
    return decide(
        holds,
        f"R^T R = I, det R = 1, R(a)R(b) = R(a+b); numeric max dev < 1e-12 over {n} points",
        details=details,
        data={"n_points": n, "max_dev_R": err_r, "max_dev_speed": err_speed},
    )


# --------------------------------------------------------------------------------------------------
# eq. (2) <-> (3)
# --------------------------------------------------------------------------------------------------


def _z3_lin(expr: sp.Expr, subs: dict[sp.Symbol, z3.ArithRef]) -> z3.ArithRef:
    """A linear sympy expression (in the given symbols, coefficients polynomial in d) as a z3 term."""
    poly = sp.Poly(sp.expand(expr), *subs.keys())
    total = z3.RealVal(0)
    for monom, coeff in poly.terms():
        term = z3.RealVal(0) + 1
        for sym, power in zip(subs.keys(), monom, strict=True):
            for _ in range(power):
                term = term * subs[sym]
        total = total + z3.RealVal(str(sp.Rational(coeff))) * term
    return total


@claim(
    "eq2-eq3",
    section="2.2",
    statement="the same input constraint |v_iw| <= V (i = 1, 2, 3, 4) should be satisfied ... Using the "
    "constraint and the equation (2), we can deduce the equation (3): |v_x/V| + |v_y/V| + |omega/(V/d)| <= 1",
    method="solver proof",
    assumptions=("V > 0", "d > 0", "wheel speeds given by eq. (2)"),
)
def check_eq2_eq3():
    # symbolic wheel speeds of eq. (2), converted to z3 terms
    vx_s, vy_s, w_s, d_s, V_s = sp.symbols("v_x v_y omega d V", real=True)
    wheels = wheel_speed_exprs(vx_s, vy_s, w_s, d_s)
    vx, vy, w, d, V = z3.Reals("v_x v_y omega d V")
    zsub = {vx_s: vx, vy_s: vy, w_s: w, d_s: d}
    zw = [_z3_lin(e, zsub) for e in wheels]
    wheels_ok = z3.And(*[zabs(e) <= V for e in zw])
    eq3 = zabs(vx / V) + zabs(vy / V) + zabs(w / (V / d)) <= 1
    dom = z3.And(V > 0, d > 0)
    variables = {"v_x": vx, "v_y": vy, "omega": w, "d": d, "V": V}
    fwd = prove(
        "eq2=>eq3",
        hypotheses=[dom, wheels_ok],
        conclusion=eq3,
        variables=variables,
        statement="|v_iw| <= V for all i => (3)",
    )
    bwd = prove(
        "eq3=>eq2",
        hypotheses=[dom, eq3],
        conclusion=wheels_ok,
        variables=variables,
        statement="(3) => |v_iw| <= V for all i",
    )
    proofs = [fwd, bwd]

    # symbolic identity max_i |v_iw| = |v_x| + |v_y| + d |omega|, by the 8 sign orthants
    a, b, c = sp.symbols("a b c", nonnegative=True)
    dp = sp.Symbol("d", positive=True)
    identity_ok = True
    for sx, sy, sw in itertools.product((1, -1), repeat=3):
        ws = wheel_speed_exprs(sx * a, sy * b, sw * c, dp)
        bound = sp.Abs(sx * a) + sp.Abs(sy * b) + dp * sp.Abs(sw * c)
        below = all(bool((bound - e).is_nonnegative) and bool((bound + e).is_nonnegative) for e in ws)
        attained = any(sp.simplify(sp.Abs(e) - bound) == 0 for e in ws)
        identity_ok = identity_ok and below and attained
    # numeric replay at seeded random points through the numpy implementation
    rng = _num_rng()
    n = 2000
    Vn, dn = SEC4_V, SEC4_D
    u = rng.normal(size=(3, n)) * np.array([[1.0], [1.0], [2.0]])
    mx = np.max(np.abs(np_wheel_speeds(u[0], u[1], u[2], d=dn)), axis=0)
    dev = float(np.max(np.abs(mx / Vn - octahedron_load(u[0], u[1], u[2], V=Vn, d=dn))))
    agree = int(np.count_nonzero((mx <= Vn) == (octahedron_load(u[0], u[1], u[2], V=Vn, d=dn) <= 1.0)))
    numeric_ok = dev < 1e-12 and agree == n
    status = solver_status(proofs)
    undecided = status not in ("proved", "counterexample")
    holds = None if undecided else bool(status == "proved" and identity_ok and numeric_ok)
    cex = None
    if not holds and not undecided:
        bad = next((p for p in proofs if p.refuted), None)
        cex = {"obligation": bad.name, **bad.model} if bad is not None else {"identity_ok": identity_ok}
    times = ", ".join(f"{p.name}: {p.status} in {p.seconds * 1000:.0f} ms" for p in proofs)
    details = (
        "Eq. (2): $v_w = W(d) u$ with $W(d) = " + sp.latex(wheel_matrix(d_s)) + "$.\n\n"
        "Obligations (hypotheses => conclusion; z3 `unsat` on the negation proves it, cvc5 re-checks), for all "
        "$V > 0$, $d > 0$:\n\n"
        "1. $\\bigwedge_i |v_{iw}| \\le V \\wedge \\neg(3)$ — " + fwd.status + "\n"
        "2. $(3) \\wedge \\neg \\bigwedge_i |v_{iw}| \\le V$ — " + bwd.status + "\n\n"
        f"Solver: {times}.\n\n" + obligations_markdown(proofs) + "\n\n"
        "Symbolic identity (sympy, 8 sign orthants of $(v_x, v_y, \\omega)$): "
        "$\\max_i |v_{iw}| = |v_x| + |v_y| + d|\\omega|$ — in each orthant every $|v_{iw}|$ is below the sum "
        f"and one wheel attains it ({identity_ok}).\n\n"
        f"Numeric replay: {n} seeded points, V = {Vn}, d = {dn}: max |max_i|v_iw|/V - load| = {dev:.1e}; "
        f"(2)-feasibility and (3) agree at {agree}/{n} points."
    )
    return decide(
        holds,
        f"z3: both directions unsat for all V, d > 0 ({', '.join(p.status for p in proofs)}); "
        f"max_i|v_iw| = |v_x|+|v_y|+d|omega| (8 orthants); numeric dev < 1e-12 at {n} points",
        counterexample=cex,
        details=details,
        obligations=proofs,
        data={
            "identity_ok": identity_ok,
            "n_points": n,
            "max_dev": dev,
        },
    )


@claim(
    "eq3-octahedron",
    section="2.2",
    statement="(3) ... can be described in three-dimensional space as shown in Fig.2: the restricted zone of "
    "robot inputs is an octahedron",
    method="symbolic identity",
    assumptions=("V > 0", "d > 0"),
)
def check_eq3_octahedron():
    V, d = sp.symbols("V d", positive=True)
    verts = [sp.Matrix(v) for v in ((V, 0, 0), (-V, 0, 0), (0, V, 0), (0, -V, 0), (0, 0, V / d), (0, 0, -V / d))]
    facets = octahedron_facets(V, d)
    on_facet_ok, inside_ok = True, True
    for s, nrm in facets:
        own = [sp.Matrix([s[0] * V, 0, 0]), sp.Matrix([0, s[1] * V, 0]), sp.Matrix([0, 0, s[2] * V / d])]
        on_facet_ok = on_facet_ok and all(sp.simplify((nrm.T * v)[0] - 1) == 0 for v in own)
        inside_ok = inside_ok and all(bool(sp.simplify(1 - (nrm.T * v)[0]).is_nonnegative) for v in verts)
    # the load of (3) is the max over the facet functionals (so {load <= 1} is the intersection of the 8
    # half-spaces, each facet spanned by three of the six vertices): checked per orthant
    a, b, c = sp.symbols("a b c", nonnegative=True)
    max_ok = True
    for sx, sy, sw in itertools.product((1, -1), repeat=3):
        u = sp.Matrix([sx * a, sy * b, sw * c])
        load = (sp.Abs(u[0]) + sp.Abs(u[1]) + d * sp.Abs(u[2])) / V
        vals = [sp.simplify((nrm.T * u)[0]) for _, nrm in facets]
        max_ok = max_ok and all(bool(sp.simplify(load - v).is_nonnegative) for v in vals)
        max_ok = max_ok and any(sp.simplify(load - v) == 0 for v in vals)
    # numeric replay of the vertices through omniproof.model.kinematics / constraints
    vn = octahedron_vertices(V=SEC4_V, d=SEC4_D)
    sym_n = np.array([[float(x.subs({V: SEC4_V, d: SEC4_D})) for x in v] for v in verts])
    load_v = octahedron_load(vn[:, 0], vn[:, 1], vn[:, 2], V=SEC4_V, d=SEC4_D)
    wmax = np.max(np.abs(np_wheel_speeds(vn[:, 0], vn[:, 1], vn[:, 2], d=SEC4_D)), axis=0)
    numeric_ok = bool(
        np.allclose(vn, sym_n, atol=0)
        and np.allclose(load_v, 1.0, atol=1e-15)
        and np.allclose(wmax, SEC4_V, atol=1e-15)
    )
    holds = bool(on_facet_ok and inside_ok and max_ok and numeric_ok)
    details = (
        "Vertices $(\\pm V, 0, 0)$, $(0, \\pm V, 0)$, $(0, 0, \\pm V/d)$. For each sign triple $s$ the facet "
        "$\\frac{s_1 v_x}{V} + \\frac{s_2 v_y}{V} + \\frac{s_3 d\\,\\omega}{V} = 1$ contains the three vertices of "
        f"its orthant ({on_facet_ok}) and all six vertices satisfy every facet inequality ({inside_ok}); the load "
        "of (3) equals the largest facet functional in every orthant "
        f"({max_ok}), so the region is the convex octahedron with those 6 vertices and 8 faces.\n\n"
        f"Numeric (V = {SEC4_V}, d = {SEC4_D}): vertices have load 1 and max wheel speed V ({numeric_ok})."
    )
    return decide(
        holds,
        f"8 facets through 3 vertices each, load = max facet functional; vertices (+-V,0,0),(0,+-V,0),(0,0,+-V/d) "
        f"have load 1 (V={SEC4_V:g}, d={SEC4_D:g})",
        counterexample=None if holds else {"on_facet": on_facet_ok, "inside": inside_ok, "max": max_ok},
        details=details,
        data={"vertices": vn.tolist(), "vertex_loads": load_v.tolist()},
    )


# --------------------------------------------------------------------------------------------------
# eq. (4)
# --------------------------------------------------------------------------------------------------


@claim(
    "eq4",
    section="2.3",
    statement="Assume that the reference trajectory for the omnidirectional mobile robot satisfies the kinematic "
    "(xdot_r, ydot_r, thetadot_r)^T = R(theta_r) (v_xr, v_yr, omega_r)^T (4)",
    method="symbolic identity",
    assumptions=("reference path (x_r, y_r, theta_r) continuously differentiable",),
)
def check_eq4():
    s = error_symbols()
    # same form as (1): kinematic_model evaluated at the reference symbols
    same_form = sp.simplify(
        kinematic_model(s.theta_r, s.v_xr, s.v_yr, s.omega_r)
        - rotation(s.theta).subs(s.theta, s.theta_r) * sp.Matrix([s.v_xr, s.v_yr, s.omega_r])
    ) == sp.zeros(3, 1)
    # every C^1 path satisfies (4) with u_r = R(theta_r)^T pdot_r (R invertible, R^-1 = R^T)
    px, py, pth = sp.symbols("xdot_r ydot_r thetadot_r", real=True)
    pdot = sp.Matrix([px, py, pth])
    ur = rotation(s.theta_r).T * pdot
    inverse_ok = sp.simplify(kinematic_model(s.theta_r, *ur) - pdot) == sp.zeros(3, 1)
    # the Sec. 4 reference: its inputs, substituted back into (4)
    t = sp.Symbol("t", real=True)
    xr, yr, thr = sec4_reference_sympy(t)
    pd4 = sp.Matrix([xr.diff(t), yr.diff(t), thr.diff(t)])
    u4 = sp.simplify(rotation(thr).T * pd4)
    back = sp.simplify(kinematic_model(thr, *u4) - pd4) == sp.zeros(3, 1)
    rng = _num_rng()
    tt = rng.uniform(0, 90, 50)
    fu = sp.lambdify(t, u4, "numpy")
    fp = sp.lambdify(t, pd4, "numpy")
    dev = 0.0
    for tv in tt:
        uu = np.asarray(fu(tv), dtype=float).ravel()
        w = body_to_world(float(thr.subs(t, tv)), uu[0], uu[1], uu[2])
        dev = max(dev, float(np.max(np.abs(w - np.asarray(fp(tv), dtype=float).ravel()))))
    holds = bool(same_form and inverse_ok and back and dev < 1e-12)
    details = (
        "Eq. (4) is eq. (1) at the reference: $\\dot p_r = R(\\theta_r) u_r$ "
        f"({same_form}). Since $R^{{-1}} = R^T$, every $C^1$ path satisfies (4) with "
        "$u_r = R(\\theta_r)^T \\dot p_r$ " + f"({inverse_ok}).\n\n"
        "Sec. 4 reference inputs:\n\n$$u_r(t) = " + sp.latex(u4) + "$$\n\n"
        f"substituted back into (4): {back}; numeric replay through `body_to_world` at 50 seeded times: "
        f"max dev {dev:.1e}."
    )
    return decide(
        holds,
        "(4) has the form of (1) at theta_r; u_r = R(theta_r)^T pdot_r solves it (Sec. 4 path: dev < 1e-12)",
        details=details,
        data={"max_dev_sec4": dev},
    )


# --------------------------------------------------------------------------------------------------
# eq. (5)
# --------------------------------------------------------------------------------------------------


def _eq12_obligations(timeout_ms: int = 20_000):
    V, d, eps = z3.Reals("V d eps")
    vx, vy, w, vxr, vyr, wr, c = z3.Reals("v_x v_y omega v_xr v_yr omega_r c")
    dom = z3.And(V > 0, d > 0, eps > 0, eps < 1, c >= -1, c <= 1)

    def load(a, b, e):
        return zabs(a / V) + zabs(b / V) + zabs(e / (V / d))

    eq5_printed = load(vx, vy, w) <= 1 - eps
    eq5_ref = load(vxr, vyr, wr) <= 1 - eps
    eq12 = load(vxr * c, vyr * c, wr) <= 1 - eps
    variables = {"V": V, "d": d, "eps": eps, "v_x": vx, "v_y": vy, "omega": w, "v_xr": vxr, "v_yr": vyr}
    variables |= {"omega_r": wr, "cos_theta_e": c}
    # printed (5) => (12)? A violation with a margin of 1/10 so that it replays in floating point.
    margin = z3.RealVal("1/10")
    printed = prove(
        "eq5printed=>eq12",
        hypotheses=[dom, eq5_printed],
        conclusion=load(vxr * c, vyr * c, wr) <= 1 - eps + margin,
        variables=variables,
        statement="(5) on (v_x, v_y, omega) => (12)",
        timeout_ms=timeout_ms,
    )
    corrected = prove(
        "eq5ref=>eq12",
        hypotheses=[dom, eq5_ref],
        conclusion=eq12,
        variables=variables,
        statement="(5) on (v_xr, v_yr, omega_r) and |cos theta_e| <= 1 => (12)",
        timeout_ms=timeout_ms,
    )
    return printed, corrected


@claim(
    "eq5",
    section="2.3",
    statement="[the reference trajectory satisfies] the input constraints |v_x/V| + |v_y/V| + |omega/(V/d)| "
    "<= 1 - eps (5) ... According to the equation (5), |v_xr cos theta_e/V| + |v_yr cos theta_e/V| + "
    "|omega_r/(V/d)| <= 1 - eps (12)",
    method="solver proof",
    assumptions=("V > 0", "d > 0", "0 < eps < 1", "|cos theta_e| <= 1"),
)
def check_eq5():
    printed, corrected = _eq12_obligations()
    cex = None
    replay_ok = False
    if printed.refuted:
        v = printed.values
        theta_e = math.acos(v["cos_theta_e"])
        rob = float(octahedron_load(v["v_x"], v["v_y"], v["omega"], V=v["V"], d=v["d"]))
        c = math.cos(theta_e)
        ref12 = float(octahedron_load(v["v_xr"] * c, v["v_yr"] * c, v["omega_r"], V=v["V"], d=v["d"]))
        bound = 1 - v["eps"]
        replay_ok = rob <= bound < ref12
        cex = {
            "model": printed.model,
            "theta_e": theta_e,
            "load_robot_eq5": rob,
            "load_eq12": ref12,
            "bound": bound,
            "replays": replay_ok,
        }
    printed_holds = None
    if printed.proved:
        printed_holds = True
    elif printed.refuted and replay_ok:
        printed_holds = False
    corrected_holds = {"proved": True, "counterexample": False}.get(corrected.outcome)
    lhs = "\\left|\\frac{v_{xr}}{V}\\right| + \\left|\\frac{v_{yr}}{V}\\right| + \\left|\\frac{\\omega_r}{V/d}\\right|"
    ce_line = ""
    if cex:
        ce_line = (
            f"Counterexample (z3 model, exact): {printed.model}. Replayed through `octahedron_load`: robot load "
            f"{cex['load_robot_eq5']:.4g} <= 1 - eps = {cex['bound']:.4g}, but the (12) load is "
            f"{cex['load_eq12']:.4g} at theta_e = {theta_e:.4g}.\n\n"
        )
    details = (
        "Printed (5) constrains the robot inputs $(v_x, v_y, \\omega)$, which says nothing about the reference, "
        "so (12) does not follow:\n\n"
        f"- obligation `{printed.name}` (violation with margin 1/10 exists?): {printed.status} "
        f"in {printed.seconds * 1000:.0f} ms.\n\n"
        + ce_line
        + "Corrected (5), on the reference inputs:\n\n$$"
        + lhs
        + " \\le 1 - \\varepsilon$$\n\n"
        f"- obligation `{corrected.name}` ((5) on reference, $|c| \\le 1$, not (12)): {corrected.status} "
        f"in {corrected.seconds * 1000:.0f} ms.\n\n" + obligations_markdown([printed, corrected])
    )
    ev = (
        f"printed (5) (robot symbols) does not give (12): z3 {printed.status}"
        + (f", replay load {cex['load_eq12']:.3g} > {cex['bound']:.3g}" if cex else "")
        + f"; (5) on (v_xr, v_yr, omega_r) gives (12): z3 {corrected.status}"
    )
    return decide(
        printed_holds,
        ev,
        corrected_holds=corrected_holds,
        corrected="|v_xr/V| + |v_yr/V| + |omega_r/(V/d)| <= 1 - eps (reference inputs)",
        counterexample=cex,
        details=details,
        obligations=[printed, corrected],
    )


# --------------------------------------------------------------------------------------------------
# the text after (5)
# --------------------------------------------------------------------------------------------------

#: The two lists as printed after eq. (5).
PRINTED_DESIRED = ("x_r", "y_r", "omega_r", "v_xr", "v_yr", "omega_r")
PRINTED_ACTUAL = ("x", "y", "omega", "v_x", "v_y", "omega")


def _robot_name(ref: str) -> str:
    """The robot variable a reference variable stands for: ``x_r -> x``, ``v_xr -> v_x``, ``omega_r -> omega``."""
    if ref.endswith("_r"):
        return ref[:-2]
    return ref[:-1] if ref.endswith("r") else ref


@claim(
    "sec2.3-desired-values",
    section="2.3",
    statement="In the equation (4) and (5), (x_r, y_r, omega_r, v_xr, v_yr, omega_r) are the desired values for "
    "(x, y, omega, v_x, v_y, omega)",
    method="text consistency",
    assumptions=("the variables of eq. (4) are its states and inputs", "robot variables are those of eq. (1)"),
)
def check_desired_values():
    s = error_symbols()
    # the variables of eq. (4): the states whose derivatives it gives, then its inputs
    ref_states = [s.x_r, s.y_r, s.theta_r]
    rhs = kinematic_model(s.theta_r, s.v_xr, s.v_yr, s.omega_r)
    ref_inputs = sorted(rhs.free_symbols - {s.theta_r}, key=lambda x: ["v_xr", "v_yr", "omega_r"].index(x.name))
    eq4_vars = [x.name for x in ref_states + ref_inputs]
    rob_rhs = kinematic_model(s.theta, s.v_x, s.v_y, s.omega)
    rob_inputs = sorted(rob_rhs.free_symbols - {s.theta}, key=lambda x: ["v_x", "v_y", "omega"].index(x.name))
    eq1_vars = [x.name for x in [s.x, s.y, s.theta] + rob_inputs]
    missing = [v for v in eq4_vars if v not in PRINTED_DESIRED]
    duplicated = sorted({v for v in PRINTED_DESIRED if PRINTED_DESIRED.count(v) > 1})
    missing_rob = [v for v in eq1_vars if v not in PRINTED_ACTUAL]
    dup_rob = sorted({v for v in PRINTED_ACTUAL if PRINTED_ACTUAL.count(v) > 1})
    mismatch = [(i, p, q) for i, (p, q) in enumerate(zip(PRINTED_DESIRED, eq4_vars, strict=True)) if p != q]
    printed_holds = not (missing or duplicated or missing_rob or dup_rob or mismatch)
    corrected = tuple(eq4_vars)
    # the corrected lists pair each reference variable with the robot variable of eq. (1) in the same slot
    pairs_ok = [_robot_name(r) for r in corrected] == eq1_vars
    details = (
        f"Variables of eq. (4) (states, inputs): `{', '.join(eq4_vars)}`; of eq. (1): `{', '.join(eq1_vars)}`.\n\n"
        f"Printed list: `{', '.join(PRINTED_DESIRED)}` for `{', '.join(PRINTED_ACTUAL)}`.\n\n"
        f"- missing from the printed reference list: {missing}; duplicated: {duplicated}\n"
        f"- missing from the printed robot list: {missing_rob}; duplicated: {dup_rob}\n"
        f"- slot mismatches (index, printed, eq. 4): {mismatch}\n\n"
        f"Corrected: $(x_r, y_r, \\theta_r, v_{{xr}}, v_{{yr}}, \\omega_r)$ are the desired values for "
        f"$(x, y, \\theta, v_x, v_y, \\omega)$ (pairs slot by slot: {pairs_ok})."
    )
    return decide(
        printed_holds,
        f"printed list misses {missing} and repeats {duplicated} (robot list misses {missing_rob}, repeats "
        f"{dup_rob}); corrected: theta_r/theta in slot 3",
        corrected_holds=pairs_ok,
        corrected="(x_r, y_r, theta_r, v_xr, v_yr, omega_r) are the desired values for (x, y, theta, v_x, v_y, omega)",
        details=details,
        data={"eq4_vars": eq4_vars, "eq1_vars": eq1_vars, "missing": missing, "duplicated": duplicated},
    )


# --------------------------------------------------------------------------------------------------
# eq. (6)
# --------------------------------------------------------------------------------------------------


@claim(
    "eq6",
    section="2.3",
    statement="We can define the tracking errors as (x_e, y_e, theta_e)^T = [[cos theta, sin theta, 0], "
    "[-sin theta, cos theta, 0], [0, 0, 1]] (x_r - x, y_r - y, theta_r - theta)^T (6)",
    method="symbolic identity",
    assumptions=("the error is the reference pose seen from the robot frame",),
)
def check_eq6():
    s = error_symbols()
    M = eq6_matrix(s.theta)
    is_rt = sp.simplify(M - rotation(s.theta).T) == sp.zeros(3, 3)
    dp = sp.Matrix([s.x_r - s.x, s.y_r - s.y, s.theta_r - s.theta])
    e = M * dp
    norm_ok = sp.simplify(e[0] ** 2 + e[1] ** 2 - dp[0] ** 2 - dp[1] ** 2) == 0
    rng = _num_rng()
    n = 500
    P = rng.uniform(-3, 3, size=(6, n))
    te = tracking_errors(*P)
    f = sp.lambdify((s.x, s.y, s.theta, s.x_r, s.y_r, s.theta_r), e, "numpy")
    sym = np.asarray(f(*P), dtype=float).reshape(3, n)
    dev = float(np.max(np.abs(np.stack([te.x_e, te.y_e, te.theta_e]) - sym)))
    dev_norm = float(np.max(np.abs(np.hypot(te.x_e, te.y_e) - np.hypot(P[3] - P[0], P[4] - P[1]))))
    holds = bool(is_rt and norm_ok and dev < 1e-12 and dev_norm < 1e-12)
    details = (
        "The matrix of (6) is $R(\\theta)^T$ " + f"({is_rt}), so $e = R(\\theta)^T (p_r - p)$ is the reference pose "
        "in the robot frame, zero exactly when $p = p_r$ (modulo nothing: $R$ is invertible), and "
        f"$x_e^2 + y_e^2 = (x_r - x)^2 + (y_r - y)^2$ ({norm_ok}).\n\n"
        f"Numeric: `tracking_errors` vs the sympy form at {n} seeded points: max dev {dev:.1e}; distance "
        f"preserved to {dev_norm:.1e}."
    )
    return decide(
        holds,
        "(6) matrix = R(theta)^T; distance preserved; tracking_errors matches sympy (dev < 1e-12)",
        details=details,
        data={"n_points": n, "max_dev": dev},
    )
