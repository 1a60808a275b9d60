"""Waterline cut, resampling and hull features, with property tests on random geometry."""

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from striptheory.geometry.curves import resample_polyline
from striptheory.geometry.hull import Hull


def shoelace(points):
    """Area and z-centroid of a closed polygon (written here, independently of the hull module)."""
    y, z = points[:, 0], points[:, 1]
    y1, z1 = np.roll(y, -1), np.roll(z, -1)
    cross = y * z1 - y1 * z
    area = cross.sum() / 2
    return area, ((z + z1) * cross).sum() / (6 * area)


def closed_half(contour):
    """Half contour keel -> waterline closed along the waterline and the centreline."""
    return np.vstack([contour, [[0.0, contour[-1, 1]]]])


@st.composite
def half_contours(draw):
    n = draw(st.integers(3, 30))
    dz = np.array(draw(st.lists(st.floats(0.01, 1.0), min_size=n - 1, max_size=n - 1)))
    z = np.concatenate([[0.0], np.cumsum(dz)])
    y = np.array([0.0] + draw(st.lists(st.floats(0.01, 3.0), min_size=n - 1, max_size=n - 1)))
    return np.column_stack([y, z])


@given(half_contours(), st.integers(0, 40))
@settings(max_examples=60, deadline=None)
def test_resampling_keeps_section_area_and_centroid(contour, extra):
    resampled = resample_polyline(contour, n_points=len(contour) + extra)
    assert resampled[0] == pytest.approx(contour[0]) and resampled[-1] == pytest.approx(contour[-1])
    a0, c0 = shoelace(closed_half(contour))
    a1, c1 = shoelace(closed_half(resampled))
    assert a1 == pytest.approx(a0, rel=1e-9, abs=1e-12)
    assert c1 == pytest.approx(c0, rel=1e-9, abs=1e-12)


