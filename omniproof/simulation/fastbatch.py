"""Fast batch RK4 of the closed loop with a reference per robot and every per-step statistic (eq. 1-15).

The same closed loop as :func:`omniproof.simulation.closed_loop.simulate`, compiled: kinematics (1), a
sum-of-sinusoids reference per robot (eq. 4, :class:`omniproof.model.references.SinusoidReference`), the
errors (6), the law (15) (``"derived"`` or ``"printed"``) with any of the shipped eta
(``"tanh"``, ``"rational"``, ``"exp"``) in each slot, per robot, and classical RK4 with step ``dt``.
V, d and k_t are per robot (eps, alpha and mu enter through k_t and the drawn reference).

At every step ``t_k = k dt`` (stage 1 of RK4, and the end state at T) it tracks, per robot, exactly the
statistics the numpy simulator tracks, from the same formulas in the same floating-point order: the load
``(|v_x| + |v_y| + d|omega|)/V`` of eq. (3) and its time, the largest wheel speed of eq. (2), the largest
increase of V (eq. 10) between consecutive steps, the smallest gains k_x, k_y, k_theta, the largest load of
B (eq. 11) and the last step whose error exceeded ``tol``.  Records (every ``record_every`` steps, and T)
hold the same 22 fields as :class:`~omniproof.simulation.closed_loop.SimResult` does, from the same stage.

How it is fast (see :mod:`omniproof.simulation.fastsim` for the method, whose helpers it shares): robots in
groups of ``G = 16`` SIMD lanes, no libm call in the lanes (anchored addition theorems and Taylor series for
cos/sin of theta, theta_e, theta_r and for eta), a scalar libm pass only for the rare step whose anchors are
too far (the first step of every robot).  The reference of each lane is advanced on the half-step grid
``j dt/2`` by rotating the phasors ``(sin, cos)(w t + p)`` of its terms by ``w dt/2`` and re-seeding them by
libm every :data:`RESEED` points, exactly as :class:`omniproof.model.references.ReferenceStepper` does.
A group holds robots of one eta combination (its codes are per group, uniform across its lanes).

A wheel layout (:class:`omniproof.OmniBase`, up to :data:`NWMAX` wheels) runs the construction of Sec. 3.2
on its polytope ``P = {u : |a_i . u| <= V_i}`` by ray casting, exactly as
:func:`omniproof.model.raycast._base_core` does, with its loads ``max_i |a_i . u| / V_i`` and rim speeds.

Compilation: one specialisation of each function, cached on disk (``cache=True``; about a minute cold on this
machine, then well under a second).  numba keys a cache by the file of the cached function only: the series
helpers inlined from :mod:`omniproof.simulation.fastsim` are not tracked, so after editing them delete
``omniproof/simulation/__pycache__/*.nb[ic]``.

Agreement with the numpy simulator: to rounding (about 1e-14 in the pose over a 60 s trajectory; tests
``tests/test_fastbatch.py`` pin trajectories, per-robot statistics and campaign statistics case by case).
Results do not depend on thread count, block size or the order and grouping of robots (bit-identical).
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Sequence

import numba as nb
import numpy as np

from ..model.controller import VARIANTS
from ..model.references import SinusoidReference, per_robot
from ..util.progress import progress, progress_enabled
from ..util.validate import check_choice, check_positive
from .closed_loop import SimResult, _check_pose0, _check_record_every, _check_steps, _n_robots, _require_reference
from .fastsim import ETA_CODES, SMALL, _cos_m1, _em1_small, _eta_libm, _reanchor, _sgn, _sin_q, _tanh_small

__all__ = ["G", "KMAX", "NWMAX", "RESEED", "REC_FIELDS", "TRIG", "base_rows", "fast_etas", "simulate_batch", "warm_up"]

#: Robots per group (SIMD lanes).
G = 16
#: The phasors are recomputed by libm every this many half-steps (as ReferenceStepper's ``reseed_every``).
RESEED = 256
#: Window of the theta, theta_e and theta_r series (sin to p^13, cos to p^12: below 1e-19 relative at 0.25);
#: an anchor is renewed by libm when the argument moved more than half of it.
TRIG = 0.25
#: Sinusoid terms per coordinate a lane holds (fewer are padded with zero terms, which change no value).
KMAX = 3
#: Recorded fields, in the order of :class:`~omniproof.simulation.closed_loop.SimResult` (wheel speeds follow).
REC_FIELDS = (
    "x y theta x_r y_r theta_r v_xr v_yr omega_r x_e y_e theta_e vx vy omega load lyapunov kx ky k_theta omega_B load_B"
).split()

_TANH, _RATIONAL, _EXP = ETA_CODES["tanh"], ETA_CODES["rational"], ETA_CODES["exp"]
_jit = nb.njit(cache=True, error_model="numpy", boundscheck=False)
#: One kernel run at a time per process: numba's default threading layer is not thread-safe, and a Dask
#: worker with several threads would call it concurrently (run one thread per worker to use every core).
_KERNEL_LOCK = threading.Lock()
_inl = nb.njit(cache=True, error_model="numpy", boundscheck=False, inline="always")

# --- rows of a group's flat work array W (row r of lane g at r * G + g) --------------------------------
(_X, _Y, _TH, _XN, _YN, _THN, _KX, _KY, _KT, _SX, _SY, _ST, _THA, _CA, _SA,
 _A1, _E1, _A2, _E2, _A3, _E3, _A4, _E4, _B1, _B2, _B3, _BAD, _KTV, _VV, _DD,
 _R0, _RH, _R1,  # reference blocks of 8 rows each: x_r, y_r, theta_r, cos, sin, v_xr, v_yr, omega_r
 ) = (*range(30), 30, 38, 46)  # fmt: skip
_RTA, _RCA, _RSA = 54, 55, 56  # theta_r anchor: argument, cos, sin
# stage-1 values (the state at the step point): the 22 record fields less pose/reference, and the statistics
(_XE1, _YE1, _TE1, _VX1, _VY1, _OM1, _LOAD1, _LYAP1, _KX1, _KY1, _KTH1, _WB1, _LB1, _WH1, _ER1) = range(57, 72)
# running statistics
(_MLOAD, _MLOADT, _MWHEEL, _MDV, _PLYAP, _MKX, _MKY, _MKTH, _MLB, _LAST, _DIV, _NBAD) = range(72, 84)
_NBOUT, _OUTK, _OUTL = 84, 85, 86  # steps with load_B >= 1; the first stage (4 k + stage) with it, and its load_B
_NREC = len(REC_FIELDS)


# --- the reference of each lane ----------------------------------------------------------------------
# Term (q, k) (coordinate q of x_r, y_r, theta_r; term k < KMAX) of a lane lives in rows ``base + KMAX q + k``
# of seven blocks: sin and cos of ``w t + p`` (the phasor), cos and sin of ``w dt/2`` (the rotation),
# the amplitude a, a w, the frequency w and the phase p; then the offsets c_x, c_y, c_theta.
_PS, _PC, _PCR, _PSR, _PA, _PAW, _PW, _PP = (87 + 3 * KMAX * i for i in range(8))
_POFF = 87 + 24 * KMAX
_NROW = _POFF + 3


@_inl
def _ref_values(W, g, dst):
    """Pose, world rates and inputs (eq. 4) from the phasors, as ReferenceStepper.state: rows ``dst..dst+7``.

    cos/sin(theta_r) by angle addition from the lane's theta_r anchor; returns 1 when the anchor was more
    than ``TRIG/2`` away (the caller then renews it by libm and recomputes the inputs), else 0.
    """
    q0 = W[(_PA + 0) * G + g] * W[(_PS + 0) * G + g]
    q1 = W[(_PA + KMAX) * G + g] * W[(_PS + KMAX) * G + g]
    q2 = W[(_PA + 2 * KMAX) * G + g] * W[(_PS + 2 * KMAX) * G + g]
    d0 = W[(_PAW + 0) * G + g] * W[(_PC + 0) * G + g]
    d1 = W[(_PAW + KMAX) * G + g] * W[(_PC + KMAX) * G + g]
    d2 = W[(_PAW + 2 * KMAX) * G + g] * W[(_PC + 2 * KMAX) * G + g]
    for k in range(1, KMAX):
        q0 = q0 + W[(_PA + k) * G + g] * W[(_PS + k) * G + g]
        q1 = q1 + W[(_PA + KMAX + k) * G + g] * W[(_PS + KMAX + k) * G + g]
        q2 = q2 + W[(_PA + 2 * KMAX + k) * G + g] * W[(_PS + 2 * KMAX + k) * G + g]
        d0 = d0 + W[(_PAW + k) * G + g] * W[(_PC + k) * G + g]
        d1 = d1 + W[(_PAW + KMAX + k) * G + g] * W[(_PC + KMAX + k) * G + g]
        d2 = d2 + W[(_PAW + 2 * KMAX + k) * G + g] * W[(_PC + 2 * KMAX + k) * G + g]
    x = W[_POFF * G + g] + q0
    y = W[(_POFF + 1) * G + g] + q1
    th = W[(_POFF + 2) * G + g] + q2
    ca = W[_RCA * G + g]
    sa = W[_RSA * G + g]
    p = th - W[_RTA * G + g]
    p2 = p * p
    sp = p + p * _sin_q(p2)
    cm = _cos_m1(p2)
    ct = ca + (ca * cm - sa * sp)
    st = sa + (sa * cm + ca * sp)
    W[(dst + 0) * G + g] = x
    W[(dst + 1) * G + g] = y
    W[(dst + 2) * G + g] = th
    W[(dst + 3) * G + g] = ct
    W[(dst + 4) * G + g] = st
    W[(dst + 5) * G + g] = ct * d0 + st * d1
    W[(dst + 6) * G + g] = -st * d0 + ct * d1
    W[(dst + 7) * G + g] = d2
    return 0 if abs(p) <= 0.5 * TRIG else 1


@_jit
def _ref_fix(W, g, dst):
    """Renew the theta_r anchor at theta_r by libm and recompute cos, sin, v_xr, v_yr exactly."""
    th = W[(dst + 2) * G + g]
    ct = math.cos(th)
    st = math.sin(th)
    d0 = W[(_PAW + 0) * G + g] * W[(_PC + 0) * G + g]
    d1 = W[(_PAW + KMAX) * G + g] * W[(_PC + KMAX) * G + g]
    for k in range(1, KMAX):
        d0 = d0 + W[(_PAW + k) * G + g] * W[(_PC + k) * G + g]
        d1 = d1 + W[(_PAW + KMAX + k) * G + g] * W[(_PC + KMAX + k) * G + g]
    W[_RTA * G + g] = th
    W[_RCA * G + g] = ct
    W[_RSA * G + g] = st
    W[(dst + 3) * G + g] = ct
    W[(dst + 4) * G + g] = st
    W[(dst + 5) * G + g] = ct * d0 + st * d1
    W[(dst + 6) * G + g] = -st * d0 + ct * d1


@_jit
def _ref_advance(W, j, hr, dst):
    """Move every lane's phasors to the half-step ``j`` (rotation, or libm re-seed when ``j % RESEED == 0``)."""
    if j % RESEED == 0:
        t = j * hr
        for r in range(3 * KMAX):
            for g in range(G):
                a = W[(_PW + r) * G + g] * t + W[(_PP + r) * G + g]
                W[(_PS + r) * G + g] = math.sin(a)
                W[(_PC + r) * G + g] = math.cos(a)
    else:
        for r in range(3 * KMAX):
            for g in range(G):
                s = W[(_PS + r) * G + g]
                c = W[(_PC + r) * G + g]
                W[(_PS + r) * G + g] = s * W[(_PCR + r) * G + g] + c * W[(_PSR + r) * G + g]
                W[(_PC + r) * G + g] = c * W[(_PCR + r) * G + g] - s * W[(_PSR + r) * G + g]
    far = 0
    for g in range(G):
        far += _ref_values(W, g, dst)
    if far:
        for g in range(G):
            if not abs(W[(dst + 2) * G + g] - W[_RTA * G + g]) <= 0.5 * TRIG:
                _ref_fix(W, g, dst)


