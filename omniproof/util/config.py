"""Run-wide settings: the fast mode switch.

``OMNIPROOF_FAST=1`` in the environment (or ``omniproof verify --fast``) makes sampling and
simulation checks use smaller sample counts and shorter horizons.  The code path is the same and
every check still asserts its claim; only the amount of evidence changes, and each result says
which sizes it used.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["fast_mode", "set_fast_mode", "pick", "forced"]

_override: bool | None = None


def fast_mode() -> bool:
    """True when fast mode is on (``set_fast_mode`` wins over ``OMNIPROOF_FAST``)."""
    if _override is not None:
        return _override
    return os.environ.get("OMNIPROOF_FAST", "").strip().lower() in {"1", "true", "yes", "on"}


def set_fast_mode(on: bool | None) -> None:
    """Force fast mode on or off (``None`` returns control to the environment variable)."""
    global _override
    _override = on


def pick(full, fast):
    """Return ``fast`` in fast mode, else ``full`` (for sample counts and horizons)."""
    return fast if fast_mode() else full


@contextmanager
def forced(on: bool) -> Iterator[None]:
    """Within the block, fast mode is ``on`` whatever was set before; the previous setting is restored after.

    Used to read both sizes of a default, e.g. for help texts: ``with forced(False): n = default_samples()``.
    """
    global _override
    prev = _override
    _override = bool(on)
    try:
        yield
    finally:
        _override = prev
