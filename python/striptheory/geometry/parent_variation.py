"""Parametric hulls for named ships: a parent hull varied to given particulars (docs/seeds/hulls.md).

A hull is generated in documented steps, each a function here, composed by :func:`generate_hull`
from a :class:`HullSpec` (the targets) and a parent :class:`~striptheory.geometry.hull.Hull` (real
lines, or :func:`parametric_hull` where none are published):

1. **Scale** L, B, T to the targets (x by L / Lpp, y by B / B_wl, z by T / T_parent):
   form coefficients unchanged.
2. **Midship coefficient** (:func:`set_midship_coefficient`): every station's half-breadths below
   the design waterline are narrowed towards the keel,

       y' = y (1 - w (1 - z/T)^p),   z above base, p = ``MIDSHIP_EXPONENT`` (4),

   so the waterline breadth stays and the flat of bottom and the bilge narrow; the midship area is
   linear in w, which is solved exactly for the wanted C_M (0 <= w < 1: C_M can only be lowered).
3. **Transom** (:func:`cut_transom`): the aft body is cut at the station whose immersed area is
   the wanted fraction of the midship area, and the part left (cut to Lpp/2) is stretched
   linearly back to the AP: the transom is the parent's own section there (its breadth and
   immersion follow from the parent's lines); the fore body is untouched.
4. **Bulb** (:func:`add_bulb`): an elliptic bulb section on the centreline, bottom on the keel,
   of full breadth ``breadth`` B and height ``height`` T at the FP, joined to each fore-body
   station as the larger half-breadth of the two at each height (the parent's own lines win where
   they are wider). Ahead of the FP the ellipse shrinks as an ellipsoid nose over ``protrusion``
   Lpp with a thin stem to the deck; aft of the FP its breadth fades as 1 - (d / fairing)^2.
5. **Lackenby-type variation of the sectional area curve** (:func:`vary_form`) to the wanted C_P
   and LCB. In each half body (xi = |x - Lpp/2| / (Lpp/2), 0 at midship, 1 at the perpendicular)
   the stations keep their sections and move to

       xi' = xi + a xi (1 - xi),    a = dC_p,half / (C_p,half (1 - 2 xc))

   (Lackenby's shift without a change of parallel middle body; xc the half body's centroid of
   area in xi; stations beyond the perpendiculars keep their distance to them). A large change is
   made in steps of |a| <= ``STEP_LIMIT``, each recomputing C_p,half and xc, so that a C_B 0.80
   parent can reach C_P 0.66. The two half bodies' C_p are solved (Newton on their mean and
   their difference) so that the whole hull's C_P and LCB, from its own hydrostatics, meet the
   targets. The shifted stations are then resampled at the parent's station positions (each
   section blended by girth from its two shifted neighbours, keeping their vertices) and the
   targets met again by a small final shift.

Sections are never re-drawn except by steps 2 and 4: C_W, the waterplane inertia, the section
shapes and the ends follow from the parent, and :func:`generate_hull` reports how far each lands
from the ship's published values. Units: m; fractions are dimensionless.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from striptheory.errors import GeometryError, InputError
from striptheory.geometry.curves import girth_fractions, polygon_area_centroid
from striptheory.geometry.hull import Hull
from striptheory.geometry.variation import half_body_form, scale_hull

MIDSHIP_EXPONENT = 4.0      # p of step 2: the narrowing is concentrated near the keel
STEP_LIMIT = 0.5            # |a| per Lackenby step: keeps every step's station spacing within 0.5..1.5
FORM_TOLERANCE = 1e-5       # C_P and LCB / Lpp met to this
MAX_STEPS = 60
MAX_NEWTON = 25
STEM_HALF_BREADTH = 0.004   # of B: the stem above a bulb ahead of the FP (the solver needs a
#                             surface-piercing contour there)


# ---------------------------------------------------------------------------------------------
# A parent where no lines are published
# ---------------------------------------------------------------------------------------------


def parametric_hull(length: float, beam: float, draught: float, depth: float, *, entrance: float = 2.0,
                    run: float = 3.0, section: float = 3.0, keel_rise: float = 0.0, keel_rise_start: float = 0.5,
                    n_stations: int = 41, n_points: int = 25, name: str = "parametric hull") -> Hull:
    """A smooth displacement form (the seed 004 hulls' family with a rising keel aft):

        y = B/2 X(xi) S(zeta),  xi = 2 x / Lpp - 1,  X = 1 - |xi|^run aft, 1 - xi^entrance forward,
        S = 1 - zeta^section,   zeta = (T - z) / (T - k(xi)) between the local keel k and the waterline,

    vertical sides from the waterline to ``depth``. The keel rises aft of xi = -keel_rise_start to
    ``keel_rise`` T at the AP: k = keel_rise T ((-xi - s) / (1 - s))^2. Without keel rise C_W =
    1 - 1/(2 (run + 1)) - 1/(2 (entrance + 1)), C_M = section / (section + 1) and C_P = C_W.
    Lengths in m; exponents > 0."""
    for label, value in (("length", length), ("beam", beam), ("draught", draught), ("entrance", entrance),
                         ("run", run), ("section", section)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise InputError(f"parametric_hull: {label} = {value!r}; expected a number > 0")
    if not depth > draught:
        raise InputError(f"parametric_hull: depth = {depth!r} m; expected more than the draught {draught} m")
    if not (0.0 <= keel_rise < 1.0 and 0.0 <= keel_rise_start < 1.0):
        raise InputError(f"parametric_hull: keel_rise = {keel_rise!r}, keel_rise_start = {keel_rise_start!r}; "
                         "expected 0 <= both < 1")
    if n_stations < 5 or n_points < 5:
        raise InputError(f"parametric_hull: n_stations = {n_stations}, n_points = {n_points}; expected >= 5 each")
    x = np.linspace(0.0, length, n_stations)
    stations = []
    for xi in 2.0 * x / length - 1.0:
        waterline = 1.0 - abs(xi) ** (run if xi < 0 else entrance)
        rise = max(0.0, (-xi - keel_rise_start) / (1.0 - keel_rise_start)) if xi < 0 else 0.0
        keel = keel_rise * draught * rise**2
        if waterline <= 0.0:
            stations.append(np.array([[0.0, keel], [0.0, depth]]))
            continue
        zeta = np.linspace(1.0, 0.0, n_points)
        z = draught - zeta * (draught - keel)
        y = 0.5 * beam * waterline * (1.0 - zeta**section)
        stations.append(np.vstack([np.column_stack([y, z]), [[y[-1], depth]]]))
    metadata = {"generator": "parametric_hull", "entrance": entrance, "run": run, "section": section,
                "keel_rise": keel_rise, "keel_rise_start": keel_rise_start}
    return Hull(x, stations, length=length, name=name, metadata=metadata)


# ---------------------------------------------------------------------------------------------
# Section helpers
# ---------------------------------------------------------------------------------------------


def _half_contours(hull: Hull, where: str):
    for i, st in enumerate(hull.stations):
        if len(st) != 1 or st[0][0, 0] != 0.0:
            raise GeometryError(f"{hull.name}: {where} needs one half contour per station (a monohull); "
                                f"station {i} (x = {hull.x[i]:g} m) has {len(st)} contour(s)")


def _with_stations(hull: Hull, x, stations, **metadata) -> Hull:
    meta = dict(hull.metadata)
    meta.update(metadata)
    return Hull(np.asarray(x, float), stations, length=hull.length, name=hull.name, source=hull.source,
                metadata=meta)


def immersed_area(contour: np.ndarray, waterline: float) -> float:
    """Immersed area (both sides, m^2) of a half contour below ``waterline`` (m above base)."""
    z = contour[:, 1]
    below = z < waterline
    if not below.any():
        return 0.0
    k = int(np.argmin(below)) if not below.all() else len(z)
    wet = contour[:k]
    if k < len(z):
        t = (waterline - z[k - 1]) / (z[k] - z[k - 1])
        wet = np.vstack([wet, contour[k - 1] + t * (contour[k] - contour[k - 1])])
    closed = np.vstack([wet, [[0.0, waterline]]])
    return 2.0 * abs(polygon_area_centroid(closed)[0])


def blend_sections(a: np.ndarray, b: np.ndarray, t: float, n_points: int = 60) -> np.ndarray:
    """The half contour a fraction ``t`` of the way from ``a`` to ``b``, points matched by girth
    fraction; both contours' own vertices are among the matched fractions (corners stay)."""
    u = np.unique(np.concatenate([np.linspace(0.0, 1.0, n_points), girth_fractions(a), girth_fractions(b)]))
    pa = np.column_stack([np.interp(u, girth_fractions(a), a[:, 0]), np.interp(u, girth_fractions(a), a[:, 1])])
    pb = np.column_stack([np.interp(u, girth_fractions(b), b[:, 0]), np.interp(u, girth_fractions(b), b[:, 1])])
    out = (1.0 - t) * pa + t * pb
    keep = np.ones(len(out), dtype=bool)
    keep[1:] = np.hypot(*np.diff(out, axis=0).T) > 1e-12 * max(1.0, float(np.ptp(out)))
    return out[keep]


def section_at(hull: Hull, x: float) -> np.ndarray:
    """The half contour at ``x`` (m from AP): a station's own, or the girth blend of its neighbours."""
    i = int(np.searchsorted(hull.x, x))
    if i < len(hull.x) and abs(hull.x[i] - x) <= 1e-9 * hull.length:
        return hull.stations[i][0].copy()
    if i == 0 or i == len(hull.x):
        raise InputError(f"{hull.name}: x = {x:g} m is outside the stations ({hull.x[0]:g} .. {hull.x[-1]:g} m)")
    t = (x - hull.x[i - 1]) / (hull.x[i] - hull.x[i - 1])
    return blend_sections(hull.stations[i - 1][0], hull.stations[i][0], t)


def resample(hull: Hull, x_new) -> Hull:
    """The hull with its sections blended at the stations ``x_new`` (m from AP, within its range)."""
    x_new = np.unique(np.asarray(x_new, float))
    return _with_stations(hull, x_new, [section_at(hull, x) for x in x_new])


# ---------------------------------------------------------------------------------------------
# Step 2: midship coefficient
# ---------------------------------------------------------------------------------------------


def set_midship_coefficient(hull: Hull, cm: float, draught: float, exponent: float = MIDSHIP_EXPONENT) -> Hull:
    """Every station narrowed below ``draught`` by y' = y (1 - w (1 - z/T)^exponent) with the w
    that gives the midship section (at Lpp/2) the coefficient ``cm`` (module docstring, step 2)."""
    _half_contours(hull, "set_midship_coefficient")
    if not (0.0 < cm <= 1.0):
        raise InputError(f"set_midship_coefficient: cm = {cm!r}; expected 0 < cm <= 1")
    hs = hull.hydrostatics(draught)
    mid = section_at(hull, 0.5 * hull.length)
    zeta = np.clip(1.0 - mid[:, 1] / draught, 0.0, None)
    narrowed = mid.copy()
    narrowed[:, 0] = mid[:, 0] * (1.0 - zeta**exponent)          # w = 1
    a0, a1 = immersed_area(mid, draught), immersed_area(narrowed, draught)
    target = cm * hs.beam_waterline * draught
    if a0 - a1 <= 0:
        raise GeometryError(f"{hull.name}: the midship section has no breadth below the waterline to narrow")
    w = (a0 - target) / (a0 - a1)
    if not (0.0 <= w < 1.0):
        raise GeometryError(f"{hull.name}: C_M {hs.cm:.4f} -> {cm:.4f} needs w = {w:.3f} in "
                            f"y' = y (1 - w (1 - z/T)^{exponent:g}); expected 0 <= w < 1 (C_M can only be lowered)")
    stations = []
    for st in hull.stations:
        c = st[0].copy()
        factor = 1.0 - w * np.clip(1.0 - c[:, 1] / draught, 0.0, None) ** exponent
        c[:, 0] = c[:, 0] * factor
        stations.append(c)
    return _with_stations(hull, hull.x, stations, midship_narrowing_w=float(w))


# ---------------------------------------------------------------------------------------------
# Step 3: transom
# ---------------------------------------------------------------------------------------------


def cut_transom(hull: Hull, area_ratio: float, draught: float) -> Hull:
    """The aft body cut where the immersed sectional area is ``area_ratio`` of the midship area and
    stretched back to the AP (module docstring, step 3). Stations aft of the cut are dropped."""
    _half_contours(hull, "cut_transom")
    if not (0.0 < area_ratio < 1.0):
        raise InputError(f"cut_transom: area_ratio = {area_ratio!r}; expected 0 < area_ratio < 1")
    mid_x = 0.5 * hull.length
    a_mid = immersed_area(section_at(hull, mid_x), draught)

    def ratio(x):
        return immersed_area(section_at(hull, x), draught) / a_mid

    lo, hi = float(hull.x[0]), mid_x
    if ratio(lo) >= area_ratio:
        raise GeometryError(f"{hull.name}: the aft end already has {ratio(lo):.3f} of the midship area; "
                            f"expected less than the transom's area_ratio {area_ratio}")
    for _ in range(60):  # bisection: the area grows from the aft end towards midship
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ratio(mid) < area_ratio else (lo, mid)
    x_cut = 0.5 * (lo + hi)
    keep = hull.x > x_cut + 1e-9 * hull.length
    x_old = np.concatenate([[x_cut], hull.x[keep]])
    sections = [section_at(hull, x_cut)] + [hull.stations[i][0].copy() for i in np.flatnonzero(keep)]
    stretch = mid_x / (mid_x - x_cut)
    x_new = np.where(x_old < mid_x, mid_x - (mid_x - x_old) * stretch, x_old)
    x_new[0] = 0.0   # the cut is the AP exactly (not a round-off away from it)
    return _with_stations(hull, x_new, sections, transom_cut_fraction_of_lpp=float(x_cut / hull.length))


# ---------------------------------------------------------------------------------------------
# Step 4: bulb
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Bulb:
    """An elliptic bulbous bow (module docstring, step 4): full ``breadth`` / B and ``height`` / T
    of its section at the FP (bottom on the keel), ``protrusion`` / Lpp of its nose ahead of the
    FP, ``fairing`` / Lpp over which its breadth fades aft of the FP."""

    breadth: float
    height: float
    protrusion: float = 0.0
    fairing: float = 0.1

    def __post_init__(self):
        for label in ("breadth", "height", "fairing"):
            value = getattr(self, label)
            if not (isinstance(value, (int, float)) and 0.0 < value <= 1.0):
                raise InputError(f"Bulb: {label} = {value!r}; expected a fraction in (0, 1]")
        if not (0.0 <= self.protrusion <= 0.1):
            raise InputError(f"Bulb: protrusion = {self.protrusion!r}; expected 0 <= protrusion <= 0.1 Lpp")


def _half_breadth_on(contour: np.ndarray, z: np.ndarray) -> np.ndarray:
    zc = contour[:, 1]
    if np.any(np.diff(zc) < -1e-12 * max(1.0, float(np.ptp(zc)))):
        raise GeometryError("add_bulb: a fore-body section's height goes down along its contour; expected "
                            "sections whose height rises from the keel to the deck")
    return np.interp(z, zc, contour[:, 0], left=0.0, right=contour[-1, 0])


def _with_bulb(contour, zc, b, h, stem, deck):
    """The half contour max(section, ellipse (b, h) about z = zc), from the lower of the two keels;
    above the ellipse's centre at least ``stem`` wide (a stem line of zero breadth would touch the
    centreline, which no section may), up to the section's top (or ``deck`` without a section)."""
    theta = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 41)
    z_ell = zc + h * np.sin(theta)
    z = np.unique(np.concatenate([z_ell, contour[:, 1] if contour is not None else [deck]]))
    y_ell = b * np.sqrt(np.clip(1.0 - ((z - zc) / h) ** 2, 0.0, None)) if h > 0 else np.zeros_like(z)
    if contour is not None:
        y_hull = np.where(z < contour[0, 1], 0.0, _half_breadth_on(contour, z))
    else:
        y_hull = np.zeros_like(z)
    y = np.maximum(y_hull, y_ell)
    y = np.where(z >= zc, np.maximum(y, stem), y)
    first = int(np.flatnonzero(y > 0)[0])
    out = np.column_stack([y[max(first - 1, 0):], z[max(first - 1, 0):]])
    out[0, 0] = 0.0
    return out


