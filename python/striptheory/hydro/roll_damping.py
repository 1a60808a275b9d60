"""Viscous roll damping by Ikeda's component method, and its equivalent linearisation.

The potential-flow (wave) roll damping of a ship is small near roll resonance; the rest comes from
viscous effects that strip theory cannot compute. Ikeda's method (Ikeda, Himeno & Tanaka 1978, as
collected by Himeno 1981, University of Michigan report 239) adds empirical components:

- friction (Kato's skin-friction formula, with Ikeda's forward-speed correction),
- eddy making of the naked hull (per section, from its Lewis form, with Ikeda's speed reduction),
- hull lift at forward speed,
- bilge keels (normal force on the keels and the pressure they induce on the hull),
- and optionally the wave component, which the strip solver computes itself and the caller passes in.

Each component is a linear coefficient (moment = B1 * roll_rate) or a quadratic one
(moment = B2 * roll_rate * |roll_rate|); a quadratic term is replaced by the linear coefficient that
dissipates the same energy per cycle at roll amplitude phi_a and frequency omega,
B_eq = B1 + 8/(3 pi) omega phi_a B2. Every result is an equivalent linear coefficient in N m s,
about the roll axis through the centre of gravity.

Conventions of the formulas (docs/roll-damping.md states them with the equations):
OG is the height of the waterline above G, i.e. the depth of G below the calm waterline, positive
downward (OG = draught - KG; usually negative because G lies above the waterline). Roll amplitude in
radians, frequency in rad/s, speed in m/s, lengths in m, rho in kg/m^3, nu in m^2/s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from striptheory.errors import GeometryError, InputError, NumericalError, check_positive
from striptheory.geometry.curves import gauss_legendre

__all__ = [
    "RollDamping",
    "equivalent_linear",
    "ikeda_damping_function",
    "ikeda_roll_damping",
    "iterate_roll_amplitude",
    "lewis_coefficients",
    "lewis_girth",
    "bilge_radius",
    "nondimensional_roll_damping",
]

# Points of the Gauss-Legendre rule for the girth of a Lewis section (smooth integrand).
_GIRTH_POINTS = 48
# Points along a bilge keel for the integral of its sectional damping.
_KEEL_POINTS = 101


def equivalent_linear(b1, b2, omega, amplitude):
    """Linear roll damping (N m s) that dissipates per cycle what B1 + B2 |roll_rate| does.

    For roll phi = phi_a sin(omega t) the moment B1 phi' + B2 phi'|phi'| does the work of a linear
    damper B1 + 8/(3 pi) omega phi_a B2 over one cycle (equivalent linearisation).

    Parameters broadcast: b1 in N m s, b2 in N m s^2, omega in rad/s, amplitude in rad.
    """
    b1 = np.asarray(b1, dtype=float)
    b2 = np.asarray(b2, dtype=float)
    omega = np.asarray(omega, dtype=float)
    amplitude = np.asarray(amplitude, dtype=float)
    return b1 + 8.0 / (3.0 * np.pi) * omega * amplitude * b2


def nondimensional_roll_damping(b44, *, volume, beam, rho=1025.0, g=9.81):
    """Ikeda's nondimensional roll damping B44_hat = B44 / (rho V B^2) * sqrt(B / (2 g)).

    b44 in N m s, volume V (displaced volume) in m^3, beam B in m.
    """
    return np.asarray(b44, dtype=float) / (rho * volume * beam**2) * np.sqrt(beam / (2.0 * g))


@dataclass(frozen=True)
class RollDamping:
    """Equivalent linear roll damping components, N m s, about the roll axis through G.

    Every array has the broadcast shape of (omega, speed, roll_amplitude) given to
    `ikeda_roll_damping`. `wave` is the caller's wave damping (zero when none was given).
    """

    friction: np.ndarray
    eddy: np.ndarray
    lift: np.ndarray
    bilge_keel_normal: np.ndarray
    bilge_keel_hull_pressure: np.ndarray
    wave: np.ndarray
    volume: float
    beam: float
    rho: float

    @property
    def bilge_keel(self) -> np.ndarray:
        """Both parts of the bilge-keel damping, N m s."""
        return self.bilge_keel_normal + self.bilge_keel_hull_pressure

    @property
    def total(self) -> np.ndarray:
        """Sum of all components including the caller's wave damping, N m s."""
        return self.friction + self.eddy + self.lift + self.bilge_keel + self.wave

    def nondimensional(self, g: float = 9.81) -> dict[str, np.ndarray]:
        """Each component (and the total) as B44_hat = B44/(rho V B^2) sqrt(B/(2g))."""
        names = ("friction", "eddy", "lift", "bilge_keel_normal", "bilge_keel_hull_pressure",
                 "bilge_keel", "wave", "total")
        return {
            name: nondimensional_roll_damping(getattr(self, name), volume=self.volume,
                                              beam=self.beam, rho=self.rho, g=g)
            for name in names
        }


