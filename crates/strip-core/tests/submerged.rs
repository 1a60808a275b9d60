//! Sections with fully submerged contours (a SWATH's pods, a bulb), and twin hulls, against
//! physics that cannot be fooled: Ogilvie's (1963) equalities for a submerged circular cylinder,
//! the image series of its infinite-frequency added mass, the deep limit rho pi R^2, energy
//! conservation, reciprocity, Haskind, and the large-separation limit of two demihulls.

use num_complex::Complex64 as C64;
use std::f64::consts::{FRAC_PI_2, PI};
use strip_core::*;

mod common;
use common::{box_half, circle_loop, submerged_half_circle};

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

fn fine(n: usize) -> PanelOptions {
    PanelOptions { body_panels: Some(n), max_body_panels: n, ..PanelOptions::default() }
}

#[test]
fn submerged_circle_heave_equals_sway_and_reflects_no_wave() {
    // Ogilvie (1963): a circular cylinder under the free surface has a22 = a33 and b22 = b33 at
    // every frequency, and a beam-sea wave passes it with no reflection (|T| = 1).
    let a0 = RHO * PI;
    for h in [1.5, 2.0, 4.0] {
        let s = SectionSolver::new(&[submerged_half_circle(1.0, h, 40)], PanelOptions::default()).unwrap();
        for nu in [0.05, 0.2, 0.5, 1.0, 2.0] {
            let w = (nu * G).sqrt();
            let r = s.solve(w, &[Wave { k: nu, heading: FRAC_PI_2 }], RHO, G).unwrap();
            let (a, b) = (&r.radiation.added_mass, &r.radiation.damping);
            assert!((a[0][0] - a[1][1]).abs() < 1e-3 * a[1][1], "h={h} nu={nu}: a22 {} vs a33 {}", a[0][0] / a0, a[1][1] / a0);
            assert!((b[0][0] - b[1][1]).abs() < 1e-3 * b[1][1], "h={h} nu={nu}: b22 {} vs b33 {}", b[0][0], b[1][1]);
            for j in 0..2 {
                let flux = r.radiation.energy_flux[j];
                assert!((b[j][j] - flux).abs() < 0.01 * flux, "h={h} nu={nu} dof {j}: damping {} vs energy flux {flux}", b[j][j]);
            }
            let d = &r.diffraction[0];
            let reflection = d.far_field[1].norm();
            let transmission = (C64::new(1.0, 0.0) + d.far_field[0]).norm();
            assert!(reflection < 1e-3, "h={h} nu={nu}: reflection coefficient {reflection}");
            assert!((transmission - 1.0).abs() < 1e-3, "h={h} nu={nu}: |T| = {transmission}");
            for j in 0..2 {
                let scale = d.direct[j].norm().max(d.froude_krylov[j].norm());
                assert!((d.direct[j] - d.haskind[j]).norm() < 5e-3 * scale, "h={h} nu={nu} dof {j}: direct {} vs Haskind {}", d.direct[j], d.haskind[j]);
            }
        }
    }
}

/// a_inf / (rho pi R^2) of a circle of radius R at depth h below phi = 0 (the infinite-frequency
/// free surface): its image is the same circle above, the pair solved by successive images in
/// bipolar coordinates, cosh alpha = h / R: 1 - 2 sum_{n>=1} (-1)^(n+1) sinh^2 alpha / sinh^2((n+1) alpha)
/// (equal in heave and sway).
fn image_series(h_over_r: f64) -> f64 {
    let al = h_over_r.acosh();
    let s: f64 = (1..200).map(|n| (if n % 2 == 1 { 1.0 } else { -1.0 }) * (al.sinh() / ((n + 1) as f64 * al).sinh()).powi(2)).sum();
    1.0 - 2.0 * s
}

#[test]
fn submerged_circle_infinite_frequency_added_mass_matches_the_image_series() {
    let a0 = RHO * PI;
    for h in [1.25, 1.5, 2.0, 4.0, 8.0] {
        let exact = image_series(h);
        let inf = SectionSolver::new(&[submerged_half_circle(1.0, h, 40)], fine(256)).unwrap().infinite_frequency(RHO).unwrap();
        for j in 0..2 {
            let v = inf.added_mass[j][j] / a0;
            assert!((v / exact - 1.0).abs() < 2e-4, "h={h} dof {j}: a_inf {v} vs image series {exact}");
        }
        // the default panelling: within its O(1/N) error
        let inf = SectionSolver::new(&[submerged_half_circle(1.0, h, 40)], PanelOptions::default()).unwrap().infinite_frequency(RHO).unwrap();
        assert!((inf.added_mass[1][1] / a0 / exact - 1.0).abs() < 5e-3, "h={h}: default panelling {} vs {exact}", inf.added_mass[1][1] / a0);
    }
}

