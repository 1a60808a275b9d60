"""Equations of motion for all speeds x headings x wave frequencies at once; RAOs, natural periods.

    Z(w_e) eta = F,    Z = -w_e^2 (M + A) + i w_e B + C (+ impedance_terms),  time factor e^{+i w_e t}

M the rigid-body mass matrix about the motion-frame origin (on the calm waterplane above the
centre of gravity), A, B the STF matrices (striptheory.hydro.strip), C the restoring matrix, F the wave exciting
force per unit wave amplitude (+ excitation_terms). All combinations are solved by one batched
numpy 6 x 6 solve.

Sectional coefficients are computed at the exact encounter frequency of every combination: one
section-solver call for the unique encounter frequencies, each with the incident waves (k, mu)
that meet it. The alternative, ``omega_e_grid``, solves the sections on a w_e grid with every incident wave
(k, mu) of the case at every grid point and interpolates radiation and diffraction to the exact
w_e; the tests check the two against each other (synthetic sections and the core).

Negative encounter frequency (following seas, w_e = w - k U cos mu < 0). The core solves
w_e > 0. A real signal Re{X e^{i w_e t}} equals Re{conj(X) e^{i |w_e| t}}, so the problem at w_e < 0
is the problem at |w_e| forced by the conjugate incident wave: conj(phi_I) = -(i g/w) e^{kz}
e^{+i k (x cos mu + y sin mu)}. For a section symmetric about y = 0 its y-factor is the mirror
image of the heading-mu wave, so the sectional diffraction force for it is -S h(|w_e|, k, mu) with
S = diag(-1, +1, -1) on (sway, heave, roll), the x-phase is e^{+i k x cos mu}, the Froude-Krylov
force (frequency independent) is conjugated, and A, B are even in w_e. The motion solved at
|w_e| is conjugated back, so the reported rao obeys motion = Re{rao e^{i w_e t}} with the signed
w_e coordinate (equivalently Re{conj(rao) e^{i |w_e| t}}). tests/test_motions_synthetic.py proves
this against a direct evaluation at negative w_e for a memoryless section model.

Near w_e = 0 (following seas, waves travelling about as fast as the ship: w near g/U) STF's U/w_e
terms describe no real encounter: there the sectional problems are solved at the floor
omega_e_floor (default 0.05 sqrt(g/L) rad/s, w_e' = 0.05) instead of |w_e|. No division by zero or
NaN arises; results below the floor are those at the floor. Very long waves (w itself at or below
the floor) are not floored: the ship meets them at their own, small encounter frequency (down to a
numerical minimum of 1e-3 of the floor), where the large U terms of radiation and diffraction
cancel and the ship rides the wave (heave 1, pitch per slope 1: tests/test_motions_long_waves.py);
a floor there would break that cancellation (the diffraction of the true wave against the
radiation at the floor frequency: pitch per slope 70 at lambda/L 1e4 on the S-175 at Fn 0.3).

Units: SI; omega, omega_e rad/s; wave_direction degrees (180 head seas); speed m/s; rao per unit
wave amplitude (m/m) for translations, per wave slope (rad/rad) for rotations; rao_per_amplitude
has rotations in rad/m.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
import xarray as xr

from striptheory.geometry.section import identical_sections
from striptheory.hydro import crossflow, strip
from striptheory.progress import staged
from striptheory.errors import InputError, NumericalError

DOFS = strip.DOFS
_MIRROR = np.array([-1.0, 1.0, -1.0])  # (sway, heave, roll) under y -> -y
ROTATIONS = np.array([False, False, False, True, True, True])
#: Numerical minimum of the evaluated encounter frequency, as a fraction of the floor (module doc).
MINIMUM_FLOOR_FRACTION = 1e-3

CONVENTIONS = {
    "time_factor": "exp(+i omega_e t); complex amplitude X means Re{X exp(i omega_e t)}",
    "phase": "lead relative to the incident wave crest at the motion-frame origin",
    "reference_point": "motion-frame origin: calm waterplane above the centre of gravity; x forward, y port, z up",
    "dofs": "surge, sway, heave, roll (starboard down +), pitch (bow down +), yaw (bow to port +)",
    "wave_direction": "direction the waves travel relative to +x, degrees: 180 head, 90 from starboard, 0 following",
    "incident_wave": "zeta = zeta_a exp(i(omega_e t - k x cos mu - k y sin mu)), deep water k = omega^2/g",
    "rao_units": "translations m per m of wave amplitude; rotations rad per rad of wave slope k zeta_a",
    "rao_per_amplitude_units": "translations m/m; rotations rad/m",
    "matrix_index": "added_mass[radiating_dof, influenced_dof] = force in influenced_dof per acceleration in radiating_dof",
    "negative_omega_e": "for omega_e < 0 coefficients are those at |omega_e| (even) and rao satisfies Re{rao exp(i omega_e t)}",
}


#: The frame of ``point_position`` (the motion frame; the hull-frame x and z go in point_x_hull, point_z_hull).
POINT_FRAME = "motion frame: origin on the calm waterplane above G; x forward, y port, z up"


def encounter_frequency(omega, wave_number, speed, heading_rad):
    """omega_e = omega - k U cos(mu) (rad/s), broadcasting."""
    return np.asarray(omega) - np.asarray(wave_number) * np.asarray(speed) * np.cos(np.asarray(heading_rad))


def rigid_body_mass_matrix(mass, cog, inertia):
    """6 x 6 rigid-body mass matrix about the origin, for a body of ``mass`` (kg) with centre of
    gravity ``cog`` (m, relative to the origin) and ``inertia`` (3 x 3, kg m^2, about the cog).

    M = [[m I, -m S(r)], [m S(r), I_G + m (|r|^2 I - r r^T)]], S(r) v = r x v; rotations are the
    right-handed rotation vector (roll, pitch, yaw) of the conventions.
    """
    r = np.asarray(cog, dtype=float)
    S = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    M = np.zeros((6, 6))
    M[:3, :3] = mass * np.eye(3)
    M[:3, 3:] = -mass * S
    M[3:, :3] = mass * S
    M[3:, 3:] = np.asarray(inertia, dtype=float) + mass * (r @ r * np.eye(3) - np.outer(r, r))
    return M


def _progress_printer(progress):
    if progress is None or progress is False:
        return lambda fraction, message: None
    if progress is True:
        return staged("motions")   # tqdm on stderr, with the time left
    return progress


def _evaluate_terms(terms, args):
    total = np.zeros(())
    for term in terms or ():
        value = term(**args) if callable(term) else np.asarray(term)
        total = total + value
    return total


@dataclass(frozen=True)
class Conditions:
    """Every (speed, wave direction, wave frequency) combination of a solve.

    1-D: ``speed`` (m/s), ``direction_deg`` (deg), ``omega`` (rad/s), ``wave_number`` (rad/m, per
    omega). Grids of shape (speed, direction, omega): ``U``, ``heading`` (rad), ``k``, the signed
    encounter frequency ``omega_e``, its ``sign`` and ``omega_eval``, the frequency the sectional
    problems are solved at: |omega_e|, or the floor in the following-seas crossing (module doc).
    """

    speed: np.ndarray
    direction_deg: np.ndarray
    omega: np.ndarray
    wave_number: np.ndarray
    U: np.ndarray
    heading: np.ndarray
    k: np.ndarray
    omega_e: np.ndarray
    sign: np.ndarray
    omega_eval: np.ndarray
    floor: float

    @property
    def shape(self) -> tuple[int, int, int]:
        return self.omega_e.shape

    @property
    def negative(self) -> np.ndarray:
        """(S, D, W) True where the encounter frequency is negative (following seas)."""
        return self.sign < 0


def encounter_conditions(speeds, wave_directions_deg, omega, *, g: float, length: float,
                         omega_e_floor: float | None = None) -> Conditions:
    """The combinations of a solve, validated (wave frequencies > 0), with their encounter
    frequencies and the frequencies their sectional problems are solved at; the default floor of
    the following-seas crossing is 0.05 sqrt(g / L) rad/s (module doc)."""
    U = np.atleast_1d(np.asarray(speeds, dtype=float))
    mu_deg = np.atleast_1d(np.asarray(wave_directions_deg, dtype=float))
    w0 = np.atleast_1d(np.asarray(omega, dtype=float))
    if np.any(~(w0 > 0)):
        raise InputError(f"omega: wave frequencies must be > 0 rad/s, got {w0[~(w0 > 0)][:3]}")
    floor = 0.05 * np.sqrt(g / length) if omega_e_floor is None else float(omega_e_floor)
    Ug, MUg, Wg = np.meshgrid(U, np.radians(mu_deg), w0, indexing="ij")
    Kg = Wg**2 / g
    we = encounter_frequency(Wg, Kg, Ug, MUg)
    # the floor is for the following-seas crossing only; a long wave keeps its own small w_e
    crossing = (np.abs(we) < floor) & (Wg > floor)
    w_eval = np.where(crossing, floor, np.maximum(np.abs(we), MINIMUM_FLOOR_FRACTION * floor))
    return Conditions(speed=U, direction_deg=mu_deg, omega=w0, wave_number=w0**2 / g, U=Ug, heading=MUg, k=Kg,
                      omega_e=we, sign=np.where(we < 0.0, -1.0, 1.0), omega_eval=w_eval, floor=floor)


def sectional_hydrodynamics(section_solver: Callable, cond: Conditions, omega_e_grid=None) -> dict:
    """Sectional coefficients and forces of every combination at its |omega_e| (floored): at the
    exact frequencies, or interpolated from ``omega_e_grid`` (see solve_motions). Arrays (S, D, W,
    station, ...) in the core's representation (positive frequency, wave referred to x = 0)."""
    if hasattr(section_solver, "sectional"):       # a solver of its own frequency grids (frequency_grid)
        return section_solver.sectional(cond)
    if omega_e_grid is None:
        return _sectional_at_exact_frequencies(section_solver, cond.omega_eval, cond.k, cond.heading)
    return _sectional_interpolated(section_solver, omega_e_grid, cond.omega_eval, cond.wave_number,
                                   np.radians(cond.direction_deg))