@_inl
def _fmax(a, b):
    """``max(a, b)`` as a select (the builtin is a call, which stops the loop vectorizer)."""
    return a if a >= b else b


@_inl
def _fmin(a, b):
    """``min(a, b)`` as a select."""
    return a if a <= b else b


@_inl
def _eta_lane(code, b, a, ea):
    """``(eta(b), needs_libm)`` as :func:`omniproof.simulation.fastsim._eta_lane`, without branches.

    Every candidate is computed and one is selected by ``code``: a branch on the (run-time, per group)
    code would keep the lane loop from vectorizing.
    """
    p = b - a
    tp = _tanh_small(p)
    rat = code == _RATIONAL
    # one division serves tanh's addition theorem (ea + tp)/(1 + ea tp) and the rational b/(1 + b)
    q = (b if rat else ea + tp) / ((1.0 + b) if rat else 1.0 + ea * tp)
    x_l = ea + _em1_small(p) * (1.0 - ea)
    small = b <= SMALL
    e_t = _tanh_small(b) if small else q
    e_x = _em1_small(b) if small else x_l
    e = q if rat else (e_t if code == _TANH else e_x)
    return e, (not rat) & (not small) & (abs(p) > SMALL)


# --- the law: lanes (anchored) and the scalar libm path --------------------------------------------------


