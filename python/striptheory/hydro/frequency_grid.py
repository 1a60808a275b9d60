"""Station hydrodynamics on per-station grids of encounter frequency (THEORY.md section 6).

Instead of solving every station at every exact encounter frequency of a case (speeds x headings x
frequencies of them), each station's radiation problems are solved on a grid of its own, and the
coefficients and exciting forces of every combination are interpolated:

* Grid. In x = ln(omega_e^2) (= ln(nu) + ln(g), nu = omega_e^2 / g), from the case's lowest
  evaluated |omega_e| to the top of the station's resolved range, nu_top = the smallest of nu at
  the case's highest |omega_e| and 2 NU_HALF_BEAM_TOP / B (B its waterline breadth). It starts uniform
  (INITIAL_SPACING in x) and is refined where the coefficients vary fast: every interior node is
  predicted by STENCIL-point Lagrange interpolation from its neighbours without it; where that
  leave-one-out error exceeds LEAVE_ONE_OUT_FACTOR times the tolerance (a fraction of each
  quantity's peak), both intervals beside the node are halved. The quantities are the added mass
  and damping (each entry over the geometric mean of its diagonal peaks) and the Haskind exciting
  forces of probe waves spanning the case's wave numbers and headings (over the mode's peak). The
  estimate reported, ``interpolation_error``, is the largest leave-one-out error divided by
  LEAVE_ONE_OUT_FACTOR: p-point interpolation errors scale with the p-th power of the spacing and
  leaving a node out about doubles the spacing locally, so the factor is conservative (tests hold
  the estimate against exact solves). Coefficients and forces at the exact frequencies come from
  STENCIL-point Lagrange interpolation on the same nodes.
* Panels per station, from its own half girth l and the radiated wavelength: the grid is split into
  bands, the first with the validated default (32 on the port side, Richardson-extrapolated with
  16) up to nu l = RESOLVED_NU_GIRTH, each next one with twice the panels up to twice that, until
  nu_top; interpolation stencils stay inside a band (the node at a band's top is solved in both).
  The core refines further where its far-field energy check fails.
* Identical sections (geometry.section.identical_sections: a fore-aft symmetric hull's stations x
  and -x, a parallel middle body, constant struts) share one grid and its values.
* Exciting forces by the Haskind relation (STF's own formulation): the core returns the radiation
  potentials psi_j per unit velocity at the nodes of its quadrature (port panels and their mirrors,
  Richardson's 2 X(N) - X(N/2) folded into the weights w; psi of a mirror node is s_j psi of its
  port node, s = (-1, +1, -1) over sway, heave, roll). For an incident wave (k, mu) of unit
  amplitude, v = i sqrt(g k) e^{kz} e^{-i k y sin mu} (n_z - i sin mu n_y) is its normal velocity
  at a port node and v' = i sqrt(g k) e^{kz} e^{+i k y sin mu} (n_z + i sin mu n_y) at its mirror, so
      h_j = -rho i omega_e sum_port w psi_j (v + s_j v'),
  the force the core computes for one wave (tests: to rounding). G = psi @ V for the case's distinct
  waves (k, sin mu) at all grid nodes is one matrix product per station, and each combination's
  exact omega_e interpolates G. The Froude-Krylov force f_j = -rho g sum_port w e^{kz}
  (e^{-i k y sin mu} + s_j e^{+i k y sin mu}) n_j comes from the same quadrature.
* High frequencies (nu above nu_top: short radiated waves, head seas at speed): no more panels, but
  interpolation towards infinite frequency, where the core solves the phi = 0 free-surface problem:
  in r = nu_top / nu the tail 0 < r < 1 lies between r = 0 (a_inf, b = 0, psi_inf) and the grid's
  top nodes (r = 1 and beyond), so 4-point Lagrange interpolation in r through r = 0 and the top
  three nodes gives a, b and G there (the same interpolation as inside the grid, with the infinite
  frequency as its last node).

Conventions as striptheory.hydro.section: time factor e^{+i omega t}, per unit length, dofs (sway,
heave, roll), roll about the section's centreline waterline point, SI units. Arrays handed to the
equations of motion follow striptheory.hydro.motions: [influenced, radiating] for the matrices,
the positive-frequency representation at the evaluated |omega_e|.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from striptheory import _core
from striptheory.errors import InputError
from striptheory.geometry.curves import polyline_length
from striptheory.geometry.section import Section, identical_sections
from striptheory.hydro.section import DEFAULT_BODY_PANELS, warn_unresolved

#: Top of the resolved range in omega_e^2 B / (2 g) (it may end lower where the panels resolve less).
NU_HALF_BEAM_TOP = 9.0
#: Default interpolation error: a fraction of each coefficient's (and force's) peak.
DEFAULT_TOLERANCE = 1e-3
#: First grid spacing in ln(omega_e^2) (about 3.3 nodes per decade of nu; refinement adds the rest).
INITIAL_SPACING = 1.0
#: Least span in ln(omega_e^2) of a station's grid and of its first band (a case of few, close
#: encounter frequencies: head seas at a few speeds). 2 instead of 5 takes the shipped cases'
#: grids from 1,096 to 854 nodes (Wigley I), 663 to 610 (S-175), 502 to 371 (Series 60) with the
#: same RAO errors against the exact path (1.1e-5 -> 5.5e-6, 5.8e-4, 9.8e-4 of the peak).
MIN_SPAN = 2.0
#: Leave-one-out error over the interpolation error of the full grid (module doc).
LEAVE_ONE_OUT_FACTOR = 4.0
#: The grid stops refining after this many rounds or nodes per station.
MAX_ROUNDS = 8
MAX_NODES = 400
#: nu x (half girth) resolved by the default 32 panels (validated on a semicircle to omega^2 B/2g = 6).
RESOLVED_NU_GIRTH = 6.0 * np.pi / 2.0
#: The most body panels of a band (the core's energy check may refine beyond).
MAX_GRID_PANELS = 256
#: Symmetry sign of the section dofs (sway, heave, roll) under y -> -y.
MODE_SIGN = np.array([-1.0, 1.0, -1.0])
#: Points of the Lagrange stencils inside the grid: 6 needs about a fifth fewer nodes than 4 for
#: the same leave-one-out error on the standard cases (Wigley I 1555 against 1887, S-175 849 against 1085).
STENCIL = 6


def lagrange_weights(nodes_x: np.ndarray, x: np.ndarray, points: int = None):
    """Indices (..., p) into the increasing ``nodes_x`` (>= p nodes) and the weights of p-point
    Lagrange interpolation at ``x`` (stencils centred, clamped at the ends; p = STENCIL)."""
    p = STENCIL if points is None else points
    i0 = np.clip(np.searchsorted(nodes_x, x) - p // 2, 0, nodes_x.size - p)
    idx = i0[..., None] + np.arange(p)
    # the denominators depend on the stencil only: once per stencil of the grid
    starts = np.arange(nodes_x.size - p + 1)[:, None] + np.arange(p)
    den = _denominators(nodes_x[starts])[i0]
    return idx, _numerators(np.asarray(x)[..., None] - nodes_x[idx]) / den


def stencil_weights(xn: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Lagrange weights (..., p) of the stencils xn (..., p) at x (...)."""
    return _numerators(np.asarray(x)[..., None] - xn) / _denominators(xn)


