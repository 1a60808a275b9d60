"""`striptheory run CASE.toml -o RESULTS.nc` writes the dataset and RAO plots and prints a summary."""

import importlib.util
import shutil
from pathlib import Path

import numpy as np
import pytest

from striptheory import cli
from striptheory.workflow import solve as case_solve
from striptheory.workflow.results import read_results
from stand_ins import stand_in_for_every_method

ROOT = Path(__file__).resolve().parents[1]
HAS_CORE = importlib.util.find_spec("striptheory._core") is not None


def _rectangle_solver(stations, *, rho, g, panels=None, progress=None):
    """Stand-in for the core: each station as a rectangle of its beam and area (not physics-grade)."""
    beam = np.array([s.beam for s in stations])
    depth = np.array([s.area / s.beam if s.beam > 0 else 0.0 for s in stations])

    def solver(omega_e, wave_number, heading):
        n, m = wave_number.shape
        w = omega_e[:, None]
        a = np.zeros((n, beam.size, 3, 3))
        b = np.zeros_like(a)
        a[..., 1, 1] = rho * np.pi / 8 * beam**2
        b[..., 1, 1] = rho * beam**2 * w * np.exp(-(w**2) * depth / g)
        a[..., 0, 0] = rho * np.pi * depth**2
        b[..., 0, 0] = rho * depth**2 * w * np.exp(-(w**2) * depth / g)
        a[..., 2, 2] = rho * depth**2 * beam**2 / 8
        b[..., 2, 2] = 0.01 * b[..., 1, 1] * beam**2
        fk = np.zeros((n, m, beam.size, 3), dtype=complex)
        fk[..., 1] = rho * g * beam * np.exp(-wave_number[..., None] * depth)
        return dict(added_mass=a, radiation_damping=b, froude_krylov_force=fk,
                    diffraction_force=0 * fk, diffraction_force_haskind=0 * fk)

    return solver


def test_help_names_the_run_subcommand_and_its_options(capsys):
    with pytest.raises(SystemExit):
        cli.main(["run", "--help"])
    out = capsys.readouterr().out
    for text in ("CASE", "--output", "--no-plots", "--diffraction", "exp(+i omega_e t)"):
        assert text in out


def test_missing_case_file_is_a_clear_error_not_a_traceback(capsys, tmp_path):
    assert cli.main(["run", str(tmp_path / "nope.toml"), "--quiet"]) == 1
    assert "no such case file" in capsys.readouterr().err


def test_run_writes_results_and_plots_and_prints_summary(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(case_solve, "station_solver", stand_in_for_every_method(_rectangle_solver))
    case_dir = tmp_path / "wigley3"
    shutil.copytree(ROOT / "hulls" / "wigley3", case_dir)
    out = tmp_path / "res.nc"
    assert cli.main(["run", str(case_dir / "case.toml"), "-o", str(out), "--plots", str(tmp_path / "fig")]) == 0
    text = capsys.readouterr().out
    ds = read_results(out)
    assert ds.rao.dims == ("speed", "wave_direction", "omega", "dof")
    assert "natural periods" in text and "max |heave|" in text
    pngs = sorted((tmp_path / "fig").glob("*.png"))
    assert len(pngs) == ds.sizes["speed"] and all(p.stat().st_size > 10_000 for p in pngs)
    # the restoring matrix written is the case's own
    assert float(ds.restoring.sel(radiating_dof="heave", influenced_dof="heave")) > 0


@pytest.mark.skipif(not HAS_CORE, reason="the compiled core striptheory._core is not available")
def test_run_with_the_core_on_wigley3(tmp_path):
    out = tmp_path / "w3.nc"
    case_dir = tmp_path / "wigley3"
    shutil.copytree(ROOT / "hulls" / "wigley3", case_dir)
    assert cli.main(["run", str(case_dir / "case.toml"), "-o", str(out), "--no-plots", "--quiet"]) == 0
    ds = read_results(out)
    assert np.all(np.isfinite(ds.rao.values))


def test_run_creates_the_output_folder_and_reports_missing_natural_periods_in_words(tmp_path, capsys, monkeypatch):
    # Wigley I with the assumed KG has GMt < 0: there is no roll natural period, and the summary says so.
    monkeypatch.setattr(case_solve, "station_solver", stand_in_for_every_method(_rectangle_solver))
    case_dir = tmp_path / "wigley1"
    shutil.copytree(ROOT / "hulls" / "wigley1", case_dir)
    out = tmp_path / "new" / "folder" / "w1.nc"
    assert cli.main(["run", str(case_dir / "case.toml"), "-o", str(out), "--no-plots"]) == 0
    assert out.is_file()
    text = capsys.readouterr().out
    assert "nan" not in text
    # the natural periods' table: the roll column says so in words
    header = next(line for line in text.splitlines() if "U (m/s)" in line).split()
    row = next(line for line in text.splitlines() if line.strip().startswith("1.08"))
    assert header[header.index("roll") - 1] == "heave" and "none (restoring not positive)" in row


def test_unwritable_output_is_a_clear_error_naming_the_file(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(case_solve, "station_solver", stand_in_for_every_method(_rectangle_solver))
    case_dir = tmp_path / "wigley3"
    shutil.copytree(ROOT / "hulls" / "wigley3", case_dir)
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    out = blocker / "res.nc"
    assert cli.main(["run", str(case_dir / "case.toml"), "-o", str(out), "--no-plots", "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "striptheory: error:" in err and "a_file" in err and "Traceback" not in err
