"""Relative motion of hull points to the local free surface (seed 003).

Mean freeboard at points and event rates are in striptheory.seakeeping.events, the steady wave
profile in striptheory.seakeeping.thin_ship, the case-level solve in striptheory.workflow.solve.

Method of seed 003 (Lee, O'Dea & Meyers) in the conventions of docs/conventions.md (motion frame,
time factor e^{+i omega_e t}, phase leads on the incident crest at the origin). At a hull point
(x, y, z) of the motion frame, per unit wave amplitude:

    absolute motion     zeta_V = eta3 - x eta5 + y eta4                        (seed 003 eq. 7)
    incident wave       zeta_I = exp(-i k (x cos mu + y sin mu))
    diffracted wave     zeta_D = d(x) exp(-i k x cos mu)
    radiated waves      zeta_k per unit motion of mode k (k = 2..6; surge radiates none)
    modified wave       zeta   = zeta_I + zeta_D + sum_k eta_k zeta_k
    relative motion     zeta_R = zeta_V - zeta                                 (eq. 8, "present")
    kinematic           zeta_V - zeta_I                                         ("previous")

zeta_R > 0 means the point is above its mean height relative to the water: deck wetness when
zeta_R < -freeboard, emergence of a keel or propeller point when zeta_R > immersion.

Sectional elevations. The core gives per station and encounter frequency the potentials of the
2-D modes (sway, heave, roll about the section's centreline waterline point, which lies on the
motion frame's x axis) per unit motion amplitude and the diffraction potential per unit wave
amplitude for the incident wave referred to the section's x = 0, at the waterline points. Their
elevation is e = -(i omega_e / g) phi. The ship's modes follow by strip theory (STF 1970; body
condition d phi/dn = (i omega_e - U d/dx) of the normal displacement, checked in
docs/relative-motion.md):

    zeta_2 = e_sway, zeta_3 = e_heave, zeta_4 = e_roll,
    zeta_5 = (-x + U/(i omega_e)) e_heave      (phi_5 = -x phi_3 + U/(i omega_e) phi_3)
    zeta_6 = ( x - U/(i omega_e)) e_sway       (phi_6 =  x phi_2 - U/(i omega_e) phi_2)

Option ``u_dphi_dx=True`` keeps the forward-speed term of Bernoulli's elevation,
zeta = -(1/g)(i omega_e - U d/dx) phi, that strip theory drops: d/dx of the explicit x-factors
(pitch, yaw, the incident phase of phi_D) analytically, d/dx of the sectional potentials by
finite differences along the hull (np.gradient over the stations). With sections that do not vary
along x it turns U/(i omega_e) of zeta_5 and zeta_6 into 2 U/(i omega_e), which is what the
pitch and yaw wave columns of seed 003's appendix Table 3 show (tests/test_relative_seed003.py).

Along the hull the sectional elevations are interpolated linearly to the point's x (the
diffraction elevation without its x-phase, which is put back exactly at the point). The point's
side picks the waterline point: y > 0 port, y < 0 starboard (the waterline point on that side
nearest in |y|), y = 0 the mean of both sides (the symmetric part: sway, roll and the antisymmetric
diffraction cancel). Stations without a waterline (dry ends) radiate nothing.

Negative encounter frequency (following seas): as in striptheory.hydro.motions the core solves |omega_e| and
results are mapped to the signed representation: a radiation elevation is conjugated, a
diffraction elevation becomes minus the conjugate of its mirror (the conjugate incident wave is
the mirror image of the original with the opposite sign of its potential's i g / omega factor).

Units: m per m of wave amplitude for all elevations and motions (rotations per wave slope in the
``motion`` variable, like ``rao``); speeds m/s; x, y, z m.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import xarray as xr

from striptheory.errors import InputError
from striptheory.geometry.section import Section
from striptheory.hydro.motions import encounter_conditions, unique_encounter_frequencies
from striptheory.hydro.stations import solve_sections
from striptheory.seakeeping.spectra import G_DEFAULT

SECTION_DOFS = ("sway", "heave", "roll")
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
SIDES = ("port", "starboard")

RELATIVE_CONVENTIONS = {
    "time_factor": "exp(+i omega_e t); complex amplitude X means Re{X exp(i omega_e t)}",
    "phase": "lead relative to the incident wave crest at the motion-frame origin",
    "frame": "motion frame: origin on the calm waterplane above the centre of gravity; x forward, y port, z up",
    "relative_motion": "zeta_V - (zeta_I + zeta_D + sum_k eta_k zeta_k); positive = point above the local water",
    "kinematic_relative_motion": "zeta_V - zeta_I (the 'previous' method of seed 003)",
    "units": "m per m of wave amplitude",
}


# --------------------------------------------------------------------------------------------
# Sectional elevations at the waterline points
# --------------------------------------------------------------------------------------------


def waterline_solver_from_core(stations, *, rho: float, g: float, panels=None, progress=None,
                               needed=None) -> Callable:
    """A ``waterline_solver`` for `sectional_elevations` backed by striptheory.hydro.stations.

    ``stations``: hull.underwater_sections(...) output. The solver takes encounter frequencies
    omega_e (n,) > 0 and incident waves wave_number (rad/m), heading_rad (rad) (n, m) and returns
    "radiation_elevation" (n, station, 3, 2) and "diffraction_elevation" (n, m, station, 2),
    complex, at the (port, starboard) waterline points, e = -(i omega_e/g) phi, and
    "waterline_y" (station, 2). Monohull sections (one waterline point a side); stations without
    immersed breadth give zeros, and so do stations where ``needed`` (a boolean per station, from
    :func:`stations_needed`) is False: the points' interpolation along the hull does not use them.
    """
    if not any(s.contours for s in stations):
        raise InputError("hull: no station is immersed at this draught and trim")
    for s in stations:
        if s.contours and len(s.waterline_y) != 1:
            raise InputError(f"station {s.index} (x = {s.x:g} m) has {len(s.waterline_y)} waterline points a "
                             "side; relative motion supports monohull sections (one a side)")
    needed = np.ones(len(stations), dtype=bool) if needed is None else np.asarray(needed, dtype=bool)
    sections = [Section(s.contours) if s.contours and use else None for s, use in zip(stations, needed)]
    n = len(stations)
    wl_y = np.array([(s.waterline_y[0], -s.waterline_y[0]) if s.contours else (0.0, 0.0) for s in stations])

    def solver(omega_e, wave_number, heading_rad):
        ds = solve_sections(sections, omega_e, wave_number=wave_number, heading=np.degrees(heading_rad),
                            rho=rho, g=g, panels=panels, progress=progress)
        w = np.asarray(omega_e, dtype=float)
        # waterline points in the core's order: the port point, then its starboard mirror
        rad = ds["waterline_potential"].transpose("omega_e", "station", "radiating_dof", "waterline_point").values
        dif = ds["diffraction_potential"].transpose("omega_e", "wave", "station", "waterline_point").values
        if rad.shape[-1] != 2:
            raise InputError(f"sections: {rad.shape[-1]} waterline points per station; expected 2 (monohull)")
        radiation = -1j * w[:, None, None, None] / g * rad
        diffraction = -1j * w[:, None, None, None] / g * dif
        return {"radiation_elevation": radiation.reshape(w.size, n, 3, 2),
                "diffraction_elevation": diffraction.reshape(dif.shape[0], dif.shape[1], n, 2), "waterline_y": wl_y}

    return solver


def sectional_elevations(x, waterline_solver: Callable, speeds, wave_directions, omega, *, g: float = G_DEFAULT,
                         length: float, omega_e_floor: float | None = None) -> xr.Dataset:
    """Sectional wave elevations at the waterline points for every speed x direction x frequency.

    x: station positions in the motion frame (m, increasing); waterline_solver: see
    `waterline_solver_from_core` (or a synthetic one in tests); speeds m/s, wave_directions deg,
    omega rad/s (wave frequency). The core is evaluated at max(|omega_e|, floor) with the floor of
    striptheory.hydro.motions (0.05 sqrt(g/L) by default), once per unique frequency.

    Returns a Dataset in the signed-omega_e representation: ``radiation_elevation`` (speed,
    wave_direction, omega, station, section_dof, side) per unit motion (m/m, m/rad for roll),
    ``diffraction_elevation`` (speed, wave_direction, omega, station, side) per unit wave
    amplitude with the incident wave referred to the station (multiply by exp(-i k x cos mu)),
    coordinates station_x, waterline_y (station, side), omega_e (signed) and omega_e_evaluated.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2 or np.any(np.diff(x) <= 0):
        raise InputError(f"sectional_elevations: station x must be increasing (m), got {x}")
    cond = encounter_conditions(speeds, wave_directions, omega, g=g, length=length, omega_e_floor=omega_e_floor)
    U, mu_deg, w0, we, w_eval, floor = cond.speed, cond.direction_deg, cond.omega, cond.omega_e, cond.omega_eval, cond.floor
    unique_w, inverse, slot, wave_k, wave_mu = unique_encounter_frequencies(w_eval, cond.k, cond.heading)
    out = waterline_solver(unique_w, wave_k, wave_mu)
    rad = np.asarray(out["radiation_elevation"])[inverse].reshape(we.shape + (x.size, 3, 2))
    dif = np.asarray(out["diffraction_elevation"])[inverse, slot].reshape(we.shape + (x.size, 2))
    neg = (we < 0)
    rad = np.where(neg[..., None, None, None], np.conj(rad), rad)
    dif = np.where(neg[..., None, None], -np.conj(dif[..., ::-1]), dif)
    wl_y = np.asarray(out.get("waterline_y", np.zeros((x.size, 2))), dtype=float)
    return xr.Dataset(
        {
            "radiation_elevation": (("speed", "wave_direction", "omega", "station", "section_dof", "side"), rad,
                                    {"units": "m/m (sway, heave), m/rad (roll)",
                                     "long_name": "2-D radiated elevation at the waterline point per unit motion"}),
            "diffraction_elevation": (("speed", "wave_direction", "omega", "station", "side"), dif,
                                      {"units": "m/m", "long_name": "2-D diffracted elevation, wave referred to the station"}),
        },
        coords=dict(
            speed=("speed", U, {"units": "m/s"}),
            wave_direction=("wave_direction", mu_deg, {"units": "deg"}),
            omega=("omega", w0, {"units": "rad/s"}),
            station_x=("station", x, {"units": "m", "long_name": "station x, motion frame"}),
            section_dof=("section_dof", list(SECTION_DOFS)),
            side=("side", list(SIDES)),
            waterline_y=(("station", "side"), wl_y, {"units": "m"}),
            omega_e=(("speed", "wave_direction", "omega"), we, {"units": "rad/s"}),
            omega_e_evaluated=(("speed", "wave_direction", "omega"), w_eval, {"units": "rad/s"}),
        ),
        attrs={"g": float(g), "length": float(length), "omega_e_floor": floor},
    )


