"""Shared fixtures: each claim check runs once per test session (fast mode), and tests read its result."""

from __future__ import annotations

import functools
import os

import pytest

os.environ.setdefault("OMNIPROOF_FAST", "1")
os.environ.setdefault("TQDM_DISABLE", "1")


@functools.cache
def _run(claim_id: str):
    from omniproof.claims import run_claim

    return run_claim(claim_id)


@pytest.fixture(scope="session")
def claim_result():
    """``claim_result(id)`` -> the ClaimResult of running that claim's check (cached for the session)."""
    return _run
