"""Many stations x many encounter frequencies (x incident waves) in one parallel core call.

This is the entry the strip layer uses. Stations of zero breadth (a pointed bow or stern end)
are given as ``None`` (``ZERO_BREADTH``): every coefficient, force and potential of such a
station is returned as exactly zero and ``zero_breadth`` is True for it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import xarray as xr

from striptheory import _core
from striptheory.errors import InputError, check_positive
from striptheory.geometry.curves import polyline_length
from striptheory.geometry.section import Section, identical_sections
from striptheory.hydro.section import (
    DEFAULT_BODY_PANELS,
    DOFS,
    _attrs,
    _frequencies,
    _panels_arg,
    _waves,
    warn_unresolved,
)

__all__ = ["ZERO_BREADTH", "section_solver_from_core", "solve_sections"]

#: Marker for a station without immersed breadth (its results are zeros).
ZERO_BREADTH = None

#: The default panelling resolves the radiated waves while nu * (half girth) stays below this:
#: validated (tests) for omega^2 B / (2 g) <= 6 on a semicircle, whose half girth is pi B / 4.
RESOLVED_NU_GIRTH = 6.0 * np.pi / 2.0
#: The most body panels chosen automatically for short waves (beyond, the core's own check raises).
MAX_AUTO_PANELS = 512
#: Core results with an omega_e axis (axis 1, after the station axis).
_PER_FREQUENCY = ("added_mass", "radiation_damping", "waterline_potential", "far_field_amplitude",
                  "froude_krylov_force", "diffraction_force", "diffraction_force_haskind",
                  "diffraction_potential")


def half_girth(section: Section) -> float:
    """Length (m) of the longest contour of a section: the wetted half girth of a centre hull."""
    return max(polyline_length(c) for c in section.contours)


def automatic_panels(omega_e, girth: float, g: float) -> np.ndarray:
    """Body panels per frequency: the default, doubled as often as the radiated wavelength
    2 pi g / omega_e^2 needs to stay resolved on a half girth ``girth`` (m), up to MAX_AUTO_PANELS.
    Powers of two keep Richardson's every-other-node N/2 panelling."""
    need = np.asarray(omega_e, dtype=float) ** 2 / g * girth / RESOLVED_NU_GIRTH
    doublings = np.ceil(np.log2(np.maximum(need, 1.0)))
    return np.minimum(DEFAULT_BODY_PANELS * 2.0**doublings, MAX_AUTO_PANELS).astype(int)


def _empty_results(part: dict, n_stations: int, n_freq: int, n_wl: int) -> dict:
    """Zero arrays (station, frequency, ...) shaped like a core result, waterline points padded."""
    r = {"waterline_y": np.zeros((n_stations, n_wl)), "waterline_valid": np.zeros((n_stations, n_wl), dtype=bool),
         "body_panels": np.zeros((n_stations, n_freq), dtype=int), "resolved": np.ones((n_stations, n_freq), dtype=bool),
         "energy_mismatch": np.zeros((n_stations, n_freq)), "panel_disagreement": np.zeros((n_stations, n_freq))}
    for name in _PER_FREQUENCY:
        shape = list(part[name].shape)
        shape[0], shape[1] = n_stations, n_freq
        if name in ("waterline_potential", "diffraction_potential"):
            shape[-1] = n_wl
        r[name] = np.zeros(shape, dtype=part[name].dtype)
    return r


def _store_station(r: dict, part: dict, station: int, idx: np.ndarray) -> None:
    """Copy a one-station core result for frequencies ``idx`` into the results ``r``."""
    n = part["waterline_y"].shape[1]
    r["waterline_y"][station, :n] = part["waterline_y"][0]
    r["waterline_valid"][station, :n] = part["waterline_valid"][0]
    for name in ("body_panels", "resolved", "energy_mismatch", "panel_disagreement"):
        r[name][station, idx] = part[name][0]
    for name in _PER_FREQUENCY:
        value = part[name][0]
        if name in ("waterline_potential", "diffraction_potential"):
            r[name][station, idx, ..., :value.shape[-1]] = value
        else:
            r[name][station, idx] = value


def _copy_station(r: dict, source: int, station: int) -> None:
    """The results of station ``source`` as those of ``station`` (an identical section)."""
    for values in r.values():           # every entry is per station
        values[station] = values[source]


