"""sphale: SPH-ALE for barotropic free-surface and two-phase flows, driven from Python.

The same Rust engine as the ``sphale`` command-line program::

    import sphale
    case = sphale.Case.from_toml("cases/shock_tube.toml", overrides={"resolution.dx": 0.005})
    sim = sphale.Simulation(case, threads=2)
    sim.run(every=0.01, callback=lambda s: print(s.time, s.diagnostics()["mass"]))
    rho = sim.density            # numpy copies, in ascending particle id

Errors in cases raise :class:`CaseError` (a ``ValueError``) with the CLI's message.
"""

from ._sphale import (
    Case,
    CaseError,
    InstabilityError,
    Results,
    Simulation,
    __version__,
    read,
)

__all__ = ["Case", "CaseError", "InstabilityError", "Results", "Simulation", "read", "__version__"]