def positive_frequency_forces(sectional: dict, cond: Conditions, diffraction: str):
    """Sectional Froude-Krylov and diffraction forces (the chosen method and the other one) in the
    representation solved at |omega_e|: where omega_e < 0 the problem is forced by the conjugate
    incident wave, the mirror image of the original (module doc)."""
    names = {"direct": "diffraction_force", "haskind": "diffraction_force_haskind"}
    other = "haskind" if diffraction == "direct" else "direct"
    if names[diffraction] not in sectional:
        raise InputError(f"diffraction = {diffraction!r}: this section solver gives only "
                         f"{sorted(k for k in sectional if k.startswith('diffraction'))}")
    neg = cond.negative

    def mapped(values, change):
        """``values`` (S, D, W, ...) with ``change`` applied where omega_e < 0 (a copy, its layout kept)."""
        out = np.copy(values)
        out[neg] = change(out[neg])
        return out

    fk = mapped(sectional["froude_krylov_force"], np.conj)
    h = sectional[names[diffraction]]
    h_other = sectional.get(names[other])   # the check by the other method, where the solver has it
    mirror = lambda v: -_MIRROR * v  # noqa: E731
    return fk, mapped(h, mirror), None if h_other is None else mapped(h_other, mirror)


def strip_integration(x, weights, sectional: dict, cond: Conditions, *, diffraction: str, contours, rho: float,
                      g: float, transom: bool) -> dict:
    """STF integration over the stations: A, B (S, D, W, 6, 6) [influenced, radiating] and the
    Froude-Krylov, diffraction and check-method diffraction forces (S, D, W, 6), all in the
    positive-frequency representation; surge and its pitch moment by Froude-Krylov from the
    sections' pressure integrals when ``contours`` are given."""
    fk_sec, h_sec, h_other = positive_frequency_forces(sectional, cond, diffraction)
    phase = strip.wave_phase_factor(x, cond.k, cond.heading, cond.sign)
    A, B = strip.radiation_coefficients(x, sectional["added_mass"], sectional["radiation_damping"], cond.omega_eval,
                                        cond.U, weights=weights, transom=transom)
    surge = pitch_x = None
    if contours is not None:
        mu = np.radians(cond.direction_deg)
        Q, Qz = _pressure_integrals(contours, cond.wave_number, mu)  # (direction, omega, station) each
        # conj(F) = s-fold: F_orig = i k cos(mu) rho g int e^{-ikx cos mu} Q; conj flips i and the phase
        surge = cond.sign * strip.surge_froude_krylov_force(x, Q[None], phase, cond.k, cond.heading, rho, g,
                                                            weights=weights)
        pitch_x = cond.sign * strip.surge_froude_krylov_force(x, Qz[None], phase, cond.k, cond.heading, rho, g,
                                                              weights=weights)
    F_fk, F_d = strip.exciting_forces(x, fk_sec, h_sec, phase, cond.omega_eval, cond.U, weights=weights,
                                      transom=transom, surge_froude_krylov=surge)
    if pitch_x is not None:
        F_fk[..., 4] += pitch_x
    F_d_other = None
    if h_other is not None:
        _, F_d_other = strip.exciting_forces(x, fk_sec, h_other, phase, cond.omega_eval, cond.U, weights=weights,
                                             transom=transom)
    return dict(added_mass=A, radiation_damping=B, froude_krylov_force=F_fk, diffraction_force=F_d,
                diffraction_force_check=F_d_other)


