"""Layer 0, utilities: input validation, the fast-mode switch, progress bars.

Holds :mod:`~omniproof.util.validate` (the ValueError messages that name parameter, value and allowed
range), :mod:`~omniproof.util.config` (``OMNIPROOF_FAST`` and the sizes it switches),
:mod:`~omniproof.util.progress` (tqdm on a terminal only), :mod:`~omniproof.util.version` (the package
version, in one place) and :mod:`~omniproof.util.markdown` (the tables results show in notebooks).

May import: nothing else of omniproof (numpy and the standard library only).
"""

__all__: list[str] = []
