"""omniproof.simulation.montecarlo: determinism, chunking, replay of worst cases, the k_t probe (eq. 13), the CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from omniproof.cli import main
from omniproof.model.controller import control
from omniproof.model.gains import kt_closed_form, kt_from_bound
from omniproof.simulation import montecarlo as mc
from omniproof.simulation.kt_probe import kt_probe
from omniproof.simulation.replay import replay, witness

# Small campaigns: 12 trajectories (two of each eta combination), 2 s horizon.
N, T = 12, 2.0


@pytest.fixture(scope="module")
def small():
    return mc.run_campaign(N, 7, variant="printed", horizon=T)


def test_trajectory_seed_is_spawned_child():
    """Trajectory i draws from SeedSequence(seed).spawn(n)[i]: independent of campaign size and chunking."""
    kids = np.random.SeedSequence(7).spawn(5)
    for i, kid in enumerate(kids):
        direct = np.random.SeedSequence(7, spawn_key=(i,))
        assert np.array_equal(direct.generate_state(4), kid.generate_state(4))
    a = mc.draw_case(7, 3, horizon=T)
    b = mc.draw_case(7, 3, horizon=T)
    assert a.to_dict() == b.to_dict()
    assert mc.draw_case(8, 3, horizon=T).V != a.V


def test_drawn_case_is_admissible():
    """Sampled parameters lie in RANGES, eq. (5) holds for the reference, k_t is eq. (14) of the errors."""
    for i in range(6):
        c = mc.draw_case(3, i, horizon=T)
        for name in ("V", "d", "eps", "alpha", "mu"):
            lo, hi, _ = mc.RANGES[name]
            assert lo <= getattr(c, name) <= hi, name
        assert c.reference.load_bound(V=c.V, d=c.d)[0] < 1 - c.eps
        assert c.etas == mc.ETA_COMBOS[i % len(mc.ETA_COMBOS)]
        e = c.errors0
        assert c.kt == kt_closed_form(e[0], e[1], e[2], d=c.d, eps=c.eps, alpha=c.alpha, mu=c.mu)
        lo, hi, _ = mc.RANGES["position_error"]
        assert lo * (1 - 1e-9) <= math.hypot(e[0], e[1]) <= hi * (1 + 1e-9)
        assert abs(e[2]) < math.pi
        b = mc.draw_case(3, i, horizon=T, kt_rule="bound", kt_factor=2.0)
        assert b.kt == 2.0 * kt_from_bound(e[0], e[1], e[2], d=c.d, eps=c.eps, alpha=c.alpha, mu=c.mu)


def test_same_seed_identical_json(small):
    again = mc.run_campaign(N, 7, variant="printed", horizon=T)
    assert again.to_json() == small.to_json()
    other = mc.run_campaign(N, 8, variant="printed", horizon=T)
    assert other.to_json() != small.to_json()


def test_json_has_required_fields(small):
    d = json.loads(small.to_json())
    for key in ("samples", "seed", "variant", "violations", "max_load", "lyapunov_increases", "negative_gains"):
        assert key in d
    assert d["converged"] == small.converged and d["tolerance"]["load"] == mc.LOAD_TOL
    assert d["worst"]["result"]["max_load"] == d["max_load"] == max(c.result.max_load for c in small.cases)
    assert d["violations"] == sum(c.result.max_load > 1 + mc.LOAD_TOL for c in small.cases)


def test_chunks_merge_to_unchunked(small):
    parts = [mc.run_chunk(7, i, 3, samples=N, variant="printed", horizon=T) for i in (2, 0, 1)]
    assert sorted(len(p.cases) for p in parts) == [4, 4, 4]
    merged = mc.merge(parts)
    assert merged.to_json() == small.to_json()
    summ = mc.merge_summaries([json.loads(p.to_json()) for p in parts])
    assert json.dumps(summ, indent=2) == small.to_json()
    with pytest.raises(ValueError, match="chunks 0..2"):
        mc.merge(parts[:2])


def test_replay_reproduces_worst_case(small):
    for kind in ("load", "lyapunov", "gain", "convergence"):
        worst = small.worst(kind)
        text = json.dumps(worst.to_dict())
        assert replay(text) == worst.result, kind


def test_replay_cli_from_file(small, tmp_path, capsys):
    path = tmp_path / "campaign.json"
    path.write_text(small.to_json())  # a whole summary: its "worst" case is replayed
    assert main(["montecarlo", "--replay", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["reproduces"] is True
    assert out["result"]["max_load"] == small.worst("load").result.max_load


def test_witness_recomputes_state_through_control(small):
    """The witness state, fed to omniproof.control, gives the load and gains the witness reports."""
    w = witness(small.worst("load"), "load")
    c = small.worst("load")
    u = control(
        w.x_e, w.y_e, w.theta_e, w.v_xr, w.v_yr, w.omega_r,
        V=c.V, d=c.d, kt=c.kt, eta1=c.eta1, eta2=c.eta2, eta3=c.eta3, variant=c.variant,
    )  # fmt: skip
    assert (abs(float(u.vx)) + abs(float(u.vy)) + c.d * abs(float(u.omega))) / c.V == w.load
    assert w.load == pytest.approx(c.result.max_load, rel=1e-12)


def test_kt_probe_small():
    p = kt_probe(N, 7, factors=(10000.0, 1.0), horizon=T)
    assert p.factors == (1.0, 10000.0)
    assert p.violations[0] == 0 and p.b_outside[0] == 0  # the bound (13) keeps B and the inputs inside
    assert p.max_load_B[1] > p.max_load_B[0]  # a larger k_t moves B outward
    if p.violations[1]:
        assert p.largest_safe_factor == 1.0 and p.first_violating_factor == 10000.0
        assert replay(p.worst) == mc.TrajectoryResult.from_dict(p.worst["result"])
    else:
        assert p.largest_safe_factor == 10000.0 and p.first_violating_factor is None
    json.dumps(p.to_dict())
    with pytest.raises(AttributeError):
        p.samples = 3  # frozen


def test_cli_json_run(capsys):
    assert main(["montecarlo", "--samples", "6", "--seed", "1", "--horizon", "1", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert (d["samples"], d["seed"], d["variant"], d["violations"]) == (6, 1, "derived", 0)


def test_cli_same_seed_same_bytes(capsys):
    argv = ["montecarlo", "--samples", "6", "--seed", "4", "--horizon", "1", "--variant", "printed", "--json"]
    outs = []
    for _ in range(2):
        assert main(argv) == 0
        outs.append(capsys.readouterr().out)
    assert outs[0] == outs[1] and json.loads(outs[0])["seed"] == 4


def test_cli_kt_factor_and_probe(capsys):
    """Without --seed the command line uses the claims' seed (omniproof.claims.montecarlo.SEED)."""
    from omniproof.claims.montecarlo import SEED

    assert main(["montecarlo", "--samples", "6", "--horizon", "1", "--kt-factor", "3", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["kt_factor"] == 3.0 and d["seed"] == SEED
    base = mc.draw_case(SEED, d["worst"]["index"], horizon=1.0)
    assert d["worst"]["kt"] == pytest.approx(3.0 * base.kt, rel=1e-15)
    assert main(["montecarlo", "--samples", "6", "--horizon", "1", "--kt-probe", "--factors", "1", "2"]) == 0
    assert "largest factor without violation" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["--samples", "0"], "samples must be an integer >= 1"),
        (["--samples", "abc"], "invalid int value"),
        (["--variant", "bogus"], "invalid choice"),
        (["--replay", "{bad json"], "replay is not valid JSON"),
        (["--replay", '{"variant": "derived"}'], "missing the key"),
        (["--replay", "/nonexistent/case.json"], "no file"),
        (["--chunk", "3", "--chunks", "2", "--samples", "4"], "chunk must satisfy"),
        (["--horizon", "-1"], "horizon must be finite and > 0"),
        (["--kt-probe", "--kt-factor", "3"], "--kt-factor applies to a campaign only, not to --kt-probe"),
        (["--kt-probe", "--chunks", "2"], "--chunks applies to a campaign only, not to --kt-probe"),
        (["--factors", "1", "2"], "--factors applies to --kt-probe only, not to a campaign"),
        (["--merge", "a.json", "--seed", "3"], "--seed applies to a campaign and --kt-probe only, not to --merge"),
        (["--replay", "{}", "--fast"], "--fast applies to a campaign and --kt-probe only, not to --replay"),
        (["--replay", "{}", "--merge", "a.json"], "not allowed with argument"),
        (["--kt-probe", "--replay", "{}"], "not allowed with argument"),
    ],
)
def test_cli_bad_input_one_line_exit_2(argv, match, capsys):
    assert main(["montecarlo", *argv]) == 2
    err = capsys.readouterr().err
    assert match in err
    assert err.count("\n") == 1