# ----------------------------------------------------------------------------------- sections


def lewis_coefficients(half_beam_to_draught, area_coefficient):
    """Lewis-form coefficients (a1, a3) of sections with H0 = B/(2d) and sigma = A/(B d).

    Mapping (Ikeda's form): y = M((1+a1) sin t - a3 sin 3t), z = -M((1-a1) cos t + a3 cos 3t),
    t from 0 (keel) to pi/2 (waterline), so B/2 = M(1+a1+a3) and d = M(1-a1+a3). Sections fuller
    than the Lewis family allows (9 - 2 C1 < 0) are given the fullest Lewis form of their H0.
    """
    h0 = np.asarray(half_beam_to_draught, dtype=float)
    sigma = np.asarray(area_coefficient, dtype=float)
    k = (h0 - 1.0) / (h0 + 1.0)
    c1 = (3.0 + 4.0 * sigma / np.pi) + (1.0 - 4.0 * sigma / np.pi) * k**2
    a3 = (-c1 + 3.0 + np.sqrt(np.clip(9.0 - 2.0 * c1, 0.0, None))) / c1
    a1 = k * (1.0 + a3)
    return a1, a3


def lewis_girth(beam, draught, area):
    """Wetted girth (both sides, keel to waterline) of the Lewis form of each section, m."""
    beam = np.asarray(beam, dtype=float)
    draught = np.asarray(draught, dtype=float)
    area = np.asarray(area, dtype=float)
    wet = (beam > 0) & (draught > 0) & (area > 0)
    safe_d = np.where(wet, draught, 1.0)
    safe_b = np.where(wet, beam, 1.0)
    h0 = safe_b / (2.0 * safe_d)
    a1, a3 = lewis_coefficients(h0, np.where(wet, area, 1.0) / (safe_b * safe_d))
    scale = safe_b / (2.0 * (1.0 + a1 + a3))
    nodes, weights = gauss_legendre(_GIRTH_POINTS)
    t = (nodes + 1.0) * np.pi / 4.0  # [-1, 1] -> [0, pi/2]
    w = weights * np.pi / 4.0
    a1_, a3_ = a1[..., None], a3[..., None]
    dy = (1.0 + a1_) * np.cos(t) - 3.0 * a3_ * np.cos(3.0 * t)
    dz = (1.0 - a1_) * np.sin(t) + 3.0 * a3_ * np.sin(3.0 * t)
    half = scale * np.sum(w * np.hypot(dy, dz), axis=-1)
    return np.where(wet, 2.0 * half, 0.0)