@_inl
def _prefix(W, g, cst, rb):
    """Pose ``P + cst K`` of lane ``g``, cos/sin(theta) from the anchor, the errors (6), cos(theta_e), sinc."""
    x = W[_X * G + g] + cst * W[_KX * G + g]
    y = W[_Y * G + g] + cst * W[_KY * G + g]
    th = W[_TH * G + g] + cst * W[_KT * G + g]
    ca = W[_CA * G + g]
    sa = W[_SA * G + g]
    p = th - W[_THA * G + g]
    p2 = p * p
    sp = p + p * _sin_q(p2)
    cm = _cos_m1(p2)
    c = ca + (ca * cm - sa * sp)
    s = sa + (sa * cm + ca * sp)
    bad = abs(p) > TRIG
    xr = W[rb * G + g]
    yr = W[(rb + 1) * G + g]
    thr = W[(rb + 2) * G + g]
    cr = W[(rb + 3) * G + g]
    sr = W[(rb + 4) * G + g]
    dx = xr - x
    dy = yr - y
    xe = c * dx + s * dy
    ye = -s * dx + c * dy
    te = thr - th
    t2 = te * te
    small = abs(te) <= TRIG
    cte_s = 1.0 + _cos_m1(t2)
    sinc_s = 1.0 + _sin_q(t2)
    cte_l = cr * c + sr * s
    sinc_l = (sr * c - cr * s) / te
    cte = cte_s if small else cte_l
    sinc = sinc_s if small else sinc_l
    return c, s, xe, ye, te, cte, sinc, bad


@_inl
def _finish(W, g, c, s, vx, vy, om, wgt, b1, b2, b3, bad, f1, f2, f3, f4):
    """Kinematics (1): ``K`` <- f, ``S`` += wgt f; the |errors| for the anchors; the libm flag."""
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
    W[_BAD * G + g] = 1.0 if (bad | f1 | f2 | f3 | f4) else W[_BAD * G + g]


@_inl
def _law_lane(W, g, cst, wgt, rb, c1, c2, cw, c3, printed, first, flat):
    """One RK4 stage of lane ``g`` (the paper's robot, law (15)) at pose ``P + cst K``, reference rows ``rb``.

    With ``first`` (stage 1, the state at the step point) it also stores the stage-1 values and statistics.
    """
    c, s, xe, ye, te, cte, sinc, bad = _prefix(W, g, cst, rb)
    vxr = W[(rb + 5) * G + g]
    vyr = W[(rb + 6) * G + g]
    wr = W[(rb + 7) * G + g]
    V = W[_VV * G + g]
    d = W[_DD * G + g]
    kt = W[_KTV * G + g]
    ax = vxr * cte
    ay = vyr * cte
    wB = wr + kt * (vxr * ye - vyr * xe) * sinc
    dwB = d * wB if printed else d * abs(wB)
    b1 = abs(xe)
    b2 = abs(ye)
    b3 = abs(te)
    e1, f1 = _eta_lane(c1, b1, W[_A1 * G + g], W[_E1 * G + g])
    sx = e1 * (_sgn(xe) * (V - abs(ay) - dwB) - ax)
    vx = ax + sx
    e2, f2 = _eta_lane(c2, b2, W[_A2 * G + g], W[_E2 * G + g])
    sy = e2 * (_sgn(ye) * (V - abs(vx) - dwB) - ay)
    vy = ay + sy
    e3, f3 = _eta_lane(cw, b3, W[_A3 * G + g], W[_E3 * G + g])
    dP = _sgn(te) * (V - abs(vx) - abs(vy)) / d - wB
    sw = e3 * dP
    om = wB + sw
    lb = (abs(ax) + abs(ay) + d * abs(wB)) / V
    f4 = False
    if first:
        e4, f4 = _eta_lane(c3, b3, W[_A4 * G + g], W[_E4 * G + g])
        f4 = f4 & printed
        kth = e4 * dP if printed else (sw / te if te != 0.0 else 0.0)
        load = (abs(vx) + abs(vy) + d * abs(om)) / V
        dw = d * om
        wheel = _fmax(_fmax(abs(vx - vy - dw), abs(vx + vy + dw)), _fmax(abs(vx + vy - dw), abs(vx - vy + dw)))
        _store_first(W, g, xe, ye, te, vx, vy, om, sx, sy, kth, wB, load, wheel, lb, kt)
    _finish(W, g, c, s, vx, vy, om, wgt, b1, b2, b3, bad, f1, f2, f3, f4)
    _check_B(W, g, lb, flat)


# --- a wheel layout (OmniBase): the construction of Sec. 3.2 on P = {u : |a_i . u| <= V_i} by ray casting -----
#: Wheels a lane's base may have (rows beyond the base's are zero, which no ray, load or wheel speed sees); every
#: preset layout has at most 5; a base with more runs on numpy (engine.simulate says so).
NWMAX = 5


@_inl
def _ray(BP, qx, qy, qw, k, s):
    """``max(0, min over wheels with a_ik != 0 of (V_i - s sign(a_ik) a_i . Q) (1/|a_ik|))`` (OmniBase._ray)."""
    t = np.inf
    for i in range(NWMAX):
        a = BP[i, k]
        aq = BP[i, 0] * qx + BP[i, 1] * qy + BP[i, 2] * qw
        ti = (BP[i, 3] - s * (1.0 if a > 0.0 else -1.0) * aq) * BP[i, 4 + k]
        t = ti if (a != 0.0) & (ti < t) else t
    return t if t > 0.0 else 0.0


@_inl
def _bload(BP, u0, u1, u2, col):
    """``max_i |a_i . u| / V_i`` (``col = 4``: the load, OmniBase._load) or ``max_i |a_i . u|`` (``col = 0``)."""
    m = 0.0
    for i in range(NWMAX):
        v = abs(BP[i, 0] * u0 + BP[i, 1] * u1 + BP[i, 2] * u2)
        v = v / BP[i, 3] if col == 4 else v
        m = v if v > m else m
    return m


@_inl
def _base_law(BP, xe, ye, te, ax, ay, wB, e1, e2, e3):
    """Steps BC, CD, DE by ray casting from B (raycast._base_core with outside='record')."""
    sgx = _sgn(xe)
    sx = e1 * sgx * _ray(BP, ax, ay, wB, 0, sgx)
    vx = ax + sx
    sgy = _sgn(ye)
    sy = e2 * sgy * _ray(BP, vx, ay, wB, 1, sgy)
    vy = ay + sy
    sgw = _sgn(te)
    sw = e3 * sgw * _ray(BP, vx, vy, wB, 2, sgw)
    return vx, vy, wB + sw, sx, sy, sw


