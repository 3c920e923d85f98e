"""One law, several forms: the construction of Sec. 3.2 (eq. 15) as z3 terms (what is proved), as numpy (what
the simulations run) and as sympy (the derivation), checked to agree at every solver witness and at random points.

The three forms are kept apart on purpose and compared, rather than generated from one definition: the numpy
form is the simulators' hot inner loop (hand-vectorised, with 0 for a gain whose error is 0), the z3 form is
a chain of small terms built so that each step lemma quantifies over every point of the octahedron, and the
sympy form is derived geometrically (solving the boundary equations for M, N, P).  A generated form would
only be as right as its generator; three independent forms that agree are evidence that each is the law.
A further form registers with :func:`register_form` (for example the ray casting on a general polytope of the
model layer, or a compiled kernel) and is then compared too: a function of (:class:`LawStates`, variant) that
returns the six outputs; a form built for one robot (one wheel layout, V, d) is compared on the random states of
that robot (``law_agreement(..., robot=(V, d), forms=("numpy", "raycast"))``; the ray casting of the mecanum
base with ``L_x + L_y = d`` is the derived law).

Every form maps a batch of states (:class:`LawStates`: the errors, the reference inputs, V, d, k_t and the
three eta functions) to the inputs and gains ``v_x, v_y, omega, k_x, k_y, k_theta`` of (15) (``variant``
``"derived"`` or ``"printed"``; see :mod:`omniproof.model.controller`).  The z3 terms are evaluated in floating
point by :func:`omniproof.proofs.smtlib.evaluate` (the same terms the solvers get).  Gains are compared only
where their error is nonzero (the numpy form reports 0 there, the quotients are undefined).

Witness points: each construction lemma's counterexample and each proved lemma's hypotheses witness
(:attr:`omniproof.proofs.smt.ProofResult.witness`) is a point Q with an error and an eta value; it becomes a state
whose previous point of the construction is exactly Q (the other errors 0, theta_e = 0 where possible), with
eta functions that are 0 at 0 and the witness value elsewhere.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np
import z3

from ..util.validate import check_choice, check_int
from .smt import ProofResult
from .smtlib import evaluate

__all__ = [
    "OUTPUTS",
    "LawStates",
    "FormAgreement",
    "FORMS",
    "register_form",
    "numpy_form",
    "z3_form",
    "sympy_form",
    "random_states",
    "witness_states",
    "compare_forms",
    "law_agreement",
]

OUTPUTS = ("v_x", "v_y", "omega", "k_x", "k_y", "k_theta")
_GAIN_ERROR = {"k_x": "x_e", "k_y": "y_e", "k_theta": "theta_e"}
EtaFn = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class LawStates:
    """A batch of states of the law (arrays of one length ``n``) and its eta functions.

    ``etas`` are numpy functions of ``|error|`` per slot (eta_1, eta_2, eta_3); ``source`` says where each state
    comes from (``"random"`` or a lemma name).
    """

    x_e: np.ndarray
    y_e: np.ndarray
    theta_e: np.ndarray
    v_xr: np.ndarray
    v_yr: np.ndarray
    omega_r: np.ndarray
    V: np.ndarray
    d: np.ndarray
    k_t: np.ndarray
    etas: tuple[EtaFn, EtaFn, EtaFn]
    source: tuple[str, ...] = field(default=())

    @property
    def n(self) -> int:
        return int(np.size(self.x_e))

    def B(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """B = OA + AB of eq. (11): ``(v_xr cos, v_yr cos, omega_r + k_t (v_xr y_e - v_yr x_e) sinc)``."""
        from ..model.controller import sinc

        c = np.cos(self.theta_e)
        wB = self.omega_r + self.k_t * (self.v_xr * self.y_e - self.v_yr * self.x_e) * sinc(self.theta_e)
        return self.v_xr * c, self.v_yr * c, wB


def numpy_form(st: LawStates, variant: str) -> dict[str, np.ndarray]:
    """The numpy law the simulators run (:func:`omniproof.model.controller._control_core`)."""
    from ..model.controller import _control_core

    out = _control_core(st.x_e, st.y_e, st.theta_e, st.v_xr, st.v_yr, st.omega_r, st.V, st.d, st.k_t, *st.etas, variant)
    return dict(zip(OUTPUTS, (np.asarray(o, dtype=float) for o in out[:6]), strict=True))


@functools.cache
def _z3_terms(variant: str) -> dict[str, z3.ExprRef]:
    """The law as z3 terms over B, the errors, the eta values, V, d (:func:`omniproof.proofs.construction._step`)."""
    from .construction import _step

    V, d, bx, by, bw, xe, ye, te, f1, f2, f3, f2t = z3.Reals("V d B_x B_y B_w x_e y_e theta_e f1 f2 f3 f2t")
    C, kx = _step(variant, "C", (bx, by, bw), xe, f1, f1, V, d)
    D, ky = _step(variant, "D", C, ye, f2, f2, V, d)
    move_w = f3 if variant == "derived" else f2t  # the printed omega moves by eta_2(|theta_e|), its gain by eta_3
    E, kth = _step(variant, "E", D, te, move_w, f3, V, d)
    return {"v_x": E[0], "v_y": E[1], "omega": E[2], "k_x": kx, "k_y": ky, "k_theta": kth}


def z3_form(st: LawStates, variant: str) -> dict[str, np.ndarray]:
    """The z3 terms the construction lemmas are about, evaluated at the states (B computed as in eq. 11)."""
    e1, e2, e3 = st.etas
    bx, by, bw = st.B()
    env = {"V": st.V, "d": st.d, "B_x": bx, "B_y": by, "B_w": bw, "x_e": st.x_e, "y_e": st.y_e}
    env |= {"theta_e": st.theta_e, "f1": e1(np.abs(st.x_e)), "f2": e2(np.abs(st.y_e)), "f3": e3(np.abs(st.theta_e))}
    env["f2t"] = e2(np.abs(st.theta_e))
    return {
        k: np.broadcast_to(np.asarray(evaluate(t, env), dtype=float), (st.n,)) for k, t in _z3_terms(variant).items()
    }


@functools.cache
def _sympy_laws(variant: str) -> dict:
    """The sympy law, each output lambdified once over the compact symbols and the eta *values*
    (``eta_i(|e|)`` replaced by f1, f2, f3, and f2t = eta_2(|theta_e|) of the printed omega)."""
    import sympy as sp

    from ..symbolic.construction import derive_construction, eq15_symbols, printed_eq15

    s = eq15_symbols()
    law = derive_construction(s) if variant == "derived" else printed_eq15(s)
    f1, f2, f3, f2t = sp.symbols("f1 f2 f3 f2t", real=True)
    values = {
        s.eta_1(sp.Abs(s.x_e)): f1,
        s.eta_2(sp.Abs(s.y_e)): f2,
        s.eta_3(sp.Abs(s.theta_e)): f3,
        s.eta_2(sp.Abs(s.theta_e)): f2t,
    }
    args = (s.x_e, s.y_e, s.theta_e, s.A_x, s.A_y, s.omega_B, s.v_x, s.v_y, s.V, s.d, f1, f2, f3, f2t)
    terms = {"v_x": law.vx, "v_y": law.vy, "omega": law.omega, "k_x": law.kx, "k_y": law.ky, "k_theta": law.k_theta}
    out = {}
    for name, expr in terms.items():
        expr = expr.xreplace(values)
        left = sorted(str(f) for f in expr.atoms(sp.core.function.AppliedUndef))
        if left:
            raise RuntimeError(f"eta left in the sympy {name}: {left}")
        out[name] = sp.lambdify(args, expr, modules="numpy")
    return out


def sympy_form(st: LawStates, variant: str) -> dict[str, np.ndarray]:
    """The sympy derivation (:func:`omniproof.symbolic.construction.derive_construction`, or the printed
    transcription), lambdified; ``v_x`` then ``v_y`` are substituted where (15) writes ``|v_x|``, ``|v_y|``."""
    fns = _sympy_laws(variant)
    e1, e2, e3 = st.etas
    bx, by, bw = st.B()
    etas = (e1(np.abs(st.x_e)), e2(np.abs(st.y_e)), e3(np.abs(st.theta_e)), e2(np.abs(st.theta_e)))
    zero = np.zeros(st.n)

    def ev(name: str, vx=zero, vy=zero) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            val = fns[name](st.x_e, st.y_e, st.theta_e, bx, by, bw, vx, vy, st.V, st.d, *etas)
        return np.broadcast_to(np.asarray(val, dtype=float), (st.n,))

    out = {"v_x": ev("v_x")}
    out["v_y"] = ev("v_y", out["v_x"])
    out["omega"] = ev("omega", out["v_x"], out["v_y"])
    out["k_x"] = ev("k_x")
    out["k_y"] = ev("k_y", out["v_x"])
    out["k_theta"] = ev("k_theta", out["v_x"], out["v_y"])
    return out


#: The forms compared: name -> function(LawStates, variant) -> outputs.
FORMS: dict[str, Callable[[LawStates, str], dict[str, np.ndarray]]] = {
    "numpy": numpy_form,
    "z3": z3_form,
    "sympy": sympy_form,
}


def register_form(name: str, fn: Callable[[LawStates, str], dict[str, np.ndarray]]) -> None:
    """Add a form of the law to :data:`FORMS` (it is then compared with the others by :func:`law_agreement`)."""
    if name in FORMS and FORMS[name] is not fn:
        raise ValueError(f"a law form named {name!r} is registered already")
    FORMS[name] = fn


_ETA_RANDOM = (np.tanh, lambda x: x / (1.0 + x), lambda x: -np.expm1(-x))


def random_states(n: int, seed: int, *, V: float | None = None, d: float | None = None) -> LawStates:
    """Random states: B anywhere strictly inside the octahedron (as (13) makes it), errors N(0, 1.5^2),
    V in [0.5, 3], d in [0.2, 1.5] (or the given V, d: one robot, for a form that is built per robot),
    k_t in [1e-4, 0.5]; eta = tanh, x/(1+x), 1 - exp(-x) (distinct slots)."""
    n = check_int("n", n, 1)
    rng = np.random.default_rng(seed)
    Vr, dr = rng.uniform(0.5, 3.0, n), rng.uniform(0.2, 1.5, n)
    V = Vr if V is None else np.full(n, float(V))
    d = dr if d is None else np.full(n, float(d))
    kt = rng.uniform(1e-4, 0.5, n)
    xe, ye, te = (rng.normal(0.0, 1.5, n) for _ in range(3))
    u = rng.dirichlet((1.0, 1.0, 1.0, 1.0), n)[:, :3] * rng.choice([-1.0, 1.0], (n, 3))
    c = np.cos(te)
    c = np.where(np.abs(c) < 0.05, 0.05, c)  # keep v_xr = A_x / cos finite
    te = np.where(np.abs(np.cos(te)) < 0.05, np.arccos(0.05), te)
    vxr, vyr = u[:, 0] * V / c, u[:, 1] * V / c
    from ..model.controller import sinc

    wr = u[:, 2] * V / d - kt * (vxr * ye - vyr * xe) * sinc(te)
    return LawStates(xe, ye, te, vxr, vyr, wr, V, d, kt, _ETA_RANDOM, ("random",) * n)


def _step_eta(value: float) -> EtaFn:
    """An eta that is 0 at 0 and ``value`` elsewhere (eta(0) = 0, as the paper's eta)."""

    def eta(a: np.ndarray) -> np.ndarray:
        return np.where(np.asarray(a) > 0, value, 0.0)

    return eta


def _from_witness(r: ProofResult, kt: float = 0.05) -> LawStates | None:
    """The state whose previous point of the construction is the lemma's Q (None if the lemma has no Q).

    The error is the model's where the lemma has one (a counterexample, or a hypothesis ``e != 0``), else 1.
    """
    from .construction import STEPS, _split

    w = r.witness
    if not w or not {"V", "d", "Q_x", "Q_y", "Q_w", "eta"} <= set(w):
        return None
    try:
        step, _ = _split(r.name.split("[", 1)[0])
    except ValueError:
        return None
    x = {k: _frac(v) for k, v in w.items()}
    axis, _, err_name, _ = STEPS[step]
    e = x.get("e", (r.values or {}).get(err_name, 1.0))
    f, fg = x["eta"], x.get("eta_gain", x["eta"])
    errs = [0.0, 0.0, 0.0]
    errs[axis] = e
    xe, ye, te = errs
    c = float(np.cos(te))
    if abs(c) < 1e-3:
        return None
    # B = Q: the previous point of this step (the earlier steps do not move: their errors and etas are 0)
    vxr, vyr = x["Q_x"] / c, x["Q_y"] / c
    from ..model.controller import sinc

    wr = x["Q_w"] - kt * (vxr * ye - vyr * xe) * float(sinc(np.asarray(te)))
    vals = [0.0, 0.0, 0.0]
    vals[axis] = f
    etas = [_step_eta(v) for v in vals]
    if step == "E" and r.name.endswith("[printed]"):  # printed omega moves by eta_2(|theta_e|), k_theta by eta_3
        etas = [_step_eta(0.0), _step_eta(f), _step_eta(fg)]

    def arr(v: float) -> np.ndarray:
        return np.asarray([v], dtype=float)

    return LawStates(*(arr(v) for v in (xe, ye, te, vxr, vyr, wr, x["V"], x["d"], kt)), tuple(etas), (r.name,))


def _frac(text: str) -> float:
    from fractions import Fraction

    return float(Fraction(text))


def _from_chain_witness(r: ProofResult) -> LawStates | None:
    """A state of a witness on the chain of (15) (:func:`omniproof.proofs.construction.witness`): v_xr = v_yr = 0,
    V = 2, d = 0.7, one eta for every slot (tanh: error = artanh(eta value); clip: error = eta value)."""
    import math

    from ..model.eta import eta_clip, eta_tanh
    from .construction import _WITNESS_D, _WITNESS_V, REPLAY_KT

    w = r.witness
    keys = ("omega_r", "x_e", "y_e", "theta_e", "eta_x", "eta_y", "eta_theta")
    if not r.name.startswith("witness:") or not w or not set(keys) <= set(w):
        return None
    x = {k: _frac(w[k]) for k in keys}
    clip = "[eta=clip]" in r.name
    errs = []
    for key, fkey in (("x_e", "eta_x"), ("y_e", "eta_y"), ("theta_e", "eta_theta")):
        f = x[fkey]
        if not clip and f >= 1.0:
            return None
        mag = f if clip else math.atanh(f)
        errs.append(math.copysign(mag, x[key]) if x[key] != 0 else 0.0)
    eta = eta_clip if clip else eta_tanh

    def arr(v: float) -> np.ndarray:
        return np.asarray([v], dtype=float)

    vals = (*errs, 0.0, 0.0, x["omega_r"], float(_WITNESS_V), float(_WITNESS_D), REPLAY_KT)
    return LawStates(*(arr(v) for v in vals), (eta, eta, eta), (r.name,))


def witness_states(results: Iterable[ProofResult]) -> list[LawStates]:
    """One state per solver witness: each construction lemma (counterexample or hypotheses witness) and each
    witness on the chain of (15)."""
    out = []
    for r in results:
        st = _from_witness(r) if not r.name.startswith("witness:") else _from_chain_witness(r)
        if st is not None:
            out.append(st)
    return out


@dataclass(frozen=True)
class FormAgreement:
    """How far the forms of the law are apart.

    Attributes
    ----------
    variant : str
    forms : tuple of str
        The forms compared (each with the first, ``numpy``).
    n_random, n_witness : int
        Random states (seed ``seed``) and solver-witness states.
    max_diff : dict
        ``form -> output -> max |form - numpy| / (1 + |numpy|)`` over all states.
    worst : dict
        The state (and source) with the largest difference overall.
    agree : bool
        Every difference below ``tol``.
    """

    variant: str
    forms: tuple[str, ...]
    n_random: int
    n_witness: int
    seed: int
    tol: float
    max_diff: dict[str, dict[str, float]]
    worst: dict
    agree: bool

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def compare_forms(states: list[LawStates], variant: str, forms: Iterable[str] | None = None) -> tuple[dict, dict]:
    """``form -> output -> max relative difference`` from the numpy form, and the worst state."""
    names = list(forms or FORMS)
    ref_name = names[0]
    diffs = {f: dict.fromkeys(OUTPUTS, 0.0) for f in names[1:]}
    worst = {"diff": 0.0}
    for st in states:
        ref = FORMS[ref_name](st, variant)
        for f in names[1:]:
            got = FORMS[f](st, variant)
            for k in OUTPUTS:
                mask = np.ones(st.n, dtype=bool)
                if k in _GAIN_ERROR:
                    mask = getattr(st, _GAIN_ERROR[k]) != 0
                if not mask.any():
                    continue
                rel = np.abs(got[k] - ref[k])[mask] / (1.0 + np.abs(ref[k][mask]))
                rel = np.where(np.isnan(rel), np.inf, rel)
                j = int(np.argmax(rel))
                if rel[j] > diffs[f][k]:
                    diffs[f][k] = float(rel[j])
                if rel[j] > worst["diff"]:
                    idx = np.flatnonzero(mask)[j]
                    worst = {
                        "diff": float(rel[j]),
                        "form": f,
                        "output": k,
                        "source": st.source[idx] if st.source else "",
                        "state": {
                            n: float(np.asarray(getattr(st, n)).ravel()[idx])
                            for n in ("x_e", "y_e", "theta_e", "v_xr", "v_yr", "omega_r", "V", "d", "k_t")
                        },
                    }
    return diffs, worst


def law_agreement(
    variant: str = "derived",
    *,
    n_random: int = 2000,
    seed: int = 1515,
    witnesses: Iterable[ProofResult] | None = None,
    tol: float = 1e-9,
    forms: Iterable[str] | None = None,
    robot: tuple[float, float] | None = None,
) -> FormAgreement:
    """Compare every form of :data:`FORMS` with the numpy form at random states and at solver witnesses.

    Parameters
    ----------
    variant : {"derived", "printed"}
    n_random, seed : int
        Random states (:func:`random_states`).
    witnesses : iterable of ProofResult, optional
        Solver results whose witnesses become states (default: every construction lemma of ``variant``,
        :func:`omniproof.proofs.construction.all_lemmas`, and the witness on the whole chain of (15)).
    tol : float
        Largest relative difference counted as agreement.
    forms : iterable of str, optional
        Names in :data:`FORMS` (the first is the reference; default all, numpy first).
    robot : (V, d), optional
        One robot for every random state (for a form built per robot, such as ray casting on one base).
    """
    variant = check_choice("variant", variant, ("derived", "printed"))
    if witnesses is None and robot is not None:
        witnesses = []  # the witnesses have robots of their own
    if witnesses is None:
        from .construction import all_lemmas, witness_chain

        witnesses = [*all_lemmas(variant).values(), witness_chain(variant).result]
    wstates = witness_states(witnesses)
    V, d = robot if robot is not None else (None, None)
    states = [random_states(n_random, seed, V=V, d=d), *wstates]
    names = tuple(forms or FORMS)
    diffs, worst = compare_forms(states, variant, names)
    agree = all(v <= tol for d in diffs.values() for v in d.values())
    return FormAgreement(variant, names, n_random, len(wstates), seed, tol, diffs, worst, bool(agree))
