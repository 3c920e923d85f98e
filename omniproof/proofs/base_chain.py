"""The reference condition (eq. 5, 12), the k_t bound (eq. 13 and its closed form, "eq. 14") and the chain of
Sec. 3.2 redone on the polytope P of a base, and the inductive step that closes the k_t argument.  z3, over the
base's exact numbers (:class:`omniproof.proofs.base_law.ExactNumbers`).

Notation (paper's names; ``V`` of eq. 10 is ``V(t)``, ``V(0)``; wheel limits are ``V_j``): ``c = cos(theta_e)``,
``sigma = sin(theta_e)/theta_e``, ``W = v_xr y_e - v_yr x_e``, ``OA = (v_xr c, v_yr c, omega_r)``,
``B = OA + (0, 0, k_t W sigma)`` (eq. 11), ``rho_w = max_j |a_jw| / V_j`` (the load of a unit omega),
``h_x, h_y`` the largest ``|v_x|``, ``|v_y|`` over P, and the base's lever ``D = rho_w max(h_x, h_y)``
(:meth:`OmniBase.kt_lever`; ``D = d`` on the paper's robot).

Reference condition.  Eq. (5) on a base is ``load(v_xr, v_yr, omega_r) <= 1 - eps``; the text infers (12), OA in
``(1 - eps) P``.  Row j of (12) is ``|c p_j + q_j| <= (1 - eps) V_j`` with ``p_j = a_jx v_xr + a_jy v_yr``,
``q_j = a_jw omega_r``; as ``c`` runs over ``[-1, 1]`` the worst cases are ``c = +-1``, so (12) for every theta_e
holds exactly when both ``(v_xr, v_yr, omega_r)`` and ``(v_xr, v_yr, -omega_r)`` satisfy (5) (the condition
``ref-sym``, :meth:`OmniBase.reference_load`).  On a base symmetric under ``omega -> -omega`` (mecanum, X) eq. (5)
alone suffices (``ref-eq5``); on the kiwi base it does not (a counterexample, ``ref-witness``, replays).

The chain (per wheel j; ``T0_j = |a_j . B| / V_j``, and ``B`` in P iff every ``T0_j < 1``)::

    T0_j <= |a_j . OA| / V_j + rho_w k_t |W sigma|      step 1 (triangle inequality)
         <= 1 - eps + D k_t (|x_e| + |y_e|)             step 2 ((12); |v_xr| <= h_x, |v_yr| <= h_y)
         <= 1 - eps + D k_t sqrt(4 V(t))                step 3
         <= 1 - eps + 2 D k_t sqrt(V(0))                step 4 (V(t) <= V(0))
         <  1 - eps + mu eps                            step 5 ((13) on P: k_t (2 D sqrt(V(0)) + alpha) = mu eps)
         <  1                                           step 6

so eq. (13) and its closed form hold on P with ``d`` replaced by ``D``: ``k_t = mu eps / (2 D sqrt(V(0)) + alpha)``
and ``k_t = (-theta_e(0)^2 D + sqrt(theta_e(0)^4 D^2 + 2 (a + 2 alpha) mu^2 eps^2)) / (2 (a + 2 alpha) D)`` with
``a = x_e(0)^2 + y_e(0)^2`` (:func:`omniproof.kt_closed_form` with ``d = D``).

Inductive step.  With ``Vbar = (sqrt(V(0)) + alpha / (4 D))^2 > V(0)`` ((13)) or ``Vbar = V(0) + alpha/2 > V(0)``
(closed form), steps 4-5 hold on the larger set ``{V <= Vbar}``: there B is strictly inside P, hence (the law
lemmas of :mod:`omniproof.proofs.base_law`) every gain is >= 0, hence ``Vdot <= 0`` (``vdot``: the cross term of
(9) cancels, ``Vdot = -x_e step_x - y_e step_y - theta_e step_w / k_t``).  The sublevel set ``{V <= V(0)}`` is then
forward invariant by the standard first-exit argument: if ``V(t_2) > V(0)``, let ``t_1 = sup{t <= t_2 : V(t) <=
V(0)}``; ``V(t_1) = V(0) < Vbar``, so ``V <= Vbar`` on some ``[t_1, t_1 + tau]``, where ``Vdot <= 0`` gives
``V <= V(0)``, contradicting the choice of ``t_1``.  (For absolutely continuous solutions of the discontinuous
closed loop, with ``Vdot`` read almost everywhere.)
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import sympy as sp
import z3

from ..model.base import OmniBase
from .base_law import LOGIC, ExactNumbers
from .smt import ProofResult, chain_status, prove, zabs

__all__ = [
    "RefConditionProof",
    "reference_condition",
    "replay_reference_witness",
    "BaseChainProof",
    "base_chain",
    "InvarianceProof",
    "invariance",
    "vdot_obligation",
]

_TIMEOUT_MS = 20_000
_WITNESS_MARGIN = sp.Rational(11, 10)  # the witness puts OA at load >= 1.1: outside P with room for rounding


def _vars():
    return dict(
        zip(
            "v_xr v_yr omega_r c sigma x_e y_e theta_e k_t eps alpha mu V_t V_0 r s0 w s1 w1".split(),
            z3.Reals("v_xr v_yr omega_r c sigma x_e y_e theta_e k_t eps alpha mu V_t V_0 r s0 w s1 w1"),
            strict=True,
        )
    )


def _row(num: ExactNumbers, base: OmniBase, j: int, p) -> z3.ArithRef:
    row = base.exact_matrix.row(j)
    return z3.Sum([num(row[k]) * p[k] for k in range(3) if sp.sympify(row[k]) != 0] or [z3.RealVal(0)])


def _inside(num, base, p, scale) -> list[z3.BoolRef]:
    """``|a_i . p| <= scale V_i`` for every wheel (scale a z3 term)."""
    return [zabs(_row(num, base, i, p)) <= scale * num(base.exact_limits[i]) for i in range(base.n_wheels)]


# ------------------------------------------------------------------------------------ reference condition


@dataclass(frozen=True)
class RefConditionProof:
    """Does eq. (5) give (12) on this base for every theta_e?  And the condition that does.

    Attributes
    ----------
    eq5_rows : tuple of ProofResult
        ``ref-eq5[j]``: (5), ``|c| <= 1`` => row j of (12).  All proved on an omega-symmetric base.
    eq5_status : str
        chain_status of those rows.
    witness : ProofResult or None
        When some row fails: z3's search for (5) with OA at load >= 1.1 (then B = OA outside P for x_e = y_e = 0).
    sym_rows : tuple of ProofResult
        ``ref-sym[j]``: (5) for ``(v_xr, v_yr, +-omega_r)`` (row j), ``|c| <= 1`` => row j of (12).
    sym_status : str
    """

    base: OmniBase
    eq5_rows: tuple[ProofResult, ...]
    eq5_status: str
    witness: ProofResult | None
    sym_rows: tuple[ProofResult, ...]
    sym_status: str

    @property
    def results(self) -> tuple[ProofResult, ...]:
        return (*self.eq5_rows, *(() if self.witness is None else (self.witness,)), *self.sym_rows)


def _ref_row(base: OmniBase, j: int, kind: str, v: dict, timeout_ms: int) -> ProofResult:
    """``ref-eq5[j]`` (hypothesis: eq. 5 for every wheel) or ``ref-sym[j]`` (wheel j for ``+-omega_r``) => row j
    of (12)."""
    vxr, vyr, wr, c, eps = v["v_xr"], v["v_yr"], v["omega_r"], v["c"], v["eps"]
    ref, oa = (vxr, vyr, wr), (vxr * c, vyr * c, wr)
    num = ExactNumbers()
    Vj = num(base.exact_limits[j])
    hyp = [eps > 0, eps < 1, c >= -1, c <= 1]
    if kind == "eq5":
        hyp += _inside(num, base, ref, 1 - eps)
        text = f"eq. (5) on P, |cos(theta_e)| <= 1 => wheel {j + 1} of (12): |a_{j + 1}.OA| <= (1 - eps) V_{j + 1}"
    else:
        hyp += [
            zabs(_row(num, base, j, ref)) <= (1 - eps) * Vj,
            zabs(_row(num, base, j, (vxr, vyr, -wr))) <= (1 - eps) * Vj,
        ]
        text = (
            f"|a_{j + 1}.(v_xr, v_yr, +-omega_r)| <= (1 - eps) V_{j + 1}, |cos(theta_e)| <= 1 => "
            f"|a_{j + 1}.OA| <= (1 - eps) V_{j + 1}"
        )
    return prove(
        f"{base.name}:ref-{kind}[{j + 1}]",
        hypotheses=num.side + hyp,
        conclusion=zabs(_row(num, base, j, oa)) <= (1 - eps) * Vj,
        variables={k: v[k] for k in ("v_xr", "v_yr", "omega_r", "c", "eps")},
        statement=f"[{base.name}] {text}",
        timeout_ms=timeout_ms,
        logic=LOGIC,
    )


@functools.lru_cache(maxsize=16)
def reference_condition(base: OmniBase, timeout_ms: int = _TIMEOUT_MS) -> RefConditionProof:
    """The ``ref-eq5``, ``ref-witness`` and ``ref-sym`` obligations of the module docstring."""
    v = _vars()
    vxr, vyr, wr, c, eps = v["v_xr"], v["v_yr"], v["omega_r"], v["c"], v["eps"]
    ref, oa = (vxr, vyr, wr), (vxr * c, vyr * c, wr)
    varmap = {k: v[k] for k in ("v_xr", "v_yr", "omega_r", "c", "eps")}
    eq5_rows = [_ref_row(base, j, "eq5", v, timeout_ms) for j in range(base.n_wheels)]
    sym_rows = [_ref_row(base, j, "sym", v, timeout_ms) for j in range(base.n_wheels)]
    eq5_status = chain_status(eq5_rows)
    witness = None
    if eq5_status != "proved":
        num = ExactNumbers()
        m = num(_WITNESS_MARGIN)
        hyp = [*num.side, eps > 0, eps < 1, c >= -1, c <= 1, *_inside(num, base, ref, 1 - eps)]
        witness = prove(
            f"{base.name}:ref-witness",
            hypotheses=hyp,
            conclusion=z3.And(
                *(zabs(_row(num, base, j, oa)) < m * num(base.exact_limits[j]) for j in range(base.n_wheels))
            ),
            variables=varmap,
            statement=f"[{base.name}] eq. (5) on P, |cos(theta_e)| <= 1 => load(OA) < 1.1 (a model: B = OA outside P "
            "for x_e = y_e = 0)",
            timeout_ms=timeout_ms,
            logic=LOGIC,
        )
    return RefConditionProof(base, tuple(eq5_rows), eq5_status, witness, tuple(sym_rows), chain_status(sym_rows))


def replay_reference_witness(proof: RefConditionProof, kt: float = 1e-3) -> dict | None:
    """Replay ``ref-witness``: theta_e = arccos(c), x_e = y_e = 0 (so B = OA), through the numeric law.

    Returns the state, eq. (5)'s load of the reference (``<= 1 - eps``), the load of B by
    :func:`omniproof.model.raycast.point_B` and ``OmniBase.load`` (``>= 1``), and the message of
    :func:`omniproof.control` (which refuses the state).
    """
    from ..model.controller import control
    from ..model.raycast import point_B

    w = proof.witness
    if w is None or w.status != "counterexample":
        return None
    vals = w.values
    te = math.acos(max(-1.0, min(1.0, vals["c"])))
    st = {"x_e": 0.0, "y_e": 0.0, "theta_e": te, "v_xr": vals["v_xr"], "v_yr": vals["v_yr"], "omega_r": vals["omega_r"]}
    base = proof.base
    bx, by, bw = point_B(0.0, 0.0, te, st["v_xr"], st["v_yr"], st["omega_r"], kt)
    out = dict(st) | {"eps": vals["eps"], "k_t": kt}
    out["reference_load"] = float(base.load(st["v_xr"], st["v_yr"], st["omega_r"]))
    out["load_B"] = float(base.load(bx, by, bw))
    try:
        control(*st.values(), base=base, kt=kt)
        out["control"] = "accepted"
    except ValueError as exc:
        out["control"] = str(exc)
    out["replays"] = bool(out["reference_load"] <= 1 - vals["eps"] + 1e-12 and out["load_B"] >= 1.0)
    return out


# ---------------------------------------------------------------------------------------------- chain


@dataclass(frozen=True)
class BaseChainProof:
    """The chain of Sec. 3.2 on P: obligations by step (see the module docstring) and the constants used.

    ``steps`` maps the step name (``"1"``, ``"2a"``, ``"2b"``, ``"2c"``, ``"2d"``, ``"3"``, ``"4"``, ``"5"``,
    ``"5-closed"``, ``"6"``, ``"conclusion"``) to its obligations; ``D``, ``rho_w``, ``h`` are exact.
    """

    base: OmniBase
    D: sp.Expr
    rho_w: sp.Expr
    h: tuple[sp.Expr, sp.Expr]
    steps: dict[str, tuple[ProofResult, ...]] = field(repr=False)
    status: str = "unknown"

    @property
    def results(self) -> tuple[ProofResult, ...]:
        return tuple(r for rs in self.steps.values() for r in rs)


def _terms(num: ExactNumbers, base: OmniBase, v: dict, j: int, D: sp.Expr, rho: sp.Expr):
    W = v["v_xr"] * v["y_e"] - v["v_yr"] * v["x_e"]
    c = v["c"]
    oa = (v["v_xr"] * c, v["v_yr"] * c, v["omega_r"])
    b = (oa[0], oa[1], v["omega_r"] + v["k_t"] * W * v["sigma"])
    inv = num(sp.radsimp(1 / base.exact_limits[j]))
    Dz = num(D)
    T0 = zabs(_row(num, base, j, b)) * inv
    T1 = zabs(_row(num, base, j, oa)) * inv + num(rho) * v["k_t"] * zabs(W * v["sigma"])
    T2 = 1 - v["eps"] + Dz * v["k_t"] * (zabs(v["x_e"]) + zabs(v["y_e"]))
    T3 = 1 - v["eps"] + Dz * v["k_t"] * v["r"]
    T4 = 1 - v["eps"] + 2 * Dz * v["k_t"] * v["s0"]
    T5 = 1 - v["eps"] + v["mu"] * v["eps"]
    return T0, T1, T2, T3, T4, T5, W, oa


def _assume(v: dict, key: str, num: ExactNumbers | None = None, D=None) -> list[z3.BoolRef]:
    if key == "kt":
        return [v["k_t"] > 0]
    if key == "eps":
        return [v["eps"] > 0, v["eps"] < 1]
    if key == "mu":
        return [v["mu"] > 0, v["mu"] < 1]
    if key == "cos":
        return [v["c"] >= -1, v["c"] <= 1]
    if key == "sinc":
        return [v["sigma"] >= -1, v["sigma"] <= 1]
    if key == "lyap":
        return [v["V_t"] == (v["x_e"] * v["x_e"] + v["y_e"] * v["y_e"] + v["theta_e"] * v["theta_e"] / v["k_t"]) / 2]
    if key == "sqrt4V":
        return [v["r"] >= 0, v["r"] * v["r"] == 4 * v["V_t"]]
    if key == "sqrtV0":
        return [v["s0"] >= 0, v["s0"] * v["s0"] == v["V_0"]]
    if key == "Vdecr":
        return [v["V_t"] <= v["V_0"]]
    if key == "eq13":
        return [v["alpha"] > 0, v["k_t"] * (2 * num(D) * v["s0"] + v["alpha"]) == v["mu"] * v["eps"]]
    if key == "eq14":
        return [
            v["alpha"] > 0,
            v["w"] >= 0,
            v["w"] * v["w"] == v["V_0"] + v["alpha"],
            2 * num(D) * v["k_t"] * v["w"] == v["mu"] * v["eps"],
        ]
    raise KeyError(key)


def _ob(name, hyp, concl, v, statement, timeout_ms):
    return prove(name, hypotheses=hyp, conclusion=concl, variables=v, statement=statement, timeout_ms=timeout_ms,
                 logic=LOGIC)  # fmt: skip


@functools.lru_cache(maxsize=16)
def base_chain(base: OmniBase, timeout_ms: int = _TIMEOUT_MS) -> BaseChainProof:
    """Every step of the chain on ``base`` (module docstring), one obligation per wheel where a step is per row."""
    hx, hy, _ = base.extent()
    rho, D = base.omega_load(), base.kt_lever()
    v = _vars()
    nm = base.name
    steps: dict[str, list[ProofResult]] = {k: [] for k in ("1", "2a", "2b", "2c", "2d", "3", "4", "5", "5-closed", "6")}
    sym = base.omega_symmetric
    for j in range(base.n_wheels):
        num = ExactNumbers()
        T0, T1, T2, _, _, _, W, oa = _terms(num, base, v, j, D, rho)
        steps["1"].append(
            _ob(f"{nm}:chain-1[{j + 1}]", num.side + _assume(v, "kt"), T0 <= T1, v,
                f"[{nm}] wheel {j + 1}: |a.B|/V <= |a.OA|/V + rho_w k_t |W sigma| (rho_w = {rho})", timeout_ms)
        )  # fmt: skip
        Vj = num(base.exact_limits[j])
        ref, flip = (v["v_xr"], v["v_yr"], v["omega_r"]), (v["v_xr"], v["v_yr"], -v["omega_r"])
        cond = [
            zabs(_row(num, base, i, ref)) <= (1 - v["eps"]) * num(base.exact_limits[i]) for i in range(base.n_wheels)
        ]
        if not sym:
            cond += [zabs(_row(num, base, j, flip)) <= (1 - v["eps"]) * Vj]
        eq12j = zabs(_row(num, base, j, oa)) * num(sp.radsimp(1 / base.exact_limits[j])) <= 1 - v["eps"]
        what = "eq. (5)" if sym else "eq. (5) and the reference condition for (v_xr, v_yr, -omega_r)"
        steps["2a"].append(
            _ob(f"{nm}:chain-2a[{j + 1}]", num.side + _assume(v, "eps") + _assume(v, "cos") + cond, eq12j, v,
                f"[{nm}] {what}, |c| <= 1 => wheel {j + 1} of (12)", timeout_ms)
        )  # fmt: skip
        sinc_term = num(rho) * v["k_t"] * zabs(W * v["sigma"]) <= num(D) * v["k_t"] * (zabs(v["x_e"]) + zabs(v["y_e"]))
        steps["2d"].append(
            _ob(f"{nm}:chain-2d[{j + 1}]", num.side + [eq12j, sinc_term], T1 <= T2, v,
                f"[{nm}] wheel {j + 1}: (12) and the sinc-term bound => |a.OA|/V + rho_w k_t |W sigma| <= "
                "1 - eps + D k_t (|x_e| + |y_e|)", timeout_ms)
        )  # fmt: skip
    num = ExactNumbers()
    ref = (v["v_xr"], v["v_yr"], v["omega_r"])
    cond = _inside(num, base, ref, 1 - v["eps"])
    steps["2b"].append(
        _ob(f"{nm}:chain-2b", num.side + _assume(v, "eps") + cond,
            z3.And(zabs(v["v_xr"]) <= num(hx), zabs(v["v_yr"]) <= num(hy)), v,
            f"[{nm}] eq. (5) on P => |v_xr| <= h_x = {hx}, |v_yr| <= h_y = {hy}", timeout_ms)
    )  # fmt: skip
    num = ExactNumbers()
    W = v["v_xr"] * v["y_e"] - v["v_yr"] * v["x_e"]
    hyp = [zabs(v["v_xr"]) <= num(hx), zabs(v["v_yr"]) <= num(hy), *_assume(v, "sinc"), *_assume(v, "kt")]
    concl = num(rho) * v["k_t"] * zabs(W * v["sigma"]) <= num(D) * v["k_t"] * (zabs(v["x_e"]) + zabs(v["y_e"]))
    steps["2c"].append(
        _ob(f"{nm}:chain-2c", num.side + hyp, concl, v,
            f"[{nm}] |v_xr| <= h_x, |v_yr| <= h_y, |sigma| <= 1 => rho_w k_t |W sigma| <= D k_t (|x_e| + |y_e|), "
            f"D = rho_w max(h_x, h_y) = {D}", timeout_ms)
    )  # fmt: skip
    num = ExactNumbers()
    _, _, T2, T3, T4, T5, _, _ = _terms(num, base, v, 0, D, rho)
    steps["3"].append(
        _ob(f"{nm}:chain-3", num.side + _assume(v, "kt") + _assume(v, "lyap") + _assume(v, "sqrt4V"), T2 <= T3, v,
            f"[{nm}] 1 - eps + D k_t (|x_e| + |y_e|) <= 1 - eps + D k_t sqrt(4 V(t))", timeout_ms)
    )  # fmt: skip
    hyp4 = _assume(v, "kt") + _assume(v, "sqrt4V") + _assume(v, "sqrtV0") + _assume(v, "Vdecr")
    steps["4"].append(
        _ob(f"{nm}:chain-4", num.side + hyp4, T3 <= T4, v,
            f"[{nm}] V(t) <= V(0) => 1 - eps + D k_t sqrt(4 V(t)) <= 1 - eps + 2 D k_t sqrt(V(0))", timeout_ms)
    )  # fmt: skip
    hyp5 = _assume(v, "kt") + _assume(v, "sqrtV0") + _assume(v, "eq13", num, D)
    steps["5"].append(
        _ob(f"{nm}:chain-5", num.side + hyp5, T4 < T5, v,
            f"[{nm}] k_t (2 D sqrt(V(0)) + alpha) = mu eps (eq. 13 on P) => 2 D k_t sqrt(V(0)) < mu eps", timeout_ms)
    )  # fmt: skip
    hyp5c = _assume(v, "kt") + _assume(v, "sqrtV0") + _assume(v, "eq14", num, D)
    steps["5-closed"].append(
        _ob(f"{nm}:chain-5-closed", num.side + hyp5c, T4 < T5, v,
            f"[{nm}] 2 D k_t sqrt(V(0) + alpha) = mu eps (the closed form on P) => 2 D k_t sqrt(V(0)) < mu eps",
            timeout_ms)
    )  # fmt: skip
    steps["6"].append(
        _ob(f"{nm}:chain-6", _assume(v, "eps") + _assume(v, "mu"), T5 < 1, v, f"[{nm}] 1 - eps + mu eps < 1",
            timeout_ms)
    )  # fmt: skip
    t = z3.Reals("t0 t1 t2 t3 t4 t5")
    conc = _ob(
        f"{nm}:chain-conclusion",
        [t[0] <= t[1], t[1] <= t[2], t[2] <= t[3], t[3] <= t[4], t[4] < t[5], t[5] < 1],
        t[0] < 1,
        {f"T{i}": ti for i, ti in enumerate(t)},
        f"[{nm}] T0_j <= T1_j <= T2 <= T3 <= T4 < T5 < 1 for every wheel j => every |a_j.B| < V_j: B strictly inside P",
        timeout_ms,
    )
    out = {k: tuple(rs) for k, rs in steps.items()} | {"conclusion": (conc,)}
    status = chain_status(r for k, rs in out.items() if k != "5-closed" for r in rs)
    return BaseChainProof(base, D, rho, (hx, hy), out, status)


# ------------------------------------------------------------------------------------------- inductive step


@functools.lru_cache(maxsize=4)
def vdot_obligation(name: str = "any base", timeout_ms: int = _TIMEOUT_MS) -> ProofResult:
    """Vdot <= 0 under the law: eq. (7) with inputs B + steps, each step ``eta sign(error) t`` with eta, t >= 0.

    ``v_x = v_xr c + f_1 sign(x_e) t_1``, ``v_y = v_yr c + f_2 sign(y_e) t_2``,
    ``omega = omega_r + k_t W sigma + f_3 sign(theta_e) t_3`` with ``sin(theta_e) = sigma theta_e``; then
    ``Vdot = x_e xdot_e + y_e ydot_e + theta_e thetadot_e / k_t <= 0`` (the cross term cancels).  The obligation
    does not depend on the base (the base enters through the signs of the steps, :mod:`omniproof.proofs.base_law`).
    """
    n = "x_e y_e theta_e c s sigma v_xr v_yr omega_r k_t f1 f2 f3 t1 t2 t3"
    xe, ye, th, c, sn, sig, vxr, vyr, wr, kt, f1, f2, f3, t1, t2, t3 = z3.Reals(n)
    from .smt import zsign

    vx = vxr * c + f1 * zsign(xe) * t1
    vy = vyr * c + f2 * zsign(ye) * t2
    om = wr + kt * (vxr * ye - vyr * xe) * sig + f3 * zsign(th) * t3
    vdot = xe * (vxr * c - vyr * sn + om * ye - vx) + ye * (vxr * sn + vyr * c - om * xe - vy) + th * (wr - om) / kt
    return prove(
        f"{name}:vdot",
        hypotheses=[kt > 0, sn == sig * th, f1 >= 0, f2 >= 0, f3 >= 0, t1 >= 0, t2 >= 0, t3 >= 0],
        conclusion=vdot <= 0,
        variables=dict(zip(n.split(), (xe, ye, th, c, sn, sig, vxr, vyr, wr, kt, f1, f2, f3, t1, t2, t3), strict=True)),
        statement=f"[{name}] eq. (7) under the law (B + steps eta sign(e) t, eta, t >= 0): Vdot = x_e xdot_e + "
        "y_e ydot_e + theta_e thetadot_e / k_t <= 0",
        timeout_ms=timeout_ms,
        logic=LOGIC,
    )


@dataclass(frozen=True)
class InvarianceProof:
    """The inductive step on one base: on ``{V <= Vbar}`` (``Vbar > V(0)``) B is strictly inside P and Vdot <= 0.

    ``enlarged`` holds steps 4-5 on the larger set, for (13) (``s1 = sqrt(V(0)) + alpha/(4D)``) and for the closed
    form (``w1 = sqrt(V(0) + alpha/2)``); with steps 1-3, 6 and the conclusion of :func:`base_chain` they give B
    strictly inside on ``{V <= Vbar}``; the law lemmas give gains >= 0 there; ``vdot`` gives Vdot <= 0.
    """

    base: OmniBase
    enlarged: tuple[ProofResult, ...]
    vdot: ProofResult
    status: str


@functools.lru_cache(maxsize=16)
def invariance(base: OmniBase, timeout_ms: int = _TIMEOUT_MS) -> InvarianceProof:
    """The obligations of the inductive step (module docstring) for ``base``."""
    v = _vars()
    D = base.kt_lever()
    nm = base.name
    num = ExactNumbers()
    Dz = num(D)
    kt, alpha, s0, s1, r = v["k_t"], v["alpha"], v["s0"], v["s1"], v["r"]
    T3 = 1 - v["eps"] + Dz * kt * r
    enlarged = []
    s1_def = [s1 == s0 + alpha / (4 * Dz)]
    hyp = num.side + _assume(v, "kt") + _assume(v, "sqrt4V") + [s0 >= 0, alpha > 0, *s1_def, v["V_t"] <= s1 * s1]
    enlarged.append(
        _ob(f"{nm}:inv-4[eq13]", hyp, z3.And(T3 <= 1 - v["eps"] + 2 * Dz * kt * s1, s1 > s0), v,
            f"[{nm}] V(t) <= Vbar = (sqrt(V(0)) + alpha/(4D))^2 => 1 - eps + D k_t sqrt(4 V(t)) <= "
            "1 - eps + 2 D k_t sqrt(Vbar), and sqrt(Vbar) > sqrt(V(0))", timeout_ms)
    )  # fmt: skip
    hyp = num.side + _assume(v, "kt") + _assume(v, "eq13", num, D) + [s0 >= 0, *s1_def]
    enlarged.append(
        _ob(f"{nm}:inv-5[eq13]", hyp, 2 * Dz * kt * s1 < v["mu"] * v["eps"], v,
            f"[{nm}] eq. (13) on P => 2 D k_t sqrt(Vbar) < mu eps", timeout_ms)
    )  # fmt: skip
    w1 = v["w1"]
    hyp = num.side + _assume(v, "sqrt4V") + _assume(v, "kt")
    hyp += [alpha > 0, w1 >= 0, w1 * w1 == v["V_0"] + alpha / 2, v["V_0"] >= 0, v["V_t"] <= w1 * w1]
    enlarged.append(
        _ob(f"{nm}:inv-4[closed]", hyp, T3 <= 1 - v["eps"] + 2 * Dz * kt * w1, v,
            f"[{nm}] V(t) <= Vbar = V(0) + alpha/2 => 1 - eps + D k_t sqrt(4 V(t)) <= 1 - eps + 2 D k_t sqrt(Vbar)",
            timeout_ms)
    )  # fmt: skip
    hyp = num.side + _assume(v, "kt") + _assume(v, "eq14", num, D) + [w1 >= 0, w1 * w1 == v["V_0"] + alpha / 2]
    hyp += [v["V_0"] >= 0]
    enlarged.append(
        _ob(f"{nm}:inv-5[closed]", hyp, 2 * Dz * kt * w1 < v["mu"] * v["eps"], v,
            f"[{nm}] the closed form on P => 2 D k_t sqrt(V(0) + alpha/2) < mu eps", timeout_ms)
    )  # fmt: skip
    vd = vdot_obligation("any base", timeout_ms)
    return InvarianceProof(base, tuple(enlarged), vd, chain_status([*enlarged, vd]))