# --------------------------------------------------------------------------------------------
# Relative motion at points
# --------------------------------------------------------------------------------------------


def points_array(points):
    if isinstance(points, dict):
        names = [str(n) for n in points]
        xyz = np.array([points[n] for n in points], dtype=float)
    else:
        names = [str(p.name) for p in points]
        xyz = np.array([(p.x, p.y, p.z) for p in points], dtype=float)
    if xyz.ndim != 2 or xyz.shape[1] != 3 or xyz.shape[0] == 0:
        raise InputError(f"points: expected {{name: (x, y, z)}} in m, got shape {xyz.shape}")
    bad = np.argwhere(~np.isfinite(xyz))
    if bad.size:
        raise InputError(f"point {names[bad[0][0]]!r}: coordinate {'xyz'[bad[0][1]]} = {xyz[tuple(bad[0])]!r}: "
                         "expected finite numbers (m)")
    return names, xyz


def stations_needed(x_stations, points, length: float, u_dphi_dx=False) -> np.ndarray:
    """Boolean per station: those the points' linear interpolation along the hull uses (the two
    around each point), and with the U d/dx term their neighbours too (np.gradient's stencil).
    ``points`` {name: (x, y, z)} in the frame of ``x_stations`` (m)."""
    names, xyz = points_array(points)
    H = _interpolation_matrix(np.asarray(x_stations, dtype=float), xyz[:, 0], names, length)
    used = (H != 0).any(axis=0)
    if u_dphi_dx not in (False, "explicit"):
        used = np.convolve(used, np.ones(3), mode="same") > 0
    return used


