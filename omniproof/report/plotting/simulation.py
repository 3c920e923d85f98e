"""Figures of the Sec. 4 runs: Fig. 3 (trajectory and tracking errors of eq. 6), Fig. 4 (reference
and robot inputs of eq. 4 and 15), the octahedron load of eq. (3) and the wheel speeds of eq. (2).

Every function draws on a given :class:`matplotlib.figure.Figure` (or makes one with a fixed
``figsize``) using the object API only, and returns the figure.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ...simulation.closed_loop import SimResult

__all__ = [
    "FIGSIZE",
    "plot_trajectory_errors",
    "plot_inputs",
    "plot_load",
    "plot_wheel_speeds",
    "save_sec4_figures",
]

#: Fixed figure sizes (inches) so that notebook outputs reproduce.
FIGSIZE = {"fig3": (11.0, 4.2), "fig4": (11.0, 7.0), "load": (8.0, 3.2), "wheels": (8.0, 3.6)}


def _fig(fig: Figure | None, key: str) -> Figure:
    return Figure(figsize=FIGSIZE[key]) if fig is None else fig


def _check_robot(result: SimResult, robot: int) -> int:
    if not isinstance(robot, (int, np.integer)) or not 0 <= robot < result.n_robots:
        raise ValueError(f"robot must be an integer in [0, {result.n_robots - 1}]; got {robot!r}")
    return int(robot)


def plot_trajectory_errors(result: SimResult, *, robot: int = 0, fig: Figure | None = None) -> Figure:
    """Fig. 3: the path (x, y) against the reference (x_r, y_r), and x_e, y_e, theta_e (eq. 6) over time."""
    j = _check_robot(result, robot)
    fig = _fig(fig, "fig3")
    ax1, ax2 = fig.subplots(1, 2)
    ax1.plot(result.x_r[:, j], result.y_r[:, j], "k--", lw=1.2, label="reference $(x_r, y_r)$")
    ax1.plot(result.x[:, j], result.y[:, j], "C0", lw=1.5, label="robot $(x, y)$")
    ax1.plot(result.x[0, j], result.y[0, j], "C0o", ms=5)
    ax1.set_xlabel("x [m]")
    ax1.set_ylabel("y [m]")
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.set_title("trajectory")
    ax1.legend(loc="upper right", fontsize=8)
    ax2.plot(result.t, result.x_e[:, j], label="$x_e$ [m]")
    ax2.plot(result.t, result.y_e[:, j], label="$y_e$ [m]")
    ax2.plot(result.t, result.theta_e[:, j], label=r"$\theta_e$ [rad]")
    ax2.axhline(0.0, color="0.6", lw=0.8)
    ax2.set_xlabel("t [s]")
    ax2.set_title("tracking errors (6)")
    ax2.legend(fontsize=8)
    fig.suptitle(f"Sec. 4, Fig. 3: law (15) {result.variant}, eta = {result.eta}, dt = {result.dt:g} s")
    fig.tight_layout()
    return fig


def plot_inputs(result: SimResult, *, robot: int = 0, fig: Figure | None = None) -> Figure:
    """Fig. 4: reference inputs (v_xr, v_yr, omega_r) of eq. (4) and robot inputs (v_x, v_y, omega) of (15)."""
    j = _check_robot(result, robot)
    fig = _fig(fig, "fig4")
    axes = fig.subplots(3, 1, sharex=True)
    rows = (
        (result.v_xr, result.vx, "$v_x$ [m/s]", "$v_{xr}$"),
        (result.v_yr, result.vy, "$v_y$ [m/s]", "$v_{yr}$"),
        (result.omega_r, result.omega, r"$\omega$ [rad/s]", r"$\omega_r$"),
    )
    for ax, (ref, rob, lab, rlab) in zip(axes, rows, strict=True):
        ax.plot(result.t, ref[:, j], "k--", lw=1.2, label=f"reference {rlab}")
        ax.plot(result.t, rob[:, j], "C1", lw=1.3, label=f"input {lab.split()[0]}")
        ax.set_ylabel(lab)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Sec. 4, Fig. 4: tracking velocity and control inputs")
    fig.tight_layout()
    return fig


def plot_load(result: SimResult, *, robot: int = 0, fig: Figure | None = None) -> Figure:
    """Octahedron load ``(|v_x| + |v_y| + d|omega|)/V`` (eq. 3; <= 1 inside) and the load of B (eq. 11)."""
    j = _check_robot(result, robot)
    fig = _fig(fig, "load")
    ax = fig.subplots()
    ax.plot(result.t, result.load[:, j], "C2", label="load of $(v_x, v_y, \\omega)$")
    ax.plot(result.t, result.load_B[:, j], "C4", lw=1.0, label="load of B")
    ax.axhline(1.0, color="r", lw=1.0, ls="--", label="boundary (3)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("load")
    ax.set_ylim(0.0, max(1.1, float(np.max(result.load[:, j])) * 1.05))
    ax.set_title(f"octahedron load, max over every step {result.max_load[j]:.4f}")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig


def plot_wheel_speeds(result: SimResult, *, robot: int = 0, fig: Figure | None = None) -> Figure:
    """The four wheel speeds of eq. (2) and the limit ``|v_iw| <= V`` (a run on a base: its n rim speeds and limits)."""
    j = _check_robot(result, robot)
    fig = _fig(fig, "wheels")
    ax = fig.subplots()
    for i in range(result.wheel.shape[1]):
        ax.plot(result.t, result.wheel[:, i, j], lw=1.1, label=f"$v_{{{i + 1}w}}$")
    limits = [float(result.V[j])] if result.base is None else sorted(set(result.base.limits.tolist()))
    for k, V in enumerate(limits):
        ax.axhline(V, color="r", lw=1.0, ls="--", label="$\\pm V$" if k == 0 else None)
        ax.axhline(-V, color="r", lw=1.0, ls="--")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("wheel speed [m/s]")
    ax.set_title(f"wheel speeds (2), max |v_iw| over every step {result.max_wheel_speed[j]:.4f} m/s")
    ax.legend(loc="upper right", fontsize=8, ncol=5)
    fig.tight_layout()
    return fig


def save_sec4_figures(result: SimResult, out_dir: str | Path, *, robot: int = 0, dpi: int = 110) -> dict[str, str]:
    """Write the four figures as PNG files into ``out_dir``; return their paths by name."""
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(
            f"out_dir must be a directory that can be created; got {str(out_dir)!r} ({exc.strerror})"
        ) from None
    tag = f"{result.variant}_{result.eta}"
    makers = {
        "fig3_trajectory_errors": plot_trajectory_errors,
        "fig4_inputs": plot_inputs,
        "load": plot_load,
        "wheel_speeds": plot_wheel_speeds,
    }
    paths = {}
    for name, make in makers.items():
        fig = make(result, robot=robot)
        path = out / f"sec4_{name}_{tag}.png"
        try:
            fig.savefig(path, dpi=dpi)
        except OSError as exc:
            raise ValueError(f"out_dir must be writable; cannot write {str(path)!r} ({exc.strerror})") from None
        paths[name] = str(path)
    return paths
