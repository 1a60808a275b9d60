"""Salvesen-Tuck-Faltinsen (1970) strip-theory integration of sectional coefficients.

The strip layer turns per-station two-dimensional results (added mass, damping and wave forces per
unit length, dofs "sway", "heave", "roll") into the 6 x 6 hydrodynamic matrices and the 6 wave
exciting forces of the ship, with the forward-speed and transom (aft-end) terms.

Derivation (THEORY.md section 3, kept here because every sign depends on it). In the frame moving
with the ship at speed U the water streams aft, so a section sees the operator D = i w - U d/dx
(w the encounter frequency, time factor e^{+i w t}). The sectional hydrodynamic force is

    f(x) = -D [ c(x) V(x) ],      c = a - i b / w   (complex added mass, per unit length),

with V the section's normal velocity including the steady-flow term of the body condition:
    heave/pitch  V3 = i w eta3 + (U - i w x) eta5      (vertical displacement eta3 - x eta5),
    sway/yaw     V2 = i w eta2 + (i w x - U) eta6      (lateral displacement eta2 + x eta6),
    roll         V4 = i w eta4.
Forces: F2 = int f2, F3 = int f3, F4 = int f4, F5 = -int x f3, F6 = +int x f2. The U d/dx part
integrates exactly to end values; with a pointed bow (c = 0 at the forward end) only the aft end
x_A remains: the transom terms. Writing F_j = -T_jk eta_k with T = -w^2 A + i w B gives the
closed forms below (identical to THEORY.md section 3); tests/test_strip_operator_form.py checks
them to machine precision against f = -D[cV] evaluated pointwise and integrated independently.

Matrix layout: index [..., j, k] = force in mode j (influenced) due to motion k (radiating),
modes 0..5 = surge, sway, heave, roll, pitch, yaw. The core's datasets are (radiating_dof,
influenced_dof): transpose before calling (see ``sectional_arrays``).

Units: x in m (motion frame, forward of the origin above the centre of gravity); sectional a in
kg/m (kg m/m, kg m^2/m for roll couplings), b in kg/(m s) etc.; w in rad/s; U in m/s; results in
SI (kg, kg m, kg m^2; kg/s, ...).

Surge: strip theory gives no surge added mass or damping (the sections carry no x-flow); they are
zero here and the surge excitation is Froude-Krylov only (``surge_froude_krylov_force``). A user
who wants an estimate (e.g. a few per cent of the mass) adds it through motions' impedance_terms.
"""

from __future__ import annotations

import numpy as np

from striptheory.errors import InputError
from striptheory.geometry.curves import gauss_legendre

#: the 2-D dofs of a section, in the core's order
SECTION_DOFS = ("sway", "heave", "roll")
#: the ship's six modes
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")

_SWAY, _HEAVE, _ROLL = 0, 1, 2  # section dof indices


def trapezoid_weights(x: np.ndarray) -> np.ndarray:
    """Trapezoid-rule weights (m) for integrating station values over increasing x (m)."""
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise InputError(f"stations: need at least two station positions x, got shape {x.shape}")
    dx = np.diff(x)
    if np.any(dx <= 0.0) or not np.all(np.isfinite(x)):
        bad = int(np.argmax(~(dx > 0.0)))
        raise InputError(
            f"stations: x must be finite and strictly increasing (aft to forward); station {bad + 1} "
            f"at x = {x[bad + 1]!r} m is not forward of station {bad} at x = {x[bad]!r} m"
        )
    w = np.zeros_like(x)
    w[:-1] += dx / 2.0
    w[1:] += dx / 2.0
    return w


def _check_stations(x, weights):
    x = np.asarray(x, dtype=float)
    weights = trapezoid_weights(x) if weights is None else np.asarray(weights, dtype=float)
    if weights.shape != x.shape:
        raise InputError(f"weights: shape {weights.shape} does not match stations x {x.shape}")
    return x, weights


