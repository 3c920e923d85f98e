"""Kinematics of the four-wheel omnidirectional robot: paper eq. (1), (2) and (4).

Eq. (1) (robot) and eq. (4) (reference) share one form::

    d/dt (x, y, theta) = R(theta) (v_x, v_y, omega),   R(theta) = [[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]]

Eq. (2) maps the body velocity to the four wheel speeds, with ``d = L_x + L_y``::

    (v_1w, v_2w, v_3w, v_4w) = W(d) (v_x, v_y, omega),
    W(d) = [[1, -1, -d], [1, 1, d], [1, 1, -d], [1, -1, d]]

The module offers both a symbolic (sympy) and a numeric (numpy) form of each.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from ..util.validate import check_arrays, check_positive

__all__ = [
    "rotation",
    "kinematic_model",
    "wheel_matrix",
    "wheel_speeds",
    "body_to_world",
    "octahedron_vertices",
    "so3_residuals",
]


def rotation(theta: sp.Expr) -> sp.Matrix:
    """Rotation R(theta) of eq. (1)/(4), body frame to world frame, as a sympy 3x3 matrix.

    Parameters
    ----------
    theta : sympy expression
        Heading angle.
    """
    c, s = sp.cos(theta), sp.sin(theta)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def kinematic_model(theta: sp.Expr, vx: sp.Expr, vy: sp.Expr, omega: sp.Expr) -> sp.Matrix:
    """Right-hand side of eq. (1): (xdot, ydot, thetadot) = R(theta) (v_x, v_y, omega)."""
    return rotation(theta) * sp.Matrix([vx, vy, omega])


def wheel_matrix(d: sp.Expr | float) -> sp.Matrix:
    """Matrix W(d) of eq. (2): wheel speeds = W(d) (v_x, v_y, omega), as a sympy matrix."""
    return sp.Matrix([[1, -1, -d], [1, 1, d], [1, 1, -d], [1, -1, d]])


def wheel_speeds(vx: np.ndarray, vy: np.ndarray, omega: np.ndarray, *, d: float) -> np.ndarray:
    """Wheel speeds of eq. (2) for broadcastable arrays of body velocities.

    ``v_1w = v_x - v_y - d omega``, ``v_2w = v_x + v_y + d omega``,
    ``v_3w = v_x + v_y - d omega``, ``v_4w = v_x - v_y + d omega``.

    Returns
    -------
    numpy.ndarray
        Shape ``(4,) + broadcast shape``; row ``i - 1`` is ``v_iw``.
    """
    d = check_positive("d", d)
    vx, vy, omega = check_arrays(vx=vx, vy=vy, omega=omega)
    dw = d * omega
    return np.stack([vx - vy - dw, vx + vy + dw, vx + vy - dw, vx - vy + dw])


def body_to_world(theta: np.ndarray, vx: np.ndarray, vy: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Numeric eq. (1): world-frame rates (xdot, ydot, thetadot), shape ``(3,) + broadcast shape``."""
    theta, vx, vy, omega = check_arrays(theta=theta, vx=vx, vy=vy, omega=omega)
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([c * vx - s * vy, s * vx + c * vy, omega])


def octahedron_vertices(*, V: float, d: float) -> np.ndarray:
    """The six vertices of the admissible-input octahedron of eq. (3) in (v_x, v_y, omega) space.

    ``(+-V, 0, 0)``, ``(0, +-V, 0)``, ``(0, 0, +-V/d)``; shape ``(6, 3)``.
    """
    V = check_positive("V", V)
    d = check_positive("d", d)
    w = V / d
    return np.array([[V, 0, 0], [-V, 0, 0], [0, V, 0], [0, -V, 0], [0, 0, w], [0, 0, -w]], dtype=float)


def so3_residuals(R: sp.Matrix) -> tuple[sp.Matrix, sp.Expr]:
    """Symbolic test that ``R`` is a rotation (eq. 1): ``(simplify(R^T R - I), simplify(det R - 1))``.

    Both are zero exactly when ``R`` is in SO(3); for :func:`rotation` they simplify to zero for every theta.
    """
    n = R.shape[0]
    return sp.simplify(R.T * R - sp.eye(n)), sp.simplify(R.det() - 1)
