"""TOML case files: the shipped cases read as documented, and bad ones name file, key and value."""

import math
from pathlib import Path

import numpy as np
import pytest

from striptheory.workflow.case import Case, Point
from striptheory.errors import InputError
from striptheory.geometry.hull import Hull
from striptheory.geometry.hydrostatics import MassProperties

HULLS = Path(__file__).parent.parent / "hulls"
SHIPPED = sorted(HULLS.glob("*/case.toml"))


def test_every_shipped_hull_has_a_case_file_and_a_readme():
    names = {p.parent.name for p in SHIPPED}
    assert {"wigley1", "wigley2", "wigley3", "wigley4", "series60", "s175", "box_barge"} <= names
    assert all((p.parent / "README.md").is_file() for p in SHIPPED)


@pytest.mark.parametrize("path", SHIPPED, ids=[p.parent.name for p in SHIPPED])
def test_shipped_case_files_read_and_float_at_their_draught(path):
    case = Case.read(path)
    hs = case.hydrostatics()
    assert case.mass.mass == pytest.approx(hs.displacement, rel=5e-3)   # in equilibrium within 0.5 %
    assert case.hull.depth > case.draught
    assert case.omega.min() > 0 and case.speeds.min() >= 0


def test_s175_case_carries_the_published_loading_condition():
    case = Case.read(HULLS / "s175" / "case.toml")
    assert case.mass.mass == 24589.0e3 and case.mass.cog[2] == 9.55
    assert case.mass.radii_of_gyration == pytest.approx([8.331, 42.0, 42.0])
    assert case.froude_numbers == pytest.approx([0.0, 0.275])
    lam = 2 * math.pi * case.g / case.omega**2        # deep-water wavelength back from omega
    assert lam[0] / case.hull.length == pytest.approx(0.3)
    assert case.points[0] == Point("FP deck", 175.0, 0.0, 18.8)
    assert case.output["file"] == HULLS / "s175" / "s175.nc"


def test_wigley_cases_use_fresh_water_and_kyy_a_quarter_of_the_length():
    for k in (1, 2, 3, 4):
        case = Case.read(HULLS / f"wigley{k}" / "case.toml")
        assert case.rho == 1000.0 and case.hull.length == 3.0 and case.draught == 0.1875
        assert case.mass.radii_of_gyration[1] == pytest.approx(0.25 * case.hull.length)
        assert np.all(case.wave_directions == 180.0)
    assert Case.read(HULLS / "wigley3" / "case.toml").mass.cog[2] == 0.170
    assert Case.read(HULLS / "wigley4" / "case.toml").mass.cog[2] == 0.1875


def test_box_case_builtin_hull_and_omega_range():
    case = Case.read(HULLS / "box_barge" / "case.toml")
    assert case.omega == pytest.approx(np.linspace(0.2, 2.0, 37))
    assert case.hydrostatics().gm_t == pytest.approx(2.5 + 20.0**2 / 60.0 - 5.0)
    assert case.mass.cog[0] == pytest.approx(50.0)    # lcg defaults to the LCB


def test_plain_constructor_validates_like_the_file():
    hull = Hull.box(10.0, 2.0, 1.0)
    mass = MassProperties.from_radii(1025.0 * 10.0, [5.0, 0.0, 0.5], 0.7, 2.5, 2.5)
    case = Case(hull=hull, draught=0.5, mass=mass, speeds=[0.0, 1.0], wave_directions=180.0, omega=[0.5, 1.0])
    assert case.wave_directions.tolist() == [180.0] and case.output["plots"] is True
    with pytest.raises(InputError, match=r"speeds\[1\] = -1.0: expected a number >= 0"):
        Case(hull=hull, draught=0.5, mass=mass, speeds=[0.0, -1.0], wave_directions=180.0, omega=[1.0])
    with pytest.raises(InputError, match=r"waterline at z = 1.5 m"):
        Case(hull=hull, draught=1.5, mass=mass, speeds=[0.0], wave_directions=180.0, omega=[1.0])


GOOD = """
[hull]
builtin = "box"
length = 10.0
beam = 2.0
depth = 1.0
draught = 0.5

[mass]
mass = "from_displacement"
kg = 0.5
radii_of_gyration = [0.7, 2.5, 2.5]

[conditions]
speeds = [0.0]
wave_directions = [180.0]
omega = [1.0]
"""


def _case(tmp_path, text):
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


