"""Relative-motion assembly against seed 003's appendix Table 3 (Ship A, station 2, Fn 0.30, mu 225 deg).

The paper prints, per wavelength, every motion and every wave component at the station. Its
motions are fed in as RAOs and its sway, heave and roll wave components (divided by their motion)
as uniform sectional elevations; what relative.py builds from them - the incident wave at the
point, the absolute motion, the pitch and yaw waves from heave and sway, the sums and the relative
motions - is compared with the paper's own columns. The point: x = 0.446 L, y = +0.010 L (weather
side = port), the position that the paper's incident phases and eq. 7 fix (seeds/tables.md checks).
"""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from striptheory.seakeeping import relative_motion as relative

DATA = Path(__file__).parent / "data" / "seed003" / "table3_station2_shipA_fn030_mu225.csv"
G = 9.81
L = 268.0  # the length the omega_e column fits (265-270 m, seeds/tables.md); results are dimensionless
FN = 0.30
MU = 225.0
X_POINT, Y_POINT = 0.446 * L, 0.010 * L


def _table():
    names = None
    rows = []
    for line in DATA.read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        if names is None:
            names = line.split(",")
            continue
        rows.append([float(v) for v in line.split(",")])
    arr = np.array(rows)
    return {n: arr[:, i] for i, n in enumerate(names)}


T = _table()


def _c(name):
    return T[f"{name}_amp"] * np.exp(1j * np.radians(T[f"{name}_ph"]))


def _inputs():
    k = 2 * np.pi / (T["lambda_over_L"] * L)
    omega = np.sqrt(G * k)
    U = FN * np.sqrt(G * L)
    we = omega - k * U * np.cos(np.radians(MU))
    rao = np.zeros((1, 1, omega.size, 6), dtype=complex)
    rao[0, 0, :, 1], rao[0, 0, :, 2] = _c("sway"), _c("heave")
    rao[0, 0, :, 3], rao[0, 0, :, 4], rao[0, 0, :, 5] = _c("roll"), _c("pitch"), _c("yaw")
    per_amplitude = rao.copy()
    per_amplitude[..., 3:] *= k[None, None, :, None]
    motions = xr.Dataset(
        {"rao": (("speed", "wave_direction", "omega", "dof"), rao),
         "rao_per_amplitude": (("speed", "wave_direction", "omega", "dof"), per_amplitude)},
        coords=dict(speed=[U], wave_direction=[MU], omega=omega, dof=list(relative.DOFS),
                    omega_e=(("speed", "wave_direction", "omega"), we[None, None])),
        attrs={"g": G, "length": L},
    )
    # uniform sections: the paper's wave component of each 2-D mode per unit of its motion
    e_sway = _c("sway_wave") / _c("sway")
    e_heave = _c("heave_wave") / _c("heave")
    e_roll = _c("roll_wave") / (_c("roll") * k)
    d_station = _c("diffraction") * np.exp(1j * k * np.cos(np.radians(MU)) * X_POINT)
    x = np.linspace(-0.5 * L, 0.5 * L, 11)

    def solver(omega_e, wave_number, heading):
        rows = [int(np.argmin(np.abs(we - w))) for w in omega_e]
        rad = np.zeros((len(rows), x.size, 3, 2), dtype=complex)
        dif = np.zeros((len(rows), wave_number.shape[1], x.size, 2), dtype=complex)
        for i, r in enumerate(rows):
            # port; the starboard point is the mirror (sway and roll change sign)
            rad[i, :, :, 0] = [e_sway[r], e_heave[r], e_roll[r]]
            rad[i, :, :, 1] = [-e_sway[r], e_heave[r], -e_roll[r]]
            dif[i, :, :, 0] = d_station[r]
        return {"radiation_elevation": rad, "diffraction_elevation": dif}

    elevations = relative.sectional_elevations(x, solver, [U], [MU], omega, g=G, length=L)
    return motions, elevations, we


