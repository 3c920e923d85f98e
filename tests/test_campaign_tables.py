"""Tables and the figure of the Monte Carlo campaigns (omniproof.simulation.campaign_tables,
omniproof.report.plotting.montecarlo), and the size notes of campaigns and of the k_t probe (eq. 13)."""

from __future__ import annotations

import numpy as np
import pytest

from omniproof.report.plotting.montecarlo import FIGSIZE, plot_max_load_histograms
from omniproof.simulation import montecarlo as mc
from omniproof.simulation.campaign_tables import campaign_settings, campaign_table, replay_worst
from omniproof.simulation.kt_probe import PROBE_HORIZON, PROBE_SAMPLES, kt_probe
from omniproof.util import config

N, T = 12, 2.0


@pytest.fixture(scope="module")
def camps():
    return [mc.run_campaign(N, 7, variant=v, horizon=T) for v in ("derived", "printed")]


def test_campaign_table_rows_are_the_campaign_summaries(camps):
    t = campaign_table(camps)
    for row, c in zip(t.cells(), camps, strict=True):
        d = c.to_dict()
        assert row[0] == c.variant and row[1] == str(N)
        assert row[2] == str(c.violations) and row[3] == f"{d['max_load']:.4f}"
        assert row[4] == str(c.lyapunov_increases) and row[6] == str(c.negative_gains)
        assert row[8] == str(c.converged) and row[9] == f"{d['max_final_error']:.1e}"
    md = t._repr_markdown_().splitlines()
    assert md[0].startswith("| variant | N | (a) violations | max load |")
    assert md[2].startswith(f"| derived | {N} | 0 | ")
    assert md[-1] == camps[0].size_note()
    assert repr(t).splitlines()[1].split()[:3] == ["derived", str(N), "0"]


def test_campaign_size_note_names_the_full_mode_sizes(camps):
    """Full mode: 10,000 trajectories over 60 s (README); a 12-trajectory 2 s campaign is neither mode."""
    assert camps[0].size_note() == (
        "custom sizes: 12 trajectories, horizon 2 s (full mode: 10,000 trajectories, horizon 60 s; "
        "the README's figures are full mode)"
    )
    assert (mc.SAMPLES.full, mc.SAMPLES.fast, mc.HORIZON.full, mc.HORIZON.fast) == (10_000, 300, 60.0, 30.0)


def test_settings_show_ranges_tolerances_and_sizes():
    config.set_fast_mode(True)
    try:
        s = campaign_settings(2026)
        assert (s.samples, s.horizon, s.dt) == (300, 30.0, mc.DT)
        lines = repr(s).splitlines()
        assert lines[0].startswith("fast mode: 300 trajectories, horizon 30 s (full mode: 10,000 trajectories")
        assert lines[0].endswith("RK4 dt 0.01 s, seed 2026")
        assert len(lines) == 2 + len(mc.RANGES)
        md = s._repr_markdown_()
        assert "| `V` | [0.5, 3] | uniform, m/s |" in md and "\\|(x_e(0), y_e(0))\\|" in md
    finally:
        config.set_fast_mode(None)


def test_worst_cases_replay_exactly_from_their_json(camps):
    r = replay_worst(camps)
    assert [(w.variant, w.kind) for w in r.replays] == [
        (v, k) for v in ("derived", "printed") for k in ("load", "lyapunov", "gain")
    ]
    assert r.all_reproduce
    assert [w.case.index for w in r.replays] == [c.worst(k).index for c in camps for k in ("load", "lyapunov", "gain")]
    assert repr(r).splitlines()[1].split()[-1] == "True"
    with pytest.raises(ValueError, match="kinds"):
        replay_worst(camps, kinds=("speed",))


def test_kt_probe_size_note_names_the_full_mode_probe():
    """The README's k_t probe is full mode: 2,000 trajectories over 20 s (fast: 120 over 10 s)."""
    p = kt_probe(4, 7, factors=(1.0,), horizon=1.0)
    assert p.size_note().startswith("custom sizes: 4 trajectories, horizon 1 s (full mode: 2,000 trajectories")
    assert (PROBE_SAMPLES.full, PROBE_SAMPLES.fast, PROBE_HORIZON.full, PROBE_HORIZON.fast) == (2000, 120, 20.0, 10.0)


def test_histograms_one_panel_per_campaign_counting_loads_above_one(camps):
    fig = plot_max_load_histograms(camps)
    assert tuple(fig.get_size_inches()) == FIGSIZE == (10.0, 3.5)
    assert len(fig.axes) == 2
    for ax, c in zip(fig.axes, camps, strict=True):
        above = int(np.sum(c.array("max_load") > 1 + mc.LOAD_TOL))
        assert ax.get_title() == f"law (15) {c.variant}: {above} of {N} above load 1"
        assert sum(p.get_height() for p in ax.patches) == N  # every trajectory in one bin
        assert ax.get_lines()[0].get_xdata()[0] == 1.0  # the boundary load
        assert ax.get_xlabel().startswith("max load")
    assert fig.axes[0].get_ylabel() == "trajectories"
    with pytest.raises(ValueError, match="campaigns"):
        plot_max_load_histograms([])
