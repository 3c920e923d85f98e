"""How conservative is the k_t bound (13)?  Monte Carlo with k_t multiplied by factors above it.

For each factor (1, 3, 10, ... 10000) the same seeded trajectories are run with ``k_t * factor``;
the largest factor at which no trajectory left the octahedron (and B stayed inside) measures the
bound's conservativeness in practice.  Sampling evidence, not proof.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

from ..model.controller import VARIANTS
from ..util import config
from ..util.validate import check_choice, check_positive
from .montecarlo import (
    DT,
    KT_RULES,
    PROBE_FACTORS,
    _check_dt_horizon,
    _check_int,
    _key,
    _run_cases,
    draw_case,
)

__all__ = ["KtProbe", "kt_probe", "default_probe_samples", "default_probe_horizon", "PROBE_SAMPLES", "PROBE_HORIZON"]

#: Size and horizon of the probe in full and fast mode (the defaults of :func:`kt_probe`).
PROBE_SAMPLES = config.Size("{:,} trajectories", 2000, 120)
PROBE_HORIZON = config.Size("horizon {:g} s", 20.0, 10.0)


@dataclass(frozen=True)
class KtProbe:
    """k_t above the bound (13): the same trajectories with ``k_t = factor * k_t(rule)``.

    Attributes
    ----------
    factors : tuple of float
        The multipliers tried (ascending).
    violations, b_outside, lyapunov_increases, negative_gains, converged : tuple of int
        Per factor: (a) wheel-limit violations, trajectories whose point B (eq. 11) left the octahedron
        (load_B >= 1, what (13) is meant to prevent), (b), (c) and (d) counts.
    max_load, max_load_B : tuple of float
        Per factor, largest input load and largest load of B.
    largest_safe_factor : float or None
        Largest factor such that it and every smaller factor tried showed no wheel-limit violation.
    first_violating_factor : float or None
        Smallest factor with a violation (None: none seen).
    worst : dict or None
        The worst-load case at ``first_violating_factor`` (replayable), else at the largest factor.
    samples, seed, variant, kt_rule, horizon, dt :
        Campaign settings.
    """

    factors: tuple[float, ...]
    violations: tuple[int, ...]
    b_outside: tuple[int, ...]
    lyapunov_increases: tuple[int, ...]
    negative_gains: tuple[int, ...]
    converged: tuple[int, ...]
    max_load: tuple[float, ...]
    max_load_B: tuple[float, ...]
    largest_safe_factor: float | None
    first_violating_factor: float | None
    worst: dict[str, Any] | None
    samples: int
    seed: int
    variant: str
    kt_rule: str
    horizon: float
    dt: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        out = dict(self.__dict__)
        for k, v in out.items():
            if isinstance(v, tuple):
                out[k] = list(v)
        return out

    def size_note(self) -> str:
        """The probe's size and horizon next to the full-mode ones (:func:`omniproof.util.config.size_note`)."""
        return config.size_note((PROBE_SAMPLES, self.samples), (PROBE_HORIZON, self.horizon))

    def table_lines(self) -> list[str]:
        """The probe table, rounded."""
        lines = [
            f"k_t probe ({self.variant}, {self.samples} trajectories, seed {self.seed}, horizon {self.horizon:g} s, "
            f"k_t = factor x {self.kt_rule})",
            f"{'factor':>8}  {'violations':>10}  {'B outside':>9}  {'max load':>9}  {'max load B':>10}  "
            f"{'V incr.':>7}  {'neg. gains':>10}  {'converged':>9}",
        ]
        for i, f in enumerate(self.factors):
            lines.append(
                f"{f:>8g}  {self.violations[i]:>10d}  {self.b_outside[i]:>9d}  {self.max_load[i]:>9.4f}  "
                f"{self.max_load_B[i]:>10.4f}  {self.lyapunov_increases[i]:>7d}  {self.negative_gains[i]:>10d}  "
                f"{self.converged[i]:>9d}"
            )
        safe = "none" if self.largest_safe_factor is None else f"{self.largest_safe_factor:g}"
        first = "none" if self.first_violating_factor is None else f"{self.first_violating_factor:g}"
        lines.append(f"largest factor without violation: {safe}; first factor with a violation: {first}")
        return lines