def test_thinning_a_dense_semicircle_keeps_its_area_to_the_chord_error():
    # 400 points on a quarter circle thinned to 48: inscribed-polygon error about (pi/2/47)^2/6 ~ 2e-4.
    t = np.linspace(-np.pi / 2, 0.0, 400)
    quarter = np.column_stack([np.cos(t), np.sin(t)])
    resampled = resample_polyline(quarter, 48)
    assert len(resampled) == 48
    area, _ = shoelace(closed_half(resampled))
    assert area == pytest.approx(np.pi / 4, rel=5e-4)
    # denser near the waterline end than at mid-girth
    steps = np.hypot(*np.diff(resampled, axis=0).T)
    assert steps[-1] < steps[len(steps) // 2]


def wigley_station(x, beam=0.3, length=3.0, draught=0.1875, n=81):
    """A Wigley I station straight from the equation (independent of Hull.wigley)."""
    xi = 2 * x / length - 1
    zeta = np.linspace(1.0, 0.0, n)
    eta = (1 - zeta**2) * (1 - xi**2) * (1 + 0.2 * xi**2) + zeta**2 * (1 - zeta**8) * (1 - xi**2) ** 4
    pts = np.column_stack([np.maximum(eta, 0) * beam / 2, draught * (1 - zeta)])
    return np.vstack([pts, [pts[-1, 0], 0.25]])


BASE_X = np.linspace(0.0, 3.0, 41)
FIELDS = ("volume", "lcb", "kb", "waterplane_area", "lcf", "bm_t", "bm_l")
BASE = Hull.from_stations(BASE_X, [wigley_station(x) for x in BASE_X], length=3.0).hydrostatics(0.1875)


@given(st.lists(st.floats(0.001, 2.999), min_size=1, max_size=6, unique=True))
@example([1.8])   # found by hypothesis: a station 2e-16 m from linspace's 1.7999999999999998
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_hydrostatics_unchanged_by_adding_redundant_stations_from_the_hull_surface(extra):
    x = np.union1d(BASE_X, np.round(extra, 6))
    hs = Hull.from_stations(x, [wigley_station(v) for v in x], length=3.0).hydrostatics(0.1875)
    for name in FIELDS:
        assert getattr(hs, name) == pytest.approx(getattr(BASE, name), rel=1e-4), name


@given(st.lists(st.floats(0.001, 99.999), min_size=1, max_size=8, unique=True))
@settings(max_examples=20, deadline=None)
def test_box_hydrostatics_exactly_unchanged_by_extra_identical_stations(extra):
    box = Hull.box(100.0, 20.0, 10.0)
    more = box.with_stations(extra)
    a, b = box.hydrostatics(5.0, trim=0.5), more.hydrostatics(5.0, trim=0.5)
    for name in FIELDS:
        assert getattr(b, name) == pytest.approx(getattr(a, name), rel=1e-12), name
    # the ruled surface twists slightly at the bilge corners of a trimmed box (about 1e-7 of it)
    assert b.wetted_surface == pytest.approx(a.wetted_surface, rel=1e-6)


def test_underwater_contours_carry_the_hydrostatic_section_area():
    hull = Hull.read("hulls/s175/s175_stations.csv")
    for sec in hull.underwater_sections(9.5):
        if not sec.contours:
            continue
        c = sec.contours[0]
        assert c[0, 0] == 0.0 and c[-1, 1] == 0.0 and np.all(c[:, 1] <= 1e-12)
        area, _ = shoelace(closed_half(c))
        assert 2 * area == pytest.approx(sec.area, rel=1e-9)


@pytest.mark.parametrize("n_points", [48, None])
def test_kept_underwater_sections_equal_a_fresh_cut_and_are_read_only(n_points):
    hull = Hull.read("hulls/s175/s175_stations.csv")
    first = hull.underwater_sections(9.5, 0.3, n_points=n_points)
    again = hull.underwater_sections(9.5, 0.3, n_points=n_points)
    fresh = Hull.read("hulls/s175/s175_stations.csv").underwater_sections(9.5, 0.3, n_points=n_points)
    assert again is not first                      # a list of its own; the stations are shared
    for a, b in zip(again, fresh):
        fields = lambda s: (s.index, s.x, s.beam, s.draught, s.area, s.girth, s.waterline_inertia, s.kinds)  # noqa: E731
        assert fields(a) == fields(b) and len(a.contours) == len(b.contours)
        for ca, cb in zip(a.contours, b.contours):
            assert np.array_equal(ca, cb) and not ca.flags.writeable


def test_zero_breadth_end_stations_give_empty_contours_and_no_transom():
    hull = Hull.wigley(1)
    secs = hull.underwater_sections(0.1875)
    assert secs[0].contours == [] and secs[-1].contours == [] and secs[0].beam == 0.0
    assert not hull.has_transom and hull.x_transom is None


def test_keel_above_the_baseline_is_dry_until_the_waterline_reaches_it():
    stern = np.array([[0.0, 0.5], [0.5, 0.7], [1.0, 1.0]])
    mid = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    hull = Hull.from_stations([0.0, 5.0, 10.0], [stern, mid, mid])
    assert hull.underwater_sections(0.4)[0].contours == []
    sec = hull.underwater_sections(0.6)[0]
    assert sec.draught == pytest.approx(0.1)
    # triangle from (0, 0.5) to (0.25, 0.6) closed by the waterline and centreline
    assert sec.area == pytest.approx(2 * 0.5 * 0.25 * 0.1)


def test_bulb_section_with_half_breadth_not_monotonic_in_z_is_cut_exactly():
    bulb = np.array([[0.0, 0.0], [1.0, 0.5], [1.2, 1.5], [0.4, 2.5], [0.3, 3.5], [0.8, 5.0], [1.0, 6.0]])
    hull = Hull.from_stations([0.0, 1.0], [bulb, bulb])
    sec = hull.underwater_sections(4.0)[0]
    cut = np.vstack([bulb[:5], [[0.3 + 0.5 * 0.5 / 1.5, 4.0]]])
    area, centroid = shoelace(closed_half(cut))
    assert sec.area == pytest.approx(2 * area) and sec.centroid_z == pytest.approx(centroid - 4.0)
    assert sec.beam == pytest.approx(2 * cut[-1, 0])


def test_hard_chine_knuckle_is_kept_in_the_resampled_contour():
    chine = np.array([[0.0, 0.0], [2.0, 0.6], [2.0, 3.0]])     # V bottom with a knuckle, vertical side
    hull = Hull.from_stations([0.0, 1.0], [chine, chine])
    c = hull.underwater_sections(2.0)[0].contours[0]
    assert any(np.allclose(p, [2.0, 0.6 - 2.0]) for p in c)
    area, _ = shoelace(closed_half(c))
    assert 2 * area == pytest.approx(2 * (2.0 * 2.0 - 0.5 * 2.0 * 0.6))


def test_catamaran_demihulls_give_inner_to_outer_contours_and_their_hydrostatics():
    loop = np.array([[3.0, 0.0], [5.0, 0.0], [5.0, 2.0], [3.0, 2.0], [3.0, 0.0]])
    hull = Hull.from_stations([0.0, 10.0, 20.0], [loop] * 3)
    hs = hull.hydrostatics(1.0)
    assert hs.volume == pytest.approx(2 * 2.0 * 1.0 * 20.0)
    assert hs.kb == pytest.approx(0.5)
    assert hs.transverse_inertia == pytest.approx(20.0 * 2 / 3 * (5.0**3 - 3.0**3))
    c = hull.underwater_sections(1.0)[1].contours[0]
    assert c[0] == pytest.approx([3.0, 0.0]) and c[-1] == pytest.approx([5.0, 0.0])
    assert np.all(c[1:-1, 1] < 0)


def test_deck_to_keel_contours_are_turned_keel_up():
    mid = np.array([[1.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
    hull = Hull.from_stations([0.0, 1.0], [mid, mid])
    assert hull.stations[0][0][0] == pytest.approx([0.0, 0.0])


def test_round_off_off_the_centreline_still_makes_a_half_contour():
    # cos(-pi/2) = 6e-17: the keel point of a computed semicircle must count as on y = 0.
    t = np.linspace(-np.pi / 2, 0.0, 200)
    circle = np.vstack([np.column_stack([np.cos(t), 1 + np.sin(t)]), [[1.0, 2.0]]])
    hull = Hull.from_stations([0.0, 1.0], [circle, circle])
    sec = hull.underwater_sections(1.0)[0]
    assert sec.contours[0][0, 0] == 0.0
    assert sec.area == pytest.approx(np.pi / 2, rel=1e-4)      # inscribed 199-gon


def test_transom_is_immersed_only_when_the_waterline_reaches_it():
    # S-175: the aft end station (x = -1.66 m) starts at z = 9.02 m.
    hull = Hull.read("hulls/s175/s175_stations.csv")
    assert hull.immersed_transom(8.9) is None
    transom = hull.immersed_transom(9.5)
    assert transom.x == pytest.approx(-1.6625) and transom.draught == pytest.approx(0.48)
    assert Hull.wigley(1).immersed_transom(0.1875) is None