def extra_terms(impedance_terms, excitation_terms, cond: Conditions):
    """The callers' impedance (S, D, W, 6, 6) and excitation (S, D, W, 6) terms, given in the
    physical (signed omega_e) representation, conjugated where omega_e < 0 (module doc)."""
    args = dict(omega_e=cond.omega_e, speed=cond.U, heading_rad=cond.heading, wave_number=cond.k)
    Z_extra = np.broadcast_to(_evaluate_terms(impedance_terms, args), cond.shape + (6, 6))
    F_extra = np.broadcast_to(_evaluate_terms(excitation_terms, args), cond.shape + (6,))
    neg = cond.negative
    return (np.where(neg[..., None, None], np.conj(Z_extra), Z_extra),
            np.where(neg[..., None], np.conj(F_extra), F_extra))


def _one_blas_thread(solve):
    """``solve`` with BLAS on one thread: its products are small (a station's grid nodes by the
    case's waves, batches of 6 x 6 systems), where OpenBLAS's threads cost far more than they give
    (a 40 x 96 by 96 x 420 complex product: 0.35 ms on one thread, 16 ms on two of a busy 2-core
    machine); the parallelism is the core's (rayon) and the batch's (one process per core)."""
    @functools.wraps(solve)
    def one_thread(*args, **kwargs):
        from threadpoolctl import threadpool_limits

        with threadpool_limits(limits=1, user_api="blas"):
            return solve(*args, **kwargs)
    return one_thread


