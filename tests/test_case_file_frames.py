"""[hull] keys for hull files in frames of their own (docs/case-file.md): PDStrip ``x_ap`` (the
file's x of the AP) and ``lpp``; mesh ``x_ap``, ``z_baseline``, ``axes``, so that a mesh in
Capytaine's frame (origin at midship on the waterline, x forward or aft) loads in the hull frame."""

from pathlib import Path

import numpy as np
import pytest

from striptheory.errors import InputError
from striptheory.geometry.hull import Hull
from striptheory.workflow.case import Case

ROOT = Path(__file__).resolve().parents[1]
CASE = """
[hull]
file = "{file}"
draught = {draught}
{extra}

[mass]
mass = "from_displacement"
kg = {kg}
radii_of_gyration = [1.0, 2.0, 2.0]

[conditions]
speeds = [0.0]
wave_directions = [180.0]
omega = [1.0]
"""


def _case(folder, file, draught, kg, extra=""):
    path = folder / "case.toml"
    path.write_text(CASE.format(file=file, draught=draught, kg=kg, extra=extra))
    return Case.read(path)


def test_pdstrip_round_trip_of_the_s175_keeps_lpp_and_lcb_with_x_ap(tmp_path):
    hull = Hull.read(ROOT / "hulls" / "s175" / "s175_stations.csv")
    hull.write(tmp_path / "s175.pdstrip", format="pdstrip", draught=9.5)
    original = hull.hydrostatics(9.5)
    # without the keys the aftmost section (1.66 m aft of the AP) is taken as the AP
    plain = _case(tmp_path, "s175.pdstrip", 9.5, 9.55)
    assert plain.hull.length == pytest.approx(176.6625, abs=1e-3)
    assert plain.hydrostatics().lcb - original.lcb == pytest.approx(1.6625, abs=1e-3)
    fixed = _case(tmp_path, "s175.pdstrip", 9.5, 9.55, "x_ap = 0.0\nlpp = 175.0")
    assert fixed.hull.length == 175.0
    assert fixed.hydrostatics().lcb == pytest.approx(original.lcb, abs=1e-6)
    assert fixed.hydrostatics().volume == pytest.approx(original.volume, rel=1e-6)


def _s175_mesh_in_capytaines_frame():
    """The S-175 stations lofted into a mesh of both sides (open at the deck), moved to Capytaine's
    frame: origin at midship on the design waterline (x' = x - 87.5 m, z' = z - 9.5 m)."""
    trimesh = pytest.importorskip("trimesh")
    hull = Hull.read(ROOT / "hulls" / "s175" / "s175_stations.csv")
    n = 80
    u = np.linspace(0.0, 1.0, n)
    rings = []
    for x, contours in zip(hull.x, hull.stations):
        c = contours[0]
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(c, axis=0).T))])
        port = np.column_stack([np.interp(u, s / s[-1], c[:, 0]), np.interp(u, s / s[-1], c[:, 1])])
        both = np.vstack([port[::-1] * [-1.0, 1.0], port[1:]])         # starboard deck -> keel -> port deck
        rings.append(np.column_stack([np.full(len(both), x - 87.5), both[:, 0], both[:, 1] - 9.5]))
    m = len(rings[0])
    faces = [[i * m + j, (i + 1) * m + j, (i + 1) * m + j + 1] for i in range(len(rings) - 1) for j in range(m - 1)]
    faces += [[i * m + j, (i + 1) * m + j + 1, i * m + j + 1] for i in range(len(rings) - 1) for j in range(m - 1)]
    return trimesh.Trimesh(np.vstack(rings), np.array(faces), process=False), hull


def _positions(values):
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def test_a_mesh_in_capytaines_frame_loads_with_x_ap_and_z_baseline(tmp_path):
    mesh, hull = _s175_mesh_in_capytaines_frame()
    mesh.export(tmp_path / "s175.stl")
    keys = f"x_ap = -87.5\nz_baseline = -9.5\nlpp = 175.0\nstations = {_positions(hull.x - 87.5)}"
    loaded = _case(tmp_path, "s175.stl", 9.5, 9.55, keys).hydrostatics()
    for name in ("volume", "lcb", "kb", "waterplane_area", "bm_t"):
        assert getattr(loaded, name) == pytest.approx(getattr(hull.hydrostatics(9.5), name), rel=1e-3), name


def test_a_mesh_with_x_towards_the_stern_loads_with_axes_x_aft(tmp_path):
    mesh, hull = _s175_mesh_in_capytaines_frame()
    mesh.apply_transform(np.diag([-1.0, -1.0, 1.0, 1.0]))     # x aft, y to starboard (as VERES)
    mesh.export(tmp_path / "s175_aft.stl")
    keys = (f'axes = "x_aft"\nx_ap = 87.5\nz_baseline = -9.5\nlpp = 175.0\n'
            f"stations = {_positions(np.sort(87.5 - hull.x))}")
    loaded = _case(tmp_path, "s175_aft.stl", 9.5, 9.55, keys).hydrostatics()
    assert loaded.lcb == pytest.approx(hull.hydrostatics(9.5).lcb, rel=1e-3)       # the bulb is still forward
    assert loaded.volume == pytest.approx(hull.hydrostatics(9.5).volume, rel=1e-3)


def test_frame_keys_on_a_file_in_the_hull_frame_are_an_error_naming_the_key(tmp_path):
    (tmp_path / "s175.csv").write_text((ROOT / "hulls" / "s175" / "s175_stations.csv").read_text())
    with pytest.raises(InputError, match=r"\[hull\] x_ap = 1.0: applies to pdstrip and mesh files"):
        _case(tmp_path, "s175.csv", 9.5, 9.55, "x_ap = 1.0")
