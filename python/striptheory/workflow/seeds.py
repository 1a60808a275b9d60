"""The seed papers' analyses on a solved case (docs/seeds/000.md, 001.md, 003.md).

These put the engine's own results in the form the seed papers print them:

- :func:`vugts_coefficients`: the heave and pitch coefficients a..g, A..G of seed 000's eq. 1
  (z up, pitch bow down, cross couplings with + signs), from a motions dataset or fin terms;
- :func:`resolve_with_terms`: a solved case solved again with other fin terms, from the stored
  hull impedance and exciting force (no new section solves: what makes the controlled-fin fixed
  points and the optimal-control sweeps cheap);
- :func:`vugts_controlled_motions`: seed 000's controlled fins (Vugts' law by equivalent
  linearisation, amplitude-dependent, iterated to its fixed point in regular waves);
- :func:`optimal_control_sweep`: seed 001's optimal fin angle per frequency (eqs. 31-38) for the
  least heave, pitch or vertical motion at a point, with the control vector K;
- :func:`froude_scaled_significant`: significant amplitudes of a model's responses in a full-scale
  sea (Froude scaling of frequencies and rotations).

All complex amplitudes per unit wave amplitude, physical representation at the signed omega_e
(docs/conventions.md); SI units unless a name says kgf.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from striptheory.appendages.control import (
    control_force,
    gains_from_transfer,
    optimal_control,
    solve_with_vugts_fins,
    vugts_controlled_fins,
)
from striptheory.appendages.fins import fin_terms
from striptheory.errors import InputError
from striptheory.seakeeping.statistics import response_moments

KGF = 9.80665  # N per kgf (the seed 000 tables' unit of force)
HEAVE, PITCH = 2, 4

#: Vugts' eq. 1 coefficient -> (equation dof, motion dof, kind): heave row a..g, pitch row A..G
VUGTS_COEFFICIENTS = {
    "a": (HEAVE, HEAVE, "inertia"), "b": (HEAVE, HEAVE, "damping"), "c": (HEAVE, HEAVE, "restoring"),
    "d": (HEAVE, PITCH, "inertia"), "e": (HEAVE, PITCH, "damping"), "g": (HEAVE, PITCH, "restoring"),
    "A": (PITCH, PITCH, "inertia"), "B": (PITCH, PITCH, "damping"), "C": (PITCH, PITCH, "restoring"),
    "D": (PITCH, HEAVE, "inertia"), "E": (PITCH, HEAVE, "damping"), "G": (PITCH, HEAVE, "restoring"),
}
#: units of each coefficient in kgf (seed 000's tables and figures)
VUGTS_UNITS = {"a": "kgf s2/m", "b": "kgf s/m", "c": "kgf/m", "d": "kgf s2", "e": "kgf s", "g": "kgf",
               "A": "kgf m s2", "B": "kgf m s", "C": "kgf m", "D": "kgf s2", "E": "kgf s", "G": "kgf"}


def _equation_layout(da: xr.DataArray) -> np.ndarray:
    """(speed, wave_direction, omega, equation, motion) from a (radiating_dof, influenced_dof) variable."""
    return np.swapaxes(da.transpose("speed", "wave_direction", "omega", "radiating_dof", "influenced_dof").values,
                       -1, -2)


def vugts_coefficients(motions: xr.Dataset, *, in_kgf: bool = True) -> dict:
    """Seed 000 eq. 1 coefficients of a solve() dataset: {name: (speed, wave_direction, omega) array}.

    a = M33 + A33, b = B33 (+ viscous), c = C33, d = M35 + A35, ... in the motion frame (origin on the
    waterplane above G: the paper's G), head seas or any; divided by KGF when ``in_kgf``."""
    inertia = _equation_layout(motions["added_mass"]) + motions["inertia_matrix"].values.T
    damping = _equation_layout(motions["radiation_damping"]) + _equation_layout(motions["viscous_damping"])
    restoring = np.broadcast_to(motions["restoring"].values.T, inertia.shape)
    parts = {"inertia": inertia, "damping": damping, "restoring": restoring}
    scale = 1.0 / KGF if in_kgf else 1.0
    return {name: parts[kind][..., i, j] * scale for name, (i, j, kind) in VUGTS_COEFFICIENTS.items()}


def vugts_fin_increments(terms: dict, *, in_kgf: bool = True) -> dict:
    """The fins' Delta a .. Delta G (seed 000 eq. 2) from ``fins.fin_terms`` output."""
    parts = {"inertia": terms["added_mass"], "damping": terms["damping"], "restoring": terms["restoring"]}
    scale = 1.0 / KGF if in_kgf else 1.0
    return {name: parts[kind][..., i, j] * scale for name, (i, j, kind) in VUGTS_COEFFICIENTS.items()}


def hull_system(motions: xr.Dataset):
    """(Z, F) of a solved case in equation layout (S, D, W, 6, 6) and (S, D, W, 6), physical
    representation at the signed omega_e, without its extra (fin) terms."""
    z_total = _equation_layout(motions["impedance"])
    z_extra = _equation_layout(motions["extra_impedance"])
    dims = ("speed", "wave_direction", "omega", "dof")
    f_total = motions["excitation_force"].transpose(*dims).values
    f_extra = motions["extra_excitation"].transpose(*dims).values
    return z_total - z_extra, f_total - f_extra


def resolve_with_terms(motions: xr.Dataset, impedance=0.0, excitation=0.0) -> xr.Dataset:
    """``motions`` solved again with the extra terms ``impedance`` (S, D, W, 6, 6 equation layout)
    and ``excitation`` (S, D, W, 6) in place of its own (e.g. other fins), from the stored hull
    impedance and exciting force. The roll damping stays the equivalent value of the original
    solve (head seas: roll is not excited). Returns a copy with rao, rao_per_amplitude,
    extra_impedance, extra_excitation, impedance and excitation_force replaced."""
    z_hull, f_hull = hull_system(motions)
    z = z_hull + np.asarray(impedance)
    f = f_hull + np.asarray(excitation)
    eta = np.linalg.solve(z, f[..., None])[..., 0]
    k = motions["wave_number"].values[None, None, :, None]
    rao = eta.copy()
    rao[..., 3:] = eta[..., 3:] / k
    dims = ("speed", "wave_direction", "omega", "dof")
    dims66 = ("speed", "wave_direction", "omega", "radiating_dof", "influenced_dof")
    out = motions.copy()
    out["rao"] = (dims, rao, motions["rao"].attrs)
    out["rao_per_amplitude"] = (dims, eta, motions["rao_per_amplitude"].attrs)
    out["extra_impedance"] = (dims66, np.swapaxes(np.broadcast_to(impedance, z.shape), -1, -2),
                              motions["extra_impedance"].attrs)
    out["extra_excitation"] = (dims, np.broadcast_to(excitation, f.shape), motions["extra_excitation"].attrs)
    out["impedance"] = (dims66, np.swapaxes(z, -1, -2), motions["impedance"].attrs)
    out["excitation_force"] = (dims, f, motions["excitation_force"].attrs)
    for name in [v for v in out.data_vars if v.startswith("point_")]:
        out = out.drop_vars(name)
    return out


def _fin_terms_for(motions, fins):
    return fin_terms(fins, motions["speed"].values, motions["wave_direction"].values, motions["omega"].values,
                     rho=float(motions.attrs["rho"]), g=float(motions.attrs["g"]))


def with_fins(motions: xr.Dataset, fins) -> xr.Dataset:
    """The solved case (without fins) solved again with ``fins`` (list of Fin)."""
    terms = _fin_terms_for(motions, fins)
    return resolve_with_terms(motions, terms["impedance"], terms["excitation"])


def vugts_controlled_motions(motions: xr.Dataset, fins, alpha_max: float, *, pitch_amplitude=None,
                             wave_amplitude=None):
    """Seed 000's controlled fins: the movable parts of ``fins`` follow Vugts' pitch-velocity law
    with the largest angle of attack ``alpha_max`` (rad), equivalently linearised at a pitch
    amplitude (appendages.control). ``motions``: a solve() of the hull without fins.

    ``pitch_amplitude`` (rad): the law linearised at this amplitude at every frequency, as the
    paper's coefficients were measured in forced pitching at fixed oscillator amplitudes (its
    motion calculations used those coefficients); or ``wave_amplitude`` (m): at the pitch amplitude
    the motions then have in regular waves of that amplitude, iterated to the fixed point
    (appendages.control.solve_with_vugts_fins; it has none where the pitch is so small that the
    law's gain, proportional to 1 / pitch amplitude, lets the fin drive the ship). Give one.
    Returns (motions dataset, controlled fins, iterations: 0 for a given pitch amplitude)."""
    if (pitch_amplitude is None) == (wave_amplitude is None):
        raise InputError("vugts_controlled_motions: give exactly one of pitch_amplitude (rad) or wave_amplitude (m)")
    if np.any(motions["omega_e"].values <= 0):
        raise InputError("vugts_controlled_motions: expected omega_e > 0 (head or bow seas)")
    speed = motions["speed"].values[:, None, None]
    omega_e = motions["omega_e"].values
    if pitch_amplitude is not None:
        controlled = vugts_controlled_fins(fins, alpha_max, pitch_amplitude, omega_e, speed)
        return with_fins(motions, controlled), controlled, 0

    def solve(fin_list):
        terms = _fin_terms_for(motions, fin_list)
        z_hull, f_hull = hull_system(motions)
        return np.linalg.solve(z_hull + terms["impedance"], (f_hull + terms["excitation"])[..., None])[..., 0]

    _, controlled, iterations = solve_with_vugts_fins(
        solve, fins, alpha_max, wave_amplitude=wave_amplitude, speed=speed, omega_e=omega_e)
    return with_fins(motions, controlled), controlled, iterations


def optimal_control_sweep(motions: xr.Dataset, fins, angle_per_wave: float, targets: dict) -> dict:
    """Seed 001's optimal control per frequency for each target response.

    ``fins`` fixed (their movable area turned by the control: a fin without ``movable_area`` is
    taken as all-movable here, as seed 001's fins are), ``angle_per_wave`` r0 = delta0 / h0 (rad per m
    of wave amplitude), ``targets`` {name: 6-vector of response weights} (heave e3, pitch e5, a point
    xi forward of G: e3 - xi e5). The feedback is pitch, the lags zero, K3 = 0 (seed 001's model).
    Returns {name: dict(fixed, controlled, reduction, cancellable, transfer, K1, K2)} over
    (speed, wave_direction, omega), plus "omega_e"."""
    from dataclasses import replace

    turning = [fin if fin.movable_area > 0 else replace(fin, movable_area=fin.area) for fin in fins]
    terms = _fin_terms_for(motions, turning)
    z_hull, f_hull = hull_system(motions)
    z = z_hull + terms["impedance"]
    f = f_hull + terms["excitation"]
    q = control_force(turning, motions["speed"].values, motions["wave_direction"].values, motions["omega"].values,
                      rho=float(motions.attrs["rho"]), g=float(motions.attrs["g"]))
    feedback = np.eye(6)[PITCH]
    we = motions["omega_e"].values
    out = {"omega_e": we}
    for name, weights in targets.items():
        best = optimal_control(z, f, q, np.asarray(weights, float), feedback, angle_per_wave)
        k1, k2, _ = gains_from_transfer(best["transfer"], we)
        out[name] = dict(fixed=best["fixed_response"], controlled=best["response"], reduction=best["reduction"],
                         cancellable=best["cancellable"], transfer=best["transfer"], K1=k1, K2=k2,
                         angle=best["angle"])
    return out


def froude_scaled_significant(response: xr.DataArray, spectrum, scale: float, *, rotation: bool = False):
    """Significant amplitude 2 sqrt(m0) in the full-scale sea ``spectrum`` of a model response
    (per unit wave amplitude, dim omega with an omega_e coordinate) for a ship ``scale`` times the
    model: frequencies / sqrt(scale); a rotation per m of wave amplitude / scale (radians: pass
    rotation=True), translations and relative motions unchanged (m per m)."""
    if not scale > 0:
        raise InputError(f"froude_scaled_significant: scale = {scale!r}; expected > 0")
    factor = 1.0 / np.sqrt(scale)
    full = response / scale if rotation else response
    full = full.assign_coords(omega=full["omega"] * factor)
    if "omega_e" in full.coords:
        full = full.assign_coords(omega_e=full["omega_e"] * factor)
    return 2.0 * np.sqrt(response_moments(full, spectrum).m0)
