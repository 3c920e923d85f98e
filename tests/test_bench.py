"""``omniproof bench`` (Sec. 4 throughput): runs with a tiny N and prints its JSON keys.  No timing assertions."""

from __future__ import annotations

import json
import math

from omniproof.cli import main

KEYS = {
    "robots",
    "dt",
    "robot_steps_per_second",
    "robot_seconds_per_second",
    "max_pose_error",
    "plain",
    "plain_bare",
    "fast_same_dt",
    "fast",
    "refine",
    "accuracy_ok",
    "speedup",
    "compile_seconds",
    "reference_kind",
}


def test_bench_json_has_the_figures(capsys):
    code = main(["bench", "--robots", "40", "--horizon", "0.2", "--accuracy-horizon", "0.5", "--subset", "4", "--json"])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert KEYS <= set(out)
    assert out["robots"] == 40 and out["dt"] == 2.5e-3 and out["refine"] == 16
    for name in ("plain", "plain_bare", "fast_same_dt", "fast"):
        m = out[name]
        assert m["robots"] == 40 and m["steps"] == round(0.2 / m["dt"])
        assert m["robot_steps_per_second"] > 0 and math.isclose(
            m["robot_seconds_per_second"], m["robot_steps_per_second"] * m["dt"], rel_tol=1e-9
        )
        assert 0 < m["max_pose_error"] < 1e-5  # RK4 against cvodes
    assert out["fast"] == {**out["fast"], "dt": out["dt"], "robot_steps_per_second": out["robot_steps_per_second"]}
    # same law, same dt: the fast kernel reproduces the numpy simulator, so the errors agree too
    assert out["same_dt_max_diff"] < 1e-9
    assert math.isclose(out["fast_same_dt"]["max_pose_error"], out["plain"]["max_pose_error"], rel_tol=1e-3)
    assert out["fast_same_dt"]["max_pose_error_full"] >= out["fast_same_dt"]["max_pose_error"]
    assert out["plain"]["max_pose_error_full"] is None  # the numpy ways run the short horizon only
    assert out["accuracy_ok"] == (out["max_pose_error"] <= out["plain"]["max_pose_error"] + 1e-12)
    assert out["reference_error"] < 0.1 * out["plain"]["max_pose_error"]  # the tight reference is tighter


def test_bench_table_and_bad_input(capsys):
    assert main(["bench", "--robots", "16", "--horizon", "0.1", "--accuracy-horizon", "0.1", "--no-bare"]) == 0
    text = capsys.readouterr().out
    assert "speedup (robot-seconds per wall-second), fast / plain" in text and "plain_bare" not in text
    assert main(["bench", "--robots", "0"]) == 2
    assert "robots must be an integer >= 1" in capsys.readouterr().err
    assert main(["bench", "--robots", "4", "--dt", "0.003"]) == 2
    assert "10 ms" in capsys.readouterr().err
    assert main(["bench", "--robots", "4", "--refine", "0"]) == 2
    assert "refine must be an integer in [1, 1024]" in capsys.readouterr().err


def test_bench_seed_and_threads_checked_first(capsys):
    assert main(["bench", "--robots", "4", "--seed", "-1"]) == 2
    assert "seed must be an integer >= 0" in capsys.readouterr().err
    assert main(["bench", "--robots", "4", "--threads", "999"]) == 2
    assert "threads must be an integer in [1, " in capsys.readouterr().err


