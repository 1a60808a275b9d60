"""Export a results dataset for the tools users feed next.

WAMIT numeric output files (zero speed only; WAMIT is a zero-speed code), in WAMIT's
normalisation with the length scale L = ``ulen`` (m, WAMIT's ULEN; 1 by default, as in WAMIT):

    .1    PER  I  J  Abar_ij  Bbar_ij      Abar = A_ij / (rho L^k),  Bbar = B_ij / (rho omega L^k)
    .3    PER  BETA  I  |X|  phase  Re  Im     Xbar_i = X_i / (rho g A L^m)
    .4    PER  BETA  I  |xi|  phase  Re  Im    xibar_i = xi_i / (A / L^n)     (RAOs)
    .hst  I  J  Cbar_ij                    Cbar = C_ij / (rho g L^k')

with k = 3, 4, 5 for zero, one, two rotational indices, m = 2 for forces and 3 for moments,
n = 0 for translations and 1 for rotations, k' = 2, 3, 4 for zero, one, two rotational indices;
A the wave amplitude (the dataset is per unit amplitude). PER is the wave period 2 pi/omega (s),
BETA the wave heading (deg), phase in degrees. A_ij is the force in mode i due to the motion in
mode j (our added_mass[radiating=j, influenced=i]). WAMIT's time factor is exp(+i omega t) and its
heading BETA is the direction the waves travel, counter-clockwise from +x: both are the
dataset's own conventions (docs/conventions.md), so no conjugation or heading change is needed.
Modes are about the dataset's reference point (its ``reference_point`` attribute: the calm
waterplane above G), right-handed (roll starboard down, pitch bow down, yaw bow to port), as in
WAMIT. The restoring written to .hst is the dataset's ``restoring`` (hydrostatic plus the
gravity terms of the body's mass about that point). ``write_wamit`` also writes
``<stem>.conventions.txt`` stating all this, rho, g and ULEN.

RAO table (``write_rao_table``), OrcaFlex style: per speed, wave direction and wave period, the
amplitude and phase of each mode's displacement RAO; translations in m/m, rotations in deg/m (per
wave amplitude, not per slope); phase as a LAG in degrees, in (-180, 180]: the motion
x(t) = A |RAO| cos(omega_e t - lag) for a wave crest at the RAO origin at t = 0 (the dataset's
lead with its sign changed); wave direction as in the dataset (the direction the waves travel,
measured anticlockwise from the vessel's +x seen from above: 180 head seas, 90 waves travelling to
port). The convention lines, the speeds and the RAO origin's hull-frame coordinates are written
as a '#' header; ``per_speed=True`` writes one table per speed.

``write_variable_csv`` writes any variable of the dataset as a long CSV table: one column per
dimension coordinate, then the value, or for complex values re, im, abs and phase_deg (lead).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Sequence

import numpy as np
import xarray as xr

from striptheory.errors import InputError
from striptheory.geometry.formats import read_text

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
ROTATIONAL = np.array([False, False, False, True, True, True])
#: Global attributes every results file must carry to be exported (its conventions).
CONVENTION_ATTRS = ("time_factor", "phase", "reference_point", "dofs", "wave_direction",
                    "rao_units", "rho", "g", "length")


def missing_conventions(ds: xr.Dataset) -> list[str]:
    """Names of the convention attributes (CONVENTION_ATTRS) that ``ds`` lacks."""
    return [name for name in CONVENTION_ATTRS if name not in ds.attrs]


def _check(ds: xr.Dataset, needed: Sequence[str] = ()) -> None:
    missing = missing_conventions(ds)
    if missing:
        raise InputError(f"results dataset lacks the convention attribute(s) {missing}; "
                         "expected a dataset from striptheory.solve / read_results")
    absent = [name for name in needed if name not in ds.variables]
    if absent:
        raise InputError(f"results dataset lacks the variable(s) {absent} needed for this export")


def wamit_exponents() -> dict[str, np.ndarray]:
    """The exponents of L in WAMIT's normalisation: "radiation" k_ij (6x6), "force" m_i,
    "rao" n_i, "restoring" k'_ij."""
    rot = ROTATIONAL.astype(int)
    both = rot[:, None] + rot[None, :]
    return {"radiation": 3 + both, "force": 2 + rot, "rao": rot.copy(), "restoring": 2 + both}


