"""z3 lemmas for the construction of Sec. 3.2 (eq. 15): the inputs stay in the octahedron of eq. (3)
and the gains k_x, k_y, k_theta have the right sign.

Every obligation is stated as hypotheses => conclusion (:func:`omniproof.proofs.smt.prove`: z3, re-checked by
cvc5, hypotheses checked satisfiable), over exact reals, one fresh solver and one timeout each.  A step lemma
is about an arbitrary point Q of the octahedron and one step of the construction from it::

    C-step (eta_1, x_e):     C = Q + eta_1 (M - Q) e_x,  M_x = sign(x_e) (V - |Q_y| - d|Q_w|)
    D-step (eta_2, y_e):     D = Q + eta_2 (N - Q) e_y,  N_y = sign(y_e) (V - |Q_x| - d|Q_w|)
    E-step (eta_3, theta_e): E = Q + eta_3 (P - Q) e_w,  P_w = sign(theta_e) (V - |Q_x| - |Q_y|) / d

(``variant="printed"``: ``d Q_w`` instead of ``d|Q_w|`` in the C and D steps, eta_2(|theta_e|) as the
E fraction, ``k_theta = eta_3 (P_w - Q_w)`` without ``/theta_e``).  For each step:

* ``<S>-closed``  Q in the closed octahedron, eta in [0, 1]  =>  the new point is in it;
* ``<S>-strict``  Q strictly inside, eta in [0, 1)             =>  the new point is strictly inside;
* ``<k>-nonneg``  Q closed, eta in [0, 1], error != 0          =>  gain >= 0;
* ``<k>-pos``     Q strictly inside, eta in (0, 1], error != 0  =>  gain > 0;
* ``<k>-pos-closed`` Q only closed, eta in (0, 1], error != 0 =>  gain > 0 (fails: Q on the boundary).

The lemmas chain because each quantifies over *every* Q: B strictly inside (eq. 13) => C closed
(C-closed) => D closed (D-closed) => E closed (E-closed), so (15) as derived satisfies eq. (3).
For the printed law a failing lemma is realised by a *witness*: the same violation on the actual
chain O -> B -> C -> D -> E of (15) with ``v_xr = v_yr = 0`` (so ``B = (0, 0, omega_r)``), V = 2,
d = 0.7 (Sec. 4) and one eta = tanh for all slots (error magnitudes ``artanh(eta value)``), which
:func:`replay_witness` runs through :func:`omniproof.control`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

import z3

from .smt import ProofResult, chain_status, prove, zabs, zsign

__all__ = [
    "STEPS",
    "KINDS",
    "LEMMA_NAMES",
    "Replay",
    "Witness",
    "lemma",
    "all_lemmas",
    "chain_inside",
    "witness",
    "witness_chain",
    "replay_witness",
    "REPLAY_KT",
]

#: Steps of the construction: name -> (axis, eta slot, error name, gain name).
STEPS = {"C": (0, "eta_1", "x_e", "k_x"), "D": (1, "eta_2", "y_e", "k_y"), "E": (2, "eta_3", "theta_e", "k_theta")}
KINDS = ("closed", "strict", "nonneg", "pos", "pos-closed")
LEMMA_NAMES = tuple(
    f"{step}-{kind}" if kind in ("closed", "strict") else f"{STEPS[step][3]}-{kind}" for step in STEPS for kind in KINDS
)
#: k_t used in replays (the value of Sec. 4); with v_xr = v_yr = 0 the law does not depend on it.
REPLAY_KT = 1.6203e-4
_WITNESS_V, _WITNESS_D = Fraction(2), Fraction(7, 10)


def _load(p, d):
    return zabs(p[0]) + zabs(p[1]) + d * zabs(p[2])


def _step(variant: str, step: str, q, e, f, f_gain, V, d):
    """One step from point q: (new point, gain).  ``f`` moves the point, ``f_gain`` enters printed k_theta."""
    axis = STEPS[step][0]
    w = zabs(q[2]) if variant == "derived" else q[2]
    if axis == 0:
        target = zsign(e) * (V - zabs(q[1]) - d * w)
    elif axis == 1:
        target = zsign(e) * (V - zabs(q[0]) - d * w)
    else:
        target = zsign(e) * (V - zabs(q[0]) - zabs(q[1])) / d
    move = f * (target - q[axis])
    new = list(q)
    new[axis] = q[axis] + move
    if step == "E" and variant == "printed":
        gain = f_gain * (target - q[2])
    else:
        gain = move / e
    return tuple(new), gain


def _formula(kind: str, variant: str, step: str, q, e, f, f_gain, V, d):
    """(hypotheses, conclusion) of lemma ``kind`` for the step from ``q``."""
    new, gain = _step(variant, step, q, e, f, f_gain, V, d)
    closed_q, strict_q = _load(q, d) <= V, _load(q, d) < V
    frac = [f_gain >= 0, f_gain <= 1]
    if kind == "closed":
        return [closed_q, f >= 0, f <= 1], _load(new, d) <= V
    if kind == "strict":
        return [strict_q, f >= 0, f < 1], _load(new, d) < V
    if kind == "nonneg":
        return [closed_q, f >= 0, f <= 1, e != 0, *frac], gain >= 0
    if kind == "pos":
        return [strict_q, f > 0, f <= 1, e != 0, *frac, f_gain > 0], gain > 0
    if kind == "pos-closed":
        return [closed_q, f > 0, f <= 1, e != 0, *frac, f_gain > 0], gain > 0
    raise ValueError(f"kind must be one of {KINDS}; got {kind!r}")


def _split(name: str) -> tuple[str, str]:
    for step, (_, _, _, gain) in STEPS.items():
        for kind in KINDS:
            if name in (f"{step}-{kind}", f"{gain}-{kind}"):
                return step, kind
    raise ValueError(f"lemma name must be one of {', '.join(LEMMA_NAMES)}; got {name!r}")


def _statement(variant: str, step: str, kind: str) -> str:
    axis, slot, err, gain = STEPS[step]
    if variant == "printed" and step == "E":
        slot = "eta_2(|theta_e|)"
    pt = {"C": "B", "D": "C", "E": "D"}[step]
    text = {
        "closed": f"{pt} in the closed octahedron, {slot} in [0,1] => {step} in the closed octahedron",
        "strict": f"{pt} strictly inside, {slot} in [0,1) => {step} strictly inside",
        "nonneg": f"{pt} in the closed octahedron, {err} != 0 => {gain} >= 0",
        "pos": f"{pt} strictly inside, {slot} > 0, {err} != 0 => {gain} > 0",
        "pos-closed": f"{pt} in the closed octahedron, {slot} > 0, {err} != 0 => {gain} > 0",
    }[kind]
    return f"[{variant}] {text}"


def lemma(name: str, variant: str = "derived", *, timeout_ms: int = 20_000) -> ProofResult:
    """Prove (or refute) one step lemma for ``variant`` ("derived" or "printed").

    Parameters
    ----------
    name : str
        One of :data:`LEMMA_NAMES` (``"C-closed"``, ``"k_y-pos"``, ...).
    variant : {"derived", "printed"}
    timeout_ms : int
        z3 timeout for this obligation.
    """
    if variant not in ("derived", "printed"):
        raise ValueError(f"variant must be one of 'derived', 'printed'; got {variant!r}")
    step, kind = _split(name)
    V, d, qx, qy, qw, e, f, fg = z3.Reals("V d Q_x Q_y Q_w e eta eta_gain")
    q = (qx, qy, qw)
    hyp, goal = _formula(kind, variant, step, q, e, f, fg, V, d)
    variables = {"V": V, "d": d, "Q_x": qx, "Q_y": qy, "Q_w": qw, STEPS[step][2]: e, "eta": f}
    if variant == "printed" and step == "E":
        variables["eta_3(|theta_e|)"] = fg
    return prove(
        f"{name}[{variant}]",
        hypotheses=[V > 0, d > 0, *hyp],
        conclusion=goal,
        variables=variables,
        statement=_statement(variant, step, kind),
        timeout_ms=timeout_ms,
    )


def all_lemmas(variant: str = "derived", *, timeout_ms: int = 20_000) -> dict[str, ProofResult]:
    """Every lemma of :data:`LEMMA_NAMES` for ``variant``, by name."""
    return {name: lemma(name, variant, timeout_ms=timeout_ms) for name in LEMMA_NAMES}


@dataclass(frozen=True)
class ChainResult:
    """The chained result ``B strictly inside => E in the closed octahedron`` (and its strict form)."""

    variant: str
    status: str
    strict_status: str
    gains_status: str
    lemmas: dict[str, ProofResult] = field(repr=False)


def chain_inside(lemmas: dict[str, ProofResult], variant: str = "derived") -> ChainResult:
    """Chain the lemmas: C-closed, D-closed, E-closed (E in eq. 3); C/D/E-strict; k_x/k_y/k_theta-nonneg and -pos."""
    closed = chain_status(lemmas[n] for n in ("C-closed", "D-closed", "E-closed"))
    strict = chain_status(lemmas[n] for n in ("C-strict", "D-strict", "E-strict"))
    gains = chain_status(
        lemmas[n] for n in ("k_x-nonneg", "k_y-nonneg", "k_theta-nonneg", "k_x-pos", "k_y-pos", "k_theta-pos")
    )
    return ChainResult(variant, closed, strict, gains, lemmas)


# --------------------------------------------------------------------------------------------------
# witnesses on the actual chain of (15), and their numeric replay
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Witness:
    """A concrete violation of a lemma (or ``"E-chain"``) on the chain O -> B -> C -> D -> E of (15).

    ``result`` is the z3 answer (``counterexample`` with the model, or ``proved`` when no witness of
    this shape exists).  ``inputs`` are the arguments of :func:`omniproof.control` (floats), ``fractions``
    the eta values the model uses.
    """

    lemma: str
    variant: str
    eta: str
    result: ProofResult
    inputs: dict[str, float] | None
    fractions: dict[str, float] | None


def witness(
    name: str, variant: str = "printed", *, eta: str = "tanh", extra: str = "", timeout_ms: int = 20_000
) -> Witness:
    """Search a violation of lemma ``name`` on the chain of (15) with ``v_xr = v_yr = 0``, V = 2, d = 0.7.

    Parameters
    ----------
    name : str
        Lemma name (:data:`LEMMA_NAMES`).
    variant : {"derived", "printed"}
    eta : {"tanh", "clip"}
        One eta for all slots.  ``"tanh"``: eta values in [0, 1) (error ``artanh(value)``);
        ``"clip"`` (``min(x, 1)``, admissible by the paper's properties): values in [0, 1], error = value.
    extra : {"", "omega_r=0"}
        Optional extra constraint (exact zeros in a replay).
    """
    if eta not in ("tanh", "clip"):
        raise ValueError(f"eta must be one of 'tanh', 'clip'; got {eta!r}")
    step, kind = _split(name)
    w, xe, ye, te, f1, f2, f3 = z3.Reals("omega_r x_e y_e theta_e eta_x eta_y eta_theta")
    V, d = z3.RealVal(_WITNESS_V), z3.RealVal(_WITNESS_D)
    cons = [d * zabs(w) < V]  # the reference (0, 0, omega_r) satisfies eq. (5) for some eps > 0
    for e, f in ((xe, f1), (ye, f2), (te, f3)):
        cons += [f >= 0, (f < 1) if eta == "tanh" else (f <= 1), (e == 0) == (f == 0)]
        if eta == "clip":
            cons.append(zabs(e) == f)  # min(|e|, 1) = f with |e| <= 1
    if extra == "omega_r=0":
        cons.append(w == 0)
    elif extra:
        raise ValueError(f"extra must be '' or 'omega_r=0'; got {extra!r}")
    B = (z3.RealVal(0), z3.RealVal(0), w)
    C, _ = _step(variant, "C", B, xe, f1, f1, V, d)
    D, _ = _step(variant, "D", C, ye, f2, f2, V, d)
    prev = {"C": B, "D": C, "E": D}[step]
    err, frac = {"C": (xe, f1), "D": (ye, f2), "E": (te, f3)}[step]
    hyp, goal = _formula(kind, variant, step, prev, err, frac, f3, V, d)
    variables = {"omega_r": w, "x_e": xe, "y_e": ye, "theta_e": te, "eta_x": f1, "eta_y": f2, "eta_theta": f3}
    tag = "".join(f"[{t}]" for t in (f"eta={eta}" if eta != "tanh" else "", extra) if t)
    res = prove(
        f"witness:{name}[{variant}]{tag}",
        hypotheses=[*cons, *hyp],
        conclusion=goal,
        variables=variables,
        statement=f"witness on the chain of (15): {_statement(variant, step, kind)}",
        timeout_ms=timeout_ms,
    )
    return _to_witness(name, variant, eta, res)


def witness_chain(variant: str = "printed", *, eta: str = "tanh", timeout_ms: int = 20_000) -> Witness:
    """Search ``E`` outside the octahedron on the whole chain of (15) (B strictly inside), same setting as
    :func:`witness`.  ``unsat`` (status ``proved``) for the derived law: no such state exists."""
    if eta not in ("tanh", "clip"):
        raise ValueError(f"eta must be one of 'tanh', 'clip'; got {eta!r}")
    w, xe, ye, te, f1, f2, f3 = z3.Reals("omega_r x_e y_e theta_e eta_x eta_y eta_theta")
    V, d = z3.RealVal(_WITNESS_V), z3.RealVal(_WITNESS_D)
    cons = [d * zabs(w) < V]
    for e, f in ((xe, f1), (ye, f2), (te, f3)):
        cons += [f >= 0, (f < 1) if eta == "tanh" else (f <= 1), (e == 0) == (f == 0)]
        if eta == "clip":
            cons.append(zabs(e) == f)
    B = (z3.RealVal(0), z3.RealVal(0), w)
    C, _ = _step(variant, "C", B, xe, f1, f1, V, d)
    D, _ = _step(variant, "D", C, ye, f2, f2, V, d)
    E, _ = _step(variant, "E", D, te, f3, f3, V, d)
    variables = {"omega_r": w, "x_e": xe, "y_e": ye, "theta_e": te, "eta_x": f1, "eta_y": f2, "eta_theta": f3}
    tag = f"[eta={eta}]" if eta != "tanh" else ""
    res = prove(
        f"witness:chain[{variant}]{tag}",
        hypotheses=cons,
        conclusion=_load(E, d) <= V,
        variables=variables,
        statement=f"[{variant}] B = (0, 0, omega_r) strictly inside => E of (15) in the closed octahedron",
        timeout_ms=timeout_ms,
    )
    return _to_witness("E-chain", variant, eta, res)


def _to_witness(name: str, variant: str, eta: str, res: ProofResult) -> Witness:
    if res.status != "counterexample":
        return Witness(name, variant, eta, res, None, None)
    vals = res.values
    fr = {"eta_1": vals["eta_x"], "eta_2": vals["eta_y"], "eta_3": vals["eta_theta"]}
    inputs = {}
    for key, fkey in (("x_e", "eta_x"), ("y_e", "eta_y"), ("theta_e", "eta_theta")):
        fv = vals[fkey]
        mag = math.atanh(fv) if eta == "tanh" else fv
        inputs[key] = math.copysign(mag, vals[key]) if vals[key] != 0 else 0.0
    inputs |= {
        "v_xr": 0.0,
        "v_yr": 0.0,
        "omega_r": vals["omega_r"],
        "V": float(_WITNESS_V),
        "d": float(_WITNESS_D),
        "k_t": REPLAY_KT,
    }
    return Witness(name, variant, eta, res, inputs, fr)


@dataclass(frozen=True)
class Replay:
    """A witness run through :func:`omniproof.control`.

    ``measured`` holds the loads of B, C, D, E (``(|.| + |.| + d|.|)/V``) and the gains;
    ``violated`` says whether the numbers break the lemma's conclusion (beyond 1e-9).
    """

    lemma: str
    variant: str
    inputs: dict[str, float]
    measured: dict[str, float]
    violated: bool


def replay_witness(w: Witness) -> Replay:
    """Run a witness through the numpy law and test the lemma's conclusion on the numbers."""
    from ..model.constraints import octahedron_load
    from ..model.controller import control

    if w.inputs is None:
        raise ValueError(f"witness {w.lemma}[{w.variant}] has no counterexample to replay (status {w.result.status})")
    i = w.inputs
    r = control(
        i["x_e"],
        i["y_e"],
        i["theta_e"],
        i["v_xr"],
        i["v_yr"],
        i["omega_r"],
        V=i["V"],
        d=i["d"],
        kt=i["k_t"],
        eta=w.eta,
        variant=w.variant,
    )
    V, d = i["V"], i["d"]
    c = math.cos(i["theta_e"])
    ax, ay, wb = i["v_xr"] * c, i["v_yr"] * c, float(r.omega_B)
    vx, vy, om = float(r.vx), float(r.vy), float(r.omega)
    pts = {"B": (ax, ay, wb), "C": (vx, ay, wb), "D": (vx, vy, wb), "E": (vx, vy, om)}
    m = {f"load_{k}": float(octahedron_load(p[0], p[1], p[2], V=V, d=d)) for k, p in pts.items()}
    m |= {"v_x": vx, "v_y": vy, "omega": om, "k_x": float(r.kx), "k_y": float(r.ky), "k_theta": float(r.k_theta)}
    if w.lemma == "E-chain":
        return Replay(w.lemma, w.variant, dict(i), m, bool(m["load_E"] > 1 + 1e-9 and m["load_B"] < 1))
    step, kind = _split(w.lemma)
    prev = {"C": "B", "D": "C", "E": "D"}[step]
    gain = m[STEPS[step][3]]
    tol = 1e-9
    if kind == "closed":
        violated = m[f"load_{step}"] > 1 + tol and m[f"load_{prev}"] <= 1
    elif kind == "strict":
        violated = m[f"load_{step}"] >= 1 - tol and m[f"load_{prev}"] < 1
    elif kind == "nonneg":
        violated = gain < -tol and m[f"load_{prev}"] <= 1
    else:
        violated = gain <= tol and m[f"load_{prev}"] <= 1 + (0 if kind == "pos-closed" else -tol)
    return Replay(w.lemma, w.variant, dict(i), m, bool(violated))


def as_numbers(model: dict[str, str] | None) -> dict[str, float] | None:
    """Exact model strings (``"3/2"``) as floats."""
    if model is None:
        return None
    return {k: float(Fraction(v)) for k, v in model.items()}