@_inl
def _law_lane_base(W, g, cst, wgt, rb, c1, c2, c3, first, flat, BP):
    """:func:`_law_lane` for a wheel layout (derived construction on its P)."""
    c, s, xe, ye, te, cte, sinc, bad = _prefix(W, g, cst, rb)
    vxr = W[(rb + 5) * G + g]
    vyr = W[(rb + 6) * G + g]
    wr = W[(rb + 7) * G + g]
    kt = W[_KTV * G + g]
    ax = vxr * cte
    ay = vyr * cte
    wB = wr + kt * (vxr * ye - vyr * xe) * sinc
    b1 = abs(xe)
    b2 = abs(ye)
    b3 = abs(te)
    e1, f1 = _eta_lane(c1, b1, W[_A1 * G + g], W[_E1 * G + g])
    e2, f2 = _eta_lane(c2, b2, W[_A2 * G + g], W[_E2 * G + g])
    e3, f3 = _eta_lane(c3, b3, W[_A3 * G + g], W[_E3 * G + g])
    vx, vy, om, sx, sy, sw = _base_law(BP, xe, ye, te, ax, ay, wB, e1, e2, e3)
    lb = _bload(BP, ax, ay, wB, 4)
    if first:
        kth = sw / te if te != 0.0 else 0.0
        load = _bload(BP, vx, vy, om, 4)
        wheel = _bload(BP, vx, vy, om, 0)
        _store_first(W, g, xe, ye, te, vx, vy, om, sx, sy, kth, wB, load, wheel, lb, kt)
    _finish(W, g, c, s, vx, vy, om, wgt, b1, b2, b3, bad, f1, f2, f3, False)
    _check_B(W, g, lb, flat)


@_jit
def _stage_first(W, cst, wgt, rb, c1, c2, cw, c3, printed, flat, BP, use_base):
    """Stage 1 (the state at the step point, with the stage-1 values) for every lane: one lane loop (SIMD).

    A compiled function of its own: ``use_base`` is a run-time branch around the loops, never inside one.
    """
    if use_base:
        for g in range(G):
            _law_lane_base(W, g, cst, wgt, rb, c1, c2, c3, True, flat, BP)
    else:
        for g in range(G):
            _law_lane(W, g, cst, wgt, rb, c1, c2, cw, c3, printed, True, flat)


@_jit
def _stage_rest(W, cst, wgt, rb, c1, c2, cw, c3, printed, flat, BP, use_base):
    """Stages 2-4 for every lane (as :func:`_stage_first`, without the stage-1 values)."""
    if use_base:
        for g in range(G):
            _law_lane_base(W, g, cst, wgt, rb, c1, c2, c3, False, flat, BP)
    else:
        for g in range(G):
            _law_lane(W, g, cst, wgt, rb, c1, c2, cw, c3, printed, False, flat)


@_inl
def _check_B(W, g, lb, flat):
    """Keep the first stage (``flat = 4 k + stage``) at which B of eq. (11) is not inside (load_B >= 1)."""
    new = (lb >= 1.0) & (W[_OUTK * G + g] < 0.0)
    W[_OUTK * G + g] = flat if new else W[_OUTK * G + g]
    W[_OUTL * G + g] = lb if new else W[_OUTL * G + g]


@_inl
def _store_first(W, g, xe, ye, te, vx, vy, om, sx, sy, kth, wB, load, wheel, lb, kt):
    """Stage-1 values and the per-step statistics, in closed_loop.simulate's floating-point order."""
    W[_XE1 * G + g] = xe
    W[_YE1 * G + g] = ye
    W[_TE1 * G + g] = te
    W[_VX1 * G + g] = vx
    W[_VY1 * G + g] = vy
    W[_OM1 * G + g] = om
    W[_LOAD1 * G + g] = load
    W[_LYAP1 * G + g] = 0.5 * (xe * xe + ye * ye + te * te / kt)
    W[_KX1 * G + g] = sx / xe if xe != 0.0 else 0.0
    W[_KY1 * G + g] = sy / ye if ye != 0.0 else 0.0
    W[_KTH1 * G + g] = kth
    W[_WB1 * G + g] = wB
    W[_LB1 * G + g] = lb
    W[_WH1 * G + g] = wheel
    W[_ER1 * G + g] = _fmax(_fmax(abs(xe), abs(ye)), abs(te))


@_jit
def _law_libm(W, g, x, y, th, rb, c1, c2, cw, c3, printed, first, flat, BP, use_base):
    """The law (15) with every function by libm (``_control_core`` verbatim) at pose ``(x, y, th)``, rows ``rb``.

    Returns ``(x', y', theta')``; stores ``|x_e|, |y_e|, |theta_e|`` and, with ``first``, the stage-1 values.
    """
    xr = W[rb * G + g]
    yr = W[(rb + 1) * G + g]
    thr = W[(rb + 2) * G + g]
    vxr = W[(rb + 5) * G + g]
    vyr = W[(rb + 6) * G + g]
    wr = W[(rb + 7) * G + g]
    V = W[_VV * G + g]
    d = W[_DD * G + g]
    kt = W[_KTV * G + g]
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
    W[_B1 * G + g] = abs(xe)
    W[_B2 * G + g] = abs(ye)
    W[_B3 * G + g] = abs(te)
    if use_base:
        e1, e2, e3 = _eta_libm(c1, abs(xe)), _eta_libm(c2, abs(ye)), _eta_libm(c3, abs(te))
        vx, vy, om, sx, sy, sw = _base_law(BP, xe, ye, te, ax, ay, wB, e1, e2, e3)
        lb = _bload(BP, ax, ay, wB, 4)
        kth = sw / te if te != 0.0 else 0.0
        load = _bload(BP, vx, vy, om, 4)
        wheel = _bload(BP, vx, vy, om, 0)
    else:
        dwB = d * wB if printed else d * abs(wB)
        sx = _eta_libm(c1, abs(xe)) * (_sgn(xe) * (V - abs(ay) - dwB) - ax)
        vx = ax + sx
        sy = _eta_libm(c2, abs(ye)) * (_sgn(ye) * (V - abs(vx) - dwB) - ay)
        vy = ay + sy
        dP = _sgn(te) * (V - abs(vx) - abs(vy)) / d - wB
        sw = _eta_libm(cw, abs(te)) * dP
        om = wB + sw
        lb = (abs(ax) + abs(ay) + d * abs(wB)) / V
        if printed:
            kth = _eta_libm(c3, abs(te)) * dP
        else:
            kth = sw / te if te != 0.0 else 0.0
        load = (abs(vx) + abs(vy) + d * abs(om)) / V
        dw = d * om
        wheel = _fmax(_fmax(abs(vx - vy - dw), abs(vx + vy + dw)), _fmax(abs(vx + vy - dw), abs(vx - vy + dw)))
    _check_B(W, g, lb, flat)
    if first:
        _store_first(W, g, xe, ye, te, vx, vy, om, sx, sy, kth, wB, load, wheel, lb, kt)
    return c * vx - s * vy, s * vx + c * vy, om


