"""Options that apply to some modes of a subcommand only (``montecarlo --kt-probe``, ``bench --proofs``).

An option registered with :meth:`ModeOptions.add` has the argparse default None (False for a flag), so
that the command can tell whether it was given; the default it stands for is shown in the help as
``(default: X)`` and filled in by the command.  An option given in a mode it does not apply to is bad
input (a ValueError: one line on stderr, exit code 2), never silently ignored.
"""

from __future__ import annotations

import argparse
from typing import Any

__all__ = ["ModeOptions"]


class ModeOptions:
    """Which options of one subcommand apply to which of its modes."""

    def __init__(self, command: str) -> None:
        self.command = command
        self._applies: dict[str, tuple[str, tuple[str, ...]]] = {}

    def add(self, group: Any, modes: tuple[str, ...], *flags: str, shown: Any = None, **kw: Any) -> argparse.Action:
        """``group.add_argument(*flags, **kw)`` for ``modes`` only; ``shown`` is the default named in the help."""
        if shown is not None:
            kw["help"] = f"{kw.get('help', '')} (default: {shown})".strip()
        action = group.add_argument(*flags, **kw)
        self._applies[action.dest] = (flags[0], tuple(modes))
        return action

    def check(self, args: argparse.Namespace, mode: str) -> None:
        """ValueError naming the first given option that does not apply to ``mode``."""
        for dest, (flag, modes) in self._applies.items():
            if getattr(args, dest, None) not in (None, False) and mode not in modes:
                raise ValueError(f"{self.command}: {flag} applies to {' and '.join(modes)} only, not to {mode}")
