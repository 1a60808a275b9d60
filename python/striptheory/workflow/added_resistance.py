"""The case-level mean added resistance in regular waves: the hull's (Gerritsma-Beukelman or
Salvesen, with the bow-reflection term; striptheory.hydro.added_resistance) plus the fins' own
(striptheory.appendages.fins.fin_response), for all the case's speeds, wave directions and
frequencies.

The sectional heave coefficients a33(x), b33(x) and forces the methods need are those the motions
were solved with: ``solve_with_sections`` hands the solve a section solver that keeps its results,
and asks it for them again (a dictionary lookup, no second core call). For motions solved
elsewhere the sections are solved again at the same encounter frequencies.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from striptheory.appendages.fins import fin_response
from striptheory.errors import InputError
from striptheory.geometry.hydrostatics import integration_weights
from striptheory.hydro import added_resistance as hydro_resistance
from striptheory.hydro.motions import encounter_conditions, sectional_hydrodynamics
from striptheory.hydro.stations import section_solver_from_core
from striptheory.workflow.solve import fins_from_case, solve


class KeepingSectionSolver:
    """A section solver that remembers its results by their inputs, so the sectional arrays of a
    solve can be asked for again without solving the sections twice."""

    def __init__(self, solver):
        self._solver = solver
        self._results = {}

    def __call__(self, omega_e, wave_number, heading):
        key = tuple(np.ascontiguousarray(a, dtype=float).tobytes() + str(np.shape(a)).encode()
                    for a in (omega_e, wave_number, heading))
        if key not in self._results:
            self._results[key] = self._solver(omega_e, wave_number, heading)
        return self._results[key]


def _stations(case):
    stations = case.hull.underwater_sections(case.draught, case.trim)
    x = np.array([s.x for s in stations]) - case.motion_origin()[0]
    return stations, x


def case_heave_sections(case, motions: xr.Dataset, section_solver=None, *, diffraction: str = "direct"):
    """The sectional heave hydrodynamics (hydro.added_resistance.HeaveSections) of a case at the
    conditions of ``motions`` (a :func:`solve` result of the case), from ``section_solver`` (the
    one the solve used, or the core's)."""
    stations, x = _stations(case)
    solver = section_solver or section_solver_from_core(stations, rho=case.rho, g=case.g)
    cond = encounter_conditions(motions["speed"].values, motions["wave_direction"].values, motions["omega"].values,
                                g=case.g, length=case.hull.length, omega_e_floor=motions.attrs.get("omega_e_floor"))
    sectional = sectional_hydrodynamics(solver, cond)
    beam = np.array([s.beam for s in stations])
    return hydro_resistance.heave_sections(x, sectional, cond, beam, weights=integration_weights(x),
                                           diffraction=diffraction)


def solve_with_sections(case, *, diffraction: str = "direct", panels=None, progress=None, **options):
    """``solve(case)`` and the sectional heave hydrodynamics it was solved with: (motions, sections)."""
    stations, _ = _stations(case)
    keeping = KeepingSectionSolver(section_solver_from_core(stations, rho=case.rho, g=case.g, panels=panels))
    motions = solve(case, diffraction=diffraction, section_solver=keeping, progress=progress, **options)
    return motions, case_heave_sections(case, motions, keeping, diffraction=diffraction)


def waterline(case) -> np.ndarray:
    """The case's waterline polygon (motion frame, m) from its stations' outer waterline points."""
    stations, x = _stations(case)
    half = np.array([max(s.waterline_y) if s.waterline_y else 0.0 for s in stations])
    return hydro_resistance.waterline_polygon(x, half)


def fin_added_resistance(case, motions: xr.Dataset) -> np.ndarray:
    """The case's fins' mean added resistance (S, D, W) per unit wave amplitude squared (N/m^2):
    lift projection and induced drag of fin_response, without the calm-water drag D0."""
    fins = fins_from_case(case)
    shape = motions["omega_e"].shape
    if not fins:
        return np.zeros(shape)
    eta = motions["rao_per_amplitude"].transpose("speed", "wave_direction", "omega", "dof").values
    response = fin_response(fins, eta, motions["speed"].values, motions["wave_direction"].values,
                            motions["omega"].values, rho=case.rho, g=case.g, depth=case.water_depth,
                            wave_amplitude=1.0)
    # zero speed: no lift, the projection is NaN-free zero there by construction of fin_response
    return np.nan_to_num(response["added_resistance"].sum("fin").values)


def case_added_resistance(case, motions: xr.Dataset | None = None, *, method: str = "gerritsma_beukelman",
                          short_wave: str = "faltinsen_ursell", fins: bool = True, diffraction: str = "direct",
                          section_solver=None, sections=None, panels=None) -> xr.Dataset:
    """Mean added resistance in regular waves of a Case at all its conditions
    (hydro.added_resistance.added_resistance: both methods, the bow reflection, the total), the
    fins' added resistance included in the total when ``fins`` (and stored as
    ``added_resistance_extra``). ``motions``: a solve of the case (solved here, keeping the sections,
    when None); ``sections``: their HeaveSections (``solve_with_sections``; solved again at the
    motions' conditions when None); ``section_solver`` overrides the core (tests).

    ``method``: the motion-induced term, "gerritsma_beukelman" (default) or "salvesen";
    ``short_wave``: the bow reflection, "faltinsen_ursell" (default), "faltinsen" or "none"; ``diffraction`` and
    ``panels`` as in ``solve``. Returns a Dataset over (speed, wave_direction, omega) in N per m^2
    of wave amplitude squared, positive aft (docs/added-resistance.md)."""
    if motions is None:
        if section_solver is None:
            motions, sections = solve_with_sections(case, diffraction=diffraction, panels=panels)
        else:
            keeping = KeepingSectionSolver(section_solver)
            motions = solve(case, diffraction=diffraction, section_solver=keeping)
            sections = case_heave_sections(case, motions, keeping, diffraction=diffraction)
    elif sections is None:
        for name in ("rao_per_amplitude", "froude_krylov_force", "diffraction_force"):
            if name not in motions:
                raise InputError(f"added resistance: the motions dataset lacks {name!r} (a striptheory.solve result is needed)")
        sections = case_heave_sections(case, motions, section_solver, diffraction=diffraction)
    hydrostatics = case.hydrostatics()
    extra = fin_added_resistance(case, motions) if fins else None
    ds = hydro_resistance.added_resistance(
        motions, sections, method=method, short_wave=short_wave, waterline=waterline(case), draught=case.draught,
        extra=extra, beam=float(hydrostatics.beam_waterline), length=case.hull.length)
    ds.attrs.update(case=str(case.path) if case.path else "", hull=getattr(case.hull, "name", "hull"),
                    fins=len(case.fins) if fins else 0)
    return ds
