"""Hydrodynamics of one two-dimensional section (Frank close-fit, computed in the Rust core).

By default the core solves with N = 32 and N/2 body panels on the port side and extrapolates
(Richardson, removing the O(1/N) error of constant-strength panels); irregular frequencies are
removed by a lid of sources on the interior waterline. Results follow docs/conventions.md: time
factor e^{+i omega t}, per unit length, per unit motion (radiation) or wave amplitude
(diffraction), dofs ("sway", "heave", "roll"), roll about the section's centreline waterline
point (0, 0), positive starboard down.

Resolution: the default panelling is validated (tests) for omega^2 B / (2 g) up to 6, i.e. about
six panels per radiated wavelength 2 pi g / omega^2 over the half contour; far beyond that the
panels no longer resolve the waves (a box of B = 10 m at 10 rad/s gives a negative sway
damping): raise ``panels`` so that the panel length stays below about a sixth of that wavelength.
"""

from __future__ import annotations

import warnings

import numpy as np
import xarray as xr

from striptheory import _core
from striptheory.errors import InputError, ResolutionWarning, check_positive
from striptheory.geometry.section import Section

__all__ = ["DOFS", "DEFAULT_BODY_PANELS", "radiation", "diffraction", "warn_unresolved"]

DOFS = ("sway", "heave", "roll")
DEFAULT_BODY_PANELS = int(_core.DEFAULT_BODY_PANELS)


def _frequencies(omega) -> np.ndarray:
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if w.ndim != 1:
        raise InputError(f"omega has shape {w.shape}: expected a scalar or a 1-D array (rad/s)")
    bad = ~(np.isfinite(w) & (w > 0))
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError(f"omega[{i}] = {w[i]}: expected finite frequencies > 0 rad/s")
    return np.ascontiguousarray(w)


def _panels_arg(panels):
    if panels is None:
        return None
    if isinstance(panels, bool) or int(panels) != panels or panels < 2:
        raise InputError(f"panels = {panels!r}: expected an integer >= 2 (body panels on the port side)")
    return int(panels)


def _attrs(rho: float, g: float, **extra) -> dict:
    a = {
        "time_factor": "exp(+i omega t)",
        "frame": "section: y port, z up, z = 0 calm waterline",
        "dofs": "sway, heave, roll; roll about the centreline waterline point (0, 0), positive starboard down",
        "per_unit_length": 1,
        "rho": rho,
        "g": g,
        "units": (
            "added_mass kg/m (sway/heave), kg m/m (sway-roll), kg m^2/m (roll); damping the same per s; "
            "potentials m^2/s per m of motion (roll: per rad) or per m of wave amplitude; forces N/m per m (roll N m/m)"
        ),
    }
    a.update(extra)
    return a


def warn_unresolved(station: int | None, omega, energy_mismatch, panel_disagreement, body_panels, *,
                    stacklevel=3) -> None:
    """One ResolutionWarning for a station's flagged frequencies (the core's ``resolved`` False):
    a twin hull's frequency that no extrapolated panelling resolves (a gap resonance narrower than
    the panels resolve, whose frequency moves with the panel count; or waves short for the panels
    allowed), answered by the finest N-panel solution that balances its energy or with the
    far-field damping. ``station`` None: a single section (``radiation``, ``diffraction``)."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if omega.size == 0:
        return
    distinct = np.unique(omega)          # sorted; a call may solve a frequency for several wave sets
    shown = ", ".join(f"{w:.4g}" for w in distinct[:8]) + (f", ... ({distinct.size} in all)" if distinct.size > 8 else "")
    where = "section" if station is None else f"station {station}"
    warnings.warn(
        f"{where}: omega_e = {shown} rad/s: the twin hull's radiation is not resolved by the panels (a gap "
        "resonance whose frequency moves with the panel count, or waves short for the panels): N vs N/2 added mass "
        f"differ by up to {np.max(panel_disagreement):.1%}, the near-field damping and the far-field energy flux by up "
        f"to {np.max(energy_mismatch):.1%}, at up to {int(np.max(body_panels))} panels; answered with energy-conserving "
        "damping (the N-panel solution's, or the far-field one) and flagged resolved = False", ResolutionWarning,
        stacklevel=stacklevel)


def _solve(section: Section, omega, k, heading_rad, rho, g, panels, remove_irregular, richardson):
    if not isinstance(section, Section):
        raise InputError(f"expected a striptheory Section, got {type(section).__name__}")
    r = _core.solve_sections(
        [list(section.contours)], omega, k, heading_rad, rho, g, panels, bool(remove_irregular), bool(richardson), True
    )
    bad = ~r["resolved"][0]
    warn_unresolved(None, omega[bad], r["energy_mismatch"][0, bad], r["panel_disagreement"][0, bad],
                    r["body_panels"][0, bad], stacklevel=4)
    return r


def _flags(r, s) -> dict:
    """The core's per-frequency flags of station s as (omega,) dataset variables."""
    return {"resolved": (("omega",), r["resolved"][s]), "energy_mismatch": (("omega",), r["energy_mismatch"][s]),
            "panel_disagreement": (("omega",), r["panel_disagreement"][s])}


