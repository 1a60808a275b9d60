"""RAO table (OrcaFlex style) and CSV of any variable: read back equal to the dataset, and the
stated phase-lag convention gives the known long-wave motions (heave lag 0, pitch lag 90 deg)."""

import csv

import numpy as np
import pytest

from striptheory.workflow import export
from striptheory.workflow.case import Case
from striptheory.errors import InputError
from striptheory.workflow.solve import solve
from striptheory.workflow.study import case_toml


@pytest.fixture(scope="module")
def wigley(tmp_path_factory):
    folder = tmp_path_factory.mktemp("wigley")
    case = {
        "hull": {"builtin": "wigley3", "draught": 0.1875},
        "mass": {"mass": "from_displacement", "kg": 0.15, "radii_of_gyration": [0.12, 0.75, 0.75]},
        "environment": {"rho": 1000.0},
        "conditions": {"froude_numbers": [0.0, 0.2], "wave_directions": [180.0, 135.0],
                       "wavelength_over_length": [0.8, 1.5, 40.0]},
        "roll_damping": {"method": "linear", "fraction_critical": 0.05},
    }
    (folder / "w.toml").write_text(case_toml(case))
    return solve(Case.read(folder / "w.toml"))


def test_rao_table_reads_back_as_the_displacement_raos_with_rotations_in_deg_per_m(wigley, tmp_path):
    path = export.write_rao_table(wigley, tmp_path / "rao.csv")
    header, rows = export.read_rao_table(path)
    assert header[:4] == ["speed_m_s", "wave_direction_deg", "period_s", "omega_rad_s"]
    assert path.read_text().startswith("# RAO table")
    eta = wigley["rao_per_amplitude"]
    for row in rows:
        expected = eta.sel(speed=row[0], wave_direction=row[1]).sel(omega=row[3], method="nearest").values
        expected = np.where(export.ROTATIONAL, expected * 180.0 / np.pi, expected)
        amplitude, lag = row[4::2], row[5::2]
        np.testing.assert_allclose(amplitude * np.exp(-1j * np.radians(lag)), expected, rtol=1e-12,
                                   atol=1e-12 * np.abs(expected).max())
        assert np.all((lag > -180.0) & (lag <= 180.0))
        assert row[2] == pytest.approx(2 * np.pi / row[3], rel=1e-12)
    assert len(rows) == 2 * 2 * 3


def test_rao_table_long_head_waves_heave_lags_0_and_pitch_lags_90_deg(wigley):
    """Waves 40 L long: the ship follows the surface; heave = zeta, bow-down pitch = -d zeta/dx,
    which for zeta = cos(omega t + k x) is k sin(omega t) = k cos(omega t - 90 deg)."""
    header, rows = export.rao_table(wigley)
    longest = max(row[2] for row in rows)
    row = next(r for r in rows if r[0] == 0.0 and r[1] == 180.0 and r[2] == longest)
    values = dict(zip(header, row))
    k = row[3] ** 2 / 9.81
    assert values["heave_amplitude_m_per_m"] == pytest.approx(1.0, abs=0.01)
    assert abs(values["heave_phase_lag_deg"]) < 1.0
    assert values["pitch_amplitude_deg_per_m"] == pytest.approx(np.degrees(k), rel=0.02)
    assert values["pitch_phase_lag_deg"] == pytest.approx(90.0, abs=2.0)


def test_variable_csv_reads_back_equal_for_complex_and_real_variables(wigley, tmp_path):
    for name in ("rao", "natural_period", "added_mass"):
        path = export.write_variable_csv(wigley, name, tmp_path / f"{name}.csv")
        lines = [l for l in path.read_text().splitlines() if not l.startswith("#")]
        table = list(csv.DictReader(lines))
        da = wigley[name]
        assert len(table) == da.size
        for row in table[:: max(1, len(table) // 40)]:
            index = {}
            for dim in da.dims:
                values = wigley[dim].values
                index[dim] = row[dim] if values.dtype.kind in "US" else float(row[dim])
            expected = complex(da.sel(index).values)
            if np.iscomplexobj(da.values):
                got = float(row["re"]) + 1j * float(row["im"])
                assert float(row["abs"]) == pytest.approx(abs(expected), rel=1e-12, abs=1e-300)
            else:
                got = float(row["value"])
            assert got == pytest.approx(expected, rel=1e-12, abs=1e-300) or (np.isnan(expected.real) and np.isnan(got))
    assert "# time_factor: exp(+i omega_e t)" in (tmp_path / "rao.csv").read_text()


def test_unknown_variable_is_named_in_the_error(wigley, tmp_path):
    with pytest.raises(InputError, match="'heave_rao' is not in the results"):
        export.write_variable_csv(wigley, "heave_rao", tmp_path / "x.csv")


def test_rao_table_states_the_rao_origin_in_the_hull_frame(wigley, tmp_path):
    path = export.write_rao_table(wigley, tmp_path / "rao.csv")
    lines = [l for l in path.read_text().splitlines() if l.startswith("# RAO origin (hull frame")]
    x, y, z = wigley.attrs["reference_point_hull_frame"]
    assert len(lines) == 1 and f"x = {x:.4f} m, y = {y:.4f} m, z = {z:.4f} m" in lines[0]
    assert z == pytest.approx(0.1875)            # the calm waterplane above G


def test_rao_table_per_speed_writes_one_table_per_speed_with_its_speed(wigley, tmp_path):
    paths = export.write_rao_table(wigley, tmp_path / "rao.csv", per_speed=True)
    assert [p.name for p in paths] == ["rao_speed0.csv", "rao_speed1.csv"]
    whole = export.read_rao_table(export.write_rao_table(wigley, tmp_path / "all.csv"))[1]
    for s, path in enumerate(paths):
        header, rows = export.read_rao_table(path)
        speed = float(wigley["speed"].values[s])
        assert np.all(rows[:, 0] == speed)
        np.testing.assert_array_equal(rows, whole[whole[:, 0] == speed])
        assert f"speeds (m/s): {speed:.6g}" in path.read_text()