#[test]
fn deep_submerged_circle_added_mass_tends_to_rho_pi_r_squared() {
    let a0 = RHO * PI;
    let err = |h: f64, nu: f64| {
        let s = SectionSolver::new(&[submerged_half_circle(1.0, h, 40)], fine(128)).unwrap();
        let r = s.solve((nu * G).sqrt(), &[], RHO, G).unwrap().radiation;
        (r.added_mass[1][1] / a0 - 1.0).abs().max((r.added_mass[0][0] / a0 - 1.0).abs())
    };
    for nu in [0.3, 1.0] {
        let (e4, e32) = (err(4.0, nu), err(32.0, nu));
        assert!(e32 < 2e-3, "nu={nu}: a/(rho pi R^2) - 1 = {e32} at depth 32 R");
        assert!(e32 < e4, "nu={nu}: deeper must be closer to rho pi R^2: {e4} at 4 R, {e32} at 32 R");
    }
}

/// A SWATH-like section: a strut (demihull through the surface) standing on a pod, and a second
/// pod alone (submerged loop) further out; plus a submerged bulb on the centreline.
fn swath_like() -> Vec<Vec<[f64; 2]>> {
    let mut strut_pod = vec![[2.6, 0.0], [2.6, -2.0]];
    // pod of radius 1 centred at (3, -3), from the strut's inner foot round below to its outer one
    for k in 0..=24 {
        let t = PI * (0.5 + 0.2) + (2.0 * PI - 0.4 * PI) * k as f64 / 24.0;
        strut_pod.push([3.0 + t.cos(), -3.0 + t.sin()]);
    }
    strut_pod.push([3.4, 0.0]);
    strut_pod.dedup();
    vec![strut_pod, circle_loop(0.8, 7.0, 2.5, 24), submerged_half_circle(0.5, 2.0, 12)]
}

#[test]
fn mixed_section_conserves_energy_is_reciprocal_and_haskind_holds() {
    // The strut meets its pod in re-entrant corners: the heave damping converges to its energy
    // flux as O(1/N) there (4.6 %, 1.3 %, 0.5 % at 64, 128, 256 panels, 0.5 rad/s), so the check
    // is that the mismatch shrinks with N and is within 1 % at 256 panels.
    let mut prev = [f64::INFINITY; 4];
    for n in [64, 128, 256] {
        let s = SectionSolver::new(&swath_like(), fine(n)).unwrap();
        assert_eq!(s.waterline_points().len(), 4, "only the strut pierces the surface (two points a side)");
        for (iw, w) in [0.5, 1.6].into_iter().enumerate() {
            let r = s.solve(w, &[], RHO, G).unwrap().radiation;
            for j in 0..2 {
                let (b, flux) = (r.damping[j + 1][j + 1], r.energy_flux[j + 1]);
                let e = (b / flux - 1.0).abs();
                // heave converges visibly; roll is within 2e-3 from 64 panels on
                let shrinks = if j == 0 { e < prev[2 * iw + j] } else { e < 2e-3 };
                assert!(shrinks, "w={w} dof {}: energy mismatch {e} at {n} panels ({} before)", j + 1, prev[2 * iw + j]);
                prev[2 * iw + j] = e;
            }
        }
    }
    assert!(prev.iter().all(|&e| e < 0.01), "energy mismatch at 256 panels {prev:?}");
    // Up to nu B / 2 of about 4.5 (1.6 rad/s); at 2.4 rad/s (radiated wave 10.7 m on a 15 m wide
    // section) b24 and b42 still differ by 20 %, 2.3 % and 0.5 % at 128, 256 and 512 panels.
    let s = SectionSolver::new(&swath_like(), fine(256)).unwrap();
    for w in [0.5, 1.0, 1.6] {
        let waves = [Wave { k: w * w / G, heading: FRAC_PI_2 }, Wave { k: 0.7 * w * w / G, heading: 2.5 }];
        let r = s.solve(w, &waves, RHO, G).unwrap();
        let (a, b) = (&r.radiation.added_mass, &r.radiation.damping);
        assert!((r.radiation.energy_flux[0] / b[0][0] - 1.0).abs() < 0.01, "w={w}: sway damping {} vs flux {}", b[0][0], r.radiation.energy_flux[0]);
        assert!((a[0][2] - a[2][0]).abs() < 0.02 * a[0][2].abs(), "w={w}: a24 {} vs a42 {}", a[0][2], a[2][0]);
        assert!((b[0][2] - b[2][0]).abs() < 0.02 * b[0][2].abs(), "w={w}: b24 {} vs b42 {}", b[0][2], b[2][0]);
        for d in &r.diffraction {
            let scale: f64 = d.direct.iter().chain(d.froude_krylov.iter()).map(|v| v.norm()).fold(0.0, f64::max);
            for j in 0..3 {
                assert!((d.direct[j] - d.haskind[j]).norm() < 5e-3 * scale, "w={w} dof {j}: direct {} vs Haskind {}", d.direct[j], d.haskind[j]);
            }
        }
        // beam seas: the scattered energy closes, |R|^2 + |T|^2 = 1
        let d = &r.diffraction[0];
        let e = d.far_field[1].norm_sqr() + (C64::new(1.0, 0.0) + d.far_field[0]).norm_sqr();
        assert!((e - 1.0).abs() < 0.01, "w={w}: |R|^2 + |T|^2 = {e}");
    }
}