def _numerators(dx: np.ndarray) -> np.ndarray:
    """prod over n != m of dx_n (..., p) for every m: prefix times suffix products (no division,
    so exact zeros at the nodes stay exact)."""
    # over the (few) points in the outer loop: numpy's cumprod along a short last axis is slow;
    # the same products in the same order
    d = np.moveaxis(dx, -1, 0)
    p = d.shape[0]
    before, after = np.empty_like(d), np.empty_like(d)
    before[0] = after[p - 1] = 1.0
    for m in range(1, p):
        before[m] = before[m - 1] * d[m - 1]
        after[p - 1 - m] = after[p - m] * d[p - m]
    return np.moveaxis(before * after, 0, -1)


def _denominators(xn: np.ndarray) -> np.ndarray:
    """prod over n != m of (x_m - x_n) (..., p) of the stencils xn (..., p)."""
    p = xn.shape[-1]
    off = ~np.eye(p, dtype=bool)
    return np.where(off, xn[..., :, None] - xn[..., None, :], 1.0).prod(axis=-1)


def leave_one_out_errors(x: np.ndarray, *values: np.ndarray):
    """|value at node i - STENCIL-point Lagrange from its nearest other nodes| at every node but the
    two ends (n > STENCIL nodes); each of ``values`` (n, ...) -> (n, ...), zeros at the ends (one
    array for one input, a list for several: the stencils are found once)."""
    n = x.size
    inner = np.arange(1, n - 1)
    # the STENCIL nearest other nodes (ties to the lower side): the window of STENCIL + 1 nodes
    # centred on the node, shifted inside the grid at its ends, without the node itself
    start = np.clip(inner - STENCIL // 2, 0, n - STENCIL - 1)
    window = start[:, None] + np.arange(STENCIL + 1)
    others = window[window != inner[:, None]].reshape(inner.size, STENCIL)
    w = stencil_weights(x[others], x[inner])                    # (n - 2, STENCIL)
    out = []
    for v in values:
        predicted = np.einsum("im,im...->i...", w, v[others])
        err = np.zeros(v.shape)
        err[inner] = np.abs(predicted - v[inner])
        out.append(err)
    return out[0] if len(out) == 1 else out


@dataclass
class Waves:
    """The distinct incident waves of a case, (k, heading) with headings folded to |sin| alike:
    (k, mu) and (k, 180 - mu) share every sectional force (the section sees y sin mu only)."""

    k: np.ndarray            # (m,) rad/m
    heading: np.ndarray      # (m,) rad
    index: np.ndarray        # (D, W) the distinct wave of direction d, frequency w

    @classmethod
    def of(cls, wave_number: np.ndarray, direction_rad: np.ndarray) -> "Waves":
        s = np.round(np.sin(direction_rad), 12)
        kk, ss = np.meshgrid(wave_number, s, indexing="xy")          # (D, W)
        keys, index = np.unique(np.stack([kk.ravel(), ss.ravel()], axis=1), axis=0, return_inverse=True)
        return cls(k=keys[:, 0], heading=np.arcsin(keys[:, 1]), index=index.reshape(kk.shape))

    @property
    def key(self) -> tuple:
        """Identity by content (the caches of V, E and G products key on it; an id could be reused)."""
        return (self.k.tobytes(), self.heading.tobytes())

    def subset(self, columns: np.ndarray) -> "Waves":
        """The waves ``columns`` (indices into k and heading) alone (a band that few combinations reach)."""
        return Waves(k=self.k[columns], heading=self.heading[columns], index=np.zeros((0, 0), dtype=int))


def wave_matrices(nodes, normals, weights, k, heading, g, froude_krylov: bool = True):
    """(V, E) for waves (k (m,), heading (m,) rad) at the port nodes of a quadrature (nodes (nq, 2)
    of (y, z), mode normals (nq, 3), weights (nq,)): V (2, m, nq) the weighted v + v' (symmetric
    mode) and v - v' (antisymmetric modes) of the module doc; E (2, m, nq) the weighted
    e^{kz} (e^{-iky sin mu} +- e^{+iky sin mu}) of the Froude-Krylov force (None unless
    ``froude_krylov``: only the first band's quadrature gives it)."""
    k = np.asarray(k, dtype=float)[:, None]
    s = np.sin(np.asarray(heading, dtype=float))[:, None]
    y, z = nodes[None, :, 0], nodes[None, :, 1]
    ny, nz = normals[None, :, 0], normals[None, :, 1]
    # e^{kz} once per distinct wave number (the headings share it), the phase per wave. With
    # D = w e^{kz}, c = cos(k y sin mu), s' = sin(k y sin mu), e = D (c - i s') and e' = conj(e):
    #   v + v' = 2 i sqrt(gk) D (c n_z - sin mu s' n_y),  v - v' = 2 sqrt(gk) D (sin mu c n_y + s' n_z),
    #   e + e' = 2 D c,  e - e' = -2 i D s'  (real arithmetic, one complex array per output)
    k_unique, k_index = np.unique(k[:, 0], return_inverse=True)
    decay = 2.0 * (weights[None, :] * np.exp(k_unique[:, None] * z))[k_index]
    kys = k * y * s
    c, sn = np.cos(kys), np.sin(kys)
    root = np.sqrt(g * k)
    V = np.empty((2,) + kys.shape, dtype=complex)
    V[0].real = 0.0
    V[0].imag = root * decay * (c * nz - s * sn * ny)
    V[1].real = root * decay * (s * c * ny + sn * nz)
    V[1].imag = 0.0
    if not froude_krylov:
        return V, None
    E = np.empty_like(V)
    E[0].real = decay * c
    E[0].imag = 0.0
    E[1].real = 0.0
    E[1].imag = -decay * sn
    return V, E


def haskind_products(potential: np.ndarray, V: np.ndarray) -> np.ndarray:
    """G (n, 3, m) = sum_port psi_j V_class(j) for potentials (n, 3, nq) and V (2, m, nq)."""
    n, _, nq = potential.shape
    out = np.empty((n, 3, V.shape[1]), dtype=complex)
    out[:, 1, :] = np.ascontiguousarray(potential[:, 1, :]) @ V[0].T          # heave: the symmetric class
    # sway and roll, the antisymmetric class, in one product
    out[:, 0::2, :] = (potential[:, 0::2, :].reshape(2 * n, nq) @ V[1].T).reshape(n, 2, -1)
    return out


@dataclass
class Quadrature:
    """The port half of one panelling's quadrature (module doc) and its infinite-frequency
    potential; V and E of the case's waves are cached on first use."""

    nodes: np.ndarray
    normals: np.ndarray
    weights: np.ndarray
    potential_inf: np.ndarray          # (3, nq) real
    _cache: dict = field(default_factory=dict, repr=False)

    @classmethod
    def from_core(cls, q: dict) -> tuple["Quadrature", np.ndarray]:
        nodes = np.asarray(q["nodes"])
        port = nodes[:, 0] > 0.0
        if 2 * port.sum() != nodes.shape[0]:
            raise InputError("frequency grid: the core's quadrature is not a port half and its mirror")
        return (cls(nodes=nodes[port], normals=np.asarray(q["normals"])[port], weights=np.asarray(q["weights"])[port],
                     potential_inf=np.asarray(q["body_potential_inf"])[:, port]), port)

    def matrices(self, waves: Waves, g: float, froude_krylov: bool = False):
        """(V, E) of ``waves`` (wave_matrices; E None unless ``froude_krylov``), kept per waves."""
        key = (waves.key, g)
        if key not in self._cache or (froude_krylov and self._cache[key][1] is None):
            self._cache[key] = wave_matrices(self.nodes, self.normals, self.weights, waves.k, waves.heading, g,
                                             froude_krylov)
        return self._cache[key]


@dataclass
class StationGrid:
    """One station's solution on its grid (module doc): per node, in increasing omega."""

    index: int
    beam: float
    girth: float
    panels: int
    nu_top: float
    omega: np.ndarray = field(default_factory=lambda: np.zeros(0))
    added_mass: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))          # [radiating, influenced]
    radiation_damping: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))
    waterline_potential: np.ndarray | None = None                                       # (n, 3, n_wl)
    waterline_y: np.ndarray | None = None
    body_panels: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    # the core's flags per node: False where a twin hull's gap resonance is not resolved, and the
    # answer's near/far-field and N vs N/2 disagreements (striptheory.hydro.stations.solve_sections)
    resolved: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    energy_mismatch: np.ndarray = field(default_factory=lambda: np.zeros(0))
    panel_disagreement: np.ndarray = field(default_factory=lambda: np.zeros(0))
    potential: list = field(default_factory=list)     # per node: (quadrature key, (3, nq) psi at the port nodes)
    quadratures: dict = field(default_factory=dict)   # body panels -> Quadrature
    added_mass_inf: np.ndarray | None = None          # (3, 3) [radiating, influenced]
    interpolation_error: float = np.nan
    rounds: int = 0                                   # refinement rounds that added nodes
    _forces: dict = field(default_factory=dict, repr=False)   # (waves.key, g) -> (omega, G) of the nodes done

    @property
    def x(self) -> np.ndarray:
        """The grid variable ln(omega^2) = ln(nu) + ln(g)."""
        return np.log(self.omega**2)

    @property
    def coefficients(self) -> np.ndarray:
        """(n, 2, 3, 3) the added mass and damping of the nodes together (one interpolation)."""
        return np.stack([self.added_mass, self.radiation_damping], axis=1)

    def add(self, result: dict) -> None:
        """Merge a core result for new frequencies (solve_radiation_grids' dict of one station)."""
        omega = np.asarray(result["omega"], dtype=float)
        potential = [None] * omega.size
        for q in result["quadratures"]:
            key = int(q["body_panels"])
            quad, port = Quadrature.from_core(q)
            self.quadratures.setdefault(key, quad)
            psi = np.asarray(q["body_potential"])[:, :, port]
            for local, f in enumerate(np.asarray(q["frequency_index"])):
                potential[int(f)] = (key, psi[local])
        if self.added_mass_inf is None:
            self.added_mass_inf = np.asarray(result["added_mass_inf"])
            self.waterline_y = np.asarray(result["waterline_y"])
        order = np.argsort(np.concatenate([self.omega, omega]), kind="stable")
        join = lambda old, new: np.concatenate([old, np.asarray(new)])[order]  # noqa: E731
        self.omega = join(self.omega, omega)
        self.added_mass = join(self.added_mass, result["added_mass"])
        self.radiation_damping = join(self.radiation_damping, result["radiation_damping"])
        wl = np.asarray(result["waterline_potential"])
        self.waterline_potential = wl[np.argsort(omega)] if self.waterline_potential is None else join(
            self.waterline_potential, wl)
        self.body_panels = join(self.body_panels, np.asarray(result["body_panels"], dtype=int))
        self.resolved = join(self.resolved, np.asarray(result["resolved"], dtype=bool))
        self.energy_mismatch = join(self.energy_mismatch, result["energy_mismatch"])
        self.panel_disagreement = join(self.panel_disagreement, result["panel_disagreement"])
        merged = self.potential + potential
        self.potential = [merged[i] for i in order]

    def forces_at_nodes(self, waves: Waves, g: float) -> np.ndarray:
        """G (n, 3, m) = sum psi V at every grid node for the distinct waves (module doc); the
        nodes' products are kept, so refinement rounds compute only those of new nodes."""
        done_omega, done = self._forces.get((waves.key, g), (np.zeros(0), np.zeros((0, 3, waves.k.size), complex)))
        if done_omega.size == self.omega.size:          # nodes are only ever added
            return done
        missing = np.flatnonzero(~np.isin(self.omega, done_omega))
        keys = np.array([self.potential[i][0] for i in missing], dtype=int)
        fresh = np.empty((missing.size, 3, waves.k.size), dtype=complex)
        for key in np.unique(keys):
            V, _ = self.quadratures[int(key)].matrices(waves, g)
            rows = np.flatnonzero(keys == key)
            fresh[rows] = haskind_products(np.stack([self.potential[missing[r]][1] for r in rows]), V)
        omega = np.concatenate([done_omega, self.omega[missing]])
        order = np.argsort(omega, kind="stable")
        self._forces[(waves.key, g)] = (omega[order], np.concatenate([done, fresh])[order])
        return self._forces[(waves.key, g)][1]

    def infinite_products(self, waves: Waves, g: float) -> np.ndarray:
        """G_inf (3, m): sum psi_inf V on the top node's quadrature."""
        q = self.quadratures[self.potential[-1][0]]
        V, _ = q.matrices(waves, g)
        return haskind_products(q.potential_inf[None].astype(complex), V)[0]

    def froude_krylov(self, waves: Waves, g: float, rho: float) -> np.ndarray:
        """(m, 3) Froude-Krylov force per unit length and wave amplitude (first node's quadrature)."""
        q = self.quadratures[self.potential[0][0]]
        _, E = q.matrices(waves, g, froude_krylov=True)
        return -rho * g * np.stack([E[0 if MODE_SIGN[j] > 0 else 1] @ q.normals[:, j] for j in range(3)], axis=-1)