def zero_speed(ds: xr.Dataset) -> xr.Dataset:
    """The dataset at speed 0 (InputError if it has none)."""
    speeds = np.asarray(ds["speed"].values, dtype=float)
    zero = np.flatnonzero(np.abs(speeds) < 1e-12)
    if zero.size == 0:
        raise InputError(f"WAMIT export is for zero speed; the results have speeds {speeds.tolist()} m/s: "
                         "solve the case with speed 0 too")
    return ds.isel(speed=int(zero[0]))


def _fmt(value: float) -> str:
    text = f"{value:13.6E}"
    # a value that rounds to zero is written +0 (not "-0.000000E+00", which readers misparse or flag)
    return f" {0.0:13.6E}" if float(text) == 0.0 else f" {text}"


def write_wamit(ds: xr.Dataset, stem: str | Path, *, ulen: float = 1.0) -> list[Path]:
    """Write ``stem``.1, .3, .4, .hst and .conventions.txt from the zero-speed results."""
    _check(ds, ("added_mass", "radiation_damping", "excitation_force", "rao_per_amplitude", "restoring"))
    if not (isinstance(ulen, (int, float)) and math.isfinite(ulen) and ulen > 0):
        raise InputError(f"ulen = {ulen!r}: expected WAMIT's length scale in m, > 0")
    z = zero_speed(ds)
    rho, g, L = float(ds.attrs["rho"]), float(ds.attrs["g"]), float(ulen)
    exps = wamit_exponents()
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    omega = z["omega"].values
    period = 2.0 * np.pi / omega
    order = np.argsort(period)[::-1]  # WAMIT lists periods from the longest
    # (omega, influenced i, radiating j): WAMIT's A_ij is the force in i due to motion j; at zero
    # speed the encounter frequency is omega for every direction, so the first one serves
    A, B = (z[name].isel(wave_direction=0).transpose("omega", "influenced_dof", "radiating_dof").values
            for name in ("added_mass", "radiation_damping"))
    lines = []
    # WAMIT's limiting rows first: PER = -1 the zero frequency, PER = 0 the infinite frequency,
    # added mass only (strip theory's zero-frequency heave and pitch diverge: no row for those)
    for per, name in ((-1.0, "added_mass_zero_frequency"), (0.0, "added_mass_infinite_frequency")):
        if name in ds:
            limit = ds[name].transpose("influenced_dof", "radiating_dof").values
            lines += [f"{_fmt(per)}{i + 1:6d}{j + 1:6d}{_fmt(limit[i, j] / (rho * L ** exps['radiation'][i, j]))}"
                      for i in range(6) for j in range(6) if np.isfinite(limit[i, j])]
    for w in order:
        for i in range(6):
            for j in range(6):
                a = A[w, i, j] / (rho * L ** exps["radiation"][i, j])
                b = B[w, i, j] / (rho * omega[w] * L ** exps["radiation"][i, j])
                lines.append(f"{_fmt(period[w])}{i + 1:6d}{j + 1:6d}{_fmt(a)}{_fmt(b)}")
    paths = [stem.with_suffix(".1")]
    paths[0].write_text("\n".join(lines) + "\n")

    def complex_file(suffix, values, scale):
        out = []
        for w in order:
            for d, beta in enumerate(z["wave_direction"].values):
                for i in range(6):
                    x = values[d, w, i] / scale(w, i)
                    out.append(f"{_fmt(period[w])}{_fmt(float(beta))}{i + 1:6d}{_fmt(abs(x))}"
                               f"{_fmt(math.degrees(np.angle(x)))}{_fmt(x.real)}{_fmt(x.imag)}")
        path = stem.with_suffix(suffix)
        path.write_text("\n".join(out) + "\n")
        return path

    X = z["excitation_force"].transpose("wave_direction", "omega", "dof").values
    paths.append(complex_file(".3", X, lambda w, i: rho * g * L ** exps["force"][i]))
    xi = z["rao_per_amplitude"].transpose("wave_direction", "omega", "dof").values
    paths.append(complex_file(".4", xi, lambda w, i: 1.0 / L ** exps["rao"][i]))
    C = ds["restoring"].transpose("influenced_dof", "radiating_dof").values
    hst = [f"{i + 1:6d}{j + 1:6d}{_fmt(C[i, j] / (rho * g * L ** exps['restoring'][i, j]))}"
           for i in range(6) for j in range(6)]
    paths.append(stem.with_suffix(".hst"))
    paths[-1].write_text("\n".join(hst) + "\n")
    if "viscous_damping" in z:
        visc = z["viscous_damping"].isel(wave_direction=0).transpose("omega", "influenced_dof", "radiating_dof").values
        rows = ["period_s,i,j,viscous_damping"] + [f"{float(period[w])!r},{i + 1},{j + 1},{float(visc[w, i, j])!r}"
                                                   for w in order for i in range(6) for j in range(6) if visc[w, i, j]]
        paths.append(stem.parent / f"{stem.name}.viscous.csv")
        paths[-1].write_text("\n".join(rows) + "\n")
    notes = stem.parent / f"{stem.name}.conventions.txt"
    notes.write_text("\n".join([
        f"WAMIT-format files {stem.name}.1/.3/.4/.hst written by striptheory.workflow.export (strip theory, zero speed).",
        f"ULEN = {L!r} m, RHO = {rho!r} kg/m^3, GRAV = {g!r} m/s^2; wave amplitude A = 1 m.",
        "Normalisation: A/(rho L^k), B/(rho omega L^k) (k = 3, 4, 5); X/(rho g A L^m) (m = 2, 3);",
        "RAO xi/(A/L^n) (n = 0, 1); C/(rho g L^k) (k = 2, 3, 4). PER = wave period (s).",
        "Time factor exp(+i omega t); phases (deg) lead the incident wave crest at the origin.",
        "BETA (deg): direction the waves travel, counter-clockwise from +x (180 head seas).",
        f"Origin of the modes: {ds.attrs.get('reference_point', '')}; hull frame position "
        f"{np.asarray(ds.attrs.get('reference_point_hull_frame', [np.nan] * 3)).tolist()} m.",
        f"Modes: {ds.attrs.get('dofs', '')}. A_ij = force in i due to motion in j.",
        "hst: the restoring of the results (hydrostatic and gravity about the origin).",
        ".1: B is the potential-flow radiation damping only. The viscous (equivalent linear) roll damping of the",
        f"solve is in {stem.name}.viscous.csv (dimensional: N m s/rad, per period): add it once, e.g. in a",
        "time-domain tool, and not again. PER = 0 rows: added mass at infinite frequency; PER = -1 rows: the",
        "zero-frequency limit, given for sway, roll and yaw only (strip theory's 2-D heave added mass grows like",
        "ln(1/omega), so the heave, pitch and surge couplings have no finite limit).",
        "",
    ]))
    paths.append(notes)
    return paths


