"""The case-level solves: a Case's hull, mass, conditions, fins and roll damping composed into the
equations of motion (``solve``) and the relative motion at its points (``solve_relative``).

This is where the subpackages meet: the hull is cut (geometry), its stations solved through the
core and integrated by strip theory (hydro), the fins' impedance and excitation (appendages) and
the roll-damping model handed to the equations of motion as terms, and the motions passed on to
the relative motion at the case's points (seakeeping).
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from striptheory.errors import InputError, StripTheoryError
from striptheory.geometry.hydrostatics import integration_weights
from striptheory.geometry.limits import check_panels
from striptheory.hydro.crossflow import drag_strips
from striptheory.hydro.frequency_grid import DEFAULT_TOLERANCE, FrequencyGrids
from striptheory.hydro.motions import encounter_conditions, solve_motions
from striptheory.hydro.roll_damping import ikeda_damping_function
from striptheory.hydro.stations import limiting_added_mass, section_of, section_solver_from_core

# the fins and the relative motion are imported where a case has them (a case without is the
# common `run`, which then loads neither)
if TYPE_CHECKING:
    from striptheory.appendages.fins import Fin


def _roll_damping_options(case, stations, hydrostatics):
    """The case's [roll_damping] table as solve_motions options (see solve_motions), and a line
    naming the model for the results and the summary.

    Without a table the case gets Ikeda's viscous roll damping (friction, eddy, lift; no bilge
    keels), as the commercial strip-theory codes do; ``method = "none"`` turns it off. If Ikeda's
    method cannot be applied to the hull (e.g. sections it cannot map), the default falls back to
    no viscous damping with a warning; an explicit ``method = "ikeda"`` is an error then.
    """
    table = dict(case.roll_damping or {})
    explicit = bool(table)
    method = table.pop("method", "linear" if table else "ikeda")
    if method in ("linear", "none"):
        if "quadratic" in table and float(table["quadratic"]) > 0:
            method = "quadratic"
        return dict(method=method, **table), method
    if method == "ikeda":
        wave_amplitude = float(table.pop("wave_amplitude", 1.0))
        allowed = {"bilge_keels", "kinematic_viscosity", "friction_regime", "iterations"}
        if set(table) - allowed:
            raise InputError(f"{case.path}: [roll_damping] (ikeda) unknown key(s) {sorted(set(table) - allowed)}; "
                             f"expected some of {sorted(allowed | {'method', 'wave_amplitude'})}")
        wet = [s for s in stations if s.contours]
        kwargs = {key: table[key] for key in ("bilge_keels", "kinematic_viscosity", "friction_regime") if key in table}
        try:
            b44 = ikeda_damping_function(
                wet, length=case.hull.length, beam=hydrostatics.beam_waterline, draught=case.draught,
                block_coefficient=hydrostatics.cb, kg=float(case.mass.cog[2]), rho=case.rho, **kwargs,
            )
        except StripTheoryError as exc:
            if explicit:
                raise
            warnings.warn(f"{case.path or 'case'}: Ikeda roll damping does not apply to this hull ({exc}); "
                          "roll has no viscous damping", stacklevel=3)
            return dict(method="none"), "none (Ikeda not applicable)"

        def viscous(omega_e, speed, roll_amplitude):
            # Ikeda's components about G; taken as the roll damping about the waterline origin
            return b44(omega_e, speed, np.maximum(roll_amplitude, 1e-4))

        label = "ikeda" + ("" if explicit else " (default)") + (", bilge keels" if "bilge_keels" in kwargs else "")
        return dict(method="ikeda", function=viscous, wave_amplitude=wave_amplitude,
                    iterations=int(table.get("iterations", 40))), label
    raise InputError(f"{case.path}: [roll_damping] method = {method!r}: expected 'linear', 'ikeda' or 'none'")


def _warn_if_roll_undamped(case, options: dict) -> None:
    """Potential-flow roll damping alone lets roll resonate without bound: say so, unless no wave
    direction of the case can excite roll (head and following seas only)."""
    method = options.get("method", "none")
    damped = method in ("ikeda", "function", "quadratic") or float(options.get("linear", 0.0)) > 0 or \
        float(options.get("fraction_critical", 0.0)) > 0
    oblique = np.any(np.abs(np.sin(np.radians(np.asarray(case.wave_directions, dtype=float)))) > 1e-9)
    if not damped and oblique:
        warnings.warn(f"{case.path or 'case'}: roll has no viscous damping (roll damping method {method!r}); "
                      "roll at resonance is unbounded by anything but wave radiation - give a [roll_damping] table",
                      stacklevel=3)


METHODS = ("auto", "grid", "exact")


#: Refined grid nodes per unit of ln(omega_e^2), measured on the standard cases (station means:
#: Wigley I 3.5, S-175 3.2): choose_method's estimate of a grid's cost in solves.
GRID_NODES_PER_UNIT_X = 3.5


def choose_method(case) -> str:
    """"grid" when the case's distinct evaluated encounter frequencies outnumber the nodes a
    station's grid would need (about GRID_NODES_PER_UNIT_X per unit of ln(omega_e^2) over the
    case's range, at least 16), else "exact": a few speeds and headings cost less solved exactly."""
    cond = encounter_conditions(case.speeds, case.wave_directions, case.omega, g=case.g, length=case.hull.length)
    w = np.unique(cond.omega_eval)
    nodes = max(16.0, GRID_NODES_PER_UNIT_X * np.log((w[-1] / w[0]) ** 2))
    return "grid" if w.size > nodes else "exact"


