"""Station hydrodynamics on frequency grids against the exact-frequency path (the reference).

The grid path solves each station's radiation problems on a grid of its own and gets the exciting
forces from the radiation potentials by the Haskind relation; the exact path solves every exact
encounter frequency with the direct diffraction solution. Their RAOs, coefficients and exciting
forces must agree within 0.2 % of each quantity's peak on the standard cases (Wigley I and the
S-175, every mode, speed and heading, following seas included).
"""

import dataclasses

import numpy as np
import pytest

import striptheory as st
from striptheory import _core
from striptheory.hydro import frequency_grid as fg
from striptheory.hydro.section import DEFAULT_BODY_PANELS
from striptheory.workflow.case import wave_frequency_from_wavelength

RHO, G = 1025.0, 9.81


def semicircle(radius=1.0, n=16):
    theta = np.linspace(-np.pi / 2, 0.0, n)
    return np.column_stack([radius * np.cos(theta), radius * np.sin(theta)])


def box(half_beam=1.0, draught=0.8):
    return np.array([[0.0, -draught], [half_beam, -draught], [half_beam, 0.0]])


def grid_result(contour, omega, panels=DEFAULT_BODY_PANELS):
    return _core.solve_radiation_grids([[contour]], [np.asarray(omega, dtype=float)], RHO, G, [panels], True, True,
                                       int(_core.MAX_BODY_PANELS), False)[0]


@pytest.mark.parametrize("contour", [semicircle(), box()], ids=["semicircle", "box"])
def test_haskind_and_froude_krylov_from_the_quadrature_equal_the_cores_own(contour):
    # the formulas of frequency_grid (module doc) against the core's per-wave results
    omega = np.array([0.6, 1.3, 2.4])
    k = np.array([0.05, 0.4, 1.1, 2.0])
    mu = np.radians([180.0, 150.0, 90.0, 35.0])
    kk, mm = np.meshgrid(k, mu)
    kk, mm = kk.ravel(), mm.ravel()
    r = grid_result(contour, omega)
    station = fg.StationGrid(index=0, beam=2.0, girth=1.0, panels=DEFAULT_BODY_PANELS, nu_top=10.0)
    station.add(r)
    waves = fg.Waves(k=kk, heading=mm, index=np.arange(kk.size))
    haskind = -1j * RHO * omega[:, None, None] * station.forces_at_nodes(waves, G)     # (omega, 3, waves)
    core = _core.solve_sections([[contour]], omega, np.tile(kk, (omega.size, 1)), np.tile(mm, (omega.size, 1)),
                                RHO, G, None, True, True, False)
    expected = np.swapaxes(core["diffraction_force_haskind"][0], -1, -2)   # (omega, 3, waves)
    np.testing.assert_allclose(haskind, expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())
    fk = station.froude_krylov(waves, G, RHO)                                           # (waves, 3)
    np.testing.assert_allclose(fk, core["froude_krylov_force"][0, 0], rtol=1e-10,
                               atol=1e-12 * np.abs(fk).max())


def standard_case(name, n_headings=13, n_wavelengths=60, froude=(0.0, 0.1333, 0.2667, 0.4)):
    """The standard case (PDStrip's grid): 4 speeds, headings 0..180, lambda/L 3 -> 0.25."""
    case = st.Case.read(f"hulls/{name}/case.toml")
    L = case.hull.length
    ratios = np.linspace(3.0, 0.25, n_wavelengths)
    return dataclasses.replace(case, speeds=np.array(froude) * np.sqrt(case.g * L),
                               wave_directions=np.linspace(0.0, 180.0, n_headings),
                               omega=np.sort(wave_frequency_from_wavelength(ratios * L, case.g)), fins=[])


@pytest.fixture(scope="module", params=["wigley1", "s175"])
def both_paths(request):
    if request.param == "wigley1":
        case = standard_case("wigley1")
    else:  # the S-175 at its service range, fewer headings and wavelengths (the exact path is slow)
        case = standard_case("s175", n_headings=7, n_wavelengths=30, froude=(0.0, 0.1, 0.2, 0.3))
    return request.param, st.solve(case, method="grid"), st.solve(case, method="exact")


