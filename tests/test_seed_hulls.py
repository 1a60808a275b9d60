"""The seed ships' shipped hulls (hulls/seed*/, made by hulls/make_seed_hulls.py) against the
particulars the seed papers publish, their loading conditions, their fins against seed 000's
tables, their long-wave limits, and the generator reproducing the shipped files.

Targets of the generator (L, B, T, C_P, C_M, LCB, C_W, ...) must be met to their tolerance;
particulars the hull only follows from its parent are held to the accuracy a design study would
accept (2 %, or 0.1 % L for positions) and stay strict xfails with their numbers where they miss.
"""

import importlib.util
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from striptheory.geometry.hull import Hull
from striptheory.workflow import seeds
from striptheory.workflow.case import Case
from striptheory.workflow.solve import fins_from_case, solve

ROOT = Path(__file__).resolve().parents[1]
S000, S001 = ROOT / "hulls" / "seed000_series60_cb065", ROOT / "hulls" / "seed001_passenger_boat"
SHIP_A, SHIP_B = ROOT / "hulls" / "seed003_ship_a", ROOT / "hulls" / "seed003_ship_b"
FOLLOWS = 0.02  # relative accuracy asked of particulars the generator does not target


def _hydrostatics(folder, name="case.toml"):
    case = Case.read(folder / name)
    return case, case.hydrostatics()


# --- seed 000 ---------------------------------------------------------------------------------


def test_seed000_hull_meets_table1_targets():
    case, hs = _hydrostatics(S000)
    L = case.hull.length
    assert (L, hs.draught) == (2.258, 0.125) and hs.beam_waterline == pytest.approx(0.311, rel=1e-4)
    assert hs.cp == pytest.approx(0.661, abs=1e-4) and hs.cm == pytest.approx(0.982, abs=1e-4)
    assert 0.5 * L - hs.lcb == pytest.approx(0.0113, abs=1e-4 * L)
    assert hs.cb == pytest.approx(0.650, abs=0.002)            # C_P C_M = 0.6491
    assert hs.volume == pytest.approx(0.0570, rel=FOLLOWS)


def test_seed000_waterplane_area_and_centre_follow_table1():
    case, hs = _hydrostatics(S000)
    assert hs.waterplane_area == pytest.approx(0.525, rel=FOLLOWS)           # 0.5304: +1.0 %
    assert 0.5 * case.hull.length - hs.lcf == pytest.approx(0.0598, abs=1e-3 * case.hull.length)


@pytest.mark.xfail(strict=True, reason="waterplane inertia about G 0.1518 m4 against Table 1's 0.1420 (+6.9 %): "
                   "the C_B 0.80 parent's full waterline ends, moved by the station shifts, stay fuller than the "
                   "C_B 0.65 parent's (docs/seeds/hulls.md)")
def test_seed000_waterplane_inertia_follows_table1():
    case, hs = _hydrostatics(S000)
    i_g = hs.longitudinal_inertia + hs.waterplane_area * (hs.lcf - case.mass.cog[0]) ** 2
    assert i_g == pytest.approx(0.1420, rel=FOLLOWS)


@pytest.mark.xfail(strict=True, reason="L_WL 2.258 m against Table 1's 2.296 m (-1.7 %): the parent has no "
                   "waterline aft of the AP")
def test_seed000_waterline_length_follows_table1():
    _, hs = _hydrostatics(S000)
    assert hs.length_waterline == pytest.approx(2.296, rel=0.5 * FOLLOWS)


KGF = seeds.KGF


def _fin_delta(folder, name, froude):
    case = Case.read(folder / name)
    fins = fins_from_case(case)
    speed = froude * np.sqrt(case.g * case.hull.length)
    from striptheory.appendages.fins import fin_terms

    terms = fin_terms(fins, [speed], [180.0], [5.0], rho=case.rho, g=case.g)
    return seeds.vugts_fin_increments(terms)


def test_shipped_fin_a_changes_g_and_c_as_vugts_table2():
    # Table 2 (Fn 0.25): g 25.5 -> 27.8, C 143.2 -> "140.?", c and G unchanged
    d = _fin_delta(S000, "fin_a.toml", 0.25)
    assert float(d["g"][0, 0, 0]) == pytest.approx(27.8 - 25.5, abs=0.1)
    assert 140.0 <= 143.2 + float(d["C"][0, 0, 0]) < 141.0
    assert float(d["c"][0, 0, 0]) == 0.0 and float(d["G"][0, 0, 0]) == 0.0


def test_shipped_controllable_fins_change_g_and_c_as_vugts_table5_within_the_lift_slope():
    # Table 5 (Fn 0.20, tabulated slope 2.94): g 25.5 -> 27.66, C 143.2 -> 141.2; the shipped case uses
    # the lifting-line slope 2.988 (+1.6 %), so the increments are 1.6 % larger
    d = _fin_delta(S000, "fixed_fins.toml", 0.20)
    assert float(d["g"][0, 0, 0]) / (27.66 - 25.5) == pytest.approx(2.988 / 2.94, rel=0.005)
    assert float(d["C"][0, 0, 0]) / (141.2 - 143.2) == pytest.approx(2.988 / 2.94, rel=0.03)


# --- seed 001 ---------------------------------------------------------------------------------


