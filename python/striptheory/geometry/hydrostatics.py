"""Hydrostatic particulars, mass properties and the restoring matrix.

Frames and units as in striptheory.geometry.hull: hull frame x forward from the AP, y to port, z up
from the baseline; m, m^2, m^3, kg. The motion frame (docs/conventions.md) has its origin on the
calm waterplane above the centre of gravity. Sectional quantities are integrated along x by
:func:`integrate_along` (see the hull module's docstring for the methods).
"""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass, field

import numpy as np

# numpy's own rule (numpy >= 2 names it trapezoid). The spline weights below are this module's own
# too: scipy.integrate and scipy.interpolate cost over a second to import, more than a whole run.
trapezoid = getattr(np, "trapezoid", None) or np.trapz

from striptheory.errors import InputError


@dataclass(frozen=True)
class Hydrostatics:
    """Hydrostatic particulars at one draught and trim. Lengths m from AP / above base, SI units.

    Coefficients use Lpp, the largest waterline breadth and the mean draught; ``cm`` uses the
    sectional area at Lpp/2. ``wetted_surface`` is the area of the ruled surface between the
    wetted contours of neighbouring stations (matched by fraction of girth; this includes the
    longitudinal slope of the hull) plus the immersed areas of finite end sections (transoms);
    ``wetted_girth_integral`` is the plain strip estimate, the integral of the girth over x.
    ``longitudinal_inertia`` is about the LCF.
    """

    draught: float                 #: mean draught at Lpp/2, m
    trim: float                    #: draught_ap - draught_fp, m (by the stern positive)
    draught_ap: float
    draught_fp: float
    rho: float                     #: water density, kg/m^3
    g: float                       #: gravity, m/s^2
    volume: float                  #: displaced volume, m^3
    displacement: float            #: displaced mass, kg
    lcb: float                     #: longitudinal centre of buoyancy, m from AP
    kb: float                      #: vertical centre of buoyancy above base, m
    waterplane_area: float         #: m^2
    lcf: float                     #: longitudinal centre of flotation, m from AP
    transverse_inertia: float      #: waterplane second moment about the centreline, m^4
    longitudinal_inertia: float    #: waterplane second moment about the transverse axis through LCF, m^4
    bm_t: float                    #: transverse metacentric radius, m
    bm_l: float                    #: longitudinal metacentric radius, m
    kmt: float                     #: m above base
    kml: float                     #: m above base
    length_waterline: float        #: m
    beam_waterline: float          #: largest waterline breadth, m
    midship_area: float            #: immersed sectional area at Lpp/2, m^2
    cb: float
    cp: float
    cm: float
    cw: float
    wetted_surface: float          #: m^2
    wetted_girth_integral: float   #: m^2
    kg: float | None = None        #: m above base, if given
    gm_t: float | None = None      #: transverse metacentric height KMt - KG, m
    gm_l: float | None = None      #: longitudinal metacentric height KMl - KG, m


INTEGRATION_METHODS = ("spline", "pchip", "trapezoid")


def integrate_along(x, values, integration: str = "spline") -> float:
    """Integral of station values over x: "spline" (not-a-knot cubic), "pchip" (shape-preserving
    cubic) or "trapezoid" (linear between stations); see the module docstring. The linear rules
    ("spline", "trapezoid") equal the dot product with :func:`integration_weights` to rounding."""
    if integration not in INTEGRATION_METHODS:
        raise InputError(f"integration = {integration!r}; expected one of {INTEGRATION_METHODS}")
    x = np.asarray(x, dtype=float)
    values = np.asarray(values, dtype=float)
    if integration == "trapezoid" or len(x) == 2:
        return float(trapezoid(values, x))
    if integration == "spline":
        return float(integration_weights(x) @ values)
    from scipy.interpolate import PchipInterpolator  # the non-linear rule, on request only

    return float(PchipInterpolator(x, values).integrate(x[0], x[-1]))