def test_minimal_case_file_reads(tmp_path):
    case = Case.read(_case(tmp_path, GOOD))
    assert case.rho == 1025.0 and case.water_depth == math.inf and case.fins == []


@pytest.mark.parametrize("change, pieces", [
    (("draught = 0.5", "draught = 1.5"), ["[hull] draught = 1.5", "above its deck"]),
    (("speeds = [0.0]", "speeds = [0.0, -2.0]"), ["[conditions] speeds[1] = -2.0", ">= 0"]),
    (("omega = [1.0]", "omega = {start = 2.0, stop = 1.0, num = 5}"), ["omega.stop = 1.0", ">= start"]),
    (("omega = [1.0]", "omega = [1.0, nan]"), ["[conditions] omega[1] = nan", "finite"]),
    (("speeds = [0.0]", "speeds = [0.0]\nfroude_numbers = [0.1]"), ["exactly one of speeds", "froude_numbers"]),
    (('mass = "from_displacement"', 'mass = "heavy"'), ["[mass] mass = 'heavy'", "from_displacement"]),
    (("radii_of_gyration = [0.7, 2.5, 2.5]", "radii_of_gyration = [0.7, 2.5]"), ["radii_of_gyration", "three radii"]),
    (("radii_of_gyration = [0.7, 2.5, 2.5]", "inertia = [[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"),
     ["[mass] inertia", "not symmetric"]),
    (('builtin = "box"', 'builtin = "barge"'), ["[hull] builtin = 'barge'", "wigley1"]),
    (("kg = 0.5", "kgg = 0.5"), ["[mass] has unknown key 'kgg'"]),
    (("[conditions]", "[condition]"), ["unknown table [condition]"]),
    (('builtin = "box"', 'file = "missing.csv"'), ["[hull] file = 'missing.csv'", "no such file"]),
    (("draught = 0.5", "draught = 0.5\ntrim = 'a lot'"), ["[hull] trim = 'a lot'", "finite number"]),
    (("wave_directions = [180.0]", "wave_directions = []"), ["[conditions] wave_directions = []", "non-empty"]),
], ids=["draught_above_depth", "negative_speed", "omega_range", "nan", "speeds_and_froude", "mass_string",
        "two_radii", "asymmetric_inertia", "unknown_builtin", "unknown_key", "unknown_table",
        "missing_hull_file", "trim_string", "no_directions"])
def test_bad_case_files_name_file_key_value_and_expectation(tmp_path, change, pieces):
    old, new = change
    assert old in GOOD
    path = _case(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(InputError) as e:
        Case.read(path)
    msg = str(e.value)
    assert str(path) in msg
    for piece in pieces:
        assert piece in msg


def test_toml_syntax_error_names_file_and_line(tmp_path):
    path = _case(tmp_path, GOOD.replace("kg = 0.5", "kg = = 0.5"))
    with pytest.raises(InputError, match=r"not valid TOML: .*line 11"):
        Case.read(path)


def test_hull_file_is_resolved_relative_to_the_case_file(tmp_path):
    Hull.box(10.0, 2.0, 1.0).write(tmp_path / "barge.csv")
    text = GOOD.replace('builtin = "box"\nlength = 10.0\nbeam = 2.0\ndepth = 1.0', 'file = "barge.csv"\nscale = 2.0')
    case = Case.read(_case(tmp_path, text.replace("omega = [1.0]", "wavelength_over_length = [1.0]")))
    assert case.hull.length == 20.0 and case.hull.depth == 2.0
    assert case.omega[0] == pytest.approx(math.sqrt(9.81 * 2 * math.pi / 20.0))


def test_draught_from_mass_floats_the_hull_or_says_it_cannot(tmp_path):
    text = GOOD.replace("draught = 0.5", 'draught = "from_mass"').replace('mass = "from_displacement"', "mass = 7175.0")
    case = Case.read(_case(tmp_path, text))
    assert case.draught == pytest.approx(7175.0 / (1025.0 * 10.0 * 2.0))      # 0.35 m for the box
    heavy = _case(tmp_path, text.replace("mass = 7175.0", "mass = 30000.0"))
    with pytest.raises(InputError) as e:
        Case.read(heavy)
    msg = str(e.value)
    assert str(heavy) in msg and "[mass] mass = 30000.0" in msg and "does not float" in msg
    circular = _case(tmp_path, GOOD.replace("draught = 0.5", 'draught = "from_mass"'))
    with pytest.raises(InputError, match=r'"from_mass" needs a \[mass\] mass in kg'):
        Case.read(circular)