def radiation_coefficients(
    x,
    added_mass,
    damping,
    omega_e,
    speed,
    *,
    weights=None,
    aft=None,
    transom=True,
):
    """STF added-mass and damping matrices of the ship.

    Parameters
    ----------
    x : (n_station,) station positions in the motion frame (m, forward positive), increasing.
    added_mass, damping : (..., n_station, 3, 3) sectional a_jk, b_jk per unit length, index
        [j influenced, k radiating] over ("sway", "heave", "roll"), evaluated at omega_e.
    omega_e : (...) encounter frequency (rad/s, nonzero). The formulas are the analytic continuation
        for omega_e < 0 too, given that sectional coefficient; striptheory.hydro.motions maps negative omega_e to
        positive by conjugation because the core solves omega_e > 0 only.
    speed : (...) forward speed U (m/s), broadcastable with omega_e.
    weights : (n_station,) quadrature weights (m); trapezoid over x by default.
    aft : optional dict(x=..., added_mass=(..., 3, 3), damping=(..., 3, 3)) giving the aft-end
        section explicitly; by default the first (aftmost) station. A pointed stern has zero
        coefficients there, so the transom terms vanish by themselves.
    transom : include the aft-end terms (True by default, as STF with a transom stern).

    Returns
    -------
    A, B : (..., 6, 6) arrays [influenced, radiating] (kg, kg m, kg m^2 / kg/s, ...).
    """
    x, weights = _check_stations(x, weights)
    a = np.asarray(added_mass, dtype=float)
    b = np.asarray(damping, dtype=float)
    if a.shape[-3:] != (x.size, 3, 3) or b.shape != a.shape:
        raise InputError(
            f"sectional coefficients: expected (..., {x.size}, 3, 3) for {x.size} stations, got "
            f"added_mass {a.shape}, damping {b.shape}"
        )
    w = np.asarray(omega_e, dtype=float)[..., None, None]
    U = np.asarray(speed, dtype=float)[..., None, None]
    if np.any(~(np.abs(w) > 0.0)) or not np.all(np.isfinite(w)):
        raise InputError("omega_e: encounter frequencies passed to the strip integration must be finite and nonzero (rad/s)")

    def integral(values, power):
        return np.einsum("...sjk,s->...jk", values, weights * x**power)

    a0, b0 = integral(a, 0), integral(b, 0)
    a1, b1 = integral(a, 1), integral(b, 1)
    a2, b2 = integral(a, 2), integral(b, 2)
    if transom:
        if aft is None:
            xa, aA, bA = x[0], a[..., 0, :, :], b[..., 0, :, :]
        else:
            xa = float(aft["x"])
            aA = np.asarray(aft["added_mass"], dtype=float)
            bA = np.asarray(aft["damping"], dtype=float)
    else:
        xa, aA, bA = x[0], np.zeros_like(a0), np.zeros_like(b0)

    shape = np.broadcast_shapes(a0.shape[:-2], w.shape[:-2], U.shape[:-2])
    A = np.zeros(shape + (6, 6))
    B = np.zeros(shape + (6, 6))
    Uw2 = U / w**2

    # Translation-like pairs (no x weighting): sway/roll block and heave.
    # A_jk = int a_jk - U/w^2 b_jk^A ;  B_jk = int b_jk + U a_jk^A
    lateral = [1, 3]  # ship modes sway, roll
    lat_sec = [_SWAY, _ROLL]
    for J, j in zip(lateral, lat_sec):
        for K, k in zip(lateral, lat_sec):
            A[..., J, K] = (a0 - Uw2 * bA)[..., j, k]
            B[..., J, K] = (b0 + U * aA)[..., j, k]
    h = _HEAVE
    A[..., 2, 2] = (a0 - Uw2 * bA)[..., h, h]
    B[..., 2, 2] = (b0 + U * aA)[..., h, h]

    def x_coupling_force_from_rotation(j, k):
        """T_jk pattern of A26 (force j from yaw-like velocity i w x - U), section indices j,k."""
        Aj = a1 + Uw2 * b0 - Uw2 * xa * bA + U**2 / w**2 * aA
        Bj = b1 - U * a0 + U * xa * aA + Uw2 * U * bA
        return Aj[..., j, k], Bj[..., j, k]

    def x_coupling_moment_from_translation(j, k):
        """T_jk pattern of A62 (x-moment of force j from velocity i w eta_k)."""
        Aj = a1 - Uw2 * b0 - Uw2 * xa * bA
        Bj = b1 + U * a0 + U * xa * aA
        return Aj[..., j, k], Bj[..., j, k]

    def moment_from_rotation(j, k):
        """T_jk pattern of A66 / A55."""
        Aj = a2 + U**2 / w**2 * a0 - Uw2 * xa**2 * bA + U**2 / w**2 * xa * aA
        Bj = b2 + U**2 / w**2 * b0 + U * xa**2 * aA + U**2 / w**2 * xa * bA
        return Aj[..., j, k], Bj[..., j, k]

    # Lateral plane: yaw velocity enters as (i w x - U), yaw moment is +int x f2.
    A[..., 1, 5], B[..., 1, 5] = x_coupling_force_from_rotation(_SWAY, _SWAY)
    A[..., 3, 5], B[..., 3, 5] = x_coupling_force_from_rotation(_ROLL, _SWAY)
    A[..., 5, 1], B[..., 5, 1] = x_coupling_moment_from_translation(_SWAY, _SWAY)
    A[..., 5, 3], B[..., 5, 3] = x_coupling_moment_from_translation(_SWAY, _ROLL)
    A[..., 5, 5], B[..., 5, 5] = moment_from_rotation(_SWAY, _SWAY)
    # Vertical plane: pitch velocity enters as -(i w x - U), pitch moment is -int x f3:
    # the couplings change sign, the pitch-pitch term does not.
    A35, B35 = x_coupling_force_from_rotation(h, h)
    A53, B53 = x_coupling_moment_from_translation(h, h)
    A[..., 2, 4], B[..., 2, 4] = -A35, -B35
    A[..., 4, 2], B[..., 4, 2] = -A53, -B53
    A[..., 4, 4], B[..., 4, 4] = moment_from_rotation(h, h)
    return A, B


