"""striptheory: strip-theory seakeeping.

Frank close-fit section hydrodynamics in a compiled Rust core; Salvesen-Tuck-Faltinsen motions,
fins, relative motion and deck-wetness / slamming statistics in Python. Conventions (frames,
signs, units) are in docs/conventions.md and travel with every result in its attrs.

Subpackages by domain, each importing only those before it (docs/architecture.md):
geometry -> hydro -> appendages -> seakeeping -> workflow -> plots, cli.

    import striptheory as st
    sec = st.Section.from_points(y, z)
    rad = st.radiation(sec, omega)                 # xarray.Dataset
    case = st.Case.read("hulls/wigley1/case.toml")
    res = st.solve(case)                           # RAOs, coefficients, exciting forces

The public names are loaded on first use (``import striptheory`` stays fast; a command that draws
no plots never imports matplotlib).
"""


from __future__ import annotations

import importlib

from striptheory._core import __version__
from striptheory.errors import GeometryError, InputError, NumericalError, StripTheoryError

# public name -> module that defines it (loaded by __getattr__ on first access)
_LAZY = {
    "Hull": "striptheory.geometry.hull",
    "UnderwaterStation": "striptheory.geometry.hull",
    "Hydrostatics": "striptheory.geometry.hydrostatics",
    "MassProperties": "striptheory.geometry.hydrostatics",
    "restoring_matrix": "striptheory.geometry.hydrostatics",
    "Section": "striptheory.geometry.section",
    "natural_periods": "striptheory.hydro.motions",
    "point_motions": "striptheory.hydro.motions",
    "solve_motions": "striptheory.hydro.motions",
    "diffraction": "striptheory.hydro.section",
    "radiation": "striptheory.hydro.section",
    "solve_sections": "striptheory.hydro.stations",
    "Case": "striptheory.workflow.case",
    "Point": "striptheory.workflow.case",
    "read_results": "striptheory.workflow.results",
    "write_results": "striptheory.workflow.results",
    "solve": "striptheory.workflow.solve",
    "solve_relative": "striptheory.workflow.solve",
    "to_capytaine": "striptheory.workflow.capytaine",
    "from_capytaine": "striptheory.workflow.capytaine",
    "case_added_resistance": "striptheory.workflow.added_resistance",
    "case_operability": "striptheory.workflow.operability",
    "Criterion": "striptheory.seakeeping.criteria",
    "ScatterDiagram": "striptheory.seakeeping.scatter",
    "iacs_north_atlantic": "striptheory.seakeeping.scatter",
    "read_scatter_csv": "striptheory.seakeeping.scatter",
    "operability": "striptheory.seakeeping.operability",
    "mean_added_resistance": "striptheory.seakeeping.resistance",
    "added_power": "striptheory.seakeeping.resistance",
}

__all__ = sorted(["__version__", "GeometryError", "InputError", "NumericalError", "StripTheoryError", *_LAZY])


def __getattr__(name: str):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'striptheory' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later lookups skip __getattr__
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