def add_bulb(hull: Hull, bulb: Bulb, draught: float, n_nose: int = 4) -> Hull:
    """The hull with the elliptic bulb of ``bulb`` joined to its fore body (module docstring, step 4)."""
    _half_contours(hull, "add_bulb")
    if not isinstance(bulb, Bulb):
        raise InputError(f"add_bulb: bulb = {bulb!r}; expected a striptheory.geometry.parent_variation.Bulb")
    hs = hull.hydrostatics(draught)
    b, h = 0.5 * bulb.breadth * hs.beam_waterline, 0.5 * bulb.height * draught
    fp = hull.length
    keel_fp = float(section_at(hull, fp)[0, 1]) if hull.x[-1] >= fp - 1e-9 * fp else 0.0
    zc = keel_fp + h
    fairing = bulb.fairing * hull.length
    stem = STEM_HALF_BREADTH * hs.beam_waterline
    stations = []
    for x, st in zip(hull.x, hull.stations):
        c = st[0]
        behind = fp - x
        if x < 0.5 * hull.length or behind >= fairing:
            stations.append(c.copy())
            continue
        scale = 1.0 if behind <= 0 else 1.0 - (behind / fairing) ** 2
        stations.append(_with_bulb(c, zc, b * scale, h, stem, c[-1, 1]))
    x_new = list(hull.x)
    if bulb.protrusion > 0:
        deck = float(max(c[-1, 1] for c in stations))
        reach = bulb.protrusion * hull.length
        for k in range(1, n_nose + 1):
            d = reach * (1.0 - math.cos(0.5 * math.pi * k / n_nose))   # denser towards the nose
            x = fp + d
            if x <= hull.x[-1] + 1e-9 * hull.length:
                continue
            s = math.sqrt(max(1.0 - (d / reach) ** 2, 0.0))
            stations.append(_with_bulb(None, zc, b * s, h * s, stem, deck))
            x_new.append(x)
    return _with_stations(hull, x_new, stations, bulb=f"breadth {bulb.breadth} B, height {bulb.height} T, "
                          f"protrusion {bulb.protrusion} Lpp, fairing {bulb.fairing} Lpp")


