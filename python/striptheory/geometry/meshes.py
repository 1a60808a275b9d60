"""Triangulated hull surfaces (STL, OBJ, PLY, OFF, ... read by the optional trimesh) sliced into
stations: per plane x = const the cut segments are stitched into polylines and the port-side
contours kept (a half contour from the centreline up, or closed demihull loops at y > 0).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from striptheory.errors import GeometryError, InputError
from striptheory.geometry.limits import MAX_STATIONS, check_count

MESH_SUFFIXES = {".stl", ".obj", ".ply", ".off", ".glb", ".gltf"}
#: How the binary mesh formats with a fixed signature start (the others are checked by trimesh).
_SIGNATURES = {".ply": b"ply", ".glb": b"glTF"}


def check_mesh_file(path) -> None:
    """Refuse a file that is not the mesh its suffix says, before trimesh (an optional dependency)
    is needed, with what was expected. No content of the file is quoted: it may be anything."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such mesh file")
    suffix = path.suffix.lower()
    with open(path, "rb") as handle:
        head = handle.read(65536)
    size = path.stat().st_size
    if suffix == ".stl":
        _check_stl(path, head, size)
    elif suffix in _SIGNATURES and not head.startswith(_SIGNATURES[suffix]):
        raise InputError(f"{path}: not a {suffix[1:].upper()} mesh: it does not start with "
                         f"{_SIGNATURES[suffix].decode()!r}; expected a {suffix[1:].upper()} file")


def _check_stl(path, head, size):
    """A binary STL is an 80-byte header, a triangle count n and 50 bytes per triangle; an ASCII
    STL starts with 'solid' and lists its facets."""
    count = int.from_bytes(head[80:84], "little") if len(head) >= 84 else None
    if count is not None and 84 + 50 * count == size:
        return
    if head.lstrip().lower().startswith(b"solid") and b"facet" in head.lower():
        return
    binary = (f"a binary STL of {count} triangles would have {84 + 50 * count} bytes, the file has {size}"
              if count is not None else f"the file has {size} bytes, fewer than a binary STL's 84-byte header")
    raise InputError(f"{path}: not an STL mesh: {binary}, and it is not ASCII STL ('solid' and 'facet' "
                     f"lines); expected a binary or ASCII STL file")


def _stitch(segments: np.ndarray, tol: float) -> list[np.ndarray]:
    """Join plane-section line segments (m, 2, 2) into polylines (closed ones repeat their start)."""
    keys = np.round(segments.reshape(-1, 2) / tol).astype(np.int64)
    ids = {}
    node = np.array([ids.setdefault((a, b), len(ids)) for a, b in keys]).reshape(-1, 2)
    coords = np.zeros((len(ids), 2))
    coords[node.reshape(-1)] = segments.reshape(-1, 2)
    adjacency: dict[int, list[int]] = {}
    for k, (a, b) in enumerate(node):
        if a == b:
            continue
        adjacency.setdefault(a, []).append(k)
        adjacency.setdefault(b, []).append(k)
    used = np.zeros(len(node), dtype=bool)
    for k, (a, b) in enumerate(node):
        if a == b:
            used[k] = True
    lines = []
    # Start open chains at their ends first, then the remaining loops anywhere.
    starts = [n for n, edges in adjacency.items() if len(edges) == 1] + list(adjacency)
    for start in starts:
        edges = [e for e in adjacency[start] if not used[e]]
        if not edges:
            continue
        chain, current = [start], start
        while True:
            nxt = [e for e in adjacency[current] if not used[e]]
            if not nxt:
                break
            e = nxt[0]
            used[e] = True
            a, b = node[e]
            current = b if a == current else a
            chain.append(current)
            if current == start:
                break
        lines.append(coords[chain])
    return lines


