"""The command line's surface: --version, every command in the README, --sea required by summary,
--quiet / --verbose, progress with the time left, the hydrostatics table and run's summary."""

import csv
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import striptheory as st
from striptheory import cli
from striptheory.workflow import solve as case_solve
from striptheory.workflow import summary as table
from stand_ins import stand_in_for_every_method
from test_cli_run import _rectangle_solver

ROOT = Path(__file__).resolve().parents[1]


def test_version_prints_the_package_version(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"striptheory {st.__version__}"


def test_the_readme_lists_every_command():
    readme = (ROOT / "README.md").read_text()
    listed = set(re.findall(r"^\s+striptheory ([a-z]+) ", readme, re.M))
    assert set(cli.SUBCOMMANDS) <= listed, f"README lacks {sorted(set(cli.SUBCOMMANDS) - listed)}"
    assert "striptheory --version" in readme


def test_summary_help_says_sea_is_required_and_argparse_enforces_it(capsys):
    with pytest.raises(SystemExit):
        cli.main(["summary", "--help"])
    assert re.search(r"--sea HS,TP\[,GAMMA\]\s+required", capsys.readouterr().out)
    with pytest.raises(SystemExit) as stop:
        cli.main(["summary", "results.nc"])
    assert stop.value.code == 2 and "--sea" in capsys.readouterr().err


@pytest.mark.parametrize("command", sorted(cli.SUBCOMMANDS))
def test_every_command_takes_quiet_and_verbose(command, capsys):
    with pytest.raises(SystemExit):
        cli.main([command, "--help"])
    out = capsys.readouterr().out
    assert "--quiet" in out and "--verbose" in out


def test_summary_prints_rates_far_in_the_tail_as_below_a_floor_and_round_off_as_zero():
    rows = [{"case": "s175", "wetness_FP_deck_per_h": 3.752e-221, "slamming_keel_per_h": 12.5,
             "sig_roll_deg": 1.3e-17, "sig_heave_m": 0.8123}]
    text = table.format_table(rows)
    assert "3.752e-221" not in text and "1.3e-17" not in text
    values = text.splitlines()[-1].split()
    assert values[1:3] == ["<", "1e-06"] and values[3] == "12.5" and values[4] == "0" and values[5] == "0.8123"


def test_hydrostatics_over_a_range_of_draughts_writes_the_hulls_own_values(tmp_path, capsys):
    out = tmp_path / "hs.csv"
    hull_file = ROOT / "hulls" / "s175" / "s175_stations.csv"
    assert cli.main(["hydrostatics", str(hull_file), "--draughts", "8", "10", "3", "--kg", "9.55",
                     "-o", str(out)]) == 0
    rows = list(csv.DictReader(out.open()))
    assert [float(r["draught_m"]) for r in rows] == [8.0, 9.0, 10.0]
    hull = st.Hull.read(hull_file)
    for row in rows:
        hs = hull.hydrostatics(float(row["draught_m"]), kg=9.55)
        assert float(row["volume_m3"]) == pytest.approx(hs.volume, rel=1e-12)
        assert float(row["displacement_t"]) == pytest.approx(hs.displacement / 1e3, rel=1e-12)
        assert float(row["gm_t_m"]) == pytest.approx(hs.gm_t, rel=1e-12)
    assert "wrote" in capsys.readouterr().out


def test_hydrostatics_of_a_case_uses_its_draught_trim_and_kg(capsys):
    assert cli.main(["hydrostatics", str(ROOT / "hulls" / "s175" / "case.toml")]) == 0
    text = capsys.readouterr().out
    assert re.search(r"draught_m\s+9\.5\b", text) and re.search(r"kg_m\s+9\.55\b", text)
    assert re.search(r"gm_t_m\s+0\.99", text)       # hulls/s175/README.md: 0.991 m


def test_hydrostatics_of_a_hull_file_without_a_draught_is_a_clear_error(capsys):
    assert cli.main(["hydrostatics", str(ROOT / "hulls" / "s175" / "s175_stations.csv")]) == 1
    assert "--draught" in capsys.readouterr().err


def _run(tmp_path, capsys, monkeypatch, hull, *extra):
    monkeypatch.setattr(case_solve, "station_solver", stand_in_for_every_method(_rectangle_solver))
    case_dir = tmp_path / hull
    shutil.copytree(ROOT / "hulls" / hull, case_dir, dirs_exist_ok=True)
    status = cli.main(["run", str(case_dir / "case.toml"), "-o", str(tmp_path / "r.nc"), "--no-plots", *extra])
    assert status == 0
    return capsys.readouterr()


def test_run_summary_states_loading_roll_damping_units_and_a_period_table(tmp_path, capsys, monkeypatch):
    out = _run(tmp_path, capsys, monkeypatch, "wigley3").out
    assert re.search(r"displacement [\d.]+ t", out)
    assert re.search(r"GM_T -?[\d.]+ m", out) and re.search(r"GM_L [\d.]+ m", out)
    assert "roll damping: ikeda (default)" in out
    assert re.search(r"U \(m/s\)\s+Fn\s+heave\s+roll\s+pitch", out)        # the natural periods' table
    assert re.search(r"max \|heave\| [\d.]+ m/m ", out)
    assert re.search(r"max \|pitch\| [\d.]+ rad/rad \(per wave slope\) ", out)
    # head seas only: roll cannot be excited, so no roll response line (the note says why)
    assert "max |roll|" not in out and "roll (with sway and yaw) is not excited" in out


def test_run_marks_a_largest_response_at_the_grid_end_as_no_peak():
    import xarray as xr

    omega = np.array([0.5, 1.0, 1.5])
    rao = np.zeros((1, 1, 3, 6), complex)
    rao[..., 2] = [2.0, 1.0, 0.5]                      # heave largest at the longest wave
    rao[..., 4] = [0.2, 1.0, 0.1]                      # pitch peaks inside
    ds = xr.Dataset({"rao": (("speed", "wave_direction", "omega", "dof"), rao),
                     "natural_period": (("speed", "dof"), np.full((1, 6), 8.0))},
                    coords={"speed": [0.0], "wave_direction": [180.0], "omega": omega,
                            "dof": ["surge", "sway", "heave", "roll", "pitch", "yaw"],
                            "wavelength": ("omega", 2 * np.pi * 9.81 / omega**2), "froude_number": ("speed", [0.0])},
                    attrs={"length": 100.0, "hull": "test"})
    lines = cli.summary(ds, 1.0).splitlines()
    heave = next(line for line in lines if "max |heave|" in line)
    pitch = next(line for line in lines if "max |pitch|" in line)
    assert "at the grid's end: not a peak" in heave and "grid's end" not in pitch


def test_run_shows_a_progress_bar_with_the_time_left_unless_quiet(tmp_path, capsys, monkeypatch):
    err = _run(tmp_path, capsys, monkeypatch, "wigley3").err
    assert "left]" in err and "100%" in err
    quiet = _run(tmp_path, capsys, monkeypatch, "wigley3", "--quiet")
    assert "left]" not in quiet.err and quiet.out == ""


def test_verbose_adds_debug_messages(tmp_path, capsys, monkeypatch):
    out = _run(tmp_path, capsys, monkeypatch, "wigley3", "--verbose").out
    assert re.search(r"solving .*: \d+ speeds x \d+ wave directions x \d+ frequencies", out)
