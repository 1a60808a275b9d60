"""geometry.curves.pchip (offsets' interpolation between waterlines) against an independent
implementation (scipy's PchipInterpolator) and against the shape it must preserve."""

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from striptheory.geometry.curves import pchip


@pytest.mark.parametrize("seed", range(8))
def test_pchip_equals_scipys_on_random_data_with_flats_and_extrema(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 25))
    x = np.cumsum(rng.uniform(0.05, 1.0, n))
    y = rng.normal(size=n) if seed % 2 else np.cumsum(rng.uniform(0.0, 1.0, n))
    if n > 3:
        y[2] = y[1]                      # a flat interval
    x_new = np.linspace(x[0], x[-1], 777)
    expected = PchipInterpolator(x, y)(x_new)
    np.testing.assert_allclose(pchip(x, y, x_new), expected, rtol=0, atol=1e-13 * max(1.0, np.abs(expected).max()))


def test_pchip_keeps_monotone_offsets_monotone_and_passes_through_the_points():
    z = np.array([-1.0, -0.9, -0.5, -0.45, 0.0])
    y = np.array([0.0, 0.6, 0.95, 1.0, 1.0])     # a bilge rising to a vertical side
    fine = np.linspace(z[0], z[-1], 2001)
    yf = pchip(z, y, fine)
    assert np.all(np.diff(yf) >= -1e-15) and yf.max() <= 1.0 + 1e-15
    np.testing.assert_allclose(pchip(z, y, z), y, atol=1e-15)