# ---------------------------------------------------------------------------------------------
# Step 5: Lackenby-type variation of the sectional area curve
# ---------------------------------------------------------------------------------------------


def _with_midship_station(hull: Hull) -> Hull:
    mid = 0.5 * hull.length
    if np.any(np.abs(hull.x - mid) <= 1e-9 * hull.length):
        return hull
    return resample(hull, np.concatenate([hull.x, [mid]]))


def _shift(hull: Hull, side: str, a: float) -> Hull:
    mid, half = 0.5 * hull.length, 0.5 * hull.length
    xi = (hull.x - mid) / half * (1.0 if side == "fore" else -1.0)
    inside = (xi > 0) & (xi <= 1.0)
    x = hull.x.copy()
    moved = xi[inside] + a * xi[inside] * (1.0 - xi[inside])
    x[inside] = mid + (1.0 if side == "fore" else -1.0) * half * moved
    return Hull(x, hull.stations, length=hull.length, name=hull.name, source=hull.source, metadata=hull.metadata)


def vary_half_bodies(hull: Hull, cp_aft: float, cp_fore: float, draught: float) -> Hull:
    """Each half body's prismatic coefficient (stations split at Lpp/2) moved to its target by
    Lackenby station shifts in steps of |a| <= STEP_LIMIT (module docstring, step 5)."""
    hull = _with_midship_station(hull)
    targets = {"aft": cp_aft, "fore": cp_fore}
    for _ in range(MAX_STEPS):
        form = half_body_form(hull, draught)
        done = True
        for side, target in targets.items():
            cp, xc = form[side]
            if abs(target - cp) <= 0.1 * FORM_TOLERANCE:
                continue
            done = False
            lever = cp * (1.0 - 2.0 * xc)
            if not lever > 0:
                raise GeometryError(f"{hull.name}: the {side} half body's area centroid (xi = {xc:.3f}) is not "
                                    "nearer midship than its end; a station shift cannot change its C_p")
            a = float(np.clip((target - cp) / lever, -STEP_LIMIT, STEP_LIMIT))
            hull = _shift(hull, side, a)
        if done:
            return hull
    form = half_body_form(hull, draught)
    raise GeometryError(f"{hull.name}: half-body C_p (aft {form['aft'][0]:.4f}, fore {form['fore'][0]:.4f}) did "
                        f"not reach (aft {cp_aft:.4f}, fore {cp_fore:.4f}) in {MAX_STEPS} steps; expected "
                        "half-body prismatic coefficients a station shift can reach (0 < C_p < 1)")


