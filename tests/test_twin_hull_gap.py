"""The gap between demihulls is open water: its resonances are answered, not refused (docs/swath.md).

Every station of the shipped SWATH and catamaran over omega 0.3-4 rad/s is answered, each diagonal
damping against the energy flux of its far-field waves computed here from the far-field
amplitudes; frequencies the panels do not resolve are flagged (``resolved`` False) and warned
about by station and frequency; what the core answered before (tests/data/twin_hulls, computed
at commit 161ae98) is unchanged to the bit; and full case solves of both hulls over a wide range
of frequencies, speeds and headings run to the end with finite results.
"""

import csv
import dataclasses
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

import striptheory as st
from striptheory.errors import ResolutionWarning
from striptheory.hydro.stations import section_of, solve_sections
from striptheory.workflow.results import read_results, write_results

ROOT = Path(__file__).resolve().parents[1]
OMEGA = np.linspace(0.3, 4.0, 75)
RHO, G = 1025.0, 9.81
# the core's energy check (crates/strip-core/src/solver.rs ENERGY_RELATIVE_TOLERANCE, ENERGY_FLOOR)
TOLERANCE, FLOOR = 0.1, 1e-4


def _sections(hull):
    case = st.Case.read(ROOT / "hulls" / hull / "case.toml")
    return [section_of(s) for s in case.hull.underwater_sections(case.draught)]


def _energy_excess(ds, sections):
    """(station, omega_e, dof) |b_jj - F_j| beyond the energy check's tolerance (<= 0 passes), with
    F_j = rho g^2 (|A+|^2 + |A-|^2) / (2 omega^3) from the far-field amplitudes."""
    w = ds.omega_e.values[None, :, None]
    A = ds.far_field_amplitude.values                                    # (station, omega, dof, side)
    flux = RHO * G**2 * (np.abs(A) ** 2).sum(-1) / (2 * w**3)
    a = np.diagonal(ds.added_mass.values, axis1=2, axis2=3)
    b = np.diagonal(ds.radiation_damping.values, axis1=2, axis2=3)
    size = np.array([0.0 if s is None else max(np.abs(np.concatenate(s.contours)).max(), 0.0) for s in sections])
    scale = np.abs(a).copy()
    scale[..., 2] = np.maximum(np.abs(a[..., 2]), size[:, None] ** 2 * np.abs(a[..., 0]))
    return np.abs(b - flux) - (TOLERANCE * np.maximum(np.abs(b), flux) + FLOOR * w * scale), b


@pytest.mark.parametrize("hull", ["seed002_swath", "catamaran"])
def test_every_twin_hull_frequency_is_answered_energy_conserving_and_flagged_where_unresolved(hull):
    secs = _sections(hull)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        ds = solve_sections(secs, OMEGA, parallel=False)            # refused frequencies would raise
    for name in ("added_mass", "radiation_damping", "far_field_amplitude"):
        assert np.all(np.isfinite(ds[name].values)), name
    excess, b = _energy_excess(ds, secs)
    assert np.all(b >= 0.0)
    bad = np.argwhere(excess > 0)
    assert bad.size == 0, f"damping disagrees with its energy flux at (station, omega index, dof) {bad[:10].tolist()}"
    resolved = ds.resolved.values
    assert np.all(ds.energy_mismatch.values[resolved] <= TOLERANCE)
    flagged = np.argwhere(~resolved)
    # the flags are rare (narrow resonances) and each is warned about by station and frequency
    assert 0 < len(flagged) <= 0.01 * resolved.size, len(flagged)
    messages = [str(r.message) for r in rec if issubclass(r.category, ResolutionWarning)]
    for station, k in flagged:
        text = next(m for m in messages if m.startswith(f"station {station}: "))
        assert re.search(rf"\b{OMEGA[k]:.4g}\b", text), (station, OMEGA[k], text)
    assert len(messages) == len(set(flagged[:, 0].tolist()))


def _before():
    with open(ROOT / "tests" / "data" / "twin_hulls" / "before_gap_answers.csv") as f:
        return list(csv.DictReader(f))


