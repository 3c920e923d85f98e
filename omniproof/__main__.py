"""``python -m omniproof``: the same command line as ``omniproof`` (:func:`omniproof.cli.main`)."""

import sys

from .cli.main import main

__all__: list[str] = []

if __name__ == "__main__":
    sys.exit(main())
