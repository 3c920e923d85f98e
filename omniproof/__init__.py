"""omniproof: machine checks of every claim of *Trajectory Tracking Control for Omnidirectional
Mobile Robots with Input Constraints*.

The package is layered; a layer imports only the layers above it in this list (a test pins it):

- :mod:`omniproof.util`        validation, the fast-mode switch, progress bars
- :mod:`omniproof.model`       eq. (1)-(15) as numeric and symbolic functions: kinematics, octahedron,
  error model, k_t, eta, the control laws, reference trajectories, the Sec. 4 set-up
- :mod:`omniproof.symbolic`    sympy derivations of eq. (7), (10), (13), (14), (15)
- :mod:`omniproof.proofs`      z3 obligations: eq. (2)-(3), the chain after (13), the construction (15)
- :mod:`omniproof.simulation`  RK4 (numpy and numba), casadi reference, Sec. 4, sampling, Monte Carlo
- :mod:`omniproof.claims`      the registry: one check per claim, the verdict computed
- :mod:`omniproof.report`      the Markdown report and the figures
- :mod:`omniproof.cli`         the ``omniproof`` command

The names below are the public helpers, importable as ``import omniproof as op; op.control(...)``.
"""

from .model.base import OmniBase
from .model.constraints import ReferenceCheck, check_reference, octahedron_load, require_reference
from .model.controller import ControlResult, control, control_eq9, sinc
from .model.error_model import TrackingErrors, error_dynamics, tracking_errors, wrap_angle
from .model.eta import ETAS, check_eta, get_eta
from .model.gains import kt_alpha_inside, kt_closed_form, kt_from_bound, lyapunov
from .model.kinematics import body_to_world, octahedron_vertices, rotation, wheel_matrix, wheel_speeds
from .model.paper import SEC4
from .model.references import (
    CallableReference,
    Reference,
    SinusoidReference,
    SplineReference,
    check_feasible,
    check_reference_condition,
    random_reference,
    sec4_reference,
)
from .simulation.closed_loop import SimResult, initial_errors, kt_sec4, simulate
from .util.config import fast_mode, set_fast_mode
from .util.version import __version__ as __version__

__all__ = [
    "OmniBase",
    "Reference",
    "CallableReference",
    "SplineReference",
    "check_reference_condition",
    "wrap_angle",
    "SEC4",
    "SimResult",
    "SinusoidReference",
    "TrackingErrors",
    "check_feasible",
    "error_dynamics",
    "initial_errors",
    "kt_sec4",
    "random_reference",
    "sec4_reference",
    "simulate",
    "tracking_errors",
    "ControlResult",
    "ETAS",
    "ReferenceCheck",
    "body_to_world",
    "check_eta",
    "check_reference",
    "control",
    "control_eq9",
    "fast_mode",
    "get_eta",
    "kt_alpha_inside",
    "kt_closed_form",
    "kt_from_bound",
    "lyapunov",
    "octahedron_load",
    "octahedron_vertices",
    "require_reference",
    "rotation",
    "set_fast_mode",
    "sinc",
    "wheel_matrix",
    "wheel_speeds",
]
