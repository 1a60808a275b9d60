"""The core's radiation-grid entry, `striptheory._core.solve_radiation_grids`, through the binding,
and its kept form `RadiationGridSolver` (sections prepared once, solved in steps).

Radiation only, each station on its own frequency grid and panel count, with the Haskind
quadrature (body potentials per unit velocity at panel midpoints, Richardson weights) and the
infinite-frequency problem. Checked against the core's own diffraction path (`solve_sections`
with incident waves: Haskind and Froude-Krylov forces), against rho pi R^2 / 2 for a half
circle at infinite frequency, serial against parallel and kept against fresh solvers (bitwise). Imports nothing of the
package but its compiled core (the package itself is being reorganised).
"""

from __future__ import annotations

import numpy as np
import pytest

from striptheory import _core

RHO, G = 1025.0, 9.81


def semicircle(radius=1.0, n=60):
    t = np.linspace(-np.pi / 2, 0.0, n + 1)
    y, z = radius * np.cos(t), radius * np.sin(t)
    y[0], z[-1] = 0.0, 0.0
    return [np.column_stack([y, z])]


def box(beam, draught):
    return [np.array([[0.0, -draught], [beam / 2, -draught], [beam / 2, 0.0]])]


def deep_superellipse():
    # |y/b|^p + |z/T|^p = 1, b = 0.3807, T = 4.3154, p = 4.0028: its default panelling gives a
    # negative heave damping at 4.678 rad/s, which the energy check refines away
    th = np.linspace(0.0, np.pi / 2, 20)
    p = 4.0028
    y, z = 0.3807 * np.sin(th) ** (2 / p), -4.3154 * np.cos(th) ** (2 / p)
    y[0], z[-1] = 0.0, 0.0
    return [np.column_stack([y, z])]


def forces_from_quadrature(q, phi, omega, k, heading):
    """Haskind and Froude-Krylov forces of unit-amplitude waves (k, heading) at encounter
    frequency omega from the quadrature: one matrix product over the nodes for all waves."""
    y, z = q["nodes"][:, 0], q["nodes"][:, 1]
    n = q["normals"]
    s = np.sin(heading)[:, None]
    e = np.exp(k[:, None] * z - 1j * k[:, None] * y * s)                     # (wave, node)
    dphi0_dn = 1j * G / np.sqrt(G * k)[:, None] * k[:, None] * e * (n[:, 1] - 1j * s * n[:, 0])
    haskind = -RHO * 1j * omega * (dphi0_dn * q["weights"]) @ phi.T          # (wave, dof)
    froude_krylov = -RHO * G * (e * q["weights"]) @ n
    return haskind, froude_krylov


def test_haskind_and_froude_krylov_from_the_quadrature_equal_the_cores_diffraction_path():
    sections = [semicircle(), box(3.0, 1.2)]
    omegas = np.array([0.7, 1.4, 2.6])
    nu = omegas**2 / G
    k = np.column_stack([nu, nu, 0.6 * nu, 1.7 * nu])
    heading = np.tile([np.pi / 2, np.pi, 2.0, 0.3], (omegas.size, 1))
    ref = _core.solve_sections(sections, omegas, k, heading, RHO, G)
    grids = _core.solve_radiation_grids(sections, [omegas, omegas], RHO, G)
    for s, grid in enumerate(grids):
        assert (grid["body_panels"] == ref["body_panels"][s]).all()
        # (the LU solve with fewer right-hand sides rounds differently: ~1 ulp)
        np.testing.assert_allclose(grid["added_mass"], ref["added_mass"][s], rtol=0, atol=1e-13 * np.abs(ref["added_mass"][s]).max())
        for f, omega in enumerate(omegas):
            q = grid["quadratures"][grid["quadrature_index"][f]]
            phi = q["body_potential"][list(q["frequency_index"]).index(f)]
            fh, fk = forces_from_quadrature(q, phi, omega, k[f], heading[f])
            scale = np.abs(ref["diffraction_force_haskind"][s, f]).max()
            assert np.abs(fh - ref["diffraction_force_haskind"][s, f]).max() <= 1e-12 * scale
            assert np.abs(fk - ref["froude_krylov_force"][s, f]).max() <= 1e-12 * np.abs(ref["froude_krylov_force"][s, f]).max()