@_one_blas_thread
def solve_motions(
    x,
    section_solver: Callable,
    mass_matrix,
    restoring,
    speeds,
    wave_directions_deg,
    omega,
    *,
    rho: float,
    g: float,
    length: float,
    weights=None,
    contours: Sequence[Sequence[np.ndarray]] | None = None,
    diffraction: str = "direct",
    roll_damping: dict | None = None,
    crossflow_drag: dict | None = None,
    impedance_terms=(),
    excitation_terms=(),
    omega_e_grid=None,
    omega_e_floor: float | None = None,
    transom: bool = True,
    points: dict | None = None,
    progress=None,
) -> xr.Dataset:
    """Solve the equations of motion for every speed x wave direction x wave frequency.

    Parameters
    ----------
    x : (n_station,) station positions (m) in the motion frame, increasing (aft to forward).
    section_solver : callable(omega_e (n,) > 0, wave_number (n, m), heading_rad (n, m)) -> dict with
        "added_mass", "radiation_damping" (n, n_station, 3, 3) [influenced, radiating] over
        (sway, heave, roll), and "froude_krylov_force", "diffraction_force",
        "diffraction_force_haskind" (n, m, n_station, 3), per unit wave amplitude for the incident
        wave referred to the section's x = 0 (the core's conventions).
        ``striptheory.hydro.stations.section_solver_from_core`` builds it from the core.
    mass_matrix, restoring : (6, 6) about the motion-frame origin (kg..., N/m...).
    speeds (m/s), wave_directions_deg (deg), omega (rad/s, wave frequency): 1-D arrays.
    rho (kg/m^3), g (m/s^2), length (m, for the w_e floor and the Froude number).
    contours : per station, the list of section contours (for the surge Froude-Krylov force and
        its pitch moment); None leaves surge excitation zero.
    diffraction : "direct" (default; the core's 2-D diffraction solution at w_e with the incident k)
        or "haskind" (the same through the radiation potentials); they agree (tests) and the direct
        one needs no far-field reciprocity, so it is the default.
    roll_damping : dict(method="none"|"linear"|"quadratic"|"function", linear=B1 (N m s),
        quadratic=B2 (N m s^2), fraction_critical=zeta (adds zeta * 2 sqrt(C44 (M44 + A44))),
        wave_amplitude=zeta_a (m, default 1), function=callable(omega_e, speed, roll_amplitude) -> B44,
        iterations=40, wave_spectrum=S(omega)). Quadratic and function damping are linearised at the
        roll amplitude of regular waves of amplitude zeta_a: B44_eq = B1 + 8/(3 pi) w_e phi_a B2,
        iterated; with wave_spectrum, on the irregular-sea roll statistics (_solve_with_roll_damping).
    crossflow_drag : dict(strips=hydro.crossflow.DragStrips, cd_vertical, cd_lateral, wave_amplitude=zeta_a
        (m, default 1), iterations=60, wave_spectrum=S(omega)): viscous cross-flow drag of pods and
        struts linearised at the response to waves of amplitude zeta_a, or with wave_spectrum on the
        irregular-sea velocity statistics (hydro.crossflow), iterated with the roll damping; the
        6 x 6 result is part of viscous_damping.
    impedance_terms, excitation_terms : sequences of arrays broadcastable to (speed, direction,
        omega, 6, 6) [equation, motion] / (..., 6), or callables(omega_e=, speed=, heading_rad=,
        wave_number=) (arrays of shape (speed, direction, omega), omega_e signed) returning them;
        complex, in the physical representation at the signed w_e (what the fins' impedance and
        excitation terms are). Added to Z and F (conjugated where w_e < 0, see module doc).
    omega_e_grid : optional increasing w_e grid (rad/s): sectional radiation and diffraction are
        computed there (every incident wave at every grid point) and interpolated to each exact
        w_e (4-point Lagrange) instead of computed at every unique w_e; faster when speeds x
        directions give many distinct encounter frequencies. Must cover the floored |w_e| range; space
        it geometrically (np.geomspace): the coefficients vary fastest at low w_e (following seas).
    weights : integration weights along x (default: trapezoid over x).
    omega_e_floor : lowest |omega_e| solved (rad/s; default 0.05 sqrt(g/L)); nearer zero uses it.
    transom : the STF transom terms of a dry-stern end (default True).
    points : optional {name: (x, y, z)} in the motion frame (m) for point motions.
    progress : None, True (a tqdm bar with the time left) or callable(fraction, message).

    Steps: encounter conditions; sectional hydrodynamics; strip integration (with the conjugate
    representation of following seas); the callers' extra terms; the equations of motion with
    equivalent-linear roll damping; the dataset in the signed-omega_e representation.

    Returns
    -------
    xarray.Dataset (``motions_dataset``): rao, rao_per_amplitude and the forces over (speed,
    wave_direction, omega, dof); added_mass, radiation_damping, viscous_damping over (speed,
    wave_direction, omega, radiating_dof, influenced_dof); natural_period; conventions in attrs.
    """
    report = _progress_printer(progress)
    x = np.asarray(x, dtype=float)
    weights = strip.trapezoid_weights(x) if weights is None else np.asarray(weights, dtype=float)
    if diffraction not in ("direct", "haskind"):
        raise InputError(f"diffraction: expected 'direct' or 'haskind', got {diffraction!r}")
    M = np.asarray(mass_matrix, dtype=float)
    C = np.asarray(restoring, dtype=float)
    if M.shape != (6, 6) or C.shape != (6, 6):
        raise InputError(f"mass_matrix and restoring must be 6 x 6, got {M.shape} and {C.shape}")
    cond = encounter_conditions(speeds, wave_directions_deg, omega, g=g, length=length, omega_e_floor=omega_e_floor)

    report(0.0, "sectional hydrodynamics")
    sectional = sectional_hydrodynamics(section_solver, cond, omega_e_grid)
    report(0.8, "strip integration")
    hydro = strip_integration(x, weights, sectional, cond, diffraction=diffraction, contours=contours, rho=rho, g=g,
                              transom=transom)
    Z_extra, F_extra = extra_terms(impedance_terms, excitation_terms, cond)
    F = hydro["froude_krylov_force"] + hydro["diffraction_force"] + F_extra

    wz = cond.omega_eval[..., None, None]
    A, B = hydro["added_mass"], hydro["radiation_damping"]
    Z = -(wz**2) * (M + A) + 1j * wz * B + C + Z_extra
    B44_extra, eta = _solve_with_roll_damping(Z, F, cond.omega_eval, cond.U, M, A, C, roll_damping or {}, cond.omega)
    B_drag = np.zeros(B.shape)
    if crossflow_drag:
        drag = crossflow.check_options(crossflow_drag)
        for _ in range(drag["iterations"]):
            new = crossflow.drag_damping(eta, cond.omega_eval, drag["strips"], rho=rho, cd_vertical=drag["cd_vertical"],
                                         cd_lateral=drag["cd_lateral"], wave_amplitude=drag["wave_amplitude"],
                                         wave_spectrum=drag.get("wave_spectrum"), omega=cond.omega)
            converged = np.allclose(new, B_drag, rtol=1e-6, atol=1e-9 * max(float(np.abs(new).max()), 1.0))
            B_drag = 0.5 * (B_drag + new)   # relaxation, as for the roll damping
            B44_extra, eta = _solve_with_roll_damping(Z + 1j * wz * B_drag, F, cond.omega_eval, cond.U, M, A, C,
                                                      roll_damping or {}, cond.omega)
            if converged:
                break
        Z = Z + 1j * wz * B_drag
    if not np.all(np.isfinite(eta)):
        raise NumericalError("motions: the equations of motion gave non-finite responses (singular impedance?)")
    report(1.0, "done")

    viscous = B_drag.copy()
    viscous[..., 3, 3] += B44_extra
    Z_solved = Z.copy()
    Z_solved[..., 3, 3] += 1j * cond.omega_eval * B44_extra
    parts = dict(hydro, viscous_damping=viscous, extra_impedance=Z_extra, extra_excitation=F_extra,
                 impedance=Z_solved, excitation_force=F)
    ds = motions_dataset(cond, eta, parts, M, C, rho=rho, g=g, length=length, diffraction=diffraction,
                         transom=transom)
    if points:
        ds = ds.merge(point_motions(ds, points))
    return ds