def test_validation_names_parameter():
    with pytest.raises(ValueError, match="variant must be one of"):
        mc.draw_case(0, 0, variant="typo")
    with pytest.raises(ValueError, match="seed must be an integer >= 0"):
        mc.run_campaign(3, -1, horizon=T)
    with pytest.raises(ValueError, match="horizon must be a positive integer multiple of dt"):
        mc.run_campaign(3, 0, horizon=1.005)


def test_kt_far_above_bound_violates_and_check_reports_it():
    """k_t = 1e4 x eq. (14) moves B out of the octahedron: check (a) reports a violation (it can fail)."""
    from dataclasses import replace

    results = [
        replay(replace(c, kt=1e4 * c.kt, kt_factor=1e4)) for c in (mc.draw_case(7, i, horizon=T) for i in range(6))
    ]
    assert any(not r.load_ok for r in results)
    assert all(r.load_ok == (r.max_load <= 1 + mc.LOAD_TOL) for r in results)
    assert max(r.max_load_B for r in results) >= 1.0


def test_merge_summaries_rejects_non_summaries():
    with pytest.raises(ValueError, match="parts must contain at least one chunk summary"):
        mc.merge_summaries([])
    with pytest.raises(ValueError, match=r"parts\[0\] must be a chunk summary"):
        mc.merge_summaries([[1, 2]])
    with pytest.raises(ValueError, match=r"parts\[0\] is not a chunk summary .*missing chunks"):
        mc.merge_summaries([{"chunk": 0}])


