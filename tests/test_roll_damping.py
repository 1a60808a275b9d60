"""Ikeda's viscous roll damping: each component against its published formula evaluated by hand,
scaling laws stated by Ikeda, the energy identity behind equivalent linearisation, and the
simplified (regression) form of the same method published by Ikeda's group (Kawahara, Maekawa &
Ikeda 2009) as a second method for a conventional cargo-ship form."""

from dataclasses import dataclass

import numpy as np
import pytest

from striptheory.errors import GeometryError, InputError, NumericalError
from striptheory.hydro.roll_damping import (
    bilge_radius,
    equivalent_linear,
    ikeda_damping_function,
    ikeda_roll_damping,
    iterate_roll_amplitude,
    lewis_coefficients,
    lewis_girth,
    nondimensional_roll_damping,
)

RHO = 1025.0
NU = 1.19e-6
G = 9.81


@dataclass
class Station:
    x: float
    beam: float
    draught: float
    area: float


def prismatic_hull(length, beam, draught, sigma, n=5):
    """Constant sections: every length integral is length times the sectional value."""
    return [Station(x, beam, draught, sigma * beam * draught) for x in np.linspace(0.0, length, n)]


def cargo_ship_hull(length=175.0, beam=25.4, draught=9.5, n=81):
    """A smooth conventional form: waterline beam B(1 - |xi|^3), area coefficient 0.97 - 0.35 xi^2."""
    x = np.linspace(0.0, length, n)
    xi = 2.0 * x / length - 1.0
    b = beam * (1.0 - np.abs(xi) ** 3)
    sigma = 0.97 - 0.35 * xi**2
    stations = [Station(xx, bb, draught, s * bb * draught) for xx, bb, s in zip(x, b, sigma)]
    volume = np.trapezoid([s.area for s in stations], x)
    return stations, volume / (length * beam * draught)


# ------------------------------------------------------------------- equivalent linearisation


def test_equivalent_linear_damping_dissipates_the_energy_of_the_quadratic_moment_per_cycle():
    omega, amplitude, b1, b2 = 0.47, np.radians(12.0), 3.0e6, 8.0e8
    t = np.linspace(0.0, 2.0 * np.pi / omega, 200001)
    rate = amplitude * omega * np.cos(omega * t)
    moment = b1 * rate + b2 * rate * np.abs(rate)
    work = np.trapezoid(moment * rate, t)
    linear_equivalent = work / np.trapezoid(rate * rate, t)
    assert equivalent_linear(b1, b2, omega, amplitude) == pytest.approx(linear_equivalent, rel=1e-6)


def test_roll_amplitude_iteration_finds_the_resonant_amplitude_of_a_quadratically_damped_roll():
    # At resonance phi = M / (B_eq omega), B_eq = B1 + 8/(3 pi) omega phi B2: a quadratic in phi.
    omega, moment, b1, b2 = 0.5, 2.0e6, 1.0e6, 5.0e8
    q = 8.0 / (3.0 * np.pi) * omega * b2
    exact = (-b1 + np.sqrt(b1**2 + 4.0 * q * moment / omega)) / (2.0 * q)
    amplitude, damping = iterate_roll_amplitude(
        lambda b: moment / (b * omega), lambda phi: equivalent_linear(b1, b2, omega, phi), 0.3)
    assert amplitude == pytest.approx(exact, rel=1e-5)
    assert damping == pytest.approx(moment / (exact * omega), rel=1e-5)


def test_roll_amplitude_iteration_reports_divergence_as_numerical_error():
    with pytest.raises(NumericalError):
        iterate_roll_amplitude(lambda b: 2.0 * b, lambda phi: phi, 0.1, max_iterations=20)


def test_nondimensional_damping_follows_ikedas_definition():
    volume, beam, b44 = 2.4e4, 25.4, 1.0e7
    expected = b44 / (RHO * volume * beam**2) * np.sqrt(beam / (2 * G))
    assert nondimensional_roll_damping(b44, volume=volume, beam=beam, rho=RHO, g=G) == pytest.approx(expected)


# ------------------------------------------------------------------- section geometry


