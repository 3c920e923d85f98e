"""The spatial-vector construction of Sec. 3.2, derived in sympy: eq. (11) and eq. (15).

Eq. (11) writes the law (9) as ``OE = OA + AB + BC + CD + DE`` with B = OA + AB =
``(A_x, A_y, omega_B)``, ``A_x = v_xr cos(theta_e)``, ``A_y = v_yr cos(theta_e)``,
``omega_B = omega_r + k_t (v_xr y_e - v_yr x_e) sin(theta_e)/theta_e``.  On the octahedron
``|v_x| + |v_y| + d|omega| = V`` (eq. 3) the text takes

* M on the line through B parallel to v_x, on the side ``sign(x_e)``; ``BC = eta_1(|x_e|) BM``;
* N on the line through C parallel to v_y, on the side ``sign(y_e)``; ``CD = eta_2(|y_e|) CN``;
* P on the line through D parallel to omega, on the side ``sign(theta_e)``; ``DE = eta_3(|theta_e|) DP``.

Solving the boundary equation for the free coordinate gives::

    M = (sign(x_e) (V - |A_y| - d|omega_B|), A_y, omega_B)
    N = (v_x, sign(y_e) (V - |v_x| - d|omega_B|), omega_B)
    P = (v_x, v_y, sign(theta_e) (V - |v_x| - |v_y|) / d)

hence (15) as derived and the gains ``k_x = BC/x_e``, ``k_y = CD/y_e``, ``k_theta = DE/theta_e``.
:func:`compare_eq15` sets every term next to eq. (15) and the printed gains.

Reading of the printed parentheses.  (15) prints v_x as
``v_xr cos + eta_1(|x_e|)[sign(x_e)(V - |v_yr cos| - d[omega_B] - v_xr cos]``: one "(" is never
closed.  Reading (a) closes it before ``- v_xr cos``: ``[sign(x_e)(V - |A_y| - d[omega_B]) - A_x]``,
which is ``M_x - B_x``, as ``BC = eta_1 BM`` requires.  Reading (b) closes it at the end:
``sign(x_e)(V - |A_y| - d[omega_B] - A_x)``; its end point is not on the boundary when ``x_e < 0``
and ``A_x != 0`` (:func:`reading_b_endpoint_load`).  omniproof reads (a); k_x is printed the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..util.markdown import Tabular, md_table
from ..util.validate import check_int

__all__ = [
    "Eq15Symbols",
    "Construction",
    "PrintedEq15",
    "TermComparison",
    "Eq15Comparison",
    "eq15_comparison",
    "Eq11Check",
    "eq15_symbols",
    "derive_construction",
    "printed_eq15",
    "compare_eq15",
    "full_expressions",
    "boundary_residuals",
    "reading_b_endpoint_load",
    "eq11_check",
    "numeric_law",
    "numpy_agreement",
    "ConstructionPoints",
    "construction_points",
]


@dataclass(frozen=True)
class Eq15Symbols:
    """Symbols of Sec. 3.2 (real; V, d, k_t positive) and the undefined functions eta_1, eta_2, eta_3.

    ``A_x, A_y, omega_B`` are the coordinates of B, ``v_x, v_y`` stand for the constructed inputs
    where (15) writes ``|v_x|``, ``|v_y|``.
    """

    x_e: sp.Symbol
    y_e: sp.Symbol
    theta_e: sp.Symbol
    v_xr: sp.Symbol
    v_yr: sp.Symbol
    omega_r: sp.Symbol
    V: sp.Symbol
    d: sp.Symbol
    k_t: sp.Symbol
    A_x: sp.Symbol
    A_y: sp.Symbol
    omega_B: sp.Symbol
    v_x: sp.Symbol
    v_y: sp.Symbol
    eta_1: sp.FunctionClass
    eta_2: sp.FunctionClass
    eta_3: sp.FunctionClass


def eq15_symbols() -> Eq15Symbols:
    """The symbols of Sec. 3.2 named as in the paper."""
    real = sp.symbols("x_e y_e theta_e v_xr v_yr omega_r", real=True)
    pos = sp.symbols("V d k_t", positive=True)
    comp = sp.symbols("A_x A_y omega_B v_x v_y", real=True)
    etas = tuple(sp.Function(f"eta_{i}") for i in (1, 2, 3))
    return Eq15Symbols(*real, *pos, *comp, *etas)


def _abs_load(p: sp.Matrix, d: sp.Symbol) -> sp.Expr:
    return sp.Abs(p[0]) + sp.Abs(p[1]) + d * sp.Abs(p[2])


@dataclass(frozen=True)
class Construction:
    """The points of the construction and the law (15) they give, in the compact symbols.

    Attributes
    ----------
    symbols : Eq15Symbols
    B, M, C, N, D, P, E : sympy.Matrix
        Points in (v_x, v_y, omega) space.  C, D, E use the symbols ``v_x``, ``v_y`` for their
        first coordinates once those are constructed (as (15) writes ``|v_x|``).
    radius_M, radius_N, radius_P : sympy.Expr
        The solved free coordinate ``r >= 0`` of each boundary equation (before the sign).
    vx, vy, omega : sympy.Expr
        (15) as derived: ``C_x``, ``D_y``, ``E_omega``.
    kx, ky, k_theta : sympy.Expr
        ``(v_x - A_x)/x_e``, ``(v_y - A_y)/y_e``, ``(omega - omega_B)/theta_e``.
    """

    symbols: Eq15Symbols
    B: sp.Matrix
    M: sp.Matrix
    C: sp.Matrix
    N: sp.Matrix
    D: sp.Matrix
    P: sp.Matrix
    E: sp.Matrix
    radius_M: sp.Expr
    radius_N: sp.Expr
    radius_P: sp.Expr
    vx: sp.Expr
    vy: sp.Expr
    omega: sp.Expr
    kx: sp.Expr
    ky: sp.Expr
    k_theta: sp.Expr

    def latex(self) -> str:
        """(15) and the gains as derived: one LaTeX ``aligned`` block of v_x, v_y, omega, k_x, k_y, k_theta."""
        names = ("v_x", "v_y", r"\omega", "k_x", "k_y", r"k_\theta")
        exprs = (self.vx, self.vy, self.omega, self.kx, self.ky, self.k_theta)
        body = r" \\ ".join(f"{n} &= {sp.latex(e)}" for n, e in zip(names, exprs, strict=True))
        return r"\begin{aligned} " + body + r" \end{aligned}"


def _solve_radius(equation_lhs: sp.Expr, r: sp.Symbol, V: sp.Symbol) -> sp.Expr:
    sols = sp.solve(sp.Eq(equation_lhs, V), r)
    if len(sols) != 1:
        raise RuntimeError(f"expected one root of {equation_lhs} = V in r; sympy gave {sols}")
    return sols[0]


def derive_construction(s: Eq15Symbols | None = None) -> Construction:
    """Derive M, N, P (boundary points of eq. 3 on the lines of Sec. 3.2) and the law (15).

    Each boundary point solves ``|p_x| + |p_y| + d|p_omega| = V`` for the free coordinate written
    as ``sign(error) r`` with ``r >= 0`` (``|sign(e) r| = r`` for ``e != 0``).
    """
    s = s or eq15_symbols()
    r = sp.Symbol("r", nonnegative=True)
    B = sp.Matrix([s.A_x, s.A_y, s.omega_B])
    # M: free coordinate v_x; |sign(x_e) r| = r.
    rM = _solve_radius(r + sp.Abs(B[1]) + s.d * sp.Abs(B[2]), r, s.V)
    M = sp.Matrix([sp.sign(s.x_e) * rM, B[1], B[2]])
    BC = s.eta_1(sp.Abs(s.x_e)) * (M - B)
    vx = (B + BC)[0]
    C = sp.Matrix([s.v_x, B[1], B[2]])
    rN = _solve_radius(sp.Abs(C[0]) + r + s.d * sp.Abs(C[2]), r, s.V)
    N = sp.Matrix([C[0], sp.sign(s.y_e) * rN, C[2]])
    CD = s.eta_2(sp.Abs(s.y_e)) * (N - C)
    vy = (C + CD)[1]
    D = sp.Matrix([s.v_x, s.v_y, B[2]])
    rP = _solve_radius(sp.Abs(D[0]) + sp.Abs(D[1]) + s.d * r, r, s.V)
    P = sp.Matrix([D[0], D[1], sp.sign(s.theta_e) * rP])
    DE = s.eta_3(sp.Abs(s.theta_e)) * (P - D)
    omega = (D + DE)[2]
    E = sp.Matrix([s.v_x, s.v_y, omega])
    # BC = k_x x_e (1, 0, 0), CD = k_y y_e (0, 1, 0), DE = k_theta theta_e (0, 0, 1): eq. (11).
    kx = BC[0] / s.x_e
    ky = CD[1] / s.y_e
    kth = DE[2] / s.theta_e
    return Construction(s, B, M, C, N, D, P, E, rM, rN, rP, vx, vy, omega, kx, ky, kth)


@dataclass(frozen=True)
class PrintedEq15:
    """Eq. (15) and the gains after it, transcribed as printed (compact symbols, reading (a)).

    ``d[omega_B]`` is a bracket (no absolute value), omega uses ``eta_2(|theta_e|)``, the printed
    ``k_theta`` has no division by ``theta_e``.  ``vx_reading_b`` is the other parenthesisation.
    """

    vx: sp.Expr
    vy: sp.Expr
    omega: sp.Expr
    kx: sp.Expr
    ky: sp.Expr
    k_theta: sp.Expr
    vx_reading_b: sp.Expr


def printed_eq15(s: Eq15Symbols | None = None) -> PrintedEq15:
    """Eq. (15) and the printed k_x, k_y, k_theta, term for term as in the text."""
    s = s or eq15_symbols()
    e1, e2, e3 = s.eta_1(sp.Abs(s.x_e)), s.eta_2(sp.Abs(s.y_e)), s.eta_3(sp.Abs(s.theta_e))
    e2_theta = s.eta_2(sp.Abs(s.theta_e))
    bx = sp.sign(s.x_e) * (s.V - sp.Abs(s.A_y) - s.d * s.omega_B) - s.A_x
    by = sp.sign(s.y_e) * (s.V - sp.Abs(s.v_x) - s.d * s.omega_B) - s.A_y
    bw = sp.sign(s.theta_e) * (s.V - sp.Abs(s.v_x) - sp.Abs(s.v_y)) / s.d - s.omega_B
    vx_b = s.A_x + e1 * sp.sign(s.x_e) * (s.V - sp.Abs(s.A_y) - s.d * s.omega_B - s.A_x)
    return PrintedEq15(
        vx=s.A_x + e1 * bx,
        vy=s.A_y + e2 * by,
        omega=s.omega_B + e2_theta * bw,
        kx=e1 * bx / s.x_e,
        ky=e2 * by / s.y_e,
        k_theta=e3 * bw,
        vx_reading_b=vx_b,
    )


def full_expressions(
    expr: sp.Expr, *, vx: sp.Expr | None = None, vy: sp.Expr | None = None, s: Eq15Symbols | None = None
) -> sp.Expr:
    """Replace the compact symbols by the reference quantities: ``A_x = v_xr cos(theta_e)``, ...

    ``vx``/``vy`` (compact expressions) replace the symbols ``v_x``/``v_y`` first.
    """
    s = s or eq15_symbols()
    if vy is not None:
        expr = expr.subs(s.v_y, vy)
    if vx is not None:
        expr = expr.subs(s.v_x, vx)
    c = sp.cos(s.theta_e)
    wB = s.omega_r + s.k_t * (s.v_xr * s.y_e - s.v_yr * s.x_e) * sp.sinc(s.theta_e)
    return expr.subs({s.A_x: s.v_xr * c, s.A_y: s.v_yr * c, s.omega_B: wB})


def _eta_modules(etas: tuple) -> list:
    # sympy's numpy printer writes sympy.sinc(x) as numpy.sinc(x/pi) (numpy's sinc is normalised).
    return [{"eta_1": etas[0], "eta_2": etas[1], "eta_3": etas[2]}, "numpy"]


def numeric_law(expr: sp.Expr, s: Eq15Symbols, etas: tuple) -> callable:
    """Lambdify a compact expression of (15) over (x_e, y_e, theta_e, A_x, A_y, omega_B, v_x, v_y, V, d).

    ``etas`` are the numpy functions for eta_1, eta_2, eta_3.
    """
    args = (s.x_e, s.y_e, s.theta_e, s.A_x, s.A_y, s.omega_B, s.v_x, s.v_y, s.V, s.d)
    return sp.lambdify(args, expr, modules=_eta_modules(etas))


@dataclass(frozen=True)
class TermComparison:
    """One term of (15) (or a gain) as derived next to the printed one.

    Attributes
    ----------
    term : str
        ``"v_x"``, ``"v_y"``, ``"omega"``, ``"k_x"``, ``"k_y"``, ``"k_theta"``.
    derived, printed, difference : sympy.Expr
        ``difference = factor(expand(derived - printed))`` (a readable form).
    identical : bool
        ``simplify(derived - printed) == 0``.
    max_abs_difference : float
        Largest ``|derived - printed|`` over the random points (eta_1, eta_2, eta_3 =
        tanh, x/(1+x), 1 - exp(-x), so that different eta slots are told apart).
    witness : dict
        The random point with the largest difference (floats), and both values there.
    n_points : int
        Number of random points (seed ``seed``).
    """

    term: str
    derived: sp.Expr
    printed: sp.Expr
    difference: sp.Expr
    identical: bool
    max_abs_difference: float
    witness: dict
    n_points: int
    seed: int

    @property
    def agrees(self) -> bool:
        """Both checks say the printed term is the derived one."""
        return self.identical and self.max_abs_difference < 1e-9


def _latex_in_table(expr: sp.Expr) -> str:
    """``$latex$`` for a Markdown table cell: ``|`` (absolute values) as ``\\vert`` so the cell is not split."""
    return "$" + sp.latex(expr).replace("|", r"\vert ") + "$"


@dataclass(frozen=True, repr=False)
class Eq15Comparison(Tabular):
    """The terms of (15) and the gains, derived against printed (:func:`compare_eq15`), as one table."""

    terms: tuple[TermComparison, ...]

    @property
    def any_identical(self) -> bool:
        """Some printed term simplifies to the derived one."""
        return any(c.identical for c in self.terms)

    def table(self) -> str:
        """Plain text: term, identical, max |derived - printed| at the random points."""
        lines = [f"{'term':<8} {'identical':<9}  max |derived - printed| at {self.terms[0].n_points} points"]
        lines += [f"{c.term:<8} {c.identical!s:<9}  {c.max_abs_difference:.3f}" for c in self.terms]
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown: term, derived - printed (sympy, factored), identical, max difference at the random points."""
        n, seed = self.terms[0].n_points, self.terms[0].seed
        head = ["term", "derived - printed", "simplifies to 0", f"max abs. difference ({n} random points, seed {seed})"]
        rows = [
            [
                f"${sp.latex(sp.Symbol(c.term))}$",
                _latex_in_table(c.difference),
                c.identical,
                f"{c.max_abs_difference:.3f}",
            ]
            for c in self.terms
        ]
        return md_table(head, rows)


