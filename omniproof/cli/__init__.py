"""Layer 7, the command line ``omniproof``: one module per subcommand, :mod:`~omniproof.cli.main` parses.

May import: every other layer.
"""

from .main import UsageError, build_parser, main

__all__ = ["main", "build_parser", "UsageError"]