@pytest.mark.parametrize("h0, sigma", [(1.0, np.pi / 4), (1.34, 0.97), (1.6, 0.8), (0.8, 0.7), (2.2, 0.9)])
def test_lewis_coefficients_give_a_contour_with_the_requested_breadth_draught_and_area(h0, sigma):
    a1, a3 = lewis_coefficients(h0, sigma)
    draught = 1.0
    scale = draught / (1.0 - a1 + a3)
    t = np.linspace(0.0, np.pi / 2.0, 40001)
    y = scale * ((1 + a1) * np.sin(t) - a3 * np.sin(3 * t))
    depth = scale * ((1 - a1) * np.cos(t) + a3 * np.cos(3 * t))
    half_area = np.trapezoid(depth, y)
    assert y[-1] == pytest.approx(h0 * draught, rel=1e-12)
    assert 2.0 * half_area / (2.0 * h0 * draught * draught) == pytest.approx(sigma, rel=1e-6)


def test_lewis_girth_of_a_semicircle_is_pi_times_radius():
    radius = 3.0
    girth = lewis_girth(2 * radius, radius, np.pi * radius**2 / 2)
    assert girth == pytest.approx(np.pi * radius, rel=1e-10)


def test_lewis_girth_equals_the_polyline_length_of_the_mapped_contour():
    beam, draught, sigma = 20.0, 8.0, 0.93
    a1, a3 = lewis_coefficients(beam / (2 * draught), sigma)
    scale = beam / (2 * (1 + a1 + a3))
    t = np.linspace(0.0, np.pi / 2.0, 200001)
    y = scale * ((1 + a1) * np.sin(t) - a3 * np.sin(3 * t))
    z = scale * ((1 - a1) * np.cos(t) + a3 * np.cos(3 * t))
    polyline = 2.0 * np.sum(np.hypot(np.diff(y), np.diff(z)))
    assert lewis_girth(beam, draught, sigma * beam * draught) == pytest.approx(polyline, rel=1e-8)


def test_bilge_radius_recovers_the_radius_of_a_rectangle_with_rounded_bilges():
    beam, draught, radius = 20.0, 8.0, 2.5
    area = beam * draught - 2.0 * radius**2 * (1.0 - np.pi / 4.0)
    assert bilge_radius(beam, draught, area) == pytest.approx(radius, rel=1e-12)


# ------------------------------------------------------------------- friction


def kato_friction_by_hand(*, length, beam, draught, cb, og, omega, amplitude, speed, surface):
    """Kato's laminar formula as Ikeda wrote it: B_F = 4/(3 pi) rho S r_f^3 phi_a omega C_f,
    C_f = 1.328 (3.22 r_f^2 phi_a^2 / (T nu))^-1/2 with T the roll period, times (1 + 4.1 U/(omega L))."""
    r_f = ((0.887 + 0.145 * cb) * surface / length - 2.0 * og) / np.pi
    period = 2.0 * np.pi / omega
    c_f = 1.328 * (3.22 * r_f**2 * amplitude**2 / (period * NU)) ** -0.5
    b_f0 = 4.0 / (3.0 * np.pi) * RHO * surface * r_f**3 * amplitude * omega * c_f
    return b_f0 * (1.0 + 4.1 * speed / (omega * length))


def test_laminar_friction_matches_katos_formula_evaluated_by_hand():
    length, beam, draught, sigma, kg = 4.0, 0.6, 0.24, 0.96, 0.26
    surface = length * (1.7 * draught + sigma * beam)
    for speed in (0.0, 1.2):
        result = ikeda_roll_damping(
            prismatic_hull(length, beam, draught, sigma), length=length, beam=beam, draught=draught,
            block_coefficient=sigma, kg=kg, omega=3.1, speed=speed, roll_amplitude=np.radians(8.0),
            rho=RHO, kinematic_viscosity=NU, wetted_surface=surface, friction_regime="laminar")
        expected = kato_friction_by_hand(length=length, beam=beam, draught=draught, cb=sigma,
                                         og=draught - kg, omega=3.1, amplitude=np.radians(8.0),
                                         speed=speed, surface=surface)
        assert result.friction == pytest.approx(expected, rel=1e-3)  # 0.787 is Ikeda's rounding


