"""Fast batch RK4 simulation of the constrained law (eq. 15) for a reference shared by all robots (Sec. 4).

Each robot follows the kinematics (1)::

    x' = v_x cos(theta) - v_y sin(theta),  y' = v_x sin(theta) + v_y cos(theta),  theta' = omega

with (v_x, v_y, omega) from :func:`omniproof.model.controller._control_core` applied to the tracking errors (6)::

    x_e = cos(theta)(x_r - x) + sin(theta)(y_r - y),  y_e = -sin(theta)(x_r - x) + cos(theta)(y_r - y),
    theta_e = theta_r - theta

and the reference (x_r, y_r, theta_r, v_xr, v_yr, omega_r) of eq. (4).  The law, both variants
(``"derived"`` and ``"printed"``) and the etas (``"tanh"``, ``"rational"``, ``"exp"``) are exactly those
of :mod:`omniproof.model.controller`; this module only evaluates them faster than numpy ufuncs do.

How it is fast, and why it stays exact to rounding
--------------------------------------------------
* Robots go in groups of :data:`G` = 16 lanes; a group's state lives in one flat work array (row ``r`` of
  lane ``g`` at ``r * G + g``), so the loop over lanes has no aliasing and compiles to SIMD (AVX2)
  instructions.  Groups run in ``prange``; time runs in blocks (the shared reference table of a block
  stays in cache).  Without the lane layout the fused per-robot loop is latency-bound (about 3x slower).
* The reference is shared: it is evaluated once per RK4 stage time for all robots (a table on the
  half-step grid ``t = j dt / 2``, with ``cos(theta_r)``, ``sin(theta_r)``).
* No libm call in the lanes.  Transcendental functions are *anchored*: per robot a libm value ``f(a)`` is
  kept, and ``f(b)`` at a nearby argument (``|b - a| <= SMALL = 0.05``) follows from an addition theorem
  with a Taylor series of the small increment (cut where the next term is below 1e-18 relative):
  ``cos/sin(a + p)`` by angle addition, ``tanh(a + p) = (tanh a + tanh p)/(1 + tanh a tanh p)``,
  ``1 - e^{-(a+p)} = E(a) + E(p)(1 - E(a))``; arguments ``<= SMALL`` use the series directly.
  ``cos(theta_e)``, ``sin(theta_e)`` come from those of ``theta_r`` and ``theta`` by angle addition (the
  series of ``theta_e`` itself when ``|theta_e| <= SMALL``; sinc is then ``1 - theta_e^2/6 + ...``, exactly 1
  at 0).  Anchors are only ever set from libm, so nothing drifts: each value is one addition theorem away
  from a libm value (a few ulp).
* After each step a scalar pass renews anchors by libm when the argument has moved more than
  ``SMALL/2`` (rare once the errors are small), and a step in which some stage found its anchor more
  than ``SMALL`` away (the first step of every robot, large ``dt``) is redone for that robot by the scalar
  libm path :func:`_rhs_libm`, which is ``_control_core`` verbatim.
* No ``fastmath``: every lane runs the same IEEE operations in the same order as the scalar code (SIMD
  does not change rounding without reassociation), so results are bit-identical for any thread count,
  block size or order of the robots.

* Optional kink refinement (``refine = M``): law (15) has kinks (``|.|``, ``sign``) where x_e, y_e, theta_e,
  omega_B, v_yr cos(theta_e), v_x or v_y cross 0; RK4 drops to order ~2 there.  A step whose stages see such a
  sign change (between values beyond ``kink_tol``) is redone by ``M`` libm substeps (reference table on the
  ``dt / (2M)`` grid), which cuts that error by about ``M^2``; 0.1-0.3% of robot-steps in Sec. 4.

Accuracy: the right-hand side equals the numpy law to about 1e-15 and trajectories equal those of
:func:`omniproof.simulation.closed_loop.simulate` at the same ``dt`` to about 1e-14 (tests ``tests/test_fastsim.py``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numba as nb
import numpy as np

from ..model.controller import VARIANTS
from ..model.eta import ETAS
from ..model.references import SinusoidReference, per_robot, sec4_reference
from ..util.validate import check_choice, check_finite_array, check_positive
from .closed_loop import _check_pose0, _check_record_every, _check_steps, _require_reference

__all__ = [
    "ETA_CODES",
    "FastTrajectory",
    "KINK_TOL",
    "SMALL",
    "reference_table",
    "rhs_fast",
    "simulate_fast",
    "warm_up",
]

#: Integer codes of the etas of :mod:`omniproof.model.eta` understood by the kernel.
ETA_CODES = {"tanh": 0, "rational": 1, "exp": 2}

#: Largest increment (rad, or error units) handled by a Taylor series instead of libm.
SMALL = 0.05

_TANH, _RATIONAL, _EXP = 0, 1, 2
_NO_ANCHOR = -1.0  # an anchor argument no |x| >= 0 is within SMALL of: forces libm

_jit = nb.njit(cache=True, error_model="numpy", boundscheck=False)
#: Small helpers used inside the lane loops are inlined by numba itself (an LLVM call in the loop body stops
#: the loop vectorizer; LLVM's own inliner does not always take them).
_inl = nb.njit(cache=True, error_model="numpy", boundscheck=False, inline="always")


# --- Taylor series for small arguments (|p| <= SMALL) ---------------------------------------------------


@_inl
def _sin_q(p2: float) -> float:
    """``(sin(p) - p)/p`` as a series in ``p^2``: ``-p^2/6 + p^4/120 - ...`` (to ``p^12``)."""
    return p2 * (
        -1.0 / 6.0
        + p2
        * (1.0 / 120.0 + p2 * (-1.0 / 5040.0 + p2 * (1.0 / 362880.0 + p2 * (-1.0 / 39916800.0 + p2 / 6227020800.0))))
    )


@_inl
def _cos_m1(p2: float) -> float:
    """``cos(p) - 1`` as a series in ``p^2`` (to ``p^12``)."""
    return p2 * (
        -0.5
        + p2 * (1.0 / 24.0 + p2 * (-1.0 / 720.0 + p2 * (1.0 / 40320.0 + p2 * (-1.0 / 3628800.0 + p2 / 479001600.0))))
    )


@_inl
def _tanh_small(p: float) -> float:
    """``tanh(p)`` by its Maclaurin series to ``p^15`` (``|p| <= 0.05``: below 1e-18 relative)."""
    p2 = p * p
    return p + p * p2 * (
        -1.0 / 3.0
        + p2
        * (
            2.0 / 15.0
            + p2
            * (
                -17.0 / 315.0
                + p2
                * (62.0 / 2835.0 + p2 * (-1382.0 / 155925.0 + p2 * (21844.0 / 6081075.0 - p2 * 929569.0 / 638512875.0)))
            )
        )
    )


@_inl
def _em1_small(p: float) -> float:
    """``1 - exp(-p) = -expm1(-p)`` by its Maclaurin series to ``p^12``."""
    return p + p * p * (
        -0.5
        + p
        * (
            1.0 / 6.0
            + p
            * (
                -1.0 / 24.0
                + p
                * (
                    1.0 / 120.0
                    + p
                    * (
                        -1.0 / 720.0
                        + p
                        * (
                            1.0 / 5040.0
                            + p
                            * (
                                -1.0 / 40320.0
                                + p
                                * (1.0 / 362880.0 + p * (-1.0 / 3628800.0 + p * (1.0 / 39916800.0 - p / 479001600.0)))
                            )
                        )
                    )
                )
            )
        )
    )


# --- the scalar law with libm (first step of a robot, and any step the fast lanes cannot take) ------


@_inl
def _sgn(x: float) -> float:
    """``numpy.sign``: -1, 0 or 1 (nan stays nan)."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return x