def test_cli_merge_bad_file_one_line_exit_2(tmp_path, capsys):
    path = tmp_path / "part.json"
    path.write_text("[1, 2]")
    assert main(["montecarlo", "--merge", str(path)]) == 2
    err = capsys.readouterr().err
    assert "must be a chunk summary" in err and err.count("\n") == 1


def test_draw_equals_the_public_api_composition():
    """draw_case's inlined drawing gives bit for bit what random_reference and initial_errors give."""
    from omniproof.model.references import random_reference
    from omniproof.simulation.closed_loop import initial_errors

    for i in range(40):
        c = mc.draw_case(2026, i)
        rng = np.random.default_rng(np.random.SeedSequence(2026, spawn_key=(i,)))
        for _ in range(5):  # V, d, eps, alpha, mu
            rng.uniform()
        ref = random_reference(rng, 1, V=c.V, d=c.d, eps=c.eps, n_terms=3, freq_range=(0.05, 1.0), fill=(0.1, 0.99))
        for name in ("amplitude", "frequency", "phase", "offset"):
            assert np.array_equal(getattr(ref, name), getattr(c.reference, name)), (i, name)
        e = initial_errors(ref, c.pose0)
        assert c.errors0 == (float(e.x_e[0]), float(e.y_e[0]), float(e.theta_e[0]))


def test_base_draw_equals_the_public_api_composition():
    """On a wheel layout too, draw_case's inlined drawing gives bit for bit what random_reference(base=...) and
    kt_closed_form with the base's lever D (OmniBase.kt_lever) give."""
    from omniproof.model.base import PRESETS
    from omniproof.model.references import random_reference

    for name in ("kiwi", "irregular"):
        base = PRESETS[name]
        for i in range(20):
            c = mc.draw_case(2026, i, base=base)
            rng = np.random.default_rng(np.random.SeedSequence(2026, spawn_key=(i,)))
            for _ in range(3):  # eps, alpha, mu
                rng.uniform()
            ref = random_reference(rng, 1, base=base, eps=c.eps, n_terms=3, freq_range=(0.05, 1.0), fill=(0.1, 0.99))
            for field in ("amplitude", "frequency", "phase", "offset"):
                assert np.array_equal(getattr(ref, field), getattr(c.reference, field)), (name, i, field)
            e = c.errors0
            D = float(base.kt_lever())
            assert c.kt == kt_closed_form(*e, d=D, eps=c.eps, alpha=c.alpha, mu=c.mu), (name, i)
