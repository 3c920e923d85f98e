"""Sampling evidence (not proof) that the law (15) as derived keeps the inputs in the octahedron (3).

A sample is *admissible* when it satisfies the hypotheses of the construction of Sec. 3.2: the
reference inputs satisfy eq. (5) for some ``0 < eps < 1``, and ``k_t > 0`` is small enough that
B = OA + AB of eq. (11) lies strictly inside the octahedron (what eq. (13) ensures).  The check
runs :func:`omniproof.control` on every sample, for both variants, and counts inputs with
``(|v_x| + |v_y| + d|omega|)/V > 1 + tol`` and negative gains.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.controller import control, sinc
from ..model.eta import ETAS
from ..util.config import Size, size_note

__all__ = ["InsideSampling", "sample_admissible", "inside_sampling", "LOAD_TOL", "SAMPLES"]

#: Number of samples of claim ``eq15-inside-sampling`` in full and fast mode.
SAMPLES = Size("{:,} admissible samples", 100_000, 20_000)

#: Rounding allowance on the load (inputs are computed in float64).
LOAD_TOL = 1e-12


def sample_admissible(n: int, seed: int) -> dict[str, np.ndarray]:
    """Draw ``n`` admissible states (``numpy.random.default_rng(seed)``).

    ``V ~ U(0.5, 5)``, ``d ~ U(0.1, 2)``, ``eps`` log-uniform in [1e-3, 0.5]; the reference load is
    ``(1 - eps) u^(1/3)`` split by Dirichlet(1, 1, 1) weights with random signs; each error is 0 with
    probability 0.1, else ``+-10^U(-4, 1.5)``; ``k_t = u (1 - load_A) / g`` with ``u = 10^U(-6, 0) (1 - 1e-6)``
    and ``g = d |v_xr y_e - v_yr x_e| |sinc(theta_e)| / V`` (so that B is strictly inside).
    """
    if int(n) < 1:
        raise ValueError(f"n must be >= 1 (allowed range: 1 <= n); got {n!r}")
    n = int(n)
    rng = np.random.default_rng(seed)
    V = rng.uniform(0.5, 5.0, n)
    d = rng.uniform(0.1, 2.0, n)
    eps = 10.0 ** rng.uniform(-3, np.log10(0.5), n)
    load = (1.0 - eps) * rng.uniform(0, 1, n) ** (1 / 3)
    w = rng.dirichlet((1.0, 1.0, 1.0), n) * rng.choice([-1.0, 1.0], (n, 3))
    vxr, vyr, wr = load * V * w[:, 0], load * V * w[:, 1], load * V * w[:, 2] / d
    errs = []
    for _ in range(3):
        mag = 10.0 ** rng.uniform(-4, 1.5, n)
        e = mag * rng.choice([-1.0, 1.0], n)
        e[rng.uniform(0, 1, n) < 0.1] = 0.0
        errs.append(e)
    xe, ye, te = errs
    c = np.cos(te)
    load_A = (np.abs(vxr * c) + np.abs(vyr * c) + d * np.abs(wr)) / V
    g = d * np.abs(vxr * ye - vyr * xe) * np.abs(sinc(te)) / V
    u = 10.0 ** rng.uniform(-6, 0, n) * (1 - 1e-6)
    kt = np.where(g > 0, u * (1.0 - load_A) / np.where(g > 0, g, 1.0), 10.0 ** rng.uniform(-6, 1, n))
    return {
        "x_e": xe,
        "y_e": ye,
        "theta_e": te,
        "v_xr": vxr,
        "v_yr": vyr,
        "omega_r": wr,
        "V": V,
        "d": d,
        "k_t": kt,
        "eps": eps,
    }


@dataclass(frozen=True)
class InsideSampling:
    """Result of :func:`inside_sampling` (counts over all samples; loads divided by V).

    ``n_outside`` / ``printed_n_outside``: samples whose input leaves the octahedron (load > 1 + tol);
    ``n_negative_gain``: derived samples with a gain below ``-1e-9``; ``printed_n_negative_k_theta``:
    printed samples with ``k_theta < -1e-9``; ``worst_printed``: the printed sample with the largest load.
    """

    n: int
    seed: int
    max_load: float
    n_outside: int
    n_negative_gain: int
    max_load_B: float
    printed_max_load: float
    printed_n_outside: int
    printed_n_negative_k_theta: int
    worst_printed: dict
    eta_groups: tuple
    n_public_checked: int
    public_max_diff: float

    def size_note(self) -> str:
        """The number of samples next to the full-mode one (:func:`omniproof.util.config.size_note`)."""
        return size_note((SAMPLES, self.n))


def inside_sampling(n: int = 100_000, seed: int = 20261215) -> InsideSampling:
    """Run both variants of (15) on ``n`` admissible samples (three groups of eta_1, eta_2, eta_3 choices)."""
    s = sample_admissible(n, seed)
    names = tuple(ETAS)
    groups = np.arange(n) % 3
    loads = {"derived": np.empty(n), "printed": np.empty(n)}
    load_B = np.empty(n)
    neg_gain = np.zeros(n, dtype=bool)
    neg_kth_printed = np.zeros(n, dtype=bool)
    used = []
    for g in range(3):
        idx = groups == g
        etas = (names[g], names[(g + 1) % 3], names[(g + 2) % 3])
        used.append(etas)
        args = [s[k][idx] for k in ("x_e", "y_e", "theta_e", "v_xr", "v_yr", "omega_r")]
        for variant in ("derived", "printed"):
            # V, d, k_t vary per sample: the law is elementwise, so pass them through a per-sample loop-free call.
            r = _control_arrays(args, s["V"][idx], s["d"][idx], s["k_t"][idx], etas, variant)
            loads[variant][idx] = (np.abs(r.vx) + np.abs(r.vy) + s["d"][idx] * np.abs(r.omega)) / s["V"][idx]
            if variant == "derived":
                load_B[idx] = r.load_B
                neg_gain[idx] = (r.kx < -1e-9) | (r.ky < -1e-9) | (r.k_theta < -1e-9)
            else:
                neg_kth_printed[idx] = r.k_theta < -1e-9
    # The public API (scalar V, d, k_t, validated) gives the same inputs: cross-check the first samples.
    m = min(n, 60)
    public_diff = 0.0
    for i in range(m):
        g = groups[i]
        r = control(
            *(s[k][i] for k in ("x_e", "y_e", "theta_e", "v_xr", "v_yr", "omega_r")),
            V=s["V"][i],
            d=s["d"][i],
            kt=s["k_t"][i],
            eta1=used[g][0],
            eta2=used[g][1],
            eta3=used[g][2],
        )
        li = (abs(float(r.vx)) + abs(float(r.vy)) + s["d"][i] * abs(float(r.omega))) / s["V"][i]
        public_diff = max(public_diff, abs(li - loads["derived"][i]))
    j = int(np.argmax(loads["printed"]))
    worst = {k: float(v[j]) for k, v in s.items()} | {"load": float(loads["printed"][j]), "etas": list(used[groups[j]])}
    return InsideSampling(
        n=n,
        seed=seed,
        max_load=float(loads["derived"].max()),
        n_outside=int(np.count_nonzero(loads["derived"] > 1 + LOAD_TOL)),
        n_negative_gain=int(np.count_nonzero(neg_gain)),
        max_load_B=float(load_B.max()),
        printed_max_load=float(loads["printed"].max()),
        printed_n_outside=int(np.count_nonzero(loads["printed"] > 1 + LOAD_TOL)),
        printed_n_negative_k_theta=int(np.count_nonzero(neg_kth_printed)),
        worst_printed=worst,
        eta_groups=tuple(used),
        n_public_checked=m,
        public_max_diff=public_diff,
    )


def _control_arrays(args, V, d, kt, etas, variant):
    """:func:`omniproof.control` with per-sample V, d, k_t (the public API takes scalars for them)."""
    from ..model.controller import ControlResult, _control_core
    from ..model.eta import get_eta

    for name, a in (("V", V), ("d", d), ("kt", kt)):
        if not (np.all(np.isfinite(a)) and np.all(a > 0)):
            raise ValueError(f"{name} must be finite and > 0 for every sample")
    e = tuple(get_eta(x) for x in etas)
    out = _control_core(*args, V, d, kt, *e, variant)
    return ControlResult(*(np.asarray(a, dtype=float) for a in out))
