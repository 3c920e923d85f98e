"""Monte Carlo campaigns (eq. 1, 4-6, 15 under RK4) on a Dask cluster: chunks are Dask tasks.

:func:`run_dask` splits a campaign into ``chunks`` chunks, submits one Dask task per chunk (each task is
:func:`omniproof.simulation.montecarlo.run_chunk`, the same primitive as ``montecarlo --chunk i --chunks n``)
and merges the chunk summaries with :func:`omniproof.simulation.montecarlo.merge_summaries`.  Trajectory i is
drawn from ``SeedSequence(seed).spawn(samples)[i]`` wherever and whenever its task runs, so the merged
summary is the serial one (``montecarlo --json``), field by field; only the ``"dask"`` entry (scheduler,
workers, tasks) is added.  A task runs the fast kernel on one numba thread: Dask supplies the parallelism.

Dask is an optional extra (``pip install 'omniproof[dask]'``); without it :func:`run_dask` raises
:class:`DaskMissing` (a ValueError: one line and exit code 2 on the command line).
"""

from __future__ import annotations

import time
from typing import Any

from ..util.progress import progress
from ..util.validate import check_int
from .montecarlo import default_horizon, default_samples, draw_case, merge_summaries

__all__ = ["DaskMissing", "default_chunks", "run_dask", "chunk_task"]


class DaskMissing(ValueError):
    """Dask (the ``omniproof[dask]`` extra) is not installed."""


def default_chunks(samples: int) -> int:
    """Tasks for a campaign: one per 2,500 trajectories (at least 1; at most ``samples``)."""
    return max(1, min(samples, -(-samples // 2500)))


def chunk_task(seed: int, chunk: int, chunks: int, kw: dict[str, Any]) -> dict[str, Any]:
    """One Dask task: chunk ``chunk`` of ``chunks`` on one numba thread; returns its summary (``to_dict``)."""
    import numba

    from .montecarlo import run_chunk

    numba.set_num_threads(1)
    return run_chunk(seed, chunk, chunks, **kw).to_dict()


def _client(address: str | None):
    try:
        import distributed
    except ImportError:
        raise DaskMissing(
            "--dask needs Dask, which is not installed: pip install 'omniproof[dask]' (dask and distributed)"
        ) from None
    if address is None:
        return distributed.Client(), "local cluster"
    return distributed.Client(address), address


def run_dask(
    seed: int,
    samples: int | None = None,
    *,
    chunks: int | None = None,
    address: str | None = None,
    **kw: Any,
) -> dict[str, Any]:
    """Run a campaign as Dask tasks and return its merged summary (the serial JSON plus ``"dask"``).

    Parameters
    ----------
    seed, samples : int
        Campaign seed (>= 0) and trajectories (default :func:`~omniproof.simulation.montecarlo.default_samples`).
    chunks : int, optional
        Tasks (default :func:`default_chunks`); ``1 <= chunks <= samples``.
    address : str, optional
        Scheduler address such as ``tcp://host:8786``; None starts a local cluster (``distributed.Client()``).
    **kw
        Passed to :func:`~omniproof.simulation.montecarlo.run_chunk` (variant, horizon, dt, kt_rule,
        kt_factor, engine).
    """
    samples = default_samples() if samples is None else check_int("samples", samples, 1)
    seed = check_int("seed", seed, 0)
    chunks = default_chunks(samples) if chunks is None else check_int("chunks", chunks, 1)
    if chunks > samples:
        raise ValueError(f"chunks must be <= samples = {samples}; got {chunks!r}")
    if kw.get("horizon") is None:
        kw["horizon"] = default_horizon()
    draw_case(seed, 0, **kw)  # bad options fail here, before a cluster starts
    kw = dict(kw, samples=samples)
    client, where = _client(address)
    t0 = time.perf_counter()
    try:
        from distributed import as_completed

        workers = len(client.scheduler_info().get("workers", {}))
        futures = [client.submit(chunk_task, seed, i, chunks, kw, pure=False) for i in range(chunks)]
        parts = [f.result() for f in progress(as_completed(futures), total=chunks, desc="dask tasks")]
    finally:
        client.close()
    out = merge_summaries(parts)
    out["dask"] = {"scheduler": where, "workers": workers, "tasks": chunks, "seconds": time.perf_counter() - t0}
    return out
