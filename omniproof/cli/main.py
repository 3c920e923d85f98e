"""Command line: ``omniproof verify | reproduce | montecarlo | bench``.

Every subcommand lives in the module of its idea and registers itself through ``add_cli(sub)``;
this module only parses and turns bad input into one line on stderr and exit code 2.

Exit codes: 0 success (a refuted paper claim is a finding, not a failure), 1 a check crashed,
2 bad input (unknown claim id, bad option, invalid parameter value).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

__all__ = ["main", "build_parser", "UsageError"]

# Modules that provide subcommands through ``add_cli(subparsers)``, in help order.
_COMMAND_MODULES = (
    "omniproof.cli.verify",
    "omniproof.cli.reproduce",
    "omniproof.cli.montecarlo",
    "omniproof.cli.bench",
)


class UsageError(Exception):
    """Bad command-line input: printed as one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, no usage dump
        raise UsageError(f"{self.prog}: {message}")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available subcommand."""
    parser = _Parser(prog="omniproof", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", parser_class=_Parser, metavar="COMMAND")
    sub.required = True
    for name in _COMMAND_MODULES:
        importlib.import_module(name).add_cli(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        return int(args.func(args) or 0)
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except ValueError as exc:
        print(f"omniproof: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("omniproof: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
