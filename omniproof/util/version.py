"""The package version, in one place: ``omniproof.__version__``, ``omniproof --version`` and the wheel
metadata (pyproject.toml reads it with ``[tool.setuptools.dynamic]``) all take it from here."""

__all__ = ["__version__"]

__version__ = "0.1.0"
