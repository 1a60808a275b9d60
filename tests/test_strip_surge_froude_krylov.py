"""Surge Froude-Krylov force from the sections' pressure integral Q = int_A e^{kz} cos(k y sin mu) dA."""

import numpy as np
import pytest
from scipy import integrate

from striptheory.hydro import strip


def _rectangle_half(b, T, n=7):
    """Port half of a b x T rectangle: keel centre, bilge corner, waterline."""
    keel = np.column_stack([np.linspace(0.0, b, n), np.full(n, -T)])
    side = np.column_stack([np.full(n, b), np.linspace(-T, 0.0, n)])[1:]
    return np.vstack([keel, side])


@pytest.mark.parametrize("k, mu_deg", [(0.3, 180.0), (2.0, 90.0), (1.1, 35.0), (1e-9, 120.0)])
def test_pressure_integral_of_rectangle_equals_closed_form(k, mu_deg):
    b, T = 0.8, 0.5
    s = np.sin(np.radians(mu_deg))
    expected = -np.expm1(-k * T) / k * 2.0 * (np.sin(k * s * b) / (k * s) if abs(k * s) > 1e-12 else b)
    got = strip.section_pressure_integral([_rectangle_half(b, T)], np.array(k), np.radians(mu_deg))
    np.testing.assert_allclose(got, expected, rtol=1e-12)


@pytest.mark.parametrize("n, k", [(60, 0.5), (60, 7.0), (4, 3.0)])
def test_default_gauss_order_keeps_the_closed_form_on_fine_and_coarse_polygons(n, k):
    # the fewest points per edge with (k l)^2n / (2n)! < 1e-12 (3 on the fine polygon in long
    # waves, 7 on the coarse one): to rounding either way
    b, T, mu = 0.8, 0.5, np.radians(70.0)
    s = np.sin(mu)
    expected = -np.expm1(-k * T) / k * 2.0 * np.sin(k * s * b) / (k * s)
    q, qz = strip.section_pressure_integrals([_rectangle_half(b, T, n)], np.array(k), mu)
    np.testing.assert_allclose(q, expected, rtol=1e-12)
    q16, qz16 = strip.section_pressure_integrals([_rectangle_half(b, T, n)], np.array(k), mu, nodes=16)
    np.testing.assert_allclose(qz, qz16, rtol=1e-12)


@pytest.mark.parametrize("name", ["wigley1", "s175", "catamaran", "seed002_swath"])
def test_default_gauss_order_equals_sixteen_points_on_the_shipped_hulls_stations(name):
    # the rule takes its edge length from the edges that add anything (not the waterline closure,
    # dz = 0, nor the centreline, y = 0): every station, waves down to lambda = B / 2
    import striptheory as st

    case = st.Case.read(f"hulls/{name}/case.toml")
    stations = [s for s in case.hull.underwater_sections(case.draught) if s.contours]
    beam = max(max(np.abs(c[:, 0]).max() for c in s.contours) for s in stations)
    k = np.repeat(np.geomspace(1e-3, 4.0 * np.pi / beam, 12), 4)
    mu = np.tile(np.radians([180.0, 150.0, 90.0, 20.0]), 12)
    for s in stations[::3]:
        got = strip.section_pressure_integrals(s.contours, k, mu)
        reference = strip.section_pressure_integrals(s.contours, k, mu, nodes=16)
        for a, b in zip(got, reference):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max())


def test_pressure_integral_of_off_centre_semicircle_demihull_equals_area_quadrature():
    """A demihull (full contour between two waterline points at y > 0), mirrored to starboard."""
    yc, R, k, mu = 2.0, 0.6, 0.9, np.radians(60.0)
    theta = np.linspace(np.pi, 2 * np.pi, 400)
    contour = np.column_stack([yc + R * np.cos(theta), R * np.sin(theta)])
    got = strip.section_pressure_integral([contour], np.array(k), mu, nodes=4)
    s = np.sin(mu)
    val, _ = integrate.dblquad(
        lambda z, y: np.exp(k * z) * np.cos(k * s * y), yc - R, yc + R, lambda y: -np.sqrt(R**2 - (y - yc) ** 2), lambda y: 0.0
    )
    # polygon of 400 points: area error ~ (pi/400)^2 / 6 relative
    np.testing.assert_allclose(got, 2.0 * val, rtol=3e-5)


def test_surge_froude_krylov_tends_to_hydrostatic_slope_force_in_long_head_waves():
    """Long waves: F1 -> -rho g V d zeta/dx = -i k rho g V for head seas (crest at the origin)."""
    x = np.linspace(-1.5, 1.5, 41)
    half_breadth = 0.15 * (1 - (2 * x / 3.0) ** 2)
    T = 0.1875
    k, mu, rho, g = 1e-4, np.pi, 1000.0, 9.81
    Q = np.array([strip.section_pressure_integral([_rectangle_half(max(hb, 1e-9), T)], np.array(k), mu) for hb in half_breadth])
    phase = strip.wave_phase_factor(x, k, mu)
    F1 = strip.surge_froude_krylov_force(x, Q, phase, k, mu, rho, g)
    volume = np.trapezoid(2 * half_breadth * T, x)
    np.testing.assert_allclose(F1, -1j * k * rho * g * volume, rtol=2e-4)
