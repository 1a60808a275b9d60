//! The radiation-grid ingredients of the core: the Haskind quadrature (body potentials per unit
//! velocity at panel midpoints with Richardson weights), the infinite-frequency problem, the
//! energy check with its refinement, and the per-station grid batch.

use num_complex::Complex64 as C64;
use std::f64::consts::{FRAC_PI_2, PI};
use strip_core::*;

mod common;
use common::{box_half, deep_superellipse, five_point, semicircle};

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

fn twin_hull() -> Vec<[f64; 2]> {
    vec![[0.5, 0.0], [0.6, -0.4], [1.0, -0.5], [1.4, -0.4], [1.5, 0.0]]
}

fn max_norm(v: &[C64]) -> f64 {
    v.iter().map(|x| x.norm()).fold(0.0, f64::max)
}

/// Haskind and Froude-Krylov forces of a unit-amplitude wave (k, heading) at encounter
/// frequency w, formed from a quadrature and the body potentials on it, as Python forms them.
fn forces_from_quadrature(q: &Quadrature, phi: &[Vec<C64>; 3], w: f64, wave: Wave) -> ([C64; 3], [C64; 3]) {
    let (k, s) = (wave.k, wave.heading.sin());
    let amp = C64::new(0.0, G / (G * k).sqrt()); // phi_0 = (i g / w0) e^{k z - i k y sin mu}
    let i = C64::new(0.0, 1.0);
    let mut fh = [C64::new(0.0, 0.0); 3];
    let mut fk = [C64::new(0.0, 0.0); 3];
    for (n, (&[y, z], nrm)) in q.nodes.iter().zip(&q.normals).enumerate() {
        let e = C64::from_polar((k * z).exp(), -k * y * s);
        let dphi0_dn = amp * e * k * C64::new(nrm[1], -s * nrm[0]); // grad phi_0 . (n_y, n_z)
        for j in 0..3 {
            fh[j] += -RHO * i * w * q.weights[n] * phi[j][n] * dphi0_dn;
            fk[j] += -RHO * G * q.weights[n] * e * nrm[j];
        }
    }
    (fh, fk)
}

#[test]
fn haskind_and_froude_krylov_forces_from_the_exported_quadrature_equal_the_cores_own() {
    // Several waves per frequency: beam and head seas, and k != w^2/g (forward speed).
    for contours in [vec![semicircle(40)], vec![box_half(2.0, 1.0)], vec![twin_hull()]] {
        for richardson in [true, false] {
            let s = SectionSolver::new(&contours, PanelOptions { richardson, ..PanelOptions::default() }).unwrap();
            for w in [0.8, 1.6, 2.5] {
                let nu = w * w / G;
                let waves = [
                    Wave { k: nu, heading: FRAC_PI_2 },
                    Wave { k: nu, heading: PI },
                    Wave { k: 0.6 * nu, heading: 2.0 },
                    Wave { k: 1.7 * nu, heading: 0.3 },
                ];
                let with_waves = s.solve(w, &waves, RHO, G).unwrap();
                // the Python path: a radiation-only solve, then the quadrature of its panelling
                let rad = s.solve(w, &[], RHO, G).unwrap();
                assert_eq!(rad.body_panels, with_waves.body_panels);
                let q = s.panelling_with(rad.body_panels).unwrap().quadrature();
                for j in 0..3 {
                    assert_eq!(rad.radiation.body_potential[j].len(), q.len());
                    let d = max_norm(&rad.radiation.body_potential[j].iter().zip(&with_waves.radiation.body_potential[j]).map(|(a, b)| a - b).collect::<Vec<_>>());
                    assert!(d <= 1e-13 * max_norm(&rad.radiation.body_potential[j]), "dof {j}: potentials with and without waves differ by {d:e}");
                }
                for (wave, d) in waves.iter().zip(&with_waves.diffraction) {
                    let (fh, fk) = forces_from_quadrature(q, &rad.radiation.body_potential, w, *wave);
                    let scale = max_norm(&d.haskind).max(max_norm(&d.froude_krylov));
                    for j in 0..3 {
                        assert!((fh[j] - d.haskind[j]).norm() <= 1e-12 * scale, "w {w} {wave:?} dof {j}: Haskind {} vs core {}", fh[j], d.haskind[j]);
                        assert!((fk[j] - d.froude_krylov[j]).norm() <= 1e-12 * scale, "w {w} {wave:?} dof {j}: FK {} vs core {}", fk[j], d.froude_krylov[j]);
                    }
                }
            }
        }
    }
}