def wave_phase_factor(x, wave_number, heading_rad, sign=1.0):
    """e^{-i s k x cos(mu)} (dimensionless): the incident wave's phase at station x relative to x = 0.

    x (n_station,) m; wave_number (...) rad/m; heading_rad (...) rad; sign (...) +1, or -1 for the
    conjugated (negative encounter frequency) representation. Returns (..., n_station).
    """
    k = np.asarray(wave_number, dtype=float)[..., None]
    cmu = np.cos(np.asarray(heading_rad, dtype=float))[..., None]
    s = np.asarray(sign, dtype=float)[..., None]
    return np.exp(-1j * s * k * cmu * np.asarray(x, dtype=float))


def exciting_forces(
    x,
    froude_krylov,
    diffraction,
    phase,
    omega_e,
    speed,
    *,
    weights=None,
    aft=None,
    transom=True,
    surge_froude_krylov=None,
):
    """Wave exciting forces and moments (6 modes) per unit wave amplitude, by STF.

    Parameters
    ----------
    x : (n_station,) m, motion frame.
    froude_krylov, diffraction : (..., n_station, 3) sectional forces per unit length and unit wave
        amplitude (N/m/m; roll N m/m/m) for the incident wave referred to the section's x = 0 (the
        core's convention), 2-D dofs ("sway", "heave", "roll"). The diffraction part may come from
        the direct 2-D solution or from Haskind's relation with the radiation potentials; both are
        computed at omega_e with the incident k of the wave frequency.
    phase : (..., n_station) complex, e^{-i k x cos mu} (``wave_phase_factor``).
    omega_e, speed : (...) rad/s (nonzero), m/s.
    aft : optional dict(x=..., diffraction=(..., 3)) (already phased) for the aft-end section.
    surge_froude_krylov : optional (...) complex surge force (N/m), see ``surge_froude_krylov_force``.

    Returns
    -------
    froude_krylov_force, diffraction_force : (..., 6) complex.

    The diffraction force follows from the pressure -rho D phi_7 of the sectional diffraction
    potential, with rho int phi_7 n = h / (i w) per section:
        F_j = int h_j + U/(i w) h_j^A                               (j = sway, heave, roll)
        F5 = -int x h3 - U/(i w) int h3 - U/(i w) x_A h3^A
        F6 = +int x h2 + U/(i w) int h2 + U/(i w) x_A h2^A
    (STF's U/(i w) term and its transom term). The Froude-Krylov part has no U term: the incident
    pressure is -rho i w0 phi_I in any frame.
    """
    x, weights = _check_stations(x, weights)
    fk = np.asarray(froude_krylov) * np.asarray(phase)[..., None]
    hd = np.asarray(diffraction) * np.asarray(phase)[..., None]
    w = np.asarray(omega_e, dtype=float)[..., None]
    U = np.asarray(speed, dtype=float)[..., None]
    if np.any(~(np.abs(w) > 0.0)) or not np.all(np.isfinite(w)):
        raise InputError("omega_e: encounter frequencies passed to the strip integration must be finite and nonzero (rad/s)")

    def integral(values, power):
        return np.einsum("...sj,s->...j", values, weights * x**power)

    fk0, fk1 = integral(fk, 0), integral(fk, 1)
    shape = np.broadcast_shapes(fk0.shape[:-1], w.shape[:-1])
    F_fk = np.zeros(shape + (6,), dtype=complex)
    F_fk[..., 1] = fk0[..., _SWAY]
    F_fk[..., 2] = fk0[..., _HEAVE]
    F_fk[..., 3] = fk0[..., _ROLL]
    F_fk[..., 4] = -fk1[..., _HEAVE]
    F_fk[..., 5] = fk1[..., _SWAY]
    if surge_froude_krylov is not None:
        F_fk[..., 0] = surge_froude_krylov

    h0, h1 = integral(hd, 0), integral(hd, 1)
    if transom:
        if aft is None:
            xa, hA = x[0], hd[..., 0, :]
        else:
            xa, hA = float(aft["x"]), np.asarray(aft["diffraction"])
    else:
        xa, hA = x[0], np.zeros_like(h0)
    Uiw = U / (1j * w)
    F_d = np.zeros(shape + (6,), dtype=complex)
    F_d[..., 1] = (h0 + Uiw * hA)[..., _SWAY]
    F_d[..., 2] = (h0 + Uiw * hA)[..., _HEAVE]
    F_d[..., 3] = (h0 + Uiw * hA)[..., _ROLL]
    F_d[..., 4] = (-h1 - Uiw * h0 - Uiw * xa * hA)[..., _HEAVE]
    F_d[..., 5] = (h1 + Uiw * h0 + Uiw * xa * hA)[..., _SWAY]
    return F_fk, F_d


