"""Command line: ``omniproof verify | reproduce | montecarlo | bench``.

Every subcommand lives in the module of its idea and registers itself through ``add_cli(sub)``;
this module only parses and turns bad input into one line on stderr and exit code 2.  Help texts
are plain text (no markup) and show every default (:class:`HelpFormatter`).

Exit codes: 0 success (a refuted paper claim is a finding, not a failure), 1 a check crashed or
(``verify --expect``) a verdict differs, 2 bad input (unknown claim id, bad option, invalid parameter
value, missing or malformed file), 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import textwrap
from collections.abc import Sequence

from ..util.version import __version__

__all__ = ["main", "build_parser", "UsageError", "HelpFormatter"]

# Modules that provide subcommands through ``add_cli(subparsers)``, in help order.
_COMMAND_MODULES = (
    "omniproof.cli.verify",
    "omniproof.cli.reproduce",
    "omniproof.cli.montecarlo",
    "omniproof.cli.bench",
)

_DESCRIPTION = (
    "Machine checks of every claim of the paper 'Trajectory Tracking Control for Omnidirectional "
    "Mobile Robots with Input Constraints': sympy identities, z3 proofs, simulation and Monte Carlo. "
    "Run 'omniproof COMMAND --help' for the options of a command."
)

_EPILOG = (
    "exit codes (every command):\n"
    "  0    success; a refuted or corrected paper claim is a finding, not a failure\n"
    "  1    a check crashed, or 'verify --expect FILE' found a verdict that differs from FILE\n"
    "  2    bad input: unknown claim id, bad option or value, missing or malformed file\n"
    "  130  interrupted (Ctrl-C)"
)


class UsageError(Exception):
    """Bad command-line input: printed as one line, exit code 2."""


class HelpFormatter(argparse.HelpFormatter):
    """Wraps the paragraphs of descriptions and epilogs, keeps paragraphs with indented lines (examples,
    tables) as written, and appends ``(default: X)`` to every option whose default is not None or
    False, unless its help already says ``(default``."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        paragraphs = text.split("\n\n")
        out = []
        for par in paragraphs:
            lines = par.splitlines()
            if any(line[:1].isspace() for line in lines):  # an example or a table: kept as written
                out.append("\n".join(indent + line for line in lines))
            else:
                out.append(textwrap.fill(" ".join(par.split()), width, initial_indent=indent, subsequent_indent=indent))
        return "\n\n".join(out)

    def _split_lines(self, text: str, width: int) -> list[str]:  # never split 'omniproof-sec4' at its hyphen
        return textwrap.wrap(" ".join(text.split()), width, break_on_hyphens=False)

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if default is None or default is False or default is argparse.SUPPRESS or "(default" in text:
            return text
        if not action.option_strings and action.nargs not in (argparse.OPTIONAL, argparse.ZERO_OR_MORE):
            return text
        if isinstance(default, list | tuple):
            shown = " ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in default)
        elif isinstance(default, float):
            shown = f"{default:g}"
        else:
            shown = str(default)
        return f"{text} (default: {shown.replace('%', '%%')})"


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # one line, exit 2, no usage dump
        raise UsageError(f"{self.prog}: {' '.join(message.split())}")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available subcommand."""
    parser = _Parser(prog="omniproof", description=_DESCRIPTION, epilog=_EPILOG)
    parser.add_argument("--version", action="version", version=f"omniproof {__version__}")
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
    except SystemExit as exc:  # --help and --version: argparse prints, then exits 0
        return exc.code if isinstance(exc.code, int) else 0
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except (ValueError, OSError) as exc:
        print(f"omniproof: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("omniproof: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
