"""The control laws: eq. (9) (unconstrained) and eq. (15) (the "spatial vector" construction).

Eq. (9), with constant or time-varying gains::

    v_x   = v_xr cos(theta_e) + k_x x_e
    v_y   = v_yr cos(theta_e) + k_y y_e
    omega = omega_r + k_t (v_xr y_e - v_yr x_e) sin(theta_e)/theta_e + k_theta theta_e

Sec. 3.2 writes it as OE = OA + AB + BC + CD + DE (eq. 11), with B = OA + AB =
``(v_xr c, v_yr c, omega_B)``, ``c = cos(theta_e)``, ``omega_B = omega_r + k_t (v_xr y_e - v_yr x_e) sinc(theta_e)``.
The construction moves from B along v_x toward the boundary point M, from C along v_y toward N, and
from D along omega toward P, by the fractions eta_1(|x_e|), eta_2(|y_e|), eta_3(|theta_e|).

``variant="derived"`` is that construction on the octahedron ``|v_x| + |v_y| + d|omega| <= V``::

    v_x   = v_xr c + eta_1 [sign(x_e)(V - |v_yr c| - d|omega_B|) - v_xr c]
    v_y   = v_yr c + eta_2 [sign(y_e)(V - |v_x|    - d|omega_B|) - v_yr c]
    omega = omega_B + eta_3 [sign(theta_e)(V - |v_x| - |v_y|)/d - omega_B]
    k_x = (v_x - v_xr c)/x_e,  k_y = (v_y - v_yr c)/y_e,  k_theta = (omega - omega_B)/theta_e

``variant="printed"`` is eq. (15) exactly as the text prints it: ``d[omega_B]`` without the absolute
value in v_x and v_y, ``eta_2(|theta_e|)`` in omega, and the printed
``k_theta = eta_3 [sign(theta_e)(V - |v_x| - |v_y|)/d - omega_B]`` (no division by theta_e).
A gain whose error is exactly zero multiplies zero and is reported as 0.

Reading of the printed parentheses: (15) prints v_x as
``eta_1(|x_e|)[sign(x_e)(V - |v_yr cos| - d[omega_B] - v_xr cos]`` with one "(" never closed.  It is
read as ``[sign(x_e)(V - |v_yr c| - d[omega_B]) - v_xr c]``: this is ``BM`` (M - B), the reading the
text's ``BC = eta_1 BM`` requires; the other reading, ``sign(x_e)(V - ... - v_xr c)``, does not put M
on the boundary when ``x_e < 0`` and ``v_xr c != 0`` (see :mod:`omniproof.symbolic.construction`).

The construction needs B strictly inside the octahedron (``load_B < 1``, ensured by eq. 13);
then the derived inputs satisfy eq. (3) (claim ``eq15-inside``).  Where B lies outside, :func:`control`
raises (default) or, with ``outside="scale"``, pulls B back (a fallback without proof).

Any other wheel layout: ``control(..., base=OmniBase...)`` runs the same construction on the base's polytope P
by ray casting (:mod:`omniproof.model.raycast`); ``wrap_heading=True`` wraps theta_e to ``(-pi, pi]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..util.validate import check_arrays, check_choice, check_finite_array, check_open_interval, check_positive
from .base import OmniBase
from .error_model import wrap_angle
from .eta import EtaFunction, get_eta
from .raycast import SCALE_TO, _base_core, check_target

__all__ = ["ControlResult", "control", "control_eq9", "sinc", "VARIANTS"]

VARIANTS = ("derived", "printed")


def sinc(x: np.ndarray) -> np.ndarray:
    """``sin(x)/x`` with the value 1 at ``x = 0`` exactly (Sec. 3.1); unnormalised, unlike ``np.sinc``."""
    x = np.asarray(x, dtype=float)
    out = np.ones_like(x)
    np.divide(np.sin(x), x, out=out, where=x != 0)
    return out


def _safe_div(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    out = np.zeros(np.broadcast_shapes(np.shape(num), np.shape(den)))
    np.divide(num, den, out=out, where=den != 0)
    return out


@dataclass(frozen=True)
class ControlResult:
    """Inputs and gains of the control law.

    Attributes
    ----------
    vx, vy, omega : numpy.ndarray
        Robot inputs (v_x, v_y, omega).
    kx, ky, k_theta : numpy.ndarray
        The time-varying gains of eq. (9) that the law realises (printed formula for k_theta in the
        printed variant).
    omega_B : numpy.ndarray
        Third coordinate of the point B = OA + AB of eq. (11).
    load_B : numpy.ndarray
        Load of B (octahedron, or the base's P); the construction needs ``load_B < 1`` (claim ``eq13-B-inside``).
    scaled : numpy.ndarray of bool, optional
        Where ``outside="scale"`` pulled B back into P (no proof there); all False otherwise.
    """

    vx: np.ndarray
    vy: np.ndarray
    omega: np.ndarray
    kx: np.ndarray
    ky: np.ndarray
    k_theta: np.ndarray
    omega_B: np.ndarray
    load_B: np.ndarray
    scaled: np.ndarray | None = None


def _control_core(xe, ye, te, vxr, vyr, wr, V, d, kt, eta1, eta2, eta3, variant):
    """Unvalidated arrays-in, arrays-out law (the simulators call this in their inner loop).

    Returns the tuple ``(vx, vy, omega, kx, ky, k_theta, omega_B, load_B)`` (the fields of
    :class:`ControlResult`, in order).  Each gain is the step of the construction divided by its
    error (``BC / x_e``, ``CD / y_e``, ``DE / theta_e``), 0 where the error is exactly 0.  A B outside the
    octahedron (``load_B >= 1``) is used as it is: the caller must check ``load_B`` (:func:`control` raises).
    """
    c = np.cos(te)
    ax = vxr * c
    ay = vyr * c
    wB = wr + kt * (vxr * ye - vyr * xe) * sinc(te)
    load_B = (np.abs(ax) + np.abs(ay) + d * np.abs(wB)) / V
    return _octahedron_steps(xe, ye, te, ax, ay, wB, V, d, eta1, eta2, eta3, variant) + (wB, load_B)


def _octahedron_steps(xe, ye, te, ax, ay, wB, V, d, eta1, eta2, eta3, variant):
    """The three steps of (15) from B = (ax, ay, wB) on the octahedron: ``(vx, vy, omega, kx, ky, k_theta)``."""
    dwB = d * np.abs(wB) if variant == "derived" else d * wB
    step_x = eta1(np.abs(xe)) * (np.sign(xe) * (V - np.abs(ay) - dwB) - ax)  # BC = eta_1 BM
    vx = ax + step_x
    step_y = eta2(np.abs(ye)) * (np.sign(ye) * (V - np.abs(vx) - dwB) - ay)  # CD = eta_2 CN
    vy = ay + step_y
    dP = np.sign(te) * (V - np.abs(vx) - np.abs(vy)) / d - wB  # DP (third coordinate)
    eta_w = eta3 if variant == "derived" else eta2
    step_w = eta_w(np.abs(te)) * dP  # DE = eta_3 DP (printed: eta_2)
    omega = wB + step_w
    kx = _safe_div(step_x, xe)
    ky = _safe_div(step_y, ye)
    if variant == "derived":
        kth = _safe_div(step_w, te)
    else:
        kth = eta3(np.abs(te)) * dP
    return vx, vy, omega, kx, ky, kth


def _positive_array(name: str, value) -> np.ndarray:
    """A finite array with every entry > 0 (scalar or per robot); ValueError naming the value and the range."""
    if np.ndim(value) == 0:
        return np.asarray(check_positive(name, value))
    arr = check_finite_array(name, value)
    if np.any(arr <= 0):
        j = int(np.argmax(arr.ravel() <= 0))
        bad = float(arr.ravel()[j])
        raise ValueError(f"{name} must be finite and > 0 (allowed range: 0 < {name} < inf); got {bad!r} at index {j}")
    return arr


def _octahedron_pull_back(ax, ay, wr, wB, V, d, scale_to):
    """:func:`omniproof.model.raycast.pull_back` on the octahedron (3): clip omega_B to the boundary of
    ``scale_to * P`` along omega (from A), or scale A radially when A is not strictly inside it."""
    m = (scale_to * V - np.abs(ax) - np.abs(ay)) / d
    load_A = (np.abs(ax) + np.abs(ay) + d * np.abs(wr)) / V
    inside = load_A < scale_to
    f = np.where(inside, 1.0, scale_to / np.where(load_A > 0, load_A, 1.0))
    return ax * f, ay * f, np.where(inside, np.clip(wB, -np.abs(m), np.abs(m)), wr * f)


def control(
    xe: np.ndarray,
    ye: np.ndarray,
    theta_e: np.ndarray,
    vxr: np.ndarray,
    vyr: np.ndarray,
    wr: np.ndarray,
    *,
    V: float | np.ndarray | None = None,
    d: float | np.ndarray | None = None,
    kt: float | np.ndarray,
    eta: str | EtaFunction = "tanh",
    eta1: str | EtaFunction | None = None,
    eta2: str | EtaFunction | None = None,
    eta3: str | EtaFunction | None = None,
    variant: str = "derived",
    base: OmniBase | None = None,
    wrap_heading: bool = False,
    outside: str = "raise",
    scale_to: float = SCALE_TO,
) -> ControlResult:
    """Constrained tracking law of Sec. 3.2 (eq. 15), vectorised over broadcastable arrays.

    Parameters
    ----------
    xe, ye, theta_e : array_like
        Tracking errors of eq. (6).
    vxr, vyr, wr : array_like
        Reference inputs of eq. (4); they must lie strictly inside the admissible set (eq. 5 for some
        eps > 0), else ValueError.
    V, d : float or array_like
        Wheel-speed limit and lever arm ``d = L_x + L_y`` of the paper's robot (eq. 2, 3), > 0; scalars or
        arrays that broadcast with the errors.  Omit them when ``base`` is given.
    kt : float or array_like
        The constant gain k_t > 0 (a scalar, or one per robot: any array that broadcasts with the errors).
    eta : str or callable
        Default for eta_1, eta_2, eta_3 (``"tanh"``, ``"rational"``, ``"exp"`` or a function);
        ``eta1``/``eta2``/``eta3`` override it one by one.
    variant : {"derived", "printed"}
        The construction as derived (default) or eq. (15) exactly as printed (the paper's robot only).
    base : OmniBase, optional
        Any wheel layout: the construction runs on its polytope P by ray casting
        (:mod:`omniproof.model.raycast`); on ``OmniBase.mecanum(lx, ly, V)`` it equals ``variant="derived"``
        with ``d = lx + ly`` to rounding.  None (default): the paper's robot with ``V`` and ``d``.
    wrap_heading : bool
        Wrap theta_e to ``(-pi, pi]`` before the law (default off: the paper's law).  V of eq. (10) is then
        taken with the wrapped angle: it stays non-increasing on each side of ``theta_e = +-pi``, where the
        law switches sign, so the closed loop is discontinuous there (:mod:`omniproof.model.error_model`).
    outside : {"raise", "scale"}
        What to do where B = OA + AB of eq. (11) lies outside the admissible set (``load_B >= 1``: k_t too
        large for the errors, eq. 13, or a reference that breaks the base's reference condition).  ``"raise"``
        (default): ValueError naming the sample and its load_B.  ``"scale"``: an explicit fallback that pulls
        B back to the boundary of ``scale_to * P`` (along omega toward A, or radially when A itself is not
        strictly inside; :func:`omniproof.model.raycast.pull_back`) and runs the construction from there.  Its
        consequence: the cross term of (9) no longer cancels in Vdot, so V may increase; no proof covers it.
    scale_to : float
        ``0 < scale_to < 1``: the fraction of P that ``outside="scale"`` pulls B back to.

    Returns
    -------
    ControlResult
        Every field an array of the broadcast shape of the inputs; ``scaled`` marks where B was pulled back.

    Raises
    ------
    ValueError
        For ``V, d, kt <= 0``, non-finite or unbroadcastable arrays, an unknown ``variant`` or ``outside``,
        an eta that breaks the properties of Sec. 3.2, a reference that breaks eq. (5), or B outside the
        admissible set with ``outside="raise"``.
    """
    kt = _positive_array("kt", kt)
    variant = check_choice("variant", variant, VARIANTS)
    outside = check_choice("outside", outside, ("raise", "scale"))
    scale_to = check_open_interval("scale_to", scale_to, 0.0, 1.0)
    check_target(base, V, d, variant)
    if base is None:
        V = _positive_array("V", V)
        d = _positive_array("d", d)
    names = ("xe", "ye", "theta_e", "vxr", "vyr", "wr")
    arrays = dict(zip(names, check_arrays(xe=xe, ye=ye, theta_e=theta_e, vxr=vxr, vyr=vyr, wr=wr), strict=True))
    try:
        shape = np.broadcast_shapes(arrays["xe"].shape, np.shape(kt), np.shape(V), np.shape(d))
    except ValueError:
        raise ValueError(
            f"kt, V, d must broadcast with the errors {arrays['xe'].shape}; got kt {np.shape(kt)}, "
            f"V {np.shape(V)}, d {np.shape(d)}"
        ) from None
    if wrap_heading:
        arrays["theta_e"] = wrap_angle(arrays["theta_e"])
    if base is None:
        ref_load = (np.abs(arrays["vxr"]) + np.abs(arrays["vyr"]) + d * np.abs(arrays["wr"])) / V
    else:
        ref_load = base._load(arrays["vxr"], arrays["vyr"], arrays["wr"])
    if np.any(ref_load >= 1.0):
        j = int(np.argmax(ref_load))
        what = "(|vxr| + |vyr| + d|wr|)/V" if base is None else "max_i |a_i . (vxr, vyr, wr)| / V_i"
        raise ValueError(
            f"vxr, vyr, wr must satisfy eq. (5), {what} <= 1 - eps with eps > 0; "
            f"got load {np.ravel(ref_load)[j]:.6g} at sample {j}"
        )
    e1 = get_eta(eta1 if eta1 is not None else eta, "eta1")
    e2 = get_eta(eta2 if eta2 is not None else eta, "eta2")
    e3 = get_eta(eta3 if eta3 is not None else eta, "eta3")
    a = arrays
    if base is not None:
        out = _base_core(*a.values(), base, kt, e1, e2, e3, outside="record", scale_to=scale_to)
        load_B = out[7]
    else:
        c = np.cos(a["theta_e"])
        ax, ay = a["vxr"] * c, a["vyr"] * c
        wB = a["wr"] + kt * (a["vxr"] * a["ye"] - a["vyr"] * a["xe"]) * sinc(a["theta_e"])
        load_B = (np.abs(ax) + np.abs(ay) + d * np.abs(wB)) / V
    bad = np.broadcast_to(load_B >= 1.0, np.broadcast_shapes(np.shape(load_B), shape))
    if np.any(bad) and outside == "raise":
        j = int(np.argmax(bad.ravel()))
        raise ValueError(
            f"B = OA + AB of eq. (11) lies outside the admissible set at sample {j}: load_B = "
            f"{np.broadcast_to(load_B, bad.shape).ravel()[j]:.6g} >= 1 (k_t too large for these errors, see eq. (13), "
            "or a reference that breaks this base's reference condition); the construction needs load_B < 1. "
            "Pass outside='scale' for a fallback without proof"
        )
    scaled = np.zeros(bad.shape, dtype=bool)
    if base is not None:
        if np.any(bad):
            out = _base_core(*a.values(), base, kt, e1, e2, e3, outside="scale", scale_to=scale_to)
            scaled = np.broadcast_to(out[8], bad.shape)
        out = out[:8]
    elif np.any(bad):
        px, py, pw = _octahedron_pull_back(ax, ay, a["wr"], wB, V, d, scale_to)
        bx, by, bw = (np.where(bad, p, q) for p, q in ((px, ax), (py, ay), (pw, wB)))
        steps = _octahedron_steps(a["xe"], a["ye"], a["theta_e"], bx, by, bw, V, d, e1, e2, e3, variant)
        out = steps + (wB, load_B)
        scaled = bad
    else:
        out = _octahedron_steps(a["xe"], a["ye"], a["theta_e"], ax, ay, wB, V, d, e1, e2, e3, variant) + (wB, load_B)
    fields = np.broadcast_arrays(*out, np.zeros(shape))[:-1]
    mask = np.array(np.broadcast_to(scaled, fields[0].shape))
    return ControlResult(*(np.array(f, dtype=float) for f in fields), scaled=mask)


def control_eq9(xe, ye, theta_e, vxr, vyr, wr, *, kx, ky, k_theta, kt) -> ControlResult:
    """Unconstrained law (9) with given gains (any broadcastable arrays); no input limit applies.

    ``v_x = v_xr cos(theta_e) + k_x x_e``, ``v_y = v_yr cos(theta_e) + k_y y_e``,
    ``omega = omega_r + k_t (v_xr y_e - v_yr x_e) sin(theta_e)/theta_e + k_theta theta_e`` (eq. 9).
    ``load_B`` is returned as NaN (no octahedron is involved).
    """
    kt = check_positive("kt", kt)
    xe, ye, te, vxr, vyr, wr, kx, ky, kth = check_arrays(
        xe=xe, ye=ye, theta_e=theta_e, vxr=vxr, vyr=vyr, wr=wr, kx=kx, ky=ky, k_theta=k_theta
    )
    c = np.cos(te)
    wB = wr + kt * (vxr * ye - vyr * xe) * sinc(te)
    nan = np.full_like(wB, np.nan)
    return ControlResult(vxr * c + kx * xe, vyr * c + ky * ye, wB + kth * te, kx, ky, kth, wB, nan)
