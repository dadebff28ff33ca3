"""Energy stability of γ-SPH-ALE on periodic acoustic noise (docs/theory.md §5.8, (5.9)).

A periodic n × n lattice at rest gets a small random density perturbation (acoustic noise:
no initial velocity, so no vortical energy that no acoustic term could damp); the scheme runs
N steps (forward Euler at its own Δt = 0.15 h/(C c0) unless told otherwise), and the acoustic energy

    E = Σ ω [½ ρ |v|² + ½ c0² (ρ − ρ̄)² / ρ̄]

is compared between steps N/2 and N. Measuring over the second half skips the transient in
which the stabilisation damps the noise's short waves, so growth of the longest waves — where
instability starts (docs/theory.md §5.8) — is not hidden by it. A stable (γ, α) pair gives
E_N/E_{N/2} ≤ 1; an unstable one grows exponentially. The particles stay on the lattice
(Eulerian transport), as in the linear analysis.

γ is in the acoustic normalisation (docs/theory.md (5.2)) for both variants. In it the
pair-compact term (V2) is about five times stronger at long waves than in the prototype's
normalisation (docs/theory.md §5.2: γ′ ≈ γ / 0.19), so V2's stable region reaches far below
γ + α = 1 (docs/theory.md §5.8): the prototype's unstable V2 pair (0.3, 0.3) is (0.057, 0.3)
here.

``acoustic_growth`` gives one ratio; ``scripts/stability_map.py`` scans (γ, α) with it and
draws the map.
"""

from __future__ import annotations

import numpy as np

from ._sphale import Case, Simulation


def noise_box(
    gamma: float,
    alpha: float,
    variant: str = "pair",
    n: int = 20,
    amplitude: float = 1e-3,
    seed: int = 0,
    cfl: float = 0.15,
    integrator: str = "euler",
) -> Simulation:
    """The periodic unit box of n × n particles (ρ0 = c0 = 1, Tait) at rest with density noise
    of relative size ``amplitude``, ready to step with γ-SPH-ALE at Δt = ``cfl`` h/(C c) with
    ``integrator`` (``euler``, ``ssp_rk2``, ``ssp_rk3``)."""
    case = Case.from_dict(
        {
            "name": "acoustic_noise",
            "dimension": 2,
            "domain": {"min": [0.0, 0.0], "max": [1.0, 1.0], "periodic": [True, True]},
            "resolution": {"dx": 1.0 / n},
            "eos": {"type": "tait", "rho0": 1.0, "c0": 1.0},
            "scheme": {
                "flux": "gamma",
                "gamma": gamma,
                "alpha": alpha,
                "gamma_variant": variant,
                "transport": "eulerian",
            },
            "time": {"end": 1e9, "cfl": cfl, "integrator": integrator, "step_rule": "geometric"},
            "fluid": [{"min": [0.0, 0.0], "max": [1.0, 1.0]}],
        }
    )
    sim = Simulation(case, threads=1)
    rng = np.random.default_rng(seed)
    sim.density = 1.0 + rng.uniform(-amplitude, amplitude, size=len(sim))
    return sim


def acoustic_energy(sim: Simulation) -> float:
    """E = Σ ω [½ ρ |v|² + ½ c0² (ρ − ρ̄)² / ρ̄] for the unit box of ``noise_box`` (c0 = 1)."""
    omega, rho, v = sim.volume, sim.density, sim.velocity
    mean = np.sum(omega * rho) / np.sum(omega)
    return float(np.sum(omega * (0.5 * rho * np.sum(v * v, axis=1) + 0.5 * (rho - mean) ** 2 / mean)))


def acoustic_growth(
    gamma: float,
    alpha: float,
    variant: str = "pair",
    n: int = 20,
    steps: int = 4000,
    amplitude: float = 1e-3,
    seed: int = 0,
    cfl: float = 0.15,
    integrator: str = "euler",
) -> float:
    """E_N / E_{N/2} of the noise box for N = ``steps``: ≤ 1 stable, ≫ 1 unstable.

    A run that blows up (``InstabilityError``) counts as unbounded growth: ``inf``."""
    from . import InstabilityError

    sim = noise_box(gamma, alpha, variant, n, amplitude, seed, cfl, integrator)
    try:
        sim.step(steps // 2)
        half = acoustic_energy(sim)
        sim.step(steps - steps // 2)
    except InstabilityError:
        return float("inf")
    return acoustic_energy(sim) / half