#[test]
fn twin_demihulls_far_apart_are_two_independent_hulls() {
    // At infinite frequency (phi = 0 on the surface) the interaction of two boxes decays with
    // their separation d; the pair tends to twice one box on the centreline (same panel density:
    // the demihull's full contour gets twice the centre hull's half-contour panels).
    let single = SectionSolver::new(&[box_half(1.0, 1.0)], fine(128)).unwrap().infinite_frequency(RHO).unwrap();
    let mut prev = [f64::INFINITY; 2];
    for d in [4.0, 16.0, 64.0] {
        let demi = vec![[d / 2.0 - 0.5, 0.0], [d / 2.0 - 0.5, -1.0], [d / 2.0 + 0.5, -1.0], [d / 2.0 + 0.5, 0.0]];
        let twin = SectionSolver::new(&[demi], fine(256)).unwrap().infinite_frequency(RHO).unwrap();
        for j in 0..2 {
            let e = (twin.added_mass[j][j] / (2.0 * single.added_mass[j][j]) - 1.0).abs();
            assert!(e < prev[j], "dof {j}: the interaction must shrink with d: {e} at d = {d}, {} before", prev[j]);
            prev[j] = e;
        }
    }
    assert!(prev[0] < 2e-3 && prev[1] < 2e-3, "d = 64: twin / (2 single) - 1 = {prev:?}");
}

#[test]
fn submerged_contours_are_validated_with_messages() {
    let msg = |c: Vec<Vec<[f64; 2]>>| match SectionSolver::new(&c, PanelOptions::default()) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("accepted {c:?}"),
    };
    // a loop touching the waterline
    let m = msg(vec![vec![[1.0, -1.0], [2.0, 0.0], [3.0, -1.0], [2.0, -2.0]]]);
    assert!(m.contains("point 1") && m.contains("waterline"), "{m}");
    // a loop reaching the centreline
    let m = msg(vec![vec![[0.5, -1.0], [1.0, -2.0], [0.0, -1.5]]]);
    assert!(m.contains("centreline") || m.contains("y = 0"), "{m}");
    // an only-submerged section solves (no waterline points) without NaN
    let s = SectionSolver::new(&[circle_loop(1.0, 3.0, 3.0, 16)], PanelOptions::default()).unwrap();
    assert!(s.waterline_points().is_empty());
    let r = s.solve(1.0, &[], RHO, G).unwrap().radiation;
    assert!(r.added_mass.iter().flatten().all(|v| v.is_finite()) && r.damping[1][1] > 0.0);
}