def _interpolation_matrix(x_stations, x_points, names, length):
    """Linear-interpolation weights (point, station) along the hull."""
    tol = 0.01 * length
    H = np.zeros((x_points.size, x_stations.size))
    for p, xp in enumerate(x_points):
        if xp < x_stations[0] - tol or xp > x_stations[-1] + tol:
            raise InputError(f"point {names[p]!r}: x = {xp:g} m (motion frame) is outside the stations "
                             f"{x_stations[0]:g} .. {x_stations[-1]:g} m; expected a point on the hull")
        xc = min(max(xp, x_stations[0]), x_stations[-1])
        j = int(np.clip(np.searchsorted(x_stations, xc) - 1, 0, x_stations.size - 2))
        t = (xc - x_stations[j]) / (x_stations[j + 1] - x_stations[j])
        H[p, j], H[p, j + 1] = 1.0 - t, t
    return H


def _side_weights(y_points):
    """(point, side) weights: port, starboard, or the mean of both on the centreline."""
    W = np.zeros((y_points.size, 2))
    W[y_points > 0, 0] = 1.0
    W[y_points < 0, 1] = 1.0
    W[y_points == 0] = 0.5
    return W


def relative_motion(motions: xr.Dataset, elevations: xr.Dataset, points, *, diffraction: bool = True,
                    radiation: bool = True, u_dphi_dx: bool | str = False) -> xr.Dataset:
    """Relative motion and its components at ``points`` ({name: (x, y, z)}, motion frame, m).

    motions: a solve()/solve_motions dataset (``rao_per_amplitude``, ``rao``, ``omega_e``);
    elevations: `sectional_elevations` on the same speeds, directions and frequencies.
    diffraction / radiation False leave those waves out (then relative = kinematic exactly).
    u_dphi_dx: keep the U d(phi)/dx term of Bernoulli's elevation (module docstring): False (the
    default, strip theory's elevation), True (on every potential: the consistent linear elevation),
    "radiation" (on the radiation potentials only, not the diffraction potential: seed 003's
    appendix Table 3, whose pitch and yaw waves carry the term and whose diffracted wave does not)
    or "explicit" (on the radiation potentials' explicit x-factors only: zeta_5 = (-x + 2U/(i w_e))
    zeta_3, zeta_6 = (x - 2U/(i w_e)) zeta_2, the sections' own variation along x dropped as strip
    theory drops it; the same as "radiation" on uniform sections, and what Table 3 shows on a
    real hull: docs/seeds/003.md).

    Returns a Dataset over (speed, wave_direction, omega, point): absolute_motion, incident_wave,
    diffraction_wave, radiation_wave (..., dof: the actual wave eta_k zeta_k of each mode),
    radiation_elevation (..., dof: zeta_k per unit motion, rotations per rad), radiated_wave (their
    sum), incident_plus_diffraction, modified_wave, relative_motion, kinematic_relative_motion,
    relative_velocity (i omega_e zeta_R), motion (the rao, rotations per wave slope); all complex,
    per unit wave amplitude.
    """
    if not (isinstance(u_dphi_dx, bool) or u_dphi_dx in ("radiation", "explicit")):
        raise InputError(f"relative_motion: u_dphi_dx = {u_dphi_dx!r}: expected False, True, 'radiation' or 'explicit'")
    names, xyz = points_array(points)
    for dim in ("speed", "wave_direction", "omega"):
        a, b = motions[dim].values, elevations[dim].values
        if a.shape != b.shape or not np.allclose(a, b):
            raise InputError(f"relative_motion: motions and elevations differ in {dim!r}: {a} vs {b}")
    g = float(elevations.attrs.get("g", motions.attrs.get("g", G_DEFAULT)))
    length = float(elevations.attrs.get("length", motions.attrs.get("length", 1.0)))
    eta = motions["rao_per_amplitude"].transpose("speed", "wave_direction", "omega", "dof").sel(dof=list(DOFS)).values
    we = motions["omega_e"].transpose("speed", "wave_direction", "omega").values
    w_eval = elevations["omega_e_evaluated"].values
    w_signed = np.where(we < 0, -w_eval, w_eval)[..., None]  # (s, d, w, 1): broadcast over points
    U = motions["speed"].values[:, None, None, None]
    mu = np.radians(motions["wave_direction"].values)[None, :, None, None]
    k = (motions["omega"].values ** 2 / g)[None, None, :, None]
    xp, yp = xyz[:, 0], xyz[:, 1]

    x_st = elevations["station_x"].values
    H = _interpolation_matrix(x_st, xp, names, length)  # (point, station)
    S = _side_weights(yp)  # (point, side)
    rad = elevations["radiation_elevation"].transpose("speed", "wave_direction", "omega", "station",
                                                      "section_dof", "side").values
    dif = elevations["diffraction_elevation"].transpose("speed", "wave_direction", "omega", "station", "side").values
    rad_st = np.einsum("sdwtmj,pj->sdwtpm", rad, S)  # along the stations, on each point's side
    dif_st = np.einsum("sdwtj,pj->sdwtp", dif, S)
    e = np.einsum("sdwtpm,pt->sdwpm", rad_st, H)  # at the points
    d = np.einsum("sdwtp,pt->sdwp", dif_st, H)
    phase_x = np.exp(-1j * k * np.cos(mu) * xp)
    e_sway, e_heave, e_roll = e[..., 0], e[..., 1], e[..., 2]
    speed_term = U / (1j * w_signed)
    zeta = np.zeros(e.shape[:-1] + (6,), dtype=complex)
    zeta[..., 1], zeta[..., 2], zeta[..., 3] = e_sway, e_heave, e_roll
    zeta[..., 4] = (-xp + speed_term) * e_heave
    zeta[..., 5] = (xp - speed_term) * e_sway
    zeta_d = d * phase_x
    if u_dphi_dx:
        # zeta = zeta0 - (U/(i w_e)) d(zeta0)/dx, zeta0 = -(i w_e/g) phi (module docstring)
        grad = lambda a: np.gradient(a, x_st, axis=3)
        de = np.einsum("sdwtpm,pt->sdwpm", grad(rad_st), H)
        if u_dphi_dx == "explicit":
            de = np.zeros_like(de)
        dd = np.einsum("sdwtp,pt->sdwp", grad(dif_st), H)
        extra = np.zeros_like(zeta)
        extra[..., 1], extra[..., 2], extra[..., 3] = de[..., 0], de[..., 1], de[..., 2]
        extra[..., 4] = -e_heave + (-xp + speed_term) * de[..., 1]
        extra[..., 5] = e_sway + (xp - speed_term) * de[..., 0]
        zeta = zeta - speed_term[..., None] * extra
        if u_dphi_dx is True:
            zeta_d = zeta_d - speed_term * (dd - 1j * k * np.cos(mu) * d) * phase_x
    if not radiation:
        zeta = np.zeros_like(zeta)
    if not diffraction:
        zeta_d = np.zeros_like(zeta_d)

    eta_p = eta[..., None, :]  # (s, d, w, 1, dof)
    absolute = eta_p[..., 2] - xp * eta_p[..., 4] + yp * eta_p[..., 3]
    incident = np.exp(-1j * k * (xp * np.cos(mu) + yp * np.sin(mu)))
    incident = np.broadcast_to(incident, absolute.shape)
    waves = eta_p * zeta
    radiated = waves.sum(axis=-1)
    modified = incident + zeta_d + radiated
    rel = absolute - modified
    dims = ("speed", "wave_direction", "omega", "point")
    dims6 = dims + ("dof",)
    unit = {"units": "m/m"}
    ds = xr.Dataset(
        {
            "absolute_motion": (dims, absolute, {**unit, "long_name": "eta3 - x eta5 + y eta4"}),
            "incident_wave": (dims, incident, unit),
            "diffraction_wave": (dims, zeta_d, unit),
            "radiation_wave": (dims6, waves, {**unit, "long_name": "eta_k zeta_k, wave radiated by each mode"}),
            "radiation_elevation": (dims6, zeta, {"units": "m/m (translations), m/rad (rotations)",
                                                   "long_name": "zeta_k per unit motion of mode k"}),
            "radiated_wave": (dims, radiated, unit),
            "incident_plus_diffraction": (dims, incident + zeta_d, unit),
            "modified_wave": (dims, modified, unit),
            "relative_motion": (dims, rel, unit),
            "kinematic_relative_motion": (dims, absolute - incident, unit),
            "relative_velocity": (dims, 1j * we[..., None] * rel, {"units": "m/s per m"}),
            "motion": (("speed", "wave_direction", "omega", "dof"),
                       motions["rao"].transpose("speed", "wave_direction", "omega", "dof").sel(dof=list(DOFS)).values,
                       {"units": "m/m (translations), rad/rad of wave slope (rotations)"}),
        },
        coords=dict(
            speed=motions["speed"], wave_direction=motions["wave_direction"], omega=motions["omega"],
            dof=("dof", list(DOFS)), point=("point", names),
            point_x=("point", xp, {"units": "m"}), point_y=("point", yp, {"units": "m"}),
            point_z=("point", xyz[:, 2], {"units": "m"}),
            omega_e=(("speed", "wave_direction", "omega"), we, {"units": "rad/s"}),
            wave_number=("omega", k.ravel(), {"units": "rad/m"}),
        ),
        attrs={**RELATIVE_CONVENTIONS, "g": g, "length": length, "u_dphi_dx": str(u_dphi_dx),
               "diffraction": int(bool(diffraction)), "radiation": int(bool(radiation))},
    )
    return ds