def motions_dataset(cond: Conditions, eta, parts: dict, M, C, *, rho: float, g: float, length: float,
                    diffraction: str, transom: bool) -> xr.Dataset:
    """The results dataset: responses and forces back in the signed-omega_e representation
    (conjugated where omega_e < 0), coefficients (even in omega_e) in Capytaine's index order.

    The hull's parts (added_mass, radiation_damping: potential flow only, froude_krylov_force,
    diffraction_force, restoring, inertia_matrix), the viscous damping (roll), the callers' extra
    terms (extra_impedance, extra_excitation: e.g. fins) and the totals that were solved
    (impedance, excitation_force) are stored apart, so that
    impedance = -omega_e^2 (inertia_matrix + added_mass) + i omega_e (radiation_damping +
    viscous_damping) + restoring + extra_impedance and impedance . rao_per_amplitude =
    excitation_force (tests/test_motions_results.py)."""
    negv = cond.negative[..., None]
    signed = lambda v: np.where(negv, np.conj(v), v)  # noqa: E731
    signed66 = lambda v: np.where(negv[..., None], np.conj(v), v)  # noqa: E731
    swap = lambda m: np.swapaxes(m, -1, -2)  # noqa: E731  [influenced, radiating] -> (radiating, influenced)
    eta = signed(eta)
    other = "haskind" if diffraction == "direct" else "direct"
    rao = eta.copy()
    rao[..., ROTATIONS] = eta[..., ROTATIONS] / cond.k[..., None]
    A = parts["added_mass"]
    coords = dict(
        speed=("speed", cond.speed, {"units": "m/s"}),
        wave_direction=("wave_direction", cond.direction_deg, {"units": "deg"}),
        omega=("omega", cond.omega, {"units": "rad/s", "long_name": "wave frequency"}),
        dof=("dof", list(DOFS)),
        radiating_dof=("radiating_dof", list(DOFS)),
        influenced_dof=("influenced_dof", list(DOFS)),
        omega_e=(("speed", "wave_direction", "omega"), cond.omega_e,
                 {"units": "rad/s", "long_name": "encounter frequency"}),
        wave_number=("omega", cond.wave_number, {"units": "rad/m"}),
        wavelength=("omega", 2 * np.pi / cond.wave_number, {"units": "m"}),
        period=("omega", 2 * np.pi / np.asarray(cond.omega, dtype=float),
                {"units": "s", "long_name": "wave period 2 pi / omega"}),
        froude_number=("speed", cond.speed / np.sqrt(g * length)),
    )
    dims6 = ("speed", "wave_direction", "omega", "dof")
    dims66 = ("speed", "wave_direction", "omega", "radiating_dof", "influenced_dof")
    force_units = "N/m, N m/m per wave amplitude"
    # one constructor call: assigning variables one by one re-aligns the dataset each time
    data = {}
    data["rao"] = (dims6, rao, {"units": "m/m (translations), rad/rad of wave slope (rotations)"})
    data["rao_per_amplitude"] = (dims6, eta, {"units": "m/m (translations), rad/m (rotations)"})
    data["excitation_force"] = (dims6, signed(parts["excitation_force"]),
                              {"units": force_units, "long_name": "total exciting force solved: hull and extra terms"})
    data["froude_krylov_force"] = (dims6, signed(parts["froude_krylov_force"]), {"units": force_units, "part": "hull"})
    data["diffraction_force"] = (dims6, signed(parts["diffraction_force"]),
                               {"units": force_units, "method": diffraction, "part": "hull"})
    if parts["diffraction_force_check"] is not None:
        data["diffraction_force_check"] = (
            dims6, signed(parts["diffraction_force_check"]),
            {"units": force_units, "method": other, "long_name": "diffraction force by the other method (not used)"},
        )
    data["extra_excitation"] = (dims6, signed(parts["extra_excitation"]),
                              {"units": force_units, "long_name": "exciting force of the extra terms (fins)"})
    data["added_mass"] = (dims66, swap(A), {"units": "kg, kg m, kg m^2", "part": "hull, potential flow"})
    data["radiation_damping"] = (dims66, swap(parts["radiation_damping"]),
                               {"units": "kg/s, kg m/s, kg m^2/s", "part": "hull, potential flow (no viscous damping)"})
    data["viscous_damping"] = (dims66, swap(parts["viscous_damping"]),
                             {"units": "kg/s, kg m/s, kg m^2/s", "long_name": "equivalent linear viscous damping (roll)"})
    data["extra_impedance"] = (dims66, swap(signed66(parts["extra_impedance"])),
                             {"units": "N/m, N, N m (per unit motion)", "long_name": "impedance of the extra terms (fins)"})
    data["impedance"] = (dims66, swap(signed66(parts["impedance"])),
                       {"units": "N/m, N, N m (per unit motion)",
                        "long_name": "total impedance solved: -w_e^2 (M + A) + i w_e (B + B_viscous) + C + extra"})
    data["inertia_matrix"] = (("radiating_dof", "influenced_dof"), M.T, {"units": "kg, kg m, kg m^2"})
    data["restoring"] = (("radiating_dof", "influenced_dof"), C.T, {"units": "N/m, N, N m/rad", "part": "hull"})
    data["natural_period"] = (
        ("speed", "dof"),
        natural_periods(cond.omega_eval, A, M, C),
        {"units": "s", "long_name": "undamped natural period from C and M + A(w_n), uncoupled; NaN where C_jj <= 0"},
    )
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(CONVENTIONS)
    ds.attrs.update(rho=float(rho), g=float(g), length=float(length), diffraction=diffraction,
                    omega_e_floor=float(cond.floor), transom_terms=int(bool(transom)))
    return ds