@_jit
def _eta_libm(code: int, b: float) -> float:
    """``eta(b)`` as :mod:`omniproof.model.eta` computes it: ``tanh(b)``, ``b/(1 + b)``, ``-expm1(-b)``."""
    if code == _TANH:
        return math.tanh(b)
    if code == _EXP:
        return -math.expm1(-b)
    return b / (1.0 + b)


@_jit
def _rhs_libm(x, y, th, ref, j, V, d, kt, c1, c2, cw, printed):
    """Kinematics (1) under law (15) at reference row ``j``, every function by libm (``_control_core`` verbatim).

    Returns ``(x', y', theta', |x_e|, |y_e|, |theta_e|)``.
    """
    xr, yr, thr = ref[j, 0], ref[j, 1], ref[j, 2]
    vxr, vyr, wr = ref[j, 5], ref[j, 6], ref[j, 7]
    c = math.cos(th)
    s = math.sin(th)
    dx = xr - x
    dy = yr - y
    xe = c * dx + s * dy
    ye = -s * dx + c * dy
    te = thr - th
    cte = math.cos(te)
    sinc = math.sin(te) / te if te != 0.0 else 1.0
    ax = vxr * cte
    ay = vyr * cte
    wB = wr + kt * (vxr * ye - vyr * xe) * sinc
    dwB = d * wB if printed else d * abs(wB)
    vx = ax + _eta_libm(c1, abs(xe)) * (_sgn(xe) * (V - abs(ay) - dwB) - ax)
    vy = ay + _eta_libm(c2, abs(ye)) * (_sgn(ye) * (V - abs(vx) - dwB) - ay)
    dP = _sgn(te) * (V - abs(vx) - abs(vy)) / d - wB
    om = wB + _eta_libm(cw, abs(te)) * dP
    return c * vx - s * vy, s * vx + c * vy, om, abs(xe), abs(ye), abs(te)


# --- the fast lanes ------------------------------------------------------------------------------------

#: Robots per group: one group's work array is a flat float64 array of ``_NROW * G`` entries, row ``r`` of
#: robot ``g`` at ``r * G + g``; the lane loop over ``g`` compiles to SIMD instructions.
G = 16
(_X, _Y, _TH, _XN, _YN, _THN, _KX, _KY, _KT, _SX, _SY, _ST, _THA, _CA, _SA,
 _A1, _E1, _A2, _E2, _A3, _E3, _B1, _B2, _B3, _BAD, _KTV, _VV, _DD, _KINK, _NREF,
 _S1, _S2, _S3, _S4, _S5, _S6, _S7) = range(37)  # fmt: skip