def _numbers(path: Path, columns: int, limiting: int | None = None) -> np.ndarray:
    """The numeric rows of a WAMIT file, ``columns`` fields each; rows of ``limiting`` fields (the
    .1 file's PER = 0 and -1 rows, added mass only) are padded with NaN."""
    rows = []
    for number, line in enumerate(read_text(path, "WAMIT file").splitlines(), start=1):
        if not line.strip():
            continue
        fields = line.split()
        if limiting is not None and len(fields) == limiting:
            fields = fields + ["nan"] * (columns - limiting)
        if len(fields) != columns:
            raise InputError(f"{path}:{number}: {len(fields)} fields; expected {columns} in a WAMIT file")
        try:
            rows.append([float(f) for f in fields])
        except ValueError:
            raise InputError(f"{path}:{number}: {line.strip()[:60]!r} is not numeric") from None
    if not rows:
        raise InputError(f"{path}: no data")
    return np.array(rows)


def read_wamit_1(path) -> dict:
    """Read a WAMIT .1 file: {"period": (n,), "added_mass": (n, 6, 6), "damping": (n, 6, 6)},
    normalised as in the file, [i, j] = force in i due to motion j, periods as listed, and the
    limiting rows: "added_mass_infinite_frequency" (PER = 0) and "added_mass_zero_frequency"
    (PER = -1; NaN where the file has no entry) when present."""
    data = _numbers(path, 5, limiting=4)
    limits = {}
    for per, name in ((0.0, "added_mass_infinite_frequency"), (-1.0, "added_mass_zero_frequency")):
        rows = data[data[:, 0] == per]
        if rows.size:
            A = np.full((6, 6), np.nan)
            A[rows[:, 1].astype(int) - 1, rows[:, 2].astype(int) - 1] = rows[:, 3]
            limits[name] = A
    data = data[data[:, 0] > 0]
    periods = list(dict.fromkeys(data[:, 0].tolist()))
    A = np.zeros((len(periods), 6, 6))
    B = np.zeros_like(A)
    index = {p: n for n, p in enumerate(periods)}
    for per, i, j, a, b in data:
        A[index[per], int(i) - 1, int(j) - 1] = a
        B[index[per], int(i) - 1, int(j) - 1] = b
    return {"period": np.array(periods), "added_mass": A, "damping": B, **limits}


