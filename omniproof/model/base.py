"""Any omnidirectional base whose wheel speeds are linear in the body velocity: the generalisation of
eq. (2) and (3) to every wheel layout.

Wheel ``i`` has the row ``a_i`` and the limit ``V_i > 0``: its rim speed is ``v_iw = a_i . u`` with
``u = (v_x, v_y, omega)`` (eq. 2 for the paper's four mecanum wheels), and the admissible inputs are the
centrally symmetric polytope (eq. 3 for the paper's robot, an octahedron)::

    P = {u : |a_i . u| <= V_i for every wheel i},     load(u) = max_i |a_i . u| / V_i   (u in P <=> load <= 1)

P is bounded exactly when the rows have rank 3; ``load`` is then a norm whose unit ball is P.

Constructors (exact entries, sympy, where the arguments allow; the float matrix is built from them):

* :meth:`OmniBase.mecanum` ``(lx, ly, V)``: the rows of eq. (2), ``(1, -1, -d), (1, 1, d), (1, 1, -d), (1, -1, d)``
  with ``d = lx + ly``; P is the octahedron (3).
* :meth:`OmniBase.omni` ``(positions, directions, V)``: omni wheel ``i`` at ``(x_i, y_i)`` driving along the angle
  ``phi_i`` has rim speed ``(v_x - omega y_i) cos phi_i + (v_y + omega x_i) sin phi_i``, i.e.
  ``a_i = (cos phi_i, sin phi_i, x_i sin phi_i - y_i cos phi_i)``.
* :meth:`OmniBase.kiwi` ``(R, V)``: three wheels at 90, 210, 330 degrees on radius R, driving tangentially
  (``phi_i`` = angle + 90 degrees): ``a_i = (-sin t_i, cos t_i, R)``; P is a parallelepiped.
* :meth:`OmniBase.x_drive` ``(R, V)``: four wheels at 45, 135, 225, 315 degrees, tangential; P is an octahedron.

Exactness: a sympy number (``sympy.sqrt(3)/2``, ``sympy.Rational(7, 10)``), an int or a Fraction is kept
exact; a Python float is taken at its shortest decimal representation (``0.7`` -> 7/10), whose float is the
float given.  :meth:`OmniBase.vertices` and :meth:`OmniBase.facets` are exact over these numbers (sympy;
entries in Q or Q(sqrt(k)) stay exact), with float companions for plots.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
import sympy as sp

from ..util.validate import check_arrays

__all__ = ["OmniBase", "Facet", "to_exact", "exact_sign", "PRESETS"]


def to_exact(value: Any, name: str = "value") -> sp.Expr:
    """An exact sympy number for ``value``: sympy numbers, ints and Fractions as they are; a float at its
    shortest decimal representation (``0.7`` -> ``7/10``), so that ``float(to_exact(x)) == x``.

    Raises
    ------
    ValueError
        For a non-finite or non-real value, naming ``name``.
    """
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a real number; got {value!r}")
    if isinstance(value, sp.Basic):
        expr = sp.nsimplify(value) if isinstance(value, sp.Float) else sp.sympify(value)
        if not expr.is_number or not expr.is_real or not expr.is_finite:
            raise ValueError(f"{name} must be a finite real number; got {value!r}")
        return expr
    if isinstance(value, (int, np.integer)):
        return sp.Integer(int(value))
    if isinstance(value, Fraction):
        return sp.Rational(value.numerator, value.denominator)
    try:
        f = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number; got {value!r}") from None
    if not math.isfinite(f):
        raise ValueError(f"{name} must be finite (allowed range: -inf < {name} < inf); got {value!r}")
    return sp.Rational(repr(f))


def _canon(x: sp.Expr) -> sp.Expr:
    """Canonical form of an exact number in Q or Q(sqrt(k)) (structural equality then decides ==)."""
    return sp.expand(sp.radsimp(sp.expand(x)))


def exact_sign(x: sp.Expr) -> int:
    """Sign of an exact real number: 0 when its canonical form is 0, else the sign of a 50-digit evaluation."""
    x = _canon(x)
    if x == 0:
        return 0
    v = sp.N(x, 50)
    if v == 0:  # pragma: no cover - a nonzero algebraic number of modulus < 1e-50 does not occur here
        raise ArithmeticError(f"cannot decide the sign of {x}")
    return 1 if v > 0 else -1


def _float(x: sp.Expr) -> float:
    return float(sp.N(x, 30))


@dataclass(frozen=True)
class Facet:
    """A facet of P: ``normal . u <= 1`` (``normal = sign a_i / V_i`` of the wheel(s) that define it).

    Attributes
    ----------
    normal : tuple of sympy numbers
        Exact normal; the facet's plane is ``normal . u = 1``.
    wheels : tuple of (int, int)
        ``(i, sign)`` pairs: the half-spaces ``sign a_i . u <= V_i`` (0-based wheel ``i``) with this plane.
    vertices : tuple of int
        Indices (into :meth:`OmniBase.vertices`) of the vertices on the facet, in cyclic order.
    """

    normal: tuple[sp.Expr, sp.Expr, sp.Expr]
    wheels: tuple[tuple[int, int], ...]
    vertices: tuple[int, ...]

    @property
    def normal_numeric(self) -> np.ndarray:
        """``normal`` as floats, shape ``(3,)``."""
        return np.array([_float(c) for c in self.normal])


class OmniBase:
    """An omnidirectional base: wheel rows ``a_i`` (rim speed ``a_i . (v_x, v_y, omega)``) and limits ``V_i``.

    Parameters
    ----------
    matrix : array_like or sympy.Matrix, shape (n, 3)
        One row per wheel, ``n >= 3``; every entry finite; rank 3 (else P is unbounded: ValueError naming
        the rank); no zero row.
    limits : float or sequence of n floats
        The wheel-speed limit ``V`` (one for all wheels) or ``V_i > 0`` per wheel.
    name : str
        A label (used in claim ids and plots).

    Attributes
    ----------
    matrix : numpy.ndarray
        Float rows, shape ``(n, 3)``, read-only (the floats of :attr:`exact_matrix`).
    limits : numpy.ndarray
        Float limits, shape ``(n,)``, read-only.
    exact_matrix : sympy.ImmutableMatrix
        The exact rows.
    exact_limits : tuple of sympy numbers
        The exact limits.

    The object is immutable; two bases with the same exact rows and limits are equal.
    """

    __slots__ = (
        "matrix", "limits", "exact_matrix", "exact_limits", "name", "_axis", "_rays", "__weakref__"
    )  # fmt: skip

    def __init__(self, matrix: Any, limits: Any, *, name: str = "custom") -> None:
        rows = _exact_rows(matrix)
        n = len(rows)
        lim = _exact_limits(limits, n)
        M = sp.ImmutableMatrix(rows)
        for i, r in enumerate(rows):
            if all(_canon(c) == 0 for c in r):
                raise ValueError(f"matrix row {i} is zero: wheel {i} does not depend on (v_x, v_y, omega)")
        rank = M.rank(simplify=True)
        fm = np.array([[_float(c) for c in r] for r in rows], dtype=float)
        frank = int(np.linalg.matrix_rank(fm))
        if rank != 3 or frank != 3:
            raise ValueError(
                f"matrix must have rank 3 (else P = {{u : |a_i . u| <= V_i}} is unbounded); got rank "
                f"{min(rank, frank)} (exact {rank}, numeric {frank}) for a {n}x3 matrix"
            )
        fl = np.array([_float(v) for v in lim], dtype=float)
        fm.setflags(write=False)
        fl.setflags(write=False)
        object.__setattr__(self, "matrix", fm)
        object.__setattr__(self, "limits", fl)
        object.__setattr__(self, "exact_matrix", M)
        object.__setattr__(self, "exact_limits", tuple(lim))
        object.__setattr__(self, "name", str(name))
        # Ray casting data per axis (rows with a nonzero entry): |a_ik|, sign(a_ik), and the rows themselves.
        axis = []
        for k in range(3):
            idx = np.flatnonzero(fm[:, k] != 0.0)
            axis.append((idx, np.abs(fm[idx, k]), np.sign(fm[idx, k])))
        object.__setattr__(self, "_axis", tuple(axis))
        # the same as column arrays for the law's kernel: rows, V_i, sign(a_ik), 1/|a_ik| (see raycast._base_core)
        rays = tuple((idx, fl[idx, None], sg[:, None], 1.0 / mg[:, None]) for idx, mg, sg in axis)
        object.__setattr__(self, "_rays", rays)

    def __setattr__(self, key: str, value: Any) -> None:
        raise AttributeError(f"OmniBase is immutable; cannot set {key!r}")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, OmniBase):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def _key(self) -> tuple:
        return (tuple(self.exact_matrix), self.exact_limits)

    def __repr__(self) -> str:
        return f"OmniBase(name={self.name!r}, wheels={self.n_wheels}, limits={self.limits.tolist()})"

    # ------------------------------------------------------------------------------------ constructors

    @classmethod
    def mecanum(cls, lx: Any, ly: Any, V: Any, *, name: str = "mecanum") -> OmniBase:
        """The paper's robot: the rows of eq. (2) with ``d = lx + ly`` and one limit V (eq. 3)."""
        d = to_exact(lx, "lx") + to_exact(ly, "ly")
        if exact_sign(d) <= 0:
            raise ValueError(f"lx + ly must be > 0 (d = L_x + L_y of eq. 2); got lx = {lx!r}, ly = {ly!r}")
        return cls([[1, -1, -d], [1, 1, d], [1, 1, -d], [1, -1, d]], V, name=name)

    @classmethod
    def omni(cls, positions: Any, directions: Any, V: Any, *, name: str = "omni") -> OmniBase:
        """Omni wheels at ``positions`` ``(x_i, y_i)`` driving along the angles ``directions`` ``phi_i`` (radians).

        Row ``a_i = (cos phi_i, sin phi_i, x_i sin phi_i - y_i cos phi_i)``: rim speed
        ``(v_x - omega y_i) cos phi_i + (v_y + omega x_i) sin phi_i``.  sympy angles (``sympy.pi/4``) give exact
        entries; a float angle gives its float cosine and sine (taken exactly as those floats).
        """
        rows = _omni_rows(positions, directions)
        return cls(rows, V, name=name)

    @classmethod
    def kiwi(cls, R: Any, V: Any, *, name: str = "kiwi") -> OmniBase:
        """Three omni wheels at 90, 210, 330 degrees on radius R, driving tangentially (phi_i = angle + 90)."""
        return cls._ring(R, V, (90, 210, 330), name)

    @classmethod
    def x_drive(cls, R: Any, V: Any, *, name: str = "x-drive") -> OmniBase:
        """Four omni wheels at 45, 135, 225, 315 degrees on radius R, driving tangentially."""
        return cls._ring(R, V, (45, 135, 225, 315), name)

    @classmethod
    def _ring(cls, R: Any, V: Any, degrees: Sequence[int], name: str) -> OmniBase:
        Rx = to_exact(R, "R")
        if exact_sign(Rx) <= 0:
            raise ValueError(f"R must be finite and > 0 (allowed range: 0 < R < inf); got {R!r}")
        angles = [sp.pi * deg / 180 for deg in degrees]
        positions = [(Rx * sp.cos(a), Rx * sp.sin(a)) for a in angles]
        return cls.omni(positions, [a + sp.pi / 2 for a in angles], V, name=name)

    # ------------------------------------------------------------------------------------ numeric maps

    @property
    def n_wheels(self) -> int:
        """Number of wheels n."""
        return int(self.matrix.shape[0])

    def wheel_speeds(self, vx: Any, vy: Any, omega: Any) -> np.ndarray:
        """Rim speeds ``a_i . (v_x, v_y, omega)`` (eq. 2 generalised), shape ``(n,) + broadcast shape``."""
        vx, vy, omega = check_arrays(vx=vx, vy=vy, omega=omega)
        return _rows_dot(self.matrix, vx, vy, omega)

    def load(self, vx: Any, vy: Any, omega: Any) -> np.ndarray:
        """``max_i |a_i . u| / V_i`` (eq. 3 generalised; <= 1 means admissible), of the broadcast shape."""
        vx, vy, omega = check_arrays(vx=vx, vy=vy, omega=omega)
        return self._load(vx, vy, omega)

    def _load(self, vx, vy, omega) -> np.ndarray:
        """Unvalidated :meth:`load` (the simulators' inner loop): ``|a_i . u| / V_i``, the same bits as the kernel."""
        w = _rows_dot(self.matrix, vx, vy, omega)
        return (np.abs(w) / self.limits.reshape((-1,) + (1,) * (w.ndim - 1))).max(axis=0)

    def reference_load(self, vxr: Any, vyr: Any, wr: Any) -> np.ndarray:
        """``max(load(v_xr, v_yr, omega_r), load(v_xr, v_yr, -omega_r))``: what the reference condition bounds.

        The point OA = (v_xr cos theta_e, v_yr cos theta_e, omega_r) of eq. (11)-(12) stays in ``(1 - eps) P`` for
        every theta_e exactly when both loads are ``<= 1 - eps`` (load is convex in ``cos theta_e``, so its
        maximum over ``[-1, 1]`` is at ``+-1``, and ``load(-v_xr, -v_yr, omega_r) = load(v_xr, v_yr, -omega_r)``).
        On a base symmetric under ``omega -> -omega`` (:attr:`omega_symmetric`) this is ``load`` itself, eq. (5).
        """
        vxr, vyr, wr = check_arrays(vxr=vxr, vyr=vyr, wr=wr)
        return np.maximum(self._load(vxr, vyr, wr), self._load(vxr, vyr, -wr))

    def ray_length(self, qx: Any, qy: Any, qw: Any, axis: int, direction: Any) -> np.ndarray:
        """Distance from Q along ``direction * e_axis`` to the boundary of P (Sec. 3.2's M, N, P by ray casting).

        ``t = min_i (V_i - direction sign(a_ik) a_i . Q) / |a_ik|`` over the wheels with ``a_ik != 0``
        (``k = axis``), clamped at 0; ``direction`` is +1 or -1 (an array); Q in P gives ``t >= 0``.
        """
        if axis not in (0, 1, 2):
            raise ValueError(f"axis must be 0 (v_x), 1 (v_y) or 2 (omega); got {axis!r}")
        qx, qy, qw, s = check_arrays(qx=qx, qy=qy, qw=qw, direction=direction)
        return self._ray(qx, qy, qw, axis, s)

    def _ray(self, qx, qy, qw, axis: int, s, scale: float = 1.0) -> np.ndarray:
        """Unvalidated :meth:`ray_length` (in ``scale * P`` when ``scale != 1``); the arithmetic of the law's kernel
        :func:`omniproof.model.raycast._base_core`: ``(V_i - s sign(a_ik) a_i . Q) * (1/|a_ik|)``."""
        idx, lim, sgn, inv = self._rays[axis]
        A = self.matrix[idx]
        aq = _rows_dot(A, qx, qy, qw)
        shape = (-1,) + (1,) * (aq.ndim - 1)
        lim = lim if scale == 1.0 else scale * lim
        t = (lim.reshape(shape) - s * sgn.reshape(shape) * aq) * inv.reshape(shape)
        return np.maximum(t.min(axis=0), 0.0)

    # ------------------------------------------------------------------------------------ exact geometry

    @property
    def omega_symmetric(self) -> bool:
        """True when P is invariant under ``omega -> -omega`` (exactly): then eq. (5) implies (12) for every theta_e."""
        return _omega_symmetric(self)

    def vertices(self) -> tuple[tuple[sp.Expr, sp.Expr, sp.Expr], ...]:
        """The vertices of P, exact (sympy), in a fixed order (sorted by their float coordinates)."""
        return _geometry(self)[0]

    def vertices_numeric(self) -> np.ndarray:
        """:meth:`vertices` as floats, shape ``(m, 3)``."""
        return np.array([[_float(c) for c in v] for v in self.vertices()], dtype=float)

    def facets(self) -> tuple[Facet, ...]:
        """The facets of P (non-redundant half-spaces only, coincident ones merged), exact."""
        return _geometry(self)[1]

    def facets_numeric(self) -> tuple[np.ndarray, np.ndarray]:
        """Float facet normals ``N`` (shape ``(F, 3)``) and ones ``(F,)``: P = {u : N u <= 1}."""
        normals = np.array([f.normal_numeric for f in self.facets()])
        return normals, np.ones(len(normals))

    def extent(self) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """Exact ``(h_x, h_y, h_w)``: the largest ``|v_x|``, ``|v_y|``, ``|omega|`` over P (at its vertices)."""
        verts = self.vertices()
        return tuple(max((sp.Abs(v[k]) for v in verts), key=_float) for k in range(3))

    def omega_load(self) -> sp.Expr:
        """Exact ``rho_w = load(0, 0, 1) = max_i |a_iw| / V_i``: the load of a unit rotation rate."""
        return max((sp.Abs(self.exact_matrix[i, 2]) / self.exact_limits[i] for i in range(self.n_wheels)), key=_float)

    def kt_lever(self) -> sp.Expr:
        """Exact ``D = rho_w max(h_x, h_y)``: the base's number that takes the place of ``d`` in eq. (13).

        The chain of Sec. 3.2 on P bounds the load of AB = (0, 0, k_t W sin(theta_e)/theta_e) by
        ``k_t |W| rho_w <= k_t rho_w max(h_x, h_y) (|x_e| + |y_e|)`` (``|v_xr| <= h_x``, ``|v_yr| <= h_y`` for a
        reference in P), so eq. (13) and its closed form hold with ``d`` replaced by ``D``.  On
        :meth:`mecanum` ``rho_w = d/V``, ``h_x = h_y = V``: ``D = d``.
        """
        return _kt_lever(self)

    # ------------------------------------------------------------------------------------ serialisation

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: name, float rows and limits (exact values as strings too)."""
        return {
            "name": self.name,
            "matrix": self.matrix.tolist(),
            "limits": self.limits.tolist(),
            "exact_matrix": [[str(c) for c in self.exact_matrix.row(i)] for i in range(self.n_wheels)],
            "exact_limits": [str(v) for v in self.exact_limits],
        }

    @classmethod
    def from_dict(cls, d: Any) -> OmniBase:
        """Inverse of :meth:`to_dict` (exact strings when present, else the floats)."""
        if not isinstance(d, dict) or "matrix" not in d or "limits" not in d:
            raise ValueError(f"base must be a JSON object with 'matrix' and 'limits'; got {d!r}")
        if "exact_matrix" in d and "exact_limits" in d:
            try:
                rows = [[sp.sympify(c, rational=True) for c in r] for r in d["exact_matrix"]]
                lims = [sp.sympify(v, rational=True) for v in d["exact_limits"]]
            except (sp.SympifyError, TypeError) as exc:
                raise ValueError(f"base has malformed exact entries: {exc}") from None
            base = cls(rows, lims, name=str(d.get("name", "custom")))
            if base.matrix.tolist() != list(d["matrix"]) or base.limits.tolist() != list(d["limits"]):
                raise ValueError("base: the exact entries do not give the stored float matrix and limits")
            return base
        return cls(d["matrix"], d["limits"], name=str(d.get("name", "custom")))


# ---------------------------------------------------------------------------------------------- helpers


def _rows_dot(A: np.ndarray, vx, vy, omega) -> np.ndarray:
    shape = (-1,) + (1,) * max(np.ndim(vx), np.ndim(vy), np.ndim(omega))
    return A[:, 0].reshape(shape) * vx + A[:, 1].reshape(shape) * vy + A[:, 2].reshape(shape) * omega


def _omni_rows(positions: Any, directions: Any) -> list[list[sp.Expr]]:
    """Exact rows ``(cos phi_i, sin phi_i, x_i sin phi_i - y_i cos phi_i)`` of omni wheels (:meth:`OmniBase.omni`)."""
    pos = positions.tolist() if isinstance(positions, np.ndarray) else list(positions)
    dirs = directions.tolist() if isinstance(directions, np.ndarray) else list(directions)
    if len(pos) != len(dirs):
        raise ValueError(
            f"positions and directions must have one entry per wheel; got {len(pos)} positions and "
            f"{len(dirs)} directions"
        )
    rows = []
    for i, (p, phi) in enumerate(zip(pos, dirs, strict=True)):
        if not hasattr(p, "__len__") or len(p) != 2:
            raise ValueError(f"positions[{i}] must be (x_i, y_i); got {p!r}")
        x, y = to_exact(p[0], f"positions[{i}][0]"), to_exact(p[1], f"positions[{i}][1]")
        c, s = _cos_sin(phi, f"directions[{i}]")
        rows.append([c, s, _canon(x * s - y * c)])
    return rows


def _cos_sin(phi: Any, name: str) -> tuple[sp.Expr, sp.Expr]:
    if isinstance(phi, sp.Basic) and not isinstance(phi, sp.Float):
        expr = sp.sympify(phi)
        if not expr.is_real or not expr.is_finite:
            raise ValueError(f"{name} must be a finite real angle; got {phi!r}")
        return sp.nsimplify(sp.cos(expr)), sp.nsimplify(sp.sin(expr))
    f = float(to_exact(phi, name))
    return to_exact(math.cos(f), name), to_exact(math.sin(f), name)


def _exact_rows(matrix: Any) -> list[list[sp.Expr]]:
    if isinstance(matrix, sp.MatrixBase):
        raw = [list(matrix.row(i)) for i in range(matrix.rows)]
    else:
        arr = matrix.tolist() if isinstance(matrix, np.ndarray) else matrix
        try:
            raw = [list(r) for r in arr]
        except TypeError:
            raise ValueError(f"matrix must be an (n, 3) array of wheel rows; got {matrix!r}") from None
    if len(raw) < 3 or any(len(r) != 3 for r in raw):
        shape = (len(raw), len(raw[0]) if raw and hasattr(raw[0], "__len__") else 0)
        raise ValueError(f"matrix must have shape (n, 3) with n >= 3 wheels (rank 3 needs 3 rows); got {shape}")
    return [[to_exact(c, f"matrix[{i}][{j}]") for j, c in enumerate(r)] for i, r in enumerate(raw)]


def _exact_limits(limits: Any, n: int) -> list[sp.Expr]:
    if isinstance(limits, (list, tuple, np.ndarray)):
        vals = list(np.asarray(limits, dtype=object).ravel()) if isinstance(limits, np.ndarray) else list(limits)
        if len(vals) != n:
            raise ValueError(f"limits must be a scalar V or one V_i per wheel ({n}); got {len(vals)} values")
    else:
        vals = [limits] * n
    out = []
    for i, v in enumerate(vals):
        e = to_exact(v, f"limits[{i}]")
        if exact_sign(e) <= 0:
            raise ValueError(f"limits[{i}] must be finite and > 0 (allowed range: 0 < V_i < inf); got {v!r}")
        out.append(e)
    return out


@functools.lru_cache(maxsize=64)
def _kt_lever(base: OmniBase) -> sp.Expr:
    """:meth:`OmniBase.kt_lever`, computed once per base (a Monte Carlo draw asks it per trajectory)."""
    hx, hy, _ = base.extent()
    return _canon(base.omega_load() * max(hx, hy, key=_float))


@functools.lru_cache(maxsize=64)
def _omega_symmetric(base: OmniBase) -> bool:
    normals = {tuple(_canon(c) for c in f.normal) for f in base.facets()}
    return all((n[0], n[1], _canon(-n[2])) in normals for n in normals)


@functools.lru_cache(maxsize=64)
def _geometry(base: OmniBase) -> tuple[tuple, tuple]:
    """Exact vertices and facets of P: solve every triple of planes, keep the points of P, group by plane."""
    M, lim, n = base.exact_matrix, base.exact_limits, base.n_wheels
    rows = [[_canon(M[i, j]) for j in range(3)] for i in range(n)]
    verts: dict[tuple, tuple] = {}
    for tri in itertools.combinations(range(n), 3):
        A = sp.Matrix([rows[i] for i in tri])
        if exact_sign(A.det()) == 0:
            continue
        Ainv = A.inv()
        for signs in itertools.product((1, -1), repeat=3):
            rhs = sp.Matrix([s * lim[i] for s, i in zip(signs, tri, strict=True)])
            u = tuple(_canon(c) for c in Ainv * rhs)
            if u in verts:
                continue
            if all(exact_sign(lim[m] - sp.Abs(sum(rows[m][j] * u[j] for j in range(3)))) >= 0 for m in range(n)):
                verts[u] = u
    vlist = sorted(verts.values(), key=lambda v: tuple(_float(c) for c in v))
    # facets: half-spaces s a_i . u <= V_i with an affinely 2-dimensional set of vertices on their plane
    planes: dict[tuple, list] = {}
    for i in range(n):
        for s in (1, -1):
            normal = tuple(_canon(s * rows[i][j] / lim[i]) for j in range(3))
            planes.setdefault(normal, []).append((i, s))
    facets = []
    vnum = np.array([[_float(c) for c in v] for v in vlist])
    for normal, wheels in planes.items():
        on = [k for k, v in enumerate(vlist) if _canon(sum(normal[j] * v[j] for j in range(3)) - 1) == 0]
        if len(on) < 3:
            continue
        pts = vnum[on]
        if np.linalg.matrix_rank(pts[1:] - pts[0], tol=1e-9) < 2:
            continue
        facets.append(Facet(normal, tuple(wheels), _cyclic(on, vnum, np.array([_float(c) for c in normal]))))
    facets.sort(key=lambda f: tuple(-c for c in f.normal_numeric))
    return tuple(vlist), tuple(facets)


def _cyclic(idx: list[int], pts: np.ndarray, normal: np.ndarray) -> tuple[int, ...]:
    """Vertex indices of one facet in cyclic order around its centroid (for drawing polygons)."""
    p = pts[idx]
    c = p.mean(axis=0)
    e1 = p[0] - c
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal / np.linalg.norm(normal), e1)
    ang = np.arctan2((p - c) @ e2, (p - c) @ e1)
    return tuple(int(idx[k]) for k in np.argsort(ang))


def _presets() -> dict[str, OmniBase]:
    """The layouts of the ``layout-*`` claims (fixed exact numbers; see :data:`PRESETS`)."""
    corners = [(sp.Rational(1, 5), sp.Rational(3, 20)), (-sp.Rational(1, 5), sp.Rational(3, 20))]
    corners += [(-sp.Rational(1, 5), -sp.Rational(3, 20)), (sp.Rational(1, 5), -sp.Rational(3, 20))]
    # corner wheels drive tangentially, along (-y, x)/r with r = 1/4 (a 3-4-5 triangle: exact rationals);
    # the fifth wheel sits at the front, (1/4, 0), and drives sideways (phi = 90 degrees)
    dirs = [sp.atan2(x, -y) for x, y in corners] + [sp.pi / 2]
    rows = _omni_rows(corners + [(sp.Rational(1, 4), sp.Integer(0))], dirs)
    return {
        "mecanum": OmniBase.mecanum(sp.Rational(2, 5), sp.Rational(3, 10), 2),
        "kiwi": OmniBase.kiwi(sp.Rational(1, 5), 1),
        "x-drive": OmniBase.x_drive(sp.Rational(1, 4), sp.Rational(3, 2)),
        "irregular": OmniBase(rows, [1, 1, 1, 1, sp.Rational(1, 2)], name="irregular"),
    }


#: The preset layouts of the ``layout-<name>-*`` claims, by name:
#: ``mecanum`` (L_x = 0.4, L_y = 0.3, d = 0.7, V = 2: Sec. 4's robot), ``kiwi`` (R = 0.2, V = 1),
#: ``x-drive`` (R = 0.25, V = 1.5), ``irregular`` (four tangential omni wheels at the corners (+-0.2, +-0.15)
#: of a rectangle, V = 1, and a fifth at (0.25, 0) driving sideways with half the limit, V_5 = 0.5).
PRESETS: dict[str, OmniBase] = _presets()
