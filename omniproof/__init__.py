"""omniproof: machine checks of every claim of *Trajectory Tracking Control for Omnidirectional
Mobile Robots with Input Constraints*.

Helpers carry the paper's names and equation numbers:

- :mod:`omniproof.kinematics`  eq. (1), (2), (4): rotation, wheel speeds, octahedron vertices
- :mod:`omniproof.constraints` eq. (3), (5): octahedron load, reference margin check
- :mod:`omniproof.error_model` eq. (6), (7): tracking errors and their dynamics
- :mod:`omniproof.lyapunov`    eq. (10): Lyapunov function and its derivative under (9)
- :mod:`omniproof.gains`       eq. (13), (14): the k_t bound and its closed form
- :mod:`omniproof.eta`         Sec. 3.2: admissible eta functions
- :mod:`omniproof.controller`  eq. (9), (11), (15): the control laws
- :mod:`omniproof.kt_bound`, :mod:`omniproof.chain`  eq. (13), (14) derived; the Sec. 3.2 chain proved
- :mod:`omniproof.construction`, :mod:`omniproof.proofs`  eq. (11), (15) derived; z3 lemmas
- :mod:`omniproof.references`, :mod:`omniproof.simulation`, :mod:`omniproof.casadi_ref`  Sec. 4 runs
- :mod:`omniproof.montecarlo`, :mod:`omniproof.fastsim`, :mod:`omniproof.bench`  at scale, fast
- :mod:`omniproof.paper`       the Sec. 4 set-up; :mod:`omniproof.claims` the registry ``verify`` runs
"""

from .config import fast_mode, set_fast_mode
from .constraints import ReferenceCheck, check_reference, octahedron_load, require_reference
from .controller import ControlResult, control, control_eq9, sinc
from .error_model import TrackingErrors, error_dynamics, tracking_errors
from .eta import ETAS, check_eta, get_eta
from .gains import kt_alpha_inside, kt_closed_form, kt_from_bound, lyapunov
from .kinematics import body_to_world, octahedron_vertices, rotation, wheel_matrix, wheel_speeds
from .paper import SEC4
from .references import SinusoidReference, check_feasible, random_reference, sec4_reference
from .simulation import SimResult, initial_errors, kt_sec4, simulate

__version__ = "0.1.0"

__all__ = [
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