def slice_mesh(mesh, stations=41, *, x_ap: float = 0.0, z_baseline: float = 0.0,
               length: float | None = None, name: str | None = None) -> dict:
    """Slice a triangulated hull surface into stations: the keyword arguments of ``Hull(...)``.

    ``mesh``: a path to a mesh file trimesh can read (STL, OBJ, ...) or a ``trimesh.Trimesh``.
    Mesh coordinates: x forward, y to port, z up; the AP is at mesh x = ``x_ap`` and the baseline at
    mesh z = ``z_baseline`` (both 0: the mesh is already in the hull frame). ``stations``: a number of
    equally spaced stations over the mesh's length, or the mesh-x positions to cut. The mesh may be
    the whole hull (both sides, with or without a deck) or its port half. Stations at the very
    ends of the mesh are cut a hair (1e-6 of the length) inside it. Lpp defaults to the mesh length.
    """
    if not _is_trimesh(mesh):
        check_mesh_file(mesh)      # a file that is no mesh says so, with or without trimesh
    try:
        import trimesh
    except ImportError as exc:  # pragma: no cover - optional dependency
        raise InputError("reading a mesh needs the optional dependency trimesh "
                         "(pip install 'striptheory[mesh]')") from exc
    source = None
    if not isinstance(mesh, trimesh.Trimesh):
        source = str(mesh)
        try:
            mesh = trimesh.load(mesh, force="mesh")
        except Exception as exc:
            raise InputError(f"{source}: cannot read the mesh ({exc})") from None
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            raise InputError(f"{source}: holds no triangles; expected a triangulated hull surface")
    label = source or "mesh"
    lo, hi = mesh.bounds
    span = float(hi[0] - lo[0])
    if not span > 0:
        raise GeometryError(f"{label}: the mesh has no length in x")
    if np.ndim(stations) == 0:
        if isinstance(stations, bool) or int(stations) != stations or stations < 2:
            raise InputError(f"{label}: stations = {stations!r}; expected an integer >= 2 or the "
                             f"x positions to cut")
        check_count(f"{label}: stations = {stations!r}: ", "stations", int(stations), MAX_STATIONS,
                    "MAX_STATIONS")
        xs = np.linspace(lo[0], hi[0], int(stations))
    else:
        xs = np.asarray(stations, dtype=float)
        check_count(f"{label}: ", "stations", xs.size, MAX_STATIONS, "MAX_STATIONS")
    tol = 1e-7 * float(np.ptp(mesh.bounds, axis=0).max())
    contours_per_station = []
    for k, x in enumerate(xs):
        xc = float(np.clip(x, lo[0] + 1e-6 * span, hi[0] - 1e-6 * span))
        seg = trimesh.intersections.mesh_plane(mesh, plane_normal=[1.0, 0.0, 0.0], plane_origin=[xc, 0.0, 0.0])
        if len(seg) == 0:
            raise GeometryError(f"{label}: the plane x = {x:g} m cuts no triangle; expected stations "
                                f"within the mesh ({lo[0]:g} .. {hi[0]:g} m)")
        lines = _stitch(seg[:, :, 1:], tol)
        _check_loose_ends(lines, tol, label, x, mesh)
        contours = []
        for line in lines:
            c = _port_contour(line, tol, label, x)
            if c is not None:
                contours.append(c - np.array([0.0, z_baseline]))
        if not contours:
            raise GeometryError(f"{label}: the section at x = {x:g} m has no port-side contour")
        contours_per_station.append(contours)
    return dict(x=xs - x_ap, stations=contours_per_station, length=span if length is None else length,
                name=name or (Path(source).stem if source else "mesh hull"), source=source,
                metadata={"format": "mesh"})


def _is_trimesh(mesh) -> bool:
    return type(mesh).__name__ == "Trimesh" and hasattr(mesh, "faces")


def _check_loose_ends(lines, tol, label, x, mesh):
    """An open cut of the hull surface may end only on the centreline (a port-half mesh) or at the
    top of the section (a hull without a deck); an end anywhere else is a hole in the mesh."""
    top = max(float(line[:, 1].max()) for line in lines)
    for line in lines:
        if len(line) > 2 and np.allclose(line[0], line[-1], atol=10 * tol):
            continue
        for y, z in (line[0], line[-1]):
            if abs(y) > 10 * tol and z < top - 10 * tol:
                _, uses = np.unique(mesh.edges_sorted, axis=0, return_counts=True)
                boundary = int(np.sum(uses == 1))
                raise GeometryError(f"{label}: the mesh is open: the section at x = {x:g} m ends at "
                                    f"(y, z) = ({y:.6g}, {z:.6g}) m, neither on the centreline nor at "
                                    f"the deck ({boundary} mesh edges belong to one triangle only); "
                                    f"expected a closed hull surface, or one open only along the "
                                    f"centreline or the deck edge: fill the holes of the mesh")