#[test]
fn added_mass_and_damping_from_the_quadrature_equal_the_cores_own() {
    // a_ij - i b_ij / w = -rho sum_q weight_q phi_j,q normal_i,q (phi per unit velocity)
    let s = SectionSolver::new(&[box_half(3.0, 1.2)], PanelOptions::default()).unwrap();
    for w in [0.5, 1.5, 3.0] {
        let r = s.solve(w, &[], RHO, G).unwrap().radiation;
        let q = s.quadrature();
        for i in 0..3 {
            for j in 0..3 {
                let c: C64 = (0..q.len()).map(|n| r.body_potential[j][n] * (-RHO * q.weights[n] * q.normals[n][i])).sum();
                let scale = r.added_mass[i][i].abs().max(r.added_mass[j][j].abs());
                assert!((c.re - r.added_mass[i][j]).abs() <= 1e-12 * scale, "w {w} a{i}{j}: {} vs {}", c.re, r.added_mass[i][j]);
                assert!((-w * c.im - r.damping[i][j]).abs() <= 1e-12 * w * scale, "w {w} b{i}{j}: {} vs {}", -w * c.im, r.damping[i][j]);
            }
        }
    }
}

#[test]
fn quadrature_weights_are_richardson_factors_times_panel_lengths_and_sum_to_the_girth() {
    // The weights integrate 1 over the whole (mirrored) contour: 2 L(N) - L(N/2) ~ the girth
    // of the half circle pi R, twice over; nodes are port midpoints, then their mirrors.
    let s = SectionSolver::new(&[semicircle(200)], PanelOptions::default()).unwrap();
    let q = s.quadrature();
    let p = s.panelling(0).unwrap();
    let (nf, nc) = (p.fine.n_body(), p.coarse.as_ref().unwrap().n_body());
    assert_eq!(q.len(), 2 * (nf + nc));
    let total: f64 = q.weights.iter().sum();
    // (inscribed chords fall short of the arc by O(1/N^2), which the extrapolation doubles:
    // measured +1.4e-4)
    assert!((total / PI - 1.0).abs() < 3e-4, "extrapolated girth {total} vs pi");
    for k in 0..nf {
        assert_eq!(q.nodes[nf + k], [-q.nodes[k][0], q.nodes[k][1]]);
        assert_eq!(q.weights[k], 2.0 * p.fine.panels.body[k].length);
    }
    assert_eq!(q.weights[2 * nf], -p.coarse.as_ref().unwrap().panels.body[0].length);
}

#[test]
fn semicircle_heave_added_mass_at_infinite_frequency_is_half_a_circles() {
    // phi = 0 on z = 0: the odd image of the half circle makes a whole circle translating
    // vertically, added mass rho pi R^2, so a33(inf) = rho pi R^2 / 2 exactly. O(1/N^2) after
    // extrapolation: measured 3.9e-4 at the default panelling, 9.4e-5 at 64, 2.3e-5 at 128.
    let exact = RHO * PI / 2.0;
    let err = |n: usize| {
        let s = SectionSolver::new(&[semicircle(200)], PanelOptions { body_panels: Some(n), ..PanelOptions::default() }).unwrap();
        (s.infinite_frequency(RHO).unwrap().added_mass[1][1] / exact - 1.0).abs()
    };
    let e: Vec<f64> = [32, 64, 128].iter().map(|&n| err(n)).collect();
    assert!(e[0] < 1e-3 && e[2] < 5e-5, "{e:?}");
    assert!(e[1] < 0.35 * e[0] && e[2] < 0.35 * e[1], "error must fall like 1/N^2: {e:?}");
}

