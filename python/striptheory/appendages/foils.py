"""Hydrofoil theory for fins: steady 3-D lift slopes (lifting line; Whicker & Fehlner for low aspect
ratio, seed 002 eq. 2), hull-fin interference K_W(B), K_B(W) from slender-body theory (seed 002
section 3.4; NACA 1307), the unsteady factors (a mean reduction, Theodorsen, Sears) and the flat
plate's added mass. Pure functions of non-dimensional arguments (angles in rad), vectorised.
"""

from __future__ import annotations

import numpy as np

from striptheory.errors import InputError

DEFAULT_UNSTEADY_FACTOR = 0.85  # Lewis & Jacobs mean reduction factor used by seed 000
UNSTEADY_NAMES = ("theodorsen", "sears")
LIFT_SLOPE_METHODS = ("lifting_line", "whicker_fehlner")


# --------------------------------------------------------------------------------------------
# Lift slope, interference, unsteady factors (pure functions of non-dimensional arguments)
# --------------------------------------------------------------------------------------------


def lifting_line_slope(aspect_ratio, section_slope=2.0 * np.pi):
    """Prandtl lifting-line lift slope ``a0 Ae / (Ae + a0/pi)`` per radian.

    ``aspect_ratio`` is the effective aspect ratio Ae (for a fin on a hull, twice the geometric
    span/chord because the hull acts as a reflection plane, seed 000 eq. 3); ``section_slope`` the
    2-D slope a0 (2 pi for thin sections, giving ``2 pi Ae / (Ae + 2)``).
    """
    ae = np.asarray(aspect_ratio, dtype=float)
    return section_slope * ae / (ae + section_slope / np.pi)


def whicker_fehlner_slope(aspect_ratio, sweep=0.0):
    """Whicker & Fehlner low-aspect-ratio lift slope per radian (seed 002 eq. 2, DTMB report 933).

    ``1.8 pi Ae / (1.8 + cos(sweep) sqrt(Ae^2 / cos^4(sweep) + 4))``; ``sweep`` of the quarter-chord
    line in radians (0 gives the seed 002 form ``1.8 pi Ae / (1.8 + sqrt(Ae^2 + 4))``).
    """
    ae = np.asarray(aspect_ratio, dtype=float)
    cos_sweep = np.cos(sweep)
    return 1.8 * np.pi * ae / (1.8 + cos_sweep * np.sqrt(ae**2 / cos_sweep**4 + 4.0))


def _slender_body_bracket(tau):
    # (1 + tau^4) [1/2 arctan(1/2 (1/tau - tau)) + pi/4] - tau^2 [(1/tau - tau) + 2 arctan tau],
    # written with arctan2 and tau (1 - tau^2) so tau = 0 is exact.
    tau = np.asarray(tau, dtype=float)
    half_angle = 0.5 * np.arctan2(1.0 - tau**2, 2.0 * tau)
    return (1.0 + tau**4) * (half_angle + np.pi / 4.0) - (tau * (1.0 - tau**2) + 2.0 * tau**2 * np.arctan(tau))


def interference_factors(radius_ratio):
    """Slender-body hull-fin interference factors ``(K_W(B), K_B(W))`` (Pitts, Nielsen & Kaattari,
    NACA report 1307; seed 002 section 3.4) as functions of ``tau = r / r_tip``: r the body radius at
    the fin root, r_tip the distance from the body axis to the fin tip, 0 <= tau < 1.

    ``K_W(B)`` is the lift on the fin in presence of the body over the lift of the fin alone,
    ``K_B(W)`` the lift carried over to the body; K_W(B) -> 1, K_B(W) -> 0 for a vanishing body.
    """
    tau = np.asarray(radius_ratio, dtype=float)
    if np.any(~np.isfinite(tau)) or np.any(tau < 0.0) or np.any(tau >= 1.0):
        raise InputError(f"interference radius ratio r/r_tip = {tau!r}: expected 0 <= r/r_tip < 1")
    bracket = _slender_body_bracket(tau)
    k_wb = (2.0 / np.pi) * bracket / (1.0 - tau) ** 2
    k_bw = ((1.0 - tau**2) ** 2 - (2.0 / np.pi) * bracket) / (1.0 - tau) ** 2
    return k_wb, k_bw


def seed002_effective_aspect_ratio(hull_radius, tip_radius, mean_chord):
    """Effective aspect ratio of a fin on a circular body (seed 002): the distance between the fin
    tip and its image in the circle of the body radius, over the mean chord:
    ``(r_tip - r^2 / r_tip) / c``."""
    return (tip_radius - hull_radius**2 / tip_radius) / mean_chord


def theodorsen(reduced_frequency):
    """Theodorsen's function C(k) for the time factor e^{+i omega t}, k = omega c / (2 U).

    ``C = H1(k) / (H1(k) + i H0(k))`` with Hankel functions of the second kind; C(0) = 1,
    C(inf) = 1/2; C(-k) = conj(C(k)) for negative encounter frequencies.
    """
    from scipy import special  # here, not at import: scipy.special takes a third of a second to load

    k = np.asarray(reduced_frequency, dtype=float)
    ka = np.abs(k)
    out = np.ones(ka.shape, dtype=complex)
    nonzero = ka > 0.0
    kk = ka[nonzero]
    h1 = special.hankel2(1, kk)
    h0 = special.hankel2(0, kk)
    out[nonzero] = h1 / (h1 + 1j * h0)
    return np.where(k < 0.0, np.conj(out), out)


def sears(reduced_frequency):
    """Sears' function S(k) for a sinusoidal gust, time factor e^{+i omega t}, referred to the
    mid-chord: ``S = (J0(k) - i J1(k)) C(k) + i J1(k)``; S(0) = 1, |S| -> 1/sqrt(2 pi k)."""
    from scipy import special

    k = np.asarray(reduced_frequency, dtype=float)
    ka = np.abs(k)
    c = theodorsen(ka)
    out = (special.j0(ka) - 1j * special.j1(ka)) * c + 1j * special.j1(ka)
    return np.where(k < 0.0, np.conj(out), out)


def unsteady_factor(kind, reduced_frequency):
    """The factor F on the lift slope: a number (frequency independent, default 0.85 of seed 000),
    "theodorsen" (C(k)) or "sears" (S(k)); returns a complex array shaped like the frequency."""
    k = np.asarray(reduced_frequency, dtype=float)
    if isinstance(kind, str):
        if kind == "theodorsen":
            return theodorsen(k)
        if kind == "sears":
            return sears(k)
        raise InputError(f"unsteady = {kind!r}: expected a number or one of {UNSTEADY_NAMES}")
    return np.full(k.shape, complex(kind))


def flat_plate_added_mass(chord, span, rho):
    """Added mass of a flat plate in translation normal to itself, kg: ``rho pi c^2 s / 4``
    (strip-wise 2-D value rho pi (c/2)^2 times the span; seed 000 eq. 4)."""
    return rho * np.pi * chord**2 * span / 4.0
