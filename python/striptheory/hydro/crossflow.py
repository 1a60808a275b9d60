"""Viscous cross-flow drag of pods, struts and hulls, equivalently linearised (THEORY.md section 8).

A strip of length dx with a projected breadth D_v in plan (a pod's diameter) feels the vertical
cross-flow drag f = 1/2 rho C_D,v D_v |v| v dx against its vertical velocity v; one with a projected
height D_h (a strut's immersed depth) feels 1/2 rho C_D,h D_h |w| w dx against its lateral velocity w.
In regular waves of amplitude zeta_a the quadratic drag is replaced by the linear damping that
dissipates the same energy per cycle, 8/(3 pi) 1/2 rho C_D D omega_e |v_a| (v_a the velocity
amplitude), iterated on the response as the roll damping is (hydro.motions).

The velocities are the body's (the incident wave's orbital velocity is not subtracted: this is the
damping the issue's strip theory needs, not a Morison excitation). Vertical: eta3 - x eta5 + y eta4,
lateral: eta2 + x eta6 - z eta4 (THEORY.md section 1) at each contour's centre (y, z) in the
motion frame, so the pods of a SWATH give heave, pitch and roll damping, its struts sway, roll and
yaw damping. Both sides of a demihull contour are separate strips.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from striptheory.errors import InputError


@dataclass(frozen=True)
class DragStrips:
    """Strips in the motion frame: x, y, z of each contour's centre (m), the integration weight along
    x (m), the projected breadth in plan (m) and the projected height (m)."""

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    weight: np.ndarray
    breadth: np.ndarray
    height: np.ndarray

    def shapes(self):
        """(n, 6) generalised-force shapes of a unit vertical and a unit lateral force."""
        n = len(self.x)
        vertical = np.zeros((n, 6))
        vertical[:, 2], vertical[:, 3], vertical[:, 4] = 1.0, self.y, -self.x
        lateral = np.zeros((n, 6))
        lateral[:, 1], lateral[:, 3], lateral[:, 5] = 1.0, -self.z, self.x
        return vertical, lateral


def drag_strips(stations, x, weights) -> DragStrips:
    """Strips of the underwater stations (hull.UnderwaterStation list, section frame) at motion-frame
    positions ``x`` with integration ``weights``: one per contour and side (a centre hull's contour
    is one strip on y = 0 with its full breadth)."""
    cols = {k: [] for k in ("x", "y", "z", "weight", "breadth", "height")}
    for st, xi, w in zip(stations, x, weights):
        for c, kind in zip(st.contours, st.kinds or ["centre_half"] * len(st.contours)):
            c = np.asarray(c, dtype=float)
            if kind.startswith("centre"):
                sides, breadth, yc = [1.0], 2.0 * float(c[:, 0].max()), 0.0
            else:
                sides, breadth, yc = [1.0, -1.0], float(np.ptp(c[:, 0])), 0.5 * float(c[:, 0].max() + c[:, 0].min())
            top = 0.0 if kind in ("centre_half", "demihull") else float(c[:, 1].max())
            height = top - float(c[:, 1].min())
            zc = 0.5 * (top + float(c[:, 1].min()))
            for s in sides:
                for k, v in zip(cols, (xi, s * yc, zc, w, breadth, height)):
                    cols[k].append(v)
    return DragStrips(**{k: np.asarray(v, dtype=float) for k, v in cols.items()})


def drag_damping(eta, omega_e, strips: DragStrips, *, rho: float, cd_vertical: float, cd_lateral: float,
                 wave_amplitude: float = 1.0, wave_spectrum=None, omega=None) -> np.ndarray:
    """Equivalent linear damping matrices (..., 6, 6) for responses eta (speed, direction, omega, 6)
    per unit wave amplitude at encounter frequencies omega_e (speed, direction, omega).

    Regular waves: 8/(3 pi) 1/2 rho C_D D |v_a| with v_a = omega_e |P . eta| zeta_a. Irregular seas
    (``wave_spectrum`` S(omega), m^2 s/rad, broadcastable to omega_e, on the wave frequencies
    ``omega``): sqrt(8/pi) 1/2 rho C_D D sigma_v, sigma_v^2 = int omega_e^2 |P . eta|^2 S d omega (over
    the WAVE frequency, trapezoid) per speed and direction: the stochastic linearisation of a
    Gaussian velocity, as the roll damping's."""
    vertical, lateral = strips.shapes()
    w_e = np.abs(np.asarray(omega_e))
    out = 0.0
    for shape, cd, size in ((vertical, cd_vertical, strips.breadth), (lateral, cd_lateral, strips.height)):
        if cd == 0.0:
            continue
        speed = w_e[..., None] * np.abs(eta @ shape.T)                                           # (..., n)
        if wave_spectrum is None:
            v = 8.0 / (3.0 * np.pi) * speed * wave_amplitude
        else:
            power = speed**2 * np.broadcast_to(np.asarray(wave_spectrum, dtype=float), w_e.shape)[..., None]
            sigma = np.sqrt(np.trapezoid(power, np.asarray(omega, dtype=float), axis=-2))        # (S, D, n)
            v = np.sqrt(8.0 / np.pi) * np.broadcast_to(sigma[..., None, :], speed.shape)
        coeff = 0.5 * rho * cd * size * strips.weight                                            # (n,)
        out = out + np.einsum("...n,ni,nj->...ij", v * coeff, shape, shape)
    return np.broadcast_to(out, np.shape(eta)[:-1] + (6, 6)) if np.ndim(out) else np.zeros(np.shape(eta)[:-1] + (6, 6))


def check_options(options: dict) -> dict:
    """The ``crossflow_drag`` options of hydro.motions.solve_motions, validated."""
    known = {"strips", "cd_vertical", "cd_lateral", "wave_amplitude", "iterations", "wave_spectrum"}
    unknown = sorted(set(options) - known)
    if unknown:
        raise InputError(f"crossflow_drag: unknown key(s) {unknown}; expected some of {sorted(known)}")
    if not isinstance(options.get("strips"), DragStrips):
        raise InputError("crossflow_drag: 'strips' must be a DragStrips (hydro.crossflow.drag_strips)")
    out = dict(options)
    for key, default in (("cd_vertical", 0.0), ("cd_lateral", 0.0), ("wave_amplitude", 1.0)):
        value = out.get(key, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value) or value < 0:
            raise InputError(f"crossflow_drag: {key} = {value!r}; expected a number >= 0")
        out[key] = float(value)
    if out["wave_amplitude"] <= 0:
        raise InputError(f"crossflow_drag: wave_amplitude = {out['wave_amplitude']!r} m; expected > 0")
    out["iterations"] = int(out.get("iterations", 60))
    spectrum = out.get("wave_spectrum")
    if spectrum is not None:
        spectrum = np.asarray(spectrum, dtype=float)
        if np.any(spectrum < 0) or not np.all(np.isfinite(spectrum)):
            raise InputError("crossflow_drag: wave_spectrum: expected finite spectral densities >= 0 (m^2 s/rad)")
        out["wave_spectrum"] = spectrum
    return out