def _port_contour(line, tol, label, x):
    closed = len(line) > 2 and np.allclose(line[0], line[-1], atol=10 * tol)
    y = line[:, 0]
    if np.all(y < -tol) or len(line) < 2:
        return None
    if np.all(y > tol):
        if closed:
            return line                                        # demihull loop
        raise GeometryError(f"{label}: the section at x = {x:g} m has an open piece off the centreline; "
                            f"expected closed demihull sections or a hull reaching y = 0")
    pts = line[:-1] if closed else line
    n = len(pts)
    # Points on or crossing the centreline split the polyline into port and starboard runs.
    onc = np.abs(pts[:, 0]) <= tol
    cuts = []
    for k in range(n if closed else n - 1):
        p, q = pts[k], pts[(k + 1) % n]
        if onc[k]:
            cuts.append((k, 0.0))
        elif not onc[(k + 1) % n] and p[0] * q[0] < 0:
            cuts.append((k, -p[0] / (q[0] - p[0])))
    if not closed and onc[-1]:
        cuts.append((n - 1, 0.0))

    def point(cut):
        k, t = cut
        p = pts[k] if t == 0.0 else pts[k] + t * (pts[(k + 1) % n] - pts[k])
        return np.array([0.0, p[1]])

    runs = []
    ordered = cuts + ([cuts[0]] if closed and cuts else [])
    if not closed:
        ordered = ([(-1, None)] if not onc[0] else []) + cuts + ([(n - 1, None)] if not onc[-1] else [])
    for a, b in zip(ordered[:-1], ordered[1:]):
        ka, kb = a[0], b[0]
        idx = []
        k = ka + 1
        while True:
            if closed:
                k %= n
            if k == (kb + 1) % n if closed else k > kb:
                break
            idx.append(k)
            k += 1
            if len(idx) > n:
                break
        body = pts[idx] if idx else np.zeros((0, 2))
        start = point(a) if a[1] is not None and a[0] >= 0 else None
        end = point(b) if b[1] is not None else None
        parts = [p for p in (start[None] if start is not None else None, body,
                             end[None] if end is not None else None) if p is not None]
        run = np.vstack(parts)
        if len(run) >= 2 and run[:, 0].max() > tol:
            runs.append(run)
    port = [r for r in runs if np.median(r[:, 0]) > 0]
    if not port:
        return None
    if len(port) > 1:
        raise GeometryError(f"{label}: the section at x = {x:g} m crosses the centreline more than twice; "
                            f"expected one port-side contour")
    run = port[0]
    if abs(run[0, 0]) > tol and abs(run[-1, 0]) <= tol:
        run = run[::-1]
    elif abs(run[0, 0]) <= tol and abs(run[-1, 0]) <= tol and run[0, 1] > run[-1, 1]:
        run = run[::-1]
    run = run.copy()
    run[np.abs(run[:, 0]) <= tol, 0] = 0.0
    # Drop a deck that runs back to the centreline: keep the contour up to the deck edge.
    top = run[:, 1].max()
    if run[-1, 0] == 0.0 and len(run) > 2:
        k_edge = int(np.flatnonzero(run[:, 1] >= top - 1e-3 * tol)[0])
        run = run[:k_edge + 1]
    return run


# --------------------------------------------------------------------------------------------
# Writing a hull as a closed triangulated surface
# --------------------------------------------------------------------------------------------


