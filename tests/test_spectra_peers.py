"""The JONSWAP spectrum here equals wavespectra's (a well-kept xarray spectral library, in the
test extras as the cross-check: docs/architecture.md, "Libraries"), per rad/s instead of per Hz:
S(omega) = E(f) / (2 pi), both scaled so that 4 sqrt(m0) = Hs."""

import numpy as np
import pytest

from striptheory.seakeeping.spectra import Jonswap

jonswap = pytest.importorskip("wavespectra.construct.frequency").jonswap


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0])
def test_jonswap_equals_wavespectras_per_radian(gamma):
    hs, tp = 3.0, 9.0
    f = np.linspace(0.02, 1.0, 4000)
    theirs = np.asarray(jonswap(f, 1.0 / tp, gamma=gamma, hs=hs)) / (2 * np.pi)
    ours = Jonswap(hs, tp, gamma=gamma)(2 * np.pi * f)
    assert np.max(np.abs(ours - theirs)) < 1e-6 * ours.max()