def section_pressure_integral(contours, wave_number, heading_rad, *, nodes=None, moment=False):
    """Q (or, with ``moment=True``, Qz) of :func:`section_pressure_integrals` (see there)."""
    q, qz = section_pressure_integrals(contours, wave_number, heading_rad, nodes=nodes)
    return qz if moment else q


def edge_rule_points(kl: float, error: float = 1e-12) -> int:
    """The fewest Gauss-Legendre points n (3 to 16) per edge of length l with (k l)^2n / (2n)! below
    ``error``: the rule's error for e^{kz} sin(k s y) along a straight edge, relative."""
    term = 1.0
    for n in range(1, 17):
        term *= kl * kl / ((2 * n - 1) * (2 * n))          # (k l)^2n / (2n)!
        if n >= 3 and term < error:
            return n
    return 16


def section_pressure_integrals(contours, wave_number, heading_rad, *, nodes=None):
    """(Q, Qz): Q = int_A e^{k z} cos(k y sin mu) dA over the whole (mirrored) section area (m^2)
    and Qz = int_A z e^{k z} cos(k y sin mu) dA (m^3), the lever of the x-pressure forces for the
    pitch moment.

    contours : list of (n, 2) arrays (y, z), z <= 0, in the core's section convention (a centre
    hull contour starts on y = 0 at the keel and ends on the waterline; an off-centre demihull is a
    full contour between its two waterline points). wave_number, heading_rad : arrays of equal
    shape (...). Returns (...) real.

    By Green's theorem int_A dG/dy dA = closed-contour int G dz with G = e^{kz} sin(k s y)/(k s),
    s = sin mu (G -> y e^{kz} as k s -> 0). The closing segments on the waterline (dz = 0) and on the
    centreline (G = 0) add nothing. Gauss-Legendre with ``nodes`` points per polygon edge; by
    default the fewest (3 to 16) whose error, about (k l)^2n / (2n)! for the longest edge l that adds
    anything and the shortest wave, is below 1e-12 (``edge_rule_points``).
    """
    k = np.asarray(wave_number, dtype=float)
    s = np.sin(np.asarray(heading_rad, dtype=float))
    k_max = float(np.max(np.abs(k))) if k.size else 0.0
    total = np.zeros(np.broadcast_shapes(k.shape, s.shape))
    total_z = np.zeros(total.shape)
    for contour in contours:
        c = np.asarray(contour, dtype=float)
        if c.ndim != 2 or c.shape[1] != 2 or c.shape[0] < 2:
            raise InputError(f"section contour: expected an (n, 2) array of (y, z), got shape {c.shape}")
        if abs(c[0, 0]) < 1e-12 * max(1.0, np.abs(c).max()):
            # centre hull: close through the waterline centre point back to the keel
            c = np.vstack([c, [0.0, 0.0]])
        closed = np.vstack([c, c[:1]])
        p0, p1 = closed[:-1], closed[1:]
        signed_area = 0.5 * np.sum(p0[:, 0] * p1[:, 1] - p1[:, 0] * p0[:, 1])
        # the edges that add anything: not level (dz = 0: the waterline closure) nor on the centreline
        adds = (p0[:, 1] != p1[:, 1]) & ((p0[:, 0] != 0.0) | (p1[:, 0] != 0.0))
        p0, p1 = p0[adds], p1[adds]
        if not p0.shape[0]:
            continue
        n = nodes or edge_rule_points(k_max * np.hypot(*(p1 - p0).T).max())
        t, wq = gauss_legendre(n)
        t, wq = 0.5 * (t + 1.0), 0.5 * wq
        y = p0[:, None, 0] + t[None, :] * (p1[:, None, 0] - p0[:, None, 0])  # (edge, node)
        z = p0[:, None, 1] + t[None, :] * (p1[:, None, 1] - p0[:, None, 1])
        dz = (p1[:, 1] - p0[:, 1])[:, None] * wq[None, :]
        y, z, dz = y.ravel(), z.ravel(), dz.ravel()                          # the quadrature nodes
        ks = np.broadcast_to(k * s, total.shape).reshape(-1, 1)              # (waves, 1)
        arg = ks * y
        small = np.abs(arg) < 1e-8
        with np.errstate(invalid="ignore", divide="ignore"):
            G = np.sin(arg, out=arg)
            G /= np.where(ks == 0.0, 1.0, ks)
        G[small] = np.broadcast_to(y, G.shape)[small]                        # sin(x)/x -> 1
        # e^{kz} dz once per distinct wave number (the headings share it)
        k_unique, k_index = np.unique(np.broadcast_to(k, total.shape).ravel(), return_inverse=True)
        W = (np.exp(k_unique[:, None] * z) * dz)[k_index]                   # (waves, nodes)
        G *= W
        orientation = 2.0 * np.sign(signed_area)
        total = total + orientation * G.sum(axis=-1).reshape(total.shape)
        total_z = total_z + orientation * (G @ z).reshape(total.shape)
    return total, total_z


