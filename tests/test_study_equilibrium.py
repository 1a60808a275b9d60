"""Design studies keep each variant floating (workflow.study.EQUILIBRIUM): the mass follows the
varied hull's displacement, or the draught follows the scaled mass; the case file says which.
Without it a prismatic change of 0.02 left the S-175's mass 3.5 % off its displacement."""

import tomllib
import warnings

import pytest

from striptheory.geometry.hull import Hull
from striptheory.workflow import study as studies
from striptheory.workflow.case import Case
from test_variation_hulls import TEMPLATE, T

VARIANT = [studies.Variant(length=1.0, beam=1.1, draught=0.9, delta_cp=0.02)]


def _exact_mass_template():
    """The template with its mass given in kg, equal to the parent's displacement: any difference
    in a variant comes from the variation itself."""
    parent = Hull.wigley(3, n_stations=21).hydrostatics(T, rho=1000.0).displacement
    return TEMPLATE.replace('mass = "from_displacement"', f"mass = {parent!r}")


def _study(tmp_path, template, equilibrium):
    (tmp_path / "template.toml").write_text(template)
    return studies.make_study(Hull.wigley(3, n_stations=21), tmp_path / "template.toml", tmp_path / equilibrium,
                              VARIANT, equilibrium=equilibrium)[0]


def _floats(case, rel=1e-6):
    hs = case.hydrostatics()
    with warnings.catch_warnings():
        warnings.simplefilter("error")              # no "not in equilibrium" warning
        case.restoring_matrix()
    return case.mass.mass == pytest.approx(hs.displacement, rel=rel)


def test_by_default_the_mass_follows_the_varied_hulls_displacement(tmp_path):
    path = _study(tmp_path, _exact_mass_template(), "mass")
    assert "# equilibrium: mass follows displacement" in path.read_text()
    case = Case.read(path)
    assert case.draught == pytest.approx(T * 0.9) and _floats(case)


def test_the_draught_can_follow_the_scaled_mass_instead(tmp_path):
    parent = Hull.wigley(3, n_stations=21).hydrostatics(T, rho=1000.0).displacement
    path = _study(tmp_path, TEMPLATE, "draught")
    data = tomllib.loads(path.read_text())
    assert data["hull"]["draught"] == "from_mass"
    assert data["mass"]["mass"] == pytest.approx(parent * 1.1 * 0.9)
    case = Case.read(path)
    assert case.draught != pytest.approx(T * 0.9, rel=1e-3)      # the fuller hull floats higher
    assert _floats(case, rel=1e-4)


def test_without_equilibrium_a_prismatic_change_leaves_mass_and_displacement_apart(tmp_path):
    path = _study(tmp_path, _exact_mass_template(), "none")
    case = Case.read(path)
    with pytest.warns(UserWarning, match="not in equilibrium"):
        case.restoring_matrix()


def test_an_unknown_equilibrium_is_an_error_naming_the_choices(tmp_path):
    with pytest.raises(Exception, match=r"equilibrium = 'both'; expected one of \('mass', 'draught', 'none'\)"):
        _study(tmp_path, TEMPLATE, "both")