def _pressure_integrals(contours, k, mu):
    """Q and Qz (direction, omega, station) of strip.section_pressure_integrals: they depend on the
    wave through k and |sin mu| only (the section is symmetric), so each distinct pair once."""
    K, MU = np.meshgrid(k, mu)  # (direction, omega)
    keys, inverse = np.unique(np.stack([K.ravel(), np.round(np.abs(np.sin(MU.ravel())), 12)], axis=1), axis=0,
                              return_inverse=True)
    q = np.zeros((keys.shape[0], len(contours)))
    qz = np.zeros(q.shape)
    same = identical_sections(contours)
    for s, station_contours in enumerate(contours):
        if same[s] >= 0 and same[s] != s:
            q[:, s], qz[:, s] = q[:, same[s]], qz[:, same[s]]
        elif station_contours:
            q[:, s], qz[:, s] = strip.section_pressure_integrals(station_contours, keys[:, 0], np.arcsin(keys[:, 1]))
    shape = K.shape + (len(contours),)
    return q[inverse.ravel()].reshape(shape), qz[inverse.ravel()].reshape(shape)


def unique_encounter_frequencies(w_eval, k, mu):
    """The unique frequencies of ``w_eval`` (any shape) with the incident waves (k, mu) that meet
    each, padded to a common count with its first wave: (unique_w, inverse, slot, wave_k, wave_mu),
    where combination i is wave ``slot[i]`` of frequency ``inverse[i]``."""
    flat_w = w_eval.ravel()
    unique_w, inverse = np.unique(flat_w, return_inverse=True)
    counts = np.bincount(inverse)
    order = np.argsort(inverse, kind="stable")
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    slot = np.zeros(flat_w.size, dtype=int)
    slot[order] = np.arange(flat_w.size) - np.repeat(starts, counts)
    first = order[starts]
    wave_k = np.repeat(k.ravel()[first][:, None], counts.max(), axis=1)
    wave_mu = np.repeat(mu.ravel()[first][:, None], counts.max(), axis=1)
    wave_k[inverse, slot] = k.ravel()
    wave_mu[inverse, slot] = mu.ravel()
    return unique_w, inverse, slot, wave_k, wave_mu


def _sectional_at_exact_frequencies(section_solver, w_eval, Kg, MUg):
    """One solver call at the unique encounter frequencies, each with the waves that meet it
    (padded to a common count with its first wave); results gathered per combination."""
    shape = w_eval.shape
    unique_w, inverse, slot, wave_k, wave_mu = unique_encounter_frequencies(w_eval, Kg, MUg)
    sec = section_solver(unique_w, wave_k, wave_mu)
    out = {}
    for name in ("added_mass", "radiation_damping"):
        out[name] = sec[name][inverse].reshape(shape + sec[name].shape[1:])
    for name in ("froude_krylov_force", "diffraction_force", "diffraction_force_haskind"):
        out[name] = sec[name][inverse, slot].reshape(shape + sec[name].shape[2:])
    return out


def _lagrange_weights(grid, w):
    """Indices (..., 4) and weights (..., 4) of 4-point Lagrange interpolation on ``grid`` at w."""
    i0 = np.clip(np.searchsorted(grid, w) - 2, 0, grid.size - 4)
    idx = i0[..., None] + np.arange(4)
    nodes = grid[idx]
    weights = np.ones(idx.shape)
    for m in range(4):
        for n in range(4):
            if n != m:
                weights[..., m] *= (w - nodes[..., n]) / (nodes[..., m] - nodes[..., n])
    return idx, weights


def _sectional_interpolated(section_solver, grid, w_eval, k, mu):
    """One solver call on an encounter-frequency grid with every incident wave (k, mu) of the case
    at every grid point; radiation and diffraction interpolated to each combination's w_e by
    4-point Lagrange (error O(h^4)); Froude-Krylov forces do not depend on w_e."""
    grid = np.asarray(grid, dtype=float)
    if grid.ndim != 1 or grid.size < 4 or np.any(np.diff(grid) <= 0) or grid[0] <= 0:
        raise InputError("omega_e_grid: expected an increasing 1-D array of at least 4 positive encounter frequencies (rad/s)")
    if w_eval.min() < grid[0] or w_eval.max() > grid[-1]:
        raise InputError(
            f"omega_e_grid: covers {grid[0]:.4g}..{grid[-1]:.4g} rad/s but encounter frequencies span "
            f"{w_eval.min():.4g}..{w_eval.max():.4g} rad/s"
        )
    n_dir, n_om = mu.size, k.size
    wave_k = np.tile(k, n_dir)  # wave index = direction * n_omega + omega
    wave_mu = np.repeat(mu, n_om)
    sec = section_solver(grid, np.broadcast_to(wave_k, (grid.size, wave_k.size)).copy(),
                         np.broadcast_to(wave_mu, (grid.size, wave_mu.size)).copy())
    idx, lw = _lagrange_weights(grid, w_eval)  # (S, D, W, 4)
    wave = (np.arange(n_dir)[:, None] * n_om + np.arange(n_om)[None, :])[None, :, :, None]
    wave = np.broadcast_to(wave, idx.shape)
    out = {}
    for name in ("added_mass", "radiation_damping"):
        out[name] = np.einsum("...m,...mjkl->...jkl", lw, sec[name][idx])
    for name in ("diffraction_force", "diffraction_force_haskind"):
        out[name] = np.einsum("...m,...mjk->...jk", lw, sec[name][idx, wave])
    out["froude_krylov_force"] = sec["froude_krylov_force"][0, wave[..., 0]]
    return out


