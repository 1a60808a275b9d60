"""to_capytaine / from_capytaine (striptheory.workflow.capytaine): Capytaine's time sign
(exp(-i omega t)), names, index order and wave_direction in radians.

The Capytaine-layout dataset is built by hand from the Capytaine 3.0 Wigley I results in
tests/data/capytaine (raw complex amplitudes in Capytaine's convention, README there), following
Capytaine's documented layout: added_mass (omega, radiating_dof, influenced_dof), forces (omega,
wave_direction, influenced_dof), RAO (omega, wave_direction, radiating_dof), hydrostatic_stiffness
(influenced_dof, radiating_dof), dofs "Surge".."Yaw", wave_direction in radians (pi = head seas)."""

import csv
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import striptheory as st

DATA = Path(__file__).resolve().parent / "data" / "capytaine"
DOFS = ["Surge", "Heave", "Pitch"]
PAIRS = {"Surge": "1", "Heave": "3", "Pitch": "5"}


def _table(name):
    with (DATA / name).open() as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {key: np.array([float(r[key]) for r in rows]) for key in rows[0]}


@pytest.fixture(scope="module")
def capytaine_dataset():
    coef = _table("wigley_fine_zero_speed_coefficients.csv")
    exc = _table("wigley_fine_head_seas_excitation.csv")
    rao = _table("wigley_fine_head_seas_rao.csv")
    omega = coef["omega_rad_s"]
    A = np.zeros((omega.size, 3, 3))
    B = np.zeros_like(A)
    for r, radiating in enumerate(DOFS):
        for i, influenced in enumerate(DOFS):
            key = PAIRS[influenced] + PAIRS[radiating]      # A_ij: force in i per motion of j
            if f"A{key}" in coef:
                A[:, r, i], B[:, r, i] = coef[f"A{key}"], coef[f"B{key}"]
    F = np.stack([exc[f"F{PAIRS[d]}_exc_re"] + 1j * exc[f"F{PAIRS[d]}_exc_im"] for d in DOFS], axis=-1)[:, None, :]
    X = np.stack([rao["surge_amp_3dof"] * np.exp(1j * np.radians(rao["surge_phase_capy_deg_3dof"])),
                  rao["heave_amp_3dof"] * np.exp(1j * np.radians(rao["heave_phase_capy_deg_3dof"])),
                  rao["pitch_amp_rad_per_m_3dof"] * np.exp(1j * np.radians(rao["pitch_phase_capy_deg_3dof"]))],
                 axis=-1)[:, None, :]
    C = np.diag([0.0, 6121.162, 2800.826])
    return xr.Dataset(
        {"added_mass": (("omega", "radiating_dof", "influenced_dof"), A),
         "radiation_damping": (("omega", "radiating_dof", "influenced_dof"), B),
         "excitation_force": (("omega", "wave_direction", "influenced_dof"), F),
         "RAO": (("omega", "wave_direction", "radiating_dof"), X),
         "hydrostatic_stiffness": (("influenced_dof", "radiating_dof"), C)},
        coords={"omega": omega, "wave_direction": [np.pi], "radiating_dof": DOFS, "influenced_dof": DOFS,
                "wavenumber": ("omega", coef["k_rad_m"]), "rho": 1000.0, "g": 9.81, "forward_speed": 0.0},
    )


def test_from_capytaine_conjugates_renames_and_turns_radians_into_head_seas(capytaine_dataset):
    ours = st.from_capytaine(capytaine_dataset)
    assert ours["wave_direction"].values.tolist() == [180.0]
    assert ours["rao_per_amplitude"].dims == ("speed", "wave_direction", "omega", "dof")
    assert ours["added_mass"].dims == ("speed", "wave_direction", "omega", "radiating_dof", "influenced_dof")
    heave_capy = capytaine_dataset["RAO"].sel(radiating_dof="Heave").values[:, 0]
    np.testing.assert_array_equal(ours["rao_per_amplitude"].sel(dof="heave").values[0, 0], np.conj(heave_capy))
    np.testing.assert_array_equal(ours["added_mass"].sel(radiating_dof="pitch", influenced_dof="surge").values[0, 0],
                                  capytaine_dataset["added_mass"].sel(radiating_dof="Pitch", influenced_dof="Surge"))
    assert float(ours["restoring"].sel(radiating_dof="pitch", influenced_dof="pitch")) == 2800.826


