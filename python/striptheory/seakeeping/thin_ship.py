"""Steady wave profile along the hull: Michell thin-ship theory (seed 003 eqs. 10-12).

The hull becomes a centreplane source sheet (``centreplane_half_breadths``); the elevation at the
hull side is computed by the core (strip_core::thin_ship) or by the numpy implementation here,
which the tests hold the core to (``steady_wave_profile(method=...)``). Units: m, m/s; x in the
hull frame (m from the AP).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from striptheory import _core
from striptheory.errors import InputError
from striptheory.geometry.curves import gauss_legendre
from striptheory.seakeeping.spectra import G_DEFAULT


# Frame moving with the ship (x forward, z up), stream -U. The hull y = +-f(x, z) is replaced by
# sources q = -2 U df/dx on the centreplane; the Kelvin source at depth zeta_s < 0 (unit outflux)
# is G = -(1/4 pi)(1/r - 1/r') + T, and on y = 0 (wave condition U^2 phi_xx + g phi_z = 0,
# k0 = g/U^2, t = sec(theta), kp = k0 t^2):
#
#   T(X, Z) = (k0/pi^2) int_0^{pi/2} t^2 [PV int_0^inf e^{kZ} cos(k X cos th)/(k - kp) dk
#                                          + pi e^{kp Z} sin(k0 t X)] d theta,   Z = z + zeta_s
#
# (the PV integral is fore-aft symmetric; the free wave added cancels its waves ahead, X > 0).
# The elevation is zeta_s = (U/g) phi_x at z = 0; 1/r - 1/r' vanishes there. With df/dx constant
# on panels [xi_a, xi_b] x [zeta_a, zeta_b], the x-integral of dT/dX is a difference of T at the
# panel's ends and the zeta-integral is closed-form, so with E(u) = e^u E1(u) + ln(-u):
#
#   zeta_s(x) = -(2 / (k0 pi^2)) sum_ij C_ij Lambda_j(x - xi_i),
#   Lambda_j(X) = int_0^{pi/2} { Re E(k0 t^2 zeta_j + i k0 t X) + 2 pi H(-X) e^{k0 t^2 zeta_j} sin(k0 t X) } d theta
#
# where C_ij collects the panel slopes meeting at station edge xi_i and depth level zeta_j (each
# panel adds +-slope at its four corners; sum_j C_ij = 0 removes the common ln(k0 t)). The
# exponential integral is scipy's; the theta integral runs over t = cosh(v) on [1, T_MAX] with
# closed-form tails beyond (Re E ~ ln(k0 t) + ln|t zeta + i X|, sin(a t)/t^2).

MICHELL_T_MAX = 40.0  # sec(theta) beyond which the tails are closed-form


def _exp_e1_plus_log(u):
    """E(u) = e^u E1(u) + ln(-u) for Re u <= 0 (principal branches; finite at u = 0: -gamma)."""
    from scipy.special import exp1

    u = np.asarray(u, dtype=complex)
    out = np.empty_like(u)
    zero = u == 0
    far = np.abs(u) > 60.0
    near = ~zero & ~far
    un = u[near]
    out[near] = np.exp(un) * exp1(un) + np.log(-un)
    uf = u[far]  # asymptotic series of e^u E1(u), |u| > 60: 12 terms to 1e-16
    series = np.zeros_like(uf)
    term = 1.0 / uf
    for n in range(12):
        series += term
        term = term * (-(n + 1)) / uf
    out[far] = series + np.log(-uf)
    out[zero] = -np.euler_gamma
    return out


def _gauss_legendre_composite(a, b, intervals, order=8):
    nodes, weights = gauss_legendre(order)
    edges = np.linspace(a, b, intervals + 1)
    half = 0.5 * np.diff(edges)[:, None]
    mid = 0.5 * (edges[1:] + edges[:-1])[:, None]
    return (mid + half * nodes).ravel(), (half * weights).ravel()


def _theta_nodes_local(t_max, n=48):
    """Nodes t and weights of d(theta) on [1, t_max] for the smooth (local) part: t = cosh v."""
    v, w = _gauss_legendre_composite(0.0, math.acosh(t_max), max(1, n // 8))
    return np.cosh(v), w / np.cosh(v)


def _theta_nodes_wave(t_max, phase_max):
    """Nodes for the oscillatory part: cosh-mapped on [1, 2], uniform in t on [2, t_max], with
    about 10 nodes per oscillation of sin(phase_max t / t_max) on each."""
    first = max(8, int(math.ceil(phase_max / t_max / math.pi * 1.5)))
    v, wv = _gauss_legendre_composite(0.0, math.acosh(2.0), first)
    intervals = max(8, int(math.ceil(phase_max * (t_max - 2.0) / t_max / math.pi * 1.5)))
    t2, wt = _gauss_legendre_composite(2.0, t_max, intervals)
    t = np.concatenate([np.cosh(v), t2])
    w = np.concatenate([wv / np.cosh(v), wt / (t2 * np.sqrt(t2**2 - 1.0))])
    return t, w


def _log_tail(zeta, X, t_max):
    """int_{t_max}^inf (1/2) ln(t^2 zeta^2 + X^2) / t^2 dt (closed form)."""
    a, b = np.abs(zeta), np.abs(X)
    T = t_max
    with np.errstate(divide="ignore", invalid="ignore"):
        atan_term = np.where(b > 0, 2 * a / np.where(b > 0, b, 1.0) * np.arctan(b / np.where(a > 0, a * T, 1.0)),
                             2.0 / T)
        atan_term = np.where(a > 0, atan_term, 0.0)
        log_term = np.log(a**2 * T**2 + b**2) / T
    return 0.5 * (log_term + atan_term)


def _sin_tail(a, t_max):
    """int_{t_max}^inf sin(a t) / t^2 dt = sin(aT)/T - a Ci(|a| T) (odd in a)."""
    from scipy.special import sici

    a = np.asarray(a, dtype=float)
    aa = np.abs(a)
    ci = np.where(aa > 0, sici(np.where(aa > 0, aa * t_max, 1.0))[1], 0.0)
    return np.sin(a * t_max) / t_max - a * ci


def michell_coefficients(xi_edges, zeta_levels, half_breadth):
    """Panel slopes and corner coefficients of the centreplane source sheet.

    xi_edges (n,) increasing station x (m), zeta_levels (m,) increasing depths <= 0 ending at 0,
    half_breadth (n, m) f(xi_i, zeta_j) (m). Returns (slope (n-1, m-1) of df/dx at panel mid-depth,
    C (n, m))."""
    f = np.asarray(half_breadth, dtype=float)
    f_mid = 0.5 * (f[:, 1:] + f[:, :-1])
    slope = np.diff(f_mid, axis=0) / np.diff(xi_edges)[:, None]
    C = np.zeros_like(f)
    # panel p = (i, j) spans xi_i..xi_{i+1}, zeta_j..zeta_{j+1}: +Lambda(x - xi_i) - Lambda(x - xi_{i+1}),
    # each Lambda as [level j+1] - [level j]
    C[:-1, 1:] += slope
    C[:-1, :-1] -= slope
    C[1:, 1:] -= slope
    C[1:, :-1] += slope
    return slope, C


def michell_wave_elevation(x, xi_edges, zeta_levels, half_breadth, speed, *, g: float = G_DEFAULT,
                           field_depth: float = 0.0, parts: bool = False, include_local: bool = True,
                           include_wave: bool = True, t_max: float = MICHELL_T_MAX):
    """Thin-ship (Michell) steady wave elevation zeta_s (m, z up) at centreplane points ``x`` (m).

    The hull's half-breadth f (m) is given on the grid of station x ``xi_edges`` (m, increasing)
    and depths ``zeta_levels`` (m, increasing, <= 0, the last 0 = calm waterline); df/dx is
    constant on each panel. speed U > 0 m/s. ``field_depth`` < 0 gives (U/g) phi_x of the Kelvin
    part at that depth (the resistance check); parts=True returns (local, wave) separately;
    include_local=False skips the (costly, drag-free) local part, include_wave=False the free waves.
    Points should not sit on a station edge: the elevation has a logarithmic singularity where
    the waterline slope jumps (e.g. the stem).
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    xi = np.asarray(xi_edges, dtype=float)
    zl = np.asarray(zeta_levels, dtype=float) + float(field_depth)
    if not speed > 0:
        raise InputError(f"michell_wave_elevation: speed = {speed!r} m/s: expected > 0")
    if np.any(np.diff(xi) <= 0) or np.any(np.diff(zeta_levels) <= 0) or np.max(zeta_levels) > 0:
        raise InputError("michell_wave_elevation: stations must increase and depth levels increase to <= 0")
    k0 = g / speed**2
    _, C = michell_coefficients(xi, zeta_levels, half_breadth)
    X = x[:, None] - xi[None, :]  # (point, edge)

    # local part: Re E(k0 t^2 zeta_j + i k0 t X)
    t, w = _theta_nodes_local(t_max)
    local = np.zeros(x.size)
    for tk, wk in zip(t, w) if include_local else ():
        u = k0 * tk**2 * zl[None, None, :] + 1j * k0 * tk * X[:, :, None]
        local += wk * np.einsum("pij,ij->p", _exp_e1_plus_log(u).real, C)
    if include_local:
        local += np.einsum("pij,ij->p", _log_tail(zl[None, None, :], X[:, :, None], t_max), C)
    # the ln(k0 t) and the theta range below t = 1 (none) cancel by sum_j C_ij = 0

    # wave part: 2 pi H(-X) B_i(t) sin(k0 t X), B_i = sum_j C_ij e^{k0 t^2 zeta_j}
    t, w = _theta_nodes_wave(t_max, k0 * t_max * float(np.ptp(xi)) + 1.0) if include_wave else ((), ())
    behind = X < 0
    wave = np.zeros(x.size)
    for tk, wk in zip(t, w):
        B = C @ np.exp(k0 * tk**2 * zl)
        wave += wk * np.sum(np.where(behind, np.sin(k0 * tk * X), 0.0) * B[None, :], axis=1)
    # beyond t_max only levels at the field depth keep e^{k0 t^2 zeta} ~ 1 (others are < e^-30)
    top = C @ np.where(k0 * t_max**2 * np.abs(zl) < 1e-12, 1.0, 0.0) * float(include_wave)
    wave += np.sum(np.where(behind, _sin_tail(k0 * X, t_max), 0.0) * top[None, :], axis=1)
    wave *= 2.0 * np.pi
    scale = -2.0 / (k0 * np.pi**2)
    if parts:
        return scale * local, scale * wave
    return scale * (local + wave)