def radiation(section: Section, omega, rho: float = 1025.0, g: float = 9.81, *, panels: int | None = None,
              remove_irregular: bool = True, richardson: bool = True) -> xr.Dataset:
    """Sectional added mass and radiation damping (per unit length) of sway, heave and roll.

    section: a Section; rho (kg/m^3), g (m/s^2); omega: scalar or (n_freq,) rad/s, > 0.
    Returns a Dataset with dims (omega, radiating_dof,
    influenced_dof, waterline_point, side, panel): added_mass, radiation_damping,
    waterline_potential (phi_j per unit motion at each waterline point), far_field_amplitude
    (radiated wave amplitude per unit motion, port = +y and starboard = -y far field, complex,
    elevation zeta = -(i omega/g) phi), source_strength (per port panel, body then lid, of the
    N-panel solution). `panels` sets N (body panels, port side); `richardson=False` solves with N
    only; `remove_irregular=False` drops the irregular-frequency lid. Per omega, as in
    striptheory.hydro.stations.solve_sections: resolved (False where a twin hull's frequency is not
    resolved by the panels: answered with energy-conserving damping, with a ResolutionWarning),
    energy_mismatch and panel_disagreement.
    """
    w = _frequencies(omega)
    rho = check_positive("rho", rho)
    g = check_positive("g", g)
    panels = _panels_arg(panels)
    empty = np.zeros((w.size, 0))
    r = _solve(section, w, empty, empty, rho, g, panels, remove_irregular, richardson)
    return _radiation_dataset(r, 0, w, rho, g, panels, remove_irregular, richardson)


def _radiation_dataset(r, s, w, rho, g, panels, remove_irregular, richardson) -> xr.Dataset:
    valid = r["waterline_valid"][s]
    wl_y = r["waterline_y"][s][valid]
    pan = r["panels"][s]
    ds = xr.Dataset(
        {
            "added_mass": (("omega", "radiating_dof", "influenced_dof"), r["added_mass"][s]),
            "radiation_damping": (("omega", "radiating_dof", "influenced_dof"), r["radiation_damping"][s]),
            "waterline_potential": (("omega", "radiating_dof", "waterline_point"), r["waterline_potential"][s][..., valid]),
            "far_field_amplitude": (("omega", "radiating_dof", "side"), r["far_field_amplitude"][s]),
            "source_strength": (("omega", "radiating_dof", "panel"), r["source_strength"][s]),
            **_flags(r, s),
        },
        coords={
            "omega": w,
            "radiating_dof": list(DOFS),
            "influenced_dof": list(DOFS),
            "waterline_point": np.arange(wl_y.size),
            "waterline_y": ("waterline_point", wl_y),
            "side": ["port", "starboard"],
            "panel": np.arange(pan["mid"].shape[0]),
            "panel_y": ("panel", pan["mid"][:, 0]),
            "panel_z": ("panel", pan["mid"][:, 1]),
            "panel_length": ("panel", pan["length"]),
            "panel_is_lid": ("panel", pan["is_lid"]),
        },
        attrs=_attrs(rho, g, body_panels=panels if panels is not None else DEFAULT_BODY_PANELS,
                     irregular_frequency_removal=int(bool(remove_irregular)), richardson=int(bool(richardson))),
    )
    ds["omega"].attrs["units"] = "rad/s"
    ds["waterline_y"].attrs["units"] = "m"
    return ds