def test_full_scale_friction_matches_katos_formula_with_the_turbulent_skin_friction_term():
    # ITTC form of Kato's coefficient: C_f = 1.328 Re^-1/2 + 0.014 Re^-0.114, Re = 0.512 (r_f phi_a)^2 omega / nu.
    length, beam, draught, sigma, kg = 175.0, 25.4, 9.5, 0.97, 10.5
    omega, amplitude = 0.45, np.radians(12.0)
    surface = length * (1.7 * draught + sigma * beam)
    result = ikeda_roll_damping(prismatic_hull(length, beam, draught, sigma), length=length, beam=beam,
                                draught=draught, block_coefficient=sigma, kg=kg, omega=omega, speed=0.0,
                                roll_amplitude=amplitude, rho=RHO, kinematic_viscosity=NU,
                                wetted_surface=surface)
    r_f = ((0.887 + 0.145 * sigma) * surface / length - 2.0 * (draught - kg)) / np.pi
    reynolds = 0.512 * (r_f * amplitude) ** 2 * omega / NU
    c_f = 1.328 * reynolds**-0.5 + 0.014 * reynolds**-0.114
    expected = 4.0 / (3.0 * np.pi) * RHO * surface * r_f**3 * amplitude * omega * c_f
    assert result.friction == pytest.approx(expected, rel=2e-3)  # 0.787 and 0.00814 are rounded


def test_friction_grows_with_wetted_surface_with_frequency_and_with_speed():
    stations, cb = cargo_ship_hull()
    common = dict(length=175.0, beam=25.4, draught=9.5, block_coefficient=cb, kg=9.5,
                  roll_amplitude=np.radians(10.0))
    omega = np.array([0.2, 0.4, 0.8])
    base = ikeda_roll_damping(stations, omega=omega, speed=0.0, **common).friction
    assert np.all(np.diff(base) > 0)
    larger = ikeda_roll_damping(stations, omega=omega, speed=0.0, wetted_surface=1.2 * 5800.0, **common).friction
    smaller = ikeda_roll_damping(stations, omega=omega, speed=0.0, wetted_surface=5800.0, **common).friction
    assert np.all(larger > smaller)
    moving = ikeda_roll_damping(stations, omega=omega, speed=6.0, **common).friction
    assert moving / base == pytest.approx(1.0 + 4.1 * 6.0 / (omega * 175.0), rel=1e-12)


def test_laminar_friction_scales_with_the_square_root_of_frequency_at_zero_speed():
    stations, cb = cargo_ship_hull()
    result = ikeda_roll_damping(stations, length=175.0, beam=25.4, draught=9.5, block_coefficient=cb,
                                kg=9.5, omega=np.array([0.1, 0.4]), speed=0.0,
                                roll_amplitude=0.1, friction_regime="laminar")
    assert result.friction[1] / result.friction[0] == pytest.approx(2.0, rel=1e-12)


def test_default_wetted_surface_is_close_to_the_empirical_formula_for_a_cargo_form():
    stations, cb = cargo_ship_hull()
    girth_integral = np.trapezoid(lewis_girth(*np.array([[s.beam, s.draught, s.area] for s in stations]).T),
                                  [s.x for s in stations])
    # Ikeda's estimate S = L (1.7 d + C_B B) for conventional forms.
    assert girth_integral == pytest.approx(175.0 * (1.7 * 9.5 + cb * 25.4), rel=0.05)


# ------------------------------------------------------------------- eddy making