def test_seed001_hull_has_table1_waterplane_and_block_coefficient():
    hull = Case.read(S001 / "case.toml").hull
    hs = hull.hydrostatics(0.124, rho=1000.0)
    assert (hull.length, hs.beam_waterline) == (2.4, pytest.approx(0.412))
    assert hs.waterplane_area == pytest.approx(0.798, rel=1e-5) and hs.cb == pytest.approx(0.581, abs=1e-5)


def test_seed001_floats_at_the_trial_draughts_with_the_trial_displacement():
    # 74.8 kg with the trim 0.022 m: the published d_f 0.117 and d_a 0.139 m follow (to their 1 mm digits)
    case, hs = _hydrostatics(S001)
    assert hs.draught_fp == pytest.approx(0.117, abs=1e-3) and hs.draught_ap == pytest.approx(0.139, abs=1e-3)
    assert hs.gm_t == pytest.approx(0.032, abs=1e-4)


def test_seed001_pitch_natural_period_is_the_ballasted_09_s():
    case = Case.read(S001 / "case.toml")
    at_rest = replace(case, speeds=[0.0], omega=np.linspace(5.0, 9.0, 9), fins=[])
    period = float(solve(at_rest)["natural_period"].sel(dof="pitch").values[0])
    assert period == pytest.approx(0.9, abs=0.005)


# --- seed 003 ---------------------------------------------------------------------------------


@pytest.mark.parametrize("folder, particulars", [
    (SHIP_A, dict(B=32.2, T=10.4, cb=0.53, cx=0.94, gm=1.28)),
    (SHIP_B, dict(B=13.7, T=4.5, cb=0.46, cx=0.75, gm=1.33)),
])
def test_seed003_ships_meet_table2(folder, particulars):
    _, hs = _hydrostatics(folder)
    assert hs.beam_waterline == pytest.approx(particulars["B"], rel=1e-3) and hs.draught == particulars["T"]
    assert hs.cb == pytest.approx(particulars["cb"], abs=0.002)
    assert hs.cm == pytest.approx(particulars["cx"], abs=0.001)
    assert hs.cp == pytest.approx(particulars["cb"] / particulars["cx"], abs=0.001)
    assert hs.gm_t == pytest.approx(particulars["gm"], abs=1e-3)


def test_ship_b_has_an_immersed_transom_and_table2_waterline_length():
    case, hs = _hydrostatics(SHIP_B)
    transom = case.hull.immersed_transom(case.draught)
    assert transom is not None and transom.area / hs.midship_area == pytest.approx(0.10, rel=1e-3)
    assert hs.length_waterline == pytest.approx(124.4, rel=1e-9)


@pytest.mark.xfail(strict=True, reason="L_WL 270.5 m against Table 2's 274.3 m (-1.4 %): L_pp 268 m (the length "
                   "Table 3's omega_e fits) and the S-175's short stern overhang")
def test_ship_a_waterline_length_follows_table2():
    _, hs = _hydrostatics(SHIP_A)
    assert hs.length_waterline == pytest.approx(274.3, rel=0.5 * FOLLOWS)


def test_ship_a_station2_point_is_where_table3_incident_phases_put_it_from_g():
    # the case's point (station 2 waterline, weather side) lies (x + y) = 0.4555 L from G
    case = Case.read(SHIP_A / "case.toml")
    point = next(p for p in case.points if p.name == "station 2 weather")
    L = case.hull.length
    assert point.x == pytest.approx(0.9 * L) and point.z == case.draught
    assert ((point.x - case.mass.cog[0]) + point.y) / L == pytest.approx(0.4555, abs=1e-4)
    from striptheory.seakeeping.relative_motion import waterline_points

    (_, y, _), = waterline_points(case.hull, case.draught, [point.x]).values()
    assert point.y == pytest.approx(y, abs=1e-3)


# --- limits -----------------------------------------------------------------------------------


def test_seed000_in_long_waves_rides_them_with_and_without_fixed_fins():
    # lambda/L 25: heave 1 per amplitude and pitch 1 per slope (Vugts' controlled law linearised at a
    # fixed pitch amplitude is no law for long waves: its fin angle stays 1.1 alpha_max - l w theta_a/U)
    case = Case.read(S000 / "fixed_fins.toml")
    case = replace(case, omega=np.sqrt(2 * np.pi * case.g / (25 * case.hull.length)) * np.array([1.0]), fins=[])
    bare = solve(case)
    fins = fins_from_case(Case.read(S000 / "fixed_fins.toml"))
    for ds in (bare, seeds.with_fins(bare, fins)):
        assert abs(ds["rao"].sel(dof="heave").item()) == pytest.approx(1.0, abs=0.01)
        assert abs(ds["rao"].sel(dof="pitch").item()) == pytest.approx(1.0, abs=0.01)


# --- the generator reproduces the shipped files -------------------------------------------------


def _builder():
    spec = importlib.util.spec_from_file_location("make_seed_hulls", ROOT / "hulls" / "make_seed_hulls.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("folder", ["seed000_series60_cb065", "seed001_passenger_boat"])
def test_make_seed_hulls_regenerates_the_shipped_hull(folder):
    module = _builder()
    build = module.BUILDERS[folder][0]
    hull = build()[0]
    shipped = Hull.read(ROOT / "hulls" / folder / "hull.csv")
    tolerance = 1e-7 * 1.01
    assert np.allclose(hull.x, shipped.x, atol=tolerance)
    for a, b in zip(hull.stations, shipped.stations):
        assert a[0].shape == b[0].shape and np.allclose(a[0], b[0], atol=tolerance)
