"""Control laws under one wheel limit ``|a_i . u| <= V_i``: the paper's (15) and two practitioners' baselines.

A base with ``n`` wheels maps the body twist ``u = (v_x, v_y, omega)`` to wheel speeds ``w = A u``
(``A`` is ``n x 3``; the paper's robot has the ``A = W(d)`` of eq. 2 and ``V_i = V``, eq. 3).  Every law
here maps the errors of eq. (6) and the reference inputs of eq. (4) to

- a *command*: the body twist the law asks for before any limiting,
- the *wheel speeds* sent to the motors (each ``|w_i| <= V_i`` when the law keeps the limit),
- the *twist* those wheel speeds realise, ``u = A^+ w`` (least squares; exact when ``w`` is in the
  range of ``A``), and the roller-slip *residual* ``||A u - w||_2`` (0 for consistent wheel speeds).

Laws (:class:`ConstructionLaw`, :class:`ConstantGainLaw`):

``derived`` / ``printed``
    The construction of eq. (15) (:func:`omniproof.model.controller._control_core`): command = the
    law's output, wheels ``= A u``.  It limits itself: no limiter is applied after it.
``eq9-clip``
    Law (9) with constant gains ``k_x, k_y, k_theta`` (and k_t), then each wheel speed clipped to
    ``[-V_i, V_i]``; the body moves with the least-squares twist of the clipped speeds, which is what
    odometry would report, and the rollers slip by the residual.
``eq9-scale``
    Law (9) with constant gains, then all wheel speeds divided by ``s = max(1, max_i |w_i| / V_i)``
    (one factor, so the direction of the twist is kept: the desaturation of common mecanum drive code).

Law (9)::

    v_x   = v_xr cos(theta_e) + k_x x_e
    v_y   = v_yr cos(theta_e) + k_y y_e
    omega = omega_r + k_t (v_xr y_e - v_yr x_e) sin(theta_e)/theta_e + k_theta theta_e

Each law is a callable ``law(t, x_e, y_e, theta_e, v_xr, v_yr, omega_r) -> LawOutput`` on arrays over
robots (shape ``(N,)``), with a ``name`` and a ``params`` dict of per-robot arrays, so that a compiled
kernel can dispatch on the name and read the same numbers.  ``t`` is ignored by these laws (a predictive
law, :class:`omniproof.simulation.nmpc.NMPCLaw`, needs it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from ..util.markdown import Tabular, md_table
from ..util.validate import check_choice, check_finite_array
from .base import OmniBase
from .controller import VARIANTS, _control_core, sinc
from .eta import ETAS
from .raycast import _base_core

__all__ = [
    "WheelLimit",
    "LawOutput",
    "Law",
    "ConstructionLaw",
    "BaseConstructionLaw",
    "ConstantGainLaw",
    "LIMITERS",
    "eq9_twist",
    "clip_wheels",
    "scale_wheels",
    "paper_wheel_matrix",
    "MixedEta",
    "LimiterComparison",
    "compare_limiters",
]

#: The limiters applied after law (9): per-wheel clipping and direction-keeping scaling.
LIMITERS = ("clip", "scale")


def paper_wheel_matrix(d) -> np.ndarray:
    """Numeric ``W(d)`` of eq. (2): shape ``(4, 3)`` for a scalar ``d``, ``(N, 4, 3)`` for ``d`` of shape ``(N,)``.

    Rows ``(1, -1, -d), (1, 1, d), (1, 1, -d), (1, -1, d)``.
    """
    d = check_finite_array("d", d)
    if np.any(d <= 0):
        raise ValueError(f"d must be finite and > 0 (allowed range: 0 < d < inf); got {float(d[d <= 0].ravel()[0])!r}")
    one = np.ones_like(d)
    rows = [(one, -one, -d), (one, one, d), (one, one, -d), (one, -one, d)]
    out = np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)
    return out


@dataclass(frozen=True)
class WheelLimit:
    """The wheel limit ``|a_i . u| <= V_i`` of a base, for one base (shared) or one per robot.

    Attributes
    ----------
    matrix : numpy.ndarray
        Wheel matrix ``A``, stored as shape ``(N, n, 3)`` (``N = 1``: shared by every robot).
    limits : numpy.ndarray
        Wheel-speed limits ``V_i > 0``, stored as shape ``(N, n)``.
    name : str
        A label (``"paper"``, ``"kiwi"``, ...).
    pinv : numpy.ndarray
        Moore-Penrose inverse ``A^+``, shape ``(N, 3, n)`` (computed; ``rank A = 3`` is required).
    """

    matrix: np.ndarray
    limits: np.ndarray
    name: str = "custom"
    pinv: np.ndarray = field(init=False, repr=False)
    _cols: np.ndarray = field(init=False, repr=False, compare=False)
    _pcols: np.ndarray = field(init=False, repr=False, compare=False)
    _Vt: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        A = check_finite_array("matrix", self.matrix)
        if A.ndim == 2:
            A = A[None]
        if A.ndim != 3 or A.shape[2] != 3 or A.shape[1] < 3:
            raise ValueError(f"matrix must have shape (n, 3) or (N, n, 3) with n >= 3 wheels; got {A.shape}")
        V = check_finite_array("limits", self.limits)
        if V.ndim == 0:
            V = np.full(A.shape[:2], float(V))
        elif V.ndim == 1:
            V = V[None]
        bad_rows = V.ndim == 2 and A.shape[0] != 1 and V.shape[0] not in (1, A.shape[0])
        if V.ndim != 2 or V.shape[1] != A.shape[1] or bad_rows:
            raise ValueError(
                f"limits must be a scalar or have shape (n,) or (N, n) with n = {A.shape[1]}; got {V.shape}"
            )
        if np.any(V <= 0):
            raise ValueError(f"limits must be > 0 (allowed range: 0 < V_i < inf); got {float(V[V <= 0][0])!r}")
        n = max(A.shape[0], V.shape[0])
        A = np.array(np.broadcast_to(A, (n,) + A.shape[1:]), dtype=float)
        V = np.array(np.broadcast_to(V, (n, A.shape[1])), dtype=float)
        sv = np.linalg.svd(A, compute_uv=False)
        if np.any(sv[:, -1] <= 1e-12 * sv[:, 0]):
            j = int(np.argmax(sv[:, -1] <= 1e-12 * sv[:, 0]))
            raise ValueError(f"matrix must have rank 3 (the base must reach every twist); robot {j} has rank < 3")
        P = np.linalg.pinv(A)
        for a in (A, V, P):
            a.setflags(write=False)
        object.__setattr__(self, "matrix", A)
        object.__setattr__(self, "limits", V)
        object.__setattr__(self, "pinv", P)
        # column layouts for the elementwise products below: (3, n, N) and (n, 3, N)
        object.__setattr__(self, "_cols", np.ascontiguousarray(np.transpose(A, (2, 1, 0))))
        object.__setattr__(self, "_pcols", np.ascontiguousarray(np.transpose(P, (2, 1, 0))))
        object.__setattr__(self, "_Vt", np.ascontiguousarray(V.T))

    @classmethod
    def paper(cls, V, d) -> WheelLimit:
        """The robot of eq. (2)-(3): ``A = W(d)``, ``V_i = V`` (``V``, ``d`` scalars or arrays of shape ``(N,)``)."""
        d = np.atleast_1d(check_finite_array("d", d))
        V = np.atleast_1d(check_finite_array("V", V))
        n = max(d.size, V.size)
        A = paper_wheel_matrix(np.broadcast_to(d, (n,)))
        return cls(A, np.repeat(np.broadcast_to(V, (n,))[:, None], 4, axis=1), "paper")

    @classmethod
    def from_bases(cls, bases: OmniBase | list[OmniBase], name: str | None = None) -> WheelLimit:
        """From one :class:`omniproof.OmniBase` (shared) or one per robot (same number of wheels)."""
        bases = [bases] if isinstance(bases, OmniBase) else list(bases)
        if not bases or not all(isinstance(b, OmniBase) for b in bases):
            raise ValueError("bases must be an OmniBase or a non-empty list of OmniBase")
        if len({b.n_wheels for b in bases}) != 1:
            raise ValueError("bases must all have the same number of wheels")
        A = np.stack([b.matrix for b in bases])
        V = np.stack([b.limits for b in bases])
        return cls(A, V, name or bases[0].name)

    @property
    def n_robots(self) -> int:
        """``N`` (1 when shared)."""
        return int(self.matrix.shape[0])

    @property
    def n_wheels(self) -> int:
        """``n``."""
        return int(self.matrix.shape[1])

    def wheels(self, u: np.ndarray) -> np.ndarray:
        """``w = A u`` for twists ``u`` of shape ``(3, ..., N)``; returns ``(n, ..., N)``.

        Elementwise products summed in a fixed order, so a robot's result does not depend on the batch.
        """
        c = self._cols
        if u.ndim == 2:
            return c[0] * u[0] + c[1] * u[1] + c[2] * u[2]
        shape = (c.shape[1],) + (1,) * (u.ndim - 2) + (c.shape[2],)
        return c[0].reshape(shape) * u[0] + c[1].reshape(shape) * u[1] + c[2].reshape(shape) * u[2]

    def twist(self, w: np.ndarray) -> np.ndarray:
        """Least-squares twist ``A^+ w`` of wheel speeds ``w`` (shape ``(n, ..., N)``); returns ``(3, ..., N)``."""
        p = self._pcols
        shape = (3,) + (1,) * (w.ndim - 2) + (p.shape[2],)
        acc = p[0].reshape(shape) * w[0]
        for i in range(1, p.shape[0]):
            acc = acc + p[i].reshape(shape) * w[i]
        return acc

    def wheel_load(self, w: np.ndarray) -> np.ndarray:
        """``max_i |w_i| / V_i`` for wheel speeds of shape ``(n, N)``: <= 1 inside the limit."""
        return np.max(np.abs(w) / self._Vt, axis=0)

    def load(self, u: np.ndarray) -> np.ndarray:
        """``max_i |a_i . u| / V_i`` for twists of shape ``(3, N)`` (on the paper's robot: the load of eq. 3)."""
        return self.wheel_load(self.wheels(u))

    def select(self, idx) -> WheelLimit:
        """The limit of the robots ``idx`` (a shared limit is kept)."""
        if self.n_robots == 1:
            return self
        idx = np.atleast_1d(np.arange(self.n_robots)[idx])
        return WheelLimit(self.matrix[idx], self.limits[idx], self.name)


@dataclass(frozen=True)
class LawOutput:
    """What a law asks for and what reaches the motors, for ``N`` robots.

    Attributes
    ----------
    command : numpy.ndarray
        Body twist ``(v_x, v_y, omega)`` before limiting, shape ``(3, N)``.
    wheels : numpy.ndarray
        Wheel speeds sent to the motors, shape ``(n, N)``.
    twist : numpy.ndarray
        Body twist the wheel speeds realise, ``A^+ wheels``, shape ``(3, N)``.
    residual : numpy.ndarray
        Roller slip ``||A twist - wheels||_2`` in m/s, shape ``(N,)`` (0 for consistent wheel speeds).
    """

    command: np.ndarray
    wheels: np.ndarray
    twist: np.ndarray
    residual: np.ndarray


class Law(Protocol):
    """A control law the sampled simulator can run: ``law(t, x_e, y_e, theta_e, v_xr, v_yr, omega_r)``."""

    name: str
    params: dict[str, Any]
    limit: WheelLimit

    def __call__(self, t: float, xe, ye, te, vxr, vyr, wr) -> LawOutput: ...


def eq9_twist(xe, ye, te, vxr, vyr, wr, *, kx, ky, k_theta, kt) -> np.ndarray:
    """Law (9) with the given gains (arrays over robots, unvalidated); returns the twist, shape ``(3, N)``.

    ``v_x = v_xr cos(theta_e) + k_x x_e``, ``v_y = v_yr cos(theta_e) + k_y y_e``,
    ``omega = omega_r + k_t (v_xr y_e - v_yr x_e) sin(theta_e)/theta_e + k_theta theta_e``.
    """
    c = np.cos(te)
    return np.stack([vxr * c + kx * xe, vyr * c + ky * ye, wr + kt * (vxr * ye - vyr * xe) * sinc(te) + k_theta * te])


def _consistent(u: np.ndarray, limit: WheelLimit, command: np.ndarray) -> LawOutput:
    return LawOutput(command, limit.wheels(u), u, np.zeros(u.shape[1:]))


def clip_wheels(u: np.ndarray, limit: WheelLimit) -> LawOutput:
    """Clip each wheel speed of ``A u`` to ``[-V_i, V_i]``; the body moves with ``A^+`` of the clipped speeds.

    Returns the command ``u``, the clipped wheel speeds, their least-squares twist and the slip
    residual ``||A A^+ w - w||_2``.
    """
    w = limit.wheels(u)
    V = limit._Vt
    wc = np.clip(w, -V, V)
    tw = limit.twist(wc)
    res = np.sqrt(np.sum((limit.wheels(tw) - wc) ** 2, axis=0))
    return LawOutput(u, wc, tw, res)


def scale_wheels(u: np.ndarray, limit: WheelLimit) -> LawOutput:
    """Divide the twist by ``s = max(1, max_i |a_i . u| / V_i)``: the largest wheel speed becomes ``V_i``.

    The direction of the twist is kept and the wheel speeds stay consistent (no slip).
    """
    s = np.maximum(1.0, limit.load(u))
    return _consistent(u / s, limit, u)


class MixedEta:
    """eta chosen per robot among :data:`omniproof.model.eta.ETAS` (``codes[j]`` indexes ``names``).

    Elementwise: robot ``j`` gets ``ETAS[names[codes[j]]]`` of its argument, whatever the batch holds.
    """

    def __init__(self, names: tuple[str, ...] | list[str]) -> None:
        names = [check_choice("eta", n, tuple(ETAS)) for n in np.atleast_1d(np.asarray(names, dtype=object))]
        self.names = tuple(names)
        self._unique = tuple(dict.fromkeys(self.names))
        self._codes = np.array([self._unique.index(n) for n in self.names])
        self.__name__ = self._unique[0] if len(self._unique) == 1 else "mixed"

    def __call__(self, x: np.ndarray) -> np.ndarray:
        if len(self._unique) == 1:
            return ETAS[self._unique[0]](x)
        out = np.empty(np.shape(x))
        for k, n in enumerate(self._unique):
            m = self._codes == k
            out[..., m] = ETAS[n](x[..., m])
        return out


class ConstructionLaw:
    """The construction of eq. (15) on the paper's robot (``variant`` ``"derived"`` or ``"printed"``).

    Parameters
    ----------
    variant : {"derived", "printed"}
    V, d, kt : float or array of shape (N,)
        Wheel limit, lever arm and k_t per robot (the limit is ``WheelLimit.paper(V, d)``).
    eta1, eta2, eta3 : str or sequence of str (one name per robot)
        The eta functions (names of :data:`omniproof.model.eta.ETAS`).
    """

    def __init__(self, variant: str, *, V, d, kt, eta1="tanh", eta2="tanh", eta3="tanh") -> None:
        self.variant = check_choice("variant", variant, VARIANTS)
        self.name = self.variant
        self.limit = WheelLimit.paper(V, d)
        n = self.limit.n_robots
        kt = np.broadcast_to(np.atleast_1d(check_finite_array("kt", kt)), (n,)).astype(float)
        if np.any(kt <= 0):
            raise ValueError(f"kt must be > 0 (allowed range: 0 < kt < inf); got {float(kt[kt <= 0][0])!r}")
        etas = [np.broadcast_to(np.atleast_1d(np.asarray(e, dtype=object)), (n,)) for e in (eta1, eta2, eta3)]
        self._etas = tuple(MixedEta(list(e)) for e in etas)
        self._V = self.limit.limits[:, 0]
        self._d = self.limit.matrix[:, 1, 2]
        self._kt = kt
        self.params = {"V": self._V, "d": self._d, "kt": kt, "eta1": etas[0], "eta2": etas[1], "eta3": etas[2]}

    def __call__(self, t, xe, ye, te, vxr, vyr, wr) -> LawOutput:
        out = _control_core(xe, ye, te, vxr, vyr, wr, self._V, self._d, self._kt, *self._etas, self.variant)
        u = np.stack(np.broadcast_arrays(out[0], out[1], out[2]))
        return _consistent(u, self.limit, u)


class ConstantGainLaw:
    """Law (9) with constant gains, then a limiter (``"clip"`` or ``"scale"``) under ``limit``.

    Parameters
    ----------
    limiter : {"clip", "scale"}
    kx, ky, k_theta, kt : float or array of shape (N,)
        Gains (> 0); k_t by the paper's rule (eq. 14) in the comparisons.
    limit : WheelLimit
    """

    def __init__(self, limiter: str, *, kx, ky, k_theta, kt, limit: WheelLimit) -> None:
        self.limiter = check_choice("limiter", limiter, LIMITERS)
        self.name = f"eq9-{self.limiter}"
        self.limit = limit
        gains = {}
        for k, v in (("kx", kx), ("ky", ky), ("k_theta", k_theta), ("kt", kt)):
            a = np.atleast_1d(check_finite_array(k, v)).astype(float)
            if a.ndim != 1 or np.any(a <= 0):
                raise ValueError(f"{k} must be > 0 (a scalar or one value per robot); got {v!r}")
            gains[k] = a
        self.params = gains
        self._f = clip_wheels if self.limiter == "clip" else scale_wheels

    def __call__(self, t, xe, ye, te, vxr, vyr, wr) -> LawOutput:
        g = self.params
        u = eq9_twist(xe, ye, te, vxr, vyr, wr, kx=g["kx"], ky=g["ky"], k_theta=g["k_theta"], kt=g["kt"])
        return self._f(u, self.limit)


class BaseConstructionLaw:
    """The construction of Sec. 3.2 on any base's polytope P by ray casting (``control(..., base=...)``).

    Parameters
    ----------
    bases : OmniBase or list of OmniBase
        One base shared by every robot, or one per robot (robots with equal bases are evaluated together).
    kt : float or array of shape (N,)
        k_t per robot (eq. 13/14 with ``d`` replaced by the base's ``kt_lever``).
    eta1, eta2, eta3 : str or sequence of str (one name per robot)

    Where B of eq. (11) lies outside P (k_t too large for the errors) the law's input is B itself, outside
    the limit (``outside="record"`` of :func:`omniproof.model.raycast._base_core`): the sampled simulator
    counts such samples as over the limit.  Named ``"derived"``: on the paper's mecanum base it equals the
    derived (15) to rounding.
    """

    name = "derived"

    def __init__(self, bases, *, kt, eta1="tanh", eta2="tanh", eta3="tanh") -> None:
        bases = [bases] if isinstance(bases, OmniBase) else list(bases)
        self.limit = WheelLimit.from_bases(bases)
        n = self.limit.n_robots
        kt = np.broadcast_to(np.atleast_1d(check_finite_array("kt", kt)), (n,)).astype(float)
        if np.any(kt <= 0):
            raise ValueError(f"kt must be > 0 (allowed range: 0 < kt < inf); got {float(kt[kt <= 0][0])!r}")
        bases = bases * n if len(bases) == 1 else bases
        etas = [np.broadcast_to(np.atleast_1d(np.asarray(e, dtype=object)), (n,)) for e in (eta1, eta2, eta3)]
        groups: dict[tuple, list[int]] = {}
        for j in range(n):
            groups.setdefault((bases[j], etas[0][j], etas[1][j], etas[2][j]), []).append(j)
        self._groups = [(key[0], np.array(idx), tuple(ETAS[e] for e in key[1:])) for key, idx in groups.items()]
        self._kt = kt
        self.params = {"bases": [b.to_dict() for b in dict.fromkeys(bases)], "kt": kt, "eta1": etas[0]}

    def __call__(self, t, xe, ye, te, vxr, vyr, wr) -> LawOutput:
        if len(self._groups) == 1 and self.limit.n_robots == 1:  # one base for a batch of any size
            base, _, (e1, e2, e3) = self._groups[0]
            out = _base_core(xe, ye, te, vxr, vyr, wr, base, self._kt[0], e1, e2, e3)
            u = np.stack(np.broadcast_arrays(out[0], out[1], out[2]))
            return _consistent(u, self.limit, u)
        u = np.empty((3, np.size(xe)))
        for base, idx, (e1, e2, e3) in self._groups:
            out = _base_core(xe[idx], ye[idx], te[idx], vxr[idx], vyr[idx], wr[idx], base, self._kt[idx], e1, e2, e3)
            u[0, idx], u[1, idx], u[2, idx] = out[0], out[1], out[2]
        return _consistent(u, self.limit, u)


@dataclass(frozen=True, repr=False)
class LimiterComparison(Tabular):
    """One command through both limiters (:func:`compare_limiters`): loads, realised twists, slip."""

    command: tuple[float, float, float]
    command_load: float
    rows: tuple[tuple[str, float, tuple[float, float, float], float], ...]  # (limiter, wheel load, twist, slip)

    def _cells(self) -> list[list[str]]:
        return [
            [
                name,
                f"{self.command_load:.3f}",
                f"{load:.3f}",
                "(" + ", ".join(f"{v:.3f}" for v in tw) + ")",
                f"{slip:.3f}",
            ]
            for name, load, tw, slip in self.rows
        ]

    _HEAD = ("limiter", "command load", "wheel load sent", "twist realised (v_x, v_y, omega)", "roller slip [m/s]")

    def table(self) -> str:
        """Plain text, one line per limiter."""
        return "\n".join("  ".join(c) for c in [list(self._HEAD), *self._cells()])

    def markdown(self) -> str:
        """Markdown table."""
        return md_table(self._HEAD, self._cells())


def compare_limiters(u, limit: WheelLimit) -> LimiterComparison:
    """Send one twist ``u = (v_x, v_y, omega)`` through :func:`clip_wheels` and :func:`scale_wheels` under ``limit``
    (one robot); the table shows what each does to the wheel speeds and the twist."""
    u = np.asarray(check_finite_array("u", u), dtype=float).reshape(3, 1)
    rows = []
    for name, f in (("clip", clip_wheels), ("scale", scale_wheels)):
        out = f(u, limit)
        tw = tuple(float(v) for v in out.twist[:, 0])
        rows.append((name, float(limit.wheel_load(out.wheels)[0]), tw, float(out.residual[0])))
    return LimiterComparison(tuple(float(v) for v in u[:, 0]), float(limit.load(u)[0]), tuple(rows))
