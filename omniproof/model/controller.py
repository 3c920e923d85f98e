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
then the derived inputs satisfy eq. (3) (claim ``eq15-inside``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..util.validate import check_arrays, check_choice, check_positive
from .eta import EtaFunction, get_eta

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
        Octahedron load of B; the construction needs ``load_B < 1`` (claim ``eq13-B-inside``).
    """

    vx: np.ndarray
    vy: np.ndarray
    omega: np.ndarray
    kx: np.ndarray
    ky: np.ndarray
    k_theta: np.ndarray
    omega_B: np.ndarray
    load_B: np.ndarray


def _control_core(xe, ye, te, vxr, vyr, wr, V, d, kt, eta1, eta2, eta3, variant):
    """Unvalidated arrays-in, arrays-out law (the simulators call this in their inner loop).

    Returns the tuple ``(vx, vy, omega, kx, ky, k_theta, omega_B, load_B)`` (the fields of
    :class:`ControlResult`, in order).  Each gain is the step of the construction divided by its
    error (``BC / x_e``, ``CD / y_e``, ``DE / theta_e``), 0 where the error is exactly 0.
    """
    c = np.cos(te)
    ax = vxr * c
    ay = vyr * c
    wB = wr + kt * (vxr * ye - vyr * xe) * sinc(te)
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
    load_B = (np.abs(ax) + np.abs(ay) + d * np.abs(wB)) / V
    return vx, vy, omega, kx, ky, kth, wB, load_B


def control(
    xe: np.ndarray,
    ye: np.ndarray,
    theta_e: np.ndarray,
    vxr: np.ndarray,
    vyr: np.ndarray,
    wr: np.ndarray,
    *,
    V: float,
    d: float,
    kt: float,
    eta: str | EtaFunction = "tanh",
    eta1: str | EtaFunction | None = None,
    eta2: str | EtaFunction | None = None,
    eta3: str | EtaFunction | None = None,
    variant: str = "derived",
) -> ControlResult:
    """Constrained tracking law of Sec. 3.2 (eq. 15), vectorised over broadcastable arrays.

    Parameters
    ----------
    xe, ye, theta_e : array_like
        Tracking errors of eq. (6).
    vxr, vyr, wr : array_like
        Reference inputs of eq. (4); they must lie strictly inside the octahedron
        (eq. 5 for some eps > 0), else ValueError.
    V, d, kt : float
        Wheel-speed limit, lever arm ``d = L_x + L_y``, and the constant gain k_t; all > 0.
    eta : str or callable
        Default for eta_1, eta_2, eta_3 (``"tanh"``, ``"rational"``, ``"exp"`` or a function);
        ``eta1``/``eta2``/``eta3`` override it one by one.
    variant : {"derived", "printed"}
        The construction as derived (default) or eq. (15) exactly as printed.

    Returns
    -------
    ControlResult
        Every field an array of the broadcast shape of the six inputs.

    Raises
    ------
    ValueError
        For ``V, d, kt <= 0``, non-finite or unbroadcastable arrays, an unknown ``variant``, an eta
        that breaks the properties of Sec. 3.2, or a reference that breaks eq. (5).
    """
    V = check_positive("V", V)
    d = check_positive("d", d)
    kt = check_positive("kt", kt)
    variant = check_choice("variant", variant, VARIANTS)
    names = ("xe", "ye", "theta_e", "vxr", "vyr", "wr")
    arrays = dict(zip(names, check_arrays(xe=xe, ye=ye, theta_e=theta_e, vxr=vxr, vyr=vyr, wr=wr), strict=True))
    ref_load = (np.abs(arrays["vxr"]) + np.abs(arrays["vyr"]) + d * np.abs(arrays["wr"])) / V
    if np.any(ref_load >= 1.0):
        j = int(np.argmax(ref_load))
        raise ValueError(
            "vxr, vyr, wr must satisfy eq. (5), (|vxr| + |vyr| + d|wr|)/V <= 1 - eps with eps > 0; "
            f"got load {ref_load.ravel()[j]:.6g} at sample {j}"
        )
    e1 = get_eta(eta1 if eta1 is not None else eta, "eta1")
    e2 = get_eta(eta2 if eta2 is not None else eta, "eta2")
    e3 = get_eta(eta3 if eta3 is not None else eta, "eta3")
    out = _control_core(*arrays.values(), V, d, kt, e1, e2, e3, variant)
    return ControlResult(*(np.array(a, dtype=float) for a in np.broadcast_arrays(*out)))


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
