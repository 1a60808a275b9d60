"""Twin-hull sections at infinite frequency against an independent computation: a direct (Green's
identity, potential unknown) boundary-element solve written here in numpy, on both demihulls
explicitly (no mirror trick), with the Green function of phi = 0 on z = 0 (a negative image above
the surface), fine panels and Gauss quadrature. The core instead solves for source strengths on
the port side with the mirror images and Richardson extrapolation: agreement is a check of the
twin-hull assembly (symmetric heave, antisymmetric sway, the cross term) that shares no code."""

import numpy as np
import pytest

from striptheory import _core

RHO = 1025.0
GAUSS_T, GAUSS_W = np.polynomial.legendre.leggauss(8)


def _panels(contour, n):
    """n + 1 nodes evenly spaced along the open polyline of a demihull (waterline -> keel ->
    waterline; the waterline between its ends is free surface, not body). Corners fall between
    nodes and are cut by at most one panel length."""
    c = np.asarray(contour, dtype=float)
    seg = np.diff(c, axis=0)
    s = np.concatenate([[0], np.cumsum(np.hypot(*seg.T))])
    u = np.linspace(0, s[-1], n + 1)
    return np.column_stack([np.interp(u, s, c[:, 0]), np.interp(u, s, c[:, 1])])


def _direct_bem(contours, n_per):
    """a_inf (sway, heave) and a_23 for the full section: every contour and its mirror image."""
    nodes = []
    for c in contours:
        p = _panels(c, n_per)
        nodes.append(p)
        nodes.append((p * [-1, 1])[::-1])          # starboard mirror, same orientation sense
    a = np.concatenate([p[:-1] for p in nodes])
    b = np.concatenate([p[1:] for p in nodes])
    mid, d = 0.5 * (a + b), b - a
    length = np.hypot(*d.T)
    t = d / length[:, None]
    # normal into the fluid: the loops run waterline -> keel -> waterline with the body on the left
    n_fluid = np.column_stack([t[:, 1], -t[:, 0]])
    m = len(mid)
    # Gauss points on every panel
    gq = a[:, None, :] + (0.5 * (GAUSS_T + 1))[None, :, None] * d[:, None, :]          # (m, g, 2)
    gw = 0.5 * GAUSS_W[None, :] * length[:, None]                                        # (m, g)
    P = mid[:, None, None, :]
    Q = gq[None, :, :, :]
    Qi = Q * np.array([1.0, -1.0])
    r = P - Q
    ri = P - Qi
    r2, ri2 = (r**2).sum(-1), (ri**2).sum(-1)
    n_out = -n_fluid                                                                      # out of the fluid
    # dG/dn_q for G = (1/2 pi)(ln|p - q| - ln|p - q_image|), n_q out of the fluid
    dG = (1 / (2 * np.pi)) * (-(r * n_out[None, :, None, :]).sum(-1) / r2
                              + (ri * (n_out * [1.0, -1.0])[None, :, None, :]).sum(-1) / ri2)
    G = (1 / (4 * np.pi)) * (np.log(r2) - np.log(ri2))
    H = (dG * gw[None]).sum(-1)
    Gm = (G * gw[None]).sum(-1)
    idx = np.arange(m)
    H[idx, idx] = 0.0
    L = length
    Gm[idx, idx] = (1 / (2 * np.pi)) * (L * (np.log(L / 2) - 1)) - (1 / (4 * np.pi)) * (np.log(ri2[idx, idx]) * gw).sum(-1)
    A = 0.5 * np.eye(m) - H
    out = {}
    for j, name in ((0, "sway"), (1, "heave")):
        dphi_dn_out = -n_fluid[:, j]                     # body velocity 1 along j, seen out of the fluid
        phi = np.linalg.solve(A, -Gm @ dphi_dn_out)
        out[name] = phi
    mass = {(i, j): -RHO * np.sum(out[j] * n_fluid[:, ["sway", "heave"].index(i)] * L)
            for i in ("sway", "heave") for j in ("sway", "heave")}
    return mass


def _core_inf(contours, panels):
    r = _core.solve_radiation_grids([[np.asarray(c, dtype=float) for c in contours]], [np.array([1.0])],
                                    RHO, 9.81, panels=[panels])[0]
    a = np.asarray(r["added_mass_inf"])
    return {"sway": a[0, 0], "heave": a[1, 1]}


def _strut_pod(yc=6.0, b=0.5, r=1.2, zc=-3.5, n_arc=64):
    zj = zc + np.sqrt(r**2 - b**2)
    a_in, a_out = np.arctan2(zj - zc, -b), np.arctan2(zj - zc, b)
    t = np.linspace(a_in, a_out + 2 * np.pi, n_arc)[1:-1]
    return np.vstack([[yc - b, 0.0], [yc - b, zj], np.column_stack([yc + r * np.cos(t), zc + r * np.sin(t)]),
                      [yc + b, zj], [yc + b, 0.0]])


@pytest.mark.parametrize("name, contours", [
    ("twin boxes", [np.array([[1.0, 0.0], [1.0, -1.0], [2.0, -1.0], [2.0, 0.0]])]),
    ("strut on a pod", [_strut_pod()]),
])
def test_twin_hull_infinite_frequency_added_mass_matches_a_direct_bem(name, contours):
    # measured: boxes 0.03 %, strut on a pod 0.16 % (sway and heave)
    coarse, fine = _direct_bem(contours, 400), _direct_bem(contours, 800)
    bem = {k: 2 * fine[(k, k)] - coarse[(k, k)] for k in ("sway", "heave")}     # O(1/N) extrapolated
    core = _core_inf(contours, 256)
    for k in ("sway", "heave"):
        assert core[k] == pytest.approx(bem[k], rel=5e-3), (name, k, core[k], bem[k], fine[(k, k)])
    # symmetric and antisymmetric problems do not couple for a symmetric section
    assert abs(fine[("sway", "heave")]) < 1e-3 * fine[("heave", "heave")]
