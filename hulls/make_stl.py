"""Write every shipped monohull also as an STL mesh (hull.stl beside its case.toml), so that it can
be checked by a 3-D code; the twin hulls' meshes come from make_multihull_hulls.py.

    PYTHONPATH=python python hulls/make_stl.py

The mesh is the ruled surface between the hull file's stations, each contour resampled to 64
points round both sides (striptheory.geometry.meshes.write_stl), closed by the deck lines and flat
end caps, in the hull frame (x forward from the AP, y to port, z up from the baseline, m). Prints the
volume at the case's draught of the hull and of the mesh sliced at the same stations.
"""

from pathlib import Path

import striptheory as st
from striptheory.geometry.meshes import write_stl

HERE = Path(__file__).parent
TWIN = {"seed002_swath", "catamaran"}


def main():
    for case_path in sorted(HERE.glob("*/case.toml")):
        if case_path.parent.name in TWIN:
            continue
        case = st.Case.read(case_path)
        out = case_path.parent / "hull.stl"
        write_stl(case.hull, out, n_points=64)
        sliced = st.Hull.from_mesh(out, stations=list(case.hull.x))
        v0 = case.hull.hydrostatics(case.draught, case.trim).volume
        v1 = sliced.hydrostatics(case.draught, case.trim).volume
        print(f"{case_path.parent.name:24s} {out.stat().st_size / 1e3:7.0f} kB  volume {v0:.6g} m3, "
              f"mesh sliced {v1:.6g} m3 ({100 * (v1 / v0 - 1):+.3f} %)")


if __name__ == "__main__":
    main()