def _probe_waves(wave_number, direction_rad) -> Waves:
    """A few of the case's waves spanning its wave numbers and |sin(heading)| (refinement probes)."""
    ks = np.unique(np.quantile(wave_number, [0.0, 0.5, 1.0]))
    s = np.abs(np.sin(direction_rad))
    mus = np.unique(direction_rad[[int(np.argmin(s)), int(np.argmax(s))]])
    return Waves.of(ks, mus)


class FrequencyGrids:
    """The stations of a hull solved on per-station frequency grids: a section solver for
    striptheory.hydro.motions.solve_motions (its ``sectional`` method), built on the first call
    from the conditions it is asked for (module doc)."""

    def __init__(self, sections: Sequence[Section | None], *, rho: float, g: float,
                 tolerance: float = DEFAULT_TOLERANCE, nu_half_beam_top: float = NU_HALF_BEAM_TOP,
                 panels: int | None = None, progress: Callable | None = None, parallel: bool = True):
        if not (np.isfinite(tolerance) and tolerance > 0):
            raise InputError(f"frequency grid tolerance = {tolerance!r}: expected a number > 0 (fraction of the peak)")
        if not (np.isfinite(nu_half_beam_top) and nu_half_beam_top > 0):
            raise InputError(f"nu_half_beam_top = {nu_half_beam_top!r}: expected a number > 0 (omega_e^2 B / 2 g)")
        self.sections = list(sections)
        self.rho, self.g = float(rho), float(g)
        self.tolerance = float(tolerance)
        self.nu_half_beam_top = float(nu_half_beam_top)
        self.fixed_panels = panels is not None
        self.panels = int(panels) if panels is not None else DEFAULT_BODY_PANELS
        self.progress = progress
        self.parallel = parallel
        self.stations: list[list[StationGrid] | None] | None = None   # per station its panel bands

    # -- building the grids -------------------------------------------------------------------

    def build(self, omega_eval: np.ndarray, probe: Waves) -> None:
        """Solve and refine every station's grid for the evaluated encounter frequencies
        ``omega_eval`` (any shape, rad/s, > 0), refining on the probe waves' Haskind forces too."""
        w = np.asarray(omega_eval, dtype=float)
        nu_lo, nu_hi = float(w.min()) ** 2 / self.g, float(w.max()) ** 2 / self.g
        self.stations = []
        self._bands = []                      # (station index, band) in core-call order
        first = {}
        same = identical_sections(self.sections)
        for i, sec in enumerate(self.sections):
            if sec is None:
                self.stations.append(None)
                continue
            if same[i] != i:                  # the same section as an earlier station: its grid
                self.stations.append(self.stations[same[i]])
                continue
            beam = sec.reference_breadth      # a submerged-only section: its overall breadth
            girth = max(polyline_length(c) for c in sec.contours)
            nu_top = min(nu_hi, 2.0 * self.nu_half_beam_top / beam)
            x_top = np.log(self.g * nu_top)
            x_lo = min(np.log(self.g * nu_lo), x_top - MIN_SPAN)
            bands = []
            panels = self.panels
            while True:
                x_hi = min(x_top, np.log(self.g * panels / DEFAULT_BODY_PANELS * RESOLVED_NU_GIRTH / girth))
                if panels >= MAX_GRID_PANELS or self.fixed_panels:
                    x_hi = x_top
                x_hi = max(x_hi, x_lo + MIN_SPAN) if not bands else x_hi
                n = max(STENCIL + 1, int(np.ceil((x_hi - x_lo) / INITIAL_SPACING)) + 1)
                band = StationGrid(index=i, beam=beam, girth=girth, panels=panels, nu_top=np.exp(x_hi) / self.g)
                first[len(self._bands)] = np.sqrt(np.exp(np.linspace(x_lo, x_hi, n)))
                self._bands.append(band)
                bands.append(band)
                if x_hi >= x_top - 1e-12:
                    break
                x_lo, panels = x_hi, 2 * panels
            self.stations.append(bands)
        # the bands' panellings and Rankine influence once for every refinement round
        self._solvers = _core.RadiationGridSolver([list(self.sections[b.index].contours) for b in self._bands],
                                               [b.panels for b in self._bands], True, True,
                                               int(_core.MAX_BODY_PANELS), self.parallel)
        self._solve(first)
        changed = first
        for _ in range(MAX_ROUNDS):
            new = {}
            for b_index in changed:           # a band without new nodes would ask for the same again
                band = self._bands[b_index]
                more = self._refinement(band, probe)
                if more.size and band.omega.size + more.size <= MAX_NODES:
                    new[b_index] = more
                    band.rounds += 1
            if not new:
                break
            self._solve(new)
            changed = new
        for station, bands in enumerate(self.stations):
            if bands is not None:
                flagged = lambda name: np.concatenate([getattr(b, name)[~b.resolved] for b in bands])  # noqa: E731
                warn_unresolved(station, flagged("omega"), flagged("energy_mismatch"),
                                flagged("panel_disagreement"), flagged("body_panels"))

    def _solve(self, frequencies: dict) -> None:
        """One core call for the bands in ``frequencies`` (band index -> omega array)."""
        omegas = [np.asarray(frequencies.get(k, ()), dtype=float) for k in range(len(self._bands))]
        if self.progress is not None:
            self.progress(0, sum(o.size for o in omegas))
        results = self._solvers.solve(omegas, self.rho, self.g, self.parallel)
        for band, result in zip(self._bands, results):
            if result is not None:
                band.add(result)

    def _refinement(self, grid: StationGrid, probe: Waves) -> np.ndarray:
        """New frequencies for a station: midpoints beside every node whose leave-one-out error
        exceeds the tolerance (module doc); also sets its error estimate."""
        x = grid.x
        if x.size < STENCIL + 1:
            return np.zeros(0)
        errors = []
        F = grid.forces_at_nodes(probe, self.g) * grid.omega[:, None, None]
        e_a, e_b, e_F = leave_one_out_errors(x, grid.added_mass, grid.radiation_damping, F)
        for values, e in ((grid.added_mass, e_a), (grid.radiation_damping, e_b)):
            diag = np.abs(values[:, [0, 1, 2], [0, 1, 2]]).max(axis=0)
            scale = np.sqrt(np.outer(diag, diag))
            ok = scale > 1e-12 * max(scale.max(), 1e-300)
            errors.append(np.where(ok, e / np.where(ok, scale, 1.0), 0.0).reshape(x.size, -1))
        peak = np.abs(F).max(axis=(0, 2))
        ok = peak > 1e-12 * max(peak.max(), 1e-300)
        errors.append((e_F / np.where(ok, peak, 1.0)[None, :, None] * ok[None, :, None]).reshape(x.size, -1))
        worst = np.concatenate(errors, axis=1).max(axis=1)
        grid.interpolation_error = float(worst.max() / LEAVE_ONE_OUT_FACTOR)
        bad = np.flatnonzero(worst > LEAVE_ONE_OUT_FACTOR * self.tolerance)
        if bad.size == 0:
            return np.zeros(0)
        intervals = np.unique(np.concatenate([bad - 1, bad]))
        intervals = intervals[(intervals >= 0) & (intervals < x.size - 1)]
        # beside a node the core could not resolve (a gap resonance whose frequency moves with the
        # panel count) halving converges on nothing: those intervals are not refined
        intervals = intervals[grid.resolved[intervals] & grid.resolved[intervals + 1]]
        return np.sqrt(np.exp(0.5 * (x[intervals] + x[intervals + 1])))

    # -- the section solver for solve_motions -------------------------------------------------

    def sectional(self, cond) -> dict:
        """Coefficients and forces of every combination of ``cond`` (a motions.Conditions), arrays
        (S, D, W, station, ...) as solve_motions' exact path gives them."""
        mu = np.radians(cond.direction_deg)
        waves = Waves.of(cond.wave_number, mu)
        if self.stations is None:
            self.build(cond.omega_eval, _probe_waves(cond.wave_number, mu))
        S, D, W = cond.shape
        n_st = len(self.sections)
        # station-major storage (each station's values one block: written and copied whole), handed
        # out as (S, D, W, station, ...) views
        by_station = dict(added_mass=np.zeros((n_st, S, D, W, 3, 3)), radiation_damping=np.zeros((n_st, S, D, W, 3, 3)),
                          froude_krylov_force=np.zeros((n_st, S, D, W, 3), dtype=complex),
                          diffraction_force_haskind=np.zeros((n_st, S, D, W, 3), dtype=complex))
        out = {name: np.moveaxis(values, 0, 3) for name, values in by_station.items()}
        wave = np.broadcast_to(waves.index[None], (S, D, W))
        x_eval = np.log(cond.omega_eval**2)
        # the distinct waves are real waves (k, mu'), mu' with the same sin mu: the forces at them
        # are those of the case's own waves (module doc)
        for s, bands in enumerate(self.stations):
            if bands is None:
                continue
            first = bands[0].index
            if first != s:                    # an identical section's grid: its values
                for values in by_station.values():
                    values[s] = values[first]
                continue
            # first: it builds the first band's wave matrices with the Froude-Krylov part, which
            # the Haskind products then reuse
            out["froude_krylov_force"][..., s, :] = bands[0].froude_krylov(waves, self.g, self.rho)[wave]
            ab, G = self._station_at(bands, x_eval, wave, waves)
            out["added_mass"][..., s, :, :] = ab[..., 0, :, :]
            out["radiation_damping"][..., s, :, :] = ab[..., 1, :, :]
            out["diffraction_force_haskind"][..., s, :] = -1j * self.rho * cond.omega_eval[..., None] * G
        return out

    def _station_at(self, bands: list, x_eval, wave, waves: Waves):
        """a and b (..., 2, 3, 3) [influenced, radiating] and G (..., 3) at the evaluated
        x = ln(omega^2) of the combinations (wave: their distinct-wave indices), band by band, the
        top band's tail above the grid."""
        ab = np.zeros(x_eval.shape + (2, 3, 3))
        G = np.zeros(x_eval.shape + (3,), dtype=complex)
        lower = -np.inf
        for number, grid in enumerate(bands):
            x = grid.x
            top = x[-1]
            last = number == len(bands) - 1
            here = (x_eval > lower) & ((x_eval <= top) | last)
            lower = top
            if not here.any():
                continue
            xe, we = np.minimum(x_eval[here], top), wave[here]
            band_waves = waves
            present = np.zeros(waves.k.size, dtype=bool)
            present[we] = True
            if present.sum() < waves.k.size // 2:     # a band few combinations reach (the top band): their waves
                columns = np.flatnonzero(present)
                we, band_waves = np.searchsorted(columns, we), waves.subset(columns)
            G_nodes = grid.forces_at_nodes(band_waves, self.g)                         # (n, 3, m)
            idx, lw = lagrange_weights(x, xe)
            ab[here] = np.einsum("km,kmpij->kpji", lw, grid.coefficients[idx])
            G[here] = np.einsum("km,kmj->kj", lw, G_nodes[idx, :, we[:, None]])
            above = x_eval[here] > top
            if above.any():
                # r = nu_top / nu: the tail between r = 0 (infinite frequency) and the top three nodes
                r = np.exp(top - x_eval[here][above])
                nodes_r = np.concatenate([[0.0], np.exp(top - x[[-1, -2, -3]])])
                tw = stencil_weights(np.broadcast_to(nodes_r, r.shape + (4,)), r)         # (k, 4)
                stack = lambda inf, v: np.concatenate([inf[None], v[[-1, -2, -3]]])  # noqa: E731
                sub = np.flatnonzero(here)[above]
                flat = lambda arr: arr.reshape((-1,) + arr.shape[x_eval.ndim:])  # noqa: E731
                limit = np.stack([grid.added_mass_inf, np.zeros((3, 3))])                  # a(inf), b = 0
                flat(ab)[sub] = np.einsum("km,mpij->kpji", tw, stack(limit, grid.coefficients))
                G_stack = stack(grid.infinite_products(band_waves, self.g), G_nodes)  # (4, 3, m)
                flat(G)[sub] = np.einsum("km,mjk->kj", tw, G_stack[:, :, we[above]])
        return ab, G

    def sectional_limits(self, omega_low: float):
        """Per station the sectional added mass (n_station, 3, 3) [influenced, radiating] at
        infinite frequency and at ``omega_low`` (rad/s) on its first band's panelling, with the
        panellings kept from the grids (what stations.sectional_limiting_added_mass gives)."""
        if self.stations is None:
            raise InputError("frequency grid: sectional_limits before the grids are built (call sectional first)")
        band_of = {id(b): k for k, b in enumerate(self._bands)}
        omegas = [np.zeros(0)] * len(self._bands)
        for bands in self.stations:
            if bands is not None:
                omegas[band_of[id(bands[0])]] = np.array([float(omega_low)])
        results = self._solvers.solve(omegas, self.rho, self.g, self.parallel)
        inf, low = np.zeros((len(self.sections), 3, 3)), np.zeros((len(self.sections), 3, 3))
        for s, bands in enumerate(self.stations):
            if bands is not None:
                inf[s] = bands[0].added_mass_inf.T
                low[s] = np.asarray(results[band_of[id(bands[0])]]["added_mass"])[0].T
        return inf, low

    @property
    def unresolved(self) -> list:
        """(station, omega_e) of the grid nodes the core flagged (``resolved`` False), in order."""
        return [(station, float(w)) for station, bands in enumerate(self.stations or []) if bands is not None
                for b in bands for w in b.omega[~b.resolved]]

    def summary(self) -> dict:
        """Per station (zero-breadth: 0 / NaN): grid nodes, body panels, top of the resolved range
        (omega_e^2 B / 2 g), the estimated interpolation error (fraction of the peak) and the grid
        nodes the core flagged unresolved (a twin hull's gap resonance, ``resolved`` False)."""
        rows = self.stations or []
        get = lambda f, empty: np.array([f(s) if s is not None else empty for s in rows])  # noqa: E731
        return dict(nodes=get(lambda s: sum(b.omega.size for b in s), 0), panels=get(lambda s: s[-1].panels, 0),
                    nu_half_beam_top=get(lambda s: s[-1].nu_top * s[-1].beam / 2.0, np.nan),
                    interpolation_error=get(lambda s: max(b.interpolation_error for b in s), np.nan),
                    unresolved=get(lambda s: sum(int((~b.resolved).sum()) for b in s), 0))
