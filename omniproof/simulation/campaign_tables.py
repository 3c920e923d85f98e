"""Tables of the Monte Carlo campaigns (eq. 1, 3, 10, 15 checked at every RK4 step), for notebooks and reports.

* :func:`campaign_settings`: the sampled ranges, the tolerances of checks (a)-(d) and the sizes, with the
  full-mode sizes next to the ones used (:func:`omniproof.util.config.size_note`);
* :func:`campaign_table`: one row per campaign (law variant) with the counts and extremes of (a)-(d);
* :func:`replay_worst`: each campaign's worst cases re-simulated alone from their JSON
  (:func:`omniproof.simulation.replay.replay`), and whether the replay reproduces them exactly.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass

from ..util.config import size_note
from ..util.markdown import Tabular, md_table
from .montecarlo import (
    CONV_TOL,
    DT,
    GAIN_TOL,
    HORIZON,
    LOAD_TOL,
    LYAP_TOL,
    RANGES,
    SAMPLES,
    Campaign,
    Case,
    TrajectoryResult,
)
from .replay import replay

__all__ = [
    "CampaignSettings",
    "campaign_settings",
    "CampaignTable",
    "campaign_table",
    "WorstReplay",
    "WorstReplays",
    "replay_worst",
]


@dataclass(frozen=True, repr=False)
class CampaignSettings(Tabular):
    """What a campaign samples and checks: ranges, tolerances, sizes, step and seed."""

    seed: int
    samples: int
    horizon: float
    dt: float

    def size_note(self) -> str:
        """The sizes next to the full-mode ones."""
        return size_note((SAMPLES, self.samples), (HORIZON, self.horizon))

    def table(self) -> str:
        """Plain text: sizes, the ranges one per line, the tolerances."""
        return "\n".join(self.lines())

    def lines(self) -> list[str]:
        """:meth:`table` as a list of lines."""
        out = [f"{self.size_note()}; RK4 dt {self.dt:g} s, seed {self.seed}"]
        out += [f"{name:>15}: [{lo:g}, {hi:g}]  {how}" for name, (lo, hi, how) in RANGES.items()]
        out.append(
            f"tolerances: (a) load {LOAD_TOL:g} | (b) Lyapunov {LYAP_TOL:g} x V(0) | (c) gain {GAIN_TOL:g} | "
            f"(d) convergence {CONV_TOL:g}"
        )
        return out

    def markdown(self) -> str:
        """Markdown: the sizes line, a table of the ranges, the tolerances."""
        ranges = md_table(
            ["parameter", "range", "drawn"],
            [[f"`{k}`", f"[{lo:g}, {hi:g}]", how] for k, (lo, hi, how) in RANGES.items()],
        )
        tol = (
            f"Tolerances: (a) load <= 1 + {LOAD_TOL:g}; (b) a step may raise V by {LYAP_TOL:g} V(0); "
            f"(c) gains >= 0 (tolerance {GAIN_TOL:g}); (d) errors <= {CONV_TOL:g}."
        )
        return f"{self.size_note()}; RK4 dt {self.dt:g} s, seed {self.seed}.\n\n{ranges}\n\n{tol}"


def campaign_settings(seed: int, *, samples: int | None = None, horizon: float | None = None) -> CampaignSettings:
    """The settings of a campaign of ``seed`` at the current mode's sizes (or the ones given)."""
    return CampaignSettings(
        int(seed),
        SAMPLES.value() if samples is None else int(samples),
        HORIZON.value() if horizon is None else float(horizon),
        DT,
    )


_COLUMNS = (
    ("variant", "variant", "{}"),
    ("N", "trajectories", "{}"),
    ("(a) violations", "violations", "{}"),
    ("max load", "max_load", "{:.4f}"),
    ("(b) V increases", "lyapunov_increases", "{}"),
    ("max dV/V(0)", "max_lyapunov_increase_relative", "{:.1e}"),
    ("(c) negative", "negative_gains", "{}"),
    ("min gain", "min_gain", "{:.3g}"),
    ("(d) converged", "converged", "{}"),
    ("max final error", "max_final_error", "{:.1e}"),
)