def test_converted_long_wave_raos_have_this_projects_phases(capytaine_dataset):
    """lambda/L = 3 in head seas: heave approaches the wave (|RAO| 0.90, lead 0) and pitch per wave slope lags by
    90 deg, as this project's own solve gives (tests/test_export_tables.py: pitch lags 90 deg)."""
    ours = st.from_capytaine(capytaine_dataset).isel(speed=0, wave_direction=0)
    longest = int(np.argmin(ours["omega"].values))
    heave = complex(ours["rao"].sel(dof="heave").values[longest])
    pitch = complex(ours["rao"].sel(dof="pitch").values[longest])
    assert abs(heave) == pytest.approx(1.0, abs=0.15) and abs(np.degrees(np.angle(heave))) < 5
    assert abs(pitch) == pytest.approx(1.0, abs=0.15) and np.degrees(np.angle(pitch)) == pytest.approx(-90, abs=5)


def test_round_trip_back_to_capytaine_reproduces_the_dataset(capytaine_dataset):
    back = st.to_capytaine(st.from_capytaine(capytaine_dataset))
    for name in ("added_mass", "radiation_damping", "excitation_force", "RAO", "hydrostatic_stiffness"):
        expected = capytaine_dataset[name]
        got = back[name].transpose(*expected.dims)
        assert got.dims == expected.dims
        np.testing.assert_allclose(got.values, expected.values, rtol=1e-14, atol=0, err_msg=name)
    np.testing.assert_allclose(back["wave_direction"].values, [np.pi])
    np.testing.assert_allclose(back["period"].values, 2 * np.pi / capytaine_dataset["omega"].values)
    assert back["radiating_dof"].values.tolist() == DOFS


def test_to_capytaine_results_satisfy_capytaines_equation_of_motion():
    """[-w^2 (M + A) - i w (B + B_viscous) + C] X = F with Capytaine's exp(-i w t) and index order
    (sum over radiating_dof), at zero and forward speed, oblique waves, viscous roll damping on."""
    from striptheory.geometry.hull import Hull
    from striptheory.geometry.hydrostatics import MassProperties

    hull = Hull.wigley(3, n_stations=21, n_waterlines=21)
    T = 0.1875
    hs = hull.hydrostatics(T, rho=1000.0)
    mass = MassProperties.from_radii(hs.displacement, (hs.lcb, 0.0, 0.12), 0.12, 0.75, 0.75)
    case = st.Case(hull=hull, draught=T, mass=mass, speeds=[0.0, 1.0], wave_directions=[180.0, 135.0],
                   omega=[4.0, 5.5, 7.0], rho=1000.0)
    capy = st.to_capytaine(st.solve(case, method="exact"))
    assert capy["wave_direction"].values == pytest.approx(np.radians([180.0, 135.0]))
    assert capy["added_mass"].dims == ("forward_speed", "omega", "wave_direction", "radiating_dof", "influenced_dof")
    w = capy["encounter_omega"]
    M = capy["inertia_matrix"].rename(influenced_dof="i", radiating_dof="r")
    C = capy["hydrostatic_stiffness"].rename(influenced_dof="i", radiating_dof="r")
    A, B, Bv = (capy[n].rename(influenced_dof="i", radiating_dof="r") for n in ("added_mass", "radiation_damping",
                                                                                 "viscous_damping"))
    assert float(abs(Bv).max()) > 0
    H = -w**2 * (M + A) - 1j * w * (B + Bv) + C
    X = capy["RAO"].rename(radiating_dof="r")
    F = capy["excitation_force"].rename(influenced_dof="i")
    residual = (H * X).sum("r") - F
    assert float(abs(residual).max()) < 1e-8 * float(abs(F).max())
