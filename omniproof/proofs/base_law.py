"""z3 lemmas for the construction of Sec. 3.2 (eq. 15) on the polytope P of a base: the inputs stay in P and
the gains k_x, k_y, k_theta have the sign the paper states.  Over the base's exact numbers.

The law (:mod:`omniproof.model.raycast`) moves a point Q along ``s e_k`` (``s = sign(error)``) by
``f t`` with ``f = eta(|error|)`` and the ray length ``t = min_i t_i``,
``t_i = (V_i - s sign(a_ik) a_i . Q) / |a_ik|`` over the wheels with ``a_ik != 0``; the gain is ``f s t / error``.
Every obligation is stated with :func:`omniproof.proofs.smt.prove` (hypotheses, conclusion; one fresh solver and a
timeout each) and split into small lemmas (the field notes: a monolithic formula may never return):

* ``row[k, j, s]``  (axis k, wheel j, direction s = +1 / -1):  ``|a_j . Q| <= V_j`` =>  ``t_j >= 0`` and, for every
  ``0 <= t <= t_j`` (any ``t`` when ``a_jk = 0``) and ``0 <= f <= 1``, ``|a_j . (Q + f s t e_k)| <= V_j``;
* ``row-strict[k, j, s]``: the same with ``<`` for Q, ``f < 1``, and conclusion ``t_j > 0`` and ``< V_j``;
* ``min[k]``: the nested ``If`` the code's ``min`` is, ``t = min(t_1, ..., t_m)``, satisfies ``t <= t_i`` for all i,
  ``t >= 0`` when every ``t_i >= 0`` and ``t > 0`` when every ``t_i > 0`` (so the code's clamp ``max(t, 0)`` is a
  no-op in exact arithmetic for Q in P);
* ``gain-sign``: ``f >= 0, t >= 0, e != 0 => f sign(e) t / e >= 0``; ``f > 0, t > 0, e != 0 => ... > 0``.

Chaining (conjunction over the wheels, then over the steps, as in :mod:`omniproof.proofs.construction`): B strictly
inside P => C = B + f_1 s_1 t_1 e_x in P (rows for k = x with t = min, min[x]) => D in P => E in P; and with
``0 < eta < 1``: B strictly inside => C, D, E strictly inside and every gain > 0.

Exact numbers: rationals are z3 rationals; ``sqrt(k)`` (k a positive integer, as in ``sqrt(3)/2`` of the kiwi base)
is a z3 Real ``r_k`` with the hypotheses ``r_k * r_k == k``, ``r_k > 0``: the algebraic number itself, not an
enclosure.  Constants such as ``1/|a_ik|`` are simplified exactly in sympy first.  Obligations over rationals only
are linear apart from ``f t``; an ``r_k`` makes them nonlinear (z3's nlsat decides them).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import sympy as sp
import z3

from ..model.base import OmniBase, exact_sign
from .smt import ProofResult, chain_status, prove, zabs, zsign

__all__ = [
    "ExactNumbers",
    "LawProof",
    "law_lemmas",
    "GainWitness",
    "gain_witness",
    "replay_gain_witness",
    "AXES",
    "LOGIC",
]

#: The three steps: axis index -> (axis name, eta slot, error, gain, point before, point after).
AXES = {
    0: ("v_x", "eta_1", "x_e", "k_x", "B", "C"),
    1: ("v_y", "eta_2", "y_e", "k_y", "C", "D"),
    2: ("omega", "eta_3", "theta_e", "k_theta", "D", "E"),
}
#: Solver logic of the obligations (nonlinear real arithmetic without quantifiers).
LOGIC = "QF_NRA"
_TIMEOUT_MS = 20_000


class ExactNumbers:
    """Translate exact sympy numbers (Q and square roots of integers) into z3 terms.

    ``num(sympy_number)`` returns a z3 term; every ``sqrt(k)`` met becomes one z3 Real ``r_k`` whose defining
    facts ``r_k * r_k == k``, ``r_k > 0`` are collected in :attr:`side` (add them to the hypotheses).
    """

    def __init__(self) -> None:
        self.roots: dict[int, z3.ArithRef] = {}
        self.side: list[z3.BoolRef] = []

    def __call__(self, value) -> z3.ArithRef:
        e = sp.sympify(value)
        if e.is_Rational:
            return z3.RealVal(f"{e.p}/{e.q}")
        if e.is_Pow and e.base.is_Integer and e.base > 0 and e.exp == sp.Rational(1, 2):
            k = int(e.base)
            if k not in self.roots:
                r = z3.Real(f"sqrt_{k}")
                self.roots[k] = r
                self.side += [r * r == k, r > 0]
            return self.roots[k]
        if e.is_Pow and e.exp == -1:
            return 1 / self(e.base)
        if e.is_Add:
            return z3.Sum([self(a) for a in e.args])
        if e.is_Mul:
            out = self(e.args[0])
            for a in e.args[1:]:
                out = out * self(a)
            return out
        raise ValueError(f"cannot state {e} exactly in z3 (only rationals and square roots of integers)")

    def describe(self) -> str:
        """How the irrational entries were stated (for a claim's assumptions)."""
        if not self.roots:
            return "every entry rational (exact z3 rationals)"
        roots = ", ".join(f"sqrt({k}) as a z3 Real r with r*r == {k}, r > 0" for k in sorted(self.roots))
        return f"algebraic entries exact: {roots} (not a rational enclosure)"


def _dot(num: ExactNumbers, row, q) -> z3.ArithRef:
    return z3.Sum([num(row[j]) * q[j] for j in range(3) if sp.sympify(row[j]) != 0] or [z3.RealVal(0)])


def _ray_term(num: ExactNumbers, base: OmniBase, j: int, axis: int, q, s) -> z3.ArithRef:
    """``t_j = (V_j - s sign(a_jk) a_j . Q) (1/|a_jk|)``, the arithmetic of the law's kernel (in exact numbers)."""
    a = base.exact_matrix[j, axis]
    sg = exact_sign(a)
    inv = sp.radsimp(1 / sp.Abs(a))
    return (num(base.exact_limits[j]) - s * sg * _dot(num, base.exact_matrix.row(j), q)) * num(inv)


def _row_lemma(base: OmniBase, axis: int, j: int, s: int, strict: bool, timeout_ms: int) -> ProofResult:
    num = ExactNumbers()
    qx, qy, qw, t, f = z3.Reals("Q_x Q_y Q_w t f")
    q = (qx, qy, qw)
    row = base.exact_matrix.row(j)
    Vj = num(base.exact_limits[j])
    dot = _dot(num, row, q)
    a = base.exact_matrix[j, axis]
    moved = dot + f * s * t * num(a) if exact_sign(a) != 0 else dot
    hyp = [zabs(dot) < Vj if strict else zabs(dot) <= Vj, f >= 0, f < 1 if strict else f <= 1, t >= 0]
    concl = [zabs(moved) < Vj if strict else zabs(moved) <= Vj]
    if exact_sign(a) != 0:
        tj = _ray_term(num, base, j, axis, q, s)
        hyp.append(t <= tj)
        concl.insert(0, tj > 0 if strict else tj >= 0)
    name_ax, slot, _, _, before, after = AXES[axis]
    rel = "<" if strict else "<="
    frac = "[0, 1)" if strict else "[0, 1]"
    return prove(
        f"{base.name}:row{'-strict' if strict else ''}[{name_ax},{j + 1},{'+' if s > 0 else '-'}]",
        hypotheses=num.side + hyp,
        conclusion=z3.And(*concl),
        variables={"Q_x": qx, "Q_y": qy, "Q_w": qw, "t": t, "f": f},
        statement=f"[{base.name}] wheel {j + 1}, step along {name_ax} (s = {s:+d}): |a_{j + 1}.Q| {rel} V_{j + 1}, "
        f"{slot} = f in {frac}, 0 <= t <= t_{j + 1} => t_{j + 1} {'>' if strict else '>='} 0 and "
        f"|a_{j + 1}.(Q + f s t e)| {rel} V_{j + 1}",
        timeout_ms=timeout_ms,
        logic=LOGIC,
    )


def _min_lemma(m: int, axis: int, name: str, timeout_ms: int) -> ProofResult:
    ts = z3.Reals(" ".join(f"t_{i + 1}" for i in range(m)))
    t = ts[0]
    for ti in ts[1:]:
        t = z3.If(ti < t, ti, t)  # the reduction numpy's min performs
    concl = z3.And(
        *(t <= ti for ti in ts),
        z3.Or(*(t == ti for ti in ts)),
        z3.Implies(z3.And(*(ti >= 0 for ti in ts)), t >= 0),
        z3.Implies(z3.And(*(ti > 0 for ti in ts)), t > 0),
    )
    return prove(
        f"{name}:min[{AXES[axis][0]}]",
        hypotheses=[z3.BoolVal(True)],
        conclusion=concl,
        variables={f"t_{i + 1}": ti for i, ti in enumerate(ts)},
        statement=f"[{name}] t = min of the {m} ray lengths along {AXES[axis][0]}: t <= every t_i, t is one of them, "
        "t >= 0 if all t_i >= 0, t > 0 if all t_i > 0",
        timeout_ms=timeout_ms,
        logic=LOGIC,
    )


def _gain_sign(name: str, timeout_ms: int) -> tuple[ProofResult, ProofResult]:
    f, t, e = z3.Reals("f t e")
    g = f * zsign(e) * t / e
    nonneg = prove(
        f"{name}:gain-nonneg",
        hypotheses=[f >= 0, t >= 0, e != 0],
        conclusion=g >= 0,
        variables={"f": f, "t": t, "e": e},
        statement=f"[{name}] gain = eta sign(e) t / e >= 0 for eta >= 0, t >= 0, e != 0",
        timeout_ms=timeout_ms,
        logic=LOGIC,
    )
    pos = prove(
        f"{name}:gain-pos",
        hypotheses=[f > 0, t > 0, e != 0],
        conclusion=g > 0,
        variables={"f": f, "t": t, "e": e},
        statement=f"[{name}] gain = eta sign(e) t / e > 0 for eta > 0, t > 0, e != 0",
        timeout_ms=timeout_ms,
        logic=LOGIC,
    )
    return nonneg, pos


@dataclass(frozen=True)
class LawProof:
    """The lemmas of the construction on one base and what they chain to.

    Attributes
    ----------
    base : OmniBase
    rows, rows_strict : tuple of ProofResult
        ``row[k, j, s]`` and ``row-strict[k, j, s]`` for every axis, wheel and direction.
    mins : tuple of ProofResult
        ``min[k]`` per axis.
    gain_nonneg, gain_pos : ProofResult
    numbers : str
        How the exact entries were stated (rationals, algebraic roots).
    inside, strict, gains : str
        :func:`omniproof.proofs.smt.chain_status` of "B strictly inside => C, D, E in P" (rows, mins),
        "B strictly inside, eta < 1 => C, D, E strictly inside" and "gains >= 0 (and > 0 for 0 < eta < 1)".
    """

    base: OmniBase
    rows: tuple[ProofResult, ...]
    rows_strict: tuple[ProofResult, ...]
    mins: tuple[ProofResult, ...]
    gain_nonneg: ProofResult
    gain_pos: ProofResult
    numbers: str
    inside: str
    strict: str
    gains: str
    results: tuple[ProofResult, ...] = field(repr=False, default=())

    @property
    def seconds(self) -> float:
        """Total solver seconds."""
        return sum(r.seconds for r in self.results)


@functools.lru_cache(maxsize=16)
def law_lemmas(base: OmniBase, timeout_ms: int = _TIMEOUT_MS) -> LawProof:
    """Every lemma of the module docstring for ``base``; cached per base."""
    rows, strict = [], []
    for axis in range(3):
        for j in range(base.n_wheels):
            for s in (1, -1):
                rows.append(_row_lemma(base, axis, j, s, False, timeout_ms))
                strict.append(_row_lemma(base, axis, j, s, True, timeout_ms))
    mins = tuple(
        _min_lemma(
            sum(exact_sign(base.exact_matrix[j, k]) != 0 for j in range(base.n_wheels)), k, base.name, timeout_ms
        )
        for k in range(3)
    )
    nonneg, pos = _gain_sign(base.name, timeout_ms)
    num = ExactNumbers()
    for c in list(base.exact_matrix) + list(base.exact_limits):
        num(c)
    inside = chain_status([*rows, *mins])
    strict_s = chain_status([*strict, *mins])
    gains = chain_status([*rows, *strict, *mins, nonneg, pos])
    allr = (*rows, *strict, *mins, nonneg, pos)
    return LawProof(base, tuple(rows), tuple(strict), mins, nonneg, pos, num.describe(), inside, strict_s, gains, allr)


# ------------------------------------------------------------------------------------------- witness


@dataclass(frozen=True)
class GainWitness:
    """A state where a gain is 0 with its error nonzero, under eta = min(x, 1) (the paper's properties hold).

    ``result`` is the z3 answer on the actual chain B -> C -> D of the law with ``v_xr = v_yr = 0``
    (``B = (0, 0, omega_r)``, independent of k_t); ``inputs`` the arguments of :func:`omniproof.control`.
    """

    base: OmniBase
    gain: str
    result: ProofResult
    inputs: dict[str, float] | None


def _chain_point(base, num, q, axis, e, f):
    """One step of the law from q along axis with error e and fraction f, ray length = the code's min."""
    s = zsign(e)
    ts = [_ray_term(num, base, j, axis, q, s) for j in range(base.n_wheels) if exact_sign(base.exact_matrix[j, axis])]
    t = ts[0]
    for ti in ts[1:]:
        t = z3.If(ti < t, ti, t)
    new = list(q)
    new[axis] = q[axis] + f * s * t
    return tuple(new), f * s * t / e


@functools.lru_cache(maxsize=16)
def gain_witness(base: OmniBase, timeout_ms: int = _TIMEOUT_MS) -> GainWitness:
    """Search ``k_y = 0`` (then ``k_theta = 0``) with ``y_e != 0`` (``theta_e != 0``) on the chain of the law,
    eta = min(x, 1): ``|x_e| >= 1`` puts C on the boundary of P (and ``|y_e| >= 1`` puts D there)."""
    w, xe, ye, te = z3.Reals("omega_r x_e y_e theta_e")
    for gain, axis in (("k_y", 1), ("k_theta", 2)):
        num = ExactNumbers()
        B = (z3.RealVal(0), z3.RealVal(0), w)
        hyp = [*num.side]
        inside_B = [zabs(num(base.exact_matrix[j, 2]) * w) < num(base.exact_limits[j]) for j in range(base.n_wheels)]
        f1 = z3.If(zabs(xe) < 1, zabs(xe), z3.RealVal(1))
        f2 = z3.If(zabs(ye) < 1, zabs(ye), z3.RealVal(1))
        f3 = z3.If(zabs(te) < 1, zabs(te), z3.RealVal(1))
        C, _ = _chain_point(base, num, B, 0, xe, f1)
        if axis == 1:
            _, g = _chain_point(base, num, C, 1, ye, f2)
            extra = [xe != 0, ye != 0, zabs(xe) >= 1, te == 0]
        else:
            D, _ = _chain_point(base, num, C, 1, ye, f2)
            _, g = _chain_point(base, num, D, 2, te, f3)
            extra = [xe != 0, ye != 0, te != 0, zabs(ye) >= 1, zabs(te) <= 1]
        res = prove(
            f"{base.name}:witness:{gain}-pos-closed",
            hypotheses=[*num.side, *hyp, *inside_B, *extra],
            conclusion=g > 0,
            variables={"omega_r": w, "x_e": xe, "y_e": ye, "theta_e": te},
            statement=f"[{base.name}] eta = min(x, 1), B = (0, 0, omega_r) strictly inside P, error nonzero => "
            f"{gain} > 0 (on the chain of the law)",
            timeout_ms=timeout_ms,
            logic=LOGIC,
        )
        if res.status == "counterexample":
            v = res.values
            inputs = {"x_e": v["x_e"], "y_e": v["y_e"], "theta_e": v["theta_e"], "v_xr": 0.0, "v_yr": 0.0}
            inputs["omega_r"] = v["omega_r"]
            return GainWitness(base, gain, res, inputs)
    return GainWitness(base, gain, res, None)


def replay_gain_witness(w: GainWitness, kt: float = 1e-3) -> dict[str, float]:
    """Run a witness through :func:`omniproof.control` (``eta="clip"``) and report the gains and the load of B."""
    from ..model.controller import control

    if w.inputs is None:
        raise ValueError(f"no witness to replay for {w.base.name} (status {w.result.status})")
    i = w.inputs
    r = control(i["x_e"], i["y_e"], i["theta_e"], i["v_xr"], i["v_yr"], i["omega_r"], base=w.base, kt=kt, eta="clip")
    out = dict(i) | {"k_t": kt, "eta": "clip"}
    out |= {k: float(getattr(r, k)) for k in ("kx", "ky", "k_theta", "load_B", "vx", "vy", "omega")}
    err = {"k_y": i["y_e"], "k_theta": i["theta_e"]}[w.gain]
    out["gain"] = out[{"k_y": "ky", "k_theta": "k_theta"}[w.gain]]
    out["violated"] = bool(out["gain"] <= 0.0 and err != 0 and out["load_B"] < 1 and math.isfinite(out["gain"]))
    return out