@_jit
def _step_libm(W, g, h, c1, c2, cw, c3, printed, f0, BP, use_base):
    """One RK4 step of lane ``g`` by :func:`_law_libm` (stage-1 values too); new pose to ``XN, YN, THN``."""
    x = W[_X * G + g]
    y = W[_Y * G + g]
    th = W[_TH * G + g]
    h2 = 0.5 * h
    a = (c1, c2, cw, c3, printed)
    k1x, k1y, k1t = _law_libm(W, g, x, y, th, _R0, *a, True, f0, BP, use_base)
    k2x, k2y, k2t = _law_libm(W, g, x + h2 * k1x, y + h2 * k1y, th + h2 * k1t, _RH, *a, False, f0 + 1.0, BP, use_base)
    k3x, k3y, k3t = _law_libm(W, g, x + h2 * k2x, y + h2 * k2y, th + h2 * k2t, _RH, *a, False, f0 + 2.0, BP, use_base)
    k4x, k4y, k4t = _law_libm(W, g, x + h * k3x, y + h * k3y, th + h * k3t, _R1, *a, False, f0 + 3.0, BP, use_base)
    h6 = h / 6.0
    W[_XN * G + g] = x + h6 * (((0.0 + k1x) + 2.0 * k2x) + 2.0 * k3x + k4x)
    W[_YN * G + g] = y + h6 * (((0.0 + k1y) + 2.0 * k2y) + 2.0 * k3y + k4y)
    W[_THN * G + g] = th + h6 * (((0.0 + k1t) + 2.0 * k2t) + 2.0 * k3t + k4t)


# --- per step: statistics, records, anchors ---------------------------------------------------------------


@_jit
def _track(W, k, h, tol):
    """Fold the stage-1 values of step ``k`` into the running statistics (closed_loop.simulate's updates)."""
    for g in range(G):
        load = W[_LOAD1 * G + g]
        upd = load > W[_MLOAD * G + g]
        W[_MLOAD * G + g] = load if upd else W[_MLOAD * G + g]
        W[_MLOADT * G + g] = k * h if upd else W[_MLOADT * G + g]
        W[_MWHEEL * G + g] = max(W[_MWHEEL * G + g], W[_WH1 * G + g])
        lyap = W[_LYAP1 * G + g]
        if k > 0:
            W[_MDV * G + g] = max(W[_MDV * G + g], lyap - W[_PLYAP * G + g])
        W[_PLYAP * G + g] = lyap
        W[_MKX * G + g] = min(W[_MKX * G + g], W[_KX1 * G + g])
        W[_MKY * G + g] = min(W[_MKY * G + g], W[_KY1 * G + g])
        W[_MKTH * G + g] = min(W[_MKTH * G + g], W[_KTH1 * G + g])
        W[_MLB * G + g] = max(W[_MLB * G + g], W[_LB1 * G + g])
        W[_NBOUT * G + g] += 1.0 if W[_LB1 * G + g] >= 1.0 else 0.0
        W[_LAST * G + g] = k if W[_ER1 * G + g] > tol else W[_LAST * G + g]


@_jit
def _record(W, kk, out, lanes):
    """Store the stage-1 record fields of every lane into ``out[kk, :, robot]``."""
    for g in range(G):
        i = lanes[g]
        if i < 0:
            continue
        out[kk, 0, i] = W[_X * G + g]
        out[kk, 1, i] = W[_Y * G + g]
        out[kk, 2, i] = W[_TH * G + g]
        for r in range(6):
            out[kk, 3 + r, i] = W[(_R0 + (r if r < 3 else r + 2)) * G + g]
        out[kk, 9, i] = W[_XE1 * G + g]
        out[kk, 10, i] = W[_YE1 * G + g]
        out[kk, 11, i] = W[_TE1 * G + g]
        out[kk, 12, i] = W[_VX1 * G + g]
        out[kk, 13, i] = W[_VY1 * G + g]
        out[kk, 14, i] = W[_OM1 * G + g]
        out[kk, 15, i] = W[_LOAD1 * G + g]
        out[kk, 16, i] = W[_LYAP1 * G + g]
        out[kk, 17, i] = W[_KX1 * G + g]
        out[kk, 18, i] = W[_KY1 * G + g]
        out[kk, 19, i] = W[_KTH1 * G + g]
        out[kk, 20, i] = W[_WB1 * G + g]
        out[kk, 21, i] = W[_LB1 * G + g]


@_jit
def _accept(W, n):
    """Take the new pose; renew the theta and eta anchors by libm where they moved; flag a non-finite pose."""
    for g in range(G):
        x = W[_XN * G + g]
        y = W[_YN * G + g]
        th = W[_THN * G + g]
        W[_X * G + g] = x
        W[_Y * G + g] = y
        W[_TH * G + g] = th
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(th)):
            if W[_DIV * G + g] == 0.0:
                W[_DIV * G + g] = n + 1.0
            continue
        if not abs(th - W[_THA * G + g]) <= 0.5 * TRIG:
            W[_THA * G + g] = th
            W[_CA * G + g] = math.cos(th)
            W[_SA * G + g] = math.sin(th)


@_jit
def _reanchor_etas(W, c1, c2, cw, c3, printed):
    for g in range(G):
        b3 = W[_B3 * G + g]
        W[_A1 * G + g], W[_E1 * G + g] = _reanchor(c1, W[_B1 * G + g], W[_A1 * G + g], W[_E1 * G + g])
        W[_A2 * G + g], W[_E2 * G + g] = _reanchor(c2, W[_B2 * G + g], W[_A2 * G + g], W[_E2 * G + g])
        W[_A3 * G + g], W[_E3 * G + g] = _reanchor(cw, b3, W[_A3 * G + g], W[_E3 * G + g])
        if printed:
            W[_A4 * G + g], W[_E4 * G + g] = _reanchor(c3, b3, W[_A4 * G + g], W[_E4 * G + g])


