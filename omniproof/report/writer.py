"""``omniproof verify --report DIR``: a Markdown report of every claim, with figures.

The report holds the verdict table (the same as the terminal's), then one section per claim: the
statement as printed, the method and its assumptions, the verdict and evidence, the corrected form
where there is one, the counterexample as numbers, and the check's own details (derivations,
obligations with solver times).  Figures are written as PNG beside ``report.md``.

Every solver obligation is also written as a standard SMT-LIB 2.6 file into ``smt/`` (the exact text cvc5
checked; :func:`omniproof.proofs.smtlib.to_smtlib`), named after the obligation, with ``smt/index.json``:
one entry per (claim, obligation) with the file, both solvers' answers, ``hypotheses_sat`` and the seconds.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from pathlib import Path

from ..claims import ClaimResult
from ..claims.obligations import obligation_table

__all__ = ["write_report", "write_smt", "smt_file_stem", "FIGURES"]


def _fig_octahedron():
    from ..model.paper import SEC4
    from .plotting.octahedron import plot_octahedron

    return plot_octahedron(V=SEC4.V, d=SEC4.d).figure


def _fig_construction():
    from .plotting.construction import plot_construction

    return plot_construction()[0].figure


def _sec4_run():
    from ..simulation.sec4 import run_sec4

    return run_sec4()


def _fig_sec4(name: str):
    from .plotting import simulation as ps

    return getattr(ps, name)(_sec4_run())


#: Report figures: (file name, caption, function returning a matplotlib Figure).
FIGURES: tuple[tuple[str, str, Callable], ...] = (
    ("fig2_octahedron.png", "Eq. (3): the admissible-input octahedron at V = 2, d = 0.7 (Fig. 2).", _fig_octahedron),
    ("fig2_construction.png", "Sec. 3.2: the vectors OA, AB, BC, CD, DE and the points M, N, P.", _fig_construction),
    ("fig3_trajectory_errors.png", "Sec. 4 (derived law, eta = tanh): trajectory and errors (Fig. 3).",
     lambda: _fig_sec4("plot_trajectory_errors")),
    ("fig4_inputs.png", "Sec. 4: velocities and control inputs (Fig. 4).", lambda: _fig_sec4("plot_inputs")),
    ("sec4_load.png", "Sec. 4: octahedron load (|v_x| + |v_y| + d|omega|)/V.", lambda: _fig_sec4("plot_load")),
    ("sec4_wheels.png", "Sec. 4: the four wheel speeds of eq. (2).", lambda: _fig_sec4("plot_wheel_speeds")),
)  # fmt: skip


def _md_escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _figures(outdir: Path) -> list[tuple[str, str]]:
    import matplotlib.pyplot as plt

    made = []
    for fname, caption, make in FIGURES:
        fig = make()
        fig.savefig(outdir / fname, dpi=110)
        plt.close(fig)
        made.append((fname, caption))
    return made


def smt_file_stem(name: str) -> str:
    """A filesystem-safe file stem for an obligation name (``eq2=>eq3`` -> ``eq2_implies_eq3``,
    ``C-closed[derived]`` -> ``C-closed_derived``)."""
    stem = name.replace("=>", "_implies_").replace(":", "__")
    stem = re.sub(r"[^A-Za-z0-9._-]+", "_", stem).strip("._")
    return stem or "obligation"


def write_smt(results: list[ClaimResult], smtdir: str | Path) -> Path:
    """Write every obligation of ``results`` as ``<stem>.smt2`` into ``smtdir`` and ``index.json`` beside them.

    Two different obligations with the same name (or names that map to the same stem) get ``-2``, ``-3``, ...
    appended; the same obligation used by several claims is one file, listed once per claim.

    Returns
    -------
    pathlib.Path
        The path of ``index.json``: a list of {obligation, claim, file, z3, cvc5, hypotheses_sat, seconds, ...}
        (``claim`` is a claim whose verdict rests on the obligation; ``asked_by`` the claims whose check asked it).
    """
    out = Path(smtdir)
    out.mkdir(parents=True, exist_ok=True)
    used: set[str] = set()
    index = []
    for rec in obligation_table(results):
        stem = smt_file_stem(rec.name)
        fname, k = f"{stem}.smt2", 1
        while fname.lower() in used:  # case-insensitive file systems too
            k += 1
            fname = f"{stem}-{k}.smt2"
        used.add(fname.lower())
        (out / fname).write_text(rec.result.smt2)
        d = rec.result.to_dict()
        base = {
            "obligation": rec.name,
            "file": fname,
            "z3": d["z3"],
            "cvc5": d["cvc5"],
            "hypotheses_sat": d["hypotheses_sat"],
            "seconds": d["seconds"],
            "outcome": d["outcome"],
            "logic": d["logic"],
            "cvc5_config": d["cvc5_config"],
            "witness": d["witness"],
            "model": d["model"],
            "asked_by": list(rec.asked_by),
        }
        for cid in rec.claims or (None,):
            index.append({"claim": cid, **base})
    path = out / "index.json"
    path.write_text(json.dumps(index, indent=2, default=str) + "\n")
    return path


def write_report(results: list[ClaimResult], outdir: str | Path, *, findings: bool = False) -> Path:
    """Write ``report.md`` (and its figures) into ``outdir``; return the path of ``report.md``.

    ``findings=True`` appends the section *Findings beyond the paper* (:mod:`omniproof.report.findings`:
    the law against baselines, at fast-mode sizes, about half a minute); ``verify --report`` asks for it
    when it reports on every claim (not with ``--only``).
    """
    out = Path(outdir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"report must be a directory; got the file {str(out)!r}")
    out.mkdir(parents=True, exist_ok=True)
    lines = [
        "# omniproof report",
        "",
        "Machine checks of *Trajectory Tracking Control for Omnidirectional Mobile Robots with Input Constraints*.",
        "Kinds of evidence are kept apart: *solver proof* (z3, the negation is unsat; cvc5 re-checks the SMT-LIB text "
        "in `smt/`; the hypotheses alone are satisfiable), *symbolic identity* "
        "(sympy simplification to zero plus random numeric evaluation), *sampling* and *simulation* "
        "(evidence, not proof), *text consistency* (the printed text against itself or the derivation).",
        "",
        "| id | verdict | method | evidence | seconds |",
        "|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| [{r.id}](#{r.id.replace('.', '')}) | **{r.verdict}** | {r.method} | "
            f"{_md_escape(r.evidence)} | {r.seconds:.2f} |"
        )
    counts = {v: sum(r.verdict == v for r in results) for v in ("verified", "corrected", "refuted", "inconclusive")}
    lines += ["", ", ".join(f"{n} {v}" for v, n in counts.items()) + f"; {len(results)} claims.", ""]
    for r in results:
        lines += [f"## {r.id}", "", f"*Section {r.section}. Method: {r.method}. Verdict: **{r.verdict}**.*", ""]
        lines += ["**As printed:** " + r.statement, ""]
        if r.assumptions:
            lines += ["**Assumptions:**", ""] + [f"- {a}" for a in r.assumptions] + [""]
        lines += ["**Evidence:** " + r.evidence, ""]
        if r.corrected:
            lines += ["**Derived form that holds:** " + r.corrected, ""]
        if r.counterexample:
            lines += [
                "**Counterexample** (replays through the numeric implementation):",
                "",
                "```json",
                json.dumps(r.counterexample, indent=2, default=str),
                "```",
                "",
            ]
        if r.details:
            lines += [r.details, ""]
        if r.error:
            lines += [f"**The check crashed:** `{r.error}`", ""]
    if any(r.proofs or r.asked for r in results):
        index = write_smt(results, out / "smt")
        lines += [
            "## Solver obligations as SMT-LIB",
            "",
            f"Every obligation is in `smt/` as a standard SMT-LIB 2.6 file (the text cvc5 checked); "
            f"`{index.relative_to(out).as_posix()}` maps each to its claim, the answers of z3 and cvc5, whether its "
            "hypotheses alone are satisfiable, and the seconds per solver.",
            "",
        ]
    figs = _figures(out)
    if figs:
        lines += ["## Figures", ""]
        for fname, caption in figs:
            lines += [f"![{caption}]({fname})", "", f"*{caption}*", ""]
    if findings:
        from .findings import findings_section

        lines += findings_section(out)
    path = out / "report.md"
    path.write_text("\n".join(lines))
    return path
