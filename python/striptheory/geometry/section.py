"""Two-dimensional sections: the contours a station's hydrodynamics is solved on.

Section frame: y to port, z up, z = 0 the local calm waterline, fluid below (SI units, m).
Four kinds of contour (``Section.kinds``), each mirrored about y = 0 by the solver:

* ``"centre_half"``: starts on y = 0 at the keel and ends on the waterline: the port half of a
  centre hull;
* ``"demihull"``: entirely in y > 0, from one waterline point round its bottom to the other: one
  hull of a catamaran, or a SWATH's strut with its pod;
* ``"submerged"``: a closed loop entirely in y > 0 and below the waterline (a SWATH's pod beyond
  its strut), given with or without repeating its first point;
* ``"centre_submerged"``: starts and ends on y = 0 below the waterline: the port half of a
  submerged body on the centreline (a bulb ahead of the stem, a fin body).

Any mix of them makes a section (a SWATH station, a catamaran with a centre bulb); only contours
through the surface have waterline points and an irregular-frequency lid (a submerged contour has
no interior free surface, hence no irregular frequencies).

The core validates the contours (every bad point is a GeometryError naming contour, point and
value) and places its own panels on a smooth interpolant of the given points that keeps corners
(turning angle > 25 deg), graded towards corners and the waterline; ``Section.panels`` shows them.
The hydrodynamics of a section (radiation, diffraction) is in striptheory.hydro.section.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from striptheory import _core
from striptheory.errors import GeometryError
from striptheory.geometry.limits import check_panels

__all__ = ["Section", "identical_sections", "IDENTICAL_SECTION_TOLERANCE"]

#: Sections whose contours agree point by point within this fraction of their extent are one
#: section (``identical_sections``): a fore-aft symmetric hull's stations x and -x, a parallel
#: middle body, a SWATH's constant struts. The hydrodynamics of two such sections differs by
#: rounding, so it is solved once.
IDENTICAL_SECTION_TOLERANCE = 1e-12


def _as_contour(c, index: int) -> np.ndarray:
    try:
        a = np.asarray(c, dtype=float)
    except (TypeError, ValueError) as exc:
        raise GeometryError(f"contour {index}: cannot read as an (n, 2) array of floats ({exc})") from None
    if a.ndim != 2 or a.shape[1] != 2:
        raise GeometryError(f"contour {index}: array of shape {a.shape}, expected (n, 2) of (y, z) points")
    return np.ascontiguousarray(a)


class Section:
    """A section of one or more contours, each an (n, 2) array of (y, z) points in metres.

    Validated on construction (the core's checks): raises GeometryError naming the contour, the
    point, the value and what was expected.
    """

    def __init__(self, contours: Sequence):
        if isinstance(contours, np.ndarray) and contours.ndim == 2:
            contours = [contours]
        try:
            contours = list(contours)
        except TypeError:
            raise GeometryError("a Section needs a sequence of (n, 2) contour arrays") from None
        if not contours:
            raise GeometryError("section has no contours (expected at least one (n, 2) array of (y, z) points)")
        self._contours = tuple(_as_contour(c, i) for i, c in enumerate(contours))
        for c in self._contours:
            c.setflags(write=False)
        # Validation and panelling by the core; keeps the waterline points it will use.
        pan = _core.section_panels(list(self._contours), None, True)
        self._waterline_y = np.asarray(pan["waterline_y"], dtype=float)
        self._kinds = tuple(pan["contour_kind"])
        self._reference_breadth = float(pan["reference_breadth"])

    @classmethod
    def from_points(cls, y, z) -> "Section":
        """A single-contour section from y and z offsets (m)."""
        y = np.asarray(y, dtype=float).ravel()
        z = np.asarray(z, dtype=float).ravel()
        if y.shape != z.shape:
            raise GeometryError(f"y has {y.size} points and z has {z.size}: expected the same number")
        return cls([np.column_stack([y, z])])

    @property
    def contours(self) -> tuple[np.ndarray, ...]:
        """The contours as given, (n, 2) arrays of (y, z), m."""
        return self._contours

    @property
    def kinds(self) -> tuple[str, ...]:
        """The kind of each contour (module doc): "centre_half", "demihull", "submerged" or
        "centre_submerged"."""
        return self._kinds

    @property
    def is_centre_hull(self) -> tuple[bool, ...]:
        """Per contour: True for a contour that starts on the centreline (a centre hull's or a
        submerged centre body's port half)."""
        return tuple(k.startswith("centre") for k in self._kinds)

    @property
    def pierces_surface(self) -> tuple[bool, ...]:
        """Per contour: True for the contours through the waterline (centre hull, demihull)."""
        return tuple(k in ("centre_half", "demihull") for k in self._kinds)

    @property
    def waterline_points(self) -> np.ndarray:
        """y (m) of the waterline points (z = 0) in result order: the port points (a centre hull's
        waterline point; a demihull's two ends, inner first), then their starboard mirrors;
        submerged contours have none."""
        return self._waterline_y.copy()

    @property
    def beam(self) -> float:
        """Overall beam at the waterline (both sides), m; 0 when every contour is submerged."""
        ends = [max(c[0, 0], c[-1, 0]) for c, wet in zip(self._contours, self.pierces_surface) if wet]
        return float(2.0 * max(ends, default=0.0))

    @property
    def breadth(self) -> float:
        """Overall breadth of all contours (both sides), m."""
        return float(2.0 * max(c[:, 0].max() for c in self._contours))

    @property
    def reference_breadth(self) -> float:
        """The breadth that scales the section's frequency range (omega^2 B / 2 g): the waterline
        beam, or for a section of submerged contours only their overall breadth, m (the core's)."""
        return self._reference_breadth

    @property
    def draught(self) -> float:
        """Deepest point below the waterline, m."""
        return float(-min(c[:, 1].min() for c in self._contours))

    @property
    def area(self) -> float:
        """Immersed area of the full (mirrored) section, m^2."""
        total = 0.0
        for c, kind in zip(self._contours, self._kinds):
            p = np.vstack([c, [[0.0, 0.0]]]) if kind == "centre_half" else c
            y, z = p[:, 0], p[:, 1]
            total += 2.0 * abs(0.5 * np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z))
        return float(total)

    def panels(self, panels: int | None = None, remove_irregular: bool = True) -> dict:
        """The solver's panels: {'body': (n, 4) [y_a, z_a, y_b, z_b], 'lid': (m, 4)} (port side)."""
        check_panels(panels)
        return _core.section_panels(list(self._contours), panels, remove_irregular)

    def __repr__(self) -> str:
        return f"Section({len(self._contours)} contour(s), beam={self.beam:.4g} m, draught={self.draught:.4g} m)"


def identical_sections(sections: Sequence) -> np.ndarray:
    """Per station the index of the first station with the same section, -1 where it has none.

    sections: per station a Section, a sequence of (n, 2) contours, or None / empty (a dry or
    zero-breadth station). Two sections are the same when they have as many contours of as many
    points and every coordinate agrees within IDENTICAL_SECTION_TOLERANCE of the larger extent
    (largest |y|, |z|) of the two.
    """
    def contours_of(s):
        if s is None:
            return ()
        return tuple(np.asarray(c, dtype=float) for c in (s.contours if isinstance(s, Section) else s))

    firsts = np.full(len(sections), -1, dtype=int)
    # the distinct sections so far, by their contours' shapes: indices, extents, and per contour
    # the stacked points, each station checked against all of them in one array operation
    seen: dict[tuple, tuple[list, list, list]] = {}
    for i, s in enumerate(sections):
        cs = contours_of(s)
        if not cs:
            continue
        extent = max(float(np.abs(c).max()) for c in cs)
        indices, extents, stacked = seen.setdefault(tuple(c.shape for c in cs), ([], [], [[] for _ in cs]))
        if indices:
            tolerance = IDENTICAL_SECTION_TOLERANCE * np.maximum(extent, np.array(extents))
            same = np.ones(len(indices), dtype=bool)
            for c, others in zip(cs, stacked):
                same &= np.abs(np.array(others) - c).reshape(len(others), -1).max(axis=1) <= tolerance
            if same.any():
                firsts[i] = indices[int(np.argmax(same))]
                continue
        indices.append(i)
        extents.append(extent)
        for c, others in zip(cs, stacked):
            others.append(c)
        firsts[i] = i
    return firsts