@_jit
def _group_steps(W, h, n0, n1, n_steps, c1, c2, cw, c3, printed, tol,
                 rec, out, lanes, last_rec, BP, use_base):  # fmt: skip
    """Advance one group of ``G`` robots from step ``n0`` to ``n1`` (then the end state, when ``n1`` is the last).

    The stage calls take constant row offsets and step fractions: numba links the stage functions into this
    one and LLVM specialises them per call site (measured: 2.5x faster than one call in a loop over stages).
    """
    hr = 0.5 * h
    h2 = 0.5 * h
    h6 = h / 6.0
    if n0 == 0:
        for g in range(G):
            _ref_values(W, g, _R0)
            _ref_fix(W, g, _R0)
    for n in range(n0, n1):
        _ref_advance(W, 2 * n + 1, hr, _RH)
        _ref_advance(W, 2 * n + 2, hr, _R1)
        for g in range(G):
            W[_KX * G + g] = 0.0
            W[_KY * G + g] = 0.0
            W[_KT * G + g] = 0.0
            W[_SX * G + g] = 0.0
            W[_SY * G + g] = 0.0
            W[_ST * G + g] = 0.0
            W[_BAD * G + g] = 0.0
        f0 = 4.0 * n
        _stage_first(W, 0.0, 1.0, _R0, c1, c2, cw, c3, printed, f0, BP, use_base)
        _stage_rest(W, h2, 2.0, _RH, c1, c2, cw, c3, printed, f0 + 1.0, BP, use_base)
        _stage_rest(W, h2, 2.0, _RH, c1, c2, cw, c3, printed, f0 + 2.0, BP, use_base)
        _stage_rest(W, h, 1.0, _R1, c1, c2, cw, c3, printed, f0 + 3.0, BP, use_base)
        for g in range(G):
            W[_XN * G + g] = W[_X * G + g] + h6 * W[_SX * G + g]
            W[_YN * G + g] = W[_Y * G + g] + h6 * W[_SY * G + g]
            W[_THN * G + g] = W[_TH * G + g] + h6 * W[_ST * G + g]
        for g in range(G):
            if W[_BAD * G + g] != 0.0:
                _step_libm(W, g, h, c1, c2, cw, c3, printed, f0, BP, use_base)
                W[_NBAD * G + g] += 1.0
        _track(W, n, h, tol)
        if n % rec == 0:
            _record(W, n // rec, out, lanes)
        _accept(W, n)
        _reanchor_etas(W, c1, c2, cw, c3, printed)
        for r in range(8):
            for g in range(G):
                W[(_R0 + r) * G + g] = W[(_R1 + r) * G + g]
    if n1 == n_steps:  # the end state at T: stage-1 values, statistics and the last record
        for g in range(G):
            W[_KX * G + g] = 0.0
            W[_KY * G + g] = 0.0
            W[_KT * G + g] = 0.0
            W[_SX * G + g] = 0.0
            W[_SY * G + g] = 0.0
            W[_ST * G + g] = 0.0
            W[_BAD * G + g] = 0.0
        fT = 4.0 * n_steps
        _stage_first(W, 0.0, 1.0, _R0, c1, c2, cw, c3, printed, fT, BP, use_base)
        for g in range(G):
            if W[_BAD * G + g] != 0.0:
                x, y, th = W[_X * G + g], W[_Y * G + g], W[_TH * G + g]
                _law_libm(W, g, x, y, th, _R0, c1, c2, cw, c3, printed, True, fT, BP, use_base)
        _track(W, n_steps, h, tol)
        _record(W, last_rec, out, lanes)


@nb.njit(parallel=True, cache=True, error_model="numpy", boundscheck=False)
def _kernel(WS, h, n0, n1, n_steps, codes, printed, tol, rec, out, lanes,
            last_rec, BP, use_base):  # fmt: skip
    """Every group (rows of ``WS``) from step ``n0`` to ``n1``, groups in parallel."""
    for grp in nb.prange(WS.shape[0]):
        _group_steps(
            WS[grp], h, n0, n1, n_steps, codes[grp, 0], codes[grp, 1], codes[grp, 2], codes[grp, 3], printed, tol,
            rec, out, lanes[grp], last_rec, BP, use_base,
        )  # fmt: skip


# --- Python API -------------------------------------------------------------------------------------------


def base_rows(base) -> np.ndarray:
    """The kernel's rows of a wheel layout, shape ``(NWMAX, 8)``: ``a_i`` (3), ``V_i``, ``1/|a_ik|`` (0 where
    ``a_ik = 0``); rows past the base's wheels are zero with ``V_i = 1`` (no ray, no load).  Zeros for None."""
    BP = np.zeros((NWMAX, 8))
    if base is not None:
        nw = base.n_wheels
        BP[:nw, 0:3] = np.asarray(base.matrix, dtype=float)
        BP[:, 3] = 1.0  # rows past the base's: zero rows, no ray, no load
        BP[:nw, 3] = np.asarray(base.limits, dtype=float)
        mag = np.abs(BP[:nw, 0:3])
        BP[:nw, 4:7] = np.divide(1.0, mag, out=np.zeros_like(mag), where=mag != 0)
    return BP


def _slot_names(n: int, eta, eta1, eta2, eta3) -> list[np.ndarray] | str:
    """Per-robot eta names of the three slots, or the reason the kernel cannot run them (a custom eta)."""
    out = []
    for name, val in (("eta1", eta1), ("eta2", eta2), ("eta3", eta3)):
        v = eta if val is None else val
        if isinstance(v, str):
            if v not in ETA_CODES:
                return f"{name} = {v!r} is not one of the kernel's etas ({', '.join(ETA_CODES)})"
            out.append(np.full(n, v, dtype=object))
            continue
        if callable(v):
            return (
                f"{name} is a Python function ({getattr(v, '__name__', type(v).__name__)}); the kernel knows only "
                + (", ".join(ETA_CODES))
            )
        vals = list(v)
        if len(vals) not in (1, n):
            raise ValueError(f"{name} must be a name or one name per robot (N = {n}); got {len(vals)} names")
        for s in vals:
            if not isinstance(s, str) or s not in ETA_CODES:
                return f"{name} contains {s!r}, not one of the kernel's etas ({', '.join(ETA_CODES)})"
        out.append(np.array(vals * (n if len(vals) == 1 else 1), dtype=object))
    return out


def fast_etas(eta="tanh", eta1=None, eta2=None, eta3=None, reference=None, **options) -> str | None:
    """None when :func:`simulate_batch` can run these etas and this reference; else the reason it cannot.

    The kernel knows the shipped etas by name (:data:`omniproof.simulation.fastsim.ETA_CODES`, one name per
    slot or one per robot) and :class:`~omniproof.model.references.SinusoidReference`; a Python function
    (or another reference type) runs on the numpy path (:func:`omniproof.simulation.closed_loop.simulate`).
    """
    if reference is not None and not isinstance(reference, SinusoidReference):
        return f"the reference is a {type(reference).__name__}; the kernel knows only SinusoidReference"
    if options.get("base") is not None and options["base"].n_wheels > NWMAX:
        return f"the base has {options['base'].n_wheels} wheels; the kernel holds at most {NWMAX}"
    if options.get("wrap_heading"):
        return "wrap_heading=True is not in this kernel"
    if options.get("outside", "raise") not in ("raise", "record"):
        return f"outside={options['outside']!r} is not in this kernel (it knows 'raise' and 'record')"
    if reference is not None and reference.n_terms > KMAX:
        return f"the reference has {reference.n_terms} terms per coordinate; the kernel holds at most {KMAX}"
    for name, val in (("eta1", eta1), ("eta2", eta2), ("eta3", eta3)):
        v = eta if val is None else val
        if isinstance(v, str):
            if v not in ETA_CODES:
                return f"{name} = {v!r} is not one of the kernel's etas ({', '.join(ETA_CODES)})"
        elif callable(v):
            label = getattr(v, "__name__", type(v).__name__)
            return f"{name} is a Python function ({label}); the kernel knows only {', '.join(ETA_CODES)}"
        else:
            bad = [s for s in v if not (isinstance(s, str) and s in ETA_CODES)]
            if bad:
                return f"{name} contains {bad[0]!r}, not one of the kernel's etas ({', '.join(ETA_CODES)})"
    return None


def _groups(codes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lanes ``(n_groups, G)`` of robot indices (-1: padding) with one code combination per group, and its codes."""
    combos, inv = np.unique(codes, axis=0, return_inverse=True)
    lanes, gcodes = [], []
    for c in range(combos.shape[0]):
        idx = np.flatnonzero(inv.ravel() == c)
        for i0 in range(0, idx.size, G):
            row = np.full(G, -1, dtype=np.int64)
            row[: min(G, idx.size - i0)] = idx[i0 : i0 + G]
            lanes.append(row)
            gcodes.append(combos[c])
    return np.array(lanes, dtype=np.int64), np.ascontiguousarray(np.array(gcodes, dtype=np.int64))


def simulate_batch(
    reference: SinusoidReference,
    pose0,
    *,
    V=None,
    d=None,
    kt,
    eta: str = "tanh",
    eta1: str | Sequence[str] | None = None,
    eta2: str | Sequence[str] | None = None,
    eta3: str | Sequence[str] | None = None,
    variant: str = "derived",
    dt: float = 1e-3,
    T: float = 60.0,
    record_every: int | None = 10,
    tol: float = 1e-3,
    eps: float | None = None,
    base=None,
    wrap_heading: bool = False,
    outside: str = "raise",
    threads: int | None = None,
    desc: str = "fast kernel",
    block: int | None = None,
) -> SimResult:
    """:func:`omniproof.simulation.closed_loop.simulate` on the fast kernel: same arguments, same :class:`SimResult`.

    Differences: each of ``eta1, eta2, eta3`` may also be a sequence of names, one per robot (any shipped
    combination per robot); a Python function is refused (ValueError naming it; :func:`fast_etas` tells in
    advance, and :func:`omniproof.simulation.engine.simulate` falls back to numpy), and so are
    ``wrap_heading=True``, ``outside="scale"`` and a base of more than :data:`NWMAX` wheels (not in this
    kernel).  A ``base`` (:class:`omniproof.OmniBase`) runs the ray-casting construction of
    :func:`omniproof.model.raycast._base_core` on its P, with its loads and rim speeds.  ``outside`` is
    ``"raise"`` (B of eq. (11) outside P at any RK4 stage raises the ValueError of simulate(), at the earliest
    such stage) or
    ``"record"`` (counted in ``b_outside_steps``).  The result's ``engine`` is ``"fast"``.  ``threads`` sets
    numba's thread count (at most one per group of 16 robots); ``block`` the steps per kernel call (default:
    all, or about 50 calls when a progress bar shows).
    Results are bit-identical for any ``threads``, ``block`` and order of robots.
    """
    from .closed_loop import _check_reference, _eta_name, _raise_outside

    reference = _check_reference(reference)
    if not isinstance(reference, SinusoidReference):
        raise ValueError(f"reference must be a SinusoidReference for the fast kernel; got {type(reference).__name__}")
    if wrap_heading:
        raise ValueError("the fast kernel runs without wrap_heading; use closed_loop.simulate")
    outside = check_choice("outside", outside, ("raise", "record"))
    variant = check_choice("variant", variant, VARIANTS)
    from ..model.raycast import check_target
    from ..util.validate import check_finite_array

    check_target(base, V, d, variant)
    if base is not None and base.n_wheels > NWMAX:
        raise ValueError(f"base must have at most {NWMAX} wheels for the fast kernel; got {base.n_wheels}")
    p0 = _check_pose0(pose0)
    kt_in = check_finite_array("kt", kt)
    if base is None:
        V_in, d_in = check_finite_array("V", V), check_finite_array("d", d)
        n = _n_robots(reference, p0, V_in, d_in, kt_in)
        Vv = np.ascontiguousarray(per_robot("V", V_in, n), dtype=float)
        dv = np.ascontiguousarray(per_robot("d", d_in, n), dtype=float)
    else:
        n = _n_robots(reference, p0, kt_in)
        Vv, dv = np.full(n, np.nan), np.full(n, np.nan)
    ktv = np.ascontiguousarray(per_robot("kt", kt_in, n), dtype=float)
    BP = base_rows(base)
    dt = check_positive("dt", dt)
    T = check_positive("T", T)
    tol = check_positive("tol", tol)
    n_steps = _check_steps(T, dt)
    record_every = _check_record_every(record_every, n_steps)
    names = _slot_names(n, eta, eta1, eta2, eta3)
    if isinstance(names, str):
        raise ValueError(f"{names}: run it with omniproof.simulation.closed_loop.simulate (the numpy path)")
    if reference.n_terms > KMAX:
        raise ValueError(
            f"reference must have at most {KMAX} terms per coordinate for the fast kernel; got {reference.n_terms}"
        )
    _require_reference(reference, Vv, dv, eps, dt, n_steps, base)
    if threads is not None and (isinstance(threads, bool) or not 1 <= int(threads) <= nb.config.NUMBA_NUM_THREADS):
        raise ValueError(f"threads must be an integer in [1, {nb.config.NUMBA_NUM_THREADS}]; got {threads!r}")
    printed = variant == "printed"
    code = {k: v for k, v in ETA_CODES.items()}
    c1, c2, c3 = (np.array([code[s] for s in nm], dtype=np.int64) for nm in names)
    codes = np.column_stack([c1, c2, c2 if printed else c3, c3])
    lanes, gcodes = _groups(codes)
    ng = lanes.shape[0]
    src = np.where(lanes >= 0, lanes, np.maximum.accumulate(lanes, axis=1))  # padding copies a robot of its group

    pose = np.broadcast_to(p0, (n, 3))
    WS = np.zeros((ng, _NROW, G))
    lane_V, lane_d = (np.ones(n), np.ones(n)) if base is not None else (Vv, dv)  # unused with a base
    for row, vals in ((_X, pose[:, 0]), (_Y, pose[:, 1]), (_TH, pose[:, 2]), (_KTV, ktv), (_VV, lane_V), (_DD, lane_d)):
        WS[:, row, :] = np.asarray(vals, dtype=float)[src]
    WS[:, (_THA, _RTA), :] = np.inf  # no anchors yet: the first evaluation runs by libm
    WS[:, (_A1, _A2, _A3, _A4), :] = -1.0
    WS[:, (_MLOAD, _MDV, _MLB), :] = -np.inf
    WS[:, (_MKX, _MKY, _MKTH), :] = np.inf
    WS[:, (_LAST, _OUTK), :] = -1.0
    # per-lane reference, as ReferenceStepper(reference, dt/2) evaluates it; terms padded to KMAX with zeros
    hr = 0.5 * dt
    ridx = src if reference.n_robots > 1 else np.zeros_like(src)
    K = reference.n_terms
    for row0, arr in ((_PA, reference.amplitude), (_PW, reference.frequency), (_PP, reference.phase)):
        block_rows = np.zeros((ng, 3, KMAX, G))
        block_rows[:, :, :K, :] = np.moveaxis(arr[:, ridx, :], (1, 2), (0, 3))  # (3, N, K) -> (ng, 3, K, G)
        WS[:, row0 : row0 + 3 * KMAX, :] = block_rows.reshape(ng, 3 * KMAX, G)
    a, w, ph = (WS[:, b : b + 3 * KMAX, :] for b in (_PA, _PW, _PP))
    WS[:, _PAW : _PAW + 3 * KMAX, :] = a * w
    WS[:, _PCR : _PCR + 3 * KMAX, :] = np.cos(w * hr)
    WS[:, _PSR : _PSR + 3 * KMAX, :] = np.sin(w * hr)
    arg0 = w * (0 * hr) + ph
    WS[:, _PS : _PS + 3 * KMAX, :] = np.sin(arg0)
    WS[:, _PC : _PC + 3 * KMAX, :] = np.cos(arg0)
    WS[:, _POFF : _POFF + 3, :] = np.moveaxis(reference.offset[:, ridx], 1, 0)
    WS = WS.reshape(ng, _NROW * G)

    rec_steps = list(range(0, n_steps + 1, record_every))
    if rec_steps[-1] != n_steps:
        rec_steps.append(n_steps)
    m = len(rec_steps)
    out = np.full((m, _NREC, n), np.nan)
    # steps per kernel call: all at once unless a progress bar shows (then about 50 calls); a launch of the
    # parallel kernel costs milliseconds on a loaded machine, and more threads than groups only wait
    if block is None:
        block = -(-n_steps // 50) if progress_enabled() else n_steps
    block = max(1, int(block))
    _KERNEL_LOCK.acquire()
    old = nb.get_num_threads()
    nb.set_num_threads(min(old if threads is None else int(threads), ng))
    try:
        starts = range(0, n_steps, block)
        for n0 in progress(starts, total=len(starts), desc=desc):
            n1 = min(n_steps, n0 + block)
            _kernel(WS, dt, n0, n1, n_steps, gcodes, printed, tol,
                    record_every, out, lanes, m - 1, BP, base is not None)  # fmt: skip
    finally:
        nb.set_num_threads(old)
        _KERNEL_LOCK.release()
    W3 = WS.reshape(ng, _NROW, G)
    real = lanes >= 0

    def per(row: int) -> np.ndarray:
        v = np.empty(n)
        v[lanes[real]] = W3[:, row, :][real]
        return v

    import os

    if os.environ.get("FB_DEBUG"):
        print("libm step fraction", per(_NBAD).sum() / (n * n_steps))
    div = per(_DIV)
    if np.any(div > 0):
        bad = int(np.argmax(div > 0))
        raise FloatingPointError(f"simulation diverged (non-finite pose) for robot {bad} at t = {div[bad] * dt:.6g}")
    if outside == "raise":
        first = per(_OUTK)
        hit = first >= 0
        if np.any(hit):
            f = float(first[hit].min())
            k, st = divmod(int(f), 4)
            lb = np.where(first == f, per(_OUTL), 0.0)
            _raise_outside((None,) * 7 + (lb,), k * dt + (0.0, 0.5 * dt, 0.5 * dt, dt)[st])
    rec = {k: out[:, i, :] for i, k in enumerate(REC_FIELDS)}
    vx, vy, w = rec["vx"], rec["vy"], rec["omega"]
    if base is None:
        dw = dv * w
        wheel = np.stack([vx - vy - dw, vx + vy + dw, vx + vy - dw, vx - vy + dw], axis=1)
    else:
        wheel = np.moveaxis(base.wheel_speeds(vx, vy, w), 0, 1)
    last = per(_LAST)
    ttol = np.where(last >= n_steps, np.nan, (last + 1) * dt)
    label = _eta_name(eta) if eta1 is None and eta2 is None and eta3 is None else "custom"
    return SimResult(
        t=np.array(rec_steps, dtype=float) * dt,
        **rec,
        wheel=wheel,
        max_load=per(_MLOAD),
        max_load_time=per(_MLOADT),
        max_wheel_speed=per(_MWHEEL),
        max_lyapunov_increase=per(_MDV),
        min_kx=per(_MKX),
        min_ky=per(_MKY),
        min_k_theta=per(_MKTH),
        max_load_B=per(_MLB),
        time_to_tol=ttol,
        V=Vv,
        d=dv,
        kt=ktv,
        eta=label,
        variant=variant,
        dt=dt,
        T=T,
        tol=tol,
        n_steps=n_steps,
        record_every=record_every,
        base=base,
        outside=outside,
        b_outside_steps=per(_NBOUT).astype(np.int64),
        engine="fast",
    )


def warm_up() -> float:
    """Compile (or load from numba's on-disk cache) the kernel; returns the seconds it took."""
    from ..model.references import sec4_reference

    t0 = time.perf_counter()
    for variant in VARIANTS:
        simulate_batch(sec4_reference(), (-0.5, 0.2, 0.0), V=2.0, d=0.7, kt=1.6e-4, variant=variant, dt=1e-2, T=2e-2)
    from ..model.base import OmniBase

    simulate_batch(sec4_reference(), (-0.5, 0.2, 0.0), base=OmniBase.mecanum(0.4, 0.3, 2.0), kt=1.6e-4, dt=1e-2, T=2e-2)
    return time.perf_counter() - t0