def test_eddy_of_circular_sections_rolling_about_their_centre_matches_ikedas_formula_by_hand():
    # Circle: a1 = a3 = 0, r_max = d, gamma = f3, R = d, so C_R = C_P (1 - f1)^2 (1 + f2).
    radius, length = 1.0, 10.0
    sigma = np.pi / 4.0
    f1 = 0.5 * (1 + np.tanh(20 * (sigma - 0.7)))
    f2 = 0.5 * (1 - np.cos(np.pi * sigma)) - 1.5 * (1 - np.exp(-5 * (1 - sigma))) * np.sin(np.pi * sigma) ** 2
    f3 = 1 + 4 * np.exp(-1.65e5 * (1 - sigma) ** 2)
    c_p = 0.5 * (0.87 * np.exp(-f3) - 4 * np.exp(-0.187 * f3) + 3)
    c_r = c_p * (1 - f1) ** 2 * (1 + f2)
    omega, amplitude = 2.0, 0.2
    expected = 4.0 / (3.0 * np.pi) * RHO * radius**4 * omega * amplitude * c_r * length
    result = ikeda_roll_damping(prismatic_hull(length, 2 * radius, radius, sigma), length=length,
                                beam=2 * radius, draught=radius, block_coefficient=sigma, kg=radius,
                                omega=omega, speed=0.0, roll_amplitude=amplitude)
    assert result.eddy == pytest.approx(expected, rel=1e-9)


def test_eddy_of_a_circle_about_its_centre_is_negligible_beside_a_full_section():
    common = dict(length=10.0, omega=2.0, speed=0.0, roll_amplitude=0.2)
    circle = ikeda_roll_damping(prismatic_hull(10.0, 2.0, 1.0, np.pi / 4), beam=2.0, draught=1.0,
                                block_coefficient=np.pi / 4, kg=1.0, **common).eddy
    full = ikeda_roll_damping(prismatic_hull(10.0, 2.0, 1.0, 0.98), beam=2.0, draught=1.0,
                              block_coefficient=0.98, kg=1.0, **common).eddy
    assert circle < 0.01 * full


def test_eddy_damping_is_proportional_to_frequency_times_amplitude_at_zero_speed():
    stations, cb = cargo_ship_hull()
    result = ikeda_roll_damping(stations, length=175.0, beam=25.4, draught=9.5, block_coefficient=cb,
                                kg=10.0, omega=np.array([[0.3], [0.6]]), speed=0.0,
                                roll_amplitude=np.array([0.05, 0.15]))
    eddy = result.eddy
    assert eddy[1, 0] / eddy[0, 0] == pytest.approx(2.0, rel=1e-12)
    assert eddy[0, 1] / eddy[0, 0] == pytest.approx(3.0, rel=1e-12)


def test_eddy_is_reduced_with_speed_by_ikedas_factor():
    stations, cb = cargo_ship_hull()
    omega, speed, length = 0.5, np.array([0.0, 2.0, 5.0, 10.0]), 175.0
    eddy = ikeda_roll_damping(stations, length=length, beam=25.4, draught=9.5, block_coefficient=cb,
                              kg=10.0, omega=omega, speed=speed, roll_amplitude=0.15).eddy
    k = omega * length / speed[1:]
    factor = (0.04 * k) ** 2 / (1 + (0.04 * k) ** 2)
    assert eddy[1:] / eddy[0] == pytest.approx(factor, rel=1e-12)
    assert np.all(np.diff(eddy) < 0)


# ------------------------------------------------------------------- lift


def test_lift_matches_ikedas_formula_by_hand_and_is_zero_at_zero_speed_and_linear_in_speed():
    length, beam, draught, sigma, kg = 100.0, 16.0, 6.0, 0.98, 7.0
    speed = np.array([0.0, 3.0, 6.0])
    result = ikeda_roll_damping(prismatic_hull(length, beam, draught, sigma), length=length,
                                beam=beam, draught=draught, block_coefficient=sigma, kg=kg,
                                omega=0.6, speed=speed, roll_amplitude=0.1)
    og = draught - kg
    k_n = 2 * np.pi * draught / length + 0.3 * (4.1 * beam / length - 0.045)  # kappa = 0.3 for Cm 0.98
    l_0, l_r = 0.3 * draught, 0.5 * draught
    expected = (RHO / 2 * length * draught * speed * k_n * l_0 * l_r
                * (1 - 1.4 * og / l_r + 0.7 * og**2 / (l_0 * l_r)))
    assert result.lift[0] == 0.0
    assert result.lift == pytest.approx(expected, rel=1e-12)
    assert result.lift[2] == pytest.approx(2 * result.lift[1], rel=1e-12)


# ------------------------------------------------------------------- bilge keels