def solve_sections(sections: Sequence[Section | None], omega_e, *, wave_number=None, heading=None,
                   rho: float = 1025.0, g: float = 9.81, panels: int | None = None,
                   progress: Callable[[int, int], None] | None = None, remove_irregular: bool = True,
                   richardson: bool = True, parallel: bool = True) -> xr.Dataset:
    """Sectional hydrodynamics of every station at every encounter frequency.

    sections: one Section per station, or None (ZERO_BREADTH) for a station of zero breadth.
    omega_e: (n_freq,) rad/s > 0, the oscillation frequency of the 2-D problems.
    wave_number (rad/m, the incident wave's own) and heading (degrees, 180 head seas) broadcast
    together to (n_wave,) (the same waves at every omega_e) or (n_freq, n_wave); None: no waves.
    progress: optional callable(done, total) called before and after the core calls.
    rho (kg/m^3), g (m/s^2); remove_irregular (the irregular-frequency lid), richardson (the N/2
    partner extrapolation) and parallel (rayon) as in the core.
    panels: body panels on the port side; None (default) chooses them per frequency: the
    validated default, doubled for short radiated waves (``automatic_panels``); the count used is
    the variable ``body_panels`` (station, omega_e), which also shows where the core's energy check
    refined further. Identical sections (geometry.section.identical_sections) are solved once.

    Returns an xarray.Dataset with dims station, omega_e, radiating_dof, influenced_dof,
    waterline_point, wave, side:
      added_mass, radiation_damping     (station, omega_e, radiating_dof, influenced_dof), per unit length
      waterline_potential               (station, omega_e, radiating_dof, waterline_point), per unit motion
      far_field_amplitude               (station, omega_e, radiating_dof, side)
      waterline_y, waterline_valid      (station, waterline_point): stations with fewer waterline
                                        points (a monohull beside twin hulls) are padded with
                                        zeros and waterline_valid False
      froude_krylov_force, diffraction_force, diffraction_force_haskind
                                        (station, omega_e, wave, influenced_dof), per unit wave amplitude
      diffraction_potential             (station, omega_e, wave, waterline_point)
      zero_breadth                      (station,)
      body_panels, resolved, energy_mismatch, panel_disagreement
                                        (station, omega_e): the panels that answered; False where a
                                        twin hull's gap resonance is not resolved (a ResolutionWarning
                                        names station and frequency; the core's FrequencyResult); the
                                        answer's near/far-field and N vs N/2 disagreements
    Conventions as in striptheory.hydro.section (time factor e^{+i omega t}, roll about (0, 0)).
    """
    secs = list(sections)
    for i, s in enumerate(secs):
        if s is not None and not isinstance(s, Section):
            raise InputError(f"station {i}: expected a Section or None (zero breadth), got {type(s).__name__}")
    w = _frequencies(omega_e)
    rho = check_positive("rho", rho)
    g = check_positive("g", g)
    panels = _panels_arg(panels)
    if wave_number is None and heading is None:
        k = np.zeros((w.size, 0))
        h = np.zeros((w.size, 0))
    elif wave_number is None or heading is None:
        raise InputError("give both wave_number and heading, or neither")
    else:
        k, h = _waves(w, wave_number, heading)
    total = len(secs) * w.size
    if progress is not None:
        progress(0, total)
    contours = [None if s is None else list(s.contours) for s in secs]
    # Short radiated waves need more panels than the default resolves: unless the caller fixed
    # the panel count, each band of frequencies gets the count the hull's longest half girth and
    # the band's shortest radiated wave need (every station alike: the reference's conservative
    # choice; the frequency grids choose per station).
    n_wl = max([s.waterline_points.size for s in secs if s is not None], default=2)
    girth = max([half_girth(s) for s in secs if s is not None], default=0.0)
    bands_all = np.full(w.size, panels) if panels is not None else automatic_panels(w, girth, g)
    r = None
    same = identical_sections(secs)
    for i, s in enumerate(secs):
        if s is None:
            continue
        if same[i] != i:                  # the same section as an earlier station: its results
            _copy_station(r, same[i], i)
            continue
        bands = bands_all
        for n in np.unique(bands):
            idx = np.flatnonzero(bands == n)
            default = panels is None and n == DEFAULT_BODY_PANELS
            part = _core.solve_sections([contours[i]], w[idx], k[idx], np.radians(h[idx]), rho, g,
                                        None if default else int(n), bool(remove_irregular), bool(richardson),
                                        bool(parallel))
            if r is None:
                r = _empty_results(part, len(secs), w.size, n_wl)
            _store_station(r, part, i, idx)
    if r is None:       # every station of zero breadth: the core's zeros for all of them
        r = _core.solve_sections(contours, w, k, np.radians(h), rho, g, panels, bool(remove_irregular),
                                 bool(richardson), bool(parallel))
    if progress is not None:
        progress(total, total)
    for i in np.flatnonzero(~r["resolved"].all(axis=1)):
        bad = ~r["resolved"][i]
        warn_unresolved(int(i), w[bad], r["energy_mismatch"][i, bad], r["panel_disagreement"][i, bad],
                        r["body_panels"][i, bad])
    ds = xr.Dataset(
        {
            "added_mass": (("station", "omega_e", "radiating_dof", "influenced_dof"), r["added_mass"]),
            "radiation_damping": (("station", "omega_e", "radiating_dof", "influenced_dof"), r["radiation_damping"]),
            "waterline_potential": (("station", "omega_e", "radiating_dof", "waterline_point"), r["waterline_potential"]),
            "far_field_amplitude": (("station", "omega_e", "radiating_dof", "side"), r["far_field_amplitude"]),
            "waterline_y": (("station", "waterline_point"), r["waterline_y"]),
            "waterline_valid": (("station", "waterline_point"), r["waterline_valid"]),
            "froude_krylov_force": (("station", "omega_e", "wave", "influenced_dof"), r["froude_krylov_force"]),
            "diffraction_force": (("station", "omega_e", "wave", "influenced_dof"), r["diffraction_force"]),
            "diffraction_force_haskind": (("station", "omega_e", "wave", "influenced_dof"), r["diffraction_force_haskind"]),
            "diffraction_potential": (("station", "omega_e", "wave", "waterline_point"), r["diffraction_potential"]),
            "zero_breadth": (("station",), np.array([s is None for s in secs], dtype=bool)),
            "body_panels": (("station", "omega_e"), np.asarray(r["body_panels"], dtype=int),
                            {"long_name": "body panels (port side) that answered: the chosen count, or more where "
                                          "the core's energy check refined"}),
            "resolved": (("station", "omega_e"), np.asarray(r["resolved"], dtype=bool),
                         {"long_name": "False where no extrapolated solution met the energy check: a twin hull's gap "
                                       "resonance narrower than the panels resolve (answered by the N-panel solution "
                                       "that balances its energy, or with the far-field damping; ResolutionWarning)"}),
            "energy_mismatch": (("station", "omega_e"), np.asarray(r["energy_mismatch"], dtype=float),
                                {"long_name": "near-field damping against far-field energy flux of the answering "
                                              "solution beyond the energy check's floor, max over dofs of max(0, |b_jj - F_j| - "
                                              "floor_j) / max(|b_jj|, F_j), before any replacement (<= 0.1 where "
                                              "the check passed)"}),
            "panel_disagreement": (("station", "omega_e"), np.asarray(r["panel_disagreement"], dtype=float),
                                   {"long_name": "N- against N/2-panel diagonal added mass of the answering panelling, "
                                                 "max over dofs of the relative difference (0 without Richardson)"}),
        },
        coords={
            "station": np.arange(len(secs)),
            "omega_e": w,
            "radiating_dof": list(DOFS),
            "influenced_dof": list(DOFS),
            "wave": np.arange(k.shape[1]),
            "wave_number": (("omega_e", "wave"), k),
            "heading": (("omega_e", "wave"), h),
            "side": ["port", "starboard"],
        },
        attrs=_attrs(rho, g, body_panels_chosen="given" if panels is not None else "automatic",
                     irregular_frequency_removal=int(bool(remove_irregular)), richardson=int(bool(richardson))),
    )
    ds["omega_e"].attrs["units"] = "rad/s"
    ds["heading"].attrs["units"] = "deg"
    return ds