def station_solver(stations, *, method: str, rho: float, g: float, panels=None, progress=None,
                   tolerance: float = DEFAULT_TOLERANCE):
    """The stations' section solver for the equations of motion: per-station frequency grids with
    Haskind exciting forces (``method="grid"``, striptheory.hydro.frequency_grid) or every exact
    encounter frequency with the direct diffraction solution as well (``"exact"``, the reference)."""
    if method == "exact":
        return section_solver_from_core(stations, rho=rho, g=g, panels=panels, progress=progress)
    if method != "grid":
        raise InputError(f"method = {method!r}: expected 'grid' or 'exact'")
    if not any(s.contours for s in stations):
        raise InputError("hull: no station is immersed at this draught and trim")
    sections = [section_of(s) for s in stations]
    return FrequencyGrids(sections, rho=rho, g=g, tolerance=tolerance, panels=panels)


def solve(case, *, method: str = "auto", diffraction: str | None = None, panels=None, progress=None,
          section_solver=None, omega_e_grid=None, impedance_terms=(), excitation_terms=(),
          grid_tolerance: float = DEFAULT_TOLERANCE) -> xr.Dataset:
    """Motions of a Case (striptheory.workflow.case.Case) at all its speeds, wave directions and
    frequencies.

    method: "auto" (default) takes "grid" for cases with many distinct encounter frequencies and
    "exact" for small ones (``choose_method``); "grid" solves each station on a frequency grid of
    its own and interpolates,
    with the exciting forces by the Haskind relation (striptheory.hydro.frequency_grid;
    ``grid_tolerance`` the interpolation error, a fraction of each coefficient's peak); "exact"
    solves every exact encounter frequency, with diffraction "direct" (default there: the core's
    2-D diffraction solution) or "haskind". ``section_solver`` overrides the core (tests);
    ``panels`` fixes the body panels per section (default: chosen per frequency); ``progress``
    None, True (a progress bar with the time left) or callable(fraction, message);
    ``omega_e_grid`` the exact path's interpolation grid; ``impedance_terms`` and
    ``excitation_terms`` extra terms added to the equations (see solve_motions).

    Returns the striptheory.hydro.motions.solve_motions dataset (see there), with point motions for
    the case's points (hull frame converted to the motion frame) and the case's fins added as
    impedance and excitation terms when the case has any.
    """
    check_panels(panels)
    if method not in METHODS:
        raise InputError(f"method = {method!r}: expected one of {METHODS}")
    if method == "auto":
        method = choose_method(case)
    # a given section solver answers per frequency (the exact path) unless it is a grid solver
    grid = isinstance(section_solver, FrequencyGrids) or (section_solver is None and method == "grid")
    if diffraction is None:
        diffraction = "haskind" if grid else "direct"
    if grid and omega_e_grid is not None:
        raise InputError("omega_e_grid is the exact path's interpolation mode: give method='exact' with it "
                         "(the grid path chooses its own grids)")
    if grid and diffraction != "haskind":
        raise InputError(f"diffraction = {diffraction!r} needs method='exact'; the frequency grids give the "
                         "exciting forces by the Haskind relation")
    if not np.isinf(getattr(case, "water_depth", np.inf)):
        raise InputError(f"{case.path}: [environment] depth: finite water depth is not supported yet by motions")
    stations = case.hull.underwater_sections(case.draught, case.trim)
    hydro = case.hydrostatics()
    origin = case.motion_origin()
    x = np.array([s.x for s in stations]) - origin[0]
    solver = section_solver or station_solver(stations, method=method, rho=case.rho, g=case.g, panels=panels,
                                              tolerance=grid_tolerance)
    impedance_terms, excitation_terms = list(impedance_terms), list(excitation_terms)
    if case.fins:
        fin_impedance, fin_excitation = case_fin_terms(case)
        impedance_terms.append(fin_impedance)
        excitation_terms.append(fin_excitation)
    points = {p.name: (p.x - origin[0], p.y - origin[1], p.z - origin[2]) for p in case.points}
    roll_options, roll_model = _roll_damping_options(case, stations, hydro)
    _warn_if_roll_undamped(case, roll_options)
    ds = solve_motions(
        x, solver, case.mass_matrix(), case.restoring_matrix(), case.speeds, case.wave_directions, case.omega,
        rho=case.rho, g=case.g, length=case.hull.length,
        # the hydrostatics' own rule along x: restoring and Froude-Krylov forces then agree in long waves
        weights=integration_weights(x),
        contours=[s.contours for s in stations], diffraction=diffraction,
        roll_damping=roll_options,
        crossflow_drag=_crossflow_options(case, stations, x) if case.crossflow_drag else None,
        impedance_terms=impedance_terms, excitation_terms=excitation_terms,
        omega_e_grid=omega_e_grid, points=points or None, progress=progress,
    )
    ds.attrs.update(
        case=str(case.path) if case.path else "",
        hull=getattr(case.hull, "name", "hull"),
        draught=float(case.draught), trim=float(case.trim),
        # the loading the summary prints: the ship's mass (kg) and the metacentric heights (m)
        displacement=float(case.mass.mass), gm_t=float(hydro.gm_t), gm_l=float(hydro.gm_l),
        reference_point_hull_frame=np.asarray(origin, dtype=float),
        roll_damping=roll_model,
        fins=len(case.fins),
        method=("grid" if grid else "exact") if section_solver is None else "given section solver",
    )
    _add_limiting_added_mass(ds, stations, x, case, panels, solver)
    _add_unresolved(ds, solver)
    if isinstance(solver, FrequencyGrids):
        grid = solver.summary()
        ds.attrs.update(grid_tolerance=float(grid_tolerance),
                        **{f"grid_{name}": np.asarray(value) for name, value in grid.items()})
    return ds


