"""Hull geometry: stations, waterline cut and resampling, hydrostatics of the cut hull.

Mass properties and the restoring matrix are in striptheory.geometry.hydrostatics, file formats in
striptheory.geometry.formats and .meshes.

Frames and units (docs/conventions.md): the hull frame has x forward from the aft perpendicular
(AP), y to port, z up from the baseline; all lengths in m, areas m^2, volumes m^3, masses kg.

A hull is a list of stations along x. Each station holds one or more contours in the (y, z) plane of
the hull frame, given up to the deck:

* a *half contour* starts on the centreline (y = 0) at the keel and runs up the port side to the deck
  edge; the starboard side is its mirror image. Its z need not be monotonic in y: bulbs, tumblehome,
  knuckles and flat bottoms are just points of the polyline.
* a *demihull contour* lies entirely at y > 0 (one hull of a catamaran or SWATH) and is a closed loop;
  the starboard demihull is its mirror image.

Closed contours (demihull loops, and half contours that end on the centreline again) may lie wholly
below the waterline: a SWATH's pod ahead of and behind its strut, a bulb ahead of the stem. The cut
gives them whole as submerged contours (no waterplane, no waterline points). Only open half contours
(keel to deck edge) must keep their deck above the waterline, and the hull must pierce the surface
at some station. A half contour closed by a deck line back to the centreline counts as closed: if a
draught puts that deck under water the station is a submerged body.

The surface inside a station is the polygon through its points. Sectional quantities are integrated
along x through the not-a-knot cubic spline of their station values: exact for cubics, fourth-order
on smooth hulls, and, unlike Simpson's rule on uneven spacing, practically unchanged by extra or
closely spaced stations. ``integration="pchip"`` uses a shape-preserving cubic instead (no overshoot
at jumps such as stern apertures); ``integration="trapezoid"`` the hull that is linear between
stations, as some other codes assume.

Trim is the difference of the draughts at the AP and at the FP, positive by the stern:
``draught_ap = draught + trim / 2``, ``draught_fp = draught - trim / 2``, where ``draught`` is the
mean draught at Lpp/2. The local waterline at station x is ``draught - trim * (x - Lpp/2) / Lpp``
above the baseline (small-angle: sections stay perpendicular to the baseline).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from striptheory.errors import GeometryError, InputError
from striptheory.geometry import formats, meshes
from striptheory.geometry.curves import (
    DEFAULT_POINTS_PER_CONTOUR,
    REL_TOL,
    at_girth_fraction,
    closed_loop,
    cut_demihull_loop,
    cut_half_contour,
    drop_repeated_points,
    first_crossing,
    girth_fractions,
    polygon_area_centroid,
    polyline_length,
    resample_polyline,
)
from striptheory.geometry.hydrostatics import Hydrostatics, integrate_along
from striptheory.geometry.limits import (
    MAX_POINTS_PER_STATION,
    MAX_SIZE_OVER_LENGTH,
    MAX_STATIONS,
    check_count,
    check_offset,
)
from striptheory.geometry.offsets import stations_from_offsets
from striptheory.geometry.section import Section

#: Conditions whose hydrostatics and underwater sections a Hull keeps (each).
CONDITION_CACHE_SIZE = 64


@dataclass(frozen=True)
class UnderwaterStation:
    """The immersed part of one station, ready for the section solver.

    ``contours`` are (n, 2) arrays of (y, z) in the SECTION frame: z = 0 at the local calm
    waterline, z < 0 below, y to port. A half contour runs from the keel on y = 0 to the waterline
    point; a demihull contour from its inner waterline point round the bottom to its outer one.
    Empty for a dry station or one of zero breadth.
    """

    index: int            #: position of the station in the hull
    x: float              #: hull-frame x of the station, m from the AP
    contours: list        #: list of (n, 2) float arrays, section frame
    beam: float           #: waterline breadth, both sides, m (sum over demihulls)
    draught: float        #: local draught: waterline height above the lowest wetted point, m
    area: float           #: immersed area, both sides, m^2
    waterline_z: float    #: local waterline height above the baseline (hull frame), m
    centroid_z: float     #: immersed-area centroid, section frame (negative), m
    girth: float          #: wetted girth, both sides, m
    waterline_inertia: float  #: transverse second moment of the waterline breadth about y = 0, m^3
    waterline_y: tuple = ()   #: port-side waterline points y (m): one per half contour, two per demihull
    kinds: tuple = ()         #: per contour: "centre_half", "demihull", "submerged", "centre_submerged"
    #: the contours as a validated Section (built by the hull's solvability check; None when
    #: dry or not resampled): solvers reuse it instead of validating and panelling again
    section: object = field(default=None, compare=False, repr=False)


# --------------------------------------------------------------------------------------------
# Hull
# --------------------------------------------------------------------------------------------


def _as_contour_list(entry) -> list[np.ndarray]:
    if isinstance(entry, np.ndarray) and entry.ndim == 2:
        return [entry]
    entry = list(entry)
    if entry and np.ndim(entry[0]) == 1 and np.size(entry[0]) == 2:
        return [np.asarray(entry, dtype=float)]
    return [np.asarray(c, dtype=float) for c in entry]


def _check_proportion(contour, length, located):
    big = np.argwhere(np.abs(contour) > MAX_SIZE_OVER_LENGTH * length)
    if big.size:
        k, col = big[0]
        check_offset(f"{located}, point {k}", "half-breadth y" if col == 0 else "height z",
                     contour[k, col], length)


def _cross(a, b):
    """np.cross of two (n, 3) arrays, the same products and differences without its axis handling
    (most of the ruled surface's time on short contours)."""
    return np.column_stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
                            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]])