def _full_loop(contour, n_points):
    """A station contour as a closed loop of both its sides where it is a half contour (starboard
    side, keel, port side, deck line), or the demihull loop itself; resampled to ``n_points`` by
    girth from its lowest (then innermost) point, counter-clockwise seen from ahead."""
    c = np.asarray(contour, dtype=float)
    if c[0, 0] == 0.0:
        loop = np.vstack([c[::-1] * [-1.0, 1.0], c[1:]])     # deck edge (stbd) -> keel -> deck edge (port)
    else:
        loop = c[:-1] if len(c) > 3 and np.allclose(c[0], c[-1]) else c
    y, z = loop[:, 0], loop[:, 1]
    if 0.5 * np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z) < 0:
        loop = loop[::-1]
    k = int(np.lexsort((np.abs(loop[:, 0]), loop[:, 1]))[0])
    loop = np.roll(loop, -k, axis=0)
    closed = np.vstack([loop, loop[:1]])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(closed, axis=0).T))])
    if not s[-1] > 0:
        return np.repeat(loop[:1], n_points, axis=0)
    u = np.linspace(0.0, s[-1], n_points, endpoint=False)
    return np.column_stack([np.interp(u, s, closed[:, 0]), np.interp(u, s, closed[:, 1])])


def hull_triangles(hull, n_points: int = 96) -> np.ndarray:
    """The hull's surface (both sides) as triangles (m, 3, 3), outward normals: the ruled surface
    between neighbouring stations' contours (each resampled to ``n_points`` by girth), closed by
    the deck lines in the stations and by flat caps at the end stations. Every station must have as
    many contours as the next (GeometryError otherwise). The mirror of each demihull is written too."""
    counts = [len(st) for st in hull.stations]
    for i in range(1, len(counts)):
        if counts[i] != counts[i - 1]:
            raise GeometryError(f"{hull.name}: station {i} (x = {hull.x[i]:g} m) has {counts[i]} contours, "
                                f"station {i - 1} {counts[i - 1]}; a mesh is lofted between stations "
                                f"with the same number of contours")
    tris = []
    for j in range(counts[0]):
        rings = np.array([_full_loop(st[j], n_points) for st in hull.stations])      # (ns, n, 2)
        demihull = hull.stations[0][j][0, 0] != 0.0
        for side in ([1.0, -1.0] if demihull else [1.0]):
            pts = np.concatenate([np.broadcast_to(hull.x[:, None, None], rings.shape[:2] + (1,)),
                                  rings[..., :1] * side, rings[..., 1:]], axis=-1)   # (ns, n, 3)
            a, b = pts[:-1], pts[1:]
            a1, b1 = np.roll(a, -1, axis=1), np.roll(b, -1, axis=1)
            quads = [np.stack([a, a1, b1], axis=2), np.stack([a, b1, b], axis=2)]
            band = np.concatenate([q.reshape(-1, 3, 3) for q in quads])
            for end, sign in ((pts[0], -1.0), (pts[-1], 1.0)):
                centre = np.broadcast_to(end.mean(axis=0), end.shape)
                cap = np.stack([centre, end, np.roll(end, -1, axis=0)], axis=1)
                band = np.concatenate([band, cap if sign > 0 else cap[:, ::-1]])
            if side < 0:
                band = band[:, ::-1]      # mirrored: keep the normals outward
            tris.append(band)
    out = np.concatenate(tris)
    # degenerate triangles (at pointed ends, where a ring is one point) carry no surface
    n = np.cross(out[:, 1] - out[:, 0], out[:, 2] - out[:, 0])
    area = 0.5 * np.linalg.norm(n, axis=1)
    return out[area > 1e-12 * hull.length**2]


def write_stl(hull, path, n_points: int = 96) -> None:
    """Write the hull (``hull_triangles``) as a binary STL in the hull frame (m)."""
    tris = hull_triangles(hull, n_points).astype(np.float32)
    normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-30)
    record = np.zeros(len(tris), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    record["n"], record["v"] = normals, tris
    header = f"striptheory hull {hull.name}: hull frame x fwd from AP, y port, z up from base, m".encode()[:80]
    with open(path, "wb") as handle:
        handle.write(header.ljust(80, b" "))
        handle.write(np.uint32(len(tris)).tobytes())
        handle.write(record.tobytes())