def _waves(w: np.ndarray, wave_number, heading):
    k = np.asarray(wave_number, dtype=float)
    h = np.asarray(heading, dtype=float)
    try:
        k, h = np.broadcast_arrays(k, h)
    except ValueError:
        raise InputError(f"wave_number {k.shape} and heading {h.shape} do not broadcast") from None
    if k.ndim == 0:
        k, h = k.reshape(1, 1), h.reshape(1, 1)
    elif k.ndim == 1:
        k, h = k[None, :], h[None, :]
    elif k.ndim != 2:
        raise InputError(f"wave_number/heading of shape {k.shape}: expected scalar, (n_wave,) or (n_freq, n_wave)")
    if k.shape[0] not in (1, w.size):
        raise InputError(f"wave_number/heading of shape {k.shape}: first axis must be 1 or n_freq = {w.size}")
    k = np.ascontiguousarray(np.broadcast_to(k, (w.size, k.shape[1])), dtype=float)
    h = np.ascontiguousarray(np.broadcast_to(h, (w.size, h.shape[1])), dtype=float)
    if not (np.isfinite(k).all() and (k > 0).all()):
        raise InputError("wave_number: expected finite wave numbers > 0 rad/m")
    if not np.isfinite(h).all():
        raise InputError("heading: expected finite headings in degrees")
    return k, h


def diffraction(section: Section, omega, wave_number, heading, rho: float = 1025.0, g: float = 9.81, *,
                panels: int | None = None, remove_irregular: bool = True, richardson: bool = True) -> xr.Dataset:
    """Exciting force and diffraction potential of incident waves of unit amplitude.

    omega: (n_freq,) oscillation (encounter) frequency, rad/s; the 2-D problem's free surface
    uses nu = omega^2/g. wave_number (rad/m, the wave's own, deep water k = omega_0^2/g) and
    heading (degrees: 180 head seas, 90 waves travelling to +y, i.e. from starboard, 0
    following) broadcast together to a scalar, (n_wave,) (the same waves at every omega) or
    (n_freq, n_wave). The incident wave is zeta_I = exp(i(omega t - k y sin mu)) at x = 0.

    ``section``: a Section; ``rho`` kg/m^3, ``g`` m/s^2; ``panels``, ``remove_irregular``,
    ``richardson`` as in ``radiation``.

    Returns dims (omega, wave, influenced_dof, waterline_point): froude_krylov_force (from the
    incident pressure rho g e^{kz} e^{-iky sin mu}), diffraction_force (direct solution),
    diffraction_force_haskind (from the radiation potentials by Green's second identity),
    diffraction_potential and diffracted_elevation (-(i omega/g) phi_D) at the waterline points;
    per omega the flags resolved, energy_mismatch, panel_disagreement (as ``radiation``).
    """
    w = _frequencies(omega)
    rho = check_positive("rho", rho)
    g = check_positive("g", g)
    panels = _panels_arg(panels)
    k, h = _waves(w, wave_number, heading)
    r = _solve(section, w, k, np.radians(h), rho, g, panels, remove_irregular, richardson)
    return _diffraction_dataset(r, 0, w, k, h, rho, g)


def _diffraction_dataset(r, s, w, k, h, rho, g) -> xr.Dataset:
    valid = r["waterline_valid"][s]
    wl_y = r["waterline_y"][s][valid]
    phi = r["diffraction_potential"][s][..., valid]
    ds = xr.Dataset(
        {
            "froude_krylov_force": (("omega", "wave", "influenced_dof"), r["froude_krylov_force"][s]),
            "diffraction_force": (("omega", "wave", "influenced_dof"), r["diffraction_force"][s]),
            "diffraction_force_haskind": (("omega", "wave", "influenced_dof"), r["diffraction_force_haskind"][s]),
            "diffraction_potential": (("omega", "wave", "waterline_point"), phi),
            "diffracted_elevation": (("omega", "wave", "waterline_point"), -1j * w[:, None, None] / g * phi),
            "source_strength_port": (("omega", "wave", "panel"), r["diffraction_source_port"][s]),
            "source_strength_starboard": (("omega", "wave", "panel"), r["diffraction_source_starboard"][s]),
            **_flags(r, s),
        },
        coords={
            "omega": w,
            "wave": np.arange(k.shape[1]),
            "wave_number": (("omega", "wave"), k),
            "heading": (("omega", "wave"), h),
            "influenced_dof": list(DOFS),
            "waterline_point": np.arange(wl_y.size),
            "waterline_y": ("waterline_point", wl_y),
            "panel": np.arange(r["panels"][s]["mid"].shape[0]),
        },
        attrs=_attrs(rho, g, wave="unit amplitude, zeta_I = exp(i(omega t - k y sin(heading))) at x = 0; heading in degrees"),
    )
    ds["heading"].attrs["units"] = "deg"
    ds["wave_number"].attrs["units"] = "rad/m"
    return ds