def _run(**options):
    motions, elevations, _ = _inputs()
    ds = relative.relative_motion(motions, elevations, {"station 2": (X_POINT, Y_POINT, 0.0)}, **options)
    return ds.isel(speed=0, wave_direction=0, point=0)


def _close(computed, published, rel=0.02, amp=0.004, deg=1.5):
    """Within the table's rounding: 3 decimals on amplitudes that are ratios of 3-decimal numbers."""
    err_amp = np.abs(np.abs(computed) - np.abs(published))
    err_ph = np.abs(np.angle(computed / published, deg=True))
    return (err_amp <= amp + rel * np.abs(published)) & ((err_ph <= deg) | (np.abs(published) < 0.01))


def test_encounter_frequency_column_fits_the_ship_length():
    _, _, we = _inputs()
    assert np.allclose(we, T["omega_e"], atol=0.012)


# The printed incident phase at lambda/L = 0.50 implies (x + y)/L = 0.4505 where the other six rows
# give 0.4555 +- 0.001; the paper's kinematic column at that row follows its own incident phase. That
# row is left out of the comparisons that involve the incident wave (2.8 deg apart there).
ROWS_INCIDENT = T["lambda_over_L"] != 0.50


def test_incident_wave_at_station2_weather_side_matches_table3_phases():
    ds = _run()
    assert np.allclose(np.abs(ds["incident_wave"].values), 1.0)
    ok = _close(ds["incident_wave"].values, _c("incident"), deg=1.2)
    assert ok[ROWS_INCIDENT].all(), np.angle(ds["incident_wave"].values, deg=True) - T["incident_ph"]


def test_absolute_motion_is_heave_minus_x_pitch_plus_y_roll_as_table3():
    ds = _run()
    # x and y are known to 3 digits of L: 0.0005 L of pitch lever is 0.002-0.006 of amplitude here
    assert _close(ds["absolute_motion"].values, _c("absolute"), rel=0.0, amp=0.008, deg=1.0).all()


def test_kinematic_relative_motion_equals_table3_previous_method():
    ds = _run()
    ok = _close(ds["kinematic_relative_motion"].values, _c("previous"), rel=0.0, amp=0.008, deg=1.2)
    assert ok[ROWS_INCIDENT].all()


def test_sway_heave_roll_waves_are_motion_times_sectional_elevation():
    ds = _run()
    for dof, name in (("sway", "sway_wave"), ("heave", "heave_wave"), ("roll", "roll_wave")):
        assert np.allclose(ds["radiation_wave"].sel(dof=dof).values, _c(name), rtol=1e-12)


def test_pitch_wave_from_heave_matches_table3_only_with_the_speed_term_of_the_elevation():
    """Table 3's pitch waves are eta5 (-x + 2U/(i w_e)) zeta_3: the strip-theory U/(i w_e) of
    phi_5 plus the same again from -U d/dx of its explicit -x factor (u_dphi_dx=True). Without
    the U d/dx term (the default) the phase misses by 6-15 degrees."""
    with_term = _run(u_dphi_dx=True)["radiation_wave"].sel(dof="pitch").values
    default = _run()["radiation_wave"].sel(dof="pitch").values
    published = _c("pitch_wave")
    rows = T["lambda_over_L"] >= 0.5  # at 0.23 the amplitudes are 0.002-0.006: rounding dominates
    assert _close(with_term[rows], published[rows], rel=0.03, deg=2.0).all()
    miss = np.abs(np.angle(default[rows] / published[rows], deg=True))
    assert np.all(miss > 5.0), miss


def test_yaw_wave_phase_from_sway_matches_table3_with_the_speed_term():
    """Phases on all rows with |wave| >= 0.03. Magnitudes agree (3 %) except at lambda/L 2.55 and
    0.76, where the printed yaw, sway and yaw-wave entries are mutually inconsistent by 14 % and
    33 % in magnitude for any speed factor with the right phase (a misprint in one of them)."""
    ds = _run(u_dphi_dx=True)
    computed = ds["radiation_wave"].sel(dof="yaw").values
    published = _c("yaw_wave")
    rows = T["lambda_over_L"] >= 0.5
    phase_error = np.abs(np.angle(computed[rows] / published[rows], deg=True))
    assert np.all(phase_error < 3.0), phase_error
    consistent = rows & ~np.isin(T["lambda_over_L"], (2.55, 0.76))
    assert _close(computed[consistent], published[consistent], rel=0.03, deg=3.0).all()


