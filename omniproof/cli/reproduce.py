"""``omniproof reproduce``: the Sec. 4 simulation (Figs. 3-4), see :mod:`omniproof.simulation.sec4`."""

from __future__ import annotations

import argparse
import json

from ..model.controller import VARIANTS
from ..model.eta import ETAS
from ..model.paper import SEC4
from ..model.references import sec4_reference
from ..simulation.closed_loop import initial_errors
from ..simulation.sec4 import run_sec4, summarize
from ..util import config

__all__ = ["add_cli"]


def _cmd(args: argparse.Namespace) -> int:
    if args.fast:
        config.set_fast_mode(True)
    from ..report.plotting.simulation import save_sec4_figures

    res = run_sec4(eta=args.eta, variant=args.variant)
    s = summarize(res)
    figures = save_sec4_figures(res, args.out)
    if args.json:
        out = s.to_dict()
        out["figures"] = figures
        out["setup"] = SEC4.__dict__ | {"pose0": list(SEC4.pose0)}
        print(json.dumps(out, indent=2))
    else:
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
    p = sub.add_parser("reproduce", help="run the Sec. 4 simulation and write Figs. 3-4")
    p.add_argument("--out", default="omniproof-sec4", metavar="DIR", help="directory for the PNG figures")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--eta", default="tanh", choices=tuple(ETAS), help="eta_1 = eta_2 = eta_3 (default tanh)")
    p.add_argument("--variant", default="derived", choices=VARIANTS, help="law (15) as derived or as printed")
    p.add_argument("--fast", action="store_true", help="dt = 1e-2 s instead of 2e-3 s")
    p.set_defaults(func=_cmd)