def read_wamit_3(path) -> dict:
    """Read a WAMIT .3 (or .4) file: {"period": (n,), "beta": (m,), "value": (n, m, 6) complex}
    built from the Re and Im columns, and "modulus", "phase_deg" as in the file."""
    data = _numbers(path, 7)
    periods = list(dict.fromkeys(data[:, 0].tolist()))
    betas = list(dict.fromkeys(data[:, 1].tolist()))
    value = np.zeros((len(periods), len(betas), 6), dtype=complex)
    modulus = np.zeros(value.shape)
    phase = np.zeros(value.shape)
    for per, beta, i, mod, pha, re, im in data:
        at = (periods.index(per), betas.index(beta), int(i) - 1)
        value[at] = re + 1j * im
        modulus[at], phase[at] = mod, pha
    return {"period": np.array(periods), "beta": np.array(betas), "value": value,
            "modulus": modulus, "phase_deg": phase}


def read_wamit_hst(path) -> np.ndarray:
    """Read a WAMIT .hst file: the normalised 6 x 6 restoring matrix [i, j]."""
    data = _numbers(path, 3)
    C = np.zeros((6, 6))
    for i, j, c in data:
        C[int(i) - 1, int(j) - 1] = c
    return C


# ---------------------------------------------------------------------------------------------
# RAO table and CSV
# ---------------------------------------------------------------------------------------------

RAO_TABLE_CONVENTION = [
    "RAO table (OrcaFlex style) written by striptheory.workflow.export",
    "displacement RAOs per unit wave amplitude: surge, sway, heave in m/m; roll, pitch, yaw in deg/m",
    "phase: lag in deg, (-180, 180]: x(t) = A |RAO| cos(omega_e t - lag), wave crest at the RAO origin at t = 0",
    "wave direction (deg): direction the waves travel, anticlockwise from vessel +x seen from above; 180 head seas, 90 waves travelling to port",
    "axes: x forward, y port, z up; roll starboard down +, pitch bow down +, yaw bow to port +",
]


def rao_table(ds: xr.Dataset) -> tuple[list[str], list[list[float]]]:
    """Header and rows of the RAO table (module docstring): speed (m/s), wave direction (deg),
    period (s), omega (rad/s), then amplitude and phase lag of the six modes."""
    _check(ds, ("rao_per_amplitude",))
    eta = ds["rao_per_amplitude"].transpose("speed", "wave_direction", "omega", "dof").values.copy()
    eta[..., ROTATIONAL] *= 180.0 / np.pi
    header = ["speed_m_s", "wave_direction_deg", "period_s", "omega_rad_s"]
    for dof, rot in zip(DOFS, ROTATIONAL):
        header += [f"{dof}_amplitude_{'deg_per_m' if rot else 'm_per_m'}", f"{dof}_phase_lag_deg"]
    rows = []
    omega = ds["omega"].values
    for s, speed in enumerate(ds["speed"].values):
        for d, direction in enumerate(ds["wave_direction"].values):
            for w in np.argsort(-omega):
                row = [float(speed), float(direction), float(2 * np.pi / omega[w]), float(omega[w])]
                for i in range(6):
                    lag = -math.degrees(np.angle(eta[s, d, w, i]))
                    row += [float(abs(eta[s, d, w, i])), 180.0 if lag == -180.0 else lag]
                rows.append(row)
    return header, rows


