"""The parametric hull generator (geometry.parent_variation): each step against what it must keep
and what it must reach, on closed-form parametric hulls and the shipped Series 60 parent."""

from pathlib import Path

import numpy as np
import pytest

from striptheory.errors import GeometryError, InputError
from striptheory.geometry import parent_variation as pv
from striptheory.geometry.hull import Hull
from striptheory.geometry.section import Section
from striptheory.geometry.variation import half_body_form

SERIES60 = Path(__file__).resolve().parents[1] / "hulls" / "series60" / "series60_cb080_offsets.csv"
T60 = 7.50277


def _form(**kw):
    args = dict(entrance=2.0, run=3.0, section=3.0, n_stations=81, n_points=41)
    args.update(kw)
    return pv.parametric_hull(100.0, 16.0, 5.0, 9.0, **args)


@pytest.mark.parametrize("entrance, run, section", [(2.0, 3.0, 3.0), (1.5, 6.0, 2.0), (4.0, 4.0, 5.0)])
def test_parametric_hull_has_its_closed_form_coefficients(entrance, run, section):
    hs = _form(entrance=entrance, run=run, section=section).hydrostatics(5.0)
    cw = 1 - 0.5 / (run + 1) - 0.5 / (entrance + 1)
    assert hs.cw == pytest.approx(cw, rel=2e-4)
    assert hs.cm == pytest.approx(section / (section + 1), rel=2e-3)   # 41-point polygon sections
    assert hs.cp == pytest.approx(cw, rel=2e-3)                        # a separable form: C_P = C_W
    assert hs.beam_waterline == pytest.approx(16.0) and hs.length_waterline == pytest.approx(100.0)


def test_keel_rise_leaves_the_waterplane_and_lowers_the_aft_sections():
    flat, risen = _form(), _form(keel_rise=0.8, keel_rise_start=0.3)
    a, b = flat.hydrostatics(5.0), risen.hydrostatics(5.0)
    assert b.waterplane_area == pytest.approx(a.waterplane_area, rel=1e-12)
    assert b.volume < a.volume and b.lcb > a.lcb
    fore = flat.x > 0.5 * flat.length
    assert all(np.array_equal(s[0], t[0]) for s, t, f in zip(flat.stations, risen.stations, fore) if f)


def test_one_lackenby_step_changes_the_half_body_cp_by_a_cp_times_one_minus_twice_the_centroid():
    hull = _form()
    before = half_body_form(hull, 5.0)
    for a in (-0.2, 0.15):
        after = half_body_form(pv._shift(hull, "fore", a), 5.0)
        cp, xc = before["fore"]
        assert after["fore"][0] - cp == pytest.approx(a * cp * (1 - 2 * xc), rel=2e-3)
        assert after["aft"] == pytest.approx(before["aft"], rel=1e-12)    # the other half is untouched


def test_vary_form_reaches_cp_and_lcb_keeping_lpp_midship_and_ends():
    parent = Hull.read(SERIES60)
    target_cp, target_lcb = 0.70, 0.49 * parent.length
    varied = pv.vary_form(parent, cp=target_cp, lcb=target_lcb, draught=T60)
    hs, hp = varied.hydrostatics(T60), parent.hydrostatics(T60)
    assert hs.cp == pytest.approx(target_cp, abs=pv.FORM_TOLERANCE)
    assert hs.lcb == pytest.approx(target_lcb, abs=pv.FORM_TOLERANCE * parent.length)
    assert hs.midship_area == pytest.approx(hp.midship_area, rel=1e-6)
    assert varied.length == parent.length and varied.x[0] == parent.x[0] and varied.x[-1] == parent.x[-1]
    assert hs.beam_waterline == pytest.approx(hp.beam_waterline, rel=1e-9)
    assert np.allclose(varied.x, parent.x, atol=0.02 * parent.length)  # near the parent's stations again


def test_a_cb080_parent_reaches_cp_066_in_steps():
    # 0.806 -> 0.661: far beyond one linear Lackenby shift (|a| would exceed 1)
    varied = pv.vary_form(Hull.read(SERIES60), cp=0.661, lcb=0.495 * 121.92, draught=T60)
    assert varied.hydrostatics(T60).cp == pytest.approx(0.661, abs=pv.FORM_TOLERANCE)


def test_midship_coefficient_is_set_exactly_keeping_the_waterline():
    hull = Hull.read(SERIES60)
    narrowed = pv.set_midship_coefficient(hull, 0.95, T60)
    hs, hp = narrowed.hydrostatics(T60), hull.hydrostatics(T60)
    assert hs.cm == pytest.approx(0.95, abs=1e-6)
    assert hs.waterplane_area == pytest.approx(hp.waterplane_area, rel=1e-9)
    w = narrowed.metadata["midship_narrowing_w"]
    mid = int(np.argmin(np.abs(hull.x - 0.5 * hull.length)))
    keel = hull.stations[mid][0][0]
    assert narrowed.stations[mid][0][0, 0] == pytest.approx(keel[0] * (1 - w * (1 - keel[1] / T60) ** 4))