def integration_weights(x, integration: str = "spline") -> np.ndarray:
    """Weights w (n,) of a linear rule along x, integral = w . values: the not-a-knot cubic spline
    ("spline": the integral of the spline through each unit vector) or the trapezoid rule.
    Strip theory integrates its sectional forces with the same weights as the hydrostatics, so a
    long wave lifts the ship bodily (restoring and Froude-Krylov forces agree to rounding)."""
    x = np.asarray(x, dtype=float)
    if integration == "trapezoid" or len(x) == 2:
        return trapezoid(np.eye(len(x)), x, axis=1)
    if integration != "spline":
        raise InputError(f"integration = {integration!r}: only the linear rules 'spline' and 'trapezoid' have weights")
    return _spline_weights(tuple(x)).copy()


@functools.lru_cache(maxsize=64)
def _spline_weights(x: tuple) -> np.ndarray:
    """Integral weights of the not-a-knot cubic spline through (x, y) (n >= 3, increasing x):
    per interval h (y_i + y_i+1) / 2 - h^3 (M_i + M_i+1) / 24, the second derivatives M = S y from
    the spline's equations (continuous first derivative inside; continuous third derivative at
    the second and last-but-one knots; three points: the parabola, M constant)."""
    x = np.asarray(x)
    n = x.size
    h = np.diff(x)
    A = np.zeros((n, n))
    R = np.zeros((n, n))                        # right-hand sides as linear maps of y
    for i in range(1, n - 1):
        A[i, i - 1:i + 2] = h[i - 1], 2.0 * (h[i - 1] + h[i]), h[i]
        R[i, i - 1:i + 2] = 6.0 / h[i - 1], -6.0 / h[i - 1] - 6.0 / h[i], 6.0 / h[i]
    if n == 3:
        A[0, :2], A[2, 1:] = (1.0, -1.0), (1.0, -1.0)
    else:
        A[0, :3] = -1.0 / h[0], 1.0 / h[0] + 1.0 / h[1], -1.0 / h[1]
        A[-1, -3:] = -1.0 / h[-2], 1.0 / h[-2] + 1.0 / h[-1], -1.0 / h[-1]
    S = np.linalg.solve(A, R)                   # M = S y
    w = np.zeros(n)
    w[:-1] += h / 2.0
    w[1:] += h / 2.0
    cubic = h**3 / 24.0
    w -= cubic @ (S[:-1] + S[1:])
    return w


# --------------------------------------------------------------------------------------------
# Mass properties and restoring
# --------------------------------------------------------------------------------------------


def _skew(r):
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass(frozen=True)
class MassProperties:
    """Rigid-body mass (kg), centre of gravity ``cog`` (hull frame x, y, z in m) and the 3x3
    ``inertia`` tensor (kg m^2) about the cog in hull-frame axes (x fwd, y port, z up)."""

    mass: float
    cog: np.ndarray
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))

    def __post_init__(self):
        cog = np.asarray(self.cog, dtype=float).reshape(-1)
        inertia = np.asarray(self.inertia, dtype=float)
        if not (np.isfinite(self.mass) and self.mass > 0):
            raise InputError(f"mass = {self.mass!r} kg; expected a positive mass")
        if cog.shape != (3,) or not np.all(np.isfinite(cog)):
            raise InputError(f"cog = {self.cog!r}; expected three finite coordinates (x, y, z) in m")
        if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)):
            raise InputError(f"inertia has shape {inertia.shape}; expected a finite 3x3 matrix in kg m^2")
        if not np.allclose(inertia, inertia.T, rtol=1e-9, atol=1e-12 * max(1.0, np.abs(inertia).max())):
            raise InputError("inertia matrix is not symmetric; expected I[i, j] == I[j, i]")
        if np.linalg.eigvalsh(inertia).min() < -1e-9 * max(1.0, np.abs(inertia).max()):
            raise InputError("inertia matrix is not positive semi-definite")
        object.__setattr__(self, "mass", float(self.mass))
        object.__setattr__(self, "cog", cog)
        object.__setattr__(self, "inertia", inertia)

    @classmethod
    def from_radii(cls, mass, cog, kxx, kyy, kzz) -> "MassProperties":
        """Inertia diag(m kxx^2, m kyy^2, m kzz^2) about the cog; radii of gyration in m."""
        for label, k in (("kxx", kxx), ("kyy", kyy), ("kzz", kzz)):
            if not (np.isfinite(k) and k >= 0):
                raise InputError(f"radius of gyration {label} = {k!r} m; expected a length >= 0")
        return cls(mass, cog, mass * np.diag([kxx**2, kyy**2, kzz**2]))

    @property
    def radii_of_gyration(self) -> np.ndarray:
        """sqrt(I_ii / m) about the cog, m."""
        return np.sqrt(np.diag(self.inertia) / self.mass)

    def mass_matrix(self, origin) -> np.ndarray:
        """6x6 rigid-body mass matrix about ``origin`` (hull frame point, m), dofs surge, sway, heave,
        roll, pitch, yaw (rotations right-handed about x, y, z: roll starboard down, pitch bow down,
        yaw bow to port positive). Units kg, kg m, kg m^2."""
        r = self.cog - np.asarray(origin, dtype=float).reshape(3)
        m = self.mass
        out = np.zeros((6, 6))
        out[:3, :3] = m * np.eye(3)
        out[:3, 3:] = -m * _skew(r)
        out[3:, :3] = m * _skew(r)
        out[3:, 3:] = self.inertia + m * (r @ r * np.eye(3) - np.outer(r, r))
        return out