def test_sums_follow_eq8_present_relative_is_absolute_minus_modified():
    ds = _run(u_dphi_dx=True)
    v = {name: ds[name].values for name in ds.data_vars if "dof" not in ds[name].dims}
    assert np.allclose(v["radiated_wave"], ds["radiation_wave"].sum("dof").values)
    assert np.allclose(v["modified_wave"], v["incident_wave"] + v["diffraction_wave"] + v["radiated_wave"])
    assert np.allclose(v["relative_motion"], v["absolute_motion"] - v["modified_wave"])
    # against the paper's own sums on the rows where its components are consistent
    consistent = (T["lambda_over_L"] >= 0.5) & ~np.isin(T["lambda_over_L"], (2.55, 0.76))
    assert _close(v["radiated_wave"][consistent], _c("radiated")[consistent], rel=0.03, deg=3.0).all()
    # the diffraction is the paper's (uniform sections, u_dphi_dx off): incident + diffraction column
    plain = _run()
    ok = _close(plain["incident_plus_diffraction"].values, _c("inc_diff"), rel=0.0, amp=0.006, deg=1.2)
    assert ok[ROWS_INCIDENT].all()


def test_present_relative_motion_matches_table3_from_its_components():
    """Present relative motion built from the paper's modified wave and our absolute motion."""
    ds = _run()
    present = ds["absolute_motion"].values - _c("modified")
    assert _close(present, _c("present"), rel=0.0, amp=0.010, deg=1.0).all()


def test_present_relative_motion_matches_table3_with_the_papers_speed_term_setting():
    """u_dphi_dx="radiation" (the U d/dx term on the radiation potentials, not on the diffraction
    potential) is seed 003's formulation: its present relative motion within 0.02 + 1 % of the
    amplitude on every row whose own columns are consistent (0.76: printed yaw and sway
    inconsistent; 0.50: printed incident phase inconsistent with the other rows)."""
    published = _c("present")
    consistent = ~np.isin(T["lambda_over_L"], (0.76, 0.50))
    paper = _run(u_dphi_dx="radiation")["relative_motion"].values
    error = np.abs(paper - published)
    assert np.all(error[consistent] <= 0.02 + 0.01 * np.abs(published[consistent])), error
    # on these uniform sections the explicit x-factors carry the whole term: "explicit" is the same
    assert np.allclose(_run(u_dphi_dx="explicit")["relative_motion"].values, paper, rtol=1e-12, atol=1e-12)
    # neither the strip-theory elevation nor the consistent one (U d/dx on every potential) does
    for other in (False, True):
        miss = np.abs(_run(u_dphi_dx=other)["relative_motion"].values - published)
        assert np.any(miss[consistent] > 0.02 + 0.01 * np.abs(published[consistent])), miss


def test_table_has_seed003_layout():
    ds = _run(u_dphi_dx=True).expand_dims(speed=1, wave_direction=1, point=1)
    ds.attrs["length"] = L
    ds = ds.assign_coords(point=["station 2"], wave_number=("omega", 2 * np.pi / (T["lambda_over_L"] * L)))
    table = relative.relative_motion_table(ds, "station 2")
    assert list(table.index.get_level_values(0)) == sorted(T["lambda_over_L"], reverse=True)
    assert np.allclose(table[("heave motion", "amplitude")].values, T["heave_amp"])
    assert np.allclose(table[("incident wave", "amplitude")].values, 1.0)
    text = relative.format_relative_motion_table(table)
    assert "present relative motion"[:21] in text and "2.55" in text