_NROW = 37

#: Default ``kink_tol`` of :func:`simulate_fast`: a kink counts only where the quantity changes sign between
#: values beyond this size.  Converged robots sit on the kinks (x_e = y_e = theta_e = 0) and their RK4 stages
#: straddle them at every step with deviations of order dt^2; refining those would cost much and gain little.
KINK_TOL = 1e-6


@nb.njit(cache=True, error_model="numpy", boundscheck=False, inline="always")
def _eta_lane(code, b, a, ea):
    """``(eta(b), needs_libm)`` from the anchor ``(a, eta(a))``: series for ``b <= SMALL``, else addition theorem."""
    if code == _RATIONAL:
        return b / (1.0 + b), False
    p = b - a
    if code == _TANH:
        es = _tanh_small(b)
        tp = _tanh_small(p)
        el = (ea + tp) / (1.0 + ea * tp)
    else:
        es = _em1_small(b)
        el = ea + _em1_small(p) * (1.0 - ea)
    small = b <= SMALL
    return (es if small else el), ((not small) and abs(p) > SMALL)


@nb.njit(cache=True, error_model="numpy", boundscheck=False, inline="always")
def _sign_change(W, k, q, tol):
    """True when ``q`` has the opposite sign (beyond ``tol``) of the first such value this step, kept in ``W[k]``."""
    s = 1.0 if q > tol else (-1.0 if q < -tol else 0.0)
    S = W[k]
    W[k] = S if S != 0.0 else s
    return S * s < 0.0


@nb.njit(cache=True, error_model="numpy", boundscheck=False, inline="always")
def _stage(W, g, cst, wgt, xr, yr, thr, cr, sr, vxr, vyr, wr, c1, c2, cw, printed, tol):
    """One RK4 stage of lane ``g``: pose ``P + cst K``, law (15), kinematics (1); ``K`` <- f, ``S`` += wgt f."""
    x = W[_X * G + g] + cst * W[_KX * G + g]
    y = W[_Y * G + g] + cst * W[_KY * G + g]
    th = W[_TH * G + g] + cst * W[_KT * G + g]
    # cos/sin(theta) by angle addition from the anchor
    ca = W[_CA * G + g]
    sa = W[_SA * G + g]
    p = th - W[_THA * G + g]
    p2 = p * p
    sp = p + p * _sin_q(p2)
    cm = _cos_m1(p2)
    c = ca + (ca * cm - sa * sp)
    s = sa + (sa * cm + ca * sp)
    bad = abs(p) > SMALL
    # errors (6)
    dx = xr - x
    dy = yr - y
    xe = c * dx + s * dy
    ye = -s * dx + c * dy
    te = thr - th
    # cos(theta_e), sinc(theta_e): series when small, else angle addition from theta_r and theta
    t2 = te * te
    small = abs(te) <= SMALL
    cte_s = 1.0 + _cos_m1(t2)
    sinc_s = 1.0 + _sin_q(t2)
    cte_l = cr * c + sr * s
    sinc_l = (sr * c - cr * s) / te
    cte = cte_s if small else cte_l
    sinc = sinc_s if small else sinc_l
    # law (15), as omniproof.model.controller._control_core
    V = W[_VV * G + g]
    d = W[_DD * G + g]
    ax = vxr * cte
    ay = vyr * cte
    wB = wr + W[_KTV * G + g] * (vxr * ye - vyr * xe) * sinc
    dwB = d * wB if printed else d * abs(wB)
    b1 = abs(xe)
    b2 = abs(ye)
    b3 = abs(te)
    e1, f1 = _eta_lane(c1, b1, W[_A1 * G + g], W[_E1 * G + g])
    vx = ax + e1 * (_sgn(xe) * (V - abs(ay) - dwB) - ax)
    e2, f2 = _eta_lane(c2, b2, W[_A2 * G + g], W[_E2 * G + g])
    vy = ay + e2 * (_sgn(ye) * (V - abs(vx) - dwB) - ay)
    e3, f3 = _eta_lane(cw, b3, W[_A3 * G + g], W[_E3 * G + g])
    dP = _sgn(te) * (V - abs(vx) - abs(vy)) / d - wB
    om = wB + e3 * dP
    # kinematics (1)
    fx = c * vx - s * vy
    fy = s * vx + c * vy
    W[_KX * G + g] = fx
    W[_KY * G + g] = fy
    W[_KT * G + g] = om
    W[_SX * G + g] = W[_SX * G + g] + wgt * fx
    W[_SY * G + g] = W[_SY * G + g] + wgt * fy
    W[_ST * G + g] = W[_ST * G + g] + wgt * om
    W[_B1 * G + g] = b1
    W[_B2 * G + g] = b2
    W[_B3 * G + g] = b3
    W[_BAD * G + g] = 1.0 if (bad or f1 or f2 or f3) else W[_BAD * G + g]
    # kinks of the law (|.|, sign): a sign change of x_e, y_e, theta_e, omega_B (derived), a_y, v_x or v_y
    k1 = _sign_change(W, _S1 * G + g, xe, tol)
    k2 = _sign_change(W, _S2 * G + g, ye, tol)
    k3 = _sign_change(W, _S3 * G + g, te, tol)
    k4 = _sign_change(W, _S4 * G + g, 0.0 if printed else wB, tol)
    k5 = _sign_change(W, _S5 * G + g, ay, tol)
    k6 = _sign_change(W, _S6 * G + g, vx, tol)
    k7 = _sign_change(W, _S7 * G + g, vy, tol)
    W[_KINK * G + g] = 1.0 if (k1 or k2 or k3 or k4 or k5 or k6 or k7) else W[_KINK * G + g]