def section_of(station) -> Section | None:
    """The Section of an immersed station (geometry.hull.UnderwaterStation): the one its hull's
    check built, else validated here; None for a dry or zero-breadth station."""
    if not station.contours:
        return None
    section = getattr(station, "section", None)
    return section if section is not None else Section(station.contours)


def section_solver_from_core(stations, *, rho, g, panels=None, progress=None):
    """A ``section_solver`` for solve_motions backed by :func:`solve_sections`.

    ``stations``: hull.underwater_sections(...) output; dry or zero-breadth stations (no
    contours) get zero coefficients so the integration keeps the hull's own end stations (a
    pointed end then carries no transom term by itself). The solver's ``unresolved`` lists the
    (station, omega_e) that the core flagged (``resolved`` False) in its calls.
    """
    if not any(s.contours for s in stations):
        raise InputError("hull: no station is immersed at this draught and trim")
    # zero-breadth stations go in as None: the core returns exact zeros for them
    sections = [section_of(s) for s in stations]

    def solver(omega_e, wave_number, heading):
        ds = solve_sections(sections, omega_e, wave_number=wave_number, heading=np.degrees(heading), rho=rho, g=g,
                            panels=panels, progress=progress)
        station, freq = np.nonzero(~ds["resolved"].values)
        flagged = set(solver.unresolved) | set(zip(station.tolist(), ds["omega_e"].values[freq].tolist()))
        solver.unresolved[:] = sorted(flagged)
        out = {}
        for name in ("added_mass", "radiation_damping"):
            out[name] = ds[name].transpose("omega_e", "station", "influenced_dof", "radiating_dof").values
        for name in ("froude_krylov_force", "diffraction_force", "diffraction_force_haskind"):
            out[name] = ds[name].transpose("omega_e", "wave", "station", "influenced_dof").values
        return out

    solver.unresolved = []      # distinct (station, omega_e) the core flagged over every call (ResolutionWarning)
    return solver