def relative_to_peak(grid, exact, dims):
    """max |grid - exact| over the cases, divided by the peak |exact| (per entry of ``dims``)."""
    peak = np.abs(exact).max(axis=dims, keepdims=True)
    return np.abs(grid - exact).max(axis=dims, keepdims=True) / np.where(peak > 0, peak, 1.0)


def test_grid_raos_within_0p2_percent_of_the_exact_paths_peak_every_mode_speed_and_heading(both_paths):
    name, grid, exact = both_paths
    assert (exact.omega_e.values < 0).any(), "following seas must be in the comparison"
    for dof in exact.dof.values:
        e, g_ = exact.rao.sel(dof=dof).values, grid.rao.sel(dof=dof).values
        error = np.abs(g_ - e).max() / np.abs(e).max()
        print(f"{name} rao {dof}: {error:.2e} of the peak {np.abs(e).max():.3g}")
        assert error < 2e-3, f"{name} {dof}: {error:.2e}"


def test_grid_exciting_forces_within_0p2_percent_of_the_exact_paths_peak(both_paths):
    name, grid, exact = both_paths
    for var in ("excitation_force", "froude_krylov_force", "diffraction_force"):
        error = relative_to_peak(grid[var].values, exact[var].values, (0, 1, 2)).ravel()
        print(f"{name} {var}: {np.round(error, 5)}")
        assert error.max() < 2e-3, f"{name} {var}: {error}"


def test_grid_coefficients_within_0p2_percent_of_the_exact_paths_diagonal_peaks(both_paths):
    # each entry against the geometric mean of its diagonal peaks (couplings that vanish by
    # symmetry, heave-roll say, have only rounding to compare)
    name, grid, exact = both_paths
    for var in ("added_mass", "radiation_damping"):
        e, g_ = exact[var].values, grid[var].values
        diag = np.abs(e[..., range(6), range(6)]).max(axis=(0, 1, 2))
        scale = np.sqrt(np.outer(diag, diag))
        error = np.abs(g_ - e).max(axis=(0, 1, 2)) / np.where(scale > 0, scale, 1.0)
        print(f"{name} {var}: worst {error.max():.2e} at {np.unravel_index(np.argmax(error), error.shape)}")
        assert error.max() < 2e-3, f"{name} {var}: {error.max():.2e}"


def test_grid_path_reports_its_grids(both_paths):
    name, grid, _ = both_paths
    wet = grid.attrs["grid_nodes"] > 0
    assert grid.attrs["method"] == "grid" and wet.sum() > 10
    assert np.all(grid.attrs["grid_interpolation_error"][wet] < 10 * grid.attrs["grid_tolerance"])
    assert np.all(grid.attrs["grid_panels"][wet] >= DEFAULT_BODY_PANELS)


