"""Plane-curve helpers for station contours ((n, 2) arrays of (y, z) in metres): polygon area and
centroid, arc length, resampling that keeps corners, girth fractions, and the cut of a contour at a
waterline height.
"""

from __future__ import annotations

import functools
import math

import numpy as np

# Relative tolerance on coordinates (times the hull's size) below which two values count as equal.
REL_TOL = 1e-9
DEFAULT_POINTS_PER_CONTOUR = 48
# Vertices whose polyline turns by more than this keep their place when a dense contour is thinned.
CORNER_ANGLE_RAD = math.radians(20.0)


@functools.lru_cache(maxsize=32)
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the n-point Gauss-Legendre rule on [-1, 1] (read-only arrays, kept:
    numpy computes them from an eigenvalue problem on every call)."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    nodes.setflags(write=False)
    weights.setflags(write=False)
    return nodes, weights


def polygon_area_centroid(closed: np.ndarray) -> tuple[float, float, float]:
    """Signed area and centroid (y, z) of a polygon given by its vertices (closing edge implied)."""
    y, z = closed[:, 0], closed[:, 1]
    y1, z1 = np.roll(y, -1), np.roll(z, -1)
    cross = y * z1 - y1 * z
    area = 0.5 * cross.sum()
    if area == 0.0:
        return 0.0, float(np.mean(y)), float(np.mean(z))
    cy = ((y + y1) * cross).sum() / (6.0 * area)
    cz = ((z + z1) * cross).sum() / (6.0 * area)
    return float(area), float(cy), float(cz)


def polyline_length(points: np.ndarray) -> float:
    """Length of a polyline (m)."""
    return float(np.hypot(*np.diff(points, axis=0).T).sum()) if len(points) > 1 else 0.0


def drop_repeated_points(points: np.ndarray, tol: float) -> np.ndarray:
    keep = np.ones(len(points), dtype=bool)
    keep[1:] = np.hypot(*np.diff(points, axis=0).T) > tol
    return points[keep]


def resample_polyline(points: np.ndarray, n_points: int = DEFAULT_POINTS_PER_CONTOUR,
                      waterline_end: bool = True) -> np.ndarray:
    """Resample an open polyline to about ``n_points`` points, denser at corners, bilges and the end.

    Points are placed on the polyline itself. If the polyline has no more vertices than
    ``n_points``, every vertex is kept, so the resampled polyline is the same curve (same enclosed
    area and centroid). Denser polylines keep their corners (turns above 20 degrees) and are thinned
    elsewhere. Density grows with the local turning of the curve (bilges) and, if
    ``waterline_end``, towards the last point (the waterline, where the radiated wave is made).
    """
    pts = np.asarray(points, dtype=float)
    scale = max(float(np.ptp(pts, axis=0).max()), 1e-12)
    pts = drop_repeated_points(pts, REL_TOL * scale)
    if len(pts) < 2:
        return pts.copy()
    seg = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    total = s[-1]
    directions = np.diff(pts, axis=0) / seg[:, None]
    turn = np.zeros(len(pts))
    cosang = np.clip((directions[:-1] * directions[1:]).sum(axis=1), -1.0, 1.0)
    turn[1:-1] = np.arccos(cosang)

    if len(pts) <= n_points:
        knots = np.arange(len(pts))
    else:
        knots = np.flatnonzero(turn > CORNER_ANGLE_RAD)
        knots = np.unique(np.concatenate([[0], knots, [len(pts) - 1]]))

    # Density on a fine grid of arc length: 1 + turning (spread over ~5 % of the girth) + waterline.
    grid = np.linspace(0.0, total, 2001)
    sigma = 0.05 * total
    # sum_j turn_j exp(-((grid - s_j) / sigma)^2 / 2) over the turning vertices, in place (no
    # temporaries of the (grid, vertex) size beyond one: a dense contour has hundreds of vertices)
    turning = turn > 0.0
    gauss = np.subtract.outer(grid, s[turning])
    gauss *= gauss
    gauss *= -0.5 / sigma**2
    np.exp(gauss, out=gauss)
    density = 1.0 + (total / (0.5 * math.pi)) * (gauss @ turn[turning]) / (sigma * math.sqrt(2 * math.pi))
    if waterline_end:
        density += 2.0 * np.exp(-(total - grid) / (0.1 * total))
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(grid))])

    knot_w = np.interp(s[knots], grid, cumulative)
    intervals = max(int(n_points) - 1, len(knots) - 1)
    weights = np.diff(knot_w)
    counts = np.maximum(1, np.floor(weights / weights.sum() * intervals)).astype(int)
    # Hand out the remaining intervals to the pieces with the largest weight per interval.
    while counts.sum() < intervals:
        counts[np.argmax(weights / counts)] += 1
    # the knots at their own arc length, count - 1 points inside piece k at equal steps of the
    # cumulative density (as np.linspace(knot_w[k], knot_w[k + 1], count + 1) places them)
    starts = np.concatenate([[0], np.cumsum(counts)])
    new_s = np.empty(starts[-1] + 1)
    new_s[starts] = s[knots]
    piece = np.repeat(np.arange(counts.size), counts - 1)
    step_in_piece = np.arange(piece.size) - (starts[:-1] - np.arange(counts.size))[piece] + 1
    w_inner = step_in_piece * (np.diff(knot_w) / counts)[piece] + knot_w[piece]
    inner = np.ones(new_s.size, dtype=bool)
    inner[starts] = False
    new_s[inner] = np.interp(w_inner, cumulative, grid)
    return np.column_stack([np.interp(new_s, s, pts[:, 0]), np.interp(new_s, s, pts[:, 1])])


