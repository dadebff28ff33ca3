"""Type stubs of the sphale extension module."""

from os import PathLike
from typing import Any, Callable, Iterable, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str
_Path = Union[str, PathLike[str]]
_Overrides = Optional[Mapping[str, Any]]

class CaseError(ValueError):
    """A case that cannot be read or is not valid; the message names file, line, key and fix."""

class InstabilityError(RuntimeError):
    """The run went unstable; the simulation was rolled back to the last good step."""

class InternalError(RuntimeError):
    """An internal error of sphale (a bug); the simulation that raised it cannot be used again."""

class Case:
    """A validated case: parameters, resolved TOML text and optional particle arrays."""

    @staticmethod
    def from_toml(path: _Path, overrides: _Overrides = None) -> "Case":
        """Reads a TOML case file; ``overrides`` maps dotted keys to values, like ``--set``."""
    @staticmethod
    def from_dict(d: Mapping[str, Any], overrides: _Overrides = None, name: Optional[str] = None) -> "Case":
        """Builds a case from a dict with the layout of a TOML case file."""
    def to_toml(self) -> str:
        """The resolved case as TOML text (what output files store)."""
    def with_particles(
        self,
        positions: npt.ArrayLike,
        velocity: Optional[npt.ArrayLike] = None,
        density: Optional[npt.ArrayLike] = None,
        pressure: Optional[npt.ArrayLike] = None,
        volume: Optional[npt.ArrayLike] = None,
    ) -> "Case":
        """A copy with particles from arrays: positions (N, d); velocity (N, d); density or
        pressure (N,); volume (N,), default dx**d."""
    @property
    def name(self) -> str: ...
    @property
    def dimension(self) -> int: ...
    @property
    def end_time(self) -> float: ...
    @property
    def output_times(self) -> list[float]: ...

class Simulation:
    """A running simulation; field arrays are float64 copies in ascending particle id."""

    def __init__(self, case: Case, threads: Optional[int] = None) -> None: ...
    @staticmethod
    def resume(path: _Path, threads: Optional[int] = None, overrides: Optional[dict[str, Any]] = None) -> "Simulation":
        """Continues the run recorded in ``path`` from its checkpoint (its last output); writing
        to ``path`` then appends to it. Bit-identical to the uninterrupted run at the same thread
        count. ``overrides`` change the recorded case like ``--set`` (a later ``time.end``)."""
    def step(self, n: int = 1) -> None:
        """Advances ``n`` CFL-limited steps; Ctrl-C raises KeyboardInterrupt between steps."""
    def run(
        self,
        until: Optional[float] = None,
        every: Optional[float] = None,
        callback: Optional[Callable[["Simulation"], Optional[bool]]] = None,
    ) -> bool:
        """Runs to ``until`` (default the case's end), calling ``callback(sim)`` every
        ``every``; a callback returning False stops. True when ``until`` was reached."""
    @property
    def time(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def last_step(self) -> dict[str, float | str] | None: ...
    @property
    def steps(self) -> int: ...
    @property
    def dimension(self) -> int: ...
    @property
    def case(self) -> Case: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def velocity(self) -> npt.NDArray[np.float64]: ...
    @velocity.setter
    def velocity(self, value: npt.ArrayLike) -> None: ...
    @property
    def density(self) -> npt.NDArray[np.float64]: ...
    @density.setter
    def density(self, value: npt.ArrayLike) -> None: ...
    @property
    def pressure(self) -> npt.NDArray[np.float64]: ...
    @property
    def mass_fraction(self) -> Optional[npt.NDArray[np.float64]]:
        """Y of the first [[material]] (two-fluid cases; None for one fluid)."""
    @property
    def volume_fraction(self) -> Optional[npt.NDArray[np.float64]]:
        """α of the first [[material]] (two-fluid cases; None for one fluid)."""
    @property
    def volume(self) -> npt.NDArray[np.float64]: ...
    @property
    def mass(self) -> npt.NDArray[np.float64]: ...
    @property
    def ids(self) -> npt.NDArray[np.uint64]: ...
    @property
    def kind(self) -> npt.NDArray[np.uint8]: ...
    def __len__(self) -> int: ...
    def diagnostics(self) -> dict[str, Any]:
        """time, step, mass, momentum (d,), kinetic_energy, energy, rho_min, rho_max,
        angular_momentum (about the centre of mass; float in 2D, (3,) in 3D), r_max, aspect_ratio."""
    def probe(self, points: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Shepard-interpolated pressure at (M, d) points; NaN away from the fluid."""
    def wall_pressure(self, points: npt.ArrayLike, radius: Optional[float] = None) -> npt.NDArray[np.float64]:
        """Pressure on wall sensors at (M, d) points on a wall surface: the normal force per unit
        area the walls took from the fluid in the last step, over a window of `radius` along the
        wall (default 2h); 0 on a dry wall."""
    @property
    def wall_bounces(self) -> int:
        """How many times a fluid particle crossed a wall and was put back (0 while the wall
        pressure alone holds the fluid)."""
    @property
    def evaluations(self) -> int:
        """Right-hand-side evaluations so far (one per stage of each step)."""
    @property
    def pair_evaluations(self) -> int:
        """Neighbour pairs visited so far, summed over the evaluations."""
    @property
    def neighbour_searches(self) -> int:
        """Cell searches for the neighbour candidates so far (fewer than the evaluations)."""
    @property
    def threads(self) -> int:
        """Worker threads (at most the machine's cores)."""
    def write(self, path: _Path, overwrite: bool = False) -> None:
        """Appends the current state to an HDF5 file in the CLI's layout as its next output. A
        file already there must hold this case (else OSError); ``overwrite=True`` replaces it on
        this simulation's first write to it. A file open in another program raises OSError and
        is not touched."""

class Results:
    """A run file read back."""

    def __len__(self) -> int: ...
    def __getitem__(self, k: int) -> dict[str, Any]:
        """Output k as a dict: time, step, x, v, rho, p, omega, m, id, kind."""
    @property
    def times(self) -> npt.NDArray[np.float64]: ...
    @property
    def steps(self) -> npt.NDArray[np.uint64]: ...
    @property
    def case(self) -> Case: ...
    @property
    def case_toml(self) -> str: ...
    def diagnostics(self) -> dict[str, npt.NDArray[np.float64]]: ...

def read(path: _Path) -> Results:
    """Opens a run file written by ``sphale run`` or ``Simulation.write``."""

def parse_overrides(items: Iterable[str]) -> dict[str, Any]:
    """``["time.end=0.1"]`` as an overrides dict, each value read as ``sphale run --set`` does."""
def exact_riemann(
    xi: npt.ArrayLike,
    rho0: float,
    c0: float,
    gamma: float,
    rho_left: float,
    rho_right: float,
    u_left: float = 0.0,
    u_right: float = 0.0,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Density and velocity of the exact Riemann problem of a Tait fluid on the rays x/t = xi
    (left state for x < 0)."""