def _solve_form(hull: Hull, cp: float, lcb: float, draught: float) -> Hull:
    """Half-body C_p whose hull meets C_P = cp and LCB = lcb (m from AP): Newton with a
    finite-difference Jacobian on (mean, difference) of the two half bodies' C_p."""
    form = half_body_form(_with_midship_station(hull), draught)
    u = np.array([0.5 * (form["aft"][0] + form["fore"][0]), form["fore"][0] - form["aft"][0]])
    u[0] += cp - hull.hydrostatics(draught).cp
    scale = np.array([1.0, 1.0 / hull.length])

    def evaluate(v):
        varied = vary_half_bodies(hull, v[0] - 0.5 * v[1], v[0] + 0.5 * v[1], draught)
        hs = varied.hydrostatics(draught)
        return varied, np.array([hs.cp - cp, hs.lcb - lcb]) * scale

    varied, r = evaluate(u)
    for _ in range(MAX_NEWTON):
        if np.all(np.abs(r) <= FORM_TOLERANCE):
            return varied
        eps = 1e-4
        jac = np.column_stack([(evaluate(u + eps * e)[1] - r) / eps for e in np.eye(2)])
        step = np.linalg.solve(jac, -r)
        step *= min(1.0, 0.05 / max(np.abs(step).max(), 1e-300))     # keep each step modest
        u = u + step
        varied, r = evaluate(u)
    raise GeometryError(f"{hull.name}: C_P {cp:.4f} and LCB {lcb:.4f} m not reached (residuals C_P "
                        f"{r[0]:.2e}, LCB {r[1]:.2e} Lpp) in {MAX_NEWTON} iterations")


