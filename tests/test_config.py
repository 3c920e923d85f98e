"""omniproof.util.config: the fast-mode switch and the sizes that name their full-mode value (Size, size_note)."""

from __future__ import annotations

import pytest

from omniproof.util import config
from omniproof.util.config import Size, size_note

TRAJ = Size("{:,} trajectories", 10_000, 300)
HOR = Size("horizon {:g} s", 60.0, 30.0)


@pytest.fixture
def fast():
    config.set_fast_mode(True)
    yield
    config.set_fast_mode(None)


@pytest.fixture
def full():
    config.set_fast_mode(False)
    yield
    config.set_fast_mode(None)


def test_size_value_follows_the_mode(fast):
    assert TRAJ.value() == 300 and HOR.value() == 30.0
    config.set_fast_mode(False)
    assert TRAJ.value() == 10_000 and HOR.value() == 60.0


def test_fast_sizes_name_the_full_mode_ones(fast):
    """The Monte Carlo line of issue 7: "fast mode: 300 trajectories (full mode: 10,000 ...)"."""
    assert size_note((TRAJ, 300), (HOR, 30.0)) == (
        "fast mode: 300 trajectories, horizon 30 s (full mode: 10,000 trajectories, horizon 60 s; "
        "the README's figures are full mode)"
    )
    note = "fast mode: 300 trajectories (full mode: 10,000 trajectories; the README's figures are full mode)"
    assert TRAJ.note() == note


def test_full_sizes_say_they_are_the_readme_sizes(full):
    assert TRAJ.note() == "full mode: 10,000 trajectories (the sizes of the README's figures)"
    assert size_note((TRAJ, 10_000), (HOR, 60.0)).startswith("full mode: 10,000 trajectories, horizon 60 s")


def test_sizes_neither_fast_nor_full_are_custom(fast):
    note = size_note((TRAJ, 12), (HOR, 30.0))
    assert note.startswith("custom sizes: 12 trajectories, horizon 30 s (full mode: 10,000 trajectories")


@pytest.mark.parametrize("bad", [(), ((300, TRAJ),), (("{}", 1, 2),)])
def test_size_note_rejects_anything_but_size_value_pairs(bad):
    with pytest.raises(ValueError, match="size_note"):
        size_note(*bad)
