"""Results in Capytaine's layout and back: ``to_capytaine(ds)``, ``from_capytaine(ds)``.

Capytaine (capytaine.results.assemble_dataset, capytaine.post_pro.rao) and this project differ in:

- the time factor: Capytaine writes x(t) = Re{X exp(-i omega t)}, we write Re{X exp(+i omega_e t)};
  the same real motion has X_capytaine = conj(X_ours) (complex variables are conjugated; the real
  added mass and damping are the same);
- names: ``RAO`` (per wave amplitude: m/m, rad/m) is our ``rao_per_amplitude``;
  ``hydrostatic_stiffness`` our ``restoring``; ``Froude_Krylov_force`` our ``froude_krylov_force``;
  ``encounter_omega`` our ``omega_e``; ``forward_speed`` our ``speed``; dofs ``Surge`` .. ``Yaw``
  ours ``surge`` .. ``yaw``;
- index order: Capytaine's added_mass and radiation_damping are (omega, radiating_dof,
  influenced_dof), ours are the same per (speed, wave_direction); its forces (omega,
  wave_direction, influenced_dof), ours (speed, wave_direction, omega, dof); its
  hydrostatic_stiffness and inertia_matrix (influenced_dof, radiating_dof);
- wave_direction: Capytaine's is in radians (the direction the waves travel, 0 = towards +x);
  ours is the same direction in degrees (180 = head seas = pi).

The axes agree (x forward, y to port, z up; rotations right-handed, so pitch is bow down in both)
and both phases refer to the wave crest at the origin; rotations and moments are about our
reference point (the calm waterplane above G), which is the Capytaine ``rotation_center`` the
dataset states. At zero speed the radiation coefficients are the same for every wave direction and
the Capytaine dataset holds them once, without wave_direction; with forward speed they depend on
the encounter frequency and keep that dimension. A single speed becomes the scalar coordinate
``forward_speed``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from striptheory.errors import InputError

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
CAPYTAINE_DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
#: our name -> Capytaine's name, for the variables that travel
VARIABLES = {
    "added_mass": "added_mass",
    "radiation_damping": "radiation_damping",
    "excitation_force": "excitation_force",
    "froude_krylov_force": "Froude_Krylov_force",
    "diffraction_force": "diffraction_force",
    "rao_per_amplitude": "RAO",
    "restoring": "hydrostatic_stiffness",
    "inertia_matrix": "inertia_matrix",
    "viscous_damping": "viscous_damping",
}
RADIATION = ("added_mass", "radiation_damping", "viscous_damping")
CAPYTAINE_CONVENTIONS = {
    "time_convention": "exp(-i omega t): x(t) = Re{X exp(-i omega t)} (Capytaine's); striptheory's X is conj(X)",
    "wave_direction_units": "rad: direction the waves travel, 0 = towards +x, pi = head seas",
    "dofs": "Surge, Sway, Heave, Roll (about +x), Pitch (about +y: bow down), Yaw (about +z)",
    "RAO_units": "m/m (translations), rad/m (rotations) per wave amplitude",
}


def _rename_dofs(da: xr.DataArray, mapping: dict) -> xr.DataArray:
    for dim in ("dof", "radiating_dof", "influenced_dof"):
        if dim in da.dims:
            da = da.assign_coords({dim: [mapping[str(v)] for v in da[dim].values]})
    return da


def to_capytaine(ds: xr.Dataset) -> xr.Dataset:
    """A striptheory results dataset (``solve`` / ``read_results``) in Capytaine's layout
    (module docstring): conjugated complex amplitudes, Capytaine's names and index order,
    wave_direction in radians, ``period``/``wavelength``/``wavenumber`` coordinates of omega.

    Parameters
    ----------
    ds : xarray.Dataset
        Results with at least ``added_mass``, ``radiation_damping`` and ``excitation_force``.

    Returns
    -------
    xarray.Dataset
        dims omega, wave_direction (rad), radiating_dof, influenced_dof (and forward_speed with
        several speeds); attrs state Capytaine's conventions and the rotation centre.
    """
    missing = [name for name in ("added_mass", "radiation_damping", "excitation_force") if name not in ds]
    if missing:
        raise InputError(f"to_capytaine: the dataset lacks {missing}; expected a striptheory.solve dataset")
    speeds = np.asarray(ds["speed"].values, dtype=float)
    out = xr.Dataset()
    for ours, theirs in VARIABLES.items():
        if ours not in ds:
            continue
        da = ds[ours].reset_coords(drop=True)
        if np.iscomplexobj(da.values):
            da = da.copy(data=np.conj(da.values))
        if ours in RADIATION and np.all(speeds == 0.0) and "wave_direction" in da.dims:
            da = da.isel(wave_direction=0, drop=True)   # the same for every direction at zero speed
        if "dof" in da.dims:
            da = da.rename({"dof": "radiating_dof" if ours == "rao_per_amplitude" else "influenced_dof"})
        da = _rename_dofs(da, dict(zip(DOFS, CAPYTAINE_DOFS)))
        if ours in ("restoring", "inertia_matrix"):
            da = da.transpose("influenced_dof", "radiating_dof")
        else:
            order = [d for d in ("speed", "omega", "wave_direction", "radiating_dof", "influenced_dof") if d in da.dims]
            da = da.transpose(*order)
        da.attrs = {k: v for k, v in da.attrs.items() if k in ("units", "long_name")}
        out[theirs] = da
    if "omega_e" in ds.coords:
        out = out.assign_coords(encounter_omega=ds["omega_e"].transpose(
            *[d for d in ("speed", "omega", "wave_direction") if d in ds["omega_e"].dims]))
    out = out.rename({"speed": "forward_speed"}) if "speed" in out.dims else out
    if "forward_speed" in out.dims and out.sizes["forward_speed"] == 1:
        out = out.squeeze("forward_speed")
    elif "forward_speed" not in out.coords:
        out = out.assign_coords(forward_speed=float(speeds[0]))
    omega = np.asarray(ds["omega"].values, dtype=float)
    g = float(ds.attrs.get("g", 9.81))
    k = np.asarray(ds["wave_number"].values, dtype=float) if "wave_number" in ds.coords else omega**2 / g
    out = out.assign_coords(
        omega=("omega", omega, {"units": "rad/s"}),
        wave_direction=("wave_direction", np.radians(np.asarray(ds["wave_direction"].values, dtype=float)),
                        {"units": "rad", "long_name": "direction the waves travel, 0 = towards +x"}),
        period=("omega", 2 * np.pi / omega, {"units": "s"}),
        wavenumber=("omega", k, {"units": "rad/m"}),
        wavelength=("omega", 2 * np.pi / k, {"units": "m"}),
        rho=float(ds.attrs.get("rho", 1025.0)), g=g, water_depth=np.inf,
    )
    out.attrs = {**CAPYTAINE_CONVENTIONS,
                 "rotation_center": np.asarray(ds.attrs.get("reference_point_hull_frame", [np.nan] * 3), dtype=float),
                 "rotation_center_frame": "striptheory hull frame (x from AP, z above base); the modes are about "
                                          "the calm waterplane above G",
                 "source": f"striptheory results of {ds.attrs.get('hull', 'hull')} (strip theory)"}
    return out


def from_capytaine(ds: xr.Dataset) -> xr.Dataset:
    """A dataset in Capytaine's layout (``assemble_dataset`` with ``RAO`` and
    ``hydrostatic_stiffness`` added, or ``to_capytaine``'s) in this project's conventions: complex
    amplitudes conjugated to exp(+i omega t), names and dims as ``solve`` writes them (speed,
    wave_direction in degrees, omega, dof / radiating_dof, influenced_dof), radiation coefficients
    broadcast over the wave directions, and ``rao`` per wave slope where ``RAO`` is given.

    Parameters
    ----------
    ds : xarray.Dataset
        Capytaine's variables (any of added_mass, radiation_damping, excitation_force,
        Froude_Krylov_force, diffraction_force, RAO, hydrostatic_stiffness, inertia_matrix), dofs
        named Surge .. Yaw, wave_direction in radians.

    Returns
    -------
    xarray.Dataset
        The variables under our names (``VARIABLES``), with our conventions in attrs.
    """
    from striptheory.hydro.motions import CONVENTIONS

    for dim in ("radiating_dof", "influenced_dof"):
        if dim in ds.coords:
            unknown = sorted(set(map(str, ds[dim].values)) - set(CAPYTAINE_DOFS))
            if unknown:
                raise InputError(f"from_capytaine: {dim} {unknown} are not rigid-body dofs; expected some of "
                                 f"{list(CAPYTAINE_DOFS)}")
    if "wave_direction" not in ds.coords:
        raise InputError("from_capytaine: the dataset has no wave_direction coordinate (radians)")
    if "omega" not in ds.dims:
        raise InputError(f"from_capytaine: the dataset's frequency dimension must be omega (rad/s); it has "
                         f"dims {sorted(ds.dims)} (Capytaine: assemble_dataset over omega)")
    to_ours = {c: o for c, o in zip(CAPYTAINE_DOFS, DOFS)}
    directions = np.degrees(np.asarray(np.atleast_1d(ds["wave_direction"].values), dtype=float))
    source = ds if "wave_direction" in ds.dims else ds.expand_dims("wave_direction")
    speed = source["forward_speed"] if "forward_speed" in source.coords else xr.DataArray(0.0)
    if "forward_speed" not in source.dims:
        source = source.drop_vars("forward_speed", errors="ignore").expand_dims(forward_speed=np.atleast_1d(speed.values))
    source = source.rename({"forward_speed": "speed"}).assign_coords(wave_direction=directions)
    out = xr.Dataset()
    for ours, theirs in VARIABLES.items():
        if theirs not in source:
            continue
        da = source[theirs]
        if np.iscomplexobj(da.values):
            da = da.copy(data=np.conj(da.values))
        if theirs == "RAO":
            da = da.rename({"radiating_dof": "dof"})
        elif "influenced_dof" in da.dims and "radiating_dof" not in da.dims:
            da = da.rename({"influenced_dof": "dof"})
        for dim in ("dof", "radiating_dof", "influenced_dof"):
            if dim in da.dims:
                da = da.assign_coords({dim: [to_ours[str(v)] for v in da[dim].values]})
        if ours in ("restoring", "inertia_matrix"):
            for dim in ("speed", "wave_direction", "omega"):
                if dim in da.dims:
                    da = da.isel({dim: 0}, drop=True)
            da = da.transpose("radiating_dof", "influenced_dof")
        else:
            if "wave_direction" not in da.dims:
                da = da.expand_dims(wave_direction=directions)
            order = ["speed", "wave_direction", "omega"] + [d for d in ("dof", "radiating_dof", "influenced_dof")
                                                            if d in da.dims]
            da = da.transpose(*order)
        out[ours] = da.drop_vars([c for c in da.coords if c not in da.dims], errors="ignore")
    omega = np.asarray(out["omega"].values, dtype=float)
    g = float(ds["g"].values) if "g" in ds.coords else float(ds.attrs.get("g", 9.81))
    k = np.asarray(ds["wavenumber"].values, dtype=float) if "wavenumber" in ds.coords else omega**2 / g
    out = out.assign_coords(wave_number=("omega", k, {"units": "rad/m"}),
                            wavelength=("omega", 2 * np.pi / k, {"units": "m"}),
                            period=("omega", 2 * np.pi / omega, {"units": "s"}))
    out["speed"].attrs["units"] = "m/s"
    out["wave_direction"].attrs["units"] = "deg"
    if "rao_per_amplitude" in out:
        rao = out["rao_per_amplitude"].copy()
        rotation = rao["dof"].isin(["roll", "pitch", "yaw"])
        out["rao"] = xr.where(rotation, rao / out["wave_number"], rao).transpose(*rao.dims)
    out.attrs = {**CONVENTIONS, "rho": float(ds["rho"].values) if "rho" in ds.coords else float(ds.attrs.get("rho", 1025.0)),
                 "g": g, "source": "converted from a Capytaine dataset (striptheory.from_capytaine)"}
    if "rotation_center" in ds.attrs:
        out.attrs["reference_point_hull_frame"] = np.asarray(ds.attrs["rotation_center"], dtype=float)
    return out