def _solve_with_roll_damping(Z, F, w_e, U, M, A, C, options, omega):
    """Batched solve, with equivalent-linear roll damping iterated on the roll amplitude.

    Regular waves (default): the roll amplitude of each combination is |eta4| zeta_a.
    Irregular seas (``wave_spectrum`` S(omega) in m^2 s/rad, broadcastable to (speed, direction,
    omega) on the solve's wave frequencies): per speed and direction, sigma_phi^2 = int |eta4|^2 S
    d omega and sigma_v^2 = int w_e^2 |eta4|^2 S d omega (trapezoid over the WAVE frequency). The
    quadratic term is then linearised stochastically, B_eq = B1 + sqrt(8/pi) sigma_v B2 (Gaussian
    roll velocity); a damping function (Ikeda) is evaluated at the significant roll amplitude
    2 sigma_phi at each component's w_e.
    """
    method = options.get("method", "none")
    known = {"none", "linear", "quadratic", "function", "ikeda"}
    if method not in known:
        raise InputError(f"roll_damping.method: expected one of {sorted(known)}, got {method!r}")
    keys = {"method", "linear", "quadratic", "fraction_critical", "wave_amplitude", "function", "iterations", "wave_spectrum"}
    unknown = sorted(set(options) - keys)
    if unknown:
        raise InputError(f"roll_damping: unknown key(s) {unknown}; expected some of {sorted(keys)}")
    B1 = float(options.get("linear", 0.0))
    B2 = float(options.get("quadratic", 0.0))
    zeta = float(options.get("fraction_critical", 0.0))
    wave_amplitude = float(options.get("wave_amplitude", 1.0))
    func = options.get("function")
    if method in ("function", "ikeda") and not callable(func):
        raise InputError("roll_damping: method 'function'/'ikeda' needs a callable 'function'(omega_e, speed, roll_amplitude)")
    if B1 < 0 or B2 < 0 or zeta < 0 or wave_amplitude <= 0:
        raise InputError(f"roll_damping: linear, quadratic, fraction_critical must be >= 0 and wave_amplitude > 0, got {options}")
    base = B1 + zeta * 2.0 * np.sqrt(np.clip(C[3, 3] * (M[3, 3] + A[..., 3, 3]), 0.0, None))
    base = np.broadcast_to(base, w_e.shape).astype(float)
    nonlinear = (method == "quadratic" and B2 > 0) or method in ("function", "ikeda")

    def solve(b44):
        Zr = Z.copy()
        Zr[..., 3, 3] += 1j * w_e * b44
        return np.linalg.solve(Zr, F[..., None])[..., 0]

    spectrum = options.get("wave_spectrum")
    if spectrum is not None:
        spectrum = np.broadcast_to(np.asarray(spectrum, dtype=float), w_e.shape)
        if np.any(spectrum < 0) or not np.all(np.isfinite(spectrum)):
            raise InputError("roll_damping.wave_spectrum: expected finite spectral densities >= 0 (m^2 s/rad)")
        if omega.size < 2:
            raise InputError("roll_damping.wave_spectrum: irregular seas need at least two wave frequencies")

    def spread(values):
        return np.broadcast_to(values[..., None], w_e.shape)

    def damping_at(eta):
        """B44_eq of the response ``eta``: at the roll amplitude of regular waves of amplitude
        zeta_a, or on the irregular sea's roll statistics."""
        if spectrum is None:
            roll_amplitude = np.abs(eta[..., 3]) * wave_amplitude
            roll_velocity_term = 8.0 / (3.0 * np.pi) * w_e * roll_amplitude
        else:
            power = np.abs(eta[..., 3]) ** 2 * spectrum
            sigma_phi = np.sqrt(np.trapezoid(power, omega, axis=-1))
            sigma_v = np.sqrt(np.trapezoid(w_e**2 * power, omega, axis=-1))
            roll_amplitude = spread(2.0 * sigma_phi)
            roll_velocity_term = spread(np.sqrt(8.0 / np.pi) * sigma_v)
        if method == "quadratic":
            return base + roll_velocity_term * B2
        return base + np.asarray(func(omega_e=w_e, speed=U, roll_amplitude=roll_amplitude), dtype=float)

    b44 = base
    eta = solve(b44)
    iterations = int(options.get("iterations", 40))
    if nonlinear and spectrum is None:
        found = _bracketed_roll_damping(base, damping_at(eta), solve, damping_at, iterations)
        if found is not None:
            return found
    if nonlinear:
        for _ in range(iterations):
            new = damping_at(eta)
            converged = np.allclose(new, b44, rtol=1e-8, atol=0.0)
            b44 = 0.5 * (b44 + new)  # relaxation: the fixed point can oscillate at resonance
            eta = solve(b44)
            if converged:
                break
    return b44, eta