def waterline_points(hull, draught: float, x, *, trim: float = 0.0, side: str = "port", prefix: str = "x") -> dict:
    """Hull-frame points {name: (x, y, z)} on the calm waterline at the hull side, at positions
    ``x`` (m from the AP): y the waterline half-breadth interpolated between stations (negative
    for side="starboard"), z the local waterline height. For tables and plots along the hull."""
    if side not in SIDES:
        raise InputError(f"side = {side!r}: expected 'port' or 'starboard'")
    stations = hull.underwater_sections(draught, trim, n_points=None)
    xs = np.array([st.x for st in stations])
    half = np.array([max(st.waterline_y) if st.waterline_y else 0.0 for st in stations])
    x = np.atleast_1d(np.asarray(x, dtype=float))
    y = np.interp(x, xs, half) * (1.0 if side == "port" else -1.0)
    z = draught - trim * (x - 0.5 * hull.length) / hull.length
    return {f"{prefix} = {xi:.6g} m {side}": (float(xi), float(yi), float(zi)) for xi, yi, zi in zip(x, y, z)}


# --------------------------------------------------------------------------------------------
# Seed 003 appendix Table 3 layout
# --------------------------------------------------------------------------------------------

TABLE_COLUMNS = (
    ("sway motion", "motion", "sway"), ("sway wave", "radiation_wave", "sway"),
    ("heave motion", "motion", "heave"), ("heave wave", "radiation_wave", "heave"),
    ("roll motion", "motion", "roll"), ("roll wave", "radiation_wave", "roll"),
    ("pitch motion", "motion", "pitch"), ("pitch wave", "radiation_wave", "pitch"),
    ("yaw motion", "motion", "yaw"), ("yaw wave", "radiation_wave", "yaw"),
    ("total radiated wave", "radiated_wave", None), ("incident wave", "incident_wave", None),
    ("diffraction wave", "diffraction_wave", None), ("incident plus diffraction", "incident_plus_diffraction", None),
    ("total modified wave", "modified_wave", None), ("absolute motion", "absolute_motion", None),
    ("present relative motion", "relative_motion", None), ("previous relative motion", "kinematic_relative_motion", None),
)