def _half_breadth_at_depths(contour, depths):
    """Outermost y (m) of a half contour (section frame, keel to waterline) at each depth z <= 0;
    0 where the depth is below the keel."""
    y, z = contour[:, 0], contour[:, 1]
    out = np.zeros(depths.size)
    for a in range(len(y) - 1):
        za, zb = z[a], z[a + 1]
        lo, hi = min(za, zb), max(za, zb)
        inside = (depths >= lo) & (depths <= hi)
        if not inside.any():
            continue
        if zb == za:
            ys = np.full(inside.sum(), max(y[a], y[a + 1]))
        else:
            ys = y[a] + (depths[inside] - za) / (zb - za) * (y[a + 1] - y[a])
        out[inside] = np.maximum(out[inside], ys)
    return out


def centreplane_half_breadths(hull, draught: float, trim: float = 0.0, n_levels: int = 9):
    """The immersed hull as thin-ship input: station x (m, hull frame), depth levels (m below the
    local calm waterline, increasing to 0) and half-breadths f (station, level) in m.
    Monohull stations only (thin-ship theory puts the sources on one centreplane)."""
    stations = hull.underwater_sections(draught, trim, n_points=None)
    depth = max((s.draught for s in stations if s.contours), default=0.0)
    if not depth > 0:
        raise InputError(f"{hull.name}: no immersed station at draught {draught:g} m")
    levels = np.linspace(-depth, 0.0, int(n_levels))
    f = np.zeros((len(stations), levels.size))
    for i, s in enumerate(stations):
        for c in s.contours:
            if abs(c[0, 0]) > 1e-9 * hull.length:
                raise InputError(f"{hull.name}: station {i} (x = {s.x:g} m) is a demihull contour; the thin-ship "
                                 "steady wave needs a centre hull")
            f[i] = np.maximum(f[i], _half_breadth_at_depths(c, levels))
    return np.array([s.x for s in stations]), levels, f


