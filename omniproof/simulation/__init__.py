"""Layer 4, numeric evidence: simulation, sampling and Monte Carlo (evidence, not proof).

- :mod:`~omniproof.simulation.closed_loop`    batch RK4 of the closed loop (1), (4), (6), (15)
- :mod:`~omniproof.simulation.fastsim`        the same, compiled (numba), one shared reference
- :mod:`~omniproof.simulation.fastbatch`      compiled, a reference per robot, every per-step statistic
- :mod:`~omniproof.simulation.engine`         fast kernel where it applies, else numpy (and why)
- :mod:`~omniproof.simulation.casadi_ref`     a tight reference solution (casadi cvodes)
- :mod:`~omniproof.simulation.sec4`           the simulation of Sec. 4 (Figs. 3-4)
- :mod:`~omniproof.simulation.eq15_sampling`  eq. (15) at random states
- :mod:`~omniproof.simulation.montecarlo`, :mod:`~omniproof.simulation.replay`,
  :mod:`~omniproof.simulation.kt_probe`       seeded campaigns, replay of one case, the k_t probe
- :mod:`~omniproof.simulation.dask_campaign`  campaign chunks as Dask tasks
- :mod:`~omniproof.simulation.sampled`        zero-order hold: the law sampled at a control period h
- :mod:`~omniproof.simulation.nmpc`, :mod:`~omniproof.simulation.scenarios`, :mod:`~omniproof.simulation.compare`,
  :mod:`~omniproof.simulation.study`          the law (15) against baselines (issue 9)
- :mod:`~omniproof.simulation.bench`, :mod:`~omniproof.simulation.bench_campaign`  throughput figures

May import: :mod:`omniproof.util`, :mod:`omniproof.model`, :mod:`omniproof.symbolic`, :mod:`omniproof.proofs`.
"""

__all__: list[str] = []