def limiting_added_mass(stations, x, weights, *, rho: float, g: float, omega_low: float, panels=None,
                        sectional=None):
    """The ship's zero-speed added mass (6, 6) [influenced, radiating] at infinite frequency (the
    core's phi = 0 free-surface problem per station) and in the low-frequency limit (at
    ``omega_low``, rad/s): strip integrals with ``weights`` over the station positions ``x`` (motion
    frame). In strip theory the 2-D heave added mass grows like ln(1/omega): the low-frequency
    entries coupling surge, heave and pitch are NaN; sway, roll and yaw have finite limits.
    ``sectional``: the stations' (inf, low) (n_station, 3, 3) [influenced, radiating] when already
    solved (frequency_grid.FrequencyGrids.sectional_limits, on its kept panellings)."""
    from striptheory.hydro import strip

    inf, low = sectional if sectional is not None else sectional_limiting_added_mass(
        [s.contours for s in stations], rho=rho, g=g, omega_low=omega_low, panels=panels)
    zeros = np.zeros_like(inf)
    A_inf, _ = strip.radiation_coefficients(x, inf, zeros, 1.0, 0.0, weights=weights)
    A_low, _ = strip.radiation_coefficients(x, low, zeros, omega_low, 0.0, weights=weights)
    vertical = np.zeros(6, dtype=bool)
    vertical[[0, 2, 4]] = True
    A_low = np.where(vertical[:, None] | vertical[None, :], np.nan, A_low)
    return A_inf, A_low


def sectional_limiting_added_mass(contours, *, rho: float, g: float, omega_low: float, panels=None):
    """Per station (contours: its list, empty when dry) the sectional added mass (n, 3, 3)
    [influenced, radiating] at infinite frequency and at ``omega_low``; identical sections solved once."""
    same = identical_sections(contours)
    wet = [i for i, c in enumerate(contours) if same[i] == i]
    counts = [panels] * len(wet) if panels is not None else None
    results = _core.solve_radiation_grids([list(contours[i]) for i in wet], [np.array([omega_low])] * len(wet), rho, g,
                                          counts, True, True, int(_core.MAX_BODY_PANELS), True)
    inf = np.zeros((len(contours), 3, 3))
    low = np.zeros((len(contours), 3, 3))
    for i, r in zip(wet, results):
        inf[i] = np.asarray(r["added_mass_inf"]).T           # [influenced, radiating]
        low[i] = np.asarray(r["added_mass"])[0].T
    for i in np.flatnonzero(same >= 0):                      # identical sections: the same limits
        inf[i], low[i] = inf[same[i]], low[same[i]]
    return inf, low