def vary_form(hull: Hull, *, cp: float, lcb: float, draught: float) -> Hull:
    """The hull with prismatic coefficient ``cp`` and LCB ``lcb`` (m from the AP) at ``draught``
    by Lackenby-type station shifts, resampled at the parent's stations (module docstring, step 5)."""
    _half_contours(hull, "vary_form")
    if not (0.3 < cp < 1.0):
        raise InputError(f"vary_form: cp = {cp!r}; expected 0.3 < cp < 1")
    if not (0.35 * hull.length < lcb < 0.65 * hull.length):
        raise InputError(f"vary_form: lcb = {lcb!r} m; expected within 0.35 .. 0.65 Lpp of the AP")
    parent = _with_midship_station(hull)
    shifted = _solve_form(parent, cp, lcb, draught)
    # the parent's stations again: sections blended between their shifted neighbours
    resampled = Hull(parent.x, [[section_at(shifted, x)] for x in parent.x], length=hull.length,
                     name=hull.name, source=hull.source, metadata=hull.metadata)
    final = _solve_form(resampled, cp, lcb, draught)
    meta = dict(hull.metadata)
    meta.update(lackenby_cp=float(cp), lackenby_lcb=float(lcb))
    return Hull(final.x, final.stations, length=hull.length, name=hull.name, source=hull.source, metadata=meta)