@_jit
def _step_libm(W, g, ref, j, h, m, stride, c1, c2, cw, printed):
    """``m`` RK4 substeps of ``h/m`` for lane ``g`` by :func:`_rhs_libm`; new pose to ``XN``, last |errors| to ``B``.

    Substep ``k`` uses the reference rows ``j + 2 k stride + (0, stride, 2 stride)``.
    """
    x = W[_X * G + g]
    y = W[_Y * G + g]
    th = W[_TH * G + g]
    V = W[_VV * G + g]
    d = W[_DD * G + g]
    kt = W[_KTV * G + g]
    hs = h / m
    h2 = 0.5 * hs
    h6 = hs / 6.0
    b1 = b2 = b3 = 0.0
    for k in range(m):
        jk = j + 2 * k * stride
        k1x, k1y, k1t, _, _, _ = _rhs_libm(x, y, th, ref, jk, V, d, kt, c1, c2, cw, printed)
        k2x, k2y, k2t, _, _, _ = _rhs_libm(
            x + h2 * k1x, y + h2 * k1y, th + h2 * k1t, ref, jk + stride, V, d, kt, c1, c2, cw, printed
        )
        k3x, k3y, k3t, _, _, _ = _rhs_libm(
            x + h2 * k2x, y + h2 * k2y, th + h2 * k2t, ref, jk + stride, V, d, kt, c1, c2, cw, printed
        )
        k4x, k4y, k4t, b1, b2, b3 = _rhs_libm(
            x + hs * k3x, y + hs * k3y, th + hs * k3t, ref, jk + 2 * stride, V, d, kt, c1, c2, cw, printed
        )
        x = x + h6 * (((0.0 + k1x) + 2.0 * k2x) + 2.0 * k3x + k4x)
        y = y + h6 * (((0.0 + k1y) + 2.0 * k2y) + 2.0 * k3y + k4y)
        th = th + h6 * (((0.0 + k1t) + 2.0 * k2t) + 2.0 * k3t + k4t)
    W[_XN * G + g] = x
    W[_YN * G + g] = y
    W[_THN * G + g] = th
    W[_B1 * G + g] = b1
    W[_B2 * G + g] = b2
    W[_B3 * G + g] = b3


@_jit
def _reanchor(code, b, a, ea):
    """New eta anchor ``(b, eta(b))`` by libm when ``b`` left the half-width window around ``a``."""
    if code != _RATIONAL and b > 0.5 * SMALL and abs(b - a) > 0.5 * SMALL:
        return b, _eta_libm(code, b)
    return a, ea


