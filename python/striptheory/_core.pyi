# Type stub of the compiled core (crates/strip-py), checked against the built module by mypy's
# stubtest (tests/test_typing.py). Arrays are numpy float64 (complex128 where stated); the
# returned dicts' keys are documented in docs/architecture.md and the Python wrappers.
from typing import Any, Sequence, final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "DEFAULT_BODY_PANELS",
    "MAX_BODY_PANELS",
    "RadiationGridSolver",
    "__version__",
    "bare_lu_seconds",
    "michell_wave_elevation",
    "section_panels",
    "simulate_time_domain",
    "solve_radiation_grids",
    "solve_sections",
]
__version__: str
DEFAULT_BODY_PANELS: int
MAX_BODY_PANELS: int

_Contours = Sequence[NDArray[np.float64]]

def solve_sections(
    sections: Sequence[_Contours | None],
    omegas: NDArray[np.float64],
    wave_k: NDArray[np.float64],
    wave_heading: NDArray[np.float64],
    rho: float,
    g: float,
    panels: int | None = None,
    remove_irregular: bool = True,
    richardson: bool = True,
    parallel: bool = True,
    max_panels: int = ...,
) -> dict[str, Any]: ...
def solve_radiation_grids(
    sections: Sequence[_Contours | None],
    omegas: Sequence[NDArray[np.float64]],
    rho: float,
    g: float,
    panels: Sequence[int | None] | None = None,
    remove_irregular: bool = True,
    richardson: bool = True,
    max_panels: int = ...,
    parallel: bool = True,
) -> list[dict[str, Any]]: ...
# kept between calls: the sections' panellings (solve_radiation_grids in steps)
@final
class RadiationGridSolver:
    def __new__(
        cls,
        sections: Sequence[_Contours | None],
        panels: Sequence[int | None] | None = None,
        remove_irregular: bool = True,
        richardson: bool = True,
        max_panels: int = ...,
        parallel: bool = True,
    ) -> RadiationGridSolver: ...
    def solve(
        self, omegas: Sequence[NDArray[np.float64]], rho: float, g: float, parallel: bool = True
    ) -> list[dict[str, Any] | None]: ...
    def __len__(self) -> int: ...

def bare_lu_seconds(
    contours: _Contours,
    omegas: NDArray[np.float64],
    n_waves: int,
    g: float,
    panels: int | None = None,
    remove_irregular: bool = True,
    richardson: bool = True,
    repeats: int = 10,
) -> float: ...
def section_panels(
    contours: _Contours, panels: int | None = None, remove_irregular: bool = True
) -> dict[str, NDArray[np.float64]]: ...
def michell_wave_elevation(
    x: NDArray[np.float64],
    xi: NDArray[np.float64],
    zeta: NDArray[np.float64],
    half_breadth: NDArray[np.float64],
    speed: float,
    g: float,
) -> NDArray[np.float64]: ...
def simulate_time_domain(
    mass: Any,
    damping: Any,
    stiffness: Any,
    radiation: Sequence[Any],
    encounter_frequency: Any,
    force_amplitude: Any,
    fins: Sequence[dict[str, Any]],
    initial_position: Any,
    initial_velocity: Any,
    duration: float,
    time_step: float,
    output_every: int = 1,
) -> dict[str, Any]: ...
