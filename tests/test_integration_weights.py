"""The strip and hydrostatic integrals' spline weights (geometry.hydrostatics.integration_weights)
against an independent spline (scipy's CubicSpline, not-a-knot) and against exact polynomials."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from striptheory.geometry.hydrostatics import integrate_along, integration_weights


@pytest.mark.parametrize("n", [3, 4, 5, 8, 21, 61])
def test_spline_weights_equal_the_integral_of_scipys_not_a_knot_spline(n):
    x = np.sort(np.random.default_rng(n).uniform(-5.0, 5.0, n))
    reference = CubicSpline(x, np.eye(n), axis=1).integrate(x[0], x[-1])
    np.testing.assert_allclose(integration_weights(x), reference, rtol=0, atol=1e-13 * np.abs(reference).max())


@pytest.mark.parametrize("n", [4, 9, 30])
def test_spline_rule_integrates_cubics_exactly(n):
    # a not-a-knot spline through a cubic is that cubic
    x = np.sort(np.random.default_rng(7 * n).uniform(0.0, 3.0, n))
    f = lambda t: 2.0 - t + 0.5 * t**2 - 0.3 * t**3  # noqa: E731
    F = lambda t: 2.0 * t - t**2 / 2 + t**3 / 6 - 0.3 * t**4 / 4  # noqa: E731
    assert integrate_along(x, f(x)) == pytest.approx(F(x[-1]) - F(x[0]), rel=1e-12)
    # three points: the parabola through them
    x3 = np.array([0.0, 0.4, 1.7])
    g = 1.0 + x3 - 2.0 * x3**2
    assert integrate_along(x3, g) == pytest.approx(1.7 + 1.7**2 / 2 - 2.0 * 1.7**3 / 3, rel=1e-12)


def test_the_weights_are_not_shared_between_callers():
    x = np.linspace(0.0, 1.0, 6)
    w = integration_weights(x)
    w[:] = 0.0
    assert integration_weights(x).sum() == pytest.approx(1.0, rel=1e-14)
