"""Replay of one Monte Carlo trajectory from its JSON case alone, and the witness state of a violation.

A :class:`~omniproof.simulation.montecarlo.Case` holds everything one trajectory needs (parameters, reference
coefficients, initial pose, eta choice, k_t, dt, horizon); :func:`replay` re-simulates it and
reproduces the campaign's numbers; :func:`witness` re-records every step, finds the worst state of a
kind (load, Lyapunov increase, gain, convergence) and recomputes it through :func:`omniproof.control`
with the exact Vdot of eq. (7) under (9).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..model.controller import ControlResult, _control_core, control
from ..model.eta import get_eta
from ..model.raycast import _base_core
from ..util.validate import check_choice
from .montecarlo import (
    Case,
    TrajectoryResult,
    _simulate_batch,
)

__all__ = ["Witness", "load_case", "replay", "witness"]


def load_case(spec: str | dict[str, Any] | Case) -> Case:
    """A case from a :class:`Case`, a dict, JSON text or a JSON file path.

    A campaign summary is accepted too (its ``"worst"`` case is taken), and so is a k_t probe
    summary (its ``"worst"`` case).
    """
    if isinstance(spec, Case):
        return spec
    if isinstance(spec, str):
        text = spec.strip()
        if not text.startswith("{"):
            path = Path(text)
            if not path.is_file():
                raise ValueError(f"replay must be a JSON object or the path of a JSON file; no file {text!r}")
            text = path.read_text()
        try:
            spec = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"replay is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    if isinstance(spec, dict) and "reference" not in spec and isinstance(spec.get("worst"), dict):
        spec = spec["worst"]
    return Case.from_dict(spec)


def replay(case: str | dict[str, Any] | Case) -> TrajectoryResult:
    """Re-simulate one trajectory alone from its case and return what it measured.

    The numbers equal those of the campaign (the simulator works elementwise over robots).
    """
    c = load_case(case)
    _, (res,) = _simulate_batch([replace(c, result=None)])
    return res


@dataclass(frozen=True)
class Witness:
    """A state on a replayed trajectory where a check is worst, re-evaluated through :func:`omniproof.control`.

    Attributes
    ----------
    kind : str
        ``"load"`` (largest input load), ``"lyapunov"`` (largest Vdot) or ``"gain"`` (smallest gain).
        (Where B of eq. (11) lies outside P, a k_t probe case, :func:`omniproof.control` refuses the state and
        the law is evaluated with B as it is, as the simulator applied it.)
    t : float
        Step time of the state.
    x_e, y_e, theta_e, v_xr, v_yr, omega_r : float
        Errors (eq. 6) and reference inputs (eq. 4) there.
    vx, vy, omega : float
        Inputs of the law there, recomputed by :func:`omniproof.control`.
    load : float
        ``(|v_x| + |v_y| + d|omega|)/V`` from those inputs (eq. 3).
    vdot : float
        ``x_e xdot_e + y_e ydot_e + theta_e thetadot_e / k_t`` with the error dynamics (7): the exact
        derivative of V (eq. 10) at that state, free of integration error.
    kx, ky, k_theta : float
        Gains returned by :func:`omniproof.control` there.
    value : float
        The quantity of ``kind``: load, vdot, or ``min(kx, ky, k_theta)``.
    """

    kind: str
    t: float
    x_e: float
    y_e: float
    theta_e: float
    v_xr: float
    v_yr: float
    omega_r: float
    vx: float
    vy: float
    omega: float
    load: float
    vdot: float
    kx: float
    ky: float
    k_theta: float
    value: float

    def to_dict(self) -> dict[str, float | str]:
        """JSON-ready dict."""
        return dict(self.__dict__)


def _vdot(xe, ye, te, vxr, vyr, wr, vx, vy, w, kt):
    """Exact ``dV/dt`` of eq. (10) along the error dynamics (7)."""
    xd = vxr * np.cos(te) - vyr * np.sin(te) + w * ye - vx
    yd = vxr * np.sin(te) + vyr * np.cos(te) - w * xe - vy
    td = wr - w
    return xe * xd + ye * yd + te * td / kt


def _raw_law(c: Case, p: list[float]) -> ControlResult:
    """The law at one state with B as it is (``outside="record"``), as the simulator applies it."""
    e = [get_eta(n) for n in c.etas]
    args = [np.asarray(v, dtype=float) for v in p]
    if c.base is None:
        out = _control_core(*args, c.V, c.d, c.kt, *e, c.variant)
    else:
        out = _base_core(*args, c.base, c.kt, *e, "record")[:8]
    return ControlResult(*(np.asarray(a, dtype=float) for a in out))


def witness(case: str | dict[str, Any] | Case, kind: str = "load") -> Witness:
    """Replay ``case`` recording every step and return the state where ``kind`` is worst.

    The state's inputs, load, gains and exact Vdot are recomputed by :func:`omniproof.control` (the
    validated numpy implementation), so a violation shown here is a concrete counterexample.
    """
    kind = check_choice("kind", kind, ("load", "lyapunov", "gain"))
    c = load_case(case)
    if kind == "load" and c.result is not None:
        # the worst load is at that step: stop there (one step when it is at t = 0)
        c = replace(c, horizon=max(c.result.max_load_time, c.dt))
    c = replace(c, result=None)
    sim, _ = _simulate_batch([c], record_every=1)
    xe, ye, te = sim.x_e[:, 0], sim.y_e[:, 0], sim.theta_e[:, 0]
    vxr, vyr, wr = sim.v_xr[:, 0], sim.v_yr[:, 0], sim.omega_r[:, 0]
    if kind == "load":
        k = int(np.argmax(sim.load[:, 0]))
    elif kind == "lyapunov":
        vd = _vdot(xe, ye, te, vxr, vyr, wr, sim.vx[:, 0], sim.vy[:, 0], sim.omega[:, 0], c.kt)
        k = int(np.argmax(vd))
    else:
        k = int(np.argmin(np.minimum(np.minimum(sim.kx[:, 0], sim.ky[:, 0]), sim.k_theta[:, 0])))
    p = [float(a[k]) for a in (xe, ye, te, vxr, vyr, wr)]
    on = {"V": c.V, "d": c.d} if c.base is None else {"base": c.base}
    if float(sim.load_B[k, 0]) < 1.0:
        u = control(*p, **on, kt=c.kt, eta1=c.eta1, eta2=c.eta2, eta3=c.eta3, variant=c.variant)
    else:  # B outside P (a k_t probe case): control() refuses it; the simulator's raw law ("record") is the input
        u = _raw_law(c, p)
    vx, vy, w = float(u.vx), float(u.vy), float(u.omega)
    load = (abs(vx) + abs(vy) + c.d * abs(w)) / c.V if c.base is None else float(c.base.load(vx, vy, w))
    vdot = float(_vdot(*p, vx, vy, w, c.kt))
    kx, ky, kth = float(u.kx), float(u.ky), float(u.k_theta)
    value = {"load": load, "lyapunov": vdot, "gain": min(kx, ky, kth)}[kind]
    return Witness(kind, float(sim.t[k]), *p, vx, vy, w, load, vdot, kx, ky, kth, value)
