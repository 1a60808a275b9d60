"""WAMIT export: files read back equal the dataset in WAMIT's normalisation, and the normalised
numbers match closed forms for a box barge (hydrostatics, long-wave heave force)."""

import numpy as np
import pytest

from striptheory.workflow import export
from striptheory.workflow.case import Case
from striptheory.errors import InputError
from striptheory.workflow.solve import solve
from striptheory.workflow.study import case_toml

L_BOX, B_BOX, T_BOX, KG_BOX, RHO, G = 20.0, 4.0, 1.5, 1.2, 1025.0, 9.81
ULEN = 2.0  # a length scale other than 1 so that every exponent of L is exercised


@pytest.fixture(scope="module")
def box_results(tmp_path_factory):
    folder = tmp_path_factory.mktemp("box")
    case = {
        "hull": {"builtin": "box", "length": L_BOX, "beam": B_BOX, "depth": 3.0, "draught": T_BOX},
        "mass": {"mass": "from_displacement", "kg": KG_BOX, "radii_of_gyration": [1.6, 5.0, 5.0]},
        "environment": {"rho": RHO, "g": G},
        "conditions": {"speeds": [0.0, 2.0], "wave_directions": [180.0, 120.0],
                       "omega": [0.15, 0.8, 1.6]},
        "roll_damping": {"method": "linear", "fraction_critical": 0.05},
    }
    (folder / "box.toml").write_text(case_toml(case))
    return solve(Case.read(folder / "box.toml"))


@pytest.fixture(scope="module")
def wamit_files(box_results, tmp_path_factory):
    stem = tmp_path_factory.mktemp("wamit") / "box"
    export.write_wamit(box_results, stem, ulen=ULEN)
    return stem


def test_wamit_1_reads_back_as_added_mass_over_rho_L_k_and_damping_over_rho_omega_L_k(box_results, wamit_files):
    got = export.read_wamit_1(wamit_files.with_suffix(".1"))
    z = box_results.isel(speed=0, wave_direction=0)
    omega = 2 * np.pi / got["period"]
    order = [int(np.argmin(abs(z["omega"].values - w))) for w in omega]
    np.testing.assert_allclose(z["omega"].values[order], omega, rtol=1e-6)
    k = np.array([[3 + (i >= 3) + (j >= 3) for j in range(6)] for i in range(6)])
    A = z["added_mass"].transpose("omega", "influenced_dof", "radiating_dof").values[order]
    B = z["radiation_damping"].transpose("omega", "influenced_dof", "radiating_dof").values[order]
    scale = np.abs(A).max()
    np.testing.assert_allclose(got["added_mass"], A / (RHO * ULEN**k), rtol=1e-6, atol=1e-6 * scale / RHO)
    np.testing.assert_allclose(got["damping"], B / (RHO * omega[:, None, None] * ULEN**k), rtol=1e-6,
                               atol=1e-6 * np.abs(B).max() / RHO)
    assert got["period"][0] > got["period"][-1]  # longest period first, as WAMIT lists them


def test_wamit_3_and_4_read_back_as_force_over_rho_g_L_m_and_rao_over_L_n(box_results, wamit_files):
    z = box_results.isel(speed=0)
    for suffix, name, exponent, scale in ((".3", "excitation_force", [2, 2, 2, 3, 3, 3], RHO * G),
                                          (".4", "rao_per_amplitude", [0, 0, 0, -1, -1, -1], 1.0)):
        got = export.read_wamit_3(wamit_files.with_suffix(suffix))
        np.testing.assert_allclose(got["beta"], z["wave_direction"].values)
        order = [int(np.argmin(abs(z["omega"].values - 2 * np.pi / p))) for p in got["period"]]
        expected = z[name].transpose("omega", "wave_direction", "dof").values[order]
        expected = expected / (scale * ULEN ** np.array(exponent, dtype=float))
        np.testing.assert_allclose(got["value"], expected, rtol=1e-6, atol=1e-6 * np.abs(expected).max())
        # modulus and phase columns are the same numbers in polar form
        np.testing.assert_allclose(got["modulus"] * np.exp(1j * np.radians(got["phase_deg"])), got["value"],
                                   rtol=1e-5, atol=1e-6 * np.abs(expected).max())


def test_wamit_hst_of_a_box_matches_its_closed_form_restoring(wamit_files):
    C = export.read_wamit_hst(wamit_files.with_suffix(".hst"))
    V = L_BOX * B_BOX * T_BOX
    gm_t = T_BOX / 2 + B_BOX**2 / (12 * T_BOX) - KG_BOX
    gm_l = T_BOX / 2 + L_BOX**2 / (12 * T_BOX) - KG_BOX
    assert C[2, 2] == pytest.approx(L_BOX * B_BOX / ULEN**2, rel=1e-4)     # rho g Awp / (rho g L^2)
    assert C[3, 3] == pytest.approx(V * gm_t / ULEN**4, rel=1e-3)          # rho g V GMt / (rho g L^4)
    assert C[4, 4] == pytest.approx(V * gm_l / ULEN**4, rel=1e-3)
    assert abs(C[2, 4]) < 1e-6 * C[2, 2] and abs(C[2, 3]) < 1e-9 * C[2, 2]  # origin above the LCF