def _bracketed_roll_damping(base, first, solve, damping_at, iterations):
    """(b44, eta) of the equivalent-linear roll damping in regular waves, each combination's own
    root of r(b) = B_eq(|eta4(b)|) - b, or None where the root is not bracketed.

    More damping, less roll, less amplitude-dependent damping: r decreases in b, r(base) >= 0 and
    r(B_eq(base)) <= 0, so the root lies in [base, B_eq(base)] and the Illinois variant of regula
    falsi keeps it bracketed while converging superlinearly (about 6 solves where the relaxed
    fixed point needs about 27 for the same 1e-8). If a combination's damping does not fall with
    its roll (r(B_eq(base)) > 0), the caller's relaxed iteration answers instead."""
    lo, r_lo = base.copy(), first - base
    hi = first.copy()
    eta = solve(hi)
    r_hi = damping_at(eta) - hi
    if np.any(r_lo < 0.0) or np.any(r_hi > 1e-12 * np.abs(hi)):
        return None
    b, r_b = hi, r_hi
    side = np.zeros(base.shape, dtype=int)     # which end stayed last (Illinois halves its residual)
    for _ in range(iterations):
        if np.all(np.abs(r_b) <= 1e-8 * np.abs(b)):
            return b, eta
        span = r_lo - r_hi
        b = np.where(span > 0.0, hi + r_hi * (hi - lo) / np.where(span > 0.0, span, 1.0), 0.5 * (lo + hi))
        eta = solve(b)
        r_b = damping_at(eta) - b
        right = r_b < 0.0                      # the root lies left of b: b is the new hi
        r_lo = np.where(right & (side == 1), 0.5 * r_lo, r_lo)
        r_hi = np.where(~right & (side == -1), 0.5 * r_hi, r_hi)
        hi, r_hi = np.where(right, b, hi), np.where(right, r_b, r_hi)
        lo, r_lo = np.where(right, lo, b), np.where(right, r_lo, r_b)
        side = np.where(right, 1, -1)
    return (b, eta) if np.all(np.abs(r_b) <= 1e-8 * np.abs(b)) else None


def natural_periods(w_e, A, M, C, iterations=60):
    """Undamped natural periods (s) of each mode per speed: w_n^2 (M_jj + A_jj(w_n)) = C_jj.

    w_e (speed, direction, omega) rad/s, A (..., 6, 6) added mass, M and C (6, 6) mass and
    restoring matrices, ``iterations`` of the fixed-point fallback. Returns (speed, 6) periods in s.
    Per speed, f(w) = w^2 (M_jj + A_jj(w)) - C_jj is
    tabulated over the computed encounter frequencies (all directions) and its first sign change
    from below brackets the natural frequency (bisection with A_jj linear in between): the
    lowest root is the physical one, later ones can only come from coefficient spikes. If f does
    not change sign in the computed range, w = sqrt(C_jj / (M_jj + A_jj(w))) is iterated with A_jj
    held at the nearest end value - compute a frequency range that brackets the resonances.
    NaN where C_jj <= 0 (no restoring: surge, sway, yaw).
    """
    n_speed = w_e.shape[0]
    T = np.full((n_speed, 6), np.nan)
    for s in range(n_speed):
        wf, first = np.unique(w_e[s].ravel(), return_index=True)
        for j in range(6):
            if not C[j, j] > 0:
                continue
            ajj = A[s, ..., j, j].ravel()[first]
            f = wf**2 * (M[j, j] + ajj) - C[j, j]
            up = np.flatnonzero((f[:-1] < 0.0) & (f[1:] >= 0.0))
            if up.size:
                # bisection on f with A_jj linear between the bracketing frequencies
                lo, hi = wf[up[0]], wf[up[0] + 1]
                for _ in range(iterations):
                    mid = 0.5 * (lo + hi)
                    if mid**2 * (M[j, j] + np.interp(mid, wf, ajj)) - C[j, j] < 0.0:
                        lo = mid
                    else:
                        hi = mid
                wn = 0.5 * (lo + hi)
            else:
                wn = np.sqrt(C[j, j] / M[j, j])
                for _ in range(iterations):
                    wn = np.sqrt(C[j, j] / (M[j, j] + np.interp(wn, wf, ajj)))
            T[s, j] = 2 * np.pi / wn
    return T


def point_motions(ds: xr.Dataset, points: dict) -> xr.Dataset:
    """Displacement, velocity and acceleration (complex, per unit wave amplitude) of named points.

    ds: a solve_motions dataset (its rao_per_amplitude and omega_e); points: {name: (x, y, z)} in
    the motion frame (m). Returns a Dataset of point_displacement, point_velocity,
    point_acceleration (speed, wave_direction, omega, point, axis). delta = xi + theta x r:
    x: eta1 - y eta6 + z eta5; y: eta2 + x eta6 - z eta4; z: eta3 + y eta4 - x eta5.
    velocity = i w_e delta (m/s per m), acceleration = -w_e^2 delta (m/s^2 per m), with the
    signed w_e of the dataset's time factor.
    """
    names = list(points)
    r = np.array([points[n] for n in names], dtype=float)  # (point, 3)
    eta = ds["rao_per_amplitude"].values  # (speed, dir, omega, 6)
    xi, th = eta[..., :3], eta[..., 3:]
    disp = xi[..., None, :] + np.cross(th[..., None, :], r)
    we = ds["omega_e"].values[..., None, None]
    dims = ("speed", "wave_direction", "omega", "point", "axis")
    coords = dict(point=names, axis=["x", "y", "z"],
                  point_position=(("point", "axis"), r, {"units": "m", "frame": POINT_FRAME}))
    return xr.Dataset(
        {
            "point_displacement": (dims, disp, {"units": "m/m"}),
            "point_velocity": (dims, 1j * we * disp, {"units": "m/s per m"}),
            "point_acceleration": (dims, -(we**2) * disp, {"units": "m/s^2 per m"}),
        },
        coords=coords,
    )


def rao_amplitude_phase(rao):
    """Amplitude and phase lead (deg) of a complex RAO DataArray or array."""
    return np.abs(rao), np.degrees(np.angle(rao))
