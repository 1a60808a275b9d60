"""Regenerate the seed ships' hull files with striptheory.geometry.parent_variation (docs/seeds/hulls.md).

Run from the repository root: python hulls/make_seed_hulls.py. Every target below is a published
particular of the seed paper (numbers from /work/shared/seeds/tables.md) or an assumption named in
the hull folder's README; nothing here looks at any computed motion.

- seed000_series60_cb065: the shipped Series 60 C_B 0.80 parent (hulls/series60) scaled to Vugts'
  model (Table 1), C_M 0.982, C_P 0.661, LCB 0.0113 m aft of Lpp/2.
- seed001_passenger_boat: Takagi's model (Table 1) has no published lines: parametric_hull with
  waterline and section exponents solved so that C_W and C_B are Table 1's at d = 0.124 m.
- seed003_ship_a: the shipped S-175 (hulls/s175, a container ship with a small bulb and a cruiser
  stern) scaled to Ship A (Table 2), C_M 0.94, C_P 0.53 / 0.94, an elliptic bulb, LCB where the
  phases of Table 3's incident-wave column put the centre of gravity.
- seed003_ship_b: Ship B (Table 2) from parametric_hull (C_M 0.75, rising keel aft) with a
  transom cut, C_P 0.46 / 0.75 and an assumed LCB.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))

from striptheory.geometry import parent_variation as pv  # noqa: E402
from striptheory.geometry.hull import Hull  # noqa: E402
from striptheory.seakeeping.relative_motion import waterline_points  # noqa: E402

HULLS = ROOT / "hulls"

# Series 60 C_B 0.80 parent as shipped (hulls/series60/case.toml)
SERIES60 = (HULLS / "series60" / "series60_cb080_offsets.csv", 7.50277)
S175 = (HULLS / "s175" / "s175_stations.csv", 9.5)

# Seed 003 Ship A: Lpp is the length the omega_e column of Table 3 fits (265-270 m; tables.md);
# Table 2's 274.3 m is the waterline length. Station 2 is 0.1 Lpp aft of the FP.
SHIP_A_LPP = 268.0
#: (x + y) / L of the station-2 point from G, from the incident-wave phases of Table 3 (six rows
#: agree to +-0.001; tests/test_relative_seed003.py): fixes where G lies, which the paper omits.
SHIP_A_POINT_FROM_G = 0.4555


def seed000():
    parent = Hull.read(SERIES60[0])
    spec = pv.HullSpec(name="seed 000 Series 60 CB 0.65 model (generated)", length=2.258, beam=0.311,
                       draught=0.125, cp=0.661, cm=0.982, lcb=0.5 * 2.258 - 0.0113)
    return pv.generate_hull(parent, SERIES60[1], spec)


def seed001():
    length, beam, draught = 2.400, 0.412, 0.124
    cw_target = 0.798 / (length * beam)
    cb_target = 0.581
    run, section = cw_target / (1 - cw_target), (cb_target / cw_target) / (1 - cb_target / cw_target)
    for _ in range(20):  # the stations' integrals differ slightly from the closed forms
        hull = pv.parametric_hull(length, beam, draught, 0.200, entrance=run, run=run, section=section,
                                  n_stations=41, n_points=31, name="seed 001 passenger-boat model (parametric)")
        hs = hull.hydrostatics(draught)
        if abs(hs.cw - cw_target) < 1e-6 and abs(hs.cb - cb_target) < 1e-6:
            break
        cw, cm = hs.cw, hs.cb / hs.cw
        run *= (cw_target / (1 - cw_target)) / (cw / (1 - cw))
        cm_target = cb_target / cw_target
        section *= (cm_target / (1 - cm_target)) / (cm / (1 - cm))
    return hull, {"waterline_exponent": run, "section_exponent": section}


def seed003_ship_a():
    parent = Hull.read(S175[0])
    L = SHIP_A_LPP
    bulb = pv.Bulb(breadth=0.17, height=0.55, protrusion=0.0, fairing=0.1)
    lcb = 0.46 * L
    for _ in range(4):  # G from the station-2 point, whose half-breadth depends on the hull a little
        spec = pv.HullSpec(name="seed 003 Ship A (generated)", length=L, beam=32.2, draught=10.4,
                           cp=0.53 / 0.94, cm=0.94, lcb=lcb, bulb=bulb)
        hull, steps = pv.generate_hull(parent, S175[1], spec)
        (_, y, _), = waterline_points(hull, 10.4, [0.9 * L]).values()
        new = 0.9 * L - (SHIP_A_POINT_FROM_G * L - y)
        if abs(new - lcb) < 1e-4:
            break
        lcb = new
    steps["station2_half_breadth"] = y
    return hull, steps


def seed003_ship_b():
    L, B, T = 124.4, 13.7, 4.5
    parent = pv.parametric_hull(L, B, T, 9.0, entrance=1.5, run=8.0, section=3.0, keel_rise=0.9,
                                keel_rise_start=0.2, n_stations=41, name="parametric combatant parent")
    spec = pv.HullSpec(name="seed 003 Ship B (generated)", length=L, beam=B, draught=T, cp=0.46 / 0.75,
                       lcb=0.49 * L, transom_area_ratio=0.10)
    return pv.generate_hull(parent, T, spec)


def write(hull: Hull, folder: str, header: list[str]) -> Path:
    path = HULLS / folder / "hull.csv"
    path.parent.mkdir(exist_ok=True)
    digits = 7 if hull.length < 10 else 4     # 0.1 mm at model scale, 0.1 mm full scale
    stations = [[np.round(c, digits) for c in st] for st in hull.stations]
    out = Hull(np.round(hull.x, digits), stations, length=hull.length, name=hull.name,
               metadata={"header": header})
    out.write(path)
    return path


BUILDERS = {
    "seed000_series60_cb065": (seed000, 0.125, "Series 60 C_B 0.80 parent (hulls/series60) varied to seed 000 Table 1"),
    "seed001_passenger_boat": (seed001, 0.124, "parametric form fitted to seed 001 Table 1 (C_W, C_B)"),
    "seed003_ship_a": (seed003_ship_a, 10.4, "S-175 (hulls/s175) varied to seed 003 Table 2 Ship A"),
    "seed003_ship_b": (seed003_ship_b, 4.5, "parametric combatant varied to seed 003 Table 2 Ship B"),
}


def main(names=None):
    for folder, (build, draught, what) in BUILDERS.items():
        if names and folder not in names:
            continue
        hull, steps = build()
        header = [f"{hull.name}: GENERATED by hulls/make_seed_hulls.py ({what}); not the real lines.",
                  "See README.md in this folder for the targets, the assumptions and how far it is from the ship."]
        path = write(hull, folder, header)
        hs = Hull.read(path).hydrostatics(draught)
        print(f"{folder}: {path.relative_to(ROOT)}  {len(hull.x)} stations")
        print(f"  steps: {steps}")
        print(f"  T {draught} m: volume {hs.volume:.6g} m3, C_B {hs.cb:.4f}, C_P {hs.cp:.4f}, C_M {hs.cm:.4f}, "
              f"C_W {hs.cw:.4f}, A_WL {hs.waterplane_area:.6g} m2, LCB {hs.lcb:.6g} m "
              f"({(hs.lcb - 0.5 * hull.length) / hull.length * 100:+.3f} % Lpp), LCF {hs.lcf:.6g} m, "
              f"I_L(LCF) {hs.longitudinal_inertia:.6g} m4, L_WL {hs.length_waterline:.6g} m, KB {hs.kb:.5g} m, "
              f"KMt {hs.kmt:.6g} m, KMl {hs.kml:.6g} m")


if __name__ == "__main__":
    main(sys.argv[1:])
