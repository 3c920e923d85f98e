"""Progress display: a tqdm bar on a terminal, silent in CI, notebooks and pipes."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Iterator
from typing import TypeVar

__all__ = ["progress", "progress_enabled"]

T = TypeVar("T")


def progress_enabled() -> bool:
    """True only when stderr is a terminal and neither CI nor TQDM_DISABLE is set."""
    if os.environ.get("CI") or os.environ.get("TQDM_DISABLE"):
        return False
    return bool(getattr(sys.stderr, "isatty", lambda: False)())


def progress(it: Iterable[T], *, total: int | None = None, desc: str = "") -> Iterator[T]:
    """Wrap ``it`` in a tqdm bar on stderr when :func:`progress_enabled`, else yield it unchanged."""
    if not progress_enabled():
        yield from it
        return
    from tqdm import tqdm

    yield from tqdm(it, total=total, desc=desc, file=sys.stderr, leave=False, dynamic_ncols=True)