@_jit
def _group_steps(W, ref, h, M, tol, n0, n1, c1, c2, cw, printed, rec, out, k0, i0, n_robots):
    """Advance one group of ``G`` robots (work array ``W``) from step ``n0`` to ``n1``.

    ``ref`` has rows every ``h / (2 M)``; a step that crosses a kink is redone by ``M`` substeps when ``M > 1``.
    """
    h2 = 0.5 * h
    h6 = h / 6.0
    for n in range(n0, n1):
        j = 2 * M * n
        for g in range(G):
            W[_KINK * G + g] = 0.0
            W[_S1 * G + g] = 0.0
            W[_S2 * G + g] = 0.0
            W[_S3 * G + g] = 0.0
            W[_S4 * G + g] = 0.0
            W[_S5 * G + g] = 0.0
            W[_S6 * G + g] = 0.0
            W[_S7 * G + g] = 0.0
            W[_KX * G + g] = 0.0
            W[_KY * G + g] = 0.0
            W[_KT * G + g] = 0.0
            W[_SX * G + g] = 0.0
            W[_SY * G + g] = 0.0
            W[_ST * G + g] = 0.0
            W[_BAD * G + g] = 0.0
        for st in range(4):
            jj = j if st == 0 else (j + 2 * M if st == 3 else j + M)
            cst = 0.0 if st == 0 else (h if st == 3 else h2)
            wgt = 1.0 if (st == 0 or st == 3) else 2.0
            xr = ref[jj, 0]
            yr = ref[jj, 1]
            thr = ref[jj, 2]
            cr = ref[jj, 3]
            sr = ref[jj, 4]
            vxr = ref[jj, 5]
            vyr = ref[jj, 6]
            wr = ref[jj, 7]
            for g in range(G):
                _stage(W, g, cst, wgt, xr, yr, thr, cr, sr, vxr, vyr, wr, c1, c2, cw, printed, tol)
        for g in range(G):
            W[_XN * G + g] = W[_X * G + g] + h6 * W[_SX * G + g]
            W[_YN * G + g] = W[_Y * G + g] + h6 * W[_SY * G + g]
            W[_THN * G + g] = W[_TH * G + g] + h6 * W[_ST * G + g]
        # scalar pass: redo flagged lanes by libm, accept the step, renew anchors (rarely libm), record
        m = n + 1 - n0
        record = m % rec == 0
        for g in range(G):
            if M > 1 and W[_KINK * G + g] != 0.0:
                _step_libm(W, g, ref, j, h, M, 1, c1, c2, cw, printed)
                W[_NREF * G + g] += 1.0
            elif W[_BAD * G + g] != 0.0:
                _step_libm(W, g, ref, j, h, 1, M, c1, c2, cw, printed)
            th = W[_THN * G + g]
            W[_X * G + g] = W[_XN * G + g]
            W[_Y * G + g] = W[_YN * G + g]
            W[_TH * G + g] = th
            if not abs(th - W[_THA * G + g]) <= 0.5 * SMALL:
                W[_THA * G + g] = th
                W[_CA * G + g] = math.cos(th)
                W[_SA * G + g] = math.sin(th)
            W[_A1 * G + g], W[_E1 * G + g] = _reanchor(c1, W[_B1 * G + g], W[_A1 * G + g], W[_E1 * G + g])
            W[_A2 * G + g], W[_E2 * G + g] = _reanchor(c2, W[_B2 * G + g], W[_A2 * G + g], W[_E2 * G + g])
            W[_A3 * G + g], W[_E3 * G + g] = _reanchor(cw, W[_B3 * G + g], W[_A3 * G + g], W[_E3 * G + g])
            if record and i0 + g < n_robots:
                kk = k0 + m // rec
                out[kk, 0, i0 + g] = W[_X * G + g]
                out[kk, 1, i0 + g] = W[_Y * G + g]
                out[kk, 2, i0 + g] = th


@nb.njit(parallel=True, cache=True, error_model="numpy", boundscheck=False)
def _kernel(WS, ref, h, M, tol, n0, n1, c1, c2, cw, printed, rec, out, k0, n_robots):
    """Advance every group (rows of ``WS``) from step ``n0`` to ``n1``, groups in parallel."""
    for grp in nb.prange(WS.shape[0]):
        _group_steps(WS[grp], ref, h, M, tol, n0, n1, c1, c2, cw, printed, rec, out, k0, grp * G, n_robots)


@_jit
def _rhs_lanes(WS, refs, c1, c2, cw, printed):
    """One stage with ``cst = 0`` for every lane of every group, lane ``i`` using reference row ``i`` (tests)."""
    n = WS.shape[0] * G
    out = np.empty((n, 4))
    for grp in range(WS.shape[0]):
        W = WS[grp]
        for g in range(G):
            i = grp * G + g
            W[_KX * G + g] = 0.0
            W[_KY * G + g] = 0.0
            W[_KT * G + g] = 0.0
            W[_SX * G + g] = 0.0
            W[_SY * G + g] = 0.0
            W[_ST * G + g] = 0.0
            W[_BAD * G + g] = 0.0
            _stage(W, g, 0.0, 1.0, refs[i, 0], refs[i, 1], refs[i, 2], refs[i, 3], refs[i, 4], refs[i, 5],
                   refs[i, 6], refs[i, 7], c1, c2, cw, printed, KINK_TOL)  # fmt: skip
            out[i, 0] = W[_KX * G + g]
            out[i, 1] = W[_KY * G + g]
            out[i, 2] = W[_KT * G + g]
            out[i, 3] = W[_BAD * G + g]
    return out


@_jit
def _rhs_libm_batch(x, y, th, refs, V, d, kt, c1, c2, cw, printed):
    """:func:`_rhs_libm` for every robot, robot ``i`` using reference row ``i`` (tests)."""
    n = x.size
    out = np.empty((n, 3))
    for i in range(n):
        r = _rhs_libm(x[i], y[i], th[i], refs, i, V[i], d[i], kt[i], c1, c2, cw, printed)
        out[i, 0] = r[0]
        out[i, 1] = r[1]
        out[i, 2] = r[2]
    return out


# --- Python API -------------------------------------------------------------------------------------------


def _shared_reference(reference: SinusoidReference) -> SinusoidReference:
    if not isinstance(reference, SinusoidReference):
        raise ValueError(f"reference must be a SinusoidReference; got {type(reference).__name__}")
    if reference.n_robots != 1:
        raise ValueError(
            "reference must be shared by all robots (n_robots = 1) for the fast kernel; "
            f"got n_robots = {reference.n_robots}"
        )
    return reference