def motion_frame_origin(hull, draught: float, trim: float, mass_properties: MassProperties) -> np.ndarray:
    """Hull-frame position of the motion-frame origin: on the calm waterplane above the cog (m)."""
    xg = mass_properties.cog[0]
    zw = draught - trim * (xg - 0.5 * hull.length) / hull.length
    return np.array([xg, 0.0, zw])


def restoring_matrix(hull, draught: float, trim: float, mass_properties: MassProperties,
                     rho: float = 1025.0, g: float = 9.81) -> np.ndarray:
    """6x6 hydrostatic and gravity restoring matrix in the motion frame (origin on the waterplane
    above the cog; docs/conventions.md) of ``hull`` at ``draught`` and ``trim`` (m) with
    ``mass_properties`` (MassProperties), rho (kg/m^3), g (m/s^2). Returns (6, 6) in N/m, N, N m.

    With x' = x - x_G and z measured from the origin (seed 003 eq. 20):
    C33 = rho g Awp; C35 = C53 = -rho g integral(x' b dx) (pitch bow down positive, so a
    waterplane forward of G lifts the bow: C35 < 0 when LCF is forward of G);
    C44 = rho g I_T + rho g V z_B - m g z_G; C55 = rho g integral(x'^2 b dx) + rho g V z_B - m g z_G.
    At equilibrium (m = rho V) C44 = rho g V GM_t. Warns if mass and displacement, or LCG and LCB,
    differ by more than 0.5 % (the hull is then not at rest in this condition).
    """
    hs = hull.hydrostatics(draught, trim, rho=rho, g=g)
    secs = hull.underwater_sections(draught, trim, n_points=None)
    beam = np.array([s.beam for s in secs])
    xg = mass_properties.cog[0]
    origin = motion_frame_origin(hull, draught, trim, mass_properties)
    xp = hull.x - xg
    m = mass_properties.mass
    if abs(m - hs.displacement) > 5e-3 * hs.displacement:
        warnings.warn(f"mass {m:g} kg differs from the displacement {hs.displacement:g} kg at draught "
                      f"{draught:g} m: the restoring matrix is for a hull not in equilibrium", stacklevel=2)
    if abs(xg - hs.lcb) > 5e-3 * hull.length:
        warnings.warn(f"LCG {xg:g} m differs from LCB {hs.lcb:g} m: the hull would trim", stacklevel=2)
    z_b = hs.kb - origin[2]
    z_g = mass_properties.cog[2] - origin[2]
    c = np.zeros((6, 6))
    c[2, 2] = rho * g * hs.waterplane_area
    c[2, 4] = c[4, 2] = -rho * g * integrate_along(hull.x, xp * beam)
    c[3, 3] = rho * g * hs.transverse_inertia + rho * g * hs.volume * z_b - m * g * z_g
    c[4, 4] = rho * g * integrate_along(hull.x, xp**2 * beam) + rho * g * hs.volume * z_b - m * g * z_g
    return c
