"""Regenerate s175_stations.csv (project station-points format) from the ShipX section file.

Run from this folder: python convert_shipx.py. Keeps the source file's provenance lines, orders the
sections from aft to forward (x from the AP), and each section's points from the keel up.

The source sections stop at z = 11 m; the ship's depth is 15.4 m (ITTC S-175 particulars). Each
section is continued wall-sided (its half-breadth at z = 11 m) up to the deck at side, 15.4 m plus
the standard sheer of the 1966 Load Line Convention (Reg. 38: parabolic, 50 (L/3 + 10) mm at the
FP and 25 (L/3 + 10) mm at the AP, zero amidships; L = Lpp = 175 m): 18.82 m at the FP, 17.11 m at
the AP (README.md). Nothing below z = 11 m changes, so neither does any hydrostatic value up to
that height.
"""

import csv
from pathlib import Path

LPP = 175.0
DEPTH = 15.4          # moulded depth amidships, m (ITTC S-175)
SOURCE_TOP = 11.0     # the ShipX sections stop here


def standard_sheer(x: float) -> float:
    """ICLL 1966 Reg. 38 standard sheer (m) at x (m from the AP): a parabola from zero amidships."""
    scale = (LPP / 3.0 + 10.0) / 1000.0
    ordinate = 50.0 * scale if x >= LPP / 2 else 25.0 * scale
    return ordinate * ((x - LPP / 2) / (LPP / 2)) ** 2


def deck_at_side(x: float) -> float:
    return DEPTH + standard_sheer(x)


here = Path(__file__).parent
source = here / "s175_shipx_sections.csv"
lines = source.read_text().splitlines()
header = [line for line in lines if line.startswith("#")]
rows = list(csv.DictReader(line for line in lines if not line.startswith("#")))
sections = {}
for row in rows:
    sections.setdefault(float(row["x_from_AP_m"]), []).append(
        (int(row["point_no"]), float(row["y_halfbreadth_m"]), float(row["z_above_base_m"])))
out = header + [
    "# Converted by hulls/s175/convert_shipx.py to the striptheory station-points format: stations ordered",
    "# AP -> FP by x_from_AP_m, points keel -> deck (reverse of point_no). Values unchanged up to z = 11 m;",
    "# above it each section continues wall-sided to the deck at side: depth 15.4 m plus the ICLL 1966",
    "# standard sheer (50 (L/3 + 10) mm at the FP, 25 (L/3 + 10) mm at the AP, parabolic; README.md).",
    "# name: S-175",
    "# lpp_m: 175.0",
    "station,x,contour,y,z",
]
for i, x in enumerate(sorted(sections)):
    points = [(y, z) for _, y, z in sorted(sections[x], reverse=True)]
    y_top, z_top = points[-1]
    assert abs(z_top - SOURCE_TOP) < 1e-9, (x, z_top)
    deck = deck_at_side(x)
    # wall-sided above the source's top; a point at mid-height keeps the resampling even
    points += [(y_top, 0.5 * (z_top + deck)), (y_top, deck)]
    for y, z in points:
        out.append(f"{i},{x:.5f},0,{y:.4f},{z:.4f}")
(here / "s175_stations.csv").write_text("\n".join(out) + "\n")
