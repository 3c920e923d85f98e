"""The inductive step that closes the k_t argument of Sec. 3.2: the sublevel set {V <= V(0)} of eq. (10) is
forward invariant under the derived law (15) when k_t is chosen by (13) (or by its closed form, eq. 14 here).

The chain after (13) uses ``V(t) <= V(0)`` (step 4), i.e. ``Vdot <= 0`` up to time t, which needs the gains
k_x, k_y, k_theta of (15) to be >= 0, which needs B = OA + AB inside the octahedron: the conclusion being
proved.  The text closes the circle "by continuity".  Here the two facts of the inductive step are
obligations on a given robot (default: the paper's, :data:`PAPER_ROBOT`: V = 2, d = 0.7, eps = 0.01,
alpha = 1, mu = 0.99), for every initial Lyapunov value V(0) >= 0, with ``V_t`` the current value of (10):

A. B strictly inside where ``d k_t sqrt(4 V_t) < eps`` (a set S_eps), and {V_t <= V(0)} lies in S_eps:

   ``inv-level[eq13]``  (13), V_t <= V(0), r = sqrt(4 V_t)  =>  d k_t r < eps          (also ``[eq14]``)
   ``inv-sinc-term``    (5), |sigma| <= 1                   =>  |W sigma| <= V (|x_e| + |y_e|)
   ``inv-errors``       V_t by (10), r = sqrt(4 V_t)        =>  |x_e| + |y_e| <= r
   ``inv-load-B``       (5), |c| <= 1, |p| <= V q, q <= r, d k_t r < eps
                        =>  |v_xr c| + |v_yr c| + d|omega_r + k_t p| < V

B. Wherever B is in the closed octahedron, the derived law (15) gives Vdot <= 0:

   ``inv-x-step``, ``inv-y-step``, ``inv-theta-step``  for every point Q of the closed octahedron and
       eta in [0, 1] (eta = 0 at a zero error): the step of the construction from Q has error * step >= 0 and
       (x, y) ends in the closed octahedron (B -> C -> D)
   ``inv-Vdot-identity`` the error model (7) under inputs A + steps, with sin(theta_e) = theta_e sigma:
       Vdot = x_e xdot_e + y_e ydot_e + theta_e thetadot_e / k_t = -(x_e BC + y_e CD + theta_e DE / k_t)
   ``inv-conclusion``   chaining: d k_t r < eps => load(B) < V and Vdot <= 0

Each link is a small obligation over exact reals (:func:`omniproof.proofs.smt.prove`: z3, the hypotheses
shown satisfiable, cvc5 on the SMT-LIB text); the links chain because each is stated for every value of its
variables and the next one's hypotheses are the previous one's conclusions about the same terms
(``p = W sigma``, ``q = |x_e| + |y_e|``, the step terms of :func:`omniproof.proofs.construction._step`).
The invariance argument that turns A and B into ``V(t) <= V(0)`` is :data:`INVARIANCE_ARGUMENT`.

A k_t larger than (13) allows breaks ``inv-level``; :func:`level_witness` then finds a state on the slice
theta_e = 0 (where cos = sin x/x = 1 exactly) with V_t <= V(0) and B outside, which :func:`replay_level_witness`
runs through the numpy controller.  Another wheel layout reuses this module with its own :class:`Robot`
(its octahedron, V, d, eps, alpha, mu); a general polytope needs its own load and step terms.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import z3

from .construction import _load, _step
from .smt import ProofResult, prove, solver_status, zabs

__all__ = [
    "Robot",
    "PAPER_ROBOT",
    "KT_RULES",
    "INVARIANCE_ARGUMENT",
    "InvarianceProof",
    "prove_invariance",
    "level_lemma",
    "level_witness",
    "replay_level_witness",
]

KT_RULES = ("eq13", "eq14")

#: The standard argument that turns the obligations into V(t) <= V(0) (Markdown).
INVARIANCE_ARGUMENT = (
    "**Forward invariance of the sublevel set S = {V <= V(0)} (first-exit-time argument).** The closed loop "
    "(7) with the derived law (15) has a continuous right-hand side when eta_1, eta_2, eta_3 are continuous with "
    "eta(0) = 0 (sign(e) eta(|e|) is then continuous), so every solution e(t) is continuous (indeed C^1) and "
    "t -> V(e(t)) is C^1 with derivative Vdot. By A, S lies in S_eps = {d k_t sqrt(4V) < eps} with room: on S, "
    "d k_t sqrt(4V) <= 2 d k_t sqrt(V(0)) < eps, so V1 = (eps / (2 d k_t))^2 > V(0) and {V < V1} = S_eps. By A "
    "and B, Vdot <= 0 on S_eps, an open neighbourhood of S. Suppose V(e(t1)) > V(0) for some t1 > 0; pick V' with "
    "V(0) < V' < min(V(e(t1)), V1) and let t* be the first time with V(e(t*)) = V' (it exists by continuity, and "
    "t* > 0). On [0, t*] the solution stays in {V <= V'} inside S_eps, so V(e(t)) is non-increasing there and "
    "V(e(t*)) <= V(e(0)) = V(0) < V': a contradiction. Hence V(e(t)) <= V(0) for all t >= 0: the step "
    "V(t) <= V(0) of the chain after (13) holds along every solution, the gains stay >= 0, and B stays strictly "
    "inside (claim eq13-B-inside) without the circle. Vdot <= 0 on S alone would not do: at the first exit time "
    "from S one only knows Vdot >= 0; the strict margin of (13) (alpha > 0, mu < 1) gives Vdot <= 0 on a "
    "neighbourhood of S, which is what the argument needs. No uniqueness of solutions is used."
)


@dataclass(frozen=True)
class Robot:
    """A robot with the octahedron of eq. (3): wheel-speed limit V, lever arm d, and the parameters of (5), (13).

    All exact (``Fraction``) so that the obligations are over exact rationals.
    """

    name: str
    V: Fraction
    d: Fraction
    eps: Fraction
    alpha: Fraction
    mu: Fraction

    def z3_values(self) -> dict[str, z3.ArithRef]:
        """The parameters as z3 rational constants."""
        return {k: z3.RealVal(str(getattr(self, k))) for k in ("V", "d", "eps", "alpha", "mu")}

    def floats(self) -> dict[str, float]:
        return {k: float(getattr(self, k)) for k in ("V", "d", "eps", "alpha", "mu")}


#: The robot of Sec. 4: V = 2 m/s, d = 0.7 m, eps = 0.01, alpha = 1, mu = 0.99.
PAPER_ROBOT = Robot("paper", Fraction(2), Fraction(7, 10), Fraction(1, 100), Fraction(1), Fraction(99, 100))


@dataclass(frozen=True)
class InvarianceProof:
    """The obligations of the inductive step for one robot.

    Attributes
    ----------
    robot : Robot
    level : dict
        ``inv-level`` per k_t rule (``"eq13"``, ``"eq14"``).
    b_inside : tuple of ProofResult
        ``inv-sinc-term``, ``inv-errors``, ``inv-load-B`` (part A without the level).
    vdot : tuple of ProofResult
        ``inv-x-step``, ``inv-y-step``, ``inv-theta-step``, ``inv-Vdot-identity`` (part B).
    conclusion : ProofResult
        ``inv-conclusion`` (the chaining).
    """

    robot: Robot
    level: dict[str, ProofResult]
    b_inside: tuple[ProofResult, ...]
    vdot: tuple[ProofResult, ...]
    conclusion: ProofResult
    lemmas: tuple[ProofResult, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "lemmas", (*self.level.values(), *self.b_inside, *self.vdot, self.conclusion))

    @property
    def status(self) -> str:
        """:func:`omniproof.proofs.smt.solver_status` of every lemma."""
        return solver_status(self.lemmas)

    @property
    def seconds(self) -> float:
        return sum(r.seconds for r in self.lemmas)


class _Vars:
    """The z3 variables of the inductive step, named as in the paper."""

    def __init__(self) -> None:
        names = "x_e y_e theta_e v_xr v_yr omega_r c s sigma k_t V_t V_0 s0 w r p q eta_1 eta_2 eta_3"
        for n, v in zip(names.split(), z3.Reals(names), strict=True):
            setattr(self, n, v)

    def as_dict(self, *names: str) -> dict[str, z3.ArithRef]:
        return {n: getattr(self, n) for n in names}


def _tag(name: str, robot: Robot) -> str:
    return name if robot.name == "paper" else f"{name}@{robot.name}"


def _kt_rule(v: _Vars, P: dict, kt_rule: str, kt_factor: Fraction) -> list[z3.BoolRef]:
    """k_t by (13), ``k_t (2 d sqrt(V(0)) + alpha) = mu eps``, or by the closed form (eq. 14 here),
    ``2 d k_t sqrt(V(0) + alpha) = mu eps``; ``kt_factor`` multiplies the right-hand side (mutation tests)."""
    me = z3.RealVal(str(Fraction(kt_factor))) * P["mu"] * P["eps"]
    if kt_rule == "eq13":
        return [v.s0 >= 0, v.s0 * v.s0 == v.V_0, v.k_t * (2 * P["d"] * v.s0 + P["alpha"]) == me]
    if kt_rule == "eq14":
        return [v.w >= 0, v.w * v.w == v.V_0 + P["alpha"], 2 * P["d"] * v.k_t * v.w == me]
    raise ValueError(f"kt_rule must be one of {KT_RULES}; got {kt_rule!r}")


def level_lemma(
    robot: Robot = PAPER_ROBOT, kt_rule: str = "eq13", *, kt_factor: Fraction | int = 1, timeout_ms: int = 20_000
) -> ProofResult:
    """``inv-level[rule]``: with k_t by the rule, every state with V_t <= V(0) has d k_t sqrt(4 V_t) < eps."""
    v, P = _Vars(), robot.z3_values()
    hyps = [v.k_t > 0, v.V_0 >= 0, *_kt_rule(v, P, kt_rule, Fraction(kt_factor))]
    hyps += [v.V_t >= 0, v.V_t <= v.V_0, v.r >= 0, v.r * v.r == 4 * v.V_t]
    factor = "" if Fraction(kt_factor) == 1 else f" x {kt_factor}"
    return prove(
        _tag(f"inv-level[{kt_rule}{factor}]", robot),
        hypotheses=hyps,
        conclusion=P["d"] * v.k_t * v.r < P["eps"],
        variables=v.as_dict("k_t", "V_0", "V_t", "r"),
        statement=f"[{robot.name}] k_t by ({kt_rule[2:]}){factor}, V_t <= V(0), r = sqrt(4 V_t) => d k_t r < eps",
        timeout_ms=timeout_ms,
    )


def _b_inside(robot: Robot, timeout_ms: int) -> tuple[ProofResult, ...]:
    v, P = _Vars(), robot.z3_values()
    V, d, eps = P["V"], P["d"], P["eps"]
    W = v.v_xr * v.y_e - v.v_yr * v.x_e
    eq5 = zabs(v.v_xr) + zabs(v.v_yr) + d * zabs(v.omega_r) <= (1 - eps) * V
    sinc = [v.sigma >= -1, v.sigma <= 1]
    a2 = prove(
        _tag("inv-sinc-term", robot),
        hypotheses=[eq5, *sinc],
        conclusion=zabs(W * v.sigma) <= V * (zabs(v.x_e) + zabs(v.y_e)),
        variables=v.as_dict("v_xr", "v_yr", "omega_r", "x_e", "y_e", "sigma"),
        statement=f"[{robot.name}] (5), |sigma| <= 1 => |W sigma| <= V (|x_e| + |y_e|), W = v_xr y_e - v_yr x_e",
        timeout_ms=timeout_ms,
    )
    lyap = [v.V_t == (v.x_e * v.x_e + v.y_e * v.y_e + v.theta_e * v.theta_e / v.k_t) / 2]
    a3 = prove(
        _tag("inv-errors", robot),
        hypotheses=[v.k_t > 0, *lyap, v.r >= 0, v.r * v.r == 4 * v.V_t],
        conclusion=zabs(v.x_e) + zabs(v.y_e) <= v.r,
        variables=v.as_dict("x_e", "y_e", "theta_e", "k_t", "V_t", "r"),
        statement=f"[{robot.name}] V_t by (10), r = sqrt(4 V_t) => |x_e| + |y_e| <= r",
        timeout_ms=timeout_ms,
    )
    load_B = zabs(v.v_xr * v.c) + zabs(v.v_yr * v.c) + d * zabs(v.omega_r + v.k_t * v.p)
    a4 = prove(
        _tag("inv-load-B", robot),
        hypotheses=[v.k_t > 0, eq5, v.c >= -1, v.c <= 1, zabs(v.p) <= V * v.q, v.q <= v.r, d * v.k_t * v.r < eps],
        conclusion=load_B < V,
        variables=v.as_dict("v_xr", "v_yr", "omega_r", "c", "k_t", "p", "q", "r"),
        statement=f"[{robot.name}] (5), |c| <= 1, |p| <= V q, q <= r, d k_t r < eps => "
        "|v_xr c| + |v_yr c| + d |omega_r + k_t p| < V (B strictly inside; p = W sigma, q = |x_e| + |y_e|)",
        timeout_ms=timeout_ms,
    )
    return a2, a3, a4


def _vdot(robot: Robot, timeout_ms: int) -> tuple[ProofResult, ...]:
    v, P = _Vars(), robot.z3_values()
    V, d = P["V"], P["d"]
    Q = z3.Reals("Q_x Q_y Q_w")
    out = []
    for step, err, eta, name, prev, new in (
        ("C", v.x_e, v.eta_1, "inv-x-step", "B", "C"),
        ("D", v.y_e, v.eta_2, "inv-y-step", "C", "D"),
        ("E", v.theta_e, v.eta_3, "inv-theta-step", "D", "E"),
    ):
        pt, _ = _step("derived", step, tuple(Q), err, eta, eta, V, d)
        axis = {"C": 0, "D": 1, "E": 2}[step]
        move = pt[axis] - Q[axis]
        goal = err * move >= 0
        text = f"{err} * ({new} - {prev}) >= 0"
        if step != "E":
            goal = z3.And(goal, _load(pt, d) <= V)
            text += f" and {new} in the closed octahedron"
        out.append(
            prove(
                _tag(name, robot),
                hypotheses=[_load(tuple(Q), d) <= V, eta >= 0, eta <= 1, z3.Implies(err == 0, eta == 0)],
                conclusion=goal,
                variables={"Q_x": Q[0], "Q_y": Q[1], "Q_w": Q[2], str(err): err, str(eta): eta},
                statement=f"[{robot.name}] Q = {prev} in the closed octahedron, {eta} in [0, 1] (0 at {err} = 0), "
                f"derived step of (15) => {text}",
                timeout_ms=timeout_ms,
            )
        )
    bc, cd, de = z3.Reals("BC CD DE")
    W = v.v_xr * v.y_e - v.v_yr * v.x_e
    vx, vy = v.v_xr * v.c + bc, v.v_yr * v.c + cd
    om = v.omega_r + v.k_t * W * v.sigma + de
    xd = v.v_xr * v.c - v.v_yr * v.s + om * v.y_e - vx  # eq. (7)
    yd = v.v_xr * v.s + v.v_yr * v.c - om * v.x_e - vy
    td = v.omega_r - om
    vdot = v.x_e * xd + v.y_e * yd + v.theta_e * td / v.k_t
    out.append(
        prove(
            _tag("inv-Vdot-identity", robot),
            hypotheses=[v.k_t > 0, v.sigma * v.theta_e == v.s],
            conclusion=vdot == -(v.x_e * bc + v.y_e * cd + v.theta_e * de / v.k_t),
            variables=v.as_dict("x_e", "y_e", "theta_e", "k_t"),
            statement=f"[{robot.name}] (7) under v = A + (BC, CD, DE), omega_B = omega_r + k_t W sigma, "
            "sin(theta_e) = theta_e sigma => Vdot of (10) = -(x_e BC + y_e CD + theta_e DE / k_t)",
            timeout_ms=timeout_ms,
        )
    )
    return tuple(out)


def _conclusion(robot: Robot, timeout_ms: int) -> ProofResult:
    """Chaining the links (like ``chain-conclusion``): each variable stands for the term the links are about."""
    P = robot.z3_values()
    m, load_b, gx, gy, gt, kt, vd = z3.Reals("m load_B gx gy gtheta k_t Vdot")
    V, eps = P["V"], P["eps"]
    hyps = [
        m < eps,  # inv-level: m = d k_t sqrt(4 V_t)
        z3.Implies(m < eps, load_b < V),  # inv-sinc-term, inv-errors, inv-load-B
        z3.Implies(load_b <= V, z3.And(gx >= 0, gy >= 0, gt >= 0)),  # inv-x/y/theta-step (B -> C -> D)
        kt > 0,
        vd == -(gx + gy + gt / kt),  # inv-Vdot-identity
    ]
    return prove(
        _tag("inv-conclusion", robot),
        hypotheses=hyps,
        conclusion=z3.And(load_b < V, vd <= 0),
        variables={"m": m, "load_B": load_b, "Vdot": vd},
        statement=f"[{robot.name}] chaining: on {{V_t <= V(0)}}, B strictly inside and Vdot <= 0 under (15)",
        timeout_ms=timeout_ms,
    )


def prove_invariance(
    robot: Robot = PAPER_ROBOT, *, kt_factor: Fraction | int = 1, timeout_ms: int = 20_000
) -> InvarianceProof:
    """Every obligation of the inductive step for ``robot`` (both k_t rules); see the module docstring.

    ``kt_factor`` multiplies the k_t rules' right-hand side mu eps (1: the paper's rules; > 1: a k_t too large).
    """
    level = {rule: level_lemma(robot, rule, kt_factor=kt_factor, timeout_ms=timeout_ms) for rule in KT_RULES}
    return InvarianceProof(
        robot, level, _b_inside(robot, timeout_ms), _vdot(robot, timeout_ms), _conclusion(robot, timeout_ms)
    )


def level_witness(
    robot: Robot = PAPER_ROBOT,
    kt_rule: str = "eq13",
    *,
    kt_factor: Fraction | int = 1,
    margin: Fraction = Fraction(1, 1000),
    timeout_ms: int = 20_000,
) -> ProofResult:
    """Search a state with V_t <= V(0) and B outside by a margin (load(B) >= V (1 + margin)) on theta_e = 0.

    On that slice cos(theta_e) = sin(theta_e)/theta_e = 1 exactly, so a model replays through the numpy law
    (:func:`replay_level_witness`; the margin keeps it outside in floating point).  ``proved`` means no such
    state exists on the slice.
    """
    v, P = _Vars(), robot.z3_values()
    V, d, eps = P["V"], P["d"], P["eps"]
    W = v.v_xr * v.y_e - v.v_yr * v.x_e
    hyps = [v.k_t > 0, v.V_0 >= 0, *_kt_rule(v, P, kt_rule, Fraction(kt_factor))]
    hyps += [v.V_t == (v.x_e * v.x_e + v.y_e * v.y_e) / 2, v.V_t <= v.V_0]
    hyps.append(zabs(v.v_xr) + zabs(v.v_yr) + d * zabs(v.omega_r) <= (1 - eps) * V)
    load_B = zabs(v.v_xr) + zabs(v.v_yr) + d * zabs(v.omega_r + v.k_t * W)
    factor = "" if Fraction(kt_factor) == 1 else f" x {kt_factor}"
    return prove(
        _tag(f"witness:inv-B-inside[{kt_rule}{factor}]", robot),
        hypotheses=hyps,
        conclusion=load_B < V * (1 + z3.RealVal(str(Fraction(margin)))),
        variables=v.as_dict("x_e", "y_e", "v_xr", "v_yr", "omega_r", "k_t", "V_0", "V_t"),
        statement=f"[{robot.name}] theta_e = 0, k_t by ({kt_rule[2:]}){factor}, V_t <= V(0), (5) => "
        f"load(B) < V (1 + {margin})",
        timeout_ms=timeout_ms,
    )


def replay_level_witness(result: ProofResult, robot: Robot = PAPER_ROBOT, kt_rule: str = "eq13") -> dict[str, float]:
    """Run a counterexample of :func:`level_witness` through the numpy law and the numpy Lyapunov function.

    Returns the controller's ``load_B`` (:func:`omniproof.model.controller._control_core`), V(e) by
    :func:`omniproof.model.gains.lyapunov`, V(0), the reference load of (5), and ``k_t / k_t(rule)`` with
    k_t(rule) computed in floating point from V(0) (the factor the witness needs).
    """
    import math

    import numpy as np

    from ..model.controller import _control_core
    from ..model.eta import get_eta
    from ..model.gains import lyapunov

    if result.values is None:
        raise ValueError(f"{result.name} has no counterexample to replay (status {result.status})")
    x = result.values
    R = robot.floats()
    kt, V0 = x["k_t"], x["V_0"]
    e = get_eta("tanh")
    out = _control_core(
        *(np.asarray(x[k], dtype=float) for k in ("x_e", "y_e")),
        np.asarray(0.0),
        *(np.asarray(x[k], dtype=float) for k in ("v_xr", "v_yr", "omega_r")),
        R["V"],
        R["d"],
        kt,
        e,
        e,
        e,
        "derived",
    )
    if kt_rule == "eq13":
        kt_rule_value = R["mu"] * R["eps"] / (2 * R["d"] * math.sqrt(V0) + R["alpha"])
    else:
        kt_rule_value = R["mu"] * R["eps"] / (2 * R["d"] * math.sqrt(V0 + R["alpha"]))
    return {
        "load_B": float(out[7]),
        "V_e": float(lyapunov(x["x_e"], x["y_e"], 0.0, kt=kt)),
        "V_0": V0,
        "reference_load": (abs(x["v_xr"]) + abs(x["v_yr"]) + R["d"] * abs(x["omega_r"])) / R["V"],
        "k_t_over_rule": kt / kt_rule_value,
    }