def _add_unresolved(ds, solver) -> None:
    """The section frequencies the core flagged unresolved (a twin hull's gap resonance, warned
    as ResolutionWarning): their count, and when there are any their stations and encounter
    frequencies (the grid path: grid nodes; the exact path: evaluated frequencies)."""
    flagged = list(getattr(solver, "unresolved", None) or [])
    ds.attrs["unresolved_sections"] = len(flagged)
    if flagged:
        ds.attrs["unresolved_station"] = np.array([s for s, _ in flagged], dtype=int)
        ds.attrs["unresolved_omega_e"] = np.array([w for _, w in flagged], dtype=float)


def _crossflow_options(case, stations, x) -> dict:
    """solve_motions' crossflow_drag options from the case's [crossflow_drag] table: its sea
    (hs, tp, gamma) becomes the JONSWAP spectrum at the case's wave frequencies."""
    from striptheory.seakeeping.spectra import Jonswap

    options = dict(case.crossflow_drag)
    sea = options.pop("sea", None)
    if sea is not None:
        options["wave_spectrum"] = Jonswap(sea["hs"], sea["tp"], gamma=sea["gamma"])(np.asarray(case.omega, float))
    return dict(strips=drag_strips(stations, x, integration_weights(x)), **options)


def case_points_motion_frame(case, points=None) -> dict:
    """{name: (x, y, z)} in the motion frame from hull-frame points (the case's, or ``points`` as
    {name: (x, y, z)} / a list of case.Point), m."""
    from striptheory.seakeeping.relative_motion import points_array

    origin = case.motion_origin()
    if points is None:
        points = case.points
    names, xyz = points_array(points)
    return {n: tuple(p - origin) for n, p in zip(names, xyz)}