def rao_origin_lines(ds: xr.Dataset) -> list[str]:
    """The RAO origin stated for the table's header: the motion-frame origin's hull-frame
    coordinates (x from the AP, y to port, z above the base, m) and its definition."""
    origin = np.asarray(ds.attrs.get("reference_point_hull_frame", [np.nan] * 3), dtype=float).reshape(-1)
    x, y, z = (float(v) for v in (list(origin) + [np.nan] * 3)[:3])
    return [f"RAO origin (hull frame: x from AP forward, y to port, z above base): x = {x:.4f} m, y = {y:.4f} m, "
            f"z = {z:.4f} m",
            f"RAO origin definition: {ds.attrs.get('reference_point', '')}"]


def write_rao_table(ds: xr.Dataset, path: str | Path, *, per_speed: bool = False) -> Path | list[Path]:
    """Write the RAO table as CSV with the convention and the RAO origin's coordinates as '#'
    lines first; one table with a speed column, or with ``per_speed`` one file per speed
    (``<stem>_speed<i>.csv``, its speed in the header too). Returns the path (or the paths)."""
    path = Path(path)
    if per_speed:
        return [write_rao_table(ds.isel(speed=[s]), path.with_name(f"{path.stem}_speed{s}{path.suffix or '.csv'}"))
                for s in range(ds.sizes["speed"])]
    header, rows = rao_table(ds)
    speeds = ", ".join(f"{float(u):.6g}" for u in ds["speed"].values)
    with open(path, "w", newline="") as handle:
        for line in RAO_TABLE_CONVENTION + [f"hull: {ds.attrs.get('hull', '')}; speeds (m/s): {speeds}"] + \
                rao_origin_lines(ds):
            handle.write(f"# {line}\n")
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows([[repr(v) for v in row] for row in rows])
    return path


def read_rao_table(path: str | Path) -> tuple[list[str], np.ndarray]:
    """Header and numeric rows of a table written by ``write_rao_table``."""
    lines = [l for l in read_text(path, "RAO table").splitlines() if l and not l.startswith("#")]
    reader = list(csv.reader(lines))
    return reader[0], np.array([[float(v) for v in row] for row in reader[1:]])


def write_variable_csv(ds: xr.Dataset, name: str, path: str | Path) -> Path:
    """Write variable ``name`` of ``ds`` as a long CSV table (module docstring); its units and the
    dataset's conventions go in '#' lines first."""
    if name not in ds.variables:
        raise InputError(f"variable {name!r} is not in the results; expected one of {sorted(ds.data_vars)}")
    da = ds[name]
    path = Path(path)
    complex_values = np.iscomplexobj(da.values)
    header = list(da.dims) + (["re", "im", "abs", "phase_deg"] if complex_values else ["value"])
    coords = [ds[d].values if d in ds.coords else np.arange(da.sizes[d]) for d in da.dims]
    grids = np.meshgrid(*coords, indexing="ij") if da.dims else []
    values = da.values.ravel()
    with open(path, "w", newline="") as handle:
        handle.write(f"# {name}: units {da.attrs.get('units', '')}\n")
        for key in CONVENTION_ATTRS:
            if key in ds.attrs:
                handle.write(f"# {key}: {ds.attrs[key]}\n")
        writer = csv.writer(handle)
        writer.writerow(header)
        flat = [g.ravel() for g in grids]
        for n, v in enumerate(values):
            row = [str(c[n]) if isinstance(c[n], str) else repr(c[n].item() if hasattr(c[n], "item") else c[n])
                   for c in flat]
            if complex_values:
                row += [repr(float(v.real)), repr(float(v.imag)), repr(float(abs(v))),
                        repr(math.degrees(np.angle(v)))]
            else:
                row += [repr(float(v))]
            writer.writerow(row)
    return path