def bilge_keel_by_hand(*, beam, draught, sigma, og, breadth, keel_length, omega, amplitude):
    """Ikeda's normal-force and hull-pressure damping of a pair of keels on constant sections."""
    h0 = beam / (2 * draught)
    radius = np.sqrt(2 * beam * draught * (1 - sigma) / (4 - np.pi))
    m1, m2 = radius / draught, og / draught
    r = draught * np.sqrt((h0 - 0.293 * m1) ** 2 + (1 - m2 - 0.293 * m1) ** 2)
    f = 1 + 0.3 * np.exp(-160 * (1 - sigma))
    c_d = 22.5 * breadth / (np.pi * r * amplitude * f) + 2.40
    normal = 8 / (3 * np.pi) * RHO * r**3 * keel_length * breadth * omega * amplitude * f**2 * c_d
    m3, m4 = 1 - m1 - m2, h0 - m1
    den = (h0 - 0.215 * m1) * (1 - 0.215 * m1)
    m5 = (0.414 * h0 + 0.0651 * m1**2 - (0.382 * h0 + 0.0106) * m1) / den
    m6 = (0.414 * h0 + 0.0651 * m1**2 - (0.382 + 0.0106 * h0) * m1) / den
    s0 = 0.3 * np.pi * f * r * amplitude + 1.95 * breadth
    assert s0 > 0.25 * np.pi * radius  # the case evaluated below
    m7 = s0 / draught - 0.25 * np.pi * m1
    m8 = m7 + 0.414 * m1
    a = (m3 + m4) * m8 - m7**2
    b = m4**3 / (3 * (h0 - 0.215 * m1)) + (1 - m1) ** 2 * (2 * m3 - m2) / (6 * (1 - 0.215 * m1)) + m1 * (m3 * m5 + m4 * m6)
    cp_minus = -22.5 * breadth / (np.pi * r * f * amplitude) - 1.2
    integral = -a * cp_minus + 1.2 * b
    hull = 4 / (3 * np.pi) * RHO * r**2 * draught**2 * omega * amplitude * f**2 * integral * keel_length
    return normal, hull


def test_bilge_keel_parts_match_ikedas_formulas_by_hand():
    length, beam, draught, sigma, kg = 100.0, 16.0, 6.0, 0.985, 7.0
    keel = dict(breadth=0.45, x_start=30.0, x_end=70.0)
    omega, amplitude = 0.55, np.radians(15.0)
    result = ikeda_roll_damping(prismatic_hull(length, beam, draught, sigma), length=length,
                                beam=beam, draught=draught, block_coefficient=sigma, kg=kg,
                                omega=omega, speed=0.0, roll_amplitude=amplitude, bilge_keels=[keel])
    normal, hull = bilge_keel_by_hand(beam=beam, draught=draught, sigma=sigma, og=draught - kg,
                                      breadth=0.45, keel_length=40.0, omega=omega, amplitude=amplitude)
    assert result.bilge_keel_normal == pytest.approx(normal, rel=1e-9)
    assert result.bilge_keel_hull_pressure == pytest.approx(hull, rel=1e-9)


def test_bilge_keel_damping_is_zero_without_keels_and_grows_with_keel_breadth():
    stations, cb = cargo_ship_hull()
    common = dict(length=175.0, beam=25.4, draught=9.5, block_coefficient=cb, kg=10.0,
                  omega=0.45, speed=0.0, roll_amplitude=np.radians(10.0))
    assert ikeda_roll_damping(stations, **common).bilge_keel == 0.0
    values = [float(ikeda_roll_damping(stations, bilge_keels=[dict(breadth=b, x_start=60.0, x_end=115.0)],
                                       **common).bilge_keel) for b in (0.2, 0.4, 0.6, 0.8)]
    assert np.all(np.diff(values) > 0)


# ------------------------------------------------------------------- second method: Kawahara et al.