def girth_fractions(contour):
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(contour, axis=0).T))])
    return s / s[-1] if s[-1] > 0 else np.linspace(0, 1, len(s))


def at_girth_fraction(contour, u, fractions=None):
    """The points of ``contour`` at girth fractions ``u`` (``fractions``: its girth_fractions, when known)."""
    s = girth_fractions(contour) if fractions is None else fractions
    return np.column_stack([np.interp(u, s, contour[:, 0]), np.interp(u, s, contour[:, 1])])


def cut_half_contour(c, h):
    """Wetted part (keel -> waterline) of a half contour, or None if dry, or 'reenters'. A half
    contour that ends on the centreline wholly below the waterline is a submerged centre body:
    returned whole with the kind, ``("centre_submerged", contour)``."""
    z = c[:, 1]
    if z[0] >= h:
        return None
    above = np.flatnonzero(z >= h)
    if above.size == 0:
        if len(c) > 2 and c[-1, 0] == 0.0:
            return "centre_submerged", c.copy()
        return np.vstack([c, [[c[-1, 0], h]]])   # only reached if the deck is within tolerance
    k = above[0]
    t = (h - z[k - 1]) / (z[k] - z[k - 1])
    crossing = c[k - 1] + t * (c[k] - c[k - 1])
    if np.any(z[k:] < h - REL_TOL * max(1.0, abs(h))):
        return "reenters"
    wet = np.vstack([c[:k], crossing])
    return wet


def closed_loop(c) -> np.ndarray:
    """A loop's points without a repeated first point (given closed or not)."""
    return c[:-1] if len(c) > 3 and np.allclose(c[0], c[-1]) else c


def loop_from_lowest(loop) -> np.ndarray:
    """A loop (not repeating its first point) closed again, from its lowest point (the lowest, then
    innermost): neighbouring stations' loops then start alike (ruled surfaces, resampling)."""
    k = int(np.lexsort((loop[:, 0], loop[:, 1]))[0])
    rolled = np.roll(loop, -k, axis=0)
    return np.vstack([rolled, rolled[:1]])


