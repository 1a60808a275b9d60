"""What the figures say (issue 13): relative motion against lambda/L per point, rates titled with
speed, heading and spectrum, polar plots with head seas at the top and none for one heading,
coefficient titles in the dataset's index order with the viscous roll damping stated apart, RAO
phases, station labels on the body plan, and ``plot`` finding the case beside the results file."""

import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from striptheory import cli
from striptheory.plots import results as plot_results
from striptheory.plots.body_plan import body_plan
from striptheory.plots.motions import rao_figure
from striptheory.workflow.case import Case
from striptheory.workflow.results import write_results
from striptheory.workflow.solve import solve
from striptheory.workflow.study import case_toml

ROOT = Path(__file__).resolve().parents[1]
CASE = {
    "hull": {"builtin": "wigley3", "draught": 0.1875},
    "mass": {"mass": "from_displacement", "kg": 0.12, "radii_of_gyration": [0.12, 0.75, 0.75]},
    "environment": {"rho": 1000.0},
    "conditions": {"froude_numbers": [0.2], "wave_directions": [180.0, 135.0, 90.0],
                   "wavelength_over_length": [0.6, 1.0, 1.5, 2.5]},
    "points": [{"name": "bow_deck", "x": 2.85, "y": 0.0, "z": 0.25},
               {"name": "fore_keel", "x": 2.5, "y": 0.0, "z": 0.0}],
}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    folder = tmp_path_factory.mktemp("figures")
    (folder / "w3.toml").write_text(case_toml(CASE))
    return solve(Case.read(folder / "w3.toml"), method="exact")


def test_relative_motion_is_drawn_against_lambda_over_l_one_line_per_point(results):
    fig = plot_results.relative_motion_figure(results)
    ax = fig.axes[0]
    assert [line.get_label().split()[0] for line in ax.get_lines()] == ["bow_deck", "fore_keel"]
    ratio = np.sort(results["wavelength"].values / results.attrs["length"])
    for line in ax.get_lines():
        np.testing.assert_allclose(line.get_xdata(), ratio)
    assert ax.get_xlabel() == "wavelength / L"


def test_rates_title_names_speed_heading_and_spectrum(results):
    title = plot_results.rates_figure(results, direction_index=1).axes[0].get_title()
    assert f"U {float(results['speed'].values[0]):.3g} m/s" in title and "135 deg" in title
    assert "Bretschneider" in title


def test_polar_plot_puts_head_seas_at_the_top_and_labels_the_directions(results):
    fig = plot_results.polar_figure(results)
    for ax in fig.axes:
        assert ax.get_theta_offset() == pytest.approx(np.pi / 2)          # 0 deg (head seas) at the top
        assert ax.get_theta_direction() == -1                             # starboard to the right
        labels = [t.get_text() for t in ax.get_xticklabels()]
        assert labels[0] == "head" and "following" in labels and "90 stbd" in labels
        angles = np.degrees(ax.get_lines()[0].get_xdata())
        assert angles.min() < -80 and angles.max() > 80                   # both sides drawn


def test_one_heading_has_no_polar_plot(results, tmp_path):
    single = results.isel(wave_direction=[0])
    with pytest.raises(Exception, match="one wave direction"):
        plot_results.polar_figure(single)
    written = plot_results.write_plots(single, tmp_path, stem="one")
    assert not [p for p in written if "polar" in p.name]


def test_coefficient_titles_follow_the_index_order_and_state_the_viscous_damping_apart(results):
    fig = plot_results.coefficients_figure(results)
    titles = [ax.get_title() for ax in fig.axes]
    assert "added_mass[pitch, heave]" in titles and "radiation_damping[heave, pitch]" in titles
    ax = fig.axes[titles.index("added_mass[pitch, heave]")]
    expected = results["added_mass"].isel(speed=0, wave_direction=0).sel(radiating_dof="pitch", influenced_dof="heave")
    order = np.argsort(results["omega_e"].isel(speed=0, wave_direction=0).values)
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), expected.values[order])
    assert "viscous roll damping" in fig._suptitle.get_text() and "separate" in fig._suptitle.get_text()


def test_rao_figure_draws_each_modes_phase_below_its_amplitude(results):
    fig = rao_figure(results)
    axes = {ax.get_title(): ax for ax in fig.axes}
    heave = results["rao"].isel(speed=0, wave_direction=0).sel(dof="heave").values
    order = np.argsort(results["wavelength"].values)
    np.testing.assert_allclose(axes["heave phase"].get_lines()[0].get_ydata(), np.degrees(np.angle(heave[order])))
    assert axes["heave phase"].get_ylabel() == "phase lead (deg)"


def test_body_plan_labels_every_station():
    from striptheory.geometry.hull import Hull

    hull = Hull.read(ROOT / "hulls" / "s175" / "s175_stations.csv")
    ax = body_plan(hull, draught=9.5)
    texts = [t.get_text() for t in ax.texts]
    assert len(texts) == len(hull.x) and texts[0].startswith("0: ") and texts[-1] == f"{len(hull.x) - 1}: 175 m"


def test_plot_finds_the_case_beside_the_results_file_when_run_from_elsewhere(tmp_path, monkeypatch):
    folder = tmp_path / "project"
    shutil.copytree(ROOT / "hulls" / "wigley3", folder / "wigley3")
    monkeypatch.chdir(folder)
    ds = solve(Case.read("wigley3/case.toml"), method="exact")        # the case named relative to here
    assert ds.attrs["case"] == "wigley3/case.toml"
    path = write_results(ds.isel(omega=[0, 1]), folder / "wigley3" / "w3.nc")
    monkeypatch.chdir(tmp_path)                                          # another folder
    assert cli.main(["plot", str(path), "-o", str(tmp_path / "png"), "--quiet"]) == 0
    assert (tmp_path / "png" / "w3_body_plan.png").is_file()