def relative_motion_table(ds: xr.Dataset, point, speed_index: int = 0, direction_index: int = 0):
    """A pandas DataFrame in the form of seed 003 appendix Table 3 for one point, speed, direction.

    Rows: lambda/L and omega_e (rad/s), in decreasing wavelength; columns (quantity, "amplitude" |
    "phase"): motions (translations per wave amplitude, rotations per wave slope), the wave of
    each mode, total radiated, incident, diffraction, incident + diffraction, total modified,
    absolute, present and previous relative motion; phases in degrees of lead."""
    import pandas as pd

    sel = dict(speed=speed_index, wave_direction=direction_index)
    one = ds.isel(**sel).sel(point=point)
    length = float(ds.attrs.get("length", 1.0))
    wavelength_ratio = 2 * np.pi / ds["wave_number"].values / length
    data = {}
    for label, var, dof in TABLE_COLUMNS:
        v = one[var] if dof is None else one[var].sel(dof=dof)
        v = np.asarray(v.values)
        data[(label, "amplitude")] = np.abs(v)
        data[(label, "phase")] = np.degrees(np.angle(v))
    index = pd.MultiIndex.from_arrays([np.round(wavelength_ratio, 4), one["omega_e"].values],
                                      names=["lambda/L", "omega_e"])
    table = pd.DataFrame(data, index=index)
    table.columns = pd.MultiIndex.from_tuples(table.columns)
    return table.sort_index(level=0, ascending=False)


def format_relative_motion_table(table) -> str:
    """The table as fixed-width text (amplitude to 3 decimals, phase to 0.1 deg)."""
    lines = []
    labels = list(dict.fromkeys(c[0] for c in table.columns))
    for start in range(0, len(labels), 4):
        block = labels[start:start + 4]
        lines.append(f"{'lambda/L':>8} {'w_e':>5} " + " ".join(f"{b[:21]:>21}" for b in block))
        for (ratio, we), row in table.iterrows():
            cells = " ".join(f"{row[(b, 'amplitude')]:10.3f} {row[(b, 'phase')]:10.1f}" for b in block)
            lines.append(f"{ratio:8.2f} {we:5.2f} {cells}")
        lines.append("")
    return "\n".join(lines)