def reference_table(reference: SinusoidReference, times: np.ndarray) -> np.ndarray:
    """Rows ``(x_r, y_r, theta_r, cos theta_r, sin theta_r, v_xr, v_yr, omega_r)`` of a shared reference (eq. 4).

    Parameters
    ----------
    reference : SinusoidReference
        One reference shared by all robots (``n_robots == 1``).
    times : numpy.ndarray
        Evaluation times, shape ``(m,)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(m, 8)``, C-contiguous.
    """
    reference = _shared_reference(reference)
    times = check_finite_array("times", times).ravel()
    r = reference.evaluate(times)
    thr = r.theta_r[:, 0]
    cols = [r.x_r[:, 0], r.y_r[:, 0], thr, np.cos(thr), np.sin(thr), r.v_xr[:, 0], r.v_yr[:, 0], r.omega_r[:, 0]]
    return np.ascontiguousarray(np.stack(cols, axis=1))


def _eta_codes(eta, eta1, eta2, eta3, variant: str) -> tuple[int, int, int, str]:
    names = []
    for name, val in (("eta1", eta1), ("eta2", eta2), ("eta3", eta3)):
        v = eta if val is None else val
        if not isinstance(v, str) or v not in ETA_CODES:
            raise ValueError(f"{name} must be one of {', '.join(map(repr, ETA_CODES))} for the fast kernel; got {v!r}")
        names.append(v)
    c1, c2, c3 = (ETA_CODES[v] for v in names)
    label = names[0] if len(set(names)) == 1 else "/".join(names)
    # omega uses eta_3(|theta_e|) (derived) or eta_2(|theta_e|) (printed eq. 15)
    return c1, c2, (c2 if variant == "printed" else c3), label