# ---------------------------------------------------------------------------------------------
# The whole generation
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HullSpec:
    """Targets of a generated hull (m, fractions). ``lcb`` in m from the AP; None keeps the
    parent's LCB as a fraction of Lpp; ``cp`` None keeps the parent's C_P; ``cm`` None the
    parent's C_M. ``transom_area_ratio`` (A_T / A_M) and ``bulb`` are optional steps."""

    name: str
    length: float
    beam: float
    draught: float
    cp: float | None = None
    lcb: float | None = None
    cm: float | None = None
    transom_area_ratio: float | None = None
    bulb: Bulb | None = None
    notes: dict = field(default_factory=dict)


def generate_hull(parent: Hull, parent_draught: float, spec: HullSpec) -> tuple[Hull, dict]:
    """The hull of ``spec`` from ``parent`` at its design draught ``parent_draught`` (m): steps 1-5
    of the module docstring in that order. Returns the hull and a dict of what each step did."""
    if not isinstance(spec, HullSpec):
        raise InputError(f"generate_hull: spec = {spec!r}; expected a HullSpec")
    for label in ("length", "beam", "draught"):
        value = getattr(spec, label)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise InputError(f"generate_hull: {spec.name}: {label} = {value!r}; expected a number > 0 (m)")
    base = parent.hydrostatics(parent_draught)
    steps = {"parent": parent.name, "parent_cp": base.cp, "parent_cm": base.cm,
             "parent_lcb_over_lpp": base.lcb / parent.length}
    hull = scale_hull(parent, spec.length / parent.length, spec.beam / base.beam_waterline,
                      spec.draught / parent_draught)
    T = spec.draught
    if spec.cm is not None:
        hull = set_midship_coefficient(hull, spec.cm, T)
        steps["midship_narrowing_w"] = hull.metadata["midship_narrowing_w"]
    if spec.transom_area_ratio is not None:
        hull = cut_transom(hull, spec.transom_area_ratio, T)
        steps["transom_cut_at"] = hull.metadata["transom_cut_fraction_of_lpp"]
    if spec.bulb is not None:
        hull = add_bulb(hull, spec.bulb, T)
    cp = spec.cp if spec.cp is not None else base.cp
    lcb = spec.lcb if spec.lcb is not None else base.lcb / parent.length * spec.length
    hull = vary_form(hull, cp=cp, lcb=lcb, draught=T)
    hull.name = spec.name
    hull.metadata.update(generator="striptheory.geometry.parent_variation.generate_hull", parent=parent.name)
    return hull, steps