def _add_limiting_added_mass(ds, stations, x, case, panels, solver=None) -> None:
    """Zero-speed added mass at infinite frequency and in the low-frequency limit (for exports
    such as WAMIT's PER = 0 and -1 rows, and the time domain's A_inf), dataset index order; on a
    grid solver's kept panellings when it has them."""
    low = 1e-3 * float(ds.attrs["omega_e_floor"])
    limits = getattr(solver, "sectional_limits", None)
    A_inf, A_low = limiting_added_mass(stations, x, integration_weights(x), rho=case.rho, g=case.g, omega_low=low,
                                       panels=panels, sectional=limits(low) if limits is not None else None)
    dims = ("radiating_dof", "influenced_dof")
    ds.update({      # in one update: each assignment would merge and align the dataset again
        "added_mass_infinite_frequency": (dims, A_inf.T, {
            "units": "kg, kg m, kg m^2",
            "long_name": "zero-speed added mass at infinite frequency (phi = 0 on the free surface)"}),
        "added_mass_zero_frequency": (dims, A_low.T, {
            "units": "kg, kg m, kg m^2", "omega": low,
            "long_name": "zero-speed added mass in the low-frequency limit; NaN where strip theory's 2-D heave "
                         "added mass diverges (surge, heave, pitch couplings)"}),
    })


def solve_relative(case, motions: xr.Dataset | None = None, points=None, *, waterline_solver=None, panels=None,
                   **options) -> xr.Dataset:
    """Relative motion at the case's points (or ``points``, hull frame) for all its conditions.

    motions: a :func:`solve` result (solved here when None). waterline_solver overrides
    the core (tests); ``panels`` as in solve. options go to `relative_motion` (diffraction,
    radiation, u_dphi_dx). Returns a Dataset over (speed, wave_direction, omega, point) of the
    relative motion per unit wave amplitude (docs/relative-motion.md).
    """
    from striptheory.seakeeping.relative_motion import (
        relative_motion,
        sectional_elevations,
        stations_needed,
        waterline_solver_from_core,
    )

    check_panels(panels)
    if motions is None:
        motions = solve(case, panels=panels)
    stations = case.hull.underwater_sections(case.draught, case.trim)
    origin = case.motion_origin()
    x = np.array([s.x for s in stations]) - origin[0]
    pts = case_points_motion_frame(case, points)
    if not pts:
        raise InputError(f"{case.path or 'case'}: no points given for the relative motion")
    # the direct diffraction solution only where the points' interpolation along the hull needs it
    needed = stations_needed(x, pts, case.hull.length, options.get("u_dphi_dx", False))
    solver = waterline_solver or waterline_solver_from_core(stations, rho=case.rho, g=case.g, panels=panels,
                                                            needed=needed)
    elevations = sectional_elevations(x, solver, case.speeds, case.wave_directions, case.omega, g=case.g,
                                      length=case.hull.length,
                                      omega_e_floor=motions.attrs.get("omega_e_floor"))
    ds = relative_motion(motions, elevations, pts, **options)
    ds = ds.assign_coords(point_x_hull=("point", [p[0] + origin[0] for p in pts.values()]),
                          point_z_hull=("point", [p[2] + origin[2] for p in pts.values()]))
    return ds


def fins_from_case(case) -> list[Fin]:
    """The case's ``[[fins]]`` tables as :class:`Fin` objects (hull-frame ``x`` converted with the
    centre of gravity's x, ``case.rho`` for the added mass); error messages name the case file."""
    from striptheory.appendages.fin_tables import fins_from_tables

    source = str(case.path) if getattr(case, "path", None) else "case"
    return fins_from_tables(case.fins, origin_x=float(case.mass.cog[0]), rho=case.rho, source=source)


def case_fin_terms(case):
    """``(impedance, excitation)`` of the case's fins over (speeds, wave_directions, omega): the
    arrays ``solve_motions(impedance_terms=[...], excitation_terms=[...])`` adds to Z and F
    (equation layout, signed omega_e, per unit wave amplitude). Empty fins give zeros."""
    from striptheory.appendages.fins import fin_terms

    fins = fins_from_case(case)
    terms = fin_terms(
        fins, case.speeds, case.wave_directions, case.omega,
        rho=case.rho, g=case.g, depth=getattr(case, "water_depth", np.inf),
    )
    return terms["impedance"], terms["excitation"]