class Hull:
    """Stations along x, each a list of contours in the hull frame (see the module docstring).

    Attributes: ``x`` (station positions, m from AP, strictly increasing), ``stations`` (list of
    lists of (n, 2) arrays of (y, z), hull frame), ``length`` (Lpp, m), ``name``, ``depth``
    (lowest deck height over the stations, m above base), ``has_transom`` / ``x_transom`` (the aft
    end station has a finite breadth, i.e. the hull ends in a transom there; whether it is wet at a
    given draught: :meth:`immersed_transom`), ``source`` (file the
    hull came from, or None) and ``metadata`` (free-form notes from the file).
    """

    def __init__(self, x, stations, *, length: float | None = None, name: str = "hull",
                 source: str | None = None, metadata: dict | None = None):
        self.source = source
        self.name = str(name)
        self.metadata = dict(metadata or {})
        where = f"{source}: " if source else ""
        x = np.asarray(x, dtype=float)
        if x.ndim != 1 or len(x) < 2:
            raise InputError(f"{where}a hull needs at least 2 stations, got {np.size(x)}")
        check_count(where, "stations", len(x), MAX_STATIONS, "MAX_STATIONS")
        if len(stations) != len(x):
            raise InputError(f"{where}{len(x)} station positions but {len(stations)} station contour lists")
        bad = np.flatnonzero(~np.isfinite(x))
        if bad.size:
            raise InputError(f"{where}station {bad[0]}: x = {x[bad[0]]} is not a finite number")
        steps = np.diff(x)
        bad = np.flatnonzero(steps <= 0)
        if bad.size:
            i = bad[0] + 1
            raise InputError(f"{where}station {i}: x = {x[i]:g} m is not forward of station {i - 1} "
                             f"(x = {x[i - 1]:g} m); expected strictly increasing station positions")
        self.x = x
        self.length = float(length) if length is not None else float(x[-1] - x[0])
        if not (np.isfinite(self.length) and self.length > 0):
            raise InputError(f"{where}length (Lpp) must be positive, got {length}")
        self.stations = [self._validated_station(i, xi, entry, where, self.length)
                         for i, (xi, entry) in enumerate(zip(x, stations))]
        # Open contours (a half contour up to its deck edge) must keep their deck above water;
        # closed ones (demihull loops, pods, half contours closed on the centreline) may be
        # wholly submerged (module doc).
        self._top = np.array([max(c[:, 1].max() for c in st) for st in self.stations])
        self._deck = np.array([max((c[:, 1].max() for c in st if not self._is_closed(c)), default=np.inf)
                               for st in self.stations])
        finite = np.isfinite(self._deck)
        self.depth = float(self._deck[finite].min() if finite.any() else self._top.max())
        self.has_transom = self._max_breadth(0) > 0.0
        self.x_transom = float(x[0]) if self.has_transom else None

    # -- validation ---------------------------------------------------------------------------

    @staticmethod
    def _validated_station(i, x, entry, where, length) -> list[np.ndarray]:
        contours = _as_contour_list(entry)
        if not contours:
            raise GeometryError(f"{where}station {i}: no contour given; expected at least one (n, 2) array")
        check_count(f"{where}station {i} (x = {x:g} m): ", "points", sum(len(c) for c in contours),
                    MAX_POINTS_PER_STATION, "MAX_POINTS_PER_STATION")
        out = []
        for j, c in enumerate(contours):
            c = np.asarray(c, dtype=float)
            if c.ndim != 2 or c.shape[1] != 2 or len(c) < 2:
                raise GeometryError(f"{where}station {i}, contour {j}: shape {c.shape}; "
                                    f"expected (n >= 2, 2) points (y, z)")
            bad = np.argwhere(~np.isfinite(c))
            if bad.size:
                k, col = bad[0]
                raise GeometryError(f"{where}station {i}, contour {j}, point {k}: "
                                    f"{'yz'[col]} = {c[k, col]} is not a finite number")
            _check_proportion(c, length, f"{where}station {i} (x = {x:g} m), contour {j}")
            scale = max(float(np.ptp(c, axis=0).max()), 1e-12)
            neg = np.flatnonzero(c[:, 0] < -REL_TOL * scale)
            if neg.size:
                k = neg[0]
                raise GeometryError(f"{where}station {i}, contour {j}, point {k}: half-breadth "
                                    f"y = {c[k, 0]:g} m is negative; expected y >= 0 (port half)")
            c[:, 0] = np.maximum(c[:, 0], 0.0)
            on_centre = c[:, 0] <= REL_TOL * scale
            if not on_centre[0] and on_centre[-1]:
                c = c[::-1].copy()           # given deck -> keel: turn it keel -> deck
                on_centre = on_centre[::-1]
            c[on_centre, 0] = 0.0               # round-off off the centreline is on it
            if on_centre[0]:
                c = drop_repeated_points(c, REL_TOL * scale)
                if len(c) < 2:
                    c = np.vstack([c, c])
            elif on_centre.any():
                k = int(np.flatnonzero(on_centre)[0])
                raise GeometryError(f"{where}station {i}, contour {j}: touches the centreline at point "
                                    f"{k} but neither starts nor ends there; expected a half contour "
                                    f"from the keel on y = 0, or a demihull loop at y > 0")
            elif len(c) < 3:
                raise GeometryError(f"{where}station {i}, contour {j}: a demihull loop needs >= 3 points")
            out.append(c)
        return out

    def _max_breadth(self, i) -> float:
        return max(float(c[:, 0].max()) for c in self.stations[i])

    @staticmethod
    def _is_half(contour) -> bool:
        return contour[0, 0] == 0.0

    @staticmethod
    def _is_closed(contour) -> bool:
        """A demihull loop, or a half contour that ends on the centreline again."""
        return contour[0, 0] != 0.0 or (len(contour) > 2 and contour[-1, 0] == 0.0)

    # -- constructors -------------------------------------------------------------------------

    @classmethod
    def from_stations(cls, x, contours, *, length=None, name="hull", source=None, metadata=None) -> "Hull":
        """Hull from station positions (m from AP) and, per station, one (n, 2) array of (y, z) points
        or a list of them (hull frame, m). Half contours keel -> deck (deck -> keel is turned)."""
        return cls(x, contours, length=length, name=name, source=source, metadata=metadata)

    @classmethod
    def from_offsets(cls, x, z, half_breadths, *, length=None, name="hull", interpolation="pchip",
                     points_per_interval: int = 4, source=None, metadata=None) -> "Hull":
        """Hull from a half-breadth table.

        ``x`` (nx,) station positions, m from AP; ``z`` (nz,) waterline heights above base, m,
        increasing; ``half_breadths`` (nx, nz), m, >= 0. A station's keel is the highest waterline
        below which every half-breadth is zero (a rising stern or stem profile); a positive
        half-breadth on the lowest waterline is a flat bottom. Between waterlines the offsets are
        interpolated in z with a shape-preserving cubic (``interpolation="pchip"``, no overshoot,
        ``points_per_interval`` points per waterline interval) or linearly (``"linear"``).
        A station whose half-breadths are all zero is kept as a zero-breadth station.
        """
        x = np.asarray(x, dtype=float)
        stations = stations_from_offsets(x, z, half_breadths, interpolation=interpolation,
                                         points_per_interval=points_per_interval, source=source, length=length)
        return cls(x, stations, length=length, name=name, source=source, metadata=metadata)

    @classmethod
    def wigley(cls, kind: int = 1, *, n_stations: int = 41, n_waterlines: int = 81,
               depth: float | None = None) -> "Hull":
        """One of the four Wigley hulls of Journee (1992), from the published equation.

        eta = (1 - zeta^2)(1 - xi^2)(1 + 0.2 xi^2) + alpha zeta^2 (1 - zeta^8)(1 - xi^2)^4, with
        xi = 2 x'/L (x' from midship), zeta = depth below the waterline / T, y = eta B/2.
        L = 3 m, T = 0.1875 m; I: B 0.3, alpha 1; II: B 0.6, alpha 1; III: B 0.3, alpha 0;
        IV: B 0.6, alpha 0. Above the design waterline the sides are continued vertically to
        ``depth`` (default 0.25 m; the models' depth is not in the available data).
        """
        params = {1: (0.3, 1.0), 2: (0.6, 1.0), 3: (0.3, 0.0), 4: (0.6, 0.0)}
        if kind not in params:
            raise InputError(f"Wigley kind = {kind!r}; expected 1, 2, 3 or 4")
        beam, alpha = params[kind]
        length, draught = 3.0, 0.1875
        depth = 0.25 if depth is None else float(depth)
        if depth < draught:
            raise InputError(f"Wigley depth = {depth} m is below the draught {draught} m")
        x = np.linspace(0.0, length, n_stations)
        xi = 2.0 * x / length - 1.0
        zeta = np.linspace(1.0, 0.0, n_waterlines)          # keel -> waterline
        z = draught * (1.0 - zeta)
        stations = []
        for xi_i in xi:
            eta = ((1 - zeta**2) * (1 - xi_i**2) * (1 + 0.2 * xi_i**2)
                   + alpha * zeta**2 * (1 - zeta**8) * (1 - xi_i**2) ** 4)
            y = np.maximum(eta * beam / 2.0, 0.0)
            pts = np.column_stack([y, z])
            if depth > draught:
                pts = np.vstack([pts, [y[-1], depth]])
            stations.append(pts)
        roman = {1: "I", 2: "II", 3: "III", 4: "IV"}[kind]
        return cls(x, stations, length=length, name=f"Wigley {roman}",
                   metadata={"source": "Journee (1992) TU Delft report 0909, hull equation"})

    @classmethod
    def box(cls, length: float, beam: float, depth: float, *, n_stations: int = 11) -> "Hull":
        """A rectangular barge: constant rectangular sections, flat transom ends (m)."""
        for label, value in (("length", length), ("beam", beam), ("depth", depth)):
            if not (np.isfinite(value) and value > 0):
                raise InputError(f"box {label} = {value!r}; expected a positive length in m")
        half = np.array([[0.0, 0.0], [beam / 2.0, 0.0], [beam / 2.0, depth]])
        x = np.linspace(0.0, length, n_stations)
        return cls(x, [half.copy() for _ in x], length=length, name="box barge")

    @classmethod
    def from_mesh(cls, mesh, stations=41, **kwargs) -> "Hull":
        """Slice a triangulated hull surface (STL/OBJ path or ``trimesh.Trimesh``) into stations.
        See :func:`striptheory.geometry.meshes.slice_mesh` for the options."""
        return cls(**meshes.slice_mesh(mesh, stations=stations, **kwargs))

    @classmethod
    def read(cls, path, format: str | None = None, **kwargs) -> "Hull":
        """Read a hull file. ``format``: "points", "table", "pdstrip" or "mesh"; by default the
        suffix decides for meshes and the content for the text formats (striptheory.geometry.formats).
        ``kwargs`` go to the reader (e.g. ``length``, ``name``; PDStrip ``x_ap``, ``z_baseline``)."""
        record = formats.read_hull_file(path, format, **kwargs)
        if "offsets" in record:
            offsets = record.pop("offsets")
            return cls.from_offsets(**offsets, **record)
        return cls(**record)

    def write(self, path, format: str = "points", *, draught: float | None = None, trim: float = 0.0) -> None:
        """Write the hull: ``format="points"`` the project's station-points CSV (every station up to
        the deck, provenance header kept); ``"pdstrip"`` a PDStrip geometry file of the stations
        immersed at ``draught`` (m) and ``trim`` (m), each cut at its local waterline."""
        if format == "points":
            formats.write_points_csv(path, self.x, self.stations, name=self.name, length=self.length,
                                     header=self.metadata.get("header", []))
        elif format == "pdstrip":
            if draught is None:
                raise InputError(f"{path}: a PDStrip file holds the immersed stations: give the draught")
            wet = [s for s in self.underwater_sections(draught, trim, n_points=None) if s.contours]
            formats.write_pdstrip(path, draught, [(s.x, s.contours, s.waterline_z) for s in wet])
        else:
            raise InputError(f"{path}: hull format {format!r} cannot be written; expected 'points' or 'pdstrip'")

    def scaled(self, sx: float = 1.0, sy: float | None = None, sz: float | None = None) -> "Hull":
        """A copy scaled by ``sx`` in x (and Lpp), ``sy`` in y and ``sz`` in z (default: ``sx``)."""
        sy = sx if sy is None else sy
        sz = sx if sz is None else sz
        for label, v in (("scale x", sx), ("scale y", sy), ("scale z", sz)):
            if not (np.isfinite(v) and v > 0):
                raise InputError(f"{label} = {v!r}; expected a positive factor")
        st = [[c * np.array([sy, sz]) for c in s] for s in self.stations]
        return Hull(self.x * sx, st, length=self.length * sx, name=self.name, source=self.source,
                    metadata=self.metadata)

    def with_stations(self, x_new) -> "Hull":
        """A copy with stations added at ``x_new`` (m from AP), each interpolated linearly between its
        neighbouring stations' contours matched by fraction of girth (single half contours only).
        Existing stations are kept as they are."""
        x_all = np.union1d(self.x, np.asarray(x_new, dtype=float))
        stations = [self.station_at(xx) for xx in x_all]
        return Hull(x_all, stations, length=self.length, name=self.name, source=self.source,
                    metadata=self.metadata)

    def station_at(self, x: float, n_points: int = 201) -> list[np.ndarray]:
        """Contours at ``x``: a stored station, or the blend of its neighbours by normalised girth."""
        i = int(np.searchsorted(self.x, x))
        if i < len(self.x) and abs(self.x[i] - x) <= REL_TOL * self.length:
            return [c.copy() for c in self.stations[i]]
        if i == 0 or i == len(self.x):
            raise InputError(f"x = {x:g} m is outside the stations ({self.x[0]:g} .. {self.x[-1]:g} m)")
        a, b = self.stations[i - 1], self.stations[i]
        if len(a) != len(b) or not all(self._is_half(c) for c in a + b):
            raise GeometryError(f"cannot interpolate between stations {i - 1} and {i}: "
                                f"only single half contours blend")
        t = (x - self.x[i - 1]) / (self.x[i] - self.x[i - 1])
        u = np.linspace(0.0, 1.0, n_points)
        out = []
        for ca, cb in zip(a, b):
            pa, pb = at_girth_fraction(ca, u), at_girth_fraction(cb, u)
            out.append((1 - t) * pa + t * pb)
        return out

    # -- waterline cut ------------------------------------------------------------------------

    def waterline_heights(self, draught: float, trim: float = 0.0) -> np.ndarray:
        """Local waterline height above the baseline at every station (m)."""
        return draught - trim * (self.x - 0.5 * self.length) / self.length

    def _check_draught(self, draught, trim):
        where = f"{self.source}: " if self.source else ""
        if not (np.isfinite(draught) and np.isfinite(trim)):
            raise InputError(f"{where}draught = {draught!r} m, trim = {trim!r} m; expected finite numbers")
        h = self.waterline_heights(draught, trim)
        over = np.flatnonzero(h > self._deck + REL_TOL * self.length)
        if over.size:
            i = over[0]
            raise InputError(f"{where}{self.name}: draught {draught:g} m (trim {trim:g} m) puts the "
                             f"waterline at z = {h[i]:g} m at station {i} (x = {self.x[i]:g} m), above "
                             f"its deck at z = {self._deck[i]:g} m; expected a waterline below the "
                             f"depth ({self.depth:g} m)")
        # (a waterline at the highest point, the deck of a catamaran given as closed loops, is
        # still the hull's depth)
        if np.all(h > self._top + REL_TOL * self.length):
            raise InputError(f"{where}{self.name}: draught {draught:g} m (trim {trim:g} m) puts the "
                             f"waterline above every station (the highest reaches z = {self._top.max():g} m): "
                             f"the hull would be wholly submerged; expected a waterline below the "
                             f"depth ({self.depth:g} m)")
        return h

    def _cut_station(self, i, h):
        """Wetted polylines of station i (hull frame) for waterline height h, with their kinds
        (striptheory.geometry.section): "centre_half" and "demihull" are cut at the waterline,
        "submerged" loops (closed: their first point repeated) and "centre_submerged" half
        contours are wholly below it."""
        out = []
        for j, c in enumerate(self.stations[i]):
            wet = cut_half_contour(c, h) if self._is_half(c) else cut_demihull_loop(c, h)
            if wet is None:
                continue
            if isinstance(wet, str):
                where = f"{self.source}: " if self.source else ""
                raise GeometryError(f"{where}station {i} (x = {self.x[i]:g} m), contour {j}: the contour "
                                    f"comes back below the waterline z = {h:g} m after leaving it; "
                                    f"expected one wetted stretch per contour")
            kind, wet = wet if isinstance(wet, tuple) else ("centre_half" if self._is_half(c) else "demihull", wet)
            out.append((kind, wet))
        return out

    def underwater_sections(self, draught: float, trim: float = 0.0,
                            n_points: int | None = DEFAULT_POINTS_PER_CONTOUR) -> list[UnderwaterStation]:
        """The immersed part of every station at the mean draught ``draught`` (m, at Lpp/2) and
        ``trim`` (m, by the stern positive), resampled to about ``n_points`` points per contour
        (``None``: the cut polyline through the station's own points).
        Contours are in the section frame (z = 0 at the local waterline); see UnderwaterStation.

        Kept per condition, as the hydrostatics (a case cuts its hull for the hydrostatics, the
        restoring matrix and each solve): the stations are shared, their contours read-only."""
        try:
            key = (float(draught), float(trim), n_points)
            hash(key)
        except (TypeError, ValueError):     # not numbers: the checks inside say what was expected
            key = None
        return list(self._kept("_sections_cache", key, lambda: self._underwater_sections(draught, trim, n_points)))

    def _kept(self, cache_name: str, key, compute):
        """compute() kept under ``key`` in the cache ``cache_name`` (None: computed, not kept); a
        Hull does not change after it is built. A full cache starts again (a draught search asks
        for many conditions)."""
        cache = self.__dict__.setdefault(cache_name, {})
        value = cache.get(key) if key is not None else None
        if value is None:
            value = compute()
            if key is not None:
                if len(cache) >= CONDITION_CACHE_SIZE:
                    cache.clear()
                cache[key] = value
        return value

    def _underwater_sections(self, draught, trim, n_points) -> list[UnderwaterStation]:
        """The stations of :meth:`underwater_sections`, computed."""
        h_all = self._check_draught(draught, trim)
        result = []
        # stations alike (fore and aft of a symmetric hull, a parallel middle body) are resampled
        # and validated once: the same wetted polyline gives the same points and Section
        resampled, sections = {}, {}
        for i, h in enumerate(h_all):
            contours, area, moment, girth, beam, inertia, wl_y, kinds = [], 0.0, 0.0, 0.0, 0.0, 0.0, [], []
            lowest, wets = h, []
            for kind, wet in self._cut_station(i, h):
                if kind == "centre_half":
                    closed = np.vstack([wet, [[0.0, h]]])
                    y_wl = wet[-1, 0]
                    b, inert = 2 * y_wl, (2.0 / 3.0) * y_wl**3
                    wl_y.append(float(y_wl))
                elif kind == "demihull":
                    closed = wet
                    y_in, y_out = wet[0, 0], wet[-1, 0]
                    b, inert = 2 * (y_out - y_in), (2.0 / 3.0) * (y_out**3 - y_in**3)
                    wl_y.extend([float(y_in), float(y_out)])
                else:               # submerged: no waterplane
                    closed, b, inert = wet, 0.0, 0.0
                a_half, _, cz = polygon_area_centroid(closed)
                a_half = abs(a_half)
                if a_half <= REL_TOL**2 * self.length**2 and b <= REL_TOL * self.length:
                    continue  # zero-breadth station (a stem or stern profile line)
                area += 2 * a_half
                moment += 2 * a_half * cz
                girth += 2 * polyline_length(wet)
                beam += b
                inertia += inert
                lowest = min(lowest, float(wet[:, 1].min()))
                surface = kind in ("centre_half", "demihull")
                if n_points is None:
                    sec = wet
                else:
                    key = (wet.tobytes(), wet.shape, n_points, surface)
                    if key not in resampled:
                        resampled[key] = resample_polyline(wet, n_points, waterline_end=surface)
                    sec = resampled[key]
                sec = sec - np.array([0.0, h])
                if kind == "submerged":
                    sec = closed_loop(sec)          # the core closes a loop itself
                if surface:
                    sec[-1, 1] = 0.0
                if kind == "demihull":
                    sec[0, 1] = 0.0
                sec.setflags(write=False)           # kept and shared (underwater_sections)
                contours.append(sec)
                wets.append(wet)
                kinds.append(kind)
            section = None
            if contours and n_points is not None:
                key = tuple((c.tobytes(), c.shape) for c in contours)
                if key not in sections:
                    sections[key] = self._check_solvable(i, h, contours, wets)
                section = sections[key]
            cz_sec = moment / area - h if area > 0 else 0.0
            result.append(UnderwaterStation(
                index=i, x=float(self.x[i]), contours=contours, beam=float(beam),
                draught=float(h - lowest), area=float(area), waterline_z=float(h),
                centroid_z=float(cz_sec), girth=float(girth), waterline_inertia=float(inertia),
                waterline_y=tuple(wl_y), kinds=tuple(kinds), section=section))
        return result

    def _check_solvable(self, i, h, contours, wets):
        """The core's checks of station i's immersed contours (what the section solver gets), its
        refusal located by file, station, x and, for a contour that crosses itself, where."""
        try:
            return Section(contours)
        except GeometryError as exc:
            where = f"{self.source}: " if self.source else ""
            located = f"{where}station {i} (x = {self.x[i]:g} m) below the waterline z = {h:g} m"
            for j, wet in enumerate(wets):
                crossing = first_crossing(wet)
                if crossing is not None:
                    y, z = crossing[2]
                    raise GeometryError(f"{located}: contour {j} crosses itself at (y, z) = ({y:.6g}, "
                                        f"{z:.6g}) m; expected a contour that does not cross itself "
                                        f"(points in order along the hull's surface)") from None
            raise GeometryError(f"{located}: {exc}") from None

    def immersed_transom(self, draught: float, trim: float = 0.0) -> UnderwaterStation | None:
        """The aft end station if the hull has a transom and it is immersed at this draught and trim
        (its immersed area is finite: the transom terms of STF apply), else None."""
        if not self.has_transom:
            return None
        aft = self.underwater_sections(draught, trim)[0]
        return aft if aft.area > 0 else None

    # -- hydrostatics -------------------------------------------------------------------------

    def integrate(self, values, integration: str = "spline") -> float:
        """Integral over x of a quantity given at the stations (see the module docstring)."""
        return integrate_along(self.x, values, integration)

    def hydrostatics(self, draught: float, trim: float = 0.0, rho: float = 1025.0, g: float = 9.81,
                     kg: float | None = None, integration: str = "spline") -> Hydrostatics:
        """Hydrostatic particulars at mean draught ``draught`` (m) and ``trim`` (m, by the stern +).
        ``rho`` kg/m^3, ``g`` m/s^2, ``kg`` (VCG above base, m) gives the GM values.
        ``integration`` along x: "spline" (default), "pchip" or "trapezoid" (module docstring).

        Kept per condition (a case asks for the same one several times: its mass, restoring
        matrix, roll damping and summary); a Hull does not change after it is built."""
        try:
            key = (float(draught), float(trim), float(rho), float(g), str(integration))
        except (TypeError, ValueError):     # not numbers: the checks inside say what was expected
            key = None
        hs = self._kept("_hydrostatics_cache", key, lambda: self._hydrostatics(draught, trim, rho, g, integration))
        if kg is None:
            return hs
        return dataclasses.replace(hs, kg=kg, gm_t=hs.kmt - kg, gm_l=hs.kml - kg)

    def _hydrostatics(self, draught: float, trim: float, rho: float, g: float, integration: str) -> Hydrostatics:
        """The particulars of :meth:`hydrostatics` without kg (no GM values)."""

        def integ(v):
            return self.integrate(v, integration)

        secs = self.underwater_sections(draught, trim, n_points=None)
        x = self.x
        area = np.array([s.area for s in secs])
        zc = np.array([s.waterline_z + s.centroid_z if s.area > 0 else 0.0 for s in secs])
        beam = np.array([s.beam for s in secs])
        inert_t = np.array([s.waterline_inertia for s in secs])
        girth = np.array([s.girth for s in secs])
        volume = integ(area)
        where = f"{self.source}: " if self.source else ""
        if not volume > 0:
            raise InputError(f"{where}{self.name}: no immersed volume at draught {draught:g} m "
                             f"(trim {trim:g} m); expected a draught above the keel")
        lcb = integ(x * area) / volume
        kb = integ(zc * area) / volume
        awp = integ(beam)
        lcf = integ(x * beam) / awp if awp > 0 else lcb
        i_t = integ(inert_t)
        i_l = integ((x - lcf) ** 2 * beam)
        bm_t, bm_l = i_t / volume, i_l / volume
        # Waterline length: span of the wetted breadth, ending where it falls to zero between stations.
        wet = np.flatnonzero(beam > 0)
        lwl = 0.0
        if wet.size:
            lo, hi = wet[0], wet[-1]
            x_aft = x[lo] if lo == 0 else x[lo] - (x[lo] - x[lo - 1]) * beam[lo] / (beam[lo] + beam[lo - 1])
            x_fwd = x[hi] if hi == len(x) - 1 else x[hi] + (x[hi + 1] - x[hi]) * beam[hi] / (beam[hi] + beam[hi + 1])
            lwl = float(x_fwd - x_aft)
        bwl = float(beam.max())
        x_mid = 0.5 * self.length
        a_mid = float(np.interp(x_mid, x, area))
        lpp = self.length
        ends = area[0] + area[-1]       # finite end sections (transoms) are wetted too
        wetted = self._ruled_wetted_area(draught, trim) + ends
        cb = volume / (lpp * bwl * draught)
        cm = a_mid / (bwl * draught)
        kmt, kml = kb + bm_t, kb + bm_l
        return Hydrostatics(
            draught=float(draught), trim=float(trim), draught_ap=float(draught + trim / 2),
            draught_fp=float(draught - trim / 2), rho=float(rho), g=float(g), volume=volume,
            displacement=rho * volume, lcb=lcb, kb=kb, waterplane_area=awp, lcf=lcf,
            transverse_inertia=i_t, longitudinal_inertia=i_l, bm_t=bm_t, bm_l=bm_l, kmt=kmt,
            kml=kml, length_waterline=lwl, beam_waterline=bwl, midship_area=a_mid, cb=cb,
            cp=volume / (a_mid * lpp) if a_mid > 0 else float("nan"), cm=cm,
            cw=awp / (lpp * bwl), wetted_surface=wetted, wetted_girth_integral=integ(girth) + ends, kg=None,
            gm_t=None, gm_l=None)

    def _ruled_wetted_area(self, draught, trim, n_girth: int = 64) -> float:
        """Both sides' area of the ruled surface joining neighbouring stations' wetted contours."""
        h_all = self.waterline_heights(draught, trim)
        uniform = np.linspace(0.0, 1.0, n_girth + 1)
        pieces, kinds = [], []
        for i, h in enumerate(h_all):
            cut = self._cut_station(i, h)
            wet = [w for _, w in cut]
            kinds.append([k for k, _ in cut])
            if not wet:
                # dry or zero-breadth station: its wetted trace is the centreline below the waterline
                keel = min(float(c[:, 1].min()) for c in self.stations[i])
                wet = [np.array([[0.0, min(keel, h)], [0.0, h]])]
            pieces.append(wet)
        fractions = [[girth_fractions(w) for w in wet] for wet in pieces]
        total = 0.0
        for i in range(len(self.x) - 1):
            a, b = pieces[i], pieces[i + 1]
            dx = self.x[i + 1] - self.x[i]
            if len(a) != len(b) or kinds[i] != kinds[i + 1]:
                # contours appear, vanish or change kind (a SWATH's pod meeting its strut): fall
                # back to girth x spacing
                total += 0.5 * dx * sum(polyline_length(p) for p in a + b)
                continue
            for ca, cb, sa, sb in zip(a, b, fractions[i], fractions[i + 1]):
                # keep both contours' own vertices (corners) among the matched girth fractions
                u = np.unique(np.concatenate([uniform, sa, sb]))
                p0 = np.column_stack([np.zeros(len(u)), at_girth_fraction(ca, u, sa)])
                p1 = np.column_stack([np.full(len(u), dx), at_girth_fraction(cb, u, sb)])
                tri1 = np.linalg.norm(_cross(p1[:-1] - p0[:-1], p0[1:] - p0[:-1]), axis=1)
                tri2 = np.linalg.norm(_cross(p1[1:] - p0[1:], p1[:-1] - p0[1:]), axis=1)
                total += 0.5 * float(tri1.sum() + tri2.sum())
        return 2.0 * total

    def draught_for_displacement(self, mass: float, rho: float = 1025.0, trim: float = 0.0) -> float:
        """Mean draught (m) at which the hull displaces ``mass`` (kg) in water of density ``rho``."""
        from scipy.optimize import brentq

        where = f"{self.source}: " if self.source else ""
        if not (np.isfinite(mass) and mass > 0):
            raise InputError(f"{where}mass = {mass!r} kg; expected a positive mass")
        keel = min(min(c[:, 1].min() for c in st) for st in self.stations)
        # Highest mean draught that keeps every station's waterline below its deck (a hull of
        # closed contours only: below its highest point).
        deck = self._deck if np.isfinite(self._deck).any() else np.full(self.x.shape, self._top.max())
        top = float(np.min(deck + trim * (self.x - 0.5 * self.length) / self.length))
        target = mass / rho

        def volume(t):
            secs = self.underwater_sections(t, trim, n_points=None)
            return self.integrate([s.area for s in secs])

        v_top = volume(top)
        if v_top < target:
            raise InputError(f"{where}{self.name} does not float at mass {mass:g} kg (rho {rho:g} kg/m^3): "
                             f"it needs {target:g} m^3 but displaces only {v_top:g} m^3 with the "
                             f"waterline at the deck (draught {top:g} m); expected a smaller mass")
        lo = keel + 1e-9 * self.length
        return float(brentq(lambda t: volume(t) - target, lo, top, xtol=1e-10 * self.length))

    def __repr__(self) -> str:
        return (f"Hull({self.name!r}, {len(self.x)} stations, Lpp {self.length:g} m, "
                f"depth {self.depth:g} m{', transom' if self.has_transom else ''})")