def kawahara_eddy(cb, b_d, cm, og_d, omega_hat, amplitude):
    """Simplified eddy component (Kawahara, Maekawa & Ikeda 2009), nondimensional, zero speed."""
    a_e = (-0.0182 * cb + 0.0155) * (b_d - 1.8) ** 3 + (
        -79.414 * cb**4 + 215.695 * cb**3 - 215.883 * cb**2 + 93.894 * cb - 14.848)
    b_e1 = ((3.98 * cb - 5.1525) * (-0.2 * b_d + 1.6) * og_d
            * ((0.9717 * cb**2 - 1.55 * cb + 0.723) * og_d + 0.04567 * cb + 0.9408))
    b_e2 = (0.25 * og_d + 0.95) * og_d - 219.2 * cb**3 + 443.7 * cb**2 - 283.3 * cb + 59.6
    b_e3 = -15 * cb * b_d + 46.5 * cb + 11.2 * b_d - 28.6
    c_r = a_e * np.exp(b_e1 + b_e2 * cm**b_e3)
    return 4 * omega_hat * amplitude * c_r / (3 * np.pi * cb * b_d**3)


def kawahara_bilge_keel(cb, b_d, cm, og_d, amplitude_deg, bk_b, lbk_l, omega_hat):
    """Simplified bilge-keel component (Kawahara, Maekawa & Ikeda 2009), nondimensional."""
    f1 = (-0.3651 * cb + 0.3907) * (b_d - 2.83) ** 2 - 2.21 * cb + 2.632
    f2 = 0.00255 * amplitude_deg**2 + 0.122 * amplitude_deg + 0.4794
    f3 = (-0.8913 * bk_b**2 - 0.0733 * bk_b) * lbk_l**2 + (5.2857 * bk_b**2 - 0.01185 * bk_b + 0.00189) * lbk_l
    b1 = (5 * bk_b + 0.3 * b_d - 0.2 * lbk_l + 0.00125 * amplitude_deg**2 - 0.0425 * amplitude_deg - 1.86) * og_d
    b2 = -15 * bk_b + 1.2 * cb - 0.1 * b_d - 0.0657 * og_d**2 + 0.0586 * og_d + 1.6164
    b3 = 2.5 * og_d + 15.75
    return f1 * f2 * f3 * np.exp(b1 + b2 * cm**b3) * omega_hat


OG_OVER_D = [-0.5, -0.2, 0.0, 0.1]


@pytest.fixture(scope="module")
def cargo_ship_at_zero_speed():
    """Nondimensional eddy and bilge-keel damping of the cargo form and the regression's values,
    keyed by OG/d (omega_hat 0.6, 10 degrees, keels 0.02 B broad over the middle quarter)."""
    length, beam, draught = 175.0, 25.4, 9.5
    stations, cb = cargo_ship_hull(length, beam, draught)
    omega_hat, amplitude = 0.6, np.radians(10.0)
    rows = {}
    for og_d in OG_OVER_D:
        result = ikeda_roll_damping(
            stations, length=length, beam=beam, draught=draught, block_coefficient=cb,
            kg=draught * (1 - og_d), omega=omega_hat / np.sqrt(beam / (2 * G)), speed=0.0,
            roll_amplitude=amplitude, midship_coefficient=0.97,
            bilge_keels=[dict(breadth=0.02 * beam, x_start=0.375 * length, x_end=0.625 * length)])
        nd = result.nondimensional(g=G)
        rows[og_d] = dict(
            eddy=float(nd["eddy"]), bilge_keel=float(nd["bilge_keel"]),
            eddy_simplified=kawahara_eddy(cb, beam / draught, 0.97, og_d, omega_hat, amplitude),
            bilge_keel_simplified=kawahara_bilge_keel(cb, beam / draught, 0.97, og_d, 10.0, 0.02, 0.25, omega_hat))
    return rows


@pytest.mark.parametrize("og_d", [
    -0.5, -0.2, 0.0,
    pytest.param(0.1, marks=pytest.mark.xfail(strict=True, reason=(
        "G below the waterline: eddy B44_hat 0.00064 here vs 0.00089 from the regression "
        "(ratio 0.72); ratios 0.97, 0.86, 0.77 at OG/d -0.5, -0.2, 0"))),
])
def test_eddy_agrees_with_the_simplified_ikeda_regression_for_a_cargo_form(cargo_ship_at_zero_speed, og_d):
    row = cargo_ship_at_zero_speed[og_d]
    assert row["eddy"] == pytest.approx(row["eddy_simplified"], rel=0.25), row


