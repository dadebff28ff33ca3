"""sphale: SPH-ALE for barotropic free-surface and two-phase flows, driven from Python.

The same Rust engine as the ``sphale`` command-line program::

    import sphale
    case = sphale.Case.from_toml("cases/shock_tube.toml", overrides={"resolution.dx": 0.005})
    sim = sphale.Simulation(case, threads=2)
    sim.run(every=0.01, callback=lambda s: print(s.time, s.diagnostics()["mass"]))
    rho = sim.density            # numpy copies, in ascending particle id

Errors in cases raise :class:`CaseError` (a ``ValueError``) with the CLI's message.
"""

import tomllib
from typing import Any, Iterable

from ._sphale import (
    Case,
    CaseError,
    InstabilityError,
    InternalError,
    Results,
    Simulation,
    __version__,
    exact_riemann,
    read,
)

__all__ = [
    "Case",
    "CaseError",
    "InstabilityError",
    "InternalError",
    "exact_riemann",
    "Results",
    "Simulation",
    "parse_overrides",
    "read",
    "__version__",
]


def parse_overrides(items: Iterable[str]) -> dict[str, Any]:
    """``["time.end=0.1", "scheme.flux=hllc"]`` as an overrides dict, read as ``sphale run --set``
    reads them: each value as TOML (numbers, booleans, lists), else as a plain string."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or not key.strip():
            raise CaseError(f"override `{item}` is not of the form key=value")
        try:
            value = tomllib.loads(f"v = {raw.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            value = raw.strip()
        out[key.strip()] = value
    return out