def surge_froude_krylov_force(x, pressure_integral, phase, wave_number, heading_rad, rho, g, *, weights=None):
    """Froude-Krylov surge force per unit wave amplitude (N/m), complex.

    From Gauss's theorem on the underwater volume (the waterplane carries no x-normal):
        F1 = i k cos(mu) rho g int e^{-i k x cos mu} Q(x) dx,
    Q(x) = ``section_pressure_integral`` (m^2, shape (..., n_station)), phase = e^{-i k x cos mu}.
    Long head waves give F1 -> -i k rho g V: the hydrostatic push of the sloping surface.
    Passing Qz (``moment=True``) instead of Q gives the pitch moment of the same x-pressure forces,
    -int int p z n1 dS (N m/m), which sections alone miss: with it the long-wave Froude-Krylov
    pitch moment is -i k rho g (I_L + V z_B) in head seas, consistent with the 3-D restoring C55.
    """
    x, weights = _check_stations(x, weights)
    k = np.asarray(wave_number, dtype=float)
    cmu = np.cos(np.asarray(heading_rad, dtype=float))
    integral = np.einsum("...s,s->...", np.asarray(pressure_integral) * np.asarray(phase), weights)
    return 1j * k * cmu * rho * g * integral


def sectional_arrays(dataset, name):
    """A core variable as a numpy array with the dof axes in strip order [..., influenced, radiating]."""
    da = dataset[name]
    if "radiating_dof" in da.dims:
        others = [d for d in da.dims if d not in ("radiating_dof", "influenced_dof")]
        return da.transpose(*others, "influenced_dof", "radiating_dof").values
    return da.values