def steady_wave_profile(hull, draught: float, speeds, *, trim: float = 0.0, x=None, g: float = G_DEFAULT,
                        n_levels: int = 9, method: str = "auto") -> xr.DataArray:
    """Michell thin-ship steady wave elevation along the hull side (m, z up, from the calm
    waterline), DataArray over (speed, x) with x in the hull frame (m from the AP).

    Computed midway between stations (the source slopes are constant between them; at a station
    a slope jump would show a spurious logarithmic spike) and interpolated linearly to ``x``
    (default: those midpoints). speeds in m/s, > 0 (a zero speed gives a zero profile).
    method: "rust" (the core's michell_wave_elevation), "numpy" (michell_wave_elevation here),
    or "auto" (the core's when it has it)."""
    xi, levels, f = centreplane_half_breadths(hull, draught, trim, n_levels)
    mid = 0.5 * (xi[1:] + xi[:-1])
    x_out = mid if x is None else np.atleast_1d(np.asarray(x, dtype=float))
    U = np.atleast_1d(np.asarray(speeds, dtype=float))
    if np.any(~np.isfinite(U)) or np.any(U < 0):
        raise InputError(f"steady_wave_profile: speeds = {U}: expected finite speeds >= 0 m/s")
    core = None
    if method in ("auto", "rust"):
        core = getattr(_core, "michell_wave_elevation", None)
        if core is None and method == "rust":
            raise InputError("steady_wave_profile: method='rust' but the core has no michell_wave_elevation")
    elif method != "numpy":
        raise InputError(f"steady_wave_profile: method = {method!r}: expected 'auto', 'rust' or 'numpy'")
    out = np.zeros((U.size, x_out.size))
    for s, u in enumerate(U):
        if u == 0:
            continue
        if core is not None:
            zeta = np.asarray(core(mid, xi, levels, f, float(u), float(g)))
        else:
            zeta = michell_wave_elevation(mid, xi, levels, f, float(u), g=g)
        out[s] = np.interp(x_out, mid, zeta)
    return xr.DataArray(out, dims=("speed", "x"), coords={"speed": U, "x": x_out},
                        attrs={"units": "m", "long_name": "steady (Michell thin-ship) wave elevation at the hull side",
                               "method": "rust" if core is not None else "numpy"})