def test_bench_proofs_prints_seconds_per_proof(capsys, monkeypatch):
    """`bench --proofs --json` times the obligations the claim checks ask, for z3 and cvc5 (figures only; no
    speed is asserted).  Here only eq13-chain-1 runs (it asks every obligation of the Sec. 3.2 chain)."""
    import json

    from omniproof.claims import obligations
    from omniproof.cli import main
    from omniproof.proofs.bench import format_proof_bench, run_proof_bench

    monkeypatch.setattr(obligations, "solver_claim_ids", lambda: ["eq13-chain-1"])
    assert main(["bench", "--proofs", "--repeat", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["obligations"] == len(out["timings"]) == 12
    assert out["seconds_per_proof"] > 0 and out["cvc5_total_median_seconds"] > 0
    assert {t["status"] for t in out["timings"]} == {"proved", "counterexample"}
    assert {t["cvc5"] for t in out["timings"]} <= {"proved", "counterexample", "unknown"}
    assert {t["group"] for t in out["timings"]} == {"eq13-chain-1"}
    chain = [t for t in out["timings"] if "without" not in t["name"]]
    assert all(t["status"] == "proved" for t in chain)
    from omniproof.cli.bench import verify_obligations

    text = format_proof_bench(run_proof_bench(verify_obligations(["eq13-chain-6"])[-2:], 2))
    assert "median of 2 run(s)" in text and "cvc5" in text and "chain-6" in text


def test_bench_proofs_lists_every_obligation_that_verify_runs(claim_result):
    """The obligations `bench --proofs` derives (asked while the solver claims run) are exactly those in the
    claims' data.obligations over every claim of `verify`; simulation and sampling claims ask none."""
    from omniproof.claims import registry
    from omniproof.claims.obligations import NO_SOLVER_METHODS, obligation_table, solver_claim_ids
    from omniproof.cli.bench import verify_obligations

    every = [claim_result(cid) for cid in registry()]
    in_verify = {(p.name, p.smt2) for r in every for p in r.proofs}
    listed = verify_obligations(results=[claim_result(cid) for cid in solver_claim_ids()])
    from_bench = {(rec.name, rec.result.smt2) for rec in obligation_table(claim_result(c) for c in solver_claim_ids())}
    assert len(listed) == len(from_bench) and from_bench == in_verify
    assert {ob.name for _, ob in listed} == {name for name, _ in in_verify}
    for r in every:
        assert {o["name"] for o in r.data.get("obligations", [])} == {p.name for p in r.proofs}, r.id
        if r.method in NO_SOLVER_METHODS:
            assert not r.asked and not r.proofs, r.id
        if r.method == "solver proof":
            assert r.proofs, r.id


def test_bench_proofs_rejects_bad_repeat(capsys):
    from omniproof.cli import main

    assert main(["bench", "--proofs", "--repeat", "0"]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_bench_zoh_prints_both_paths_and_their_agreement(capsys):
    """bench --zoh: the compare Monte Carlo cases under (15) held every 50 ms, numpy and the kernel side by side."""
    assert main(["bench", "--zoh", "--samples", "3", "--period", "0.05", "--variant", "printed", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["samples"] == 3 and out["period"] == 0.05 and out["variant"] == "printed"
    for name in ("plain", "fast"):
        f = out[name]
        assert f["runs"] == 3 and f["substeps"] == 50 and f["samples_per_run"] == round(out["horizon"] / 0.05)
        assert math.isclose(f["robot_samples_per_second"], f["runs_per_second"] * f["samples_per_run"], rel_tol=1e-9)
    assert math.isclose(out["ratio"], out["fast"]["runs_per_second"] / out["plain"]["runs_per_second"])
    assert out["max_relative_difference"] < 1e-9  # the two paths agree (tests/test_fastzoh.py pins them)
    assert main(["bench", "--zoh", "--refine", "2"]) == 2
    assert "--refine applies to the simulation benchmark only, not to --zoh" in capsys.readouterr().err


def test_bench_campaign_runs_both_engines_on_the_same_draws_and_reports_their_agreement(capsys):
    """Issue 10, item 3: bench --campaign prints each engine's trajectories and robot-steps per second, ratio =
    fast over plain, and the largest difference in any reported statistic (the two engines are pinned case by
    case in tests/test_fastbatch.py, so every count and worst case must be equal here)."""
    assert main(["bench", "--campaign", "--samples", "6", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["samples"] == 6 and out["seed"] == 2026
    steps = round(out["horizon"] / out["dt"])
    for name in ("plain", "fast"):
        f = out[name]
        assert f["trajectories_per_second"] > 0
        assert math.isclose(f["robot_steps_per_second"], f["trajectories_per_second"] * steps, rel_tol=1e-6)
    assert math.isclose(out["ratio"], out["fast"]["trajectories_per_second"] / out["plain"]["trajectories_per_second"])
    assert out["counts_equal"] and out["worst_cases_equal"] and out["summary_equal"]
    assert out["max_statistic_difference"] < 1e-9 and out["max_trajectory_difference"] < 1e-9
    assert main(["bench", "--campaign", "--samples", "0"]) == 2
    assert capsys.readouterr().err.count("\n") == 1