def cut_demihull_loop(c, h):
    """Wetted part of a closed demihull loop, inner waterline point -> outer one; None if dry,
    'reenters' for more than one wetted stretch. A loop wholly below the waterline is a
    submerged body: ``("submerged", closed loop from its lowest point)``."""
    loop = closed_loop(c)
    z = loop[:, 1]
    if np.all(z >= h):
        return None
    if np.all(z < h):
        return "submerged", loop_from_lowest(loop)
    start = int(np.flatnonzero(z >= h)[0])
    loop = np.roll(loop, -start, axis=0)
    loop = np.vstack([loop, loop[:1]])
    z = loop[:, 1]
    below = z < h
    runs = np.flatnonzero(np.diff(below.astype(int)) == 1)
    if runs.size != 1:
        return "reenters"
    k_in = runs[0] + 1
    k_out = k_in + int(np.flatnonzero(~below[k_in:])[0])
    t1 = (h - z[k_in - 1]) / (z[k_in] - z[k_in - 1])
    p1 = loop[k_in - 1] + t1 * (loop[k_in] - loop[k_in - 1])
    t2 = (h - z[k_out - 1]) / (z[k_out] - z[k_out - 1])
    p2 = loop[k_out - 1] + t2 * (loop[k_out] - loop[k_out - 1])
    wet = np.vstack([p1, loop[k_in:k_out], p2])
    if wet[0, 0] > wet[-1, 0]:
        wet = wet[::-1].copy()
    return wet


def first_crossing(points: np.ndarray):
    """``(i, j, point)``: the first pair of non-adjacent segments i < j of a polyline that cross
    (segment k joins points k and k + 1) and where; None for a polyline that does not cross itself.
    Used to say where a contour the core refuses crosses itself, in the user's own coordinates."""
    p = np.asarray(points, dtype=float)
    start, step = p[:-1], np.diff(p, axis=0)
    for i in range(len(step) - 2):
        j = np.arange(i + 2, len(step))
        offset = start[j] - start[i]
        denominator = step[i, 0] * step[j, 1] - step[i, 1] * step[j, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (offset[:, 0] * step[j, 1] - offset[:, 1] * step[j, 0]) / denominator
            u = (offset[:, 0] * step[i, 1] - offset[:, 1] * step[i, 0]) / denominator
        hit = np.flatnonzero((denominator != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1))
        if hit.size:
            return i, int(j[hit[0]]), start[i] + t[hit[0]] * step[i]
    return None


def pchip(x: np.ndarray, y: np.ndarray, x_new: np.ndarray) -> np.ndarray:
    """Shape-preserving piecewise cubic Hermite interpolation (Fritsch-Carlson slopes: the weighted
    harmonic mean of the neighbouring secants, zero at a local extremum; the three-point
    shape-preserving rule at the ends), as scipy's PchipInterpolator, without its import cost.
    x increasing (n >= 2), y (n,); x_new inside [x0, x_n-1]."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    h = np.diff(x)
    m = np.diff(y) / h
    d = np.zeros_like(y)
    if x.size == 2:
        d[:] = m[0]
    else:
        w1, w2 = 2.0 * h[1:] + h[:-1], h[1:] + 2.0 * h[:-1]
        same = (np.sign(m[:-1]) * np.sign(m[1:])) > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            harmonic = (w1 + w2) / (w1 / m[:-1] + w2 / m[1:])
        d[1:-1] = np.where(same, harmonic, 0.0)
        d[0] = _pchip_end_slope(h[0], h[1], m[0], m[1])
        d[-1] = _pchip_end_slope(h[-1], h[-2], m[-1], m[-2])
    i = np.clip(np.searchsorted(x, x_new, side="right") - 1, 0, x.size - 2)
    t = (np.asarray(x_new, dtype=float) - x[i]) / h[i]
    h00, h10 = (1 + 2 * t) * (1 - t) ** 2, t * (1 - t) ** 2
    h01, h11 = t**2 * (3 - 2 * t), t**2 * (t - 1)
    return h00 * y[i] + h10 * h[i] * d[i] + h01 * y[i + 1] + h11 * h[i] * d[i + 1]


def _pchip_end_slope(h0, h1, m0, m1):
    d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if np.sign(d) != np.sign(m0):
        return 0.0
    if np.sign(m0) != np.sign(m1) and abs(d) > abs(3.0 * m0):
        return 3.0 * m0
    return d
