"""Figures from a results file (matplotlib, Agg): ``write_plots(results, folder)`` writes PNGs of

* ``rao_speed<i>``: RAO amplitudes of the six modes against lambda/L, one line per wave direction
  (plot_motions.rao_figure), one figure per speed;
* ``rao_direction<j>``: heave, roll and pitch RAOs against lambda/L, one line per speed;
* ``coefficients``: diagonal added mass and potential damping (sway, heave, roll, pitch) and the
  heave-pitch couplings against the encounter frequency, one line per speed (first wave direction),
  titled in the dataset's [radiating_dof, influenced_dof] order; the viscous roll damping is the
  separate variable viscous_damping (stated in the title, not drawn);
* ``body_plan``: the hull's body plan (plot.body_plan, stations labelled) at the results' draught,
  when the case or hull file named in the results' attributes is found (as written, or relative to
  the results file's folder; a warning says when it is not);
* ``relative_motion``: |relative motion| per unit wave amplitude against lambda/L, one line per
  point (the results' relative_motion, or the kinematic one);
* ``rates``: deck-wetness and slamming rates (per hour) at the points against the sea state, titled
  with the speed, the wave direction and the spectrum;
* ``polar_speed<i>``: significant heave, roll and pitch against the direction the waves come from
  (head seas at the top, starboard to the right) in one sea state; only with two or more wave
  directions.

Default sea states: ``polar_sea`` Hs = L/50 with the peak wavelength equal to L (Tp =
sqrt(2 pi L / g)); ``rate_seas`` Hs = 1..8 m at a steepness Hs/lambda_p = 1/20 (Tp =
sqrt(40 pi Hs / g)), scaled by L/100 for smaller ships. Units as in the results; rotations per
wave slope in RAO figures, degrees in significant values.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
import xarray as xr

from striptheory.errors import InputError
from striptheory.progress import LOGGER
from striptheory.workflow.summary import SeaState, summarise_case


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    plt = _pyplot()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def default_polar_sea(ds: xr.Dataset) -> SeaState:
    """Hs = L/50, peak wavelength L."""
    length, g = float(ds.attrs["length"]), float(ds.attrs.get("g", 9.81))
    return SeaState(length / 50.0, float(np.sqrt(2 * np.pi * length / g)))


def default_rate_seas(ds: xr.Dataset) -> list[SeaState]:
    """Hs = (1..8 m) x L/100 at steepness 1/20."""
    length, g = float(ds.attrs["length"]), float(ds.attrs.get("g", 9.81))
    scale = length / 100.0
    return [SeaState(h * scale, float(np.sqrt(40 * np.pi * h * scale / g))) for h in range(1, 9)]


def rao_by_speed_figure(ds: xr.Dataset, direction_index: int = 0):
    """Heave, roll, pitch |rao| against lambda/L for every speed at one wave direction."""
    plt = _pyplot()
    ratio = ds["wavelength"].values / float(ds.attrs["length"])
    order = np.argsort(ratio)
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), constrained_layout=True)
    for ax, dof, unit in zip(axes, ("heave", "roll", "pitch"), ("m/m", "rad/rad (per slope)", "rad/rad (per slope)")):
        for s, speed in enumerate(ds["speed"].values):
            values = np.abs(ds["rao"].isel(speed=s, wave_direction=direction_index).sel(dof=dof).values)
            ax.plot(ratio[order], values[order], marker=".",
                    label=f"U {speed:.3g} m/s (Fn {float(ds['froude_number'].values[s]):.2f})")
        ax.set(title=dof, xlabel="wavelength / L", ylabel=unit)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    direction = float(ds["wave_direction"].values[direction_index])
    fig.suptitle(f"{ds.attrs.get('hull', '')}: RAOs by speed, wave direction {direction:g} deg")
    return fig


def coefficients_figure(ds: xr.Dataset, direction_index: int = 0):
    """Added mass and potential (radiation) damping against the encounter frequency, one line per
    speed. Panels are titled in the dataset's index order, ``added_mass[radiating_dof,
    influenced_dof]`` (the force in influenced_dof per motion of radiating_dof); the viscous roll
    damping (``viscous_damping``) is a separate variable and not in these curves."""
    plt = _pyplot()
    pairs = [("sway", "sway"), ("heave", "heave"), ("roll", "roll"), ("pitch", "pitch"),
             ("pitch", "heave"), ("heave", "pitch")]      # (radiating, influenced)
    fig, axes = plt.subplots(2, len(pairs), figsize=(3.2 * len(pairs), 6), constrained_layout=True)
    for c, (radiating, influenced) in enumerate(pairs):
        for s, speed in enumerate(ds["speed"].values):
            we = ds["omega_e"].isel(speed=s, wave_direction=direction_index).values
            order = np.argsort(we)
            for r, name in enumerate(("added_mass", "radiation_damping")):
                values = ds[name].isel(speed=s, wave_direction=direction_index).sel(
                    radiating_dof=radiating, influenced_dof=influenced).values
                axes[r, c].plot(we[order], values[order], marker=".", label=f"U {speed:.3g} m/s")
        axes[0, c].set_title(f"added_mass[{radiating}, {influenced}]", fontsize=9)
        axes[1, c].set_title(f"radiation_damping[{radiating}, {influenced}]", fontsize=9)
        axes[1, c].set_xlabel("encounter frequency (rad/s)")
        for r in range(2):
            axes[r, c].grid(True, alpha=0.3)
    axes[0, 0].set_ylabel(ds["added_mass"].attrs.get("units", ""))
    axes[1, 0].set_ylabel("potential damping " + ds["radiation_damping"].attrs.get("units", ""))
    axes[0, 0].legend(fontsize=7)
    viscous = ""
    if "viscous_damping" in ds:
        b44 = np.abs(ds["viscous_damping"].sel(radiating_dof="roll", influenced_dof="roll").values)
        viscous = (f"; viscous roll damping ({ds.attrs.get('roll_damping', 'model')}) is separate "
                   f"(variable viscous_damping, up to {float(b44.max()):.3g} kg m^2/s), not drawn"
                   if np.any(b44 > 0) else "; no viscous roll damping in these results")
    fig.suptitle(f"{ds.attrs.get('hull', '')}: added mass and potential damping [radiating_dof, influenced_dof] "
                 f"= force in influenced per motion of radiating{viscous}", fontsize=9)
    return fig


def case_source(ds: xr.Dataset, results_path: str | Path | None = None) -> Path | None:
    """The case (or hull) file the results name, found as written, else relative to the results
    file's folder (a relative name written by a run in another folder), else beside the results
    file by its name; None when none exists."""
    source = str(ds.attrs.get("case", "") or ds.attrs.get("batch_input", ""))
    if not source:
        return None
    candidates = [Path(source)]
    if results_path is not None:
        folder = Path(results_path).resolve().parent
        candidates += [folder / source, folder / Path(source).name]
    return next((c for c in candidates if c.is_file()), None)


def hull_of(ds: xr.Dataset, results_path: str | Path | None = None):
    """(hull, draught, trim) from the case or hull file the results name (``case_source``), or None."""
    from striptheory.workflow.case import Case
    from striptheory.geometry.hull import Hull

    found = case_source(ds, results_path)
    if found is None:
        return None
    source = str(found)
    try:
        if source.endswith(".toml"):
            case = Case.read(source)
            return case.hull, case.draught, case.trim
        return Hull.read(source), float(ds.attrs["draught"]), float(ds.attrs.get("trim", 0.0))
    except (InputError, KeyError, ValueError):
        return None


def relative_motion_of(ds: xr.Dataset) -> tuple[xr.DataArray, str]:
    """The relative motion per unit wave amplitude at the points: the results' relative_motion, or
    the kinematic one (vertical point displacement minus the incident wave at the point)."""
    if "relative_motion" in ds:
        return ds["relative_motion"], "relative motion"
    if "point_displacement" not in ds:
        raise InputError("results have no points: relative motion needs the case's [[points]]")
    pos = ds["point_position"]
    mu = np.radians(ds["wave_direction"])
    k = ds["wave_number"]
    incident = np.exp(-1j * k * (pos.sel(axis="x") * np.cos(mu) + pos.sel(axis="y") * np.sin(mu)))
    return ds["point_displacement"].sel(axis="z") - incident, "kinematic relative motion"


def relative_motion_figure(ds: xr.Dataset, speed_index: int = 0, direction_index: int = 0):
    """|relative motion| per unit wave amplitude against lambda/L, one line per point (the
    results' relative_motion, or the kinematic one)."""
    plt = _pyplot()
    relative, kind = relative_motion_of(ds)
    ratio = ds["wavelength"].values / float(ds.attrs["length"])
    order = np.argsort(ratio)
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    x = ds["point_position"].sel(axis="x").values
    z = ds["point_position"].sel(axis="z").values
    for p, name in enumerate(ds["point"].values):
        values = np.abs(relative.isel(speed=speed_index, wave_direction=direction_index, point=p)
                        .transpose("omega").values)
        ax.plot(ratio[order], values[order], marker="o",
                label=f"{name} (x {x[p]:.3g} m, z {z[p]:.3g} m from the origin)")
    ax.set(xlabel="wavelength / L", ylabel="|relative motion| per wave amplitude (m/m)",
           title=f"{kind}: U {float(ds['speed'].values[speed_index]):.3g} m/s, "
                 f"wave direction {float(ds['wave_direction'].values[direction_index]):g} deg (180 = head seas)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def rates_figure(ds: xr.Dataset, sea_states: Sequence[SeaState] | None = None, speed_index: int = 0,
                 direction_index: int = 0):
    """Deck-wetness and slamming rates per hour at the points against the sea state (Hs)."""
    plt = _pyplot()
    seas = list(sea_states) if sea_states is not None else default_rate_seas(ds)
    single = ds.isel(speed=[speed_index], wave_direction=[direction_index])
    rows = summarise_case("results", single, seas)
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    hs = [row["hs_m"] for row in rows]
    columns = [c for c in rows[0] if c.endswith("_per_h")]
    for column in columns:
        ax.plot(hs, [row[column] for row in rows], marker="o", label=column.replace("_per_h", ""))
    gammas = sorted({s.gamma for s in seas})
    spectrum = "Bretschneider (JONSWAP gamma 1)" if gammas == [1.0] else \
        "JONSWAP gamma " + ", ".join(f"{g:g}" for g in gammas)
    ax.set(xlabel="significant wave height Hs (m); Tp " + ", ".join(f"{s.tp:.3g}" for s in seas) + " s",
           ylabel="events per hour",
           title=f"rates at U {float(ds['speed'].values[speed_index]):.3g} m/s, wave direction "
                 f"{float(ds['wave_direction'].values[direction_index]):g} deg (180 = head seas), long-crested "
                 f"{spectrum}; {rows[0].get('relative_motion', '')} relative motion")
    ax.title.set_fontsize(8)
    ax.grid(True, alpha=0.3)
    if columns:
        ax.legend(fontsize=8)
    return fig


def polar_data(ds: xr.Dataset, sea: SeaState, speed_index: int = 0) -> dict:
    """{"wave_direction": deg, "sig_heave_m", "sig_roll_deg", "sig_pitch_deg"} for one speed."""
    rows = summarise_case("results", ds.isel(speed=[speed_index]), [sea], points=[])
    rows.sort(key=lambda r: r["wave_direction_deg"])
    return {key: np.array([r[key] for r in rows])
            for key in ("wave_direction_deg", "sig_heave_m", "sig_roll_deg", "sig_pitch_deg")}


def polar_figure(ds: xr.Dataset, sea: SeaState | None = None, speed_index: int = 0):
    """Significant heave, roll and pitch against the direction the waves come from, head seas at
    the top (0 deg), waves from starboard to the right (90), following seas at the bottom; the
    port half mirrors the starboard one (a symmetric ship). Needs two or more wave directions."""
    plt = _pyplot()
    if ds.sizes["wave_direction"] < 2:
        raise InputError("polar_figure: the results have one wave direction; a polar plot needs several")
    sea = sea or default_polar_sea(ds)
    data = polar_data(ds, sea, speed_index)
    # wave_direction is where the waves travel (180 = head): they come from 180 - wave_direction,
    # here in [-180, 180): positive from starboard
    come_from = (180.0 - data["wave_direction_deg"] + 180.0) % 360.0 - 180.0
    one_side = np.all(come_from >= -1e-9) or np.all(come_from <= 1e-9)
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.4), subplot_kw={"projection": "polar"}, constrained_layout=True)
    for ax, key, label in zip(axes, ("sig_heave_m", "sig_roll_deg", "sig_pitch_deg"),
                              ("significant heave (m)", "significant roll (deg)", "significant pitch (deg)")):
        angle, value = come_from, data[key]
        if one_side:     # the other side mirrors it (a symmetric ship); 0 and 180 deg once
            off_axis = (np.abs(angle) > 1e-9) & (np.abs(np.abs(angle) - 180.0) > 1e-9)
            angle, value = np.concatenate([angle, -angle[off_axis]]), np.concatenate([value, value[off_axis]])
        order = np.argsort(angle)
        angle, value = np.append(angle[order], angle[order][0] + 360.0), np.append(value[order], value[order][0])
        ax.plot(np.radians(angle), value, marker="o")
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(-1)
        ax.set_thetagrids([0, 45, 90, 135, 180, 225, 270, 315],
                          ["head", "45", "90 stbd", "135", "following", "135", "90 port", "45"], fontsize=8)
        ax.set_rlabel_position(112.5)
        ax.tick_params(axis="y", labelsize=7)
        ax.set_title(label, fontsize=9)
    fig.suptitle(f"U {float(ds['speed'].values[speed_index]):.3g} m/s, Hs {sea.hs:.3g} m, Tp {sea.tp:.3g} s "
                 "(angle: where the waves come from, head seas at the top)", fontsize=10)
    return fig