#[test]
fn semicircle_sway_added_mass_at_infinite_frequency_equals_its_fourier_series() {
    // Odd image in z: the lower half sways with +1, the upper with -1, so on r = R (angle t
    // from +y) dphi/dr = -cos t sgn(sin t) = sum_{n even} b_n sin(n t), b_n = -4n / (pi (n^2-1)),
    // phi(R, t) = -sum (R/n) b_n sin(n t), and a22 = -rho int_lower phi n_y R dt
    //   = rho R^2 (8/pi) sum_{n even} n / (n^2 - 1)^2   (= 2 rho R^2 / pi: the sum telescopes to 1/4).
    let series: f64 = (1..200_000).map(|m| (2 * m) as f64).map(|n| n / (n * n - 1.0).powi(2)).sum::<f64>() * 8.0 / PI;
    assert!((series - 2.0 / PI).abs() < 1e-9, "series {series}");
    let exact = RHO * series;
    let s = SectionSolver::new(&[semicircle(200)], PanelOptions::default()).unwrap();
    let a = s.infinite_frequency(RHO).unwrap().added_mass;
    assert!((a[0][0] / exact - 1.0).abs() < 1e-3, "a22(inf) {} vs {exact} (measured 4.0e-4)", a[0][0]);
    // Roll about the centre of a circle moves no water: n4 = y n_z - z n_y = 0 on the body.
    assert!(a[2][2].abs() < 1e-9 * RHO && a[0][2].abs() < 1e-6 * RHO && a[2][0].abs() < 1e-6 * RHO, "{a:?}");
}

#[test]
fn lewis_form_heave_added_mass_at_infinite_frequency_equals_the_conformal_mapping_value() {
    // y + i z = (1 + a1) cos t + a3 cos 3t + i ((1 - a1) sin t - a3 sin 3t), t in [-pi/2, 0]:
    // the odd image is the body of the map zeta + a1/zeta + a3/zeta^3 translating vertically,
    // added mass rho pi [(1 + a1)^2 + 3 a3^2] (Lewis 1929), half of it for the half body.
    let (a1, a3) = (0.25, 0.05);
    let pts: Vec<[f64; 2]> = (0..=120)
        .map(|k| {
            let t = -FRAC_PI_2 * (1.0 - k as f64 / 120.0);
            let p = [(1.0 + a1) * t.cos() + a3 * (3.0 * t).cos(), (1.0 - a1) * t.sin() - a3 * (3.0 * t).sin()];
            [if k == 0 { 0.0 } else { p[0] }, if k == 120 { 0.0 } else { p[1] }]
        })
        .collect();
    let exact = RHO * PI / 2.0 * ((1.0 + a1).powi(2) + 3.0 * a3 * a3);
    let s = SectionSolver::new(&[pts], PanelOptions { body_panels: Some(64), ..PanelOptions::default() }).unwrap();
    let a33 = s.infinite_frequency(RHO).unwrap().added_mass[1][1];
    assert!((a33 / exact - 1.0).abs() < 5e-4, "a33(inf) {a33} vs {exact}");
}

#[test]
fn infinite_frequency_potentials_reproduce_a_inf_and_are_the_high_frequency_limit() {
    let s = SectionSolver::new(&[semicircle(200)], PanelOptions { body_panels: Some(128), max_body_panels: 128, ..PanelOptions::default() }).unwrap();
    let inf = s.infinite_frequency(RHO).unwrap();
    let q = s.quadrature();
    for i in 0..3 {
        for j in 0..3 {
            let a: f64 = (0..q.len()).map(|n| -RHO * q.weights[n] * inf.body_potential[j][n] * q.normals[n][i]).sum();
            assert!((a - inf.added_mass[i][j]).abs() <= 1e-12 * RHO, "a{i}{j}: {a} vs {}", inf.added_mass[i][j]);
        }
    }
    // phi_j(w) per unit velocity tends to the real phi_j(inf) as nu R grows (like 1/nu).
    for j in [0, 1] {
        let gap: Vec<f64> = [8.0, 16.0, 32.0, 64.0]
            .iter()
            .map(|x: &f64| {
                let r = s.solve((x * G).sqrt(), &[], RHO, G).unwrap();
                assert_eq!(r.body_panels, s.n_body());
                let d: Vec<C64> = r.radiation.body_potential[j].iter().zip(&inf.body_potential[j]).map(|(a, b)| a - b).collect();
                max_norm(&d) / inf.body_potential[j].iter().map(|v| v.abs()).fold(0.0, f64::max)
            })
            .collect();
        // measured sway 0.71, 0.40, 0.23, 0.12 (largest near the waterline)
        assert!(gap.windows(2).all(|p| p[1] < 0.7 * p[0]), "dof {j}: |phi(w) - phi(inf)| / |phi(inf)| = {gap:?}");
    }
}

