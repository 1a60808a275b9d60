"""Every shipped case's points lie on or inside its hull's depth, and its deck points have a
plausible freeboard (hulls/s175/README.md: the S-175 once stopped at z = 11 m, 1.5 m above the
water, and its "FP deck" was wet 195 times an hour in Hs 3 m)."""

from pathlib import Path

import numpy as np
import pytest

from striptheory.workflow.case import Case

HULLS = Path(__file__).resolve().parents[1] / "hulls"
CASES = sorted(p for p in HULLS.glob("*/*.toml"))
#: points above the deck by design (superstructure), named so
SUPERSTRUCTURE = ("bridge", "wheelhouse", "mast")
#: A deck point at least this fraction of Lpp above the calm waterline: the old S-175 "FP deck" had
#: 0.86 % (1.5 m of 175 m), where green water comes aboard in a moderate sea.
MIN_DECK_FREEBOARD = 0.015


def _top(hull, x):
    """Height of the hull's top (the deck at side, m above base) at x, between stations."""
    tops = np.array([max(float(c[:, 1].max()) for c in s) if s else 0.0 for s in hull.stations])
    return float(np.interp(x, hull.x, tops))


def test_the_shipped_cases_are_found():
    assert len(CASES) >= 10 and any(p.parent.name == "s175" for p in CASES)


@pytest.mark.parametrize("path", CASES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_points_lie_within_the_hull_depth_and_deck_points_have_freeboard(path):
    case = Case.read(path)
    L = case.hull.length
    for p in case.points:
        assert min(case.hull.x) - 0.01 * L <= p.x <= max(case.hull.x) + 0.01 * L, f"{path}: {p.name} off the hull"
        if any(word in p.name.lower() for word in SUPERSTRUCTURE):
            assert p.z >= _top(case.hull, p.x), f"{path}: {p.name} is named superstructure but below the deck"
            continue
        top = _top(case.hull, p.x)
        assert p.z <= top + 1e-6 * L, f"{path}: {p.name} at z = {p.z} m is above the hull's depth {top:.3f} m"
        if "deck" in p.name.lower() or p.name.lower() == "bow":
            assert p.z >= top - 0.01 * L, f"{path}: deck point {p.name} at z = {p.z} m is not on the deck ({top:.3f} m)"
            # local calm waterline at the point (trim by the stern positive)
            waterline = case.draught + case.trim * (0.5 - p.x / L)
            assert p.z - waterline >= MIN_DECK_FREEBOARD * L, (
                f"{path}: {p.name} has {p.z - waterline:.2f} m freeboard, below {MIN_DECK_FREEBOARD:.1%} of Lpp")


def test_the_s175_reaches_its_real_depth_with_sheer_and_keeps_its_underwater_body():
    from striptheory.geometry.hull import Hull

    hull = Hull.read(HULLS / "s175" / "s175_stations.csv")
    assert _top(hull, 87.5) == pytest.approx(15.4, abs=1e-3)           # ITTC S-175 depth amidships
    assert _top(hull, 175.0) == pytest.approx(15.4 + 3.4167, abs=1e-3)  # + ICLL standard sheer at the FP
    assert hull.hydrostatics(9.5).volume == pytest.approx(24050, rel=2e-4)   # README's table, unchanged
