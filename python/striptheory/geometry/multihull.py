"""Parametric twin hulls: a SWATH (two pods, each under one strut) and a catamaran.

Both are built as ``Hull`` stations in the hull frame (x forward from the AP, y to port, z up from
the baseline; module striptheory.geometry.hull). Each demihull is a closed loop at y > 0 about its
centreline y = ``separation / 2``; the starboard one is its mirror image.

SWATH (``swath_hull``)
    *Pods*: bodies of revolution of diameter ``pod_diameter`` on an axis at z = D/2 (the pod bottom
    is the baseline), running from x = 0 (tail tip) to x = ``pod_length``; an elliptic nose of length
    ``nose_length`` (r = R sqrt(1 - s^2), s the distance from the nose's root over its length), a
    parabolic tail of length ``tail_length`` (r = R (1 - s^2)), a parallel middle body between.
    *Struts*: from the pod up to the deck at z = ``depth``, of constant plan form over their height,
    running from x = ``strut_aft`` to ``strut_aft + strut_length``, half-thickness
    b(x) = (t/2) (1 - |xi|^p), xi in [-1, 1] over the strut's length: ``strut_fullness`` p = 2 is a
    parabolic lens, p -> infinity a rectangle. The waterplane's fullness sets the ratio of GM_L to
    GM_T for a given waterplane area, so p is the parameter that meets both metacentric heights.
    Stations are placed at the strut ends (where its thickness is zero: pod-only sections) and
    evenly between, so the sectional integrals along x see the strut start and end at a station.
    A section through strut and pod is one loop: down the inner strut side to the pod, round the
    pod's bottom, up the outer side, across the deck. Forward of and behind the strut the pod is a
    closed circle, wholly submerged at any draught above it.

Catamaran (``catamaran_hull``)
    Two Wigley-type demihulls of length L, beam ``demihull_beam``, draught ``draught``, vertical sides
    up to ``depth``: half-breadth b(x, z) = (B/2) (1 - xi^2) (1 - zeta^2), xi = 2x/L - 1,
    zeta = 1 - z/T below the waterline; their centrelines ``separation`` apart.
"""

from __future__ import annotations

import numpy as np

from striptheory.errors import InputError, check_positive



def pod_radius(x, *, pod_length, pod_diameter, nose_length, tail_length):
    """Local pod radius (m) at x (m from the tail tip): parabolic tail, parallel middle, elliptic nose."""
    x = np.asarray(x, dtype=float)
    radius = 0.5 * pod_diameter
    r = np.full(x.shape, radius)
    tail = x < tail_length
    s = (tail_length - x[tail]) / tail_length
    r[tail] = radius * (1.0 - s**2)
    nose = x > pod_length - nose_length
    s = (x[nose] - (pod_length - nose_length)) / nose_length
    r[nose] = radius * np.sqrt(np.clip(1.0 - s**2, 0.0, None))
    r[(x < 0) | (x > pod_length)] = 0.0
    return r


def strut_half_thickness(x, *, strut_aft, strut_length, strut_thickness, strut_fullness):
    """Strut half-thickness (m) at x: (t/2)(1 - |xi|^p) over the strut, 0 outside it."""
    x = np.asarray(x, dtype=float)
    xi = (x - strut_aft) / strut_length * 2.0 - 1.0
    b = 0.5 * strut_thickness * (1.0 - np.abs(xi) ** strut_fullness)
    return np.where(np.abs(xi) < 1.0, b, 0.0)


def _circle(yc, zc, r, n):
    """Closed circle loop (not repeated), starting at its bottom, counter-clockwise."""
    t = -0.5 * np.pi + 2.0 * np.pi * np.arange(n) / n
    return np.column_stack([yc + r * np.cos(t), zc + r * np.sin(t)])


def _strut_pod_loop(yc, zc, r, b, depth, n_arc, n_side):
    """One loop of strut (half-thickness b < r) standing on a pod (radius r, centre (yc, zc)):
    from the inner strut side at the deck down to the pod, round the pod's bottom, up the outer side."""
    z_joint = zc + np.sqrt(r**2 - b**2)
    a_in = np.arctan2(z_joint - zc, -b)            # upper-left joint, angle from +y
    a_out = np.arctan2(z_joint - zc, b)            # upper-right joint
    side = np.linspace(depth, z_joint, n_side)
    inner = np.column_stack([np.full(n_side, yc - b), side])
    arc_t = np.linspace(a_in, a_out + 2.0 * np.pi, n_arc)[1:-1]     # the long way, below the axis
    arc = np.column_stack([yc + r * np.cos(arc_t), zc + r * np.sin(arc_t)])
    outer = np.column_stack([np.full(n_side, yc + b), side[::-1]])
    return np.vstack([inner, arc, outer])