def test_midship_coefficient_cannot_be_raised():
    with pytest.raises(GeometryError, match="can only be lowered"):
        pv.set_midship_coefficient(Hull.read(SERIES60), 0.999, T60)


def test_transom_has_the_wanted_area_and_leaves_the_fore_body():
    parent = _form(keel_rise=0.8, keel_rise_start=0.3)
    cut = pv.cut_transom(parent, 0.12, 5.0)
    hs = cut.hydrostatics(5.0)
    transom = cut.immersed_transom(5.0)
    assert cut.has_transom and transom is not None and cut.x[0] == 0.0
    assert transom.area / hs.midship_area == pytest.approx(0.12, rel=1e-6)
    assert transom.draught < 5.0   # the keel rises: the transom is not immersed to the full draught
    fore_parent = [s[0] for x, s in zip(parent.x, parent.stations) if x >= 50.0]
    fore_cut = [s[0] for x, s in zip(cut.x, cut.stations) if x >= 50.0]
    assert len(fore_parent) == len(fore_cut) and all(np.array_equal(a, b) for a, b in zip(fore_parent, fore_cut))
    with pytest.raises(GeometryError, match="already has"):
        pv.cut_transom(cut, 0.05, 5.0)


def test_bulb_section_at_the_fp_is_the_ellipse_and_the_solver_accepts_every_station():
    parent = _form(entrance=2.0)                       # zero breadth at the FP
    bulb = pv.Bulb(breadth=0.18, height=0.5, protrusion=0.03, fairing=0.1)
    bulbous = pv.add_bulb(parent, bulb, 5.0)
    fp = int(np.flatnonzero(np.isclose(bulbous.x, 100.0))[0])
    area = pv.immersed_area(bulbous.stations[fp][0], 5.0)
    b, h = 0.5 * 0.18 * 16.0, 0.5 * 0.5 * 5.0
    stem = pv.STEM_HALF_BREADTH * 16.0
    # the FP had no area of its own: the ellipse, and the thin stem above it to the waterline
    assert area == pytest.approx(np.pi * b * h + 2 * stem * (5.0 - 2 * h), rel=2e-3)
    assert bulbous.x[-1] == pytest.approx(103.0) and np.sum(bulbous.x > 100.0) == 4
    far = bulbous.x < 100.0 - 10.0
    assert all(np.array_equal(a[0], c[0]) for a, c, f in zip(parent.stations, bulbous.stations, far) if f)
    for station in bulbous.underwater_sections(5.0):
        if station.contours:
            Section(station.contours)
    assert bulbous.hydrostatics(5.0).volume > parent.hydrostatics(5.0).volume


def test_generated_hull_meets_every_target_in_order():
    spec = pv.HullSpec(name="test ship", length=150.0, beam=22.0, draught=8.0, cp=0.62, lcb=0.485 * 150.0, cm=0.96,
                       bulb=pv.Bulb(breadth=0.15, height=0.5))
    hull, steps = pv.generate_hull(Hull.read(SERIES60), T60, spec)
    hs = hull.hydrostatics(8.0)
    assert (hull.length, hs.beam_waterline) == (150.0, pytest.approx(22.0))
    assert hs.cp == pytest.approx(0.62, abs=pv.FORM_TOLERANCE) and hs.cm == pytest.approx(0.96, abs=2e-4)
    assert hs.lcb == pytest.approx(0.485 * 150.0, abs=pv.FORM_TOLERANCE * 150.0)
    assert steps["midship_narrowing_w"] > 0 and hull.name == "test ship"


@pytest.mark.parametrize("kwargs, error, match", [
    (dict(length=-1.0), InputError, "length"),
    (dict(cp=1.2), InputError, "cp"),
    (dict(lcb=10.0), InputError, "lcb"),
    (dict(transom_area_ratio=1.5), InputError, "area_ratio"),
])
def test_bad_targets_raise_errors_naming_the_value(kwargs, error, match):
    spec = dict(name="bad", length=100.0, beam=15.0, draught=6.0)
    spec.update(kwargs)
    with pytest.raises(error, match=match):
        pv.generate_hull(Hull.read(SERIES60), T60, pv.HullSpec(**spec))


def test_bulb_fractions_are_checked():
    with pytest.raises(InputError, match="breadth"):
        pv.Bulb(breadth=0.0, height=0.5)
    with pytest.raises(InputError, match="protrusion"):
        pv.Bulb(breadth=0.2, height=0.5, protrusion=0.3)