def test_reported_interpolation_error_bounds_the_actual_one_against_exact_solves():
    # S-175 stations: the coefficients interpolated from each grid at 60 frequencies spread over the
    # resolved range, against solves there (the grid's own panelling), each entry over the
    # geometric mean of its diagonal peaks: the error never exceeds the station's estimate, and the
    # estimate stays within the tolerance asked for
    from striptheory.geometry.section import Section
    from striptheory.hydro import motions
    from striptheory.hydro.stations import solve_sections

    case = st.Case.read("hulls/s175/case.toml")
    wet = [s for s in case.hull.underwater_sections(case.draught) if s.contours][::4]
    sections = [Section(s.contours) for s in wet]
    tolerance = 1e-3
    grids = fg.FrequencyGrids(sections, rho=RHO, g=G, tolerance=tolerance)
    cond = motions.encounter_conditions([0.0, 8.0], [180.0, 90.0, 30.0], np.linspace(0.2, 1.6, 40), g=G, length=175.0)
    out = grids.sectional(cond)
    flat = cond.omega_eval.ravel()
    unique = np.unique(flat)
    omega = unique[np.linspace(0, unique.size - 1, 60).astype(int)]
    pick = [int(np.argmin(np.abs(flat - w))) for w in omega]
    for s, bands in enumerate(grids.stations):
        inside = omega**2 <= bands[-1].nu_top * G
        estimate = max(b.interpolation_error for b in bands)
        assert estimate <= tolerance
        # the reference on the grid's own panel bands: interpolation error only
        band = np.searchsorted([b.omega[-1] for b in bands], omega).clip(0, len(bands) - 1)
        reference = {name: np.zeros((omega.size, 3, 3)) for name in ("added_mass", "radiation_damping")}
        for number, b in enumerate(bands):
            rows = np.flatnonzero(band == number)
            if rows.size:
                solved = solve_sections([sections[s]], omega[rows], rho=RHO, g=G, panels=b.panels)
                for name in reference:
                    reference[name][rows] = solved[name].values[0]
        for name in ("added_mass", "radiation_damping"):
            exact = np.swapaxes(reference[name], -1, -2)                     # [influenced, radiating]
            got = out[name].reshape(-1, len(sections), 3, 3)[pick, s]
            diag = np.abs(exact[:, [0, 1, 2], [0, 1, 2]]).max(axis=0)
            scale = np.sqrt(np.outer(diag, diag))
            error = (np.abs(got - exact) / np.where(scale > 0, scale, 1.0))[inside].max()
            assert error <= estimate, f"station {s} {name}: {error:.2e} > estimate {estimate:.2e}"


def test_limiting_added_mass_on_the_grids_kept_panellings_equals_fresh_solves():
    # the zero-speed limits the grid path's solve reports come from the grids' kept panellings
    # (FrequencyGrids.sectional_limits): bit for bit what separate solves of each station give, on
    # a hull with identical sections (Wigley I) and one without (the S-175)
    from striptheory.geometry.section import Section
    from striptheory.hydro import motions
    from striptheory.hydro.stations import sectional_limiting_added_mass

    for name in ("wigley1", "s175"):
        case = st.Case.read(f"hulls/{name}/case.toml")
        stations = case.hull.underwater_sections(case.draught)
        grids = fg.FrequencyGrids([Section(s.contours) if s.contours else None for s in stations], rho=RHO, g=G)
        grids.sectional(motions.encounter_conditions([0.0, 6.0], [180.0, 60.0], np.linspace(0.3, 2.0, 12), g=G,
                                                     length=case.hull.length))
        low = 1e-3 * 0.05 * np.sqrt(G / case.hull.length)
        inf, at_low = grids.sectional_limits(low)
        inf_fresh, low_fresh = sectional_limiting_added_mass([s.contours for s in stations], rho=RHO, g=G,
                                                             omega_low=low)
        assert np.abs(inf).max() > 0 and np.array_equal(inf, inf_fresh) and np.array_equal(at_low, low_fresh)


def test_leave_one_out_errors_are_those_of_interpolating_each_node_from_its_nearest_others():
    # against numpy's polynomial fit through the STENCIL nearest other nodes (in index; a tie to the
    # lower side), every inner node of uneven grids; zero for a polynomial the stencil reproduces
    rng = np.random.default_rng(3)
    for n in (fg.STENCIL + 1, fg.STENCIL + 2, 15, 40):
        x = np.cumsum(rng.uniform(0.2, 1.0, n))
        v = np.sin(x) + 0.1 * x**2
        got = fg.leave_one_out_errors(x, v)
        assert got[0] == got[-1] == 0.0
        for i in range(1, n - 1):
            order = sorted((j for j in range(n) if j != i), key=lambda j: (abs(j - i), j > i))[:fg.STENCIL]
            fit = np.polynomial.Polynomial.fit(x[order], v[order], fg.STENCIL - 1)
            assert got[i] == pytest.approx(abs(fit(x[i]) - v[i]), rel=1e-6, abs=1e-12)
        exact = fg.leave_one_out_errors(x, np.polyval(rng.normal(size=fg.STENCIL), x))
        assert np.abs(exact).max() < 1e-9 * np.abs(np.polyval(np.ones(fg.STENCIL), x)).max()