def swath_stations(*, pod_length, pod_diameter, nose_length, tail_length, strut_aft, strut_length,
                   strut_thickness, strut_fullness, separation, depth, n_strut_stations=41,
                   n_end_stations=6, n_arc=48, n_side=8):
    """Station positions and contours of ``swath_hull`` (module doc)."""
    L = check_positive("pod_length", pod_length, "m")
    D = check_positive("pod_diameter", pod_diameter, "m")
    nose, tail = check_positive("nose_length", nose_length, "m"), check_positive("tail_length", tail_length, "m")
    Ls = check_positive("strut_length", strut_length, "m")
    t = check_positive("strut_thickness", strut_thickness, "m")
    p = check_positive("strut_fullness", strut_fullness)
    s = check_positive("separation", separation, "m")
    H = check_positive("depth", depth, "m")
    xa = float(strut_aft)
    if nose + tail > L:
        raise InputError(f"nose_length + tail_length = {nose + tail:g} m exceeds pod_length {L:g} m")
    if not (0.0 < xa and xa + Ls < L):
        raise InputError(f"strut from x = {xa:g} to {xa + Ls:g} m; expected it within the pod (0 .. {L:g} m)")
    if H <= D:
        raise InputError(f"depth {H:g} m must be above the pod's top at {D:g} m")
    if t >= s:
        raise InputError(f"strut_thickness {t:g} m must be below the separation {s:g} m")
    x = np.concatenate([np.linspace(0.0, xa, n_end_stations + 1)[:-1],
                        np.linspace(xa, xa + Ls, n_strut_stations),
                        np.linspace(xa + Ls, L, n_end_stations + 1)[1:]])
    geo = dict(pod_length=L, pod_diameter=D, nose_length=nose, tail_length=tail)
    radius = pod_radius(x, **geo)
    radius[radius < 1e-6 * D] = 0.0         # the tips: no section (round-off would leave a tangle)
    half = strut_half_thickness(x, strut_aft=xa, strut_length=Ls, strut_thickness=t, strut_fullness=p)
    yc, zc = 0.5 * s, 0.5 * D
    bad = np.flatnonzero(half >= 0.98 * np.maximum(radius, 1e-12))
    if bad.size:
        i = bad[0]
        raise InputError(f"at x = {x[i]:g} m the strut (half-thickness {half[i]:g} m) is as wide as the "
                         f"pod (radius {radius[i]:g} m); expected the strut to stand on the pod")
    stations = []
    for r, b in zip(radius, half):
        if b > 0.0:
            stations.append([_strut_pod_loop(yc, zc, r, b, H, n_arc, n_side)])
        else:
            stations.append([_circle(yc, zc, max(r, 0.0), n_arc)])
    return x, stations


def swath_hull(*, name="SWATH", n_strut_stations=41, n_end_stations=6, **dimensions):
    """A SWATH ``Hull`` from its dimensions (module doc; all in m): ``pod_length`` (= Lpp),
    ``pod_diameter``, ``nose_length``, ``tail_length``, ``strut_aft``, ``strut_length``,
    ``strut_thickness``, ``strut_fullness`` (exponent p), ``separation`` (strut centrelines),
    ``depth`` (underside of the deck above base)."""
    from striptheory.geometry.hull import Hull

    x, stations = swath_stations(n_strut_stations=n_strut_stations, n_end_stations=n_end_stations, **dimensions)
    return Hull(x, stations, length=float(dimensions["pod_length"]), name=name,
                metadata={"parametric": "swath", **{k: float(v) for k, v in dimensions.items()}})


def catamaran_hull(*, length, demihull_beam, draught, depth, separation, n_stations=41,
                   n_waterlines=25, name="catamaran"):
    """A catamaran ``Hull`` of two Wigley-type demihulls (module doc)."""
    from striptheory.geometry.hull import Hull

    L = check_positive("length", length, "m")
    B = check_positive("demihull_beam", demihull_beam, "m")
    T = check_positive("draught", draught, "m")
    H = check_positive("depth", depth, "m")
    s = check_positive("separation", separation, "m")
    if H <= T:
        raise InputError(f"depth {H:g} m must be above the draught {T:g} m")
    if B >= s:
        raise InputError(f"demihull_beam {B:g} m must be below the separation {s:g} m")
    x = np.linspace(0.0, L, n_stations)
    zeta = np.linspace(1.0, 0.0, n_waterlines)            # keel -> waterline
    z = T * (1.0 - zeta)
    yc = 0.5 * s
    stations = []
    for xi in 2.0 * x / L - 1.0:
        # at the ends (xi = +-1) the loop has no breadth: no immersed section there
        b = 0.5 * B * np.maximum((1.0 - xi**2) * (1.0 - zeta**2), 0.0)
        b_top = b[-1]
        zs = np.append(z, H)
        bs = np.append(b, b_top)
        inner = np.column_stack([yc - bs[::-1], zs[::-1]])       # deck -> keel
        outer = np.column_stack([yc + bs[1:], zs[1:]])           # keel -> deck
        stations.append([np.vstack([inner, outer])])
    return Hull(x, stations, length=L, name=name,
                metadata={"parametric": "catamaran", "length": L, "demihull_beam": B, "draught": T,
                          "depth": H, "separation": s})