def test_stations_have_their_own_grids_panels_and_refinements():
    om = [np.array([0.5, 1.5]), np.array([1.0]), np.array([1.0, 2.0, 4.678])]
    grids = _core.solve_radiation_grids([semicircle(), None, deep_superellipse()], om, RHO, G, panels=[64, None, None])
    assert grids[1] is None
    g0, g2 = grids[0], grids[2]
    assert g0["added_mass"].shape == (2, 3, 3) and g0["far_field_amplitude"].shape == (2, 3, 2)
    assert g0["waterline_potential"].shape == (2, 3, 2) and g0["energy_flux"].shape == (2, 3)
    assert g0["body_panels"].tolist() == [g0["quadratures"][0]["body_panels"]] * 2 and g0["body_panels"][0] >= 64
    # the deep section's last frequency was refined: a second quadrature holds it
    assert g2["body_panels"][2] > g2["body_panels"][0] and g2["quadrature_index"].tolist() == [0, 0, 1]
    q0, q1 = g2["quadratures"]
    assert q0["frequency_index"].tolist() == [0, 1] and q1["frequency_index"].tolist() == [2]
    assert q1["body_potential"].shape == (1, 3, q1["nodes"].shape[0]) and q1["body_potential_inf"].shape == (3, q1["nodes"].shape[0])
    b33 = g2["radiation_damping"][2, 1, 1]
    assert b33 > 0.0, "never a negative heave damping"
    # the radiation force from the quadrature is the added mass and damping of that frequency
    c = -RHO * np.einsum("q,jq,qi->ji", q1["weights"], q1["body_potential"][0], q1["normals"])
    np.testing.assert_allclose(c.real, g2["added_mass"][2], rtol=0, atol=1e-12 * np.abs(g2["added_mass"][2]).max())
    np.testing.assert_allclose(-4.678 * c.imag, g2["radiation_damping"][2], rtol=0, atol=1e-12 * 4.678 * np.abs(g2["added_mass"][2]).max())


def test_infinite_frequency_added_mass_of_a_half_circle_is_half_a_circles():
    grid = _core.solve_radiation_grids([semicircle(2.0)], [np.array([1.0])], RHO, G)[0]
    a = grid["added_mass_inf"]
    assert a[1, 1] == pytest.approx(RHO * np.pi * 4.0 / 2, rel=1e-3)
    assert a[0, 0] == pytest.approx(2 * RHO * 4.0 / np.pi, rel=1e-3)          # sway: 2 rho R^2 / pi
    q = grid["quadratures"][0]
    a_q = -RHO * np.einsum("q,jq,qi->ji", q["weights"], q["body_potential_inf"], q["normals"])
    np.testing.assert_allclose(a_q, a, atol=1e-9 * a[1, 1])


def same(x, y):
    """x and y equal bit for bit: dicts, lists, arrays (dtype too) and scalars."""
    if isinstance(x, dict):
        assert x.keys() == y.keys()
        for key in x:
            same(x[key], y[key])
    elif isinstance(x, list):
        assert len(x) == len(y)
        for u, v in zip(x, y):
            same(u, v)
    elif isinstance(x, np.ndarray):
        assert x.dtype == y.dtype and np.array_equal(x, y)
    else:
        assert x == y


def test_parallel_results_are_bitwise_identical_to_serial():
    sections = [semicircle(), box(2.0, 0.7), None, deep_superellipse()]
    om = [np.linspace(0.3, 3.0, 5), np.array([0.9, 2.2]), np.array([]), np.array([1.2, 4.678])]
    a = _core.solve_radiation_grids(sections, om, RHO, G, parallel=True)
    b = _core.solve_radiation_grids(sections, om, RHO, G, parallel=False)
    same(a, b)


