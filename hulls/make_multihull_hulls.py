"""Generate the shipped twin hulls: seed 002's SWATH and a catamaran (hulls/README.md).

    PYTHONPATH=python python hulls/make_multihull_hulls.py

SWATH (seed002_swath/README.md): the pod diameter D, the strut thickness t, the strut's plan
fullness p and the strut's position along the pod are solved (four equations, four unknowns) so that
the hull displaces 5246 t at T = 9.01 m with GM_T = 3.15 m and GM_L = 16.95 m at KG = 10.56 m, and
its LCB lies at the LCG (51.0 m aft of the FP), all from seed 002's Table 1. Fixed by choice, not by
the paper: pod length = Lpp, elliptic nose 1.5 D long, parabolic tail 3 D long, struts of constant
plan form from the pod to the deck (14.65 m). Writes hull.csv (station points) and hull.stl in each
folder; prints the dimensions and hydrostatics that the READMEs quote.
"""

from pathlib import Path

import numpy as np
from scipy.optimize import fsolve

from striptheory.geometry.meshes import write_stl
from striptheory.geometry.multihull import catamaran_hull, swath_hull

HERE = Path(__file__).parent
RHO = 1025.0

# seed 002, Table 1
LPP, STRUT_LENGTH, SEPARATION, DEPTH, DRAUGHT = 108.54, 82.49, 24.38, 14.65, 9.01
MASS, KG, GM_T, GM_L, LCG_FROM_FP = 5246e3, 10.56, 3.15, 16.95, 51.0


def swath_dimensions(pod_diameter, strut_thickness, strut_fullness, strut_aft):
    return dict(pod_length=LPP, pod_diameter=pod_diameter, nose_length=1.5 * pod_diameter,
                tail_length=3.0 * pod_diameter, strut_aft=strut_aft, strut_length=STRUT_LENGTH,
                strut_thickness=strut_thickness, strut_fullness=strut_fullness,
                separation=SEPARATION, depth=DEPTH)


def solve_swath():
    lcb = LPP - LCG_FROM_FP

    def residual(v):
        hs = swath_hull(**swath_dimensions(*v)).hydrostatics(DRAUGHT, kg=KG)
        return [hs.volume * RHO / MASS - 1.0, hs.gm_t / GM_T - 1.0, hs.gm_l / GM_L - 1.0, (hs.lcb - lcb) / LPP]

    v, info, ok, msg = fsolve(residual, [5.2, 3.0, 2.2, 15.0], full_output=True)
    if ok != 1:
        raise RuntimeError(f"SWATH dimensions not found: {msg}")
    return swath_dimensions(*np.round(v, 4))


CATAMARAN = dict(length=60.0, demihull_beam=5.0, draught=2.5, depth=5.5, separation=15.0)


def main():
    dims = solve_swath()
    swath = swath_hull(name="seed 002 SWATH", **dims)
    hs = swath.hydrostatics(DRAUGHT, kg=KG)
    print("SWATH:", {k: round(float(v), 4) for k, v in dims.items()})
    print(f"  displacement {hs.displacement / 1e3:.1f} t, LCB {hs.lcb:.3f} m, KB {hs.kb:.3f} m, "
          f"GM_T {hs.gm_t:.3f} m, GM_L {hs.gm_l:.3f} m, Awp {hs.waterplane_area:.2f} m2")
    swath.write(HERE / "seed002_swath" / "hull.csv")
    write_stl(swath, HERE / "seed002_swath" / "hull.stl", n_points=64)
    cat = catamaran_hull(name="catamaran", **CATAMARAN)
    hc = cat.hydrostatics(CATAMARAN["draught"])
    print("catamaran:", CATAMARAN)
    print(f"  displacement {hc.displacement / 1e3:.1f} t, KB {hc.kb:.3f} m, KMt {hc.kmt:.3f} m, "
          f"KMl {hc.kml:.3f} m")
    cat.write(HERE / "catamaran" / "hull.csv")
    write_stl(cat, HERE / "catamaran" / "hull.stl", n_points=64)


if __name__ == "__main__":
    main()