def default_probe_samples() -> int:
    """Probe size: 2000 trajectories (fast mode: 120)."""
    return PROBE_SAMPLES.value()


def default_probe_horizon() -> float:
    """Probe horizon in seconds: 20 (fast mode: 10)."""
    return PROBE_HORIZON.value()


def kt_probe(
    samples: int | None = None,
    seed: int = 0,
    *,
    factors: Sequence[float] = PROBE_FACTORS,
    variant: str = "derived",
    horizon: float | None = None,
    dt: float = DT,
    kt_rule: str = "closed-form",
    engine: str = "fast",
) -> KtProbe:
    """Run the same trajectories with ``k_t = factor * k_t(rule)`` for each factor (eq. 13 conservativeness).

    Defaults: ``samples`` 2000 (fast mode 120), ``horizon`` 20 s (fast mode 10 s): the bound (13)
    protects the initial transient, where the errors, and hence the k_t term of B, are largest
    (``V(t) <= V(0)``).  At factors of 1000 and more B lies far outside the octahedron, the inputs reach
    hundreds of times the wheel limit and RK4 at dt = 0.01 s is far beyond its stable step: those trajectories
    amplify rounding, so their largest loads differ between engines (measured: 37.3 vs 48.4 at factor 1000,
    fast mode) while the counts agree; at factors up to 100 both engines agree to 1e-15.  On the fast engine
    (default) every factor and eta combination runs in one kernel call; ``engine="numpy"`` runs the plain simulator.
    """
    samples = default_probe_samples() if samples is None else _check_int("samples", samples, 1)
    horizon = default_probe_horizon() if horizon is None else horizon
    dt, horizon = _check_dt_horizon(dt, horizon)
    seed = _check_int("seed", seed, 0)
    variant = check_choice("variant", variant, VARIANTS)
    kt_rule = check_choice("kt_rule", kt_rule, KT_RULES)
    fs = tuple(sorted(check_positive("factors", f) for f in factors))
    if not fs:
        raise ValueError("factors must contain at least one factor > 0")
    kw = dict(variant=variant, kt_rule=kt_rule, dt=dt, horizon=horizon, engine=engine)
    base = [draw_case(seed, i, **kw) for i in range(samples)]
    cases = [replace(c, kt_factor=f, kt=f * c.kt) for f in fs for c in base]
    done = _run_cases(cases, desc="k_t probe")
    per = [done[i * samples : (i + 1) * samples] for i in range(len(fs))]
    viol = tuple(sum(not c.result.load_ok for c in p) for p in per)
    safe = None
    for f, v in zip(fs, viol, strict=True):
        if v:
            break
        safe = f
    first = next((f for f, v in zip(fs, viol, strict=True) if v), None)
    j = fs.index(first) if first is not None else len(fs) - 1
    worst = max(per[j], key=lambda c: _key("load", c.index, c.result))
    return KtProbe(
        factors=fs,
        violations=viol,
        b_outside=tuple(sum(c.result.max_load_B >= 1.0 for c in p) for p in per),
        lyapunov_increases=tuple(sum(not c.result.lyapunov_ok for c in p) for p in per),
        negative_gains=tuple(sum(not c.result.gains_ok for c in p) for p in per),
        converged=tuple(sum(c.result.converged for c in p) for p in per),
        max_load=tuple(max(c.result.max_load for c in p) for p in per),
        max_load_B=tuple(max(c.result.max_load_B for c in p) for p in per),
        largest_safe_factor=safe,
        first_violating_factor=first,
        worst=worst.to_dict(),
        samples=samples,
        seed=seed,
        variant=variant,
        kt_rule=kt_rule,
        horizon=horizon,
        dt=dt,
    )