def test_kept_solver_answers_each_call_as_a_fresh_solve_radiation_grids():
    # the panellings (and the refined one the superellipse's 4.678 rad/s builds) are kept between
    # calls: every call's results are those of a separate solve_radiation_grids call, and a
    # station without frequencies in a call is None
    sections = [semicircle(), box(2.0, 0.7), None, deep_superellipse()]
    panels = [64, None, None, None]
    kept = _core.RadiationGridSolver(sections, panels)
    assert len(kept) == 4
    calls = [[np.linspace(0.3, 3.0, 5), np.array([0.9, 2.2]), np.array([]), np.array([4.678])],
             [np.array([]), np.array([1.3]), np.array([]), np.array([1.2, 4.678, 4.5])],
             [np.array([0.4]), np.array([]), np.array([]), np.array([])]]
    for om in calls:
        fresh = _core.solve_radiation_grids(sections, om, RHO, G, panels)
        got = kept.solve(om, RHO, G)
        assert [g is None for g in got] == [o.size == 0 for o in om]
        same([f for f, o in zip(fresh, om) if o.size], [g for g in got if g is not None])
    with pytest.raises(Exception, match="one array per station") as err:
        kept.solve(calls[0][:3], RHO, G)
    assert type(err.value).__name__ == "InputError"
    # a refused call names the station and value, and leaves the kept solver as it was
    with pytest.raises(Exception, match=r"station 1: omega = -1: expected a finite number > 0") as err:
        kept.solve([np.array([1.0]), np.array([-1.0]), np.array([]), np.array([])], RHO, G)
    assert type(err.value).__name__ == "InputError"
    om = [np.array([0.7]), np.array([2.0]), np.array([]), np.array([4.678])]
    same([f for f, o in zip(_core.solve_radiation_grids(sections, om, RHO, G, panels), om) if o.size],
         [g for g in kept.solve(om, RHO, G) if g is not None])


def test_legacy_solve_sections_reports_panels_used_and_refines_only_in_the_validated_range():
    w = np.array([1.0, 4.678])
    empty = np.zeros((2, 0))
    r = _core.solve_sections([deep_superellipse()], w, empty, empty, RHO, G)
    assert r["body_panels"][0, 0] == r["panels"][0]["mid"].shape[0] - (r["panels"][0]["is_lid"]).sum()
    assert r["body_panels"][0, 1] > r["body_panels"][0, 0]
    assert r["radiation_damping"][0, 1, 1, 1] > 0.0
    assert np.isfinite(r["source_strength"][0][0]).all() and np.isnan(r["source_strength"][0][1]).all()
    # beyond omega^2 B / 2g = 6 the caller's panelling is kept and an unresolved one refused
    with pytest.raises(Exception, match="increase the panel count") as err:
        _core.solve_sections([box(10.0, 3.0)], np.array([10.0]), np.zeros((1, 0)), np.zeros((1, 0)), RHO, G)
    assert type(err.value).__name__ == "NumericalError"


def test_unresolvable_station_raises_numerical_error_naming_station_frequency_and_dof():
    five = [np.array([[0.0, -2.7483], [0.3475, -2.0931], [2.3793, -2.8039], [2.7014, -0.2129], [0.2373, 0.0]])]
    with pytest.raises(Exception, match=r"station 1: omega = 3\.666 rad/s: (sway|heave|roll) damping .* after trying 34, 66, 130 body panels") as err:
        _core.solve_radiation_grids([semicircle(), five], [np.array([1.0]), np.array([3.666])], RHO, G, max_panels=128)
    assert type(err.value).__name__ == "NumericalError"
    with pytest.raises(Exception, match="one array per station") as err:
        _core.solve_radiation_grids([semicircle()], [], RHO, G)
    assert type(err.value).__name__ == "InputError"