def test_eddy_grows_as_the_roll_axis_rises_as_in_the_simplified_ikeda_regression(cargo_ship_at_zero_speed):
    eddy = [cargo_ship_at_zero_speed[og_d]["eddy"] for og_d in OG_OVER_D]
    simplified = [cargo_ship_at_zero_speed[og_d]["eddy_simplified"] for og_d in OG_OVER_D]
    assert np.all(np.diff(eddy) < 0) and np.all(np.diff(simplified) < 0)


@pytest.mark.parametrize("og_d", OG_OVER_D)
def test_bilge_keel_agrees_with_the_simplified_ikeda_regression_for_a_cargo_form(cargo_ship_at_zero_speed, og_d):
    # Measured ratios (this method / regression): 0.99, 0.96, 0.94, 0.93 at OG/d -0.5, -0.2, 0, 0.1.
    row = cargo_ship_at_zero_speed[og_d]
    assert row["bilge_keel"] == pytest.approx(row["bilge_keel_simplified"], rel=0.10), row


# ------------------------------------------------------------------- interface


def test_results_broadcast_over_frequency_and_speed_and_add_the_callers_wave_damping():
    stations, cb = cargo_ship_hull()
    omega = np.linspace(0.2, 0.8, 4)[:, None]
    speed = np.array([0.0, 5.0, 10.0])
    wave = np.full((4, 3), 1.0e6)
    result = ikeda_roll_damping(stations, length=175.0, beam=25.4, draught=9.5, block_coefficient=cb,
                                kg=10.0, omega=omega, speed=speed, roll_amplitude=0.1, wave=wave,
                                bilge_keels=[dict(breadth=0.4, x_start=60.0, x_end=115.0, length=55.0)])
    assert result.total.shape == (4, 3)
    parts = result.friction + result.eddy + result.lift + result.bilge_keel_normal + result.bilge_keel_hull_pressure
    assert result.total == pytest.approx(parts + wave, rel=1e-12)


def test_damping_at_zero_amplitude_is_the_small_amplitude_limit_so_unexcited_roll_stays_finite():
    stations, cb = cargo_ship_hull()
    ship = dict(length=175.0, beam=25.4, draught=9.5, block_coefficient=cb, kg=10.0,
                bilge_keels=[dict(breadth=0.4, x_start=60.0, x_end=115.0)])
    at_zero = ikeda_roll_damping(stations, omega=0.5, speed=3.0, roll_amplitude=0.0, **ship)
    small = ikeda_roll_damping(stations, omega=0.5, speed=3.0, roll_amplitude=1e-7, **ship)
    assert at_zero.eddy == 0.0
    assert at_zero.bilge_keel > 0.0
    assert at_zero.total == pytest.approx(small.total, rel=1e-5)


def test_damping_function_for_the_equations_of_motion_returns_the_total_without_wave_damping():
    stations, cb = cargo_ship_hull()
    ship = dict(length=175.0, beam=25.4, draught=9.5, block_coefficient=cb, kg=10.0,
                bilge_keels=[dict(breadth=0.4, x_start=60.0, x_end=115.0)])
    function = ikeda_damping_function(stations, **ship)
    omega_e = np.array([[0.3, -0.5]])
    speed = np.array([[0.0], [5.0]])
    values = function(omega_e=omega_e, speed=speed, roll_amplitude=0.1)
    direct = ikeda_roll_damping(stations, omega=np.abs(omega_e), speed=speed, roll_amplitude=0.1, **ship).total
    assert values.shape == (2, 2)
    assert values == pytest.approx(direct, rel=1e-12)
    with pytest.raises(InputError):
        ikeda_damping_function(stations, wave=1.0, **ship)


def test_a_station_with_area_but_no_breadth_is_a_geometry_error():
    stations = prismatic_hull(10.0, 2.0, 1.0, 0.9)
    stations[2] = Station(5.0, 0.0, 1.0, 1.5)
    with pytest.raises(GeometryError, match="station 2"):
        ikeda_roll_damping(stations, length=10.0, beam=2.0, draught=1.0, block_coefficient=0.9,
                           kg=1.0, omega=1.0, speed=0.0, roll_amplitude=0.1)