def test_what_was_answered_before_is_unchanged_and_what_was_refused_is_answered_now():
    rows = _before()
    entries = [(k[2:].split("_")[0], k[2:].split("_")[1]) for k in rows[0] if k.startswith("a_")]
    refused = 0
    for hull in ("seed002_swath", "catamaran"):
        secs = _sections(hull)
        for station in sorted({int(r["station"]) for r in rows if r["hull"] == hull}):
            mine = [r for r in rows if r["hull"] == hull and int(r["station"]) == station]
            assert [float(r["omega"]) for r in mine] == OMEGA.tolist()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ResolutionWarning)
                ds = solve_sections([secs[station]], OMEGA, parallel=False)
            for k, r in enumerate(mine):
                if r["answered"] == "0":
                    refused += 1
                    continue
                assert int(ds.body_panels.values[0, k]) == int(r["body_panels"]), (hull, station, OMEGA[k])
                assert bool(ds.resolved.values[0, k])
                for name, prefix in (("added_mass", "a"), ("radiation_damping", "b")):
                    now = [float(ds[name].values[0, k, ["sway", "heave", "roll"].index(i), ["sway", "heave", "roll"].index(j)])
                           for i, j in entries]
                    before = [float(r[f"{prefix}_{i}_{j}"]) for i, j in entries]
                    # to rounding (1e-12 of the largest entry): the core's assembly and LU sum in
                    # another order since its speed work
                    scale = 1e-12 * max(abs(v) for v in before)
                    assert np.allclose(now, before, rtol=0.0, atol=scale), (hull, station, OMEGA[k], name, now, before)
    assert refused >= 10, refused


def _wide(hull):
    case = st.Case.read(ROOT / "hulls" / hull / "case.toml")
    return dataclasses.replace(case, speeds=[0.0, 5.0], wave_directions=[180.0, 90.0], omega=np.linspace(0.2, 3.5, 23))


@pytest.mark.parametrize("hull", ["catamaran", "seed002_swath"])
def test_shipped_twin_hulls_solve_over_a_wide_range_with_the_flags_carried_through(hull, tmp_path):
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        ds = st.solve(_wide(hull), method="grid")
    for name in ("rao", "added_mass", "radiation_damping", "excitation_force"):
        if name in ds:
            assert np.all(np.isfinite(ds[name].values)), name
    messages = [str(r.message) for r in rec if issubclass(r.category, ResolutionWarning)]
    n = int(ds.attrs["unresolved_sections"])
    assert n > 0 and len(messages) == len(set(ds.attrs["unresolved_station"].tolist()))
    assert int(ds.attrs["grid_unresolved"].sum()) == n
    # refinement near the unresolved peaks stays bounded (frequency_grid.MAX_ROUNDS, MAX_NODES per band)
    assert ds.attrs["grid_nodes"].max() <= 2 * 400
    # the flags survive the results file
    back = read_results(write_results(ds, tmp_path / "r.nc"))
    assert int(back.attrs["unresolved_sections"]) == n
    assert np.array_equal(np.atleast_1d(back.attrs["unresolved_station"]), ds.attrs["unresolved_station"])
    assert np.array_equal(np.atleast_1d(back.attrs["unresolved_omega_e"]), ds.attrs["unresolved_omega_e"])


def test_exact_path_answers_the_catamarans_piston_resonance_and_names_its_stations():
    case = st.Case.read(ROOT / "hulls" / "catamaran" / "case.toml")
    case = dataclasses.replace(case, wave_directions=[90.0], omega=[2.0, 2.5, 3.0])
    with pytest.warns(ResolutionWarning, match=r"station 14: omega_e = 2\.5 rad/s"):
        ds = st.solve(case, method="exact")
    assert np.all(np.isfinite(ds.rao.values))
    flagged = set(zip(ds.attrs["unresolved_station"].tolist(), ds.attrs["unresolved_omega_e"].tolist()))
    assert {(14, 2.5), (26, 2.5)} <= flagged and len(flagged) == ds.attrs["unresolved_sections"]


def test_single_section_api_flags_and_warns_too():
    sec = _sections("catamaran")[14]
    with pytest.warns(ResolutionWarning, match=r"^section: omega_e = 2\.5 rad/s"):
        rad = st.radiation(sec, [2.0, 2.5])
    assert rad.resolved.values.tolist() == [True, False]
    assert np.all(rad.energy_mismatch.values <= TOLERANCE) and rad.panel_disagreement.values[1] > 0.05
    with pytest.warns(ResolutionWarning, match=r"^section: omega_e = 2\.5 rad/s"):
        dif = st.diffraction(sec, [2.5], 2.5**2 / G, 90.0)
    assert dif.resolved.values.tolist() == [False] and np.all(np.isfinite(dif.diffraction_force.values))
