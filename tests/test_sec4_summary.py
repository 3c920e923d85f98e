"""The Sec. 4 run in rounded lines (Sec4Summary.summary_lines) and the size notes of the fast-mode-sized
results shown by notebooks 06 and 07 (RK4 step of Sec. 4, samples of eq15-inside-sampling)."""

from __future__ import annotations

import pytest

from omniproof.simulation import eq15_sampling
from omniproof.simulation.sec4 import STEP, eta_sensitivity, run_sec4, summarize
from omniproof.util import config


@pytest.fixture(scope="module")
def summary():
    return summarize(run_sec4(eta="tanh", variant="derived", dt=1e-2))


def test_summary_lines_carry_the_numbers_of_the_run(summary):
    """README: Sec. 4 reproduces with max load 0.848 (eta = tanh); 60 s at dt 1e-2 s is 6000 steps."""
    lines = summary.summary_lines()
    assert lines[0] == "law (15) derived, eta = tanh: RK4 dt = 0.01 s, T = 60 s, 6000 steps"
    assert lines[1].startswith(f"max octahedron load (every step) = {summary.max_load:.4f}")
    assert f"{summary.max_load:.3f}" == "0.848"
    assert lines[2] == f"max wheel speed = {summary.max_wheel_speed:.4f} m/s <= V = 2: True"
    assert lines[3].endswith("max |error| at T <= 1e-06: True")
    assert lines[5] == "min gains k_x, k_y, k_theta = " + ", ".join(f"{g:.3f}" for g in summary.min_gains)


def test_sec4_step_note_names_the_full_mode_step(summary):
    """Full mode integrates Sec. 4 with dt = 2e-3 s, fast mode with 1e-2 s (omniproof.simulation.sec4)."""
    assert (STEP.full, STEP.fast) == (2e-3, 1e-2)
    config.set_fast_mode(True)
    try:
        assert summary.size_note() == (
            "fast mode: RK4 dt = 0.01 s (full mode: RK4 dt = 0.002 s; the README's figures are full mode)"
        )
        assert eta_sensitivity(etas=("tanh",)).size_note() == summary.size_note()
    finally:
        config.set_fast_mode(None)


def test_inside_sampling_note_names_the_full_mode_count():
    """Claim eq15-inside-sampling: 100,000 samples in full mode, 20,000 in fast mode."""
    r = eq15_sampling.inside_sampling(200)
    assert r.size_note().startswith("custom sizes: 200 admissible samples (full mode: 100,000 admissible samples")
    assert (eq15_sampling.SAMPLES.full, eq15_sampling.SAMPLES.fast) == (100_000, 20_000)