#[test]
fn added_mass_approaches_its_infinite_frequency_value_monotonically() {
    // a(w) - a(inf) ~ C / nu: the gap shrinks at every doubling of nu B/2 from 4 to 32 and
    // roughly halves at the last (measured semicircle heave 0.136, 0.061, 0.027, 0.0137).
    for (contour, half_beam) in [(semicircle(200), 1.0), (box_half(3.0, 1.0), 1.5)] {
        let s = SectionSolver::new(&[contour], PanelOptions::default()).unwrap();
        let inf = s.infinite_frequency(RHO).unwrap().added_mass;
        let dofs: &[usize] = if half_beam == 1.0 { &[0, 1] } else { &[0, 1, 2] };
        for &j in dofs {
            let gap: Vec<f64> = [4.0, 8.0, 16.0, 32.0]
                .iter()
                .map(|x: &f64| {
                    let a = s.solve((x * G / half_beam).sqrt(), &[], RHO, G).unwrap().radiation.added_mass[j][j];
                    (a - inf[j][j]).abs() / inf[j][j]
                })
                .collect();
            assert!(gap.windows(2).all(|p| p[1] < p[0]), "half beam {half_beam} dof {j}: gaps {gap:?}");
            assert!(gap[3] < 0.7 * gap[2] && gap[3] < 0.11, "half beam {half_beam} dof {j}: gaps {gap:?}");
        }
    }
}

#[test]
fn infinite_frequency_added_mass_is_symmetric_to_discretisation_error() {
    // a24(inf) = a42(inf) for the exact solution; the collocation's asymmetry shrinks with N
    // (box 3 m x 1 m: measured 6.6e-3, 3.8e-3, 1.4e-3, 4.8e-4 at 32..256 panels).
    let asym: Vec<f64> = [32, 64, 128, 256]
        .iter()
        .map(|&n| {
            let s = SectionSolver::new(&[box_half(3.0, 1.0)], PanelOptions { body_panels: Some(n), ..PanelOptions::default() }).unwrap();
            let a = s.infinite_frequency(RHO).unwrap().added_mass;
            assert_eq!(a[1][0], 0.0, "heave decouples from the antisymmetric modes");
            assert!(a.iter().flatten().all(|v| v.is_finite()) && a[0][0] > 0.0 && a[1][1] > 0.0 && a[2][2] > 0.0);
            (a[0][2] - a[2][0]).abs() / a[0][2].abs()
        })
        .collect();
    assert!(asym.windows(2).all(|p| p[1] < p[0]) && asym[0] < 0.01 && asym[3] < 1e-3, "{asym:?}");
}

#[test]
fn validated_shapes_pass_the_energy_check_unrefined_and_unchanged() {
    // Semicircle and boxes of B/T = 1..8, omega^2 B/2g from 0.01 to 6: every frequency is
    // answered by the requested panelling, bitwise as the unchecked solve of that panelling
    // (negative diagonal damping within rounding of zero returned as 0).
    let shapes = [semicircle(100), semicircle(10), box_half(2.0, 2.0), box_half(2.0, 1.0), box_half(2.0, 0.5), box_half(2.0, 0.25)];
    for richardson in [true, false] {
        for c in &shapes {
            let s = SectionSolver::new(&[c.clone()], PanelOptions { richardson, ..PanelOptions::default() }).unwrap();
            for i in 0..40 {
                let x = 0.01 * 600f64.powf(i as f64 / 39.0);
                let w = (x * G).sqrt(); // B = 2
                let r = s.solve(w, &[], RHO, G).unwrap_or_else(|e| panic!("{c:?} x {x}: {e}"));
                assert_eq!(r.body_panels, s.n_body(), "{c:?} at omega^2 B/2g = {x} was refined");
                // bitwise the unchecked solve, but for a diagonal damping within rounding of zero
                // and negative (the semicircle's roll: exactly 0), which is returned as 0
                let mut unchecked = s.panelling(0).unwrap().solve(w, &[], RHO, G).unwrap();
                for j in 0..3 {
                    unchecked.radiation.damping[j][j] = unchecked.radiation.damping[j][j].max(0.0);
                }
                // the checked solve measures its near/far-field disagreement (within the check's)
                assert!(r.resolved && r.energy_mismatch <= ENERGY_RELATIVE_TOLERANCE, "{c:?} x {x}: {}", r.energy_mismatch);
                unchecked.energy_mismatch = r.energy_mismatch;
                assert_eq!(r, unchecked);
            }
        }
    }
}

