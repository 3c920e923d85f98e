"""Run-wide settings: the fast mode switch, and the sizes that depend on it.

``OMNIPROOF_FAST=1`` in the environment (or ``omniproof verify --fast``) makes sampling and
simulation checks use smaller sample counts and shorter horizons.  The code path is the same and
every check still asserts its claim; only the amount of evidence changes, and each result says
which sizes it used.  A :class:`Size` holds one such size in both modes, so that a result can say
how its numbers compare with the full-mode figures of the README (:func:`size_note`).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

__all__ = ["fast_mode", "set_fast_mode", "pick", "forced", "Size", "size_note"]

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


@dataclass(frozen=True)
class Size:
    """One size of a check (sample count, horizon, step) in full mode and in fast mode.

    Attributes
    ----------
    label : str
        How to print a value: a format string with one ``{}`` field, for example
        ``"{:,} trajectories"`` or ``"horizon {:g} s"``.
    full, fast : int or float
        The value in full mode (``omniproof verify``, the README's figures) and in fast mode
        (tests, stored notebooks).
    """

    label: str
    full: int | float
    fast: int | float

    def value(self) -> int | float:
        """The value for the current mode (:func:`pick`)."""
        return pick(self.full, self.fast)

    def format(self, value: int | float | None = None) -> str:
        """``label`` filled with ``value`` (default: :meth:`value`)."""
        return self.label.format(self.value() if value is None else value)

    def note(self) -> str:
        """:func:`size_note` of this size at the current mode's value."""
        return size_note((self, self.value()))


def size_note(*used: tuple[Size, int | float]) -> str:
    """One line that names the sizes a result used and, where they are not the full-mode sizes, those too.

    Parameters
    ----------
    *used : (Size, value) pairs
        Each size with the value the result was computed at.

    Returns
    -------
    str
        ``"full mode: 10,000 trajectories, horizon 60 s (the sizes of the README's figures)"`` when every
        value is its full-mode value; else ``"fast mode: 300 trajectories, horizon 30 s (full mode: 10,000
        trajectories, horizon 60 s; the README's figures are full mode)"``, with ``"custom sizes"`` in
        place of ``"fast mode"`` when the values are neither all fast nor all full.
    """
    if not used:
        raise ValueError("size_note needs at least one (Size, value) pair; got none")
    for item in used:
        if not (isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], Size)):
            raise ValueError(f"size_note arguments must be (Size, value) pairs; got {item!r}")
    now = ", ".join(s.format(v) for s, v in used)
    if all(v == s.full for s, v in used):
        return f"full mode: {now} (the sizes of the README's figures)"
    mode = "fast mode" if all(v == s.fast for s, v in used) else "custom sizes"
    full = ", ".join(s.format(s.full) for s, _ in used)
    return f"{mode}: {now} (full mode: {full}; the README's figures are full mode)"
