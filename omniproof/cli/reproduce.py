"""``omniproof reproduce``: the Sec. 4 simulation (reference eq. (4), errors (6), law (15), Figs. 3-4),
see :mod:`omniproof.simulation.sec4`; the figures come from :mod:`omniproof.report.plotting.simulation`."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict

from ..model.controller import VARIANTS
from ..model.eta import ETAS
from ..model.paper import SEC4
from ..model.references import sec4_reference
from ..simulation.closed_loop import initial_errors
from ..simulation.sec4 import default_dt, run_sec4, summarize
from ..util import config

__all__ = ["add_cli"]

_DESCRIPTION = (
    f"Simulate Sec. 4 of the paper: the reference x_r = 0.75 sin(2 pi t/45), y_r = sin(4 pi t/45), "
    f"theta_r = pi cos(pi t/16)/4, initial pose {SEC4.pose0}, V = {SEC4.V:g}, d = {SEC4.d:g}, "
    f"eps = {SEC4.eps:g}, alpha = {SEC4.alpha:g}, mu = {SEC4.mu:g}, k_t from the closed form after (13), "
    f"T = {SEC4.T:g} s (the paper does not state T), classical RK4. Prints the errors, the largest "
    "octahedron load (3) and whether V of eq. (10) never increased, and writes Figs. 3-4 and two more "
    "figures (load, wheel speeds) as PNG."
)


def _cmd(args: argparse.Namespace) -> int:
    if args.fast:
        config.set_fast_mode(True)
    from ..report.plotting.simulation import save_sec4_figures

    res = run_sec4(eta=args.eta, variant=args.variant)
    if res.engine_note:  # the fast kernel could not run it: say so, the numbers come from the numpy path
        print(f"omniproof reproduce: note: {res.engine_note}", file=sys.stderr)
    s = summarize(res)
    figures = save_sec4_figures(res, args.out)
    if args.json:
        out = s.to_dict()
        out["engine"] = {"path": res.engine, "note": res.engine_note}
        out["figures"] = figures
        out["setup"] = asdict(SEC4) | {"pose0": list(SEC4.pose0)}
        print(json.dumps(out, indent=2))
        return 0
    e0 = initial_errors(sec4_reference(), SEC4.pose0)
    print(f"Sec. 4 ({s.variant} law, eta = {s.eta}, RK4 dt = {s.dt:g} s, T = {s.T:g} s)")
    print(f"  initial errors (6): ({e0.x_e[0]:.4f}, {e0.y_e[0]:.4f}, {e0.theta_e[0]:.4f})   k_t = {s.kt:.4e}")
    print(f"  max octahedron load {s.max_load:.4f} ({'inside' if s.inside else 'OUTSIDE'} eq. 3)")
    print(f"  max wheel speed {s.max_wheel_speed:.4f} m/s (V = {SEC4.V:g})")
    print(f"  final errors ({', '.join(f'{v:.1e}' for v in s.final_error)}); time to 1e-3: {s.time_to_tol:.2f} s")
    print(f"  V(t) non-increasing: {s.lyapunov_nonincreasing} (max step increase {s.lyapunov_max_increase:.1e})")
    for k, v in figures.items():
        print(f"  figure {k}: {v}")
    return 0


def add_cli(sub: argparse._SubParsersAction) -> None:
    """Register the ``reproduce`` subcommand."""
    p = sub.add_parser(
        "reproduce",
        help="run the Sec. 4 simulation and write Figs. 3-4",
        description=_DESCRIPTION,
        epilog="exit codes: 0 done, 2 bad input (for example a directory that cannot be made), 130 interrupted",
    )
    p.add_argument("--out", default="omniproof-sec4", metavar="DIR", help="directory for the PNG figures")
    p.add_argument("--eta", default="tanh", choices=tuple(ETAS), help="eta_1 = eta_2 = eta_3")
    p.add_argument("--variant", default="derived", choices=VARIANTS, help="law (15) as derived or exactly as printed")
    with config.forced(False):
        full = default_dt()
    with config.forced(True):
        fast = default_dt()
    p.add_argument("--fast", action="store_true", help=f"RK4 step {fast:g} s instead of {full:g} s")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_cmd)
