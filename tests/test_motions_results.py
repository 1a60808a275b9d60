"""A solve() dataset written to NetCDF reads back equal, complex values and conventions included."""

import numpy as np
import pytest
import xarray as xr

from striptheory.errors import InputError
from striptheory.workflow.results import read_results, write_results
from test_motions_synthetic import _solve


def test_results_round_trip_through_netcdf_is_exact(tmp_path):
    ds = _solve([0.0, 12.0], [180.0, 90.0, 0.0], np.linspace(0.3, 1.5, 5), points={"bow": (45.0, 0.0, 3.0)})
    assert np.iscomplexobj(ds.rao.values) and (ds.omega_e.values < 0).any()
    path = write_results(ds, tmp_path / "out.nc")
    back = read_results(path)
    xr.testing.assert_identical(back.drop_attrs(), ds.drop_attrs())
    for key in ("time_factor", "phase", "reference_point", "rho", "g"):
        assert back.attrs[key] == ds.attrs[key]
    assert back.rao.attrs["units"] == ds.rao.attrs["units"]


def test_results_file_name_must_be_netcdf(tmp_path):
    with pytest.raises(InputError, match="NetCDF"):
        write_results(xr.Dataset(), tmp_path / "out.csv")


def _rebuilt_impedance(ds):
    """-w_e^2 (M + A) + i w_e (B + B_viscous) + C + extra, from the stored parts (dataset order)."""
    we = ds.omega_e.values[..., None, None]
    return (-(we**2) * (ds.inertia_matrix.values + ds.added_mass.values)
            + 1j * we * (ds.radiation_damping.values + ds.viscous_damping.values)
            + ds.restoring.values + ds.extra_impedance.values)


def test_stored_parts_rebuild_the_solved_impedance_and_the_motions(tmp_path):
    # hull, viscous roll damping and extra (fin-like) terms stored apart: rebuilding Z from a read
    # file must not count any part twice (a fin's force was in excitation_force, its impedance nowhere)
    extra_z = np.zeros((6, 6), dtype=complex)
    extra_z[2, 2], extra_z[4, 2], extra_z[4, 4] = 3.0e4 + 2.0e3j, -1.0e5j, 8.0e5
    extra_f = np.array([0, 0, 1.0e4, 0, 3.0e4j, 0])
    ds = _solve([0.0, 6.0], [180.0, 90.0, 30.0], np.linspace(0.3, 1.5, 6), impedance_terms=[extra_z],
                excitation_terms=[extra_f], roll_damping=dict(method="quadratic", linear=1e5, quadratic=3e6))
    back = read_results(write_results(ds, tmp_path / "parts.nc"))
    assert np.abs(back.viscous_damping.sel(radiating_dof="roll", influenced_dof="roll")).max() > 0
    z = _rebuilt_impedance(back)
    np.testing.assert_allclose(z, back.impedance.values, rtol=1e-12, atol=1e-9 * np.abs(z).max())
    np.testing.assert_allclose(back.extra_impedance.values, np.broadcast_to(extra_z.T, z.shape), rtol=0, atol=0)
    # Z (dataset order: [radiating, influenced]) acts on the motions through its transpose
    eta = np.linalg.solve(np.swapaxes(z, -1, -2), back.excitation_force.values[..., None])[..., 0]
    np.testing.assert_allclose(eta, back.rao_per_amplitude.values, rtol=1e-9,
                               atol=1e-12 * np.abs(back.rao_per_amplitude.values).max())
    hull_force = back.froude_krylov_force + back.diffraction_force + back.extra_excitation
    np.testing.assert_allclose(hull_force.values, back.excitation_force.values, rtol=1e-12)


def test_a_file_with_native_complex_variables_reads_back_complex(tmp_path):
    """netCDF4 >= 1.7 can store complex values as a compound type (auto_complex): such a file,
    written by another tool, reads back equal to one in the split re/im layout written here."""
    ds = _solve([0.0, 12.0], [180.0, 90.0], np.linspace(0.3, 1.5, 4))
    split = read_results(write_results(ds, tmp_path / "split.nc"))
    native = tmp_path / "native.nc"
    ds[["rao", "excitation_force", "added_mass"]].to_netcdf(native, engine="netcdf4", auto_complex=True)
    back = read_results(native)
    assert np.iscomplexobj(back.rao.values)
    for name in ("rao", "excitation_force", "added_mass"):
        np.testing.assert_array_equal(back[name].values, split[name].values)


def test_results_carry_period_and_wavelength_of_omega_and_the_points_units_and_frame(tmp_path):
    ds = _solve([0.0], [180.0], np.linspace(0.3, 1.5, 4), points={"bow": (45.0, 0.0, 3.0)})
    back = read_results(write_results(ds, tmp_path / "p.nc"))
    np.testing.assert_allclose(back["period"].values, 2 * np.pi / back["omega"].values)
    assert back["period"].attrs["units"] == "s" and back["wavelength"].attrs["units"] == "m"
    position = back["point_position"]
    assert position.attrs["units"] == "m" and position.attrs["frame"].startswith("motion frame")
    assert position.sel(point="bow").values.tolist() == [45.0, 0.0, 3.0]
