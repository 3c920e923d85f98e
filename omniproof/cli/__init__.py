"""Layer 7, the command line ``omniproof``: one module per subcommand, :mod:`~omniproof.cli.main` parses.

Subcommands: ``verify`` (with ``--list``, ``--expect``, ``--write-expected``), ``reproduce``, ``montecarlo``,
``bench``; :mod:`~omniproof.cli.modes` rejects an option given in a mode it does not apply to.
``python -m omniproof`` (``omniproof/__main__.py``) runs the same command line.

May import: every other layer.
"""

from .main import UsageError, build_parser, main

__all__ = ["main", "build_parser", "UsageError"]