#[test]
fn deep_narrow_section_heave_damping_is_refined_to_agree_with_its_energy_flux() {
    // At the default panelling the near-field heave damping is -9.4e-3 (flux 2.6e-3): refused
    // and solved again with 64 panels: 8.6e-4, flux 3.1e-3, both ~2e-6 of omega a33 (1570), the
    // resolution the floor grants (converged: 2.64e-3 at 1024 panels).
    let w = 4.678;
    let s = SectionSolver::new(&[deep_superellipse()], PanelOptions::default()).unwrap();
    let unchecked = s.panelling(0).unwrap().solve(w, &[], RHO, G).unwrap().radiation;
    assert!(unchecked.damping[1][1] < 0.0, "the defect: {}", unchecked.damping[1][1]);
    let r = s.solve(w, &[], RHO, G).unwrap();
    assert!(r.body_panels > s.n_body(), "not refined");
    let rad = &r.radiation;
    let (b, flux) = (rad.damping[1][1], rad.energy_flux[1]);
    assert!(b > 0.0, "heave damping {b}");
    assert!((b - flux).abs() <= ENERGY_RELATIVE_TOLERANCE * flux + ENERGY_FLOOR * w * rad.added_mass[1][1], "{b} vs {flux}");
    // sway and roll are well resolved: within 1 % of their fluxes
    for j in [0, 2] {
        assert!((rad.damping[j][j] / rad.energy_flux[j] - 1.0).abs() < 0.01, "dof {j}: {} vs {}", rad.damping[j][j], rad.energy_flux[j]);
    }
}

#[test]
fn five_point_section_roll_is_refused_up_to_512_panels_and_resolved_at_1024() {
    // Roll damping of this section is 4e-4 of omega a44; near-field -1.7e3 at the default
    // panelling (flux 1.4e4), -6.9 at 512 (flux 25), 18.4 at 1024 (flux 27.0).
    let w = 3.666;
    let s = SectionSolver::new(&[five_point()], PanelOptions::default()).unwrap();
    match s.solve(w, &[], RHO, G) {
        Err(CoreError::Numerical(m)) => {
            for part in ["omega = 3.666", "roll damping", "energy flux", "negative", "after trying 34, 66, 130, 258, 514 body panels"] {
                assert!(m.contains(part), "{part:?} missing from: {m}");
            }
        }
        other => panic!("expected a numerical error, got {:?}", other.map(|r| r.radiation.damping)),
    }
    // through the batch the message names the station
    let solvers = prepare_sections(&[None, Some(vec![five_point()])], PanelOptions::default(), false).unwrap();
    match solve_radiation_grid(&solvers, &[vec![], vec![w]], RHO, G, false) {
        Err(CoreError::Numerical(m)) => assert!(m.starts_with("station 1: omega = 3.666"), "{m}"),
        other => panic!("{:?}", other.map(|_| ())),
    }
    let s = SectionSolver::new(&[five_point()], PanelOptions { max_body_panels: 1024, ..PanelOptions::default() }).unwrap();
    let r = s.solve(w, &[], RHO, G).unwrap();
    assert!(r.body_panels > 1000 && r.radiation.damping[2][2] > 0.0, "{} panels: {:?}", r.body_panels, r.radiation.damping);
}

#[test]
fn radiation_grid_batch_is_bitwise_identical_serial_and_parallel() {
    // Stations with their own frequencies and panel counts, one that refines (the deep section).
    let secs = vec![Some(vec![semicircle(20)]), None, Some(vec![deep_superellipse()]), Some(vec![twin_hull()])];
    let opts = [PanelOptions::default(), PanelOptions::default(), PanelOptions::default(), PanelOptions { body_panels: Some(48), ..PanelOptions::default() }];
    let om = vec![vec![0.4, 1.1, 2.9], vec![1.0], vec![1.0, 4.678], vec![0.7, 1.9, 2.4, 3.1]];
    let run = |parallel| {
        let solvers = prepare_sections_with(&secs, &opts, parallel).unwrap();
        solve_radiation_grid(&solvers, &om, RHO, G, parallel).unwrap()
    };
    let (a, b) = (run(true), run(false));
    assert!(a[1].is_none());
    assert_eq!(a, b);
    let deep = a[2].as_ref().unwrap();
    assert_eq!(deep.frequencies.len(), 2);
    assert!(deep.frequencies[1].body_panels > deep.frequencies[0].body_panels);
    // the infinite-frequency problem of each panelling used, the requested one first
    let n: Vec<usize> = deep.infinite.iter().map(|i| i.body_panels).collect();
    assert_eq!(n, vec![deep.frequencies[0].body_panels, deep.frequencies[1].body_panels]);
    assert!(a[3].as_ref().unwrap().frequencies.iter().all(|f| f.body_panels >= 48 && f.diffraction.is_empty()));
}
