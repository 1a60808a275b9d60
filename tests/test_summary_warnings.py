"""The statistics say what they leave out: a sea spectrum reaching past the computed frequencies
warns with the fraction of its energy outside them, and a largest response at the end of the
frequency grid is marked as the grid's end, not reported as a peak."""

import warnings

import numpy as np
import pytest
from scipy.integrate import quad

from striptheory import cli
from striptheory.seakeeping import statistics
from striptheory.seakeeping.spectra import Jonswap
from striptheory.workflow import summary
from test_summary_table import OMEGA, ROLL_PEAK, SEA, synthetic


def _outside_by_quadrature(spectrum, low, high):
    density = lambda w: spectrum(np.array([w]))[0]
    total = quad(density, 0.0, np.inf, limit=400)[0]
    return 1.0 - quad(density, low, high, limit=400)[0] / total


def test_a_grid_covering_the_spectrum_gives_no_warning_and_a_negligible_fraction():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rows = summary.summarise_case("covered", synthetic(), [SEA])
    assert rows[0]["spectrum_outside_fraction"] < statistics.SPECTRUM_OUTSIDE_WARNING
    assert rows[0]["spectrum_outside_fraction"] == pytest.approx(
        _outside_by_quadrature(SEA.spectrum(), OMEGA[0], OMEGA[-1]), abs=1e-4)


def test_a_grid_cut_short_warns_with_the_case_the_sea_state_and_the_fraction_outside():
    narrow = synthetic().isel(omega=slice(200, 800))        # 0.54 .. 2.0 rad/s of a Tp = 10 s sea
    low, high = float(narrow["omega"].min()), float(narrow["omega"].max())
    expected = _outside_by_quadrature(SEA.spectrum(), low, high)
    assert expected > 0.05
    with pytest.warns(UserWarning) as record:
        rows = summary.summarise_case("short", narrow, [SEA])
    messages = [str(w.message) for w in record if "outside the computed wave frequencies" in str(w.message)]
    assert len(messages) == 1
    assert messages[0].startswith(f"short, sea state {SEA.label}: {expected:.1%} of the energy")
    assert f"{low:.4g} .. {high:.4g} rad/s" in messages[0]
    assert rows[0]["spectrum_outside_fraction"] == pytest.approx(expected, abs=1e-3)


def test_response_moments_warn_when_the_spectrum_reaches_past_the_grid():
    spectrum = Jonswap(3.0, 8.0)
    omega = np.linspace(0.7, 1.2, 51)
    with pytest.warns(UserWarning, match=r"response_moments: \d+\.\d% of the energy .* outside the computed"):
        statistics.response_moments(np.ones(omega.size), spectrum, omega)


def _resonant_roll(ds):
    ds["rao"].loc[dict(dof="roll")] = 1.0 / (1.0 - (OMEGA / ROLL_PEAK) ** 2 + 0.2j * OMEGA / ROLL_PEAK)
    return ds


def test_the_run_summary_marks_a_largest_response_at_the_grid_end_and_not_an_interior_peak():
    # heave: largest at the first frequency; roll: resonant at 0.7 rad/s inside the grid
    # bow-quartering seas: the run summary reports roll only where the waves can excite it
    ds = _resonant_roll(synthetic()).assign_coords(wave_direction=[150.0])
    ds["rao"].loc[dict(dof="heave")] = np.linspace(1.0, 0.5, OMEGA.size)
    text = cli.summary(ds, 0.0)
    heave = next(line for line in text.splitlines() if "max |heave|" in line)
    roll = next(line for line in text.splitlines() if "max |roll|" in line)
    assert "at the grid's end: not a peak" in heave
    assert "grid's end" not in roll
    peak = OMEGA[np.argmax(np.abs(ds["rao"].sel(dof="roll").values[0, 0]))]
    assert abs(peak - ROLL_PEAK) < 0.01
    assert f"lambda/L {2 * np.pi * 9.81 / peak**2 / 100.0:.2f}" in roll


def test_the_summary_table_flags_peaks_at_the_grid_end():
    ds = _resonant_roll(synthetic())
    ds["rao"].loc[dict(dof="pitch")] = np.linspace(0.0, 2.0, OMEGA.size)   # growing to the last frequency
    row = summary.summarise_case("flags", ds, [SEA])[0]
    assert row["peak_pitch_at_grid_end"] == 1 and row["peak_roll_at_grid_end"] == 0
    assert row["peak_pitch_rad_rad"] == pytest.approx(2.0)
