"""Twin hulls: sections with submerged contours in Python, the parametric SWATH and catamaran against
closed forms, the shipped seed 002 SWATH against its Table 1, its STL, the natural periods against
the paper's, and static pitch stability at speed (Munk moment against fins)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import striptheory as st
from striptheory.errors import GeometryError, InputError
from striptheory.geometry.multihull import catamaran_hull, pod_radius, strut_half_thickness, swath_hull
from striptheory.workflow.stability import heave_pitch_stiffness

ROOT = Path(__file__).resolve().parents[1]
SWATH = ROOT / "hulls" / "seed002_swath"


def _make_module():
    spec = importlib.util.spec_from_file_location("make_multihull_hulls", ROOT / "hulls" / "make_multihull_hulls.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _circle(yc, zc, r, n=48):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([yc + r * np.cos(t), zc + r * np.sin(t)])


def test_section_of_a_strut_a_pod_and_a_bulb_knows_its_contour_kinds():
    strut = np.array([[2.6, 0.0], [2.6, -2.0], [2.0, -3.0], [3.0, -4.0], [4.0, -3.0], [3.4, -2.0], [3.4, 0.0]])
    half_bulb = np.array([[0.0, -3.0], [0.5, -2.5], [0.0, -2.0]])
    sec = st.Section([strut, _circle(7.0, -2.5, 0.8), half_bulb])
    assert sec.kinds == ("demihull", "submerged", "centre_submerged")
    assert sec.pierces_surface == (True, False, False)
    assert sec.waterline_points.tolist() == pytest.approx([2.6, 3.4, -2.6, -3.4])
    assert sec.beam == pytest.approx(6.8)
    # area: the strut polygon, the loop (polygon of 48 points) and the bulb's triangle, both sides
    loop = _circle(7.0, -2.5, 0.8)
    y, z = loop[:, 0], loop[:, 1]
    a_loop = 0.5 * abs(np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z))
    y, z = strut[:, 0], strut[:, 1]
    a_strut = 0.5 * abs(np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z))
    assert sec.area == pytest.approx(2 * (a_strut + a_loop + 0.25))
    rad = st.radiation(sec, [0.8])
    assert np.all(np.isfinite(rad.added_mass.values)) and float(rad.radiation_damping.sel(radiating_dof="heave", influenced_dof="heave")[0]) > 0


def test_submerged_loop_touching_the_waterline_names_contour_and_point():
    with pytest.raises(GeometryError, match=r"contour 0 point 1: z = 0 touches the waterline"):
        st.Section([np.array([[1.0, -1.0], [2.0, 0.0], [3.0, -1.0], [2.0, -2.0]])])


DIMS = dict(pod_length=100.0, pod_diameter=5.0, nose_length=7.5, tail_length=15.0, strut_aft=20.0,
            strut_length=70.0, strut_thickness=2.5, strut_fullness=3.0, separation=24.0, depth=14.0)


def _exact_volume_and_inertia(T, dims=DIMS, n=20001):
    """Closed-form pod volume plus the strut's volume above its joint with the pod, by quadrature of
    the exact section area: circle + strut rectangle from the joint up - the circular cap between
    the strut sides. Waterplane inertia about y = 0 by the parallel-axis theorem. Both demihulls."""
    R = dims["pod_diameter"] / 2
    L, nose, tail = dims["pod_length"], dims["nose_length"], dims["tail_length"]
    v_pod = np.pi * R**2 * (L - nose - tail + 2 / 3 * nose + 8 / 15 * tail)
    x = np.linspace(dims["strut_aft"], dims["strut_aft"] + dims["strut_length"], n)
    r = pod_radius(x, pod_length=L, pod_diameter=dims["pod_diameter"], nose_length=nose, tail_length=tail)
    b = strut_half_thickness(x, strut_aft=dims["strut_aft"], strut_length=dims["strut_length"],
                             strut_thickness=dims["strut_thickness"], strut_fullness=dims["strut_fullness"])
    d = np.sqrt(r**2 - b**2)
    cap = r**2 * np.arcsin(b / r) - d * b
    strut = 2 * b * (T - (R + d)) - cap
    yc = dims["separation"] / 2
    inertia = 2 * b * (2 * yc**2) + (2 * b) ** 3 / 12 * 2        # both struts: 2 b wide at +-yc
    return 2 * (v_pod + np.trapezoid(strut, x)), np.trapezoid(inertia, x), 2 * np.trapezoid(2 * b, x)


def test_parametric_swath_hydrostatics_match_closed_forms():
    hull = swath_hull(**DIMS, n_strut_stations=81)
    hs = hull.hydrostatics(9.0)
    volume, inertia, awp = _exact_volume_and_inertia(9.0)
    # the pod is a 48-gon: area short of the circle by 1 - sin(2 pi/48)/(2 pi/48) = 0.29 %
    assert hs.volume == pytest.approx(volume, rel=5e-3)
    assert hs.waterplane_area == pytest.approx(awp, rel=2e-3)
    assert hs.transverse_inertia == pytest.approx(inertia, rel=2e-3)
    kinds = [s.kinds for s in hull.underwater_sections(9.0)]
    assert kinds[1] == ("submerged",) and ("demihull",) in kinds and kinds[-2] == ("submerged",)


def test_parametric_catamaran_volume_and_twin_hull_metacentric_height():
    L, B, T, s = 60.0, 5.0, 2.5, 15.0
    cat = catamaran_hull(length=L, demihull_beam=B, draught=T, depth=5.5, separation=s, n_stations=81, n_waterlines=81)
    hs = cat.hydrostatics(T)
    assert hs.volume == pytest.approx(2 * L * B * T * 4 / 9, rel=2e-3)
    # waterline half-breadth (B/2)(1 - xi^2) about y = s/2: I_T = 2 int (2 b (s/2)^2 + (2b)^3/12) dx
    x = np.linspace(0, L, 20001)
    b = 0.5 * B * (1 - (2 * x / L - 1) ** 2)
    assert hs.transverse_inertia == pytest.approx(np.trapezoid(2 * (2 * b * (s / 2) ** 2 + (2 * b) ** 3 / 12), x), rel=2e-3)


def test_generator_refuses_impossible_dimensions_with_names():
    with pytest.raises(InputError, match="strut_thickness"):
        swath_hull(**{**DIMS, "strut_thickness": -1.0})
    with pytest.raises(InputError, match="as wide as the pod"):
        swath_hull(**{**DIMS, "strut_thickness": 5.5})
    with pytest.raises(InputError, match="within the pod"):
        swath_hull(**{**DIMS, "strut_aft": 40.0})


def test_shipped_swath_meets_table1_and_the_generator_reproduces_it():
    case = st.Case.read(SWATH / "case.toml")
    hs = case.hull.hydrostatics(9.01, kg=10.56)
    assert hs.displacement == pytest.approx(5246e3, rel=1e-3)
    assert hs.gm_t == pytest.approx(3.15, abs=0.01)
    assert hs.gm_l == pytest.approx(16.95, abs=0.03)
    assert hs.lcb == pytest.approx(108.54 - 51.0, abs=0.05)
    assert hs.length_waterline == pytest.approx(82.49, abs=0.01)       # the struts' length
    mk = _make_module()
    again = swath_hull(**mk.solve_swath())
    assert np.allclose(again.x, case.hull.x)
    for a, b in zip(again.stations, case.hull.stations):
        assert np.allclose(np.vstack(a), np.vstack(b), atol=1e-9)


@pytest.mark.parametrize("folder", sorted(p.parent.name for p in (ROOT / "hulls").glob("*/case.toml")))
def test_every_shipped_hull_has_an_stl_that_slices_back_to_it(folder):
    """hulls/*/hull.stl (make_stl.py, make_multihull_hulls.py): closed, outward, under 1 MB, and cut at
    the hull's stations it displaces what the hull does (the mesh rounds corners: -0.2 %)."""
    trimesh = pytest.importorskip("trimesh")
    path = ROOT / "hulls" / folder / "hull.stl"
    assert path.stat().st_size < 1_000_000
    mesh = trimesh.load(path)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    case = st.Case.read(ROOT / "hulls" / folder / "case.toml")
    sliced = st.Hull.from_mesh(path, stations=list(case.hull.x))
    v0 = case.hull.hydrostatics(case.draught, case.trim).volume
    assert sliced.hydrostatics(case.draught, case.trim).volume == pytest.approx(v0, rel=5e-3)


def test_shipped_swath_natural_periods_against_seed002_table1():
    """Seed 002 Table 1: heave 10.2 s, pitch 16.9 s (roll 16.6 s: docs/swath.md; the uncoupled roll
    about the waterline comes out 20.2 s, 18.7 s with sway free, and is not asserted)."""
    res = st.solve(st.Case.read(SWATH / "case.toml"))
    T = res.natural_period.isel(speed=0).values
    assert T[2] == pytest.approx(10.2, rel=0.10)     # 9.45 s
    assert T[4] == pytest.approx(16.9, rel=0.05)     # 16.59 s


def test_munk_moment_makes_the_bare_swath_diverge_in_pitch_at_30_knots_and_fins_stabilise_it():
    case = st.Case.read(SWATH / "fins.toml")
    bare = heave_pitch_stiffness(case, with_fins=False)
    fins = heave_pitch_stiffness(case, with_fins=True)
    u = bare["speed"]
    assert u[-1] == pytest.approx(30 * 0.514444, rel=1e-3)
    # the Munk moment is -U^2 A33^0, against C55 = rho g (I_L about G + V (KB - KG)): the waterplane
    # inertia about the motion origin above G (LCF 2.8 m forward of it)
    assert bare["munk"][-1] == pytest.approx(-u[-1] ** 2 * bare["A33_0"])
    hs = case.hull.hydrostatics(9.01, kg=10.56)
    i_g = hs.longitudinal_inertia + hs.waterplane_area * (hs.lcf - hs.lcb) ** 2
    assert bare["C55"][0] == pytest.approx(1025 * 9.81 * (i_g + hs.volume * (hs.kb - 10.56)), rel=2e-3)
    assert bare["stable"][0] and not bare["stable"][-1]
    assert fins["stable"].all()
    # aft fins stiffen pitch like U^2 (fixed geometry): the ratio of the two speeds' fin terms
    assert fins["fins55"][-1] / fins["fins55"][0] == pytest.approx((u[-1] / u[0]) ** 2, rel=1e-6)


def test_seed002_aft_fin_lift_slope_is_whicker_fehlner_times_kwb():
    from striptheory.workflow.solve import fins_from_case

    fins = {f.name: f for f in fins_from_case(st.Case.read(SWATH / "fins.toml"))}
    aft = fins["aft fin/port"]
    assert aft.lift_slope == pytest.approx(3.39, abs=0.005)            # seed 002 section 3.4
    assert aft.magnification == 2.0                                     # seed 002 section 3.5
    from striptheory.appendages.foils import interference_factors
    kwb, kbw = interference_factors(2.419 / 8.457)
    assert kwb == pytest.approx(1.24, abs=0.005) and kbw == pytest.approx(0.41, abs=0.005)   # Table 2


def test_shipped_catamaran_case_solves_with_finite_motions():
    res = st.solve(st.Case.read(ROOT / "hulls" / "catamaran" / "case.toml"))
    rao = np.abs(res.rao.values)
    assert np.all(np.isfinite(rao))
    # long head waves: the catamaran follows the surface (heave RAO -> 1)
    assert rao[0, res.wave_direction.values.tolist().index(180.0), 0, 2] == pytest.approx(1.0, abs=0.05)


def test_body_plan_of_the_swath_draws_every_demihull_loop_closed():
    import matplotlib
    matplotlib.use("Agg")
    from striptheory.plots.body_plan import body_plan

    hull = st.Hull.read(SWATH / "hull.csv")
    ax = body_plan(hull, draught=9.01)
    loops = [ln.get_xydata() for ln in ax.get_lines() if len(ln.get_xydata()) > 3]
    assert len(loops) == len(hull.x)
    assert all(np.allclose(p[0], p[-1]) for p in loops)
    # fore body on the right: the stations forward of Lpp/2 at y > 0, their pods round y = +12.19 m
    assert max(p[:, 0].max() for p in loops) == pytest.approx(12.19 + 4.8377 / 2, abs=0.01)


def test_crossflow_drag_damping_is_the_equivalent_linearisation_of_each_strip():
    from striptheory.hydro.crossflow import DragStrips, drag_damping

    x = np.array([-10.0, 0.0, 15.0])
    strips = DragStrips(x=x, y=np.array([5.0, 5.0, -5.0]), z=np.array([-6.0, -6.0, -6.0]), weight=np.array([2.0, 3.0, 4.0]),
                        breadth=np.array([4.0, 4.0, 3.0]), height=np.array([9.0, 9.0, 9.0]))
    eta = np.zeros(6, complex)
    eta[2] = 0.7 * np.exp(0.3j)        # heave only, m per m of wave
    w, za, rho, cd = 0.6, 2.0, 1025.0, 1.2
    B = drag_damping(eta, np.array(w), strips, rho=rho, cd_vertical=cd, cd_lateral=0.0, wave_amplitude=za)
    # every strip moves with v_a = w |eta3| zeta_a: B33 = 8/(3 pi) 1/2 rho Cd sum(D dx) v_a, B35 = -sum x ..., B34 = sum y ...
    c = 8 / (3 * np.pi) * 0.5 * rho * cd * w * 0.7 * za * strips.breadth * strips.weight
    assert B[2, 2] == pytest.approx(c.sum())
    assert B[2, 4] == pytest.approx(-(c * x).sum()) and B[4, 4] == pytest.approx((c * x**2).sum())
    assert B[2, 3] == pytest.approx((c * strips.y).sum())
    assert np.allclose(B, B.T) and np.all(np.linalg.eigvalsh(B) >= -1e-9 * B[2, 2])   # dissipative
    # it dissipates per cycle what the quadratic drag does: (8/(3 pi)) is the Fourier mean of |cos| cos^2
    t = np.linspace(0, 2 * np.pi, 200001)
    assert np.trapezoid(np.abs(np.cos(t)) * np.cos(t) ** 2, t) / np.trapezoid(np.cos(t) ** 2, t) == pytest.approx(8 / (3 * np.pi), rel=1e-6)


def _drag_case(**drag):
    import dataclasses

    case = st.Case.read(SWATH / "fins.toml")
    return dataclasses.replace(case, speeds=case.speeds[:1], fins=[], crossflow_drag=drag)


def test_crossflow_drag_solve_is_a_fixed_point_and_bounds_the_bare_swath_heave():
    from striptheory.geometry.hydrostatics import integration_weights
    from striptheory.hydro.crossflow import drag_damping, drag_strips

    case = _drag_case(cd_vertical=1.0, cd_lateral=1.0, wave_amplitude=1.0)
    res = st.solve(case)
    stations = case.hull.underwater_sections(case.draught, case.trim)
    x = np.array([s.x for s in stations]) - case.motion_origin()[0]
    strips = drag_strips(stations, x, integration_weights(x))
    eta = res.rao_per_amplitude.values
    B = drag_damping(eta, res.omega_e.values, strips, rho=case.rho, cd_vertical=1.0, cd_lateral=1.0, wave_amplitude=1.0)
    stored = res.viscous_damping.values
    assert np.abs(B - stored).max() <= 1e-3 * np.abs(stored).max()
    # the viscous damping is part of the solved impedance (dataset order [radiating, influenced]:
    # Z^T . rao = F), and the stored parts rebuild it
    Z = res.impedance.values
    F = res.excitation_force.values
    assert np.allclose(np.einsum("...ji,...j->...i", Z, eta), F, rtol=1e-6, atol=1e-6 * np.abs(F).max())
    we = res.omega_e.values[..., None, None]
    rebuilt = (-(we**2) * (res.inertia_matrix.values + res.added_mass.values) + res.restoring.values
               + 1j * we * (res.radiation_damping.values + res.viscous_damping.values) + res.extra_impedance.values)
    assert np.allclose(rebuilt, Z, rtol=1e-10, atol=1e-9 * np.abs(Z).max())
    bare = st.solve(_drag_case())
    h0 = np.abs(bare.rao.values[0, 0, :, 2]).max()
    h1 = np.abs(res.rao.values[0, 0, :, 2]).max()
    assert h1 < 0.5 * h0                 # 8.26 -> 2.37 m/m at 12.5 kn (docs/swath.md)
    # quadratic drag: the response per unit wave falls with the wave amplitude (drag-dominated
    # resonance: like zeta_a^-1/2, so between 1/sqrt(2) and 1 for twice the waves)
    r2 = np.abs(st.solve(_drag_case(cd_vertical=1.0, cd_lateral=1.0, wave_amplitude=2.0)).rao.values[0, 0, :, 2]).max()
    assert 1 / np.sqrt(2) - 0.02 < r2 / h1 < 0.95


def test_crossflow_drag_table_is_validated():
    import tomllib

    text = (SWATH / "fins.toml").read_text().replace("cd_vertical = 1.0", "cd_vertical = -1.0")
    path = SWATH / "fins.toml"
    data = tomllib.loads(text)
    assert data["crossflow_drag"]["cd_vertical"] == -1.0
    tmp = Path(__import__("tempfile").mkdtemp())
    (tmp / "hull.csv").write_bytes((SWATH / "hull.csv").read_bytes())
    (tmp / "case.toml").write_text(text)
    with pytest.raises(InputError, match=r"\[crossflow_drag\] cd_vertical = -1.0"):
        st.Case.read(tmp / "case.toml")
    (tmp / "case.toml").write_text(text.replace("cd_vertical = -1.0", "cd_vertcal = 1.0"))
    with pytest.raises(InputError, match="cd_vertcal"):
        st.Case.read(tmp / "case.toml")
    assert path.exists()


def test_crossflow_drag_irregular_sea_linearisation_is_a_fixed_point_on_the_velocity_statistics():
    import dataclasses

    from striptheory.geometry.hydrostatics import integration_weights
    from striptheory.hydro.crossflow import DragStrips, drag_damping, drag_strips

    # one strip: sqrt(8/pi) 1/2 rho C_D D dx sigma_v, sigma_v^2 = int w_e^2 |eta3|^2 S d omega
    w = np.linspace(0.3, 1.2, 31)
    eta = np.zeros((1, 1, w.size, 6), complex)
    eta[..., 2] = 1.0 / (1.0 + 1j * (w - 0.7) * 5)
    S = 2.0 * np.exp(-((w - 0.6) / 0.2) ** 2)
    one = DragStrips(x=np.array([0.0]), y=np.array([0.0]), z=np.array([-5.0]), weight=np.array([2.0]),
                     breadth=np.array([3.0]), height=np.array([1.0]))
    B = drag_damping(eta, w[None, None, :], one, rho=1025.0, cd_vertical=0.8, cd_lateral=0.0, wave_spectrum=S, omega=w)
    sigma = np.sqrt(np.trapezoid(w**2 * np.abs(eta[0, 0, :, 2]) ** 2 * S, w))
    assert np.allclose(B[0, 0, :, 2, 2], np.sqrt(8 / np.pi) * 0.5 * 1025.0 * 0.8 * 3.0 * 2.0 * sigma)
    # the shipped SWATH in a sea of Hs 4 m: the solve's damping is the one of its own response
    case = _drag_case(cd_vertical=1.0, cd_lateral=1.0)
    omega = np.asarray(case.omega, dtype=float)
    hs, tp = 4.0, 12.0
    wp = 2 * np.pi / tp
    spectrum = 5 / 16 * hs**2 * wp**4 / omega**5 * np.exp(-1.25 * (wp / omega) ** 4)     # Bretschneider
    case = dataclasses.replace(case, crossflow_drag=dict(cd_vertical=1.0, cd_lateral=1.0, wave_spectrum=spectrum))
    res = st.solve(case)
    stations = case.hull.underwater_sections(case.draught, case.trim)
    x = np.array([s.x for s in stations]) - case.motion_origin()[0]
    again = drag_damping(res.rao_per_amplitude.values, res.omega_e.values, drag_strips(stations, x, integration_weights(x)),
                         rho=case.rho, cd_vertical=1.0, cd_lateral=1.0, wave_spectrum=spectrum, omega=omega)
    stored = res.viscous_damping.values
    assert np.abs(again - stored).max() <= 1e-3 * np.abs(stored).max()
    # one damping for the whole sea: the same B at every wave frequency of a speed and direction
    assert np.allclose(stored[0, 0, :, 2, 2], stored[0, 0, 0, 2, 2], rtol=1e-12) and stored[0, 0, 0, 2, 2] > 0


def test_crossflow_drag_sea_from_the_case_file_is_the_python_apis_spectrum(tmp_path):
    # [crossflow_drag] sea = { hs, tp } (gamma 1) against the Python API given the Bretschneider
    # spectrum written out by hand: the same irregular-sea drag damping
    import dataclasses

    text = (SWATH / "fins.toml").read_text().replace(
        "wave_amplitude = 1.0                  # m: linearised at the response to 1 m waves",
        "sea = { hs = 4.0, tp = 12.0 }")
    (tmp_path / "hull.csv").write_bytes((SWATH / "hull.csv").read_bytes())
    (tmp_path / "case.toml").write_text(text)
    case = st.Case.read(tmp_path / "case.toml")
    assert case.crossflow_drag["sea"] == {"hs": 4.0, "tp": 12.0, "gamma": 1.0}
    case = dataclasses.replace(case, speeds=case.speeds[:1], fins=[])
    from_file = st.solve(case)
    omega = np.asarray(case.omega, dtype=float)
    wp = 2 * np.pi / 12.0
    spectrum = 5 / 16 * 4.0**2 * wp**4 / omega**5 * np.exp(-1.25 * (wp / omega) ** 4)
    by_hand = st.solve(dataclasses.replace(case, crossflow_drag=dict(cd_vertical=1.0, cd_lateral=1.0,
                                                                      wave_spectrum=spectrum)))
    B, B_ref = from_file.viscous_damping.values, by_hand.viscous_damping.values
    assert np.abs(B_ref).max() > 0
    assert np.abs(B - B_ref).max() <= 1e-8 * np.abs(B_ref).max()
    for bad, message in (("sea = { hs = 4.0 }", "needs hs in m and tp in s"),
                         ("sea = { hs = 4.0, tp = -1.0 }", r"sea.tp = -1.0"),
                         ("sea = { hs = 4.0, tp = 12.0, gamma = 0.5 }", ">= 1"),
                         ("sea = 4.0", "a table")):
        (tmp_path / "case.toml").write_text(text.replace("sea = { hs = 4.0, tp = 12.0 }", bad))
        with pytest.raises(InputError, match=message):
            st.Case.read(tmp_path / "case.toml")
