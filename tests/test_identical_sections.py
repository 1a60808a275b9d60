"""Identical sections are solved once (geometry.section.identical_sections): a fore-aft symmetric
hull's stations x and -x, a parallel middle body. Sharing must give what solving each station on its
own gives, and sections that differ beyond rounding must not be shared."""

import numpy as np
import pytest

import striptheory as st
from striptheory.geometry.section import IDENTICAL_SECTION_TOLERANCE, Section, identical_sections
from striptheory.hydro import frequency_grid as fg
from striptheory.hydro.motions import encounter_conditions
from striptheory.hydro.stations import section_of, solve_sections

RHO, G = 1025.0, 9.81


def bilge_section(half_beam=1.0, draught=0.8, bulge=0.0):
    t = np.linspace(-np.pi / 2, 0.0, 17)
    return Section([np.column_stack([half_beam * np.cos(t) * (1 + bulge * np.cos(t)), draught * np.sin(t)])])


def test_wigley_stations_pair_fore_and_aft_and_an_asymmetric_hull_has_no_pairs():
    hull = st.Hull.wigley(1, n_stations=21)
    stations = hull.underwater_sections(0.1875)
    same = identical_sections([s.contours for s in stations])
    wet = [i for i, s in enumerate(stations) if s.contours]
    assert (same[wet] >= 0).all() and (same[[i for i in range(21) if i not in wet]] == -1).all()
    # y = B/2 (1 - (2x/L)^2)(1 - (z/T)^2): station i and 20 - i are the same section
    for i in wet:
        assert same[i] == min(i, 20 - i)
    s175 = st.Case.read("hulls/s175/case.toml")
    cut = s175.hull.underwater_sections(s175.draught, s175.trim)
    same = identical_sections([s.contours for s in cut])
    assert np.array_equal(same[same >= 0], np.flatnonzero(same >= 0))


def test_sections_apart_by_more_than_rounding_are_not_shared():
    a = bilge_section()
    b = Section([a.contours[0] * (1.0 + 1e-14)])               # rounding of the same offsets
    c = Section([a.contours[0] * (1.0 + 100 * IDENTICAL_SECTION_TOLERANCE)])
    assert list(identical_sections([a, None, b, c, a])) == [0, -1, 0, 3, 0]


def test_shared_exact_solutions_equal_each_stations_own():
    a, other = bilge_section(), bilge_section(bulge=0.2)
    b = Section([a.contours[0] * (1.0 + 1e-14)])
    omega = np.array([0.4, 1.1, 2.3])
    k = omega**2 / G
    together = solve_sections([a, other, None, b], omega, wave_number=k, heading=150.0, rho=RHO, g=G, parallel=False)
    for station, section in ((1, other), (3, b)):
        alone = solve_sections([section], omega, wave_number=k, heading=150.0, rho=RHO, g=G, parallel=False)
        for name in ("added_mass", "radiation_damping", "diffraction_force", "froude_krylov_force",
                     "waterline_potential", "diffraction_potential", "far_field_amplitude"):
            x, y = together[name].isel(station=station).values, alone[name].isel(station=0).values
            assert np.abs(x - y).max() <= 1e-12 * np.abs(y).max(), name


def test_shared_grids_equal_each_stations_own():
    hull = st.Hull.wigley(1, n_stations=11)
    sections = [section_of(s) for s in hull.underwater_sections(0.1875)]
    cond = encounter_conditions(np.array([0.0, 1.0]), np.array([180.0, 90.0, 30.0]), np.linspace(2.0, 9.0, 12), g=G,
                                length=hull.length)
    shared = fg.FrequencyGrids(sections, rho=RHO, g=G, parallel=False)
    out = shared.sectional(cond)
    assert shared.stations[8] is shared.stations[2]                  # x and -x: one grid
    for station in (2, 8):
        alone = fg.FrequencyGrids([sections[station]], rho=RHO, g=G, parallel=False).sectional(cond)
        for name, values in out.items():
            mine, own = values[:, :, :, station], alone[name][:, :, :, 0]
            assert np.abs(mine - own).max() <= 1e-12 * np.abs(own).max(), (station, name)


@pytest.mark.parametrize("name", ["wigley1"])
def test_a_shipped_symmetric_hull_solves_the_same_with_its_pairs_shared_or_not(name, monkeypatch):
    case = st.Case.read(f"hulls/{name}/case.toml")
    shared = st.solve(case, method="grid")
    import striptheory.hydro.frequency_grid as grid_module
    import striptheory.hydro.motions as motions_module
    import striptheory.hydro.stations as stations_module

    def none_alike(sections):
        return np.array([i if (s is not None and len(s.contours if isinstance(s, Section) else s)) else -1
                         for i, s in enumerate(sections)])
    for module in (grid_module, motions_module, stations_module):
        monkeypatch.setattr(module, "identical_sections", none_alike)
    own = st.solve(case, method="grid")
    assert np.abs(shared.rao.values - own.rao.values).max() <= 1e-10 * np.abs(own.rao.values).max()