def bilge_radius(beam, draught, area):
    """Ikeda's bilge radius of a round-bilge section from its area coefficient, m.

    A rectangle with two quarter-circle bilges of radius R has B d (1 - sigma) = 2 R^2 (1 - pi/4),
    i.e. R = 2 d sqrt(H0 (sigma - 1) / (pi - 4)); R is limited to min(d, B/2).
    """
    beam = np.asarray(beam, dtype=float)
    draught = np.asarray(draught, dtype=float)
    area = np.asarray(area, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        sigma = area / (beam * draught)
        radius = np.sqrt(np.clip(2.0 * beam * draught * (1.0 - sigma) / (4.0 - np.pi), 0.0, None))
    radius = np.minimum(radius, np.minimum(draught, beam / 2.0))
    return np.where((beam > 0) & (draught > 0), radius, 0.0)


@dataclass(frozen=True)
class _SectionTable:
    """Per-station geometry used by the components (1-D arrays over stations, sorted by x)."""

    x: np.ndarray
    beam: np.ndarray
    draught: np.ndarray
    area: np.ndarray      #: area used by the correlations, at most 0.999 beam * draught
    wet: np.ndarray
    volume: float         #: displaced volume from the true areas, m^3


def _read_stations(stations) -> _SectionTable:
    try:
        items = list(stations)
    except TypeError as exc:
        raise InputError(f"stations: expected a sequence of stations, got {type(stations).__name__}") from exc
    if len(items) < 2:
        raise InputError(f"stations: expected at least 2 stations, got {len(items)}")
    rows = []
    for index, station in enumerate(items):
        values = []
        for name in ("x", "beam", "draught", "area"):
            try:
                value = float(getattr(station, name))
            except (AttributeError, TypeError, ValueError) as exc:
                raise InputError(f"station {index}: attribute {name!r} missing or not a number "
                                 f"(expected x, beam, draught, area in m / m^2)") from exc
            if not np.isfinite(value):
                raise GeometryError(f"station {index}: {name} = {value}, expected a finite number")
            values.append(value)
        x, beam, draught, area = values
        for name, value in (("beam", beam), ("draught", draught), ("area", area)):
            if value < 0:
                raise GeometryError(f"station {index} (x = {x} m): {name} = {value}, expected >= 0")
        if area > 0 and (beam == 0 or draught == 0):
            raise GeometryError(f"station {index} (x = {x} m): area {area} m^2 with beam {beam} m "
                                f"and draught {draught} m; expected both > 0 where area > 0")
        rows.append(values)
    table = np.array(rows)
    order = np.argsort(table[:, 0], kind="stable")
    table = table[order]
    if np.any(np.diff(table[:, 0]) <= 0):
        raise GeometryError("stations: two stations share the same x; expected distinct x positions")
    x, beam, draught, area = table.T
    wet = (beam > 0) & (draught > 0) & (area > 0)
    # A bulb can hold more area than waterline beam x draught; Ikeda's correlations and the Lewis
    # family end at sigma = 1, so such a section is taken as the fullest Lewis form (sigma 0.999)
    # in every component (its true area still counts in the displaced volume).
    lewis_area = np.minimum(area, 0.999 * beam * draught)
    return _SectionTable(x=x, beam=beam, draught=draught, area=lewis_area, wet=wet, volume=float(np.trapezoid(area, x)))



# ----------------------------------------------------------------------------------- components


def _friction(*, length, block_coefficient, og, wetted_surface, omega, speed, amplitude,
              rho, nu, regime):
    """Kato's frictional damping with Ikeda's speed factor, N m s."""
    radius = ((0.887 + 0.145 * block_coefficient) * wetted_surface / length - 2.0 * og) / np.pi
    # Kato's laminar flat-plate law written as an equivalent linear coefficient: independent of
    # the amplitude (the skin-friction coefficient falls as 1/amplitude).
    b_zero_speed = 0.787 * rho * wetted_surface * radius**2 * np.sqrt(omega * nu)
    if regime == "turbulent":
        # Kato's turbulent-boundary-layer correction at full-scale Reynolds numbers; equal to
        # C_f = 1.328 Re^-1/2 + 0.014 Re^-0.114 with Re = 0.512 (r_f phi_a)^2 omega / nu.
        reynolds = radius**2 * amplitude**2 * omega / nu
        b_zero_speed = b_zero_speed * (1.0 + 0.00814 * reynolds**0.386)
    return b_zero_speed * (1.0 + 4.1 * speed / (omega * length))


def _eddy_quadratic_per_length(table, og):
    """Ikeda's zero-speed eddy-making coefficient per unit length, N m s^2 / m, at each station.

    Moment per unit length = 1/2 rho d^4 C_R phi' |phi'|, C_R from the section's Lewis form.
    """
    wet = table.wet
    d = np.where(wet, table.draught, 1.0)
    b = np.where(wet, table.beam, 1.0)
    sigma = np.where(wet, table.area, 1.0) / (b * d)  # at most 0.999 (see _read_stations)
    h0 = b / (2.0 * d)
    og_d = og / d
    # G below the keel of a shallow end section: the formula is undefined; such sections
    # shed no eddies about G by this model and are left out.
    valid = wet & (og_d < 1.0)
    og_d = np.where(valid, og_d, 0.0)

    # Roll about G is treated as roll about the waterline of the section extended with vertical
    # sides from the waterline to G (draught d - OG, area coefficient sigma_g): its Lewis form
    # gives the distance r_max from G and the velocity factor of the largest hull speed.
    h0_g = h0 / (1.0 - og_d)
    sigma_g = np.minimum((sigma - og_d) / (1.0 - og_d), 0.999)
    a1, a3 = lewis_coefficients(h0_g, sigma_g)
    scale = b / (2.0 * (1.0 + a1 + a3))
    radius = bilge_radius(b, d, sigma * b * d)

    f1 = 0.5 * (1.0 + np.tanh(20.0 * sigma - 14.0))
    f2 = 0.5 * (1.0 - np.cos(np.pi * sigma)) - 1.5 * (1.0 - np.exp(-5.0 * (1.0 - sigma))) * np.sin(np.pi * sigma) ** 2
    f3 = 1.0 + 4.0 * np.exp(-1.65e5 * (1.0 - sigma) ** 2)

    def distance(psi):
        return scale * np.hypot((1.0 + a1) * np.sin(psi) - a3 * np.sin(3.0 * psi),
                                (1.0 - a1) * np.cos(psi) + a3 * np.cos(3.0 * psi))

    # Candidate points of largest distance from G: the keel (psi = 0) and the interior stationary
    # point cos 2 psi = a1 (1 + a3) / (4 a3), where it exists.
    with np.errstate(divide="ignore", invalid="ignore"):
        cos2 = a1 * (1.0 + a3) / (4.0 * a3)
    has_interior = np.isfinite(cos2) & (np.abs(cos2) <= 1.0)
    psi2 = 0.5 * np.arccos(np.where(has_interior, cos2, 1.0))
    r1, r2 = distance(0.0), distance(psi2)
    use2 = has_interior & (r2 > r1)
    psi = np.where(use2, psi2, 0.0)
    r_max = np.where(use2, r2, r1)

    h_map = (1.0 + a1**2 + 9.0 * a3**2 + 2.0 * a1 * (1.0 - 3.0 * a3) * np.cos(2.0 * psi)
             - 6.0 * a3 * np.cos(4.0 * psi))
    coef_a = (-2.0 * a3 * np.cos(5.0 * psi) + a1 * (1.0 - a3) * np.cos(3.0 * psi)
              + ((6.0 - 3.0 * a1) * a3**2 + (a1**2 - 3.0 * a1) * a3 + a1**2) * np.cos(psi))
    coef_b = (-2.0 * a3 * np.sin(5.0 * psi) + a1 * (1.0 - a3) * np.sin(3.0 * psi)
              + ((6.0 + 3.0 * a1) * a3**2 + (3.0 * a1 + a1**2) * a3 + a1**2) * np.sin(psi))
    with np.errstate(invalid="ignore"):
        gamma = (np.sqrt(np.pi) * f3 * (r_max + 2.0 * scale / h_map * np.hypot(coef_a, coef_b))
                 / (2.0 * d * (1.0 - og_d) * np.sqrt(h0_g * sigma_g)))
    pressure = 0.5 * (0.87 * np.exp(-gamma) - 4.0 * np.exp(-0.187 * gamma) + 3.0)
    rr = f1 * radius / d
    c_r = (r_max / d) ** 2 * pressure * ((1.0 - rr) * (1.0 - og_d - rr) + f2 * (h0 - rr) ** 2)
    c_r = np.where(valid & np.isfinite(c_r), np.maximum(c_r, 0.0), 0.0)
    return 0.5 * d**4 * c_r  # times rho outside


def _eddy_speed_factor(omega, speed, length):
    """Ikeda's reduction of eddy damping with forward speed, K = omega L / U."""
    moving = speed > 0
    k = omega * length / np.where(moving, speed, 1.0)
    q = (0.04 * k) ** 2
    return np.where(moving, q / (1.0 + q), 1.0)


def _lift(*, length, beam, draught, midship_coefficient, og, speed, rho):
    """Ikeda's hull-lift damping at forward speed, N m s (zero at U = 0, linear in U)."""
    cm = midship_coefficient
    kappa = 0.0 if cm <= 0.92 else (0.1 if cm <= 0.97 else 0.3)
    k_n = 2.0 * np.pi * draught / length + kappa * (4.1 * beam / length - 0.045)
    l_0, l_r = 0.3 * draught, 0.5 * draught
    arm = l_0 * l_r * (1.0 - 1.4 * og / l_r + 0.7 * og**2 / (l_0 * l_r))
    return 0.5 * rho * length * draught * speed * k_n * arm


def _bilge_keel_per_length(*, beam, draught, area, og, breadth, omega, amplitude, rho):
    """Ikeda's bilge-keel damping of one pair of keels per unit keel length, N m s / m.

    Arrays broadcast; stations along the last axis. Returns (normal force part, hull pressure part).
    """
    sigma = np.minimum(area / (beam * draught), 0.999)
    h0 = beam / (2.0 * draught)
    radius = bilge_radius(beam, draught, area)
    m1 = radius / draught
    og_d = og / draught
    # Distance from G to the keel root at the 45-degree point of the bilge circle.
    r = draught * np.hypot(h0 - 0.293 * m1, 1.0 - og_d - 0.293 * m1)
    f = 1.0 + 0.3 * np.exp(-160.0 * (1.0 - sigma))
    # C_D = 22.5 b / (pi r phi_a f) + 2.40 carries a 1/phi_a term; it is multiplied out so that
    # the damping stays finite (its linear part) as the amplitude goes to zero.
    drag_times_amplitude = 22.5 * breadth / (np.pi * r * f) + 2.40 * amplitude
    normal = 8.0 / (3.0 * np.pi) * rho * r**3 * breadth * omega * f**2 * drag_times_amplitude

    m2 = og_d
    m3 = 1.0 - m1 - m2
    m4 = h0 - m1
    denominator = (h0 - 0.215 * m1) * (1.0 - 0.215 * m1)
    m5 = (0.414 * h0 + 0.0651 * m1**2 - (0.382 * h0 + 0.0106) * m1) / denominator
    m6 = (0.414 * h0 + 0.0651 * m1**2 - (0.382 + 0.0106 * h0) * m1) / denominator
    s0 = 0.3 * np.pi * f * r * amplitude + 1.95 * breadth  # length of the low-pressure region
    beyond_bilge = s0 > 0.25 * np.pi * radius
    m7 = np.where(beyond_bilge, s0 / draught - 0.25 * np.pi * m1, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        on_bilge = m7 + 1.414 * m1 * (1.0 - np.cos(s0 / np.where(radius > 0, radius, 1.0)))
    m8 = np.where(beyond_bilge, m7 + 0.414 * m1, on_bilge)
    coef_a = (m3 + m4) * m8 - m7**2
    coef_b = (m4**3 / (3.0 * (h0 - 0.215 * m1)) + (1.0 - m1) ** 2 * (2.0 * m3 - m2) / (6.0 * (1.0 - 0.215 * m1))
              + m1 * (m3 * m5 + m4 * m6))
    cp_plus = 1.2
    cp_minus_times_amplitude = -22.5 * breadth / (np.pi * r * f) - 1.2 * amplitude
    integral_times_amplitude = -coef_a * cp_minus_times_amplitude + coef_b * cp_plus * amplitude
    hull = 4.0 / (3.0 * np.pi) * rho * r**2 * draught**2 * omega * f**2 * integral_times_amplitude
    return normal, hull


def _read_bilge_keels(bilge_keels):
    if bilge_keels is None:
        return []
    keels = []
    for index, keel in enumerate(bilge_keels):
        if not isinstance(keel, dict):
            raise InputError(f"bilge_keels[{index}]: expected a dict with breadth, x_start, x_end")
        breadth = keel.get("breadth", keel.get("height"))
        if breadth is None or "x_start" not in keel or "x_end" not in keel:
            raise InputError(f"bilge_keels[{index}]: expected keys 'breadth' (or 'height'), "
                             f"'x_start', 'x_end' (m), got {sorted(keel)}")
        breadth = check_positive(f"bilge_keels[{index}].breadth", breadth)
        x_start, x_end = float(keel["x_start"]), float(keel["x_end"])
        if not (np.isfinite(x_start) and np.isfinite(x_end) and x_end > x_start):
            raise InputError(f"bilge_keels[{index}]: x_start = {x_start}, x_end = {x_end} m, "
                             f"expected finite x_start < x_end")
        if "length" in keel:
            stated = float(keel["length"])
            if not np.isclose(stated, x_end - x_start, rtol=1e-3, atol=1e-6):
                raise InputError(f"bilge_keels[{index}]: length = {stated} m but x_end - x_start = "
                                 f"{x_end - x_start} m; expected them to agree")
        keels.append((breadth, x_start, x_end))
    return keels


def _bilge_keels(table, keels, *, og, omega, amplitude, rho):
    """Normal-force and hull-pressure damping of all keel pairs, integrated along each keel."""
    shape = np.broadcast(omega, amplitude).shape
    normal_total = np.zeros(shape)
    hull_total = np.zeros(shape)
    for index, (breadth, x_start, x_end) in enumerate(keels):
        if x_start < table.x[0] - 1e-9 or x_end > table.x[-1] + 1e-9:
            raise InputError(f"bilge_keels[{index}]: x from {x_start} to {x_end} m lies outside the "
                             f"stations (x from {table.x[0]} to {table.x[-1]} m)")
        x = np.linspace(x_start, x_end, _KEEL_POINTS)
        beam = np.interp(x, table.x, table.beam)
        draught = np.interp(x, table.x, table.draught)
        area = np.interp(x, table.x, table.area)
        if np.any((beam <= 0) | (draught <= 0) | (area <= 0)):
            raise InputError(f"bilge_keels[{index}]: part of the keel (x from {x_start} to {x_end} m) "
                             f"lies where the hull has no wetted section")
        normal, hull = _bilge_keel_per_length(
            beam=beam, draught=draught, area=area, og=og, breadth=breadth,
            omega=omega[..., None], amplitude=amplitude[..., None], rho=rho)
        normal_total = normal_total + np.trapezoid(normal, x, axis=-1)
        hull_total = hull_total + np.trapezoid(hull, x, axis=-1)
    return normal_total, hull_total


# ----------------------------------------------------------------------------------- the method


def ikeda_roll_damping(stations, *, length, beam, draught, block_coefficient, kg, omega, speed,
                       roll_amplitude, rho=1025.0, kinematic_viscosity=1.19e-6, bilge_keels=None,
                       wave=None, wetted_surface=None, midship_coefficient=None,
                       friction_regime="turbulent") -> RollDamping:
    """Ikeda's viscous roll damping of a round-bilge monohull, as equivalent linear coefficients.

    Parameters
    ----------
    stations : sequence of objects with attributes ``x`` (m, from the AP forward), ``beam``
        (waterline breadth, m), ``draught`` (m) and ``area`` (m^2) of the underwater sections.
    length, beam, draught : ship length between perpendiculars, beam and mean draught, m.
    block_coefficient : C_B (used by Ikeda's frictional radius).
    kg : height of the centre of gravity (the roll axis) above the base line, m.
    omega : roll (encounter) frequency, rad/s, > 0. ``speed`` (m/s, >= 0) and ``roll_amplitude``
        (rad, >= 0; at 0 the amplitude-independent parts remain) broadcast against it.
    rho, kinematic_viscosity : water density kg/m^3 and kinematic viscosity m^2/s.
    bilge_keels : None or a list of dicts, one per pair of keels (port and starboard), with
        ``breadth`` (or ``height``, m), ``x_start`` and ``x_end`` (m); an optional ``length`` (m) must
        agree with x_end - x_start.
    wave : optional wave (potential) roll damping, N m s, broadcastable; it is only added to the
        total.
    wetted_surface : m^2; default the integral of the Lewis-form girths over the stations.
    midship_coefficient : C_M for the lift component; default the fullest station area
        coefficient within the middle fifth of the length.
    friction_regime : "turbulent" (Kato's full-scale formula, default) or "laminar" (model scale).

    Returns
    -------
    RollDamping with arrays of the broadcast shape of (omega, speed, roll_amplitude), N m s.
    """
    table = _read_stations(stations)
    length = check_positive("length", length)
    beam = check_positive("beam", beam)
    draught = check_positive("draught", draught)
    block_coefficient = check_positive("block_coefficient", block_coefficient)
    rho = check_positive("rho", rho)
    nu = check_positive("kinematic_viscosity", kinematic_viscosity)
    kg = float(kg)
    if not np.isfinite(kg) or kg < 0:
        raise InputError(f"kg = {kg} m, expected the height of G above the base line (>= 0)")
    if friction_regime not in ("turbulent", "laminar"):
        raise InputError(f"friction_regime = {friction_regime!r}, expected 'turbulent' or 'laminar'")
    omega, speed, amplitude = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                                    for v in (omega, speed, roll_amplitude)))
    if np.any(~np.isfinite(omega) | (omega <= 0)):
        raise InputError(f"omega: expected finite frequencies > 0 rad/s, got min {np.min(omega)}")
    if np.any(~np.isfinite(speed) | (speed < 0)):
        raise InputError(f"speed: expected finite speeds >= 0 m/s, got min {np.min(speed)}")
    if np.any(~np.isfinite(amplitude) | (amplitude < 0)):
        raise InputError(f"roll_amplitude: expected finite amplitudes >= 0 rad, got min {np.min(amplitude)}")
    keels = _read_bilge_keels(bilge_keels)

    og = draught - kg  # depth of G below the waterline, positive downward
    if wetted_surface is None:
        wetted_surface = float(np.trapezoid(lewis_girth(table.beam, table.draught, table.area), table.x))
    wetted_surface = check_positive("wetted_surface", wetted_surface)
    if midship_coefficient is None:
        middle = table.wet & (np.abs(table.x - table.x.min() - 0.5 * length) <= 0.1 * length)
        if not np.any(middle):
            middle = table.wet
        midship_coefficient = float(np.max(table.area[middle] / (table.beam[middle] * table.draught[middle])))
    midship_coefficient = check_positive("midship_coefficient", midship_coefficient)

    friction = _friction(length=length, block_coefficient=block_coefficient, og=og,
                         wetted_surface=wetted_surface, omega=omega, speed=speed,
                         amplitude=amplitude, rho=rho, nu=nu, regime=friction_regime)
    eddy_quadratic = rho * np.trapezoid(_eddy_quadratic_per_length(table, og), table.x)
    eddy = equivalent_linear(0.0, eddy_quadratic, omega, amplitude) * _eddy_speed_factor(omega, speed, length)
    lift = _lift(length=length, beam=beam, draught=draught, midship_coefficient=midship_coefficient,
                 og=og, speed=speed, rho=rho)
    keel_normal, keel_hull = _bilge_keels(table, keels, og=og, omega=omega, amplitude=amplitude, rho=rho)
    wave_damping = np.zeros(omega.shape) if wave is None else np.broadcast_to(
        np.asarray(wave, dtype=float), omega.shape).copy()

    volume = table.volume
    result = RollDamping(friction=np.asarray(friction), eddy=np.asarray(eddy), lift=np.asarray(lift),
                         bilge_keel_normal=np.broadcast_to(keel_normal, omega.shape).copy(),
                         bilge_keel_hull_pressure=np.broadcast_to(keel_hull, omega.shape).copy(),
                         wave=wave_damping, volume=volume, beam=beam, rho=rho)
    if not np.all(np.isfinite(result.total)):
        raise NumericalError("ikeda_roll_damping: a component is not finite for valid input "
                             f"(friction {np.nanmax(result.friction)}, eddy {np.nanmax(result.eddy)}, "
                             f"bilge keel {np.nanmax(result.bilge_keel)} N m s)")
    return result