#[test]
fn gap_resonance_between_twin_boxes_is_answered_and_conserves_energy() {
    // Twin boxes 1 m wide, 1 m deep, 2 m apart: the water between them has a piston resonance
    // (symmetric, heave) near 2.1 rad/s and a sloshing one (antisymmetric, sway) near 3.95 rad/s,
    // whose frequency moves with the panel count. It is physics, not an irregular frequency: every
    // frequency across them must be answered, with damping balancing its waves (measured against
    // the peak damping of the scan: beside the piston mode the heave damping passes near zero).
    let demi = vec![[1.0, 0.0], [1.0, -1.0], [2.0, -1.0], [2.0, 0.0]];
    let s = SectionSolver::new(&[demi], PanelOptions::default()).unwrap();
    let piston = (0..60).map(|i| 1.8 + 0.6 * i as f64 / 59.0);
    let rows: Vec<(f64, RadiationResult)> = piston
        .chain((0..120).map(|i| 3.4 + 1.2 * i as f64 / 119.0))
        .map(|w| (w, s.solve(w, &[], RHO, G).unwrap_or_else(|e| panic!("w={w}: refused: {e}")).radiation))
        .collect();
    for j in 0..2 {
        let peak = rows.iter().map(|(_, r)| r.damping[j][j]).fold(0.0, f64::max);
        let mut off = Vec::new();
        for (w, r) in &rows {
            let (b, flux) = (r.damping[j][j], r.energy_flux[j]);
            assert!(b >= 0.0, "w={w} dof {j}: damping {b}");
            let e = (b - flux).abs() / peak;
            assert!(e < 0.05, "w={w} dof {j}: damping {b} vs energy flux {flux} ({e} of the peak {peak})");
            if e > 0.01 {
                off.push((w, e));
            }
        }
        assert!(off.len() <= 3, "dof {j}: frequencies beyond 1 % of the peak damping: {off:?}");
    }
    let (a_min, a_max) = rows.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, r)| (lo.min(r.added_mass[0][0]), hi.max(r.added_mass[0][0])));
    assert!(a_min < -5000.0 && a_max > 5000.0, "the sloshing resonance swings the sway added mass through zero: {a_min} .. {a_max}");
}

#[test]
fn resolution_breadth_is_the_monohull_of_the_same_panel_density() {
    // A monohull: its waterline beam, as validated. Twin boxes 1 m wide: 2 m, not the overall 4 m.
    // A strut on a pod with a submerged loop beside it: 2 b scaled by (all contours' length) /
    // (the demihull's), since the loop takes its share of the panels.
    let mono = SectionGeometry::new(&[box_half(2.0, 1.0)]).unwrap();
    assert_eq!(mono.resolution_breadth(), mono.waterline_beam());
    assert!(!mono.is_twin());
    let twin = SectionGeometry::new(&[vec![[1.0, 0.0], [1.0, -1.0], [2.0, -1.0], [2.0, 0.0]]]).unwrap();
    assert!(twin.is_twin());
    assert!((twin.waterline_beam() - 4.0).abs() < 1e-12 && (twin.resolution_breadth() - 2.0).abs() < 1e-12);
    let demi = vec![[1.0, 0.0], [1.0, -1.0], [2.0, -1.0], [2.0, 0.0]];
    let with_loop = SectionGeometry::new(&[demi, circle_loop(0.5, 4.0, 2.0, 64)]).unwrap();
    let loop_length = 2.0 * PI * 0.5;
    let expected = 2.0 * (3.0 + loop_length) / 3.0;
    assert!((with_loop.resolution_breadth() / expected - 1.0).abs() < 2e-3, "{} vs {expected}", with_loop.resolution_breadth());
}

#[test]
fn far_field_damping_is_the_near_field_damping_where_resolved() {
    // The damping matrix of the radiated waves, b_jk = rho g^2 / (2 w^3) Re sum A_j conj(A_k),
    // against the near-field (pressure) damping of every resolved frequency of twin boxes and a
    // strut on a pod, off-diagonal sway-roll coupling included; symmetric, positive semi-definite.
    let boxes = vec![[1.0, 0.0], [1.0, -1.0], [2.0, -1.0], [2.0, 0.0]];
    let strut: Vec<[f64; 2]> = vec![[3.0, 0.0], [3.0, -2.0], [2.5, -2.5], [2.5, -3.5], [3.0, -4.0], [4.0, -4.0], [4.5, -3.5], [4.5, -2.5], [4.0, -2.0], [4.0, 0.0]];
    let mut checked = 0;
    for c in [boxes, strut] {
        let s = SectionSolver::new(&[c.clone()], PanelOptions::default()).unwrap();
        for i in 0..40 {
            let w = 0.3 + 3.0 * i as f64 / 39.0;
            let r = s.solve(w, &[], RHO, G).unwrap();
            if !r.resolved {
                continue;
            }
            checked += 1;
            let bf = far_field_damping(&r.radiation.far_field, RHO, G, w);
            let b = &r.radiation.damping;
            for j in 0..3 {
                assert!((bf[j][j] - r.radiation.energy_flux[j]).abs() <= 1e-12 * bf[j][j].abs().max(1e-300));
                for k in 0..3 {
                    assert_eq!(bf[j][k], bf[k][j]);
                    let scale = (bf[j][j] * bf[k][k]).sqrt().max(b[j][j].abs().max(b[k][k].abs()));
                    let floor = ENERGY_FLOOR * w * r.radiation.added_mass[j][j].abs().max(r.radiation.added_mass[k][k].abs());
                    assert!((b[j][k] - bf[j][k]).abs() <= ENERGY_RELATIVE_TOLERANCE * scale + floor, "{c:?} w {w} b{j}{k}: {} vs far field {}", b[j][k], bf[j][k]);
                }
            }
            // sway-roll block: a Gram matrix
            assert!(bf[0][0] >= 0.0 && bf[2][2] >= 0.0 && bf[0][0] * bf[2][2] - bf[0][2] * bf[2][0] >= -1e-9 * bf[0][0] * bf[2][2]);
        }
    }
    assert!(checked > 60, "{checked} resolved frequencies checked");
}

