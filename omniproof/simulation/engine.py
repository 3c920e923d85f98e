"""One entry point for the closed loop (1), (4), (6), (15): the fast kernel where it applies, else numpy.

:func:`simulate` takes the arguments of :func:`omniproof.simulation.closed_loop.simulate` (the plain numpy
simulator, the reference implementation) plus ``engine``:

* ``"auto"`` (default): the fast kernel (:func:`omniproof.simulation.fastbatch.simulate_batch`) when it can
  run the request (shipped etas by name, a :class:`~omniproof.model.references.SinusoidReference` of at most
  :data:`~omniproof.simulation.fastbatch.KMAX` terms per coordinate, the paper's robot or any
  :class:`~omniproof.OmniBase` of at most :data:`~omniproof.simulation.fastbatch.NWMAX` wheels, outside
  ``"raise"`` or ``"record"``, no ``wrap_heading``), else the numpy path, and the result says why
  (``SimResult.engine == "numpy"``, ``SimResult.engine_note``);
* ``"fast"``: the fast kernel or a ValueError saying why it cannot;
* ``"numpy"``: the numpy path.

Both compute the same trajectories and per-step statistics to rounding (``tests/test_fastbatch.py``).

:func:`simulate_sampled` does the same for the zero-order-hold simulator
(:func:`omniproof.simulation.sampled.simulate_sampled`, the numpy reference): under ``"auto"`` the
compiled kernel (:func:`omniproof.simulation.fastzoh.simulate_sampled_fast`) when it can run the law (the
construction (15), derived or printed, on the paper's robot or an :class:`~omniproof.OmniBase` of at most
:data:`~omniproof.simulation.fastbatch.NWMAX` wheels, shipped etas; law (9) with constant gains, clipped or
scaled; a SinusoidReference; pose noise and motor lag are supported), else numpy with
``SampledResult.engine_note`` saying why
(``tests/test_fastzoh.py`` pins the two paths case by case).
"""

from __future__ import annotations

from dataclasses import replace

from ..util.validate import check_choice
from .closed_loop import SimResult
from .closed_loop import simulate as simulate_numpy

__all__ = ["ENGINE_CHOICES", "fallback_reason", "simulate", "simulate_sampled"]

#: Values of ``engine``.
ENGINE_CHOICES = ("auto", "fast", "numpy")


def fallback_reason(reference, eta="tanh", eta1=None, eta2=None, eta3=None, **options) -> str | None:
    """None when the fast kernel can run this reference, these etas and options (base, wrap_heading,
    outside); else the reason, in words."""
    from .fastbatch import fast_etas

    return fast_etas(eta, eta1, eta2, eta3, reference=reference, **options)


def simulate(reference, pose0, *, engine: str = "auto", **kw) -> SimResult:
    """:func:`omniproof.simulation.closed_loop.simulate` on the engine chosen by ``engine`` (module docstring).

    Returns
    -------
    SimResult
        ``engine`` is ``"fast"`` or ``"numpy"``; ``engine_note`` holds the reason for a fallback under
        ``engine="auto"`` (None otherwise).
    """
    engine = check_choice("engine", engine, ENGINE_CHOICES)
    if engine == "numpy":
        return simulate_numpy(reference, pose0, **kw)
    etas = {k: kw.get(k) for k in ("eta1", "eta2", "eta3")}
    opts = {k: kw[k] for k in ("base", "wrap_heading", "outside") if k in kw}
    reason = fallback_reason(reference, kw.get("eta", "tanh"), **etas, **opts)
    if reason is None:
        from .fastbatch import simulate_batch

        return simulate_batch(reference, pose0, **kw)
    if engine == "fast":
        raise ValueError(f"engine 'fast' cannot run this: {reason}")
    return replace(simulate_numpy(reference, pose0, **kw), engine_note=f"numpy path: {reason}")


def simulate_sampled(reference, pose0, law, *, engine: str = "auto", **kw):
    """:func:`omniproof.simulation.sampled.simulate_sampled` on the engine chosen by ``engine`` (module docstring).

    Returns
    -------
    omniproof.simulation.sampled.SampledResult
        ``engine`` is ``"fast"`` or ``"numpy"``; ``engine_note`` holds the reason for a fallback under
        ``engine="auto"`` (None otherwise).
    """
    from .sampled import simulate_sampled as sampled_numpy

    engine = check_choice("engine", engine, ENGINE_CHOICES)
    if engine == "numpy":
        return sampled_numpy(reference, pose0, law, **kw)
    from .fastzoh import fast_zoh_reason, simulate_sampled_fast

    reason = fast_zoh_reason(reference, law, lag=kw.get("lag", 0.0))
    if reason is None:
        return simulate_sampled_fast(reference, pose0, law, **kw)
    if engine == "fast":
        raise ValueError(f"engine 'fast' cannot run this: {reason}")
    return replace(sampled_numpy(reference, pose0, law, **kw), engine_note=f"numpy path: {reason}")
