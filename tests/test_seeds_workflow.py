"""workflow.seeds: the seed papers' analyses on solved cases. Re-solving from the stored hull system
equals a full solve; Vugts' coefficients rebuild the impedance; the controlled fins add Vugts' eq. 12
damping; seed 001's optimal control reaches its closed form through the closed loop; a unit RAO in
a Froude-scaled sea has the significant amplitude Hs / 2."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from striptheory.appendages import fin_tables
from striptheory.appendages.control import vugts_control, vugts_equivalent_coefficients
from striptheory.appendages.fins import fin_terms
from striptheory.seakeeping.spectra import Neumann
from striptheory.workflow import seeds
from striptheory.workflow.case import Case
from striptheory.workflow.solve import fins_from_case, solve

HULLS = Path(__file__).resolve().parents[1] / "hulls"
S000, S001 = HULLS / "seed000_series60_cb065", HULLS / "seed001_passenger_boat"
HEAVE, PITCH = 2, 4


@pytest.fixture(scope="module")
def model000():
    with_fins = Case.read(S000 / "fin_a.toml")
    with_fins = replace(with_fins, omega=np.linspace(3.0, 7.0, 5), speeds=with_fins.speeds[1:])
    bare = replace(with_fins, fins=[])
    return with_fins, bare, solve(bare, method="exact")


def test_resolving_the_stored_hull_system_with_fins_equals_a_full_solve(model000):
    with_fins, _, bare = model000
    direct = solve(with_fins, method="exact")
    again = seeds.with_fins(bare, fins_from_case(with_fins))
    assert np.allclose(again["rao"].values, direct["rao"].values, rtol=1e-9, atol=1e-12)
    assert np.allclose(seeds.resolve_with_terms(bare)["rao"].values, bare["rao"].values, rtol=1e-9, atol=1e-12)


def test_vugts_coefficients_rebuild_the_heave_pitch_impedance(model000):
    _, _, bare = model000
    c = seeds.vugts_coefficients(bare, in_kgf=False)
    w = bare["omega_e"].values
    z = seeds.hull_system(bare)[0]
    for row, names in ((HEAVE, ("a", "b", "c", "d", "e", "g")), (PITCH, ("D", "E", "G", "A", "B", "C"))):
        heave = -(w**2) * c[names[0]] + 1j * w * c[names[1]] + c[names[2]]
        pitch = -(w**2) * c[names[3]] + 1j * w * c[names[4]] + c[names[5]]
        assert np.allclose(z[..., row, HEAVE], heave, rtol=1e-12)
        assert np.allclose(z[..., row, PITCH], pitch, rtol=1e-12)
    # seed 000's sign convention: g = G = rho g A_WL (x_G - x_F) > 0 with the LCF aft of G
    assert np.all(c["g"] > 0) and np.allclose(c["g"], c["G"])


def test_controlled_fins_add_vugts_eq12_damping_to_the_fixed_part_passive_damping(model000):
    _, _, bare = model000
    fins = fins_from_case(Case.read(S000 / "fixed_fins.toml"))
    alpha_max, theta_a = np.radians(25.0), 0.04
    controlled, used, iterations = seeds.vugts_controlled_motions(bare, fins, alpha_max, pitch_amplitude=theta_a)
    assert iterations == 0
    w = bare["omega_e"].values
    speed = float(bare["speed"].values[0])
    rho = float(bare.attrs["rho"])
    b_pitch = seeds._equation_layout(controlled["extra_impedance"])[..., PITCH, PITCH].imag / w
    fin = fins[0]
    b_eq, _ = vugts_equivalent_coefficients(fin, alpha_max, theta_a, w, speed, rho=rho)
    lever = fin.position[0]
    passive_fixed = 0.5 * rho * speed * (fin.area - fin.movable_area) * fin.lift_slope * 0.85 * lever**2
    assert np.allclose(b_pitch, 2 * (b_eq + passive_fixed), rtol=1e-9)  # the added mass is in the real part
    # the equivalent gain is the one Vugts' law gives for the oscillator amplitude
    gain = used[0].control.gains[1]
    assert np.allclose(gain, vugts_control(alpha_max, theta_a, w, lever, speed)["rate_gain"], rtol=1e-12)
    with pytest.raises(Exception, match="exactly one"):
        seeds.vugts_controlled_motions(bare, fins, alpha_max)


@pytest.fixture(scope="module")
def model001():
    case = Case.read(S001 / "case.toml")
    fins = fins_from_case(case)
    naked = solve(replace(case, fins=[], omega=np.array([3.0, 4.0, 4.5, 5.0])), method="exact")
    return case, fins, naked


def test_optimal_control_is_reached_through_the_closed_loop_with_its_control_vector(model001):
    case, fins, naked = model001
    r0 = np.radians(30.0) / 0.020
    sweep = seeds.optimal_control_sweep(naked, fins, r0, {"pitch": np.eye(6)[PITCH]})
    best = sweep["pitch"]
    closed_form = np.abs(best["fixed"]) * np.abs(1 - best["reduction"])   # eq. 34 (past zero: overshoot)
    assert np.allclose(np.abs(best["controlled"]), closed_form, rtol=1e-9)
    for i, omega in enumerate(naked["omega"].values):
        law = dict(law="transfer_function", on="pitch", K=[float(best["K1"][0, 0, i]), float(best["K2"][0, 0, i]), 0.0])
        table = dict(case.fins[0], control=law)
        controlled = fin_tables.fins_from_tables([table], origin_x=float(case.mass.cog[0]), rho=case.rho)
        one = naked.isel(omega=[i])
        eta = seeds.with_fins(one, controlled)["rao_per_amplitude"].sel(dof="pitch").values[0, 0, 0]
        assert abs(eta) == pytest.approx(abs(best["controlled"][0, 0, i]), rel=1e-8)
        angle = controlled[0].control.transfer(one["omega_e"].values[0, 0, 0]) * eta
        assert abs(angle) == pytest.approx(r0, rel=1e-8)


def test_optimal_control_without_fin_angle_is_the_fixed_fin_ship(model001):
    _, fins, naked = model001
    sweep = seeds.optimal_control_sweep(naked, fins, 0.0, {"heave": np.eye(6)[HEAVE]})
    fixed = seeds.with_fins(naked, fins)["rao_per_amplitude"].sel(dof="heave").values
    assert np.allclose(sweep["heave"]["controlled"], fixed, rtol=1e-10)
    assert np.all(sweep["heave"]["reduction"] == 0.0)


def test_unit_response_in_a_froude_scaled_sea_has_significant_amplitude_half_hs():
    import xarray as xr

    scale = 50.0
    omega_model = np.linspace(0.5, 30.0, 400)
    unit = xr.DataArray(np.ones(omega_model.size, complex), dims="omega", coords={"omega": omega_model})
    sea = Neumann.from_beaufort(6)
    assert float(seeds.froude_scaled_significant(unit, sea, scale)) == pytest.approx(sea.hs / 2, rel=2e-3)
    # a rotation per m of wave amplitude at model scale is 1/scale of it at full scale
    rotation = float(seeds.froude_scaled_significant(unit, sea, scale, rotation=True))
    assert rotation == pytest.approx(sea.hs / 2 / scale, rel=2e-3)


def test_fin_increments_follow_the_fin_terms_layout():
    fins = fin_tables.fins_from_tables([dict(name="f", x_from_cog=1.0, depth=0.1, area=0.006, span=0.08, chord=0.08)],
                                       rho=1000.0)
    terms = fin_terms(fins, [1.0], [180.0], [5.0], rho=1000.0)
    d = seeds.vugts_fin_increments(terms, in_kgf=False)
    q = 2 * fins[0].lift_constant(1000.0) * 0.85  # both fins, rho/2 A CLa F
    assert d["g"].item() == pytest.approx(q)                 # Delta g = rho U^2 F CLa (seed 000 eq. 2)
    assert d["C"].item() == pytest.approx(-q * 1.0)          # Delta C = -l Delta g
    assert d["b"].item() == pytest.approx(q) and d["B"].item() == pytest.approx(q)   # U = 1, l = 1
    assert d["c"].item() == 0.0 and d["G"].item() == 0.0