def ikeda_damping_function(stations, **ship) -> Callable[..., np.ndarray]:
    """A callable ``(omega_e, speed, roll_amplitude) -> B44`` (N m s) of Ikeda's viscous damping.

    ``ship`` holds the keyword arguments of `ikeda_roll_damping` other than omega, speed and
    roll_amplitude (length, beam, draught, block_coefficient, kg, bilge_keels, ...). The wave
    damping is left out: the equations of motion already hold it. The sign of omega_e is ignored
    (damping depends on the rate of roll, not on the direction of encounter).
    """
    for name in ("omega", "speed", "roll_amplitude", "wave"):
        if name in ship:
            raise InputError(f"ikeda_damping_function: {name!r} is an argument of the returned callable "
                             "(or, for wave, belongs to the strip solver), not of the ship")

    def damping(omega_e, speed, roll_amplitude):
        result = ikeda_roll_damping(stations, omega=np.abs(np.asarray(omega_e, dtype=float)),
                                    speed=speed, roll_amplitude=roll_amplitude, **ship)
        return result.total

    return damping


def iterate_roll_amplitude(response_fn: Callable[[np.ndarray], np.ndarray],
                           damping_fn: Callable[[np.ndarray], np.ndarray],
                           initial_amplitude, *, relaxation: float = 0.5, rtol: float = 1e-6,
                           max_iterations: int = 200):
    """Find the roll amplitude consistent with the amplitude-dependent damping.

    Fixed point of amplitude = response_fn(damping_fn(amplitude)), under-relaxed:
    damping_fn maps roll amplitude (rad) to an equivalent linear damping (N m s), response_fn maps
    that damping to the roll amplitude it produces (rad). Arrays are iterated elementwise.

    Returns (amplitude, damping). Raises NumericalError if it does not converge.
    """
    if not 0 < relaxation <= 1:
        raise InputError(f"relaxation = {relaxation}, expected 0 < relaxation <= 1")
    amplitude = np.asarray(initial_amplitude, dtype=float)
    if np.any(~np.isfinite(amplitude) | (amplitude <= 0)):
        raise InputError("initial_amplitude: expected finite amplitudes > 0 rad")
    for _ in range(max_iterations):
        damping = damping_fn(amplitude)
        new = np.asarray(response_fn(damping), dtype=float)
        if not np.all(np.isfinite(new)):
            raise NumericalError("iterate_roll_amplitude: response_fn returned a non-finite amplitude")
        if np.all(np.abs(new - amplitude) <= rtol * np.maximum(np.abs(new), 1e-12)):
            return new, damping_fn(new)
        amplitude = amplitude + relaxation * (new - amplitude)
    raise NumericalError(f"iterate_roll_amplitude: no convergence in {max_iterations} iterations "
                         f"(last change {np.max(np.abs(new - amplitude))} rad)")
