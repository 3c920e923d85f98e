"""The chain of inequalities of Sec. 3.2 (the display after eq. 13): B = OA + AB lies strictly inside the
octahedron of eq. (3).

With ``c = cos(theta_e)``, ``sigma = sin(theta_e)/theta_e``, ``W = v_xr y_e - v_yr x_e`` and V the wheel-speed
limit (the paper also writes V for the Lyapunov function of eq. 10: here ``V(t)``, ``V(0)``)::

    T0 = |v_xr c / V| + |v_yr c / V| + |(omega_r + k_t W sigma) / (V/d)|                (load of B)
    T1 = |v_xr c / V| + |v_yr c / V| + |omega_r / (V/d)| + k_t |W sigma / (V/d)|          step 1 (<=)
    T2 = 1 - eps + d k_t (|x_e| + |y_e|)                                                   step 2 (<=)
    T3 = 1 - eps + d k_t sqrt(4 V(t))                                                      step 3 (<=)
    T4 = 1 - eps + 2 d k_t sqrt(V(0))                                                      step 4 (<=)
    T5 = 1 - eps + mu eps                                                                  step 5 (<)
    1                                                                                      step 6 (<)

Each step is proved by z3 (:func:`omniproof.proofs.smt.prove`, exact rationals, one fresh solver per lemma).
Square roots are variables: ``r >= 0, r^2 = 4 V(t)``; ``s0 >= 0, s0^2 = V(0)``.  z3 has no sine or
cosine: ``c`` and ``sigma`` are variables with ``|c| <= 1`` and ``|sigma| <= 1``; the bound
``|sin x / x| <= 1`` is an *assumption* of the solver proofs, checked separately by
:func:`sinc_bound_check` (sympy monotonicity argument plus a dense numeric grid).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import z3

from ..util.validate import check_int
from .smt import ProofResult, chain_status, prove, zabs

__all__ = [
    "ASSUMPTIONS",
    "STEP_TEXT",
    "STEP_ASSUMPTIONS",
    "ChainStep",
    "ChainVariables",
    "chain_variables",
    "ChainProof",
    "SincBoundCheck",
    "chain_terms",
    "prove_chain",
    "sinc_bound_check",
    "replay_step2_counterexample",
    "LoadBSample",
    "sample_load_B",
]

#: The assumptions the steps use, by key.
ASSUMPTIONS: dict[str, str] = {
    "pos": "V > 0 (wheel-speed limit), d > 0",
    "kt": "k_t > 0 (Sec. 3.1; k_t by (13) is positive)",
    "eq5": "eq. (5) on the reference inputs: |v_xr|/V + |v_yr|/V + |omega_r|/(V/d) <= 1 - eps",
    "eps": "0 < eps < 1",
    "cos": "|cos(theta_e)| <= 1 (c is a variable in [-1, 1])",
    "sinc": "|sin(theta_e)/theta_e| <= 1 (sigma is a variable in [-1, 1]; checked separately, z3 has no sin)",
    "vbound": "|v_xr| <= V and |v_yr| <= V (implicit in the text; follows from eq. 5)",
    "lyap": "V(t) = (x_e^2 + y_e^2 + theta_e^2/k_t)/2 (eq. 10)",
    "sqrt4V": "r = sqrt(4 V(t)): r >= 0, r^2 = 4 V(t)",
    "sqrtV0": "s0 = sqrt(V(0)): s0 >= 0, s0^2 = V(0)",
    "Vdecr": "V(t) <= V(0) (Vdot <= 0 in Sec. 3.1: needs k_x, k_y, k_theta >= 0 up to time t)",
    "eq13": "eq. (13): k_t (2 d sqrt(V(0)) + alpha) = mu eps with alpha > 0",
    "eq14": "closed form (eq. 14): 2 d k_t sqrt(V(0) + alpha) = mu eps with alpha > 0",
    "mu": "0 < mu < 1",
}

#: The printed relation of each step.
STEP_TEXT: dict[int, str] = {
    1: "|v_xr c/V| + |v_yr c/V| + |(omega_r + k_t W sigma)/(V/d)| <= |v_xr c/V| + |v_yr c/V| + |omega_r/(V/d)| "
    "+ k_t |W sigma/(V/d)|",
    2: "|v_xr c/V| + |v_yr c/V| + |omega_r/(V/d)| + k_t |W sigma/(V/d)| <= 1 - eps + d k_t (|x_e| + |y_e|)",
    3: "1 - eps + d k_t (|x_e| + |y_e|) <= 1 - eps + d k_t sqrt(4 V(t))",
    4: "1 - eps + d k_t sqrt(4 V(t)) <= 1 - eps + 2 d k_t sqrt(V(0))",
    5: "1 - eps + 2 d k_t sqrt(V(0)) < 1 - eps + mu eps",
    6: "1 - eps + mu eps < 1",
}


#: Keys of :data:`ASSUMPTIONS` used by each step's lemmas (step 2: the union over its four lemmas).
STEP_ASSUMPTIONS: dict[int, tuple[str, ...]] = {
    1: ("pos", "kt"),
    2: ("pos", "eq5", "cos", "eps", "kt", "sinc", "vbound"),
    3: ("pos", "kt", "lyap", "sqrt4V"),
    4: ("pos", "kt", "sqrt4V", "sqrtV0", "Vdecr"),
    5: ("pos", "kt", "sqrtV0", "eq13"),
    6: ("eps", "mu"),
}


@dataclass(frozen=True)
class ChainStep:
    """One printed relation of the chain with the lemmas that prove it.

    Attributes
    ----------
    number : int
        1..6 in printed order.
    printed : str
        The printed relation (see :data:`STEP_TEXT`).
    assumptions : tuple of str
        Keys of :data:`ASSUMPTIONS` the lemmas use.
    lemmas : tuple of ProofResult
        The obligations (hypotheses => conclusion; ``proved``: z3 unsat, cvc5 not contradicting, hypotheses sat).
    status : str
        :func:`omniproof.proofs.smt.chain_status` of the lemmas.
    """

    number: int
    printed: str
    assumptions: tuple[str, ...]
    lemmas: tuple[ProofResult, ...]
    status: str

    @property
    def claim_id(self) -> str:
        """Registry id ``eq13-chain-<n>``."""
        return f"eq13-chain-{self.number}"

    @property
    def seconds(self) -> float:
        """Total solver time of the lemmas."""
        return sum(r.seconds for r in self.lemmas)


@dataclass(frozen=True)
class ChainProof:
    """The whole chain: the six steps, the conclusion obtained by chaining them, and side results.

    Attributes
    ----------
    steps : tuple of ChainStep
    conclusion : ProofResult
        ``T0 < 1`` from the six step conclusions (transitivity; the steps' hypotheses are not re-used).
    step5_eq14 : ProofResult
        Step 5 with k_t from the closed form (alpha inside the root) instead of (13).
    step2_without_vbound : ProofResult
        The sinc-term lemma of step 2 with ``|v_xr|, |v_yr| <= V`` dropped (expected: counterexample).
    status : str
        ``proved`` if every step and the conclusion are proved.
    """

    steps: tuple[ChainStep, ...]
    conclusion: ProofResult
    step5_eq14: ProofResult
    step2_without_vbound: ProofResult
    status: str

    def table(self) -> str:
        """Plain text: per step the printed relation, its assumptions and each lemma's z3 status; then the
        conclusion and step 5 with the closed form (no solver seconds)."""
        lines = []
        for st in self.steps:
            lines.append(f"step {st.number} ({st.status}): {st.printed}")
            lines.append("   assumptions: " + ", ".join(st.assumptions))
            lines.append("   z3: " + ", ".join(f"{r.name} {r.status}" for r in st.lemmas))
        lines.append(f"conclusion: {self.conclusion.name} {self.conclusion.status}")
        lines.append(f"step 5 with k_t by the closed form: {self.step5_eq14.name} {self.step5_eq14.status}")
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown: a table of the six printed relations (assumptions, z3 lemmas and status), the chained
        conclusion, step 5 with the closed form, and the assumptions the steps use in words."""
        from ..util.markdown import md_table

        rows = []
        for st in self.steps:
            lemmas = "<br>".join(f"`{r.name}`: {r.status}" for r in st.lemmas)
            rows.append([st.number, st.printed, ", ".join(st.assumptions), lemmas, f"**{st.status}**"])
        for label, r in (("chained", self.conclusion), ("5, eq. 14", self.step5_eq14)):
            rows.append([label, r.statement, "", f"`{r.name}`: {r.status}", f"**{r.status}**"])
        head = ["step", "printed relation (display after eq. 13)", "assumptions", "z3 lemmas", "status"]
        used = dict.fromkeys(k for st in self.steps for k in st.assumptions)
        legend = [f"- `{k}`: {ASSUMPTIONS[k]}" for k in used] + [f"- `eq14`: {ASSUMPTIONS['eq14']}"]
        return md_table(head, rows) + "\n\nAssumptions:\n\n" + "\n".join(legend)

    def _repr_markdown_(self) -> str:
        return self.markdown()

    def __repr__(self) -> str:
        return f"ChainProof(status={self.status!r})\n" + self.table()


@dataclass(frozen=True)
class ChainVariables:
    """The z3 real variables of the chain, named as in the paper (``V`` is the wheel-speed limit, ``V_t`` and
    ``V_0`` the Lyapunov values, ``r = sqrt(4 V(t))``, ``s0 = sqrt(V(0))``, ``w = sqrt(V(0) + alpha)``)."""

    vxr: z3.ArithRef
    vyr: z3.ArithRef
    wr: z3.ArithRef
    c: z3.ArithRef
    sigma: z3.ArithRef
    xe: z3.ArithRef
    ye: z3.ArithRef
    th: z3.ArithRef
    kt: z3.ArithRef
    V: z3.ArithRef
    d: z3.ArithRef
    eps: z3.ArithRef
    alpha: z3.ArithRef
    mu: z3.ArithRef
    Vt: z3.ArithRef
    V0: z3.ArithRef
    r: z3.ArithRef
    s0: z3.ArithRef
    w: z3.ArithRef

    def as_dict(self) -> dict[str, z3.ArithRef]:
        """Variables by their paper names (the keys of a counterexample)."""
        return {str(getattr(self, k)): getattr(self, k) for k in self.__dataclass_fields__}


_NAMES = "v_xr v_yr omega_r c sigma x_e y_e theta_e k_t V d eps alpha mu V_t V_0 r s0 w"


def chain_variables() -> ChainVariables:
    """Fresh :class:`ChainVariables` (z3 reals named v_xr, v_yr, omega_r, c, sigma, x_e, ...)."""
    return ChainVariables(*z3.Reals(_NAMES))


def chain_terms(v: ChainVariables | None = None) -> tuple[z3.ArithRef, ...]:
    """The z3 terms ``T0 .. T5`` of the chain (see the module docstring) over fresh variables."""
    v = v or chain_variables()
    W = v.vxr * v.ye - v.vyr * v.xe
    head = zabs(v.vxr * v.c / v.V) + zabs(v.vyr * v.c / v.V)
    T0 = head + zabs((v.wr + v.kt * W * v.sigma) / (v.V / v.d))
    T1 = head + zabs(v.wr / (v.V / v.d)) + v.kt * zabs(W * v.sigma / (v.V / v.d))
    T2 = 1 - v.eps + v.d * v.kt * (zabs(v.xe) + zabs(v.ye))
    T3 = 1 - v.eps + v.d * v.kt * v.r
    T4 = 1 - v.eps + 2 * v.d * v.kt * v.s0
    T5 = 1 - v.eps + v.mu * v.eps
    return T0, T1, T2, T3, T4, T5


def _assume(v: ChainVariables, key: str) -> list[z3.BoolRef]:
    if key == "pos":
        return [v.V > 0, v.d > 0]
    if key == "kt":
        return [v.kt > 0]
    if key == "eq5":
        return [zabs(v.vxr) / v.V + zabs(v.vyr) / v.V + zabs(v.wr) / (v.V / v.d) <= 1 - v.eps]
    if key == "eps":
        return [v.eps > 0, v.eps < 1]
    if key == "cos":
        return [v.c >= -1, v.c <= 1]
    if key == "sinc":
        return [v.sigma >= -1, v.sigma <= 1]
    if key == "vbound":
        return [zabs(v.vxr) <= v.V, zabs(v.vyr) <= v.V]
    if key == "lyap":
        return [v.Vt == (v.xe * v.xe + v.ye * v.ye + v.th * v.th / v.kt) / 2]
    if key == "sqrt4V":
        return [v.r >= 0, v.r * v.r == 4 * v.Vt]
    if key == "sqrtV0":
        return [v.s0 >= 0, v.s0 * v.s0 == v.V0]
    if key == "Vdecr":
        return [v.Vt <= v.V0]
    if key == "eq13":
        return [v.alpha > 0, v.kt * (2 * v.d * v.s0 + v.alpha) == v.mu * v.eps]
    if key == "eq14":
        return [v.alpha > 0, v.w >= 0, v.w * v.w == v.V0 + v.alpha, 2 * v.d * v.kt * v.w == v.mu * v.eps]
    if key == "mu":
        return [v.mu > 0, v.mu < 1]
    raise KeyError(key)


def _lemma(name: str, keys: tuple[str, ...], conclusion: z3.BoolRef, statement: str, timeout_ms: int) -> ProofResult:
    v = _LEMMA_VARS
    hyps = [h for k in keys for h in _assume(v, k)]
    return prove(
        name, hypotheses=hyps, conclusion=conclusion, variables=v.as_dict(), statement=statement, timeout_ms=timeout_ms
    )


_LEMMA_VARS = chain_variables()


def _step_lemmas(timeout_ms: int) -> dict[int, tuple[tuple[str, ...], tuple[ProofResult, ...]]]:
    v = _LEMMA_VARS
    T0, T1, T2, T3, T4, T5 = chain_terms(v)
    W = v.vxr * v.ye - v.vyr * v.xe
    steps: dict[int, tuple[tuple[str, ...], tuple[ProofResult, ...]]] = {}
    k1 = STEP_ASSUMPTIONS[1]
    steps[1] = (k1, (_lemma("chain-1", k1, T0 <= T1, STEP_TEXT[1], timeout_ms),))
    # Step 2: eq. (12) for the first three terms, |v_xr|, |v_yr| <= V from (5), the sinc term, and the sum.
    eq12 = zabs(v.vxr * v.c / v.V) + zabs(v.vyr * v.c / v.V) + zabs(v.wr / (v.V / v.d)) <= 1 - v.eps
    sinc_term = v.kt * zabs(W * v.sigma / (v.V / v.d)) <= v.d * v.kt * (zabs(v.xe) + zabs(v.ye))
    k2a = ("pos", "eq5", "cos")
    k2b = ("pos", "eps", "eq5")
    k2c = ("pos", "kt", "sinc", "vbound")
    l2 = (
        _lemma("chain-2a-eq12", k2a, eq12, "eq. (5) on reference inputs, |c| <= 1 => eq. (12)", timeout_ms),
        _lemma(
            "chain-2b-vbound", k2b, z3.And(*_assume(v, "vbound")), "eq. (5) => |v_xr| <= V, |v_yr| <= V", timeout_ms
        ),
        _lemma(
            "chain-2c-sinc-term",
            k2c,
            sinc_term,
            "|v_xr|, |v_yr| <= V, |sigma| <= 1, k_t > 0 => k_t |W sigma/(V/d)| <= d k_t (|x_e| + |y_e|)",
            timeout_ms,
        ),
        prove(
            "chain-2d-sum",
            hypotheses=[eq12, sinc_term],
            conclusion=T1 <= T2,
            variables=v.as_dict(),
            statement="(12) and the sinc-term bound => " + STEP_TEXT[2],
            timeout_ms=timeout_ms,
        ),
    )
    steps[2] = (tuple(dict.fromkeys(k2a + k2b + k2c)), l2)
    k3 = STEP_ASSUMPTIONS[3]
    steps[3] = (k3, (_lemma("chain-3", k3, T2 <= T3, STEP_TEXT[3], timeout_ms),))
    k4 = STEP_ASSUMPTIONS[4]
    steps[4] = (k4, (_lemma("chain-4", k4, T3 <= T4, STEP_TEXT[4], timeout_ms),))
    k5 = STEP_ASSUMPTIONS[5]
    steps[5] = (k5, (_lemma("chain-5", k5, T4 < T5, STEP_TEXT[5], timeout_ms),))
    k6 = STEP_ASSUMPTIONS[6]
    steps[6] = (k6, (_lemma("chain-6", k6, T5 < 1, STEP_TEXT[6], timeout_ms),))
    return steps


def prove_chain(timeout_ms: int = 20_000) -> ChainProof:
    """Prove the six steps of the chain, chain them to ``T0 < 1``, and run the two side obligations.

    Returns
    -------
    ChainProof
    """
    v = _LEMMA_VARS
    T0, T1, T2, T3, T4, T5 = chain_terms(v)
    lem = _step_lemmas(timeout_ms)
    steps = tuple(ChainStep(n, STEP_TEXT[n], keys, rs, chain_status(rs)) for n, (keys, rs) in sorted(lem.items()))
    # Chaining: the step lemmas are about the same terms T0..T5, so each t_i stands for T_i; the composition
    # is linear (stated over the nonlinear terms themselves, z3 needs about 15 s for the same fact).
    t = z3.Reals("t0 t1 t2 t3 t4 t5")
    conclusion = prove(
        "chain-conclusion",
        hypotheses=[t[0] <= t[1], t[1] <= t[2], t[2] <= t[3], t[3] <= t[4], t[4] < t[5], t[5] < 1],
        conclusion=t[0] < 1,
        variables={f"T{i}": ti for i, ti in enumerate(t)},
        statement="T0 <= T1 <= T2 <= T3 <= T4 < T5 < 1 (steps 1..6) => T0 < 1: B = OA + AB strictly inside",
        timeout_ms=timeout_ms,
    )
    k5b = ("pos", "kt", "sqrtV0", "eq14")
    step5_eq14 = _lemma("chain-5-eq14", k5b, T4 < T5, STEP_TEXT[5] + " (k_t by the closed form)", timeout_ms)
    # Step 2's sinc-term lemma without |v_xr|, |v_yr| <= V; theta_e = 0 (c = sigma = 1), omega_r = 0 so that a
    # model replays through the controller's omega_B.
    W = v.vxr * v.ye - v.vyr * v.xe
    sinc_term = v.kt * zabs(W * v.sigma / (v.V / v.d)) <= v.d * v.kt * (zabs(v.xe) + zabs(v.ye))
    hyps = _assume(v, "pos") + _assume(v, "kt") + [v.sigma == 1, v.c == 1, v.wr == 0, v.th == 0]
    without = prove(
        "chain-2c-without-vbound",
        hypotheses=hyps,
        conclusion=sinc_term,
        variables=v.as_dict(),
        statement="sinc-term bound of step 2 with |v_xr|, |v_yr| <= V dropped",
        timeout_ms=timeout_ms,
    )
    status = chain_status([*(r for s in steps for r in s.lemmas), conclusion])
    return ChainProof(steps, conclusion, step5_eq14, without, status)


def replay_step2_counterexample(values: dict[str, float]) -> dict[str, float]:
    """Replay a model of ``chain-2c-without-vbound`` through :func:`omniproof.model.controller._control_core`.

    Returns the controller's ``|omega_B - omega_r| d / V`` (the sinc term of step 2), the bound
    ``d k_t (|x_e| + |y_e|)``, and the reference load ``(|v_xr| + |v_yr| + d|omega_r|)/V``.
    """
    from ..model.controller import _control_core
    from ..model.eta import get_eta

    f = {k: np.asarray(values[k], dtype=float) for k in ("x_e", "y_e", "theta_e", "v_xr", "v_yr", "omega_r")}
    Vw, d, kt = float(values["V"]), float(values["d"]), float(values["k_t"])
    e = get_eta("tanh")
    out = _control_core(
        f["x_e"], f["y_e"], f["theta_e"], f["v_xr"], f["v_yr"], f["omega_r"], Vw, d, kt, e, e, e, "derived"
    )
    wB = float(out[6])
    term = abs(wB - float(f["omega_r"])) * d / Vw
    bound = d * kt * (abs(float(f["x_e"])) + abs(float(f["y_e"])))
    ref_load = (abs(float(f["v_xr"])) + abs(float(f["v_yr"])) + d * abs(float(f["omega_r"]))) / Vw
    return {"sinc_term": term, "bound": bound, "reference_load": ref_load}


@dataclass(frozen=True)
class SincBoundCheck:
    """The separate check of ``|sin x / x| <= 1`` (z3 cannot state it: no sine).

    Attributes
    ----------
    even : bool
        sympy: ``sinc(-x) - sinc(x)`` simplifies to 0 (so x >= 0 suffices).
    at_zero : bool
        sympy: ``limit(sin x / x, x, 0) == 1`` (the value the paper assigns at 0).
    upper_monotone, lower_monotone : bool
        sympy: ``x - sin x`` and ``x + sin x`` vanish at 0 and have derivatives ``1 - cos x``,
        ``1 + cos x`` that are never negative (``solveset(... < 0) = EmptySet``), so
        ``-x <= sin x <= x`` for x >= 0, i.e. ``|sin x| <= |x|``.
    numeric_max : float
        Largest ``|sin x / x|`` on the grid (``omniproof.model.controller.sinc``).
    n_points : int
        Grid size (uniform on [-100, 100] plus a log grid toward 0).
    holds : bool
        All of the above, with ``numeric_max <= 1``.
    """

    even: bool
    at_zero: bool
    upper_monotone: bool
    lower_monotone: bool
    numeric_max: float
    n_points: int
    holds: bool


@functools.cache
def sinc_bound_check(n: int = 200_001) -> SincBoundCheck:
    """Check ``|sin x / x| <= 1`` symbolically (monotonicity) and on a dense grid."""
    from ..model.controller import sinc
    from ..symbolic.lyapunov import sinc_bound_certificate

    n = check_int("n", n, 2)
    # the symbolic facts are those of Sec. 3.1 (one certificate, omniproof.symbolic.lyapunov)
    cert = sinc_bound_certificate()
    even, at_zero = cert.even, cert.limit_at_0 == 1
    up, lo = cert.f_derivative_nonnegative, cert.g_derivative_nonnegative
    grid = np.concatenate([np.linspace(-100.0, 100.0, n), np.logspace(-12, 0, 1000), -np.logspace(-12, 0, 1000), [0.0]])
    mx = float(np.max(np.abs(sinc(grid))))
    return SincBoundCheck(
        bool(even),
        bool(at_zero),
        bool(up),
        bool(lo),
        mx,
        int(grid.size),
        bool(even and at_zero and up and lo and mx <= 1.0),
    )


@dataclass(frozen=True)
class LoadBSample:
    """Sampling cross-check of the chain's conclusion through the numpy controller (evidence, not proof).

    Attributes
    ----------
    n : int
        Number of random states.
    seed : int
        Seed of ``numpy.random.default_rng``.
    kt_rule : str
        ``"eq13"`` (:func:`omniproof.model.gains.kt_from_bound`) or ``"eq14"``
        (:func:`omniproof.model.gains.kt_closed_form`).
    max_load_B : float
        Largest octahedron load of B (``ControlResult.load_B``).
    max_excess_over_T5 : float
        Largest ``load_B - (1 - eps + mu eps)`` (<= 0: the chain's bound T5 holds too).
    all_inside : bool
        ``max_load_B < 1`` and ``max_excess_over_T5 <= 0``.
    """

    n: int
    seed: int
    kt_rule: str
    max_load_B: float
    max_excess_over_T5: float
    all_inside: bool


def sample_load_B(n: int, seed: int, kt_rule: str = "eq13") -> LoadBSample:
    """Random states that satisfy the chain's assumptions; load of B by ``_control_core``.

    Parameters drawn per state: ``V in [0.5, 3]``, ``d in [0.2, 1.5]``, ``eps in [0.01, 0.5]``,
    ``mu in [0.1, 0.99]``, ``alpha in [0.1, 3]``; initial errors in ``[-2, 2]^2 x [-pi, pi]``; k_t by
    ``kt_rule``; current errors with ``V(t) = u V(0)``, ``u in (0, 1]``; reference inputs with load
    ``<= 1 - eps`` (eq. 5).
    """
    from ..model import gains
    from ..model.controller import _control_core
    from ..model.eta import get_eta

    if kt_rule not in ("eq13", "eq14"):
        raise ValueError(f"kt_rule must be one of 'eq13', 'eq14'; got {kt_rule!r}")
    n = check_int("n", n, 1)
    rng = np.random.default_rng(seed)
    Vw = rng.uniform(0.5, 3.0, n)
    d = rng.uniform(0.2, 1.5, n)
    eps = rng.uniform(0.01, 0.5, n)
    mu = rng.uniform(0.1, 0.99, n)
    alpha = rng.uniform(0.1, 3.0, n)
    e0 = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-np.pi, np.pi, n)])
    fn = gains.kt_from_bound if kt_rule == "eq13" else gains.kt_closed_form
    kt = np.array([fn(*e0[i], d=d[i], eps=eps[i], alpha=alpha[i], mu=mu[i]) for i in range(n)])
    V0 = 0.5 * (e0[:, 0] ** 2 + e0[:, 1] ** 2 + e0[:, 2] ** 2 / kt)  # eq. (10) at t = 0, per-state k_t
    e = np.column_stack([rng.normal(size=n), rng.normal(size=n), rng.normal(size=n)])
    Ve = 0.5 * (e[:, 0] ** 2 + e[:, 1] ** 2 + e[:, 2] ** 2 / kt)
    e *= np.sqrt(rng.uniform(1e-6, 1.0, n) * V0 / Ve)[:, None]
    split = rng.dirichlet([1.0, 1.0, 1.0], n) * ((1 - eps) * rng.uniform(0.0, 1.0, n) * Vw)[:, None]
    signs = rng.choice([-1.0, 1.0], size=(n, 3))
    vxr, vyr, wr = signs[:, 0] * split[:, 0], signs[:, 1] * split[:, 1], signs[:, 2] * split[:, 2] / d
    et = get_eta("tanh")
    out = _control_core(e[:, 0], e[:, 1], e[:, 2], vxr, vyr, wr, Vw, d, kt, et, et, et, "derived")
    load_B = out[7]
    excess = load_B - (1 - eps + mu * eps)
    mx, ex = float(np.max(load_B)), float(np.max(excess))
    return LoadBSample(n, seed, kt_rule, mx, ex, bool(mx < 1.0 and ex <= 0.0))
