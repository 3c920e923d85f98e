"""The construction of Sec. 3.2 on the admissible polytope P of any base (:class:`~omniproof.model.base.OmniBase`),
by ray casting.

Eq. (11) writes the law (9) as ``OE = OA + AB + BC + CD + DE`` with ``c = cos(theta_e)`` and::

    B = OA + AB = (v_xr c, v_yr c, omega_B),   omega_B = omega_r + k_t (v_xr y_e - v_yr x_e) sin(theta_e)/theta_e

From B the text moves along v_x toward the boundary point M on the side ``sign(x_e)`` by ``BC = eta_1(|x_e|) BM``,
then from C along v_y toward N by ``CD = eta_2(|y_e|) CN``, then from D along omega toward P (the boundary point,
not the polytope) by ``DE = eta_3(|theta_e|) DP``.  On a polytope ``P = {u : |a_i . u| <= V_i}`` the distance from
a point Q to the boundary along ``s e_k`` (``s = +-1``) is the ray length::

    t(Q, k, s) = min over wheels with a_ik != 0 of (V_i - s sign(a_ik) a_i . Q) / |a_ik|       (>= 0 for Q in P)

so each step is ``eta s t`` along ``e_k``, and the gains are the steps divided by the errors::

    v_x   = B_x + eta_1(|x_e|) sign(x_e) t(B, x, sign(x_e)),        k_x     = (v_x - B_x) / x_e
    v_y   = B_y + eta_2(|y_e|) sign(y_e) t(C, y, sign(y_e)),        k_y     = (v_y - B_y) / y_e
    omega = omega_B + eta_3(|theta_e|) sign(theta_e) t(D, w, sign(theta_e)),  k_theta = (omega - omega_B) / theta_e

(a gain is 0 where its error is exactly 0, where ``eta(0) = 0`` makes the step 0).  On
:meth:`OmniBase.mecanum <omniproof.model.base.OmniBase.mecanum>` the rows give
``t(B, x, s) = V - s B_x - |B_y| - d|omega_B|``, i.e. ``v_x = B_x + eta_1 [sign(x_e)(V - |B_y| - d|omega_B|) - B_x]``:
the law (15) as derived (``variant="derived"`` of :func:`omniproof.control`), equal to rounding (a test pins it).

The construction needs B strictly inside P (``load_B < 1``); then the inputs lie in P (claims
``layout-<name>-law-inside``).  When B lies outside, :func:`omniproof.control` raises (``outside="raise"``) or, on
request, pulls B back into P (``outside="scale"``, :func:`pull_back`): then the cross term of eq. (9), which
cancels ``sin(theta_e) (v_xr y_e - v_yr x_e)`` in Vdot, no longer cancels, V may increase, and no proof holds.
"""

from __future__ import annotations

import numpy as np

from .base import OmniBase

__all__ = ["SCALE_TO", "OUTSIDE", "check_target", "point_B", "pull_back", "_base_core"]

#: ``outside="scale"`` puts B' on the boundary of ``SCALE_TO * P`` (strictly inside P).
SCALE_TO = 0.95

#: What the law does when B lies outside P: raise (default), pull B back (fallback, no proof), or (simulators
#: only) apply the construction from B as it is and record the violation.
OUTSIDE = ("raise", "scale", "record")


def check_target(base, V, d, variant: str) -> None:
    """Validate what the law runs on: a ``base`` (then no V, d and the derived construction) or ``V`` and ``d``.

    Raises
    ------
    ValueError
        Naming what is missing or what conflicts.
    """
    if base is not None:
        if not isinstance(base, OmniBase):
            raise ValueError(f"base must be an OmniBase (omniproof.OmniBase.kiwi(...), ...); got {base!r}")
        if V is not None or d is not None:
            raise ValueError("give either base (any layout) or V and d (the paper's robot), not both")
        if variant != "derived":
            raise ValueError(
                f"variant must be 'derived' with a base (eq. (15) as printed exists only for the paper's "
                f"octahedron); got {variant!r}"
            )
    elif V is None or d is None:
        raise ValueError("V and d must be given (the paper's robot), or a base (omniproof.OmniBase)")


