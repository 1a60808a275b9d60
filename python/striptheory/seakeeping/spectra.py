"""Wave spectra and directional spreading.

Every spectrum here is a one-sided variance density S(omega) of the wave elevation in m^2 s/rad,
a function of the wave (absolute) frequency omega in rad/s, such that the variance of the elevation
is m0 = int_0^inf S(omega) d omega and the significant wave height is Hs = 4 sqrt(m0).

Two-parameter Bretschneider / ITTC form, with omega_p = 2 pi / Tp::

    S(omega) = A omega^-5 exp(-B omega^-4),   A = (5/16) Hs^2 omega_p^4,   B = (5/4) omega_p^4

Its moments m_n = (A/4) B^((n-4)/4) Gamma(1 - n/4) give the period relations used by the
constructors (exact, not fitted):

    T1 = 2 pi m0/m1       = Tp (4/5)^(1/4) / Gamma(3/4)  = 0.77185 Tp
    Tz = 2 pi sqrt(m0/m2) = Tp (4/5)^(1/4) / pi^(1/4)    = 0.71033 Tp

so the ITTC coefficients follow, A = 172.8 Hs^2 / T1^4 and B = 691.0 / T1^4 (the published ITTC
1978 values 173 and 691).

Short-crested seas: cos^n spreading about the mean direction, normalised over [-pi/2, pi/2]
(see `spreading_density` and `spreading_weights`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from striptheory.errors import InputError, check_positive

G_DEFAULT = 9.81  # m/s^2, the package's default gravity
KNOT = 1852.0 / 3600.0  # m/s per knot

# Exact Bretschneider period ratios (module docstring).
T1_OVER_TP = (4.0 / 5.0) ** 0.25 / math.gamma(0.75)
TZ_OVER_TP = (4.0 / 5.0) ** 0.25 / math.pi**0.25

# Pierson-Moskowitz (1964) constants: S = alpha g^2 omega^-5 exp(-beta (g / (U19.5 omega))^4).
PM_ALPHA = 0.0081
PM_BETA = 0.74

# Neumann (1953) spectrum as used by Pierson, Neumann & James (1955):
#   [A(omega)]^2 = C omega^-6 exp(-2 g^2 / (omega^2 V^2)),  C = 51.5 ft^2 s^-5 = 4.785 m^2 s^-5.
# The directional form carries cos^2(theta) and C = 3.05 m^2 s^-5 (Kinsman, Wind Waves, 1965,
# eq. 8.14:15); integrating cos^2 over the half circle gives the same (pi/2) 3.05 = 4.79 m^2 s^-5.
# In that convention int [A]^2 d omega = E = 2 m0 (so H1/3 = 2.83 sqrt(E)); the one-sided variance
# density is half of [A]^2. Seed 000 names the spectrum but prints neither form nor constant, so
# this is the literature's reading; `Neumann(constant=...)` takes another.
NEUMANN_ENERGY_CONSTANT = 51.5 * 0.3048**2  # m^2 s^-5
NEUMANN_VARIANCE_CONSTANT = 0.5 * NEUMANN_ENERGY_CONSTANT  # m^2 s^-5, multiplies omega^-6 in S

# Beaufort scale, wind speed in knots (lower, upper bound of each number), after the WMO
# (Manual on Codes, WMO-No. 306, code table 1100). Number 12 has no upper bound.
BEAUFORT_WMO_KNOTS = {
    0: (0.0, 1.0),
    1: (1.0, 3.0),
    2: (4.0, 6.0),
    3: (7.0, 10.0),
    4: (11.0, 16.0),
    5: (17.0, 21.0),
    6: (22.0, 27.0),
    7: (28.0, 33.0),
    8: (34.0, 40.0),
    9: (41.0, 47.0),
    10: (48.0, 55.0),
    11: (56.0, 63.0),
    12: (64.0, math.inf),
}
# Wind speeds (knots) per Beaufort number used with the Neumann spectrum in J.H. Vugts, Delft
# Shipbuilding Laboratory report 141 (1966), section 4: "numbers 5, 6, 7 and 8 ... wind velocities
# of 19, 25, 30 and 37 knots" (the first two digits are hard to read in the only copy; they are the
# midpoints of the WMO ranges above, which supports the reading).
BEAUFORT_VUGTS1966_KNOTS = {5: 19.0, 6: 25.0, 7: 30.0, 8: 37.0}



def _omega_array(omega) -> np.ndarray:
    omega = np.asarray(omega, dtype=float)
    if not np.all(np.isfinite(omega)) or np.any(omega < 0.0):
        bad = omega[~(np.isfinite(omega) & (omega >= 0.0))].ravel()[0]
        raise InputError(f"omega contains {bad!r}: expected finite wave frequencies >= 0 rad/s")
    return omega


def default_frequency_grid(tp: float, n: int = 4000) -> np.ndarray:
    """A wide, log-spaced wave-frequency grid (rad/s) for integrating a spectrum peaked at 2 pi/tp.

    From omega_p/20 to 60 omega_p: the omega^-5 tail beyond it holds less than 1e-8 of m0 and
    less than 1e-4 of m2.
    """
    omega_p = 2.0 * math.pi / check_positive("tp", tp)
    return np.geomspace(omega_p / 20.0, 60.0 * omega_p, n)


def integrate(y, x, axis: int = -1, method: str = "trapezoid") -> np.ndarray:
    """Integral of samples y(x) over a sorted, possibly non-uniform grid x along ``axis``.

    method "trapezoid" (default; exact for piecewise-linear data, robust on any grid) or "simpson"
    (scipy's composite Simpson rule for non-uniform spacing, higher order for smooth data).
    """
    if method == "trapezoid":
        return np.trapezoid(y, x, axis=axis)
    if method == "simpson":
        from scipy.integrate import simpson

        return simpson(y, x=x, axis=axis)
    raise InputError(f"integration method {method!r}: expected 'trapezoid' or 'simpson'")


class Spectrum:
    """Base of the wave spectra: callable S(omega) in m^2 s/rad of wave frequency omega (rad/s).

    Subclasses set ``hs`` (m) and ``tp`` (s, period of the spectral peak) and implement ``density``.
    """

    hs: float
    tp: float

    def density(self, omega: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def __call__(self, omega) -> np.ndarray:
        omega = _omega_array(omega)
        out = np.zeros_like(omega)
        positive = omega > 0.0
        out[positive] = self.density(omega[positive])
        return out

    @property
    def omega_p(self) -> float:
        """Peak frequency 2 pi / tp, rad/s."""
        return 2.0 * math.pi / self.tp

    def moments(self, orders=(0, 1, 2), omega=None) -> dict[int, float]:
        """Spectral moments m_n = int omega^n S(omega) d omega (units m^2 (rad/s)^n), by trapezoid
        on ``omega`` (default: `default_frequency_grid`). m4 and higher diverge for omega^-5 tails;
        they then depend on the grid's upper end."""
        omega = default_frequency_grid(self.tp) if omega is None else _omega_array(omega)
        s = self(omega)
        return {int(n): float(integrate(omega**n * s, omega)) for n in orders}

    @property
    def t1(self) -> float:
        """Mean period 2 pi m0/m1, s (numerical)."""
        m = self.moments((0, 1))
        return 2.0 * math.pi * m[0] / m[1]

    @property
    def tz(self) -> float:
        """Mean zero-crossing period 2 pi sqrt(m0/m2), s (numerical)."""
        m = self.moments((0, 2))
        return 2.0 * math.pi * math.sqrt(m[0] / m[2])

    def __repr__(self) -> str:
        return f"{type(self).__name__}(hs={self.hs:.4g} m, tp={self.tp:.4g} s)"


class Bretschneider(Spectrum):
    """Two-parameter Bretschneider / ITTC spectrum (module docstring for the form).

    Give ``hs`` (m) and exactly one of ``tp`` (peak period), ``t1`` (mean period 2 pi m0/m1, the ITTC
    parameter) or ``tz`` (zero-crossing period 2 pi sqrt(m0/m2)), all in s; the others follow from the
    exact ratios T1 = 0.77185 Tp and Tz = 0.71033 Tp.
    """

    def __init__(self, hs: float, tp: float | None = None, *, t1: float | None = None,
                 tz: float | None = None):
        given = [(name, v) for name, v in (("tp", tp), ("t1", t1), ("tz", tz)) if v is not None]
        if len(given) != 1:
            raise InputError(
                f"Bretschneider: got periods {[n for n, _ in given]}: expected exactly one of tp, t1, tz")
        name, value = given[0]
        value = check_positive(name, value)
        ratio = {"tp": 1.0, "t1": T1_OVER_TP, "tz": TZ_OVER_TP}[name]
        self.hs = check_positive("hs", hs)
        self.tp = value / ratio
        wp4 = self.omega_p**4
        self._a = 5.0 / 16.0 * self.hs**2 * wp4  # m^2 s^-4
        self._b = 1.25 * wp4  # s^-4

    def density(self, omega):
        return self._a * omega**-5 * np.exp(-self._b * omega**-4)

    @property
    def t1(self) -> float:
        """Mean period 2 pi m0/m1, s (exact)."""
        return T1_OVER_TP * self.tp

    @property
    def tz(self) -> float:
        """Zero-crossing period 2 pi sqrt(m0/m2), s (exact)."""
        return TZ_OVER_TP * self.tp


ITTC = Bretschneider  # the ITTC two-parameter spectrum is the Bretschneider form with T1


class PiersonMoskowitz(Bretschneider):
    """Pierson-Moskowitz (1964) fully developed sea, from the wind speed at 19.5 m or from Hs.

    S = alpha g^2 omega^-5 exp(-beta (g / (U omega))^4), alpha = 0.0081, beta = 0.74. It is the
    Bretschneider shape with Hs = 2 sqrt(alpha/beta) U^2/g = 0.2092 U^2/g and
    omega_p = (4 beta/5)^(1/4) g/U = 0.8774 g/U, i.e. omega_p = 0.4013 sqrt(g/Hs).
    """

    def __init__(self, *, hs: float | None = None, wind_speed: float | None = None,
                 g: float = G_DEFAULT):
        if (hs is None) == (wind_speed is None):
            raise InputError("PiersonMoskowitz: expected exactly one of hs (m) or wind_speed (m/s at 19.5 m)")
        g = check_positive("g", g)
        hs_per_u2g = 2.0 * math.sqrt(PM_ALPHA / PM_BETA)
        if wind_speed is None:
            wind_speed = math.sqrt(check_positive("hs", hs) * g / hs_per_u2g)
        self.wind_speed = check_positive("wind_speed", wind_speed)
        omega_p = (0.8 * PM_BETA) ** 0.25 * g / self.wind_speed
        super().__init__(hs_per_u2g * self.wind_speed**2 / g, 2.0 * math.pi / omega_p)


class Jonswap(Spectrum):
    """JONSWAP spectrum: Bretschneider(hs, tp) times gamma^r, r = exp(-(omega - omega_p)^2 /
    (2 sigma^2 omega_p^2)), sigma = sigma_a below omega_p and sigma_b above, renormalised so that
    m0 = hs^2/16 exactly (the constant is computed by quadrature once, not from a fitted formula).
    gamma = 1 is the Bretschneider spectrum. hs in m, tp in s.
    """

    def __init__(self, hs: float, tp: float, gamma: float = 3.3, sigma_a: float = 0.07,
                 sigma_b: float = 0.09):
        self.hs = check_positive("hs", hs)
        self.tp = check_positive("tp", tp)
        self.gamma = check_positive("gamma", gamma)
        self.sigma_a = check_positive("sigma_a", sigma_a)
        self.sigma_b = check_positive("sigma_b", sigma_b)
        self._base = Bretschneider(self.hs, self.tp)
        self._scale = 1.0
        # m0 = hs^2/16 (exact, base) + int S_base (gamma^r - 1): the correction lives within a few
        # sigma of omega_p (|omega/omega_p - 1| < 12 sigma holds all but 1e-30 of it), so a dense
        # uniform grid there integrates it to ~1e-10; gamma = 1 gives exactly the base spectrum.
        wp = self.omega_p
        width = 12.0 * max(self.sigma_a, self.sigma_b)
        grid = wp * np.linspace(max(1.0 - width, 1e-3), 1.0 + width, 20001)
        excess = self._base.density(grid) * (self.gamma ** self._peak_exponent(grid) - 1.0)
        m0 = self.hs**2 / 16.0 + float(integrate(excess, grid))
        self._scale = (self.hs**2 / 16.0) / m0

    def _peak_exponent(self, omega):
        wp = self.omega_p
        sigma = np.where(omega <= wp, self.sigma_a, self.sigma_b)
        return np.exp(-((omega - wp) ** 2) / (2.0 * sigma**2 * wp**2))

    def density(self, omega):
        return self._scale * self._base.density(omega) * self.gamma ** self._peak_exponent(omega)


class Neumann(Spectrum):
    """Neumann (1953) spectrum of a fully developed sea for a wind speed V (m/s):

        S(omega) = c omega^-6 exp(-2 g^2 / (omega^2 V^2)),   c = 2.39 m^2 s^-5 (one-sided variance)

    (``NEUMANN_VARIANCE_CONSTANT``, half the Pierson-Neumann-James energy constant 51.5 ft^2 s^-5; pass
    ``constant`` to use another reading). Closed forms: omega_p = sqrt(2/3) g/V and
    m0 = c (3 sqrt(pi)/8) (V^2 / (2 g^2))^(5/2). The wind speed is Neumann's observed wind (a few
    metres above the sea); `from_beaufort` takes it from a Beaufort number.
    """

    def __init__(self, wind_speed: float, *, g: float = G_DEFAULT,
                 constant: float = NEUMANN_VARIANCE_CONSTANT):
        self.wind_speed = check_positive("wind_speed", wind_speed)
        self.g = check_positive("g", g)
        self.constant = check_positive("constant", constant)
        self._a = 2.0 * self.g**2 / self.wind_speed**2  # s^-2
        m0 = self.constant * (3.0 * math.sqrt(math.pi) / 8.0) * self._a**-2.5
        self.hs = 4.0 * math.sqrt(m0)
        self.tp = 2.0 * math.pi / math.sqrt(self._a / 3.0)

    @classmethod
    def from_beaufort(cls, number: int, *, source: str = "vugts1966", **kwargs) -> "Neumann":
        """Neumann spectrum for a Beaufort number, wind from `beaufort_wind_speed`."""
        return cls(beaufort_wind_speed(number, source=source), **kwargs)

    def density(self, omega):
        return self.constant * omega**-6 * np.exp(-self._a / omega**2)


class TabulatedSpectrum(Spectrum):
    """A measured or user-given spectrum: S (m^2 s/rad) at wave frequencies omega (rad/s, increasing),
    linearly interpolated, zero outside the table. hs and tp come from the table."""

    def __init__(self, omega, density):
        omega = _omega_array(omega)
        density = np.asarray(density, dtype=float)
        if omega.ndim != 1 or omega.shape != density.shape or omega.size < 3:
            raise InputError(f"TabulatedSpectrum: omega {omega.shape} and density {density.shape}: "
                             "expected two 1-D arrays of the same length >= 3")
        if np.any(np.diff(omega) <= 0.0):
            raise InputError("TabulatedSpectrum: omega must be strictly increasing")
        if not np.all(np.isfinite(density)) or np.any(density < 0.0):
            raise InputError("TabulatedSpectrum: density must be finite and >= 0")
        self._omega, self._density = omega, density
        self.hs = 4.0 * math.sqrt(float(integrate(density, omega)))
        self.tp = 2.0 * math.pi / float(omega[np.argmax(density)])

    def density(self, omega):
        return np.interp(omega, self._omega, self._density, left=0.0, right=0.0)

    def moments(self, orders=(0, 1, 2), omega=None):
        return super().moments(orders, self._omega if omega is None else omega)


def beaufort_wind_speed(number: int, *, source: str = "vugts1966") -> float:
    """Wind speed in m/s for a Beaufort number.

    source "vugts1966": the speeds of seed 000 (Beaufort 5-8: 19, 25, 30, 37 kn);
    "wmo": the midpoint of the WMO range (0-11; 12 has no upper bound).
    """
    if isinstance(number, bool) or int(number) != number:
        raise InputError(f"Beaufort number {number!r}: expected an integer")
    number = int(number)
    if source == "vugts1966":
        if number not in BEAUFORT_VUGTS1966_KNOTS:
            raise InputError(f"Beaufort number {number}: source 'vugts1966' has only "
                             f"{sorted(BEAUFORT_VUGTS1966_KNOTS)}; use source='wmo'")
        return BEAUFORT_VUGTS1966_KNOTS[number] * KNOT
    if source == "wmo":
        if number not in BEAUFORT_WMO_KNOTS or number == 12:
            raise InputError(f"Beaufort number {number}: expected 0..11 for a WMO mid-range speed")
        low, high = BEAUFORT_WMO_KNOTS[number]
        return 0.5 * (low + high) * KNOT
    raise InputError(f"Beaufort source {source!r}: expected 'vugts1966' or 'wmo'")


# ---------------------------------------------------------------------------------------------
# Directional spreading


def _spreading_constant_log(n: float) -> float:
    """log of C_n = Gamma(n/2 + 1) / (sqrt(pi) Gamma(n/2 + 1/2)), which makes
    int_{-pi/2}^{pi/2} C_n cos^n(theta) d theta = 1."""
    return math.lgamma(0.5 * n + 1.0) - 0.5 * math.log(math.pi) - math.lgamma(0.5 * n + 0.5)


def _relative_angle_rad(wave_direction_deg, mean_direction_deg) -> np.ndarray:
    delta = np.asarray(wave_direction_deg, dtype=float) - float(mean_direction_deg)
    return np.deg2rad((delta + 180.0) % 360.0 - 180.0)


def spreading_density(wave_direction, mean_direction: float, n: float) -> np.ndarray:
    """cos^n spreading density D (1/rad) at wave_direction (degrees) about mean_direction (degrees):
    D = C_n cos^n(theta - theta_0) for |theta - theta_0| <= 90 deg, else 0; int D d theta = 1."""
    n = check_positive("spreading exponent n", n)
    if math.isinf(n):
        raise InputError("spreading_density: n = inf has no density; use spreading_weights")
    theta = _relative_angle_rad(wave_direction, mean_direction)
    c = np.cos(theta)
    out = np.zeros_like(theta)
    inside = (np.abs(theta) <= 0.5 * math.pi) & (c > 0.0)
    out[inside] = np.exp(_spreading_constant_log(n) + n * np.log(c[inside]))
    return out


def spreading_weights(wave_direction, mean_direction: float, n: float) -> np.ndarray:
    """Weights w_j (sum 1) of a short-crested cos^n sea over the given wave directions (degrees).

    w_j is the density times the trapezoid width of direction j (directions sorted about the mean,
    possibly non-uniform), renormalised to sum to 1 so the discrete sum keeps the total variance.
    Use it as m_short = sum_j w_j m(wave_direction_j). n = inf (or a huge n) gives the long-crested
    limit: all weight on the direction closest to the mean.
    """
    directions = np.asarray(wave_direction, dtype=float)
    if directions.ndim != 1 or directions.size == 0 or not np.all(np.isfinite(directions)):
        raise InputError(f"wave_direction {directions!r}: expected a 1-D array of finite degrees")
    n = float(n)
    if not n > 0.0:
        raise InputError(f"spreading exponent n = {n!r}: expected > 0")
    theta = _relative_angle_rad(directions, mean_direction)
    if math.isinf(n):
        weights = np.zeros_like(theta)
        weights[np.argmin(np.abs(theta))] = 1.0
        return weights
    order = np.argsort(theta)
    ts = theta[order]
    if ts.size == 1:
        width = np.ones(1)
    else:
        edges = np.concatenate(([ts[0]], 0.5 * (ts[1:] + ts[:-1]), [ts[-1]]))
        width = np.diff(edges)
    c = np.cos(ts)
    inside = (np.abs(ts) < 0.5 * math.pi) & (c > 0.0) & (width > 0.0)
    if not np.any(inside):
        raise InputError(f"spreading_weights: no wave_direction within 90 deg of the mean "
                         f"{mean_direction} deg (got {directions.tolist()})")
    # Work in logs so a large n does not underflow every weight.
    logw = np.full(ts.shape, -np.inf)
    logw[inside] = n * np.log(c[inside]) + np.log(width[inside])
    w_sorted = np.exp(logw - logw.max())
    weights = np.empty_like(w_sorted)
    weights[order] = w_sorted / w_sorted.sum()
    return weights


@dataclass(frozen=True)
class ShortCrestedSea:
    """A point spectrum with cos^n spreading about ``mean_direction`` (degrees, wave travel direction
    in the ship frame as in docs/conventions.md)."""

    spectrum: Spectrum
    mean_direction: float
    n: float = 2.0

    def weights(self, wave_direction) -> np.ndarray:
        """Direction weights summing to 1 (see `spreading_weights`)."""
        return spreading_weights(wave_direction, self.mean_direction, self.n)
