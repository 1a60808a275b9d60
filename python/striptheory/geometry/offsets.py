"""Station contours from a half-breadth table (offsets): the rules of ``Hull.from_offsets``.

``x`` (nx,) station positions, m from AP; ``z`` (nz,) waterline heights above base, m, increasing;
``half_breadths`` (nx, nz), m, >= 0. A station's keel is the highest waterline below which every
half-breadth is zero (a rising stern or stem profile); a positive half-breadth on the lowest
waterline is a flat bottom. Between waterlines the offsets are interpolated in z with a
shape-preserving cubic (``interpolation="pchip"``, no overshoot, ``points_per_interval`` points per
waterline interval) or linearly (``"linear"``). A station whose half-breadths are all zero is kept
as a zero-breadth station (two points on the centreline).
"""

from __future__ import annotations

import numpy as np

from striptheory.errors import GeometryError, InputError
from striptheory.geometry.curves import pchip
from striptheory.geometry.limits import MAX_POINTS_PER_STATION, MAX_SIZE_OVER_LENGTH, MAX_STATIONS, check_count, check_offset


def stations_from_offsets(x, z, half_breadths, *, interpolation: str = "pchip", points_per_interval: int = 4,
                          source: str | None = None, length: float | None = None) -> list[np.ndarray]:
    """One half contour (keel -> top, hull frame (y, z), m) per station of the table (module doc).
    ``source`` (a file name) prefixes the error messages; ``length`` (Lpp, m; default the span of
    x) bounds the offsets (striptheory.geometry.limits.MAX_SIZE_OVER_LENGTH)."""
    where = f"{source}: " if source else ""
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    hb = np.asarray(half_breadths, dtype=float)
    if hb.shape != (len(x), len(z)):
        raise InputError(f"{where}half-breadth table has shape {hb.shape}; expected "
                         f"(stations, waterlines) = ({len(x)}, {len(z)})")
    bad = np.flatnonzero(~np.isfinite(z))
    if bad.size:
        raise InputError(f"{where}waterline {bad[0]}: z = {z[bad[0]]} is not a finite number")
    bad = np.flatnonzero(np.diff(z) <= 0)
    if bad.size:
        k = bad[0] + 1
        raise InputError(f"{where}waterline {k}: z = {z[k]:g} m is not above waterline {k - 1} "
                         f"(z = {z[k - 1]:g} m); expected increasing waterline heights")
    bad = np.argwhere(~np.isfinite(hb))
    if bad.size:
        i, k = bad[0]
        raise InputError(f"{where}station {i} (x = {x[i]:g} m), waterline z = {z[k]:g} m: "
                         f"half-breadth {hb[i, k]} is missing or not a number")
    bad = np.argwhere(hb < 0)
    if bad.size:
        i, k = bad[0]
        raise GeometryError(f"{where}station {i} (x = {x[i]:g} m), waterline z = {z[k]:g} m: "
                            f"half-breadth {hb[i, k]:g} m is negative; expected >= 0")
    length = float(x[-1] - x[0]) if length is None else float(length)
    bad = np.argwhere(hb > MAX_SIZE_OVER_LENGTH * length)
    if bad.size:
        i, k = bad[0]
        check_offset(f"{where}station {i} (x = {x[i]:g} m), waterline z = {z[k]:g} m", "half-breadth",
                     hb[i, k], length)
    if interpolation not in ("pchip", "linear"):
        raise InputError(f"interpolation = {interpolation!r}; expected 'pchip' or 'linear'")
    if isinstance(points_per_interval, bool) or not isinstance(points_per_interval, (int, np.integer)) \
            or points_per_interval < 1:
        raise InputError(f"points_per_interval = {points_per_interval!r}; expected an integer >= 1")
    # checked before interpolating: the table alone may ask for far more points than a hull takes
    check_count(where, "stations", len(x), MAX_STATIONS, "MAX_STATIONS")
    per_station = (len(z) - 1) * (points_per_interval if interpolation == "pchip" else 1) + 2
    check_count(where, f"points per station ({len(z)} waterlines, {points_per_interval} points per "
                f"interval)", per_station, MAX_POINTS_PER_STATION, "MAX_POINTS_PER_STATION")
    stations = []
    for i in range(len(x)):
        row = hb[i]
        positive = np.flatnonzero(row > 0)
        if positive.size == 0:
            stations.append(np.array([[0.0, z[0]], [0.0, z[-1]]]))
            continue
        first = positive[0]
        keel = first - 1 if first > 0 else 0
        zs, ys = z[keel:], row[keel:]
        if interpolation == "pchip" and len(zs) > 2:
            # points_per_interval equal steps in every interval, as np.linspace(zs[k], zs[k + 1],
            # points_per_interval + 1)[:-1] places them, then the top
            step = (np.diff(zs) / points_per_interval)[:, None]
            fine = np.append((np.arange(points_per_interval) * step + zs[:-1, None]).ravel(), zs[-1])
            yf = np.maximum(pchip(zs, ys, fine), 0.0)
        else:
            fine, yf = zs, ys
        pts = np.column_stack([yf, fine])
        if pts[0, 0] > 0:  # flat bottom: start on the centreline
            pts = np.vstack([[0.0, pts[0, 1]], pts])
        stations.append(pts)
    return stations