#[test]
fn unresolved_gap_resonances_are_answered_with_far_field_damping_and_flagged() {
    // Twin boxes across their piston and sloshing resonances and on into waves short for the
    // panels (omega^2 / g up to 6.5 per m on 1 m boxes), on a panelling that may not refine (16
    // panels, with Richardson's 8 and without): frequencies that no extrapolation resolves are
    // answered, not refused, flagged `resolved` false, with energy-conserving damping: the
    // N-panel solution that balances its energy, or where none does the far-field damping, its
    // diagonal the energy flux to rounding and positive semi-definite. A single hull on a
    // panelling that cannot refine keeps refusing.
    let demi = vec![[1.0, 0.0], [1.0, -1.0], [2.0, -1.0], [2.0, 0.0]];
    let (mut flagged, mut far_field) = ([0, 0], 0);
    for (case, richardson) in [true, false].into_iter().enumerate() {
        let opts = PanelOptions { body_panels: Some(16), max_body_panels: 16, richardson, ..PanelOptions::default() };
        let s = SectionSolver::new(&[demi.clone()], opts).unwrap();
        for i in 0..200 {
            let w = 1.8 + 6.2 * i as f64 / 199.0;
            let r = s.solve(w, &[], RHO, G).unwrap_or_else(|e| panic!("w={w}: refused: {e}"));
            let rad = &r.radiation;
            assert!(rad.added_mass.iter().flatten().chain(rad.damping.iter().flatten()).all(|v| v.is_finite()));
            let bf = far_field_damping(&rad.far_field, RHO, G, w);
            for j in 0..3 {
                let (b, flux) = (rad.damping[j][j], rad.energy_flux[j]);
                let floor = ENERGY_FLOOR * w * rad.added_mass[j][j].abs().max(if j == 2 { 4.0 * rad.added_mass[0][0].abs() } else { 0.0 });
                assert!(b >= 0.0 && (b - flux).abs() <= ENERGY_RELATIVE_TOLERANCE * b.max(flux) + floor, "w={w} dof {j}: {b} vs {flux}");
            }
            if r.resolved {
                assert!(r.energy_mismatch <= ENERGY_RELATIVE_TOLERANCE && r.extrapolated == richardson);
                continue;
            }
            flagged[case] += 1;
            if rad.damping == bf {
                far_field += 1;
                assert!(r.energy_mismatch.is_finite() && r.energy_mismatch >= 0.0, "w={w}: {}", r.energy_mismatch);
                assert!(bf[0][0] * bf[2][2] >= bf[0][2] * bf[2][0] * (1.0 - 1e-12));
            } else {
                assert!(richardson && !r.extrapolated, "w={w}: a flagged answer is the N-panel one or the far-field damping");
            }
        }
    }
    assert!(flagged[0] > 0 && flagged[1] > 0 && far_field > 0, "the test must reach unresolved frequencies: {flagged:?} flagged, {far_field} far-field");
    let single = SectionSolver::new(&[common::five_point()], PanelOptions { max_body_panels: 32, ..PanelOptions::default() }).unwrap();
    let refused = (0..60).filter(|i| single.solve(0.2 + 0.1 * *i as f64, &[], RHO, G).is_err()).count();
    assert!(refused > 0, "the single hull keeps refusing unresolved frequencies");
}