def test_wamit_long_wave_heave_force_tends_to_the_waterplane_stiffness(wamit_files):
    """X3 -> rho g Awp A in long waves, in phase with the crest: Xbar3 -> L B / ULEN^2."""
    got = export.read_wamit_3(wamit_files.with_suffix(".3"))
    longest = int(np.argmax(got["period"]))
    x3 = got["value"][longest, :, 2]
    np.testing.assert_allclose(np.abs(x3), L_BOX * B_BOX / ULEN**2, rtol=0.03)
    assert np.all(np.abs(np.degrees(np.angle(x3))) < 3.0)


def test_wamit_export_needs_zero_speed_and_the_conventions(box_results, tmp_path):
    with pytest.raises(InputError, match="zero speed"):
        export.write_wamit(box_results.isel(speed=[1]), tmp_path / "x")
    bare = box_results.copy()
    bare.attrs = {k: v for k, v in bare.attrs.items() if k != "time_factor"}
    with pytest.raises(InputError, match="time_factor"):
        export.write_wamit(bare, tmp_path / "x")
    with pytest.raises(InputError, match="ULEN|length scale"):
        export.write_wamit(box_results, tmp_path / "x", ulen=0.0)


def test_wamit_1_has_the_limiting_rows_and_the_potential_damping_only(box_results, wamit_files):
    got = export.read_wamit_1(wamit_files.with_suffix(".1"))
    exps = export.wamit_exponents()["radiation"]
    # PER = 0: infinite-frequency added mass (the core's phi = 0 problem, integrated by strip theory)
    A_inf = box_results.added_mass_infinite_frequency.transpose("influenced_dof", "radiating_dof").values
    np.testing.assert_allclose(got["added_mass_infinite_frequency"], A_inf / (RHO * ULEN**exps), rtol=1e-5, atol=1e-12)
    # heave added mass approaches it from the computed frequencies upwards (box: b33 -> 0, a33 -> a33(inf))
    a33 = box_results.added_mass.isel(speed=0, wave_direction=0).sel(radiating_dof="heave", influenced_dof="heave")
    a33_inf = float(box_results.added_mass_infinite_frequency.sel(radiating_dof="heave", influenced_dof="heave"))
    assert abs(float(a33[-1]) - a33_inf) < abs(float(a33[0]) - a33_inf)
    # PER = -1: finite zero-frequency limits for sway, roll, yaw only; none for surge, heave, pitch
    A0 = got["added_mass_zero_frequency"]
    vertical = [0, 2, 4]
    assert np.isnan(A0[np.ix_(vertical, vertical)]).all() and np.isfinite(A0[1, 1]) and A0[1, 1] > 0
    # B44 of the .1 file is the potential-flow damping: the case's viscous roll damping is apart
    z = export.zero_speed(box_results)
    b44 = z.radiation_damping.isel(wave_direction=0).sel(radiating_dof="roll", influenced_dof="roll").values
    omega = 2 * np.pi / got["period"]
    written = got["damping"][:, 3, 3] * RHO * omega * ULEN ** exps[3, 3]
    np.testing.assert_allclose(omega, z.omega.values, rtol=1e-6)     # longest period first: omega ascending
    np.testing.assert_allclose(written, b44, rtol=1e-5)
    viscous = wamit_files.parent / f"{wamit_files.name}.viscous.csv"
    rows = [line.split(",") for line in viscous.read_text().splitlines()[1:]]
    assert {(r[1], r[2]) for r in rows} == {("4", "4")} and all(float(r[3]) > 0 for r in rows)
    assert "not again" in (wamit_files.parent / f"{wamit_files.name}.conventions.txt").read_text()


def test_no_wamit_file_writes_negative_zero(box_results, wamit_files):
    """Coupling terms that vanish by symmetry can come out as -0.0 (a negated zero) and would print
    "-0.000000E+00"; they are written +0 (readers that compare text, or parse the sign, see one zero)."""
    for suffix in (".1", ".3", ".4", ".hst"):
        assert "-0.000000E+00" not in wamit_files.with_suffix(suffix).read_text(), suffix
    C = export.read_wamit_hst(wamit_files.with_suffix(".hst"))
    assert np.count_nonzero(C == 0.0) > 20      # the zeros are still there, as +0
    assert export._fmt(-0.0) == export._fmt(0.0) and export._fmt(-1e-20).strip() == "-1.000000E-20" and export._fmt(-2.5).strip() == "-2.500000E+00"