def write_plots(results, folder: str | Path, *, stem: str | None = None, polar_sea: SeaState | None = None,
                rate_seas: Sequence[SeaState] | None = None) -> list[Path]:
    """Write every figure that the results allow into ``folder``; returns the PNG paths.
    ``results``: a dataset or a results file."""
    plt = _pyplot()
    path = None
    if not isinstance(results, xr.Dataset):
        from striptheory.workflow.results import read_results

        path = Path(results)
        stem = stem or path.stem
        results = read_results(path)
    ds = results
    stem = stem or str(ds.attrs.get("hull", "results")).replace(" ", "_")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    from striptheory.plots.motions import rao_figure

    written = []
    for s in range(ds.sizes["speed"]):
        written.append(_save(rao_figure(ds, s), folder / f"{stem}_rao_speed{s}.png"))
    for d in range(ds.sizes["wave_direction"]):
        written.append(_save(rao_by_speed_figure(ds, d), folder / f"{stem}_rao_direction{d}.png"))
    written.append(_save(coefficients_figure(ds), folder / f"{stem}_coefficients.png"))
    hull = hull_of(ds, path)
    if hull is None and (ds.attrs.get("case") or ds.attrs.get("batch_input")):
        LOGGER.warning("no body plan: the case file %r named in the results is not found as written nor beside "
                       "the results file", ds.attrs.get("case") or ds.attrs.get("batch_input"))
    if hull is not None:
        from striptheory.plots.body_plan import body_plan

        fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
        body_plan(hull[0], ax=ax, draught=hull[1], trim=hull[2])
        written.append(_save(fig, folder / f"{stem}_body_plan.png"))
    if "point" in ds.dims and ds.sizes["omega"] >= 2:
        written.append(_save(relative_motion_figure(ds), folder / f"{stem}_relative_motion.png"))
        written.append(_save(rates_figure(ds, rate_seas), folder / f"{stem}_rates.png"))
    if ds.sizes["omega"] >= 2 and ds.sizes["wave_direction"] >= 2:   # one heading has no polar plot
        for s in range(ds.sizes["speed"]):
            written.append(_save(polar_figure(ds, polar_sea, s), folder / f"{stem}_polar_speed{s}.png"))
    return written