@dataclass(frozen=True, repr=False)
class CampaignTable(Tabular):
    """One row per campaign: the counts and extremes of checks (a)-(d), rounded."""

    rows: tuple[dict[str, object], ...]
    note: str

    def cells(self) -> list[list[str]]:
        """The formatted cells, one list per campaign, in the column order of the table."""
        cells = [[fmt.format(r[key]) for _, key, fmt in _COLUMNS] for r in self.rows]
        for c, r in zip(cells, self.rows, strict=True):
            if r.get("base") is not None:  # a campaign on a wheel layout (issue 8)
                c[0] = f"{c[0]} on {r['base']['name']}"
        return cells

    def table(self) -> str:
        """Plain text, right-aligned columns, then the size note."""
        heads = [h for h, _, _ in _COLUMNS]
        body = self.cells()
        widths = [max(len(h), *(len(c[i]) for c in body)) for i, h in enumerate(heads)]
        lines = ["  ".join(h.rjust(w) for h, w in zip(heads, widths, strict=True))]
        lines += ["  ".join(c.rjust(w) for c, w in zip(cells, widths, strict=True)) for cells in body]
        return "\n".join(lines + [self.note])

    def markdown(self) -> str:
        """Markdown table, then the size note."""
        return md_table([h for h, _, _ in _COLUMNS], self.cells()) + f"\n\n{self.note}"


def campaign_table(campaigns: Sequence[Campaign]) -> CampaignTable:
    """The summary table of ``campaigns`` (at least one; their :meth:`Campaign.to_dict` numbers).

    The note under the table is the first campaign's :meth:`Campaign.size_note`.
    """
    camps = list(campaigns)
    if not camps or not all(isinstance(c, Campaign) for c in camps):
        raise ValueError(f"campaigns must be a non-empty sequence of Campaign; got {campaigns!r}")
    rows = tuple(c.to_dict() for c in camps)
    return CampaignTable(rows, camps[0].size_note())


@dataclass(frozen=True)
class WorstReplay:
    """One worst case of a campaign and the result of re-simulating it alone from its JSON."""

    variant: str
    kind: str
    case: Case
    again: TrajectoryResult

    @property
    def reproduces(self) -> bool:
        """The replay's numbers equal the campaign's exactly."""
        return self.again == self.case.result


@dataclass(frozen=True, repr=False)
class WorstReplays(Tabular):
    """The worst cases of some campaigns, each replayed alone (``omniproof montecarlo --replay '<json>'``)."""

    replays: tuple[WorstReplay, ...]

    @property
    def all_reproduce(self) -> bool:
        """Every replay reproduces its case exactly."""
        return all(r.reproduces for r in self.replays)

    def table(self) -> str:
        """Plain text: variant, kind, trajectory index, etas, whether the replay reproduces it."""
        lines = [f"{'variant':<8}  {'worst':<9}  {'trajectory':>10}  {'etas':<20}  replay reproduces it exactly"]
        for r in self.replays:
            lines.append(
                f"{r.variant:<8}  {r.kind:<9}  {r.case.index:>10}  {'/'.join(r.case.etas):<20}  {r.reproduces}"
            )
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown table of the same."""
        head = ["variant", "worst", "trajectory", "etas", "replay reproduces it exactly"]
        return md_table(
            head, [[r.variant, r.kind, r.case.index, "/".join(r.case.etas), r.reproduces] for r in self.replays]
        )


_KINDS = ("load", "lyapunov", "gain", "convergence")


def replay_worst(campaigns: Sequence[Campaign], kinds: Sequence[str] = ("load", "lyapunov", "gain")) -> WorstReplays:
    """Replay each campaign's worst case of each kind from its JSON text alone (as the command line would)."""
    camps = list(campaigns)
    if not camps or not all(isinstance(c, Campaign) for c in camps):
        raise ValueError(f"campaigns must be a non-empty sequence of Campaign; got {campaigns!r}")
    for k in kinds:
        if k not in _KINDS:
            raise ValueError(f"kinds must be among {_KINDS}; got {k!r}")
    out = []
    for c in camps:
        for k in kinds:
            worst = c.worst(k)
            out.append(WorstReplay(c.variant, k, worst, replay(json.dumps(worst.to_dict()))))
    return WorstReplays(tuple(out))
