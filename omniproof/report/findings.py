"""The ``verify --report`` section *Findings beyond the paper*: the law (15) against baselines (issue 9).

Not a paper claim and not in the claim registry: the law of eq. (15) against law (9) with constant gains
and clipping or scaling, and an NMPC, under the same wheel limit, sampled at a control period, with pose
noise and motor lag (:mod:`omniproof.simulation.study`).  Its cost is bounded: it always runs at the
fast-mode sizes (:func:`omniproof.util.config.forced`), whatever mode ``verify`` runs in: Sec. 4 over
4 s (all parts) and the first 4 Monte Carlo draws over 30 s (head to head at 10 ms), under a minute on
this machine; the full-mode figures are in the README (``omniproof compare --study``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..claims.montecarlo import SEED
from ..util import config

__all__ = ["findings_section", "SECTION_TITLE"]

SECTION_TITLE = "Findings beyond the paper: is the design worth it?"


def findings_section(outdir: str | Path, *, sec4: dict[str, Any] | None = None, montecarlo: bool = True) -> list[str]:
    """Markdown lines of the section, its figures written into ``outdir``.

    ``sec4`` overrides keyword arguments of :func:`omniproof.simulation.study.run_study` for the Sec. 4
    study (the tests shrink it); ``montecarlo=False`` leaves the Monte Carlo table out.
    """
    from ..report.plotting.compare import save_figures
    from ..simulation.compare import run_rows, run_traces
    from ..simulation.study import head_to_head, rows_markdown, run_study

    out = Path(outdir)
    with config.forced(True):
        st = run_study("sec4", seed=SEED, **(sec4 or {}))
        traces = run_traces([(r.law, r.gain) for r in st.head_to_head()], seed=SEED, horizon=st.horizon)
        figs = save_figures(st, traces, out)
        mc = run_rows("montecarlo", st.laws, seed=SEED, period=st.period) if montecarlo else []
    lines = [
        f"## {SECTION_TITLE}",
        "",
        "*Not a paper claim. Simulation evidence, not proof.* The paper's law (15), as derived and as printed, "
        "against law (9) with constant gains and each wheel speed clipped (`eq9-clip`) or all scaled by one factor "
        "(`eq9-scale`), and a nonlinear MPC (`nmpc`, casadi Opti + IPOPT, hard wheel limits), all under the same "
        "wheel limit, computed at a control period and held (zero-order hold), the robot moved by RK4 substeps of "
        "at most 1 ms. The constant gain is chosen by a rule (smallest mean IAE among the gains of the sweep that "
        "converge in every run and keep the limit), never by hand.",
        "",
        f"**Sizes: fast mode, computed by this report** (seed {SEED}): Sec. 4 over {st.horizon:g} s with every part "
        "(gain sweep, periods, noise, lag); the Monte Carlo head to head on the first "
        f"{mc[0].runs if mc else 0} draws of `omniproof montecarlo --seed {SEED}`. The full-mode figures "
        "(Sec. 4 over 60 s, 1,000 Monte Carlo draws, 30 hard cases) are in the README; run "
        "`omniproof compare --scenario montecarlo --study --out DIR` to reproduce them.",
        "",
        st.markdown(),
        "",
    ]
    if mc:
        lines += [rows_markdown(head_to_head(mc, _best(mc)), title="Monte Carlo draws, h = 10 ms"), ""]
    worst = {f"{r.scenario} {r.law}": r.worst for r in st.head_to_head() + (head_to_head(mc, _best(mc)) if mc else [])}
    lines += ["**Worst runs**, one per line; each replays alone with `omniproof compare --replay 'LINE'`:", "", "```"]
    lines += [json.dumps({"worst": w}, separators=(",", ":")) for w in worst.values()]
    lines += ["```", ""]
    for fname, caption in figs:
        lines += [f"![{caption}]({fname})", "", f"*{caption}*", ""]
    return lines


def _best(rows) -> dict:
    from ..simulation.compare import best_gain

    out = {}
    for law in ("eq9-clip", "eq9-scale"):
        b = best_gain(rows, law)
        out[law] = None if b is None else b.gain
    return out