_ETAS_NUMERIC = (np.tanh, lambda x: x / (1.0 + x), lambda x: -np.expm1(-x))


def _random_compact_points(rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    """Random states with B, C, D inside the octahedron (as the construction has them)."""
    V = rng.uniform(0.5, 3.0, n)
    d = rng.uniform(0.2, 1.5, n)
    # B = (A_x, A_y, omega_B) uniformly in direction, load in (0, 1).
    u = rng.dirichlet((1.0, 1.0, 1.0, 1.0), n)[:, :3] * rng.choice([-1.0, 1.0], (n, 3))
    A_x, A_y, wB = u[:, 0] * V, u[:, 1] * V, u[:, 2] * V / d
    pts = {"x_e": rng.normal(0, 1.5, n), "y_e": rng.normal(0, 1.5, n), "theta_e": rng.normal(0, 1.5, n)}
    pts |= {"A_x": A_x, "A_y": A_y, "omega_B": wB, "V": V, "d": d}
    # v_x, v_y: the constructed values (so |v_x|, |v_y| are those of the law), computed from the derived law.
    e1, e2 = _ETAS_NUMERIC[0], _ETAS_NUMERIC[1]
    vx = A_x + e1(np.abs(pts["x_e"])) * (np.sign(pts["x_e"]) * (V - np.abs(A_y) - d * np.abs(wB)) - A_x)
    vy = A_y + e2(np.abs(pts["y_e"])) * (np.sign(pts["y_e"]) * (V - np.abs(vx) - d * np.abs(wB)) - A_y)
    pts |= {"v_x": vx, "v_y": vy}
    return pts


_ARG_ORDER = ("x_e", "y_e", "theta_e", "A_x", "A_y", "omega_B", "v_x", "v_y", "V", "d")


def compare_eq15(seed: int = 20261214, n_points: int = 2000) -> tuple[TermComparison, ...]:
    """Compare the derived (15) and gains with the printed ones, term by term.

    Each comparison is a sympy simplification of the difference and a numeric evaluation at
    ``n_points`` random states (``numpy.random.default_rng(seed)``).
    """
    n_points = check_int("n_points", n_points, 1)
    s = eq15_symbols()
    con = derive_construction(s)
    pr = printed_eq15(s)
    rng = np.random.default_rng(seed)
    pts = _random_compact_points(rng, n_points)
    args = [pts[k] for k in _ARG_ORDER]
    out = []
    for term, a, b in (
        ("v_x", con.vx, pr.vx),
        ("v_y", con.vy, pr.vy),
        ("omega", con.omega, pr.omega),
        ("k_x", con.kx, pr.kx),
        ("k_y", con.ky, pr.ky),
        ("k_theta", con.k_theta, pr.k_theta),
    ):
        diff = sp.factor(sp.expand(a - b))
        identical = sp.simplify(a - b) == 0
        fa = np.broadcast_to(numeric_law(a, s, _ETAS_NUMERIC)(*args), (n_points,))
        fb = np.broadcast_to(numeric_law(b, s, _ETAS_NUMERIC)(*args), (n_points,))
        err = np.abs(fa - fb)
        j = int(np.argmax(err))
        witness = {k: float(pts[k][j]) for k in _ARG_ORDER}
        witness |= {"derived": float(fa[j]), "printed": float(fb[j])}
        out.append(TermComparison(term, a, b, diff, bool(identical), float(err[j]), witness, n_points, seed))
    return tuple(out)


def eq15_comparison(seed: int = 20261214, n_points: int = 2000) -> Eq15Comparison:
    """:func:`compare_eq15` as an :class:`Eq15Comparison` (a table of the six terms)."""
    return Eq15Comparison(compare_eq15(seed=seed, n_points=n_points))


def boundary_residuals(seed: int = 7, n_points: int = 2000) -> dict[str, object]:
    """M, N, P lie on the boundary ``|.| + |.| + d|.| = V`` when the previous point is in the octahedron.

    Symbolic: with the free coordinate ``sign(e) r`` and ``r >= 0`` the load is
    ``r + (rest)``; substituting the solved r gives V (difference simplified to 0).  Numeric:
    the largest ``|load - V|`` of M, N, P at random states (previous point inside, errors nonzero).

    Returns
    -------
    dict
        ``symbolic`` (name -> simplified residual), ``numeric`` (name -> max residual).
    """
    n_points = check_int("n_points", n_points, 1)
    s = eq15_symbols()
    con = derive_construction(s)
    rho = sp.Symbol("rho", nonnegative=True)
    symbolic = {}
    for name, prev, axis, radius in (
        ("M", con.B, 0, con.radius_M),
        ("N", con.C, 1, con.radius_N),
        ("P", con.D, 2, con.radius_P),
    ):
        for side in (1, -1):
            pt = sp.Matrix(prev)
            pt[axis] = side * rho
            res = (_abs_load(pt, s.d) - s.V).subs(rho, radius)
            symbolic[f"{name}{'+' if side > 0 else '-'}"] = sp.simplify(res)
    rng = np.random.default_rng(seed)
    pts = _random_compact_points(rng, n_points)
    V, d = pts["V"], pts["d"]
    numeric = {}
    for name, expr in (("M", con.M), ("N", con.N), ("P", con.P)):
        coords = [
            np.broadcast_to(numeric_law(expr[i], s, _ETAS_NUMERIC)(*[pts[k] for k in _ARG_ORDER]), V.shape)
            for i in range(3)
        ]
        load = np.abs(coords[0]) + np.abs(coords[1]) + d * np.abs(coords[2])
        numeric[name] = float(np.max(np.abs(load - V)))
    return {"symbolic": symbolic, "numeric": numeric, "n_points": n_points, "seed": seed}


def reading_b_endpoint_load(
    *, V: float = 2.0, d: float = 0.7, A_x: float = 0.5, A_y: float = 0.3, omega_B: float = 0.4
) -> dict[str, float]:
    """Load ``(|M_x| + |A_y| + d|omega_B|)/V`` of the end point M under reading (a) and reading (b).

    For ``x_e < 0`` and ``eta_1 = 1``, reading (b) gives ``M_x = 2 A_x - (V - |A_y| - d omega_B)``,
    which is off the boundary (load != 1) unless ``A_x = 0``; reading (a) gives load 1 for
    ``omega_B >= 0`` (where ``d[omega_B] = d|omega_B|``).
    """
    from ..util.validate import check_finite_array, check_positive

    V, d = check_positive("V", V), check_positive("d", d)
    A_x, A_y, omega_B = (float(check_finite_array(k, v)) for k, v in (("A_x", A_x), ("A_y", A_y), ("omega_B", omega_B)))
    R = V - abs(A_y) - d * omega_B
    mx_a = -R
    mx_b = A_x - (R - A_x)
    rest = abs(A_y) + d * abs(omega_B)
    return {
        "reading_a": (abs(mx_a) + rest) / V,
        "reading_b": (abs(mx_b) + rest) / V,
        "V": V,
        "d": d,
        "A_x": A_x,
        "A_y": A_y,
        "omega_B": omega_B,
        "x_e_sign": -1.0,
    }


@dataclass(frozen=True)
class Eq11Check:
    """Eq. (11): the vector sum against the printed OE, against (9) and against (7).

    Attributes
    ----------
    vectors : dict
        OA, AB, BC, CD, DE (sympy matrices, gains as symbols k_x, k_y, k_theta).
    total : sympy.Matrix
        ``OA + AB + BC + CD + DE``.
    printed_OE, eq9 : sympy.Matrix
        ``(v_x, v_y, omega_r)^T`` with v_x, v_y of (9); the right-hand side of (9).
    diff_printed, diff_eq9 : sympy.Matrix
        Simplified differences of the total from them.
    eq7_rhs : sympy.Matrix
        The right-hand side of (7) with the inputs of (9) substituted.
    gains_in_eq7 : tuple
        Which of ``k_x, k_y, k_theta, k_t`` occur in (7) as printed (none: (7) is not a controller).
    numeric : dict
        Max absolute differences at random points (seed), for printed OE, (9) and (7).
    """

    vectors: dict
    total: sp.Matrix
    printed_OE: sp.Matrix
    eq9: sp.Matrix
    diff_printed: sp.Matrix
    diff_eq9: sp.Matrix
    eq7_rhs: sp.Matrix
    gains_in_eq7: tuple
    numeric: dict


def _printed_oe(s: Eq15Symbols, eq9: sp.Matrix) -> sp.Matrix:
    """OE of eq. (11) as printed, ``(v_x, v_y, omega_r)^T`` with v_x, v_y of (9)."""
    return sp.Matrix([eq9[0], eq9[1], s.omega_r])


def eq11_check(seed: int = 11, n_points: int = 500) -> Eq11Check:
    """Build the vectors of eq. (11), add them, and compare with the printed OE, with (9) and with (7)."""
    from ..model.error_model import error_symbols, printed_error_dynamics

    n_points = check_int("n_points", n_points, 1)
    s = eq15_symbols()
    kx, ky, kth = sp.symbols("k_x k_y k_theta", real=True)
    c = sp.cos(s.theta_e)
    sinc = sp.sinc(s.theta_e)
    fb = s.k_t * (s.v_xr * s.y_e - s.v_yr * s.x_e) * sinc
    vec = {
        "OA": sp.Matrix([s.v_xr * c, s.v_yr * c, s.omega_r]),
        "AB": sp.Matrix([0, 0, fb]),
        "BC": sp.Matrix([kx * s.x_e, 0, 0]),
        "CD": sp.Matrix([0, ky * s.y_e, 0]),
        "DE": sp.Matrix([0, 0, kth * s.theta_e]),
    }
    total = sp.Matrix.zeros(3, 1)
    for v in vec.values():
        total += v
    eq9 = sp.Matrix([s.v_xr * c + kx * s.x_e, s.v_yr * c + ky * s.y_e, s.omega_r + fb + kth * s.theta_e])
    printed = _printed_oe(s, eq9)
    es = error_symbols()
    rename = {
        es.x_e: s.x_e,
        es.y_e: s.y_e,
        es.theta_e: s.theta_e,
        es.v_xr: s.v_xr,
        es.v_yr: s.v_yr,
        es.omega_r: s.omega_r,
    }
    e7 = printed_error_dynamics(es).subs(rename)
    gains_in_7 = tuple(str(g) for g in (kx, ky, kth, s.k_t) if g in e7.free_symbols)
    e7 = e7.subs({es.v_x: eq9[0], es.v_y: eq9[1], es.omega: eq9[2]})
    rng = np.random.default_rng(seed)
    syms = (s.x_e, s.y_e, s.theta_e, s.v_xr, s.v_yr, s.omega_r, s.k_t, kx, ky, kth)
    vals = [rng.normal(0, 1, n_points) for _ in syms]
    vals[6] = np.abs(vals[6]) + 0.01
    numeric = {}
    for name, other in (("printed_OE", printed), ("eq9", eq9), ("eq7", e7)):
        worst = 0.0
        for i in range(3):
            f = sp.lambdify(syms, total[i] - other[i], modules="numpy")
            worst = max(worst, float(np.max(np.abs(np.broadcast_to(f(*vals), (n_points,))))))
        numeric[name] = worst
    return Eq11Check(
        vec, total, printed, eq9, sp.simplify(total - printed), sp.simplify(total - eq9), e7, gains_in_7, numeric
    )


def numpy_agreement(variant: str = "derived", *, seed: int = 5, n_points: int = 400) -> dict[str, float]:
    """Max ``|sympy - numpy|`` of v_x, v_y, omega, k_x, k_y, k_theta between this derivation (or the
    printed transcription) and :func:`omniproof.control` at random admissible states.

    eta_1, eta_2, eta_3 = tanh, x/(1+x), 1 - exp(-x) (distinct, so slot mix-ups show).
    """
    from ..model.controller import control

    n_points = check_int("n_points", n_points, 1)
    s = eq15_symbols()
    if variant == "derived":
        con = derive_construction(s)
        terms = {"v_x": con.vx, "v_y": con.vy, "omega": con.omega, "k_x": con.kx, "k_y": con.ky, "k_theta": con.k_theta}
    elif variant == "printed":
        pr = printed_eq15(s)
        terms = {"v_x": pr.vx, "v_y": pr.vy, "omega": pr.omega, "k_x": pr.kx, "k_y": pr.ky, "k_theta": pr.k_theta}
    else:
        raise ValueError(f"variant must be one of 'derived', 'printed'; got {variant!r}")
    vx_c, vy_c = terms["v_x"], terms["v_y"].subs(s.v_x, terms["v_x"])
    rng = np.random.default_rng(seed)
    V, d, kt = 2.0, 0.7, 0.05
    w = rng.dirichlet((1.0, 1.0, 1.0), n_points) * rng.choice([-1.0, 1.0], (n_points, 3)) * 0.8
    vals = {"v_xr": w[:, 0] * V, "v_yr": w[:, 1] * V, "omega_r": w[:, 2] * V / d}
    vals |= {k: rng.normal(0, 1.0, n_points) for k in ("x_e", "y_e", "theta_e")}
    order = ("x_e", "y_e", "theta_e", "v_xr", "v_yr", "omega_r")
    syms = tuple(getattr(s, k) for k in order) + (s.V, s.d, s.k_t)
    r = control(*(vals[k] for k in order), V=V, d=d, kt=kt, eta1="tanh", eta2="rational", eta3="exp", variant=variant)
    got = {"v_x": r.vx, "v_y": r.vy, "omega": r.omega, "k_x": r.kx, "k_y": r.ky, "k_theta": r.k_theta}
    out = {}
    for name, expr in terms.items():
        full = full_expressions(expr, vx=vx_c, vy=vy_c, s=s)
        f = sp.lambdify(syms, full, modules=_eta_modules(_ETAS_NUMERIC))
        val = np.broadcast_to(f(*(vals[k] for k in order), V, d, kt), (n_points,))
        out[name] = float(np.max(np.abs(val - got[name])))
    return out


@dataclass(frozen=True, repr=False)
class ConstructionPoints(Tabular):
    """The points O, A, B, M, C, N, D, P, E of Sec. 3.2 for one state (numpy arrays of shape (3,)).

    ``E = (v_x, v_y, omega)`` is the input of (15) as derived; ``loads`` maps each point to
    ``(|.| + |.| + d|.|)/V``.
    """

    O: np.ndarray
    A: np.ndarray
    B: np.ndarray
    M: np.ndarray
    C: np.ndarray
    N: np.ndarray
    D: np.ndarray
    P: np.ndarray
    E: np.ndarray
    loads: dict

    def as_dict(self) -> dict[str, np.ndarray]:
        """Points by name, in the order of the construction."""
        return {k: getattr(self, k) for k in ("O", "A", "B", "M", "C", "N", "D", "P", "E")}

    def table(self) -> str:
        """Plain text: each point's coordinates (v_x, v_y, omega) and its load, rounded to 4 decimals."""
        lines = ["point      v_x      v_y    omega    load"]
        for name, p in self.as_dict().items():
            lines.append(f"{name:<5} {p[0]:>8.4f} {p[1]:>8.4f} {p[2]:>8.4f} {self.loads[name]:>7.4f}")
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown table of the points, their coordinates and loads ``(|v_x| + |v_y| + d|omega|)/V``."""
        rows = [
            [name, f"{p[0]:.4f}", f"{p[1]:.4f}", f"{p[2]:.4f}", f"{self.loads[name]:.4f}"]
            for name, p in self.as_dict().items()
        ]
        return md_table(["point", "$v_x$", "$v_y$", "$\\omega$", "load"], rows)


def construction_points(
    xe: float,
    ye: float,
    theta_e: float,
    vxr: float,
    vyr: float,
    wr: float,
    *,
    V: float | None = None,
    d: float | None = None,
    kt: float,
    eta: str = "tanh",
    base=None,
) -> ConstructionPoints:
    """Numeric points of the construction (eq. 11 and 15, derived) for one state.

    ``A = OA``, ``B = A + AB``, ``M, N, P`` the boundary points, ``C = B + eta_1 BM``, ``D = C + eta_2 CN``,
    ``E = D + eta_3 DP``; inputs validated as in :func:`omniproof.control`.  With ``base`` (an
    :class:`~omniproof.model.base.OmniBase`, instead of V and d) the points are those of the construction on its
    polytope P: M, N, P by ray casting (:meth:`OmniBase.ray_length`), loads by :meth:`OmniBase.load`.
    """
    from ..model.constraints import octahedron_load
    from ..model.controller import control

    if base is not None:
        return _base_points(xe, ye, theta_e, vxr, vyr, wr, base=base, kt=kt, eta=eta, V=V, d=d)
    r = control(xe, ye, theta_e, vxr, vyr, wr, V=V, d=d, kt=kt, eta=eta)
    c = np.cos(float(theta_e))
    ax, ay, wB = vxr * c, vyr * c, float(r.omega_B)
    vx, vy, om = float(r.vx), float(r.vy), float(r.omega)
    pts = {
        "O": (0.0, 0.0, 0.0),
        "A": (ax, ay, wr),
        "B": (ax, ay, wB),
        "M": (np.sign(xe) * (V - abs(ay) - d * abs(wB)), ay, wB),
        "C": (vx, ay, wB),
        "N": (vx, np.sign(ye) * (V - abs(vx) - d * abs(wB)), wB),
        "D": (vx, vy, wB),
        "P": (vx, vy, np.sign(theta_e) * (V - abs(vx) - abs(vy)) / d),
        "E": (vx, vy, om),
    }
    arr = {k: np.array(v, dtype=float) for k, v in pts.items()}
    loads = {k: float(octahedron_load(p[0], p[1], p[2], V=V, d=d)) for k, p in arr.items()}
    return ConstructionPoints(**arr, loads=loads)


def _base_points(xe, ye, theta_e, vxr, vyr, wr, *, base, kt, eta, V, d) -> ConstructionPoints:
    from ..model.controller import control

    r = control(xe, ye, theta_e, vxr, vyr, wr, base=base, kt=kt, eta=eta, V=V, d=d)
    c = np.cos(float(theta_e))
    ax, ay, wB = vxr * c, vyr * c, float(r.omega_B)
    vx, vy, om = float(r.vx), float(r.vy), float(r.omega)
    sx, sy, sw = float(np.sign(xe)), float(np.sign(ye)), float(np.sign(theta_e))
    tx = float(base.ray_length(ax, ay, wB, 0, sx))
    ty = float(base.ray_length(vx, ay, wB, 1, sy))
    tw = float(base.ray_length(vx, vy, wB, 2, sw))
    pts = {
        "O": (0.0, 0.0, 0.0),
        "A": (ax, ay, wr),
        "B": (ax, ay, wB),
        "M": (ax + sx * tx, ay, wB),
        "C": (vx, ay, wB),
        "N": (vx, ay + sy * ty, wB),
        "D": (vx, vy, wB),
        "P": (vx, vy, wB + sw * tw),
        "E": (vx, vy, om),
    }
    arr = {k: np.array(v, dtype=float) for k, v in pts.items()}
    loads = {k: float(base.load(*p)) for k, p in arr.items()}
    return ConstructionPoints(**arr, loads=loads)
