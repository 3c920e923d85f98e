"""The Lyapunov argument of Sec. 3.1: eq. (10) and its derivative along (7) under the law (9).

Eq. (10)::

    V = (x_e^2 + y_e^2 + theta_e^2 / k_t) / 2

Along the error dynamics (7) with the law (9) and a constant k_t the cross terms cancel::

    Vdot = -k_x x_e^2 - k_y y_e^2 - (k_theta / k_t) theta_e^2                    (as printed)

If k_t varied in time an extra term ``-theta_e^2 kdot_t / (2 k_t^2)`` would appear.  With constant gains
``Vdot <= -2 min(k_x, k_y, k_theta) V``, so ``V(t) <= V(0) exp(-2 min(k) t)``.

:data:`CONDITIONS` lists what the stability argument needs, each marked as stated by the paper
(with the quote) or implicit; :func:`check_conditions` computes which of them the paper's stated
assumptions guarantee, for constant gains and for "positive time-varying" gains.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..model.error_model import ErrorTrajectory, error_symbols, integrate_errors, printed_error_dynamics
from .identity import numeric_zero

__all__ = [
    "GainSymbols",
    "VdotDerivation",
    "DecayBound",
    "VddotDerivation",
    "Condition",
    "ConditionCheck",
    "CONDITIONS",
    "gain_symbols",
    "lyapunov_expr",
    "law_eq9",
    "derive_vdot",
    "derive_vdot_time_varying_kt",
    "decay_bound",
    "decaying_gain",
    "derive_vddot",
    "sinc_bound_certificate",
    "check_conditions",
    "vdot_numeric",
    "simulate_eq9",
]


@dataclass(frozen=True)
class GainSymbols:
    """Gains of eq. (9) as positive sympy symbols."""

    k_x: sp.Symbol
    k_y: sp.Symbol
    k_theta: sp.Symbol
    k_t: sp.Symbol


def gain_symbols() -> GainSymbols:
    """Positive symbols ``k_x, k_y, k_theta, k_t``."""
    return GainSymbols(*sp.symbols("k_x k_y k_theta k_t", positive=True))


def lyapunov_expr(x_e: sp.Expr, y_e: sp.Expr, theta_e: sp.Expr, k_t: sp.Expr) -> sp.Expr:
    """Eq. (10): ``V = (x_e^2 + y_e^2 + theta_e^2 / k_t) / 2``."""
    return sp.Rational(1, 2) * (x_e**2 + y_e**2 + theta_e**2 / k_t)


def law_eq9(s, g: GainSymbols, *, sinc: sp.Expr | None = None) -> sp.Matrix:
    """Eq. (9): ``(v_x, v_y, omega)`` with ``sinc = sin(theta_e)/theta_e`` (or the expression given)."""
    sn = sp.sin(s.theta_e) / s.theta_e if sinc is None else sinc
    return sp.Matrix(
        [
            s.v_xr * sp.cos(s.theta_e) + g.k_x * s.x_e,
            s.v_yr * sp.cos(s.theta_e) + g.k_y * s.y_e,
            s.omega_r + g.k_t * (s.v_xr * s.y_e - s.v_yr * s.x_e) * sn + g.k_theta * s.theta_e,
        ]
    )


@dataclass(frozen=True)
class VdotDerivation:
    """Vdot of eq. (10) along (7) under (9), next to the printed result.

    Attributes
    ----------
    V : sympy.Expr
        Eq. (10).
    closed_loop : sympy.Matrix
        Eq. (7) with (9) substituted.
    vdot : sympy.Expr
        ``grad V . closed_loop``, simplified.
    printed : sympy.Expr
        ``-k_x x_e^2 - k_y y_e^2 - (k_theta/k_t) theta_e^2``.
    difference : sympy.Expr
        ``simplify(vdot - printed)``.
    """

    V: sp.Expr
    closed_loop: sp.Matrix
    vdot: sp.Expr
    printed: sp.Expr
    difference: sp.Expr

    @property
    def holds(self) -> bool:
        """``simplify(vdot - printed) == 0`` and ``vdot - printed`` is 0 at seeded random points."""
        return sp.simplify(self.difference) == 0 and numeric_zero(self.vdot - self.printed, seed=1001)


@functools.cache
def derive_vdot() -> VdotDerivation:
    """Differentiate eq. (10) along eq. (7) closed with eq. (9), k_t constant.

    ``Vdot = x_e xdot_e + y_e ydot_e + theta_e thetadot_e / k_t``; the terms ``omega (x_e y_e - y_e x_e)``
    cancel, and ``k_t (v_xr y_e - v_yr x_e) sin(theta_e)`` cancels ``v_xr y_e sin - v_yr x_e sin``.
    """
    s, g = error_symbols(), gain_symbols()
    u = law_eq9(s, g)
    f = printed_error_dynamics(s).subs({s.v_x: u[0], s.v_y: u[1], s.omega: u[2]})
    V = lyapunov_expr(s.x_e, s.y_e, s.theta_e, g.k_t)
    grad = sp.Matrix([V.diff(v) for v in (s.x_e, s.y_e, s.theta_e)])
    vdot = sp.simplify(sp.expand((grad.T * f)[0]))
    printed = -g.k_x * s.x_e**2 - g.k_y * s.y_e**2 - (g.k_theta / g.k_t) * s.theta_e**2
    return VdotDerivation(V, f, vdot, printed, sp.simplify(vdot - printed))


@dataclass(frozen=True)
class VdotTimeVaryingKt:
    """Vdot when k_t is a function of time: the extra term beyond the printed Vdot."""

    vdot: sp.Expr
    printed: sp.Expr
    extra: sp.Expr
    expected_extra: sp.Expr

    @property
    def extra_matches(self) -> bool:
        """``simplify(extra - expected_extra) == 0`` and the difference is 0 at seeded random points."""
        diff = self.extra - self.expected_extra
        t = sp.Symbol("t", real=True)
        kt_f = sp.Function("k_t", positive=True)(t)
        kt_v, dkt_v = sp.symbols("k_t_value dk_t_value", positive=True)
        plain = diff.subs(kt_f.diff(t), dkt_v).subs(kt_f, kt_v)
        return sp.simplify(diff) == 0 and numeric_zero(plain, seed=1002)


@functools.cache
def derive_vdot_time_varying_kt() -> VdotTimeVaryingKt:
    """Vdot of eq. (10) under (9) with ``k_t = k_t(t)``: extra term ``-theta_e^2 kdot_t / (2 k_t^2)``."""
    s, g = error_symbols(), gain_symbols()
    t = sp.Symbol("t", real=True)
    kt_f = sp.Function("k_t", positive=True)(t)
    xe, ye, te = (sp.Function(n, real=True)(t) for n in ("x_e", "y_e", "theta_e"))
    V = lyapunov_expr(xe, ye, te, kt_f)
    g_t = GainSymbols(g.k_x, g.k_y, g.k_theta, kt_f)
    u = law_eq9(s, g_t)
    f = printed_error_dynamics(s).subs({s.v_x: u[0], s.v_y: u[1], s.omega: u[2]})
    plain = {xe: s.x_e, ye: s.y_e, te: s.theta_e}
    dV = V.diff(t).subs({xe.diff(t): f[0], ye.diff(t): f[1], te.diff(t): f[2]}).subs(plain)
    dV = sp.simplify(sp.expand(dV))
    printed = -g.k_x * s.x_e**2 - g.k_y * s.y_e**2 - (g.k_theta / kt_f) * s.theta_e**2
    extra = sp.simplify(dV - printed)
    expected = -(s.theta_e**2) * kt_f.diff(t) / (2 * kt_f**2)
    return VdotTimeVaryingKt(dV, printed, extra, expected)


@dataclass(frozen=True)
class DecayBound:
    """The bound ``Vdot <= -2 m V`` with ``m = min(k_x, k_y, k_theta)`` (constant gains).

    ``residual = Vdot + 2 m V`` is shown to equal
    ``-[(k_x - m) x_e^2 + (k_y - m) y_e^2 + (k_theta - m) theta_e^2 / k_t]``
    (``identity_difference`` simplifies to 0); with ``m`` the minimum each bracket is ``>= 0``
    (``coefficients_nonnegative``), so ``residual <= 0``.
    """

    m: sp.Expr
    residual: sp.Expr
    sum_of_squares: sp.Expr
    identity_difference: sp.Expr
    coefficients: tuple[sp.Expr, ...]
    coefficients_nonnegative: bool
    grönwall: sp.Expr

    @property
    def holds(self) -> bool:
        """The identity holds (simplification to 0 and at seeded random points) and every coefficient is >= 0."""
        identity = sp.simplify(self.identity_difference) == 0 and numeric_zero(
            self.residual - self.sum_of_squares, seed=1003
        )
        return bool(identity and self.coefficients_nonnegative)


@functools.cache
def decay_bound() -> DecayBound:
    """Prove ``Vdot <= -2 min(k_x, k_y, k_theta) V`` symbolically for constant positive gains (Sec. 3.1).

    The coefficients ``k_i - min(k_x, k_y, k_theta)`` are checked nonnegative by substituting each of the
    three orderings ``m = k_j <= k_i`` (``k_i = k_j + delta_i`` with ``delta_i >= 0``).
    """
    s, g = error_symbols(), gain_symbols()
    m = sp.Symbol("m", positive=True)
    der = derive_vdot()
    V = der.V
    residual = sp.expand(der.vdot + 2 * m * V)
    coeffs = (g.k_x - m, g.k_y - m, (g.k_theta - m) / g.k_t)
    sos = -(coeffs[0] * s.x_e**2 + coeffs[1] * s.y_e**2 + coeffs[2] * s.theta_e**2)
    diff = sp.simplify(residual - sos)
    # nonnegativity of k_i - min(k): case split on which gain is the minimum
    ks = (g.k_x, g.k_y, g.k_theta)
    deltas = sp.symbols("delta_1 delta_2", nonnegative=True)
    ok = True
    for j in range(3):
        others = [i for i in range(3) if i != j]
        sub = {ks[j]: m}
        for i, dl in zip(others, deltas, strict=True):
            sub[ks[i]] = m + dl
        for c in coeffs:
            ok = ok and bool(sp.simplify(c.subs(sub)).is_nonnegative)
    t, V0 = sp.symbols("t V_0", nonnegative=True)
    return DecayBound(m, residual, sos, diff, coeffs, ok, V0 * sp.exp(-2 * m * t))


@dataclass(frozen=True)
class VddotDerivation:
    """d/dt Vdot along the closed loop with time-varying gains k_x(t), k_y(t), k_theta(t) (k_t constant).

    Barbalat's lemma needs Vdot uniformly continuous; a bounded Vddot suffices.  ``depends_on`` lists the
    signals Vddot contains: they must be bounded (errors are, since V(t) <= V(0)).  ``vddot`` is expanded.
    """

    vddot: sp.Expr
    depends_on: tuple[str, ...]


@functools.cache
def derive_vddot() -> VddotDerivation:
    """Vddot along (7)+(9) with gains as functions of time; the signals it depends on (sorted names)."""
    t = sp.Symbol("t", real=True)
    kt = sp.Symbol("k_t", positive=True)
    kx, ky, kth = (sp.Function(n, positive=True)(t) for n in ("k_x", "k_y", "k_theta"))
    vxr, vyr, wr = (sp.Function(n, real=True)(t) for n in ("v_xr", "v_yr", "omega_r"))
    xe, ye, te = (sp.Function(n, real=True)(t) for n in ("x_e", "y_e", "theta_e"))
    vdot = -kx * xe**2 - ky * ye**2 - kth / kt * te**2
    sn = sp.sin(te) / te
    u = (
        vxr * sp.cos(te) + kx * xe,
        vyr * sp.cos(te) + ky * ye,
        wr + kt * (vxr * ye - vyr * xe) * sn + kth * te,
    )
    f = (
        vxr * sp.cos(te) - vyr * sp.sin(te) + u[2] * ye - u[0],
        vxr * sp.sin(te) + vyr * sp.cos(te) - u[2] * xe - u[1],
        wr - u[2],
    )
    vdd = vdot.diff(t).subs({xe.diff(t): f[0], ye.diff(t): f[1], te.diff(t): f[2]})
    atoms = set()
    for a in vdd.atoms(sp.Function, sp.Derivative):
        if isinstance(a, sp.Derivative):
            atoms.add(f"d{a.expr.func.__name__}/dt")
        elif isinstance(a, sp.core.function.AppliedUndef):
            atoms.add(a.func.__name__)
    atoms |= {str(x) for x in vdd.free_symbols if x != t}
    # expanded, not simplified: nothing reads a simplified form, and simplify took seconds (trigsimp)
    return VddotDerivation(sp.expand(vdd), tuple(sorted(atoms)))


@dataclass(frozen=True)
class SincCertificate:
    """Symbolic facts about ``sinc(x) = sin(x)/x`` used by (9): limit 1 at 0 and ``|sinc| <= 1``.

    ``|sin x| <= x`` for ``x >= 0`` follows from ``f(x) = x - sin x`` and ``g(x) = x + sin x`` having
    ``f(0) = g(0) = 0`` and derivatives ``2 sin(x/2)^2 >= 0`` and ``2 cos(x/2)^2 >= 0``; sinc is even.
    """

    limit_at_0: sp.Expr
    f_derivative_nonnegative: bool
    g_derivative_nonnegative: bool
    even: bool

    @property
    def holds(self) -> bool:
        return self.limit_at_0 == 1 and self.f_derivative_nonnegative and self.g_derivative_nonnegative and self.even


@functools.cache
def sinc_bound_certificate() -> SincCertificate:
    """Compute the facts behind "sin(theta_e)/theta_e = 1 at 0 ... is bounded" (Sec. 3.1)."""
    x = sp.Symbol("x", real=True)
    lim = sp.limit(sp.sin(x) / x, x, 0)
    fp = (x - sp.sin(x)).diff(x)
    gp = (x + sp.sin(x)).diff(x)
    f_ok = sp.simplify(fp - 2 * sp.sin(x / 2) ** 2) == 0 and bool((2 * sp.sin(x / 2) ** 2).is_nonnegative)
    f_ok = f_ok and numeric_zero(fp - 2 * sp.sin(x / 2) ** 2, seed=1004)
    g_ok = sp.simplify(gp - 2 * sp.cos(x / 2) ** 2) == 0 and bool((2 * sp.cos(x / 2) ** 2).is_nonnegative)
    g_ok = g_ok and numeric_zero(gp - 2 * sp.cos(x / 2) ** 2, seed=1005)
    f0 = (x - sp.sin(x)).subs(x, 0) == 0 and (x + sp.sin(x)).subs(x, 0) == 0
    even_diff = (sp.sin(-x) / (-x)) - sp.sin(x) / x
    even = sp.simplify(even_diff) == 0 and numeric_zero(even_diff, seed=1006)
    return SincCertificate(lim, bool(f_ok and f0), bool(g_ok and f0), bool(even))


# --------------------------------------------------------------------------------------------------
# conditions of the stability argument
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Condition:
    """A condition the Sec. 3.1 stability argument needs.

    Attributes
    ----------
    id : str
        Short name.
    text : str
        The condition.
    needed_for : str
        The step of the argument that uses it.
    stated : bool
        True when the paper states it; ``quote`` then holds the words.
    quote : str
        The paper's words ("" for implicit conditions).
    """

    id: str
    text: str
    needed_for: str
    stated: bool
    quote: str = ""


CONDITIONS: tuple[Condition, ...] = (
    Condition(
        "V-positive-definite",
        "V of eq. (10) is positive definite and radially unbounded (needs k_t > 0)",
        "V is a Lyapunov function; V(t) <= V(0) bounds the errors",
        False,
    ),
    Condition(
        "kt-constant-positive",
        "k_t is a positive constant",
        "the printed Vdot (no -theta_e^2 kdot_t / (2 k_t^2) term) and V > 0",
        True,
        "k_t is positive constants",
    ),
    Condition(
        "gains-positive",
        "k_x, k_y, k_theta > 0",
        "Vdot <= 0, hence V(t) <= V(0)",
        True,
        "When the conditions k_x, k_y, k_theta, k_t > 0 are satisfied, we can infer Vdot <= 0 and V(t) <= V(0)",
    ),
    Condition(
        "sinc-continuous-bounded",
        "sin(theta_e)/theta_e is defined as 1 at 0 (continuous) and bounded",
        "the inputs of (9) are continuous and the closed loop is well posed",
        True,
        "we define sin theta_e / theta_e = 1 when theta_e = 0. And it's noticeable that sin theta_e / theta_e "
        "is bounded",
    ),
    Condition(
        "V-lower-bounded",
        "V is bounded below (V >= 0)",
        "Barbalat's lemma: V(t) has a finite limit",
        False,
    ),
    Condition(
        "reference-bounded",
        "the reference inputs v_xr, v_yr, omega_r are bounded",
        "Barbalat's lemma: Vddot bounded, so Vdot is uniformly continuous",
        False,
    ),
    Condition(
        "reference-derivatives-bounded",
        "the derivatives of v_xr, v_yr, omega_r are bounded (when the gains depend on the reference, as in (15))",
        "Barbalat's lemma: bounded gain derivatives for gains built from the reference",
        False,
    ),
    Condition(
        "gains-bounded-with-derivatives",
        "k_x, k_y, k_theta are bounded and have bounded derivatives",
        "Barbalat's lemma: Vddot bounded, so Vdot is uniformly continuous",
        False,
    ),
    Condition(
        "gains-bounded-below",
        "k_x, k_y, k_theta >= k_min > 0 for all t",
        "Vdot -> 0 implies x_e, y_e, theta_e -> 0",
        False,
    ),
)


@dataclass(frozen=True)
class ConditionCheck:
    """Whether a condition is guaranteed by the paper's stated assumptions.

    Attributes
    ----------
    id : str
        Condition id (see :data:`CONDITIONS`).
    stated : bool
        The paper states it.
    constant_gains : bool
        Guaranteed when k_x, k_y, k_theta, k_t are positive constants (or not needed on the
        exponential route that constant gains allow).
    time_varying_gains : bool
        Guaranteed when k_x, k_y, k_theta are only "positive time-varying parameters".
    how : str
        What was computed.
    """

    id: str
    stated: bool
    constant_gains: bool
    time_varying_gains: bool
    how: str


@functools.cache
def check_conditions() -> tuple[ConditionCheck, ...]:
    """For every condition of :data:`CONDITIONS`, compute whether the stated assumptions guarantee it.

    Computed facts: the Hessian of V (eigenvalues 1, 1, 1/k_t) for positive k_t; the extra term of
    Vdot when k_t varies; the sinc certificate; the symbols Vddot depends on (gains, gain derivatives,
    reference inputs); the decay bound ``Vdot <= -2 min(k) V`` (constant gains make the Barbalat route
    unnecessary: V(t) <= V(0) exp(-2 min(k) t)).  A positive time-varying gain has no positive lower
    bound in general (``k_x = exp(-t)``), so the last condition fails there.
    """
    s, g = error_symbols(), gain_symbols()
    V = lyapunov_expr(s.x_e, s.y_e, s.theta_e, g.k_t)
    H = sp.hessian(V, (s.x_e, s.y_e, s.theta_e))
    pd = all(bool(ev.is_positive) for ev in H.eigenvals())
    tv = derive_vdot_time_varying_kt()
    extra_nonzero = tv.extra_matches and sp.simplify(tv.extra) != 0
    sinc = sinc_bound_certificate()
    vdd = derive_vddot()
    decay = decay_bound()
    ref_in = {"v_xr", "v_yr", "omega_r"} <= set(vdd.depends_on)
    gain_der = {"dk_x/dt", "dk_y/dt", "dk_theta/dt"} <= set(vdd.depends_on)
    ref_der = any(n in vdd.depends_on for n in ("dv_xr/dt", "dv_yr/dt", "domega_r/dt"))
    t = sp.Symbol("t", positive=True)
    kx_cex = sp.exp(-t)
    no_lower_bound = sp.limit(kx_cex, t, sp.oo) == 0 and bool(kx_cex.is_positive)
    # a positive time-varying gain need not be bounded: k_x = exp(t) > 0 grows without bound
    kx_growing = sp.exp(t)
    no_upper_bound = sp.limit(kx_growing, t, sp.oo) == sp.oo and bool(kx_growing.is_positive)
    # eq. (5) on the reference inputs bounds them: |v_xr| <= |v_xr| + |v_yr| + d |omega_r| <= (1 - eps) V
    a, b, c = sp.symbols("a b c", nonnegative=True)
    dd = sp.Symbol("d", positive=True)
    ref_bounded_by_eq5 = bool((a + b + dd * c - a).is_nonnegative and (a + b + dd * c - dd * c).is_nonnegative)
    const_rates_zero = all(sp.diff(k, t) == 0 for k in (g.k_x, g.k_y, g.k_theta, g.k_t))
    min_positive = bool(decay.m.is_positive) and decay.holds
    stated = {c.id: c.stated for c in CONDITIONS}
    out = [
        ConditionCheck(
            "V-positive-definite", stated["V-positive-definite"], pd, pd, f"Hessian eigenvalues positive: {pd}"
        ),
        ConditionCheck(
            "kt-constant-positive",
            stated["kt-constant-positive"],
            stated["kt-constant-positive"],
            stated["kt-constant-positive"],
            f"stated; a varying k_t would add {sp.sstr(tv.extra)} to Vdot (nonzero: {extra_nonzero})",
        ),
        ConditionCheck(
            "gains-positive", stated["gains-positive"], stated["gains-positive"], stated["gains-positive"], "stated"
        ),
        ConditionCheck(
            "sinc-continuous-bounded",
            stated["sinc-continuous-bounded"],
            sinc.holds,
            sinc.holds,
            f"limit at 0 = {sinc.limit_at_0}; |sin x| <= |x| certificate: {sinc.holds}",
        ),
        ConditionCheck("V-lower-bounded", False, pd, pd, "V >= 0 follows from positive definiteness"),
        ConditionCheck(
            "reference-bounded",
            False,
            ref_bounded_by_eq5,
            ref_bounded_by_eq5,
            f"Vddot contains v_xr, v_yr, omega_r: {ref_in}; bounded by eq. (5) read on the reference: "
            f"{ref_bounded_by_eq5}",
        ),
        ConditionCheck(
            "reference-derivatives-bounded",
            False,
            not ref_der,
            not ref_der,
            f"Vddot of (9) with gains k(t) contains reference derivatives: {ref_der} (needed only for gains "
            "built from the reference, as in (15))",
        ),
        ConditionCheck(
            "gains-bounded-with-derivatives",
            False,
            const_rates_zero,
            not no_upper_bound,
            f"Vddot contains dk/dt: {gain_der}; constant gains have dk/dt = 0: {const_rates_zero}; "
            "'positive time-varying' bounds neither k nor dk/dt",
        ),
        ConditionCheck(
            "gains-bounded-below",
            False,
            min_positive,
            not no_lower_bound,
            f"constant: min(k) > 0 gives Vdot <= -2 min(k) V ({decay.holds}); k_x = exp(-t) > 0 has infimum 0",
        ),
    ]
    return tuple(out)


def vdot_numeric(
    xe: np.ndarray,
    ye: np.ndarray,
    theta_e: np.ndarray,
    vxr: np.ndarray,
    vyr: np.ndarray,
    wr: np.ndarray,
    *,
    kx: float,
    ky: float,
    k_theta: float,
    kt: float,
) -> np.ndarray:
    """``grad V . f`` of eq. (10) along eq. (7) with the numeric law (9) (``control_eq9``)."""
    from ..model.controller import control_eq9
    from ..model.error_model import error_dynamics
    from ..util.validate import check_finite_array, check_positive

    kt = check_positive("kt", kt)
    for name, k in (("kx", kx), ("ky", ky), ("k_theta", k_theta)):
        check_finite_array(name, k)
    for name, v in (("xe", xe), ("ye", ye), ("theta_e", theta_e), ("vxr", vxr), ("vyr", vyr), ("wr", wr)):
        check_finite_array(name, v)
    u = control_eq9(xe, ye, theta_e, vxr, vyr, wr, kx=kx, ky=ky, k_theta=k_theta, kt=kt)
    r = error_dynamics(xe, ye, theta_e, vxr, vyr, wr, u.vx, u.vy, u.omega)
    return np.asarray(xe) * r.xe_dot + np.asarray(ye) * r.ye_dot + np.asarray(theta_e) * r.theta_e_dot / kt


Signal = float | Callable[[float], float]


def decaying_gain(t: float) -> float:
    """``k(t) = exp(-t)``: positive for every t, with infimum 0.

    The counterexample gain of claim ``sec3.1-convergence-time-varying``: with ``k_x = decaying_gain``,
    a stationary reference and ``y_e = theta_e = 0``, eq. (7) under (9) gives
    ``x_e(t) = x_e(0) exp(-(1 - e^{-t})) -> x_e(0)/e``, not 0.
    """
    return math.exp(-t)


def _at(sig: Signal, t: float) -> float:
    return float(sig(t)) if callable(sig) else float(sig)


def simulate_eq9(
    xe0: np.ndarray,
    ye0: np.ndarray,
    theta_e0: np.ndarray,
    *,
    kx: Signal,
    ky: Signal,
    k_theta: Signal,
    kt: float,
    vxr: Signal = 0.0,
    vyr: Signal = 0.0,
    wr: Signal = 0.0,
    t_end: float,
    dt: float,
) -> ErrorTrajectory:
    """Integrate the error dynamics (7) closed with the law (9) by RK4 (``integrate_errors``).

    Parameters
    ----------
    xe0, ye0, theta_e0 : array_like
        Initial errors (a batch is integrated at once).
    kx, ky, k_theta : float or callable
        Gains of (9): constants or functions of time ``k(t)`` (for example ``lambda t: exp(-t)``).
    kt : float
        The constant gain k_t > 0.
    vxr, vyr, wr : float or callable
        Reference inputs of (4), constants or functions of time.
    t_end, dt : float
        Horizon and RK4 step (> 0).
    """
    from ..model.controller import control_eq9
    from ..util.validate import check_positive

    kt = check_positive("kt", kt)

    def law(t, xe, ye, te):
        r = [np.full_like(xe, _at(sig, t)) for sig in (vxr, vyr, wr)]
        u = control_eq9(xe, ye, te, *r, kx=_at(kx, t), ky=_at(ky, t), k_theta=_at(k_theta, t), kt=kt)
        return r[0], r[1], r[2], u.vx, u.vy, u.omega

    return integrate_errors(law, xe0, ye0, theta_e0, t_end=t_end, dt=dt)