def _sinc(x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    out = np.ones_like(x)
    np.divide(np.sin(x), x, out=out, where=x != 0)
    return out


def point_B(xe, ye, te, vxr, vyr, wr, kt) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """B = OA + AB of eq. (11): ``(v_xr cos theta_e, v_yr cos theta_e, omega_r + k_t W sin(theta_e)/theta_e)``.

    ``W = v_xr y_e - v_yr x_e``; unvalidated arrays (see :func:`omniproof.control` for the validated law).
    """
    c = np.cos(te)
    return vxr * c, vyr * c, wr + kt * (vxr * ye - vyr * xe) * _sinc(te)


def pull_back(base: OmniBase, ax, ay, wr, wB, scale_to: float = SCALE_TO):
    """The fallback ``outside="scale"``: B' on the boundary of ``scale_to * P``, for B outside P.

    If A = OA = (ax, ay, omega_r) lies strictly inside ``scale_to * P``, B' is the point of the segment AB (along
    omega) on that boundary: ``omega_B' = omega_r + sign(omega_B - omega_r) t`` with ``t`` the ray length from A in
    ``scale_to * P``.  Otherwise (the reference breaks the reference condition of this base) ``B' = scale_to A /
    load(A)``.  Returns ``(bx, by, bw)`` of the broadcast shape.

    Consequence for the Lyapunov argument: with B' != B the cross term of eq. (9) no longer cancels in Vdot;
    ``Vdot = -k_x x_e^2 - k_y y_e^2 - k_theta theta_e^2 / k_t + x_e (B_x - B'_x) + y_e (B_y - B'_y)
    + theta_e (omega_B - omega_B') / k_t`` and the last terms have no sign: V may increase (no proof).
    """
    ax, ay, wr, wB = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (ax, ay, wr, wB)))
    load_A = base._load(ax, ay, wr)
    dw = wB - wr
    s = np.sign(dw)
    t = base._ray(ax, ay, wr, 2, s, scale=scale_to)
    along = wr + s * np.minimum(t, np.abs(dw))
    inside = load_A < scale_to
    f = np.where(inside, 1.0, scale_to / np.where(load_A > 0, load_A, 1.0))
    return ax * f, ay * f, np.where(inside, along, wr * f)


def _safe_div(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    out = np.zeros(np.broadcast_shapes(np.shape(num), np.shape(den)))
    np.divide(num, den, out=out, where=den != 0)
    return out


def _base_core(xe, ye, te, vxr, vyr, wr, base: OmniBase, kt, eta1, eta2, eta3, outside: str = "record",
               scale_to: float = SCALE_TO):  # fmt: skip
    """Unvalidated law on ``base`` (the simulators' kernel; :func:`omniproof.control` validates).

    Returns ``(vx, vy, omega, kx, ky, k_theta, omega_B, load_B, scaled)``: the fields of
    :class:`~omniproof.model.controller.ControlResult`.  ``omega_B`` and ``load_B`` are those of B of eq. (11);
    ``scaled`` marks where ``outside="scale"`` replaced B by :func:`pull_back` (None otherwise).  With
    ``outside="record"`` a B outside P is used as it is: every ray length is then clamped to 0, the input is B
    (outside P), and the caller records the violation.

    The rim speeds ``a_i . Q`` of the current point are kept as one ``(n, N)`` array and updated by
    ``a_ik step`` after each step (the same numbers as :meth:`OmniBase.ray_length` up to rounding).  Every
    operation is elementwise over robots, so a robot's numbers do not depend on the batch it runs in.
    """
    arrs = [np.asarray(a, dtype=float) for a in (xe, ye, te, vxr, vyr, wr, kt)]
    shape = arrs[0].shape
    if any(a.shape != shape or a.ndim != 1 for a in arrs):  # the simulators pass (N,) arrays: no copies then
        arrs = np.broadcast_arrays(*arrs)
        shape = arrs[0].shape
        arrs = [a.ravel() for a in arrs]
    xe, ye, te, vxr, vyr, wr, kt = arrs
    c = np.cos(te)
    sig = np.ones_like(te)
    np.divide(np.sin(te), te, out=sig, where=te != 0)
    ax, ay = vxr * c, vyr * c
    wB = wr + kt * (vxr * ye - vyr * xe) * sig  # B = OA + AB of eq. (11), as point_B
    A, lim = base.matrix, base.limits
    a0, a1, a2 = A[:, 0, None], A[:, 1, None], A[:, 2, None]
    P = a0 * ax + a1 * ay + a2 * wB  # (n, N): a_i . B, elementwise (no BLAS: the same bits for any N)
    load_B = (np.abs(P) / lim[:, None]).max(axis=0)
    bx, by, bw = ax, ay, wB
    scaled = None
    if outside == "scale":
        scaled = load_B >= 1.0
        if np.any(scaled):
            px, py, pw = pull_back(base, ax, ay, wr, wB, scale_to)
            bx, by, bw = (np.where(scaled, p, b) for p, b in ((px, ax), (py, ay), (pw, wB)))
            P = a0 * bx + a1 * by + a2 * bw
    point = [bx, by, bw]
    cols = (a0, a1, a2)
    gains = []
    for axis, err, eta in ((0, xe, eta1), (1, ye, eta2), (2, te, eta3)):  # BC = eta_1 BM, CD = eta_2 CN, DE = eta_3 DP
        idx, lim_k, sgn_k, inv_k = base._rays[axis]
        s = np.sign(err)
        t = (lim_k - s * sgn_k * P[idx]) * inv_k
        step = eta(np.abs(err)) * s * np.maximum(t.min(axis=0), 0.0)
        point[axis] = point[axis] + step
        P = P + cols[axis] * step
        g = np.zeros_like(step)
        np.divide(step, err, out=g, where=err != 0)
        gains.append(g)
    out = (point[0], point[1], point[2], gains[0], gains[1], gains[2], wB, load_B)
    out = tuple(a.reshape(shape) for a in out)
    return out + (None if scaled is None else scaled.reshape(shape),)