def _work_arrays(pose: np.ndarray, V: np.ndarray, d: np.ndarray, kt: np.ndarray) -> np.ndarray:
    """Group work arrays ``(n_groups, _NROW * G)`` for poses ``(n, 3)`` (padding lanes copy the last robot)."""
    n = pose.shape[0]
    ng = -(-n // G)
    pad = np.concatenate([np.arange(n), np.full(ng * G - n, n - 1)])
    WS = np.zeros((ng, _NROW, G))
    for row, vals in ((_X, pose[:, 0]), (_Y, pose[:, 1]), (_TH, pose[:, 2]), (_KTV, kt), (_VV, V), (_DD, d)):
        WS[:, row, :] = vals[pad].reshape(ng, G)
    WS[:, _THA, :] = np.inf  # no theta anchor yet: the first step of every robot runs by libm
    WS[:, (_A1, _A2, _A3), :] = _NO_ANCHOR
    return WS.reshape(ng, _NROW * G)


def _eta_numpy(code: int, b: np.ndarray) -> np.ndarray:
    return ETAS[next(k for k, v in ETA_CODES.items() if v == code)](b)


def _per_robot(name: str, value, n: int) -> np.ndarray:
    """:func:`omniproof.model.references.per_robot` as a C-contiguous float array of shape ``(n,)``."""
    return np.ascontiguousarray(per_robot(name, value, n), dtype=float)


def rhs_fast(
    pose: np.ndarray,
    ref_rows: np.ndarray,
    *,
    V,
    d,
    kt,
    eta: str = "tanh",
    eta1: str | None = None,
    eta2: str | None = None,
    eta3: str | None = None,
    variant: str = "derived",
    anchors: np.ndarray | None = None,
    libm: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Right-hand side ``(x', y', theta')`` of kinematics (1) under law (15) as the fast kernel evaluates it.

    Parameters
    ----------
    pose : numpy.ndarray
        Shape ``(n, 3)``: ``(x, y, theta)`` per robot.
    ref_rows : numpy.ndarray
        Shape ``(n, 8)``: rows of :func:`reference_table`, robot ``i`` uses row ``i``.
    V, d, kt, eta, eta1, eta2, eta3, variant
        As in :func:`omniproof.simulation.closed_loop.simulate` (scalars or one value per robot).
    anchors : numpy.ndarray, optional
        Shape ``(n, 9)``: ``(theta_a, cos theta_a, sin theta_a, a_1, eta_1(a_1), a_2, eta_2(a_2), a_3, eta(a_3))``,
        the anchors the lanes expand around (default: at ``theta`` and at the current ``|x_e|, |y_e|, |theta_e|``,
        computed by numpy, as right after the kernel renews them).
    libm : bool
        Evaluate with the scalar libm path (the one used for a robot's first step and flagged steps).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Derivatives ``(n, 3)`` and, per robot, True where the lanes flagged the anchors as too far (the
        kernel then redoes that step by libm); all False for ``libm=True``.
    """
    p = check_finite_array("pose", pose).reshape(-1, 3)
    n = p.shape[0]
    rows = np.ascontiguousarray(np.asarray(ref_rows, dtype=float).reshape(n, 8))
    variant = check_choice("variant", variant, VARIANTS)
    c1, c2, cw, _ = _eta_codes(eta, eta1, eta2, eta3, variant)
    Vv, dv, ktv = (_per_robot(k, v, n) for k, v in (("V", V), ("d", d), ("kt", kt)))
    printed = variant == "printed"
    if libm:
        x, y, th = (np.ascontiguousarray(p[:, k]) for k in range(3))
        return _rhs_libm_batch(x, y, th, rows, Vv, dv, ktv, c1, c2, cw, printed), np.zeros(n, dtype=bool)
    WS = _work_arrays(p, Vv, dv, ktv)
    ng = WS.shape[0]
    W3 = WS.reshape(ng, _NROW, G)
    if anchors is None:  # the anchors right after a renewal: at theta and at |x_e|, |y_e|, |theta_e| themselves
        c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
        dx, dy = rows[:, 0] - p[:, 0], rows[:, 1] - p[:, 1]
        b = np.abs([c * dx + s * dy, -s * dx + c * dy, rows[:, 2] - p[:, 2]])
        e = [_eta_numpy(code, b[k]) for k, code in enumerate((c1, c2, cw))]
        anchors = np.column_stack([p[:, 2], c, s, b[0], e[0], b[1], e[1], b[2], e[2]])
    an = np.asarray(anchors, dtype=float).reshape(n, 9)
    pad = np.concatenate([np.arange(n), np.full(ng * G - n, n - 1)])
    for k, row in enumerate((_THA, _CA, _SA, _A1, _E1, _A2, _E2, _A3, _E3)):
        W3[:, row, :] = an[pad, k].reshape(ng, G)
    rows_pad = np.ascontiguousarray(rows[pad])
    out = _rhs_lanes(WS, rows_pad, c1, c2, cw, printed)[:n]
    return out[:, :3], out[:, 3] != 0.0


@dataclass(frozen=True)
class FastTrajectory:
    """Poses of a batch of robots from :func:`simulate_fast`, recorded every ``record_every`` RK4 steps.

    Attributes
    ----------
    t : numpy.ndarray
        Record times, shape ``(M,)`` (``t[0] = 0``, ``t[-1] = T``).
    x, y, theta : numpy.ndarray
        Poses, shape ``(M, N)``.
    dt, T : float
        RK4 step and horizon.
    n_steps, record_every : int
        RK4 steps per robot; record interval in steps.
    eta, variant : str
        The law simulated.
    seconds : float
        Wall-clock seconds of the run (reference table and set-up included, JIT compilation excluded
        when :func:`warm_up` ran before).
    threads : int
        numba threads used (the results do not depend on it).
    refine : int
        Substeps of a step that crosses a kink of the law (1: plain RK4).
    refined_fraction : float
        Fraction of robot-steps that were refined.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    dt: float
    T: float
    n_steps: int
    record_every: int
    eta: str
    variant: str
    seconds: float
    threads: int
    refine: int
    refined_fraction: float

    @property
    def n_robots(self) -> int:
        """Number of robots N."""
        return int(self.x.shape[1])

    @property
    def pose(self) -> np.ndarray:
        """Recorded poses stacked as ``(M, 3, N)`` (as :attr:`omniproof.simulation.closed_loop.SimResult.pose`)."""
        return np.stack([self.x, self.y, self.theta], axis=1)


def simulate_fast(
    reference: SinusoidReference,
    pose0,
    *,
    V,
    d,
    kt,
    eta: str = "tanh",
    eta1: str | None = None,
    eta2: str | None = None,
    eta3: str | None = None,
    variant: str = "derived",
    dt: float = 1e-3,
    T: float = 60.0,
    record_every: int | None = 10,
    refine: int = 1,
    kink_tol: float = KINK_TOL,
    block: int = 256,
    threads: int | None = None,
) -> FastTrajectory:
    """Integrate kinematics (1) under law (15) with classical RK4 for N robots sharing one reference.

    With ``refine = 1`` (default) this is the same closed loop and the same RK4 as
    :func:`omniproof.simulation.closed_loop.simulate` (results agree to rounding, about 1e-14 over a trajectory),
    evaluated by the fast kernel of this module.

    With ``refine = M > 1``, a step in which the sign of any of ``x_e, y_e, theta_e``, ``omega_B`` (derived
    law), ``v_yr cos(theta_e)``, ``v_x``, ``v_y`` differs between its four RK4 stages is redone by ``M`` RK4
    substeps of ``dt/M``.  Those are the kinks of law (15) (``|.|`` and ``sign``), where RK4 drops to a
    local error of order ``dt^2``; the substeps cut that error by about ``M^2``, so a larger ``dt`` reaches
    the accuracy of plain RK4 at a small one (``omniproof bench``).  Only the robot-steps that cross a
    kink (well below 1%) pay for it.

    Parameters
    ----------
    reference : SinusoidReference
        One reference shared by all robots (``n_robots == 1``), e.g. :func:`omniproof.model.references.sec4_reference`;
        its load ``(|v_xr| + |v_yr| + d|omega_r|)/V`` must stay below 1 (eq. 5; checked as in
        :func:`omniproof.simulation.closed_loop.simulate` without ``eps``).
    pose0 : array_like
        Initial pose ``(x, y, theta)``: shape ``(3,)`` (shared) or ``(N, 3)``.
    V, d, kt : float or array of shape (N,)
        Wheel-speed limit, lever arm and k_t, all > 0.
    eta, eta1, eta2, eta3 : str
        ``"tanh"``, ``"rational"`` or ``"exp"`` (:mod:`omniproof.model.eta`).
    variant : {"derived", "printed"}
        The law as derived or eq. (15) as printed.
    dt, T : float
        RK4 step and horizon; ``T/dt`` must be an integer.
    record_every : int or None
        Record every this many steps (``T/dt`` must be a multiple); None records only 0 and T.
    refine : int
        Substeps for a step that crosses a kink (>= 1; 1 is plain RK4).
    kink_tol : float
        A sign change counts as a kink crossing only between values beyond ``kink_tol`` in size (the errors
        near convergence straddle 0 within the RK4 stages at every step; see :data:`KINK_TOL`).
    block : int
        Steps per time block (the reference table of a block stays in cache; results do not depend on it).
    threads : int, optional
        numba threads (default: all).

    Returns
    -------
    FastTrajectory
    """
    t_start = time.perf_counter()
    reference = _shared_reference(reference)
    variant = check_choice("variant", variant, VARIANTS)
    c1, c2, cw, label = _eta_codes(eta, eta1, eta2, eta3, variant)
    dt, T = check_positive("dt", dt), check_positive("T", T)
    n_steps = _check_steps(T, dt)
    record_every = _check_record_every(record_every, n_steps)
    if n_steps % record_every:
        raise ValueError(f"record_every must divide T/dt = {n_steps}; got {record_every}")
    p0 = _check_pose0(pose0)
    n = max(p0.shape[0], np.size(V), np.size(d), np.size(kt))
    if p0.shape[0] not in (1, n):
        raise ValueError(f"pose0 must have one row or N = {n} rows; got {p0.shape[0]}")
    pose = np.ascontiguousarray(np.broadcast_to(p0, (n, 3)), dtype=float)
    Vv, dv, ktv = (_per_robot(k, v, n) for k, v in (("V", V), ("d", d), ("kt", kt)))
    # the law needs the reference inside the octahedron (eq. 5 with eps -> 0), as simulation.simulate checks
    _require_reference(reference, Vv, dv, None, dt, n_steps)
    if threads is not None and (isinstance(threads, bool) or not 1 <= int(threads) <= nb.config.NUMBA_NUM_THREADS):
        raise ValueError(f"threads must be an integer in [1, {nb.config.NUMBA_NUM_THREADS}]; got {threads!r}")
    if isinstance(refine, bool) or not isinstance(refine, (int, np.integer)) or not 1 <= refine <= 1024:
        raise ValueError(f"refine must be an integer in [1, 1024]; got {refine!r}")
    M = int(refine)
    tol = float(kink_tol)
    if not tol >= 0.0:  # also rejects nan; inf means: never refine
        raise ValueError(f"kink_tol must be >= 0 (allowed range: 0 <= kink_tol <= inf); got {kink_tol!r}")
    block = max(record_every, (max(1, int(block)) // record_every) * record_every)

    table = reference_table(reference, np.arange(2 * M * n_steps + 1) * (0.5 * dt / M))
    WS = _work_arrays(pose, Vv, dv, ktv)
    m = n_steps // record_every + 1
    out = np.empty((m, 3, n))
    out[0] = pose.T
    old = nb.get_num_threads()
    used = old if threads is None else int(threads)
    nb.set_num_threads(used)
    try:
        k0 = 0
        for n0 in range(0, n_steps, block):
            n1 = min(n_steps, n0 + block)
            _kernel(WS, table, dt, M, tol, n0, n1, c1, c2, cw, variant == "printed", record_every, out, k0, n)
            k0 += (n1 - n0) // record_every
    finally:
        nb.set_num_threads(old)
    seconds = time.perf_counter() - t_start
    t = np.arange(m) * (record_every * dt)
    refined = float(WS.reshape(-1, _NROW, G)[:, _NREF, :].ravel()[:n].sum()) / (n * n_steps)
    return FastTrajectory(
        t, out[:, 0], out[:, 1], out[:, 2], dt, T, n_steps, record_every, label, variant, seconds, used, M, refined
    )


def warm_up() -> float:
    """Compile (or load from numba's on-disk cache) every kernel; returns the seconds it took."""
    t0 = time.perf_counter()
    ref = sec4_reference()
    for variant in VARIANTS:
        simulate_fast(
            ref, (-0.5, 0.2, 0.0), V=2.0, d=0.7, kt=1.6e-4, variant=variant, dt=1e-3, T=2e-3, record_every=1, refine=2
        )
        rows = reference_table(ref, np.zeros(1))
        for libm in (False, True):
            rhs_fast(np.array([[-0.5, 0.2, 0.0]]), rows, V=2.0, d=0.7, kt=1.6e-4, variant=variant, libm=libm)
    return time.perf_counter() - t0