def test_a_bulb_section_fuller_than_its_waterline_box_is_taken_as_the_fullest_lewis_form():
    common = dict(length=10.0, beam=2.0, draught=1.0, block_coefficient=0.9, kg=1.0, omega=1.0,
                  speed=0.0, roll_amplitude=0.1)
    bulb = prismatic_hull(10.0, 2.0, 1.0, 0.9)
    bulb[-1] = Station(10.0, 2.0, 1.0, 2.4)  # more area than 2.0 x 1.0
    fullest = prismatic_hull(10.0, 2.0, 1.0, 0.9)
    fullest[-1] = Station(10.0, 2.0, 1.0, 0.999 * 2.0)
    with_bulb = ikeda_roll_damping(bulb, **common)
    assert with_bulb.eddy == pytest.approx(ikeda_roll_damping(fullest, **common).eddy, rel=1e-12)
    assert with_bulb.volume == pytest.approx(np.trapezoid([s.area for s in bulb], [s.x for s in bulb]))


@pytest.mark.parametrize("bad", [dict(omega=-1.0), dict(omega=0.0), dict(roll_amplitude=-0.1), dict(speed=-2.0)])
def test_non_positive_frequency_or_negative_amplitude_or_speed_is_an_input_error(bad):
    arguments = dict(omega=1.0, speed=0.0, roll_amplitude=0.1) | bad
    with pytest.raises(InputError):
        ikeda_roll_damping(prismatic_hull(10.0, 2.0, 1.0, 0.9), length=10.0, beam=2.0, draught=1.0,
                           block_coefficient=0.9, kg=1.0, **arguments)


def test_a_bilge_keel_outside_the_hull_or_with_inconsistent_length_is_an_input_error():
    common = dict(length=10.0, beam=2.0, draught=1.0, block_coefficient=0.9, kg=1.0, omega=1.0,
                  speed=0.0, roll_amplitude=0.1)
    with pytest.raises(InputError, match="outside"):
        ikeda_roll_damping(prismatic_hull(10.0, 2.0, 1.0, 0.9),
                           bilge_keels=[dict(breadth=0.1, x_start=5.0, x_end=12.0)], **common)
    with pytest.raises(InputError, match="length"):
        ikeda_roll_damping(prismatic_hull(10.0, 2.0, 1.0, 0.9),
                           bilge_keels=[dict(breadth=0.1, x_start=2.0, x_end=6.0, length=3.0)], **common)


def test_bracketed_equivalent_damping_is_each_combinations_own_root_and_refuses_a_rising_damping():
    # One roll dof per combination: eta = F / (C - w^2 M + i w b); the equivalent damping b solves
    # b = b0 + kappa |eta(b)| (damping growing with the amplitude), found independently by brentq.
    from scipy.optimize import brentq

    from striptheory.hydro.motions import _bracketed_roll_damping

    w = np.linspace(0.3, 1.2, 25)
    C, M, F, b0, kappa = 4.0e7, 5.0e7, 2.0e6, 1.0e6, 3.0e8
    eta_of = lambda b: (F / (C - w**2 * M + 1j * w * b))[..., None] * np.eye(6)[3]  # noqa: E731
    damping_at = lambda eta: b0 + kappa * np.abs(eta[..., 3])  # noqa: E731
    base = np.full(w.shape, b0)
    b, eta = _bracketed_roll_damping(base, damping_at(eta_of(base)), eta_of, damping_at, 40)
    for i, wi in enumerate(w):
        root = brentq(lambda x: b0 + kappa * abs(F / (C - wi**2 * M + 1j * wi * x)) - x, b0, 1e12, xtol=1e-6, rtol=1e-14)
        assert b[i] == pytest.approx(root, rel=1e-8)
    assert np.allclose(eta, eta_of(b), rtol=0, atol=1e-15)
    # a damping that rises as the roll falls has no bracket: the relaxed iteration must answer
    rising = lambda eta: b0 + 1e3 / np.abs(eta[..., 3])  # noqa: E731
    assert _bracketed_roll_damping(base, rising(eta_of(base)), eta_of, rising, 40) is None
