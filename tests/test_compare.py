"""The comparison (issue 9): scenarios, the gain sweep and its rule, rows and their JSON, replay of a worst run,
the NMPC under hard wheel limits (and its failures), the kiwi base, the study, the figures and the command."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from omniproof.cli import main
from omniproof.simulation.compare import (
    GAINS,
    MIXED_GAINS,
    SINGLE_GAINS,
    best_gain,
    largest_safe_period,
    replay,
    run_rows,
)
from omniproof.simulation.montecarlo import draw_case
from omniproof.simulation.scenarios import HARD_KINDS, scenario_cases, sec4_case

ISSUE_KEYS = [
    "law", "gain", "scenario", "period", "max_load", "max_command_load", "steps_over_limit", "time_to_tol", "iae",
    "final_error", "converged", "seconds_per_step",
]  # fmt: skip
TWO_GAINS = [(1.0, 1.0, 1.0), (20.0, 20.0, 20.0)]


@pytest.fixture(scope="module")
def sec4_rows():
    """Sec. 4 over 2 s at 10 ms: derived, and eq9-clip/eq9-scale at gains 1 (too slow) and 20."""
    return run_rows("sec4", ["derived", "eq9-clip", "eq9-scale"], horizon=2.0, gains=TWO_GAINS)


def test_the_sweep_spans_half_to_fifty_log_spaced_with_mixed_choices():
    """Issue 9: at least 0.5 to 50, one gain for all three errors, log-spaced, >= 9 values, plus mixed ones."""
    assert SINGLE_GAINS[0] == 0.5 and 50.0 in SINGLE_GAINS and len(SINGLE_GAINS) >= 9
    ratios = np.diff(np.log(SINGLE_GAINS))
    np.testing.assert_allclose(ratios, ratios[0], rtol=1e-3)
    assert all(a == b != c for a, b, c in GAINS[len(SINGLE_GAINS) :]) and len(MIXED_GAINS) >= 3


def test_rows_have_the_issue_keys_and_write_inf_as_null(sec4_rows):
    for r in sec4_rows:
        d = r.to_dict()
        assert list(d)[: len(ISSUE_KEYS)] == ISSUE_KEYS
        json.dumps(d, allow_nan=False)  # strict JSON: no Infinity / NaN
    slow = next(r for r in sec4_rows if r.law == "eq9-clip" and r.gain == (1.0, 1.0, 1.0))
    assert slow.time_to_tol == math.inf and not slow.converged
    assert slow.to_dict()["time_to_tol"] is None and slow.to_dict()["converged"] is False
    derived = next(r for r in sec4_rows if r.law == "derived")
    assert derived.gain is None and derived.to_dict()["gain"] is None


def test_the_limit_holds_for_every_law_and_clipping_slips(sec4_rows):
    """Wheel speeds sent stay within V (load <= 1); clipping the strong gain's command leaves inconsistent
    wheel speeds (roller slip > 0), scaling keeps them consistent."""
    for r in sec4_rows:
        assert r.max_load <= 1.0 + 1e-12 and r.steps_over_limit == 0, r.law
    strong = {r.law: r for r in sec4_rows if r.gain == (20.0, 20.0, 20.0)}
    assert strong["eq9-clip"].max_command_load > 5 and strong["eq9-clip"].slip_max > 0.5
    assert strong["eq9-scale"].slip_max < 1e-12


def test_best_gain_is_the_smallest_iae_among_admissible_gains(sec4_rows):
    best = best_gain(sec4_rows, "eq9-scale")
    assert best is not None and best.gain == (20.0, 20.0, 20.0)
    # make the weak gain look better but not converged: it must not be chosen
    rows = [dataclasses.replace(r, iae=1e-9) if r.gain == (1.0, 1.0, 1.0) else r for r in sec4_rows]
    assert best_gain(rows, "eq9-scale").gain == (20.0, 20.0, 20.0)
    over = [dataclasses.replace(r, steps_over_limit=3) for r in sec4_rows]
    assert best_gain(over, "eq9-scale") is None


def test_largest_safe_period_stops_at_the_first_failure(sec4_rows):
    r = next(r for r in sec4_rows if r.law == "derived")
    rows = [dataclasses.replace(r, period=h, converged=ok) for h, ok in ((0.001, True), (0.01, True), (0.05, False))]
    rows.append(dataclasses.replace(r, period=0.1, converged=True))  # later success does not count
    assert largest_safe_period(rows, "derived") == 0.01
    assert largest_safe_period([dataclasses.replace(rows[0], converged=False)], "derived") is None


def test_replay_reproduces_a_montecarlo_worst_run_with_noise_and_lag_from_json():
    rows = run_rows(
        "montecarlo", ["eq9-clip"], samples=3, seed=7, horizon=2.0, period=0.02, noise=1e-3, lag=0.03,
        gains=[(5.0, 5.0, 5.0)],
    )  # fmt: skip
    (row,) = rows
    out = replay(json.loads(json.dumps(row.to_dict())))
    assert out["reproduces"], (out["stored"], out["replayed"])
    assert out["spec"]["index"] in (0, 1, 2) and out["spec"]["noise"] == 1e-3


def test_montecarlo_scenario_is_the_campaign_draws():
    cases = scenario_cases("montecarlo", samples=3, seed=5, horizon=30.0)
    for c in cases:
        assert c.to_dict() == draw_case(5, c.index, horizon=30.0).to_dict()


def test_hard_cases_are_near_the_limit_far_away_or_turned_around():
    cases = scenario_cases("hard", samples=3, seed=1, horizon=20.0)
    assert [HARD_KINDS[c.index % 3] for c in cases] == ["near-limit", "large-error", "theta-pi"]
    near, far, turned = cases
    r = near.reference.evaluate(np.arange(0.0, 20.0, 1e-3))
    load = (np.abs(r.v_xr) + np.abs(r.v_yr) + near.d * np.abs(r.omega_r)) / near.V
    assert 0.99 * (1 - near.eps) - 1e-9 <= load.max() <= 1 - near.eps and near.eps <= 1e-2
    assert math.hypot(*far.errors0[:2]) >= 5.0 - 1e-9
    assert math.pi - 1e-2 <= abs(turned.errors0[2]) < math.pi


def test_sec4_case_has_the_printed_kt():
    """Paper Sec. 4: k_t = 1.6203e-04."""
    assert f"{sec4_case(4.0).kt:.4e}" == "1.6203e-04"


def test_nmpc_keeps_the_hard_limit_and_reports_solve_times():
    """One NMPC run of a few steps (Sec. 4, h = 50 ms, 0.25 s: 5 solves)."""
    (row,) = run_rows("sec4", ["nmpc"], horizon=0.25, period=0.05)
    assert row.max_load <= 1.0 + 1e-12 and row.steps_over_limit == 0
    d = row.to_dict()
    assert d["solve_median"] > 0 and d["solve_p95"] >= d["solve_median"] and d["solves"] == 5
    assert d["failed_solves"] == 0 and d["nmpc"]["horizon"] == 20 and d["nmpc"]["first_step"] == 0.05
    assert row.iae > 0


def test_a_failed_solve_is_recorded_with_its_fallback():
    """IPOPT stopped after one iteration: every solve fails; the reference inputs (inside the limit by eq. 5)
    are applied instead, and each failure is listed."""
    from omniproof.model.baselines import WheelLimit
    from omniproof.model.references import sec4_reference
    from omniproof.simulation.nmpc import NMPCLaw, NMPCSettings
    from omniproof.simulation.sampled import simulate_sampled

    law = NMPCLaw(
        sec4_reference(), WheelLimit.paper(2.0, 0.7), period=0.05, settings=NMPCSettings(ipopt=(("max_iter", 1),))
    )
    res = simulate_sampled(sec4_reference(), (-0.5, 0.2, 0.0), law, kt=1.6e-4, h=0.05, T=0.15)
    assert len(law.failures) == 3 and {f.fallback for f in law.failures} == {"reference inputs"}
    assert all(f.status not in ("Solve_Succeeded", "Solved_To_Acceptable_Level") for f in law.failures)
    assert res.max_load[0] <= 1.0


def test_the_kiwi_base_runs_every_law_but_printed_under_its_own_limit():
    """OmniBase.kiwi(d, V) for Sec. 4: the construction by ray casting, the baselines and (a few steps) the NMPC."""
    rows = run_rows("sec4", ["derived", "eq9-clip", "eq9-scale"], horizon=2.0, base="kiwi", gains=[(20.0,) * 3])
    rows += run_rows("sec4", ["nmpc"], horizon=0.1, period=0.05, base="kiwi")
    for r in rows:
        assert r.base == "kiwi" and r.max_load <= 1.0 + 1e-12 and r.steps_over_limit == 0, r.law
    assert {r.law: r for r in rows}["eq9-clip"].slip_max < 1e-9  # three wheels, A invertible: no slip
    with pytest.raises(ValueError, match="paper's robot only"):
        run_rows("sec4", ["printed"], horizon=2.0, base="kiwi")


def test_study_parts_gains_per_period_and_safe_periods():
    from omniproof.simulation.study import run_study

    st = run_study(
        "sec4", laws=("derived", "eq9-scale"), horizon=2.0, periods=(0.01, 0.1), noises=(1e-3,), lags=(0.05,),
        gains=TWO_GAINS,
    )  # fmt: skip
    assert {r.part for r in st.rows} == {"main", "period", "noise", "lag", "noise-tuned", "lag-tuned"}
    assert set(st.tuned["noise"]["eq9-scale"]) == {1e-3} and set(st.tuned["lag"]["eq9-scale"]) == {0.05}
    assert set(st.period_gains["eq9-scale"]) == {0.01, 0.1}
    per = st.head_to_head() + st.part("period")
    for law, h in st.safe_periods.items():
        assert h == largest_safe_period(per, law)
    assert "Head to head" in st.markdown() and "ms (wall)" not in st.markdown(timings=False)
    assert "(full mode: 1 run(s), horizon 60 s, 6 control periods, 3 noise levels, 3 lags" in st.size_note()
    gains = st.gains().table().splitlines()
    assert [line.split(" | ")[0] for line in gains[1:]] == ["derived", "eq9-scale"]
    assert "10 ms: 20; 100 ms:" in gains[2] and gains[1].split(" | ")[3] == (
        "none" if st.safe_periods["derived"] is None else f"{st.safe_periods['derived'] * 1e3:g} ms"
    )


def test_cli_json_rows_and_replay(tmp_path, capsys):
    assert main(["compare", "--laws", "derived", "--horizon", "1", "--period", "0.05", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["law"] for r in rows] == ["derived"] and list(rows[0])[: len(ISSUE_KEYS)] == ISSUE_KEYS
    path = tmp_path / "rows.json"
    path.write_text(json.dumps(rows))
    assert main(["compare", "--replay", str(path)]) == 0
    assert "reproduces the stored row exactly: True" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["compare", "--period", "0.03", "--horizon", "1"], "T/h must be a positive integer"),
        (["compare", "--noise", "nan"], "noise must be finite"),
        (["compare", "--laws", "pid"], "invalid choice"),
        (["compare", "--replay", "{}", "--seed", "1"], "--seed applies to"),
        (["compare", "--replay", "nofile.json"], "no file"),
        (["compare", "--samples", "0", "--scenario", "hard"], "samples must be an integer >= 1"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(argv, needle, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


def test_report_section_is_beyond_the_paper_and_its_worst_runs_replay(tmp_path):
    """verify --report's findings section (tiny sizes here): labelled as no paper claim, seeds stated, worst
    runs that replay exactly from the lines it prints; the claim registry holds no comparison."""
    from omniproof.claims import registry
    from omniproof.report.findings import SECTION_TITLE, findings_section

    sec4 = dict(laws=("derived", "eq9-scale"), horizon=1.0, periods=(0.01, 0.02), noises=(1e-3,), lags=(0.05,))
    lines = findings_section(tmp_path, sec4=sec4 | {"gains": [(20.0,) * 3]}, montecarlo=False)
    text = "\n".join(lines)
    figures = ["compare_traces.png", "compare_sweep.png", "compare_period.png", "compare_degradation.png"]
    assert all(f"]({f})" in text and (tmp_path / f).stat().st_size > 10_000 for f in figures)
    assert lines[0] == f"## {SECTION_TITLE}" and "Not a paper claim" in text and "seed 2026" in text
    start = lines.index("```") + 1
    worst = [json.loads(line) for line in lines[start : lines.index("```", start)]]
    assert [w["worst"]["spec"]["law"] for w in worst] == ["derived", "eq9-scale"]
    assert all(replay(w)["reproduces"] for w in worst)
    assert not [cid for cid in registry() if "compare" in cid or "baseline" in cid]


def test_import_omniproof_stays_light():
    """casadi is imported by the NMPC only, not with the comparison modules."""
    import subprocess
    import sys

    code = "import sys, omniproof.simulation.compare, omniproof.cli.compare; print('casadi' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_compare_limiters_shows_slip_for_clipping_only():
    from omniproof.model.baselines import WheelLimit, compare_limiters

    demo = compare_limiters((3.0, 2.0, 2.5), WheelLimit.paper(2.0, 0.7))
    (clip, scale) = demo.rows
    assert demo.command_load == pytest.approx(3.375) and clip[1] <= 1.0 and scale[1] == pytest.approx(1.0)
    assert clip[3] > 1.0 and scale[3] == 0.0
    assert "| clip | 3.375 | 1.000 |" in demo.markdown()


def test_replay_rows_and_within_limit(sec4_rows):
    from omniproof.simulation.compare import within_limit
    from omniproof.simulation.study import replay_rows

    check = replay_rows(sec4_rows[:2])
    assert check.all_reproduce and len(check.rows) == 2
    assert within_limit(sec4_rows) and not within_limit([dataclasses.replace(sec4_rows[0], steps_over_limit=1)])
