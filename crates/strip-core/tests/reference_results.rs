//! The solver's results against those of the implementation before the assembly and LU were
//! made faster (tests/data/reference_results.txt, written by this file with
//! STRIP_WRITE_REFERENCE=1 at commit "bench: node solve ..."): the speed work must change
//! nothing beyond rounding, 1e-12 of each quantity's scale at that frequency, on every added
//! mass, damping, source strength, waterline and body potential, far-field amplitude, energy
//! flux and exciting force, with and without the lid and Richardson extrapolation.

use num_complex::Complex64 as C64;
use std::f64::consts::PI;
use strip_core::*;

mod common;
use common::{box_half, semicircle, submerged_half_circle};

const RTOL: f64 = 1e-12;

/// Port half of the Wigley I midship section y = B/2 (1 - (z/T)^2), B = 0.3 m, T = 0.1875 m.
fn wigley_midship() -> Vec<[f64; 2]> {
    let (b, t, n) = (0.3, 0.1875, 20);
    (0..=n)
        .map(|i| {
            let z = -t * (1.0 - i as f64 / n as f64);
            [if i == 0 { 0.0 } else { 0.5 * b * (1.0 - (z / t).powi(2)) }, if i == n { 0.0 } else { z }]
        })
        .collect()
}

/// A half-circle demihull of radius 0.5 m centred 1.2 m off the centreline (waterline to waterline).
fn demihull() -> Vec<[f64; 2]> {
    (0..=16)
        .map(|k| {
            let t = PI * k as f64 / 16.0; // from the outer waterline point round under to the inner one
            let (y, z) = (1.2 + 0.5 * t.cos(), -0.5 * t.sin());
            [y, if k == 0 || k == 16 { 0.0 } else { z }]
        })
        .collect()
}

/// (name, contours, panel options, omegas): each section across its frequency range.
fn cases() -> Vec<(String, Vec<Vec<[f64; 2]>>, PanelOptions, Vec<f64>)> {
    let g = 9.81;
    let by_x = |beam: f64, xs: &[f64]| xs.iter().map(|x| (x * 2.0 * g / beam).sqrt()).collect::<Vec<f64>>();
    let xs = [0.003, 0.05, 0.3, 1.0, 2.5, 5.0, 8.5];
    let d = PanelOptions::default();
    let mut v = vec![
        ("semicircle".to_string(), vec![semicircle(16)], d, by_x(2.0, &xs)),
        ("box".into(), vec![box_half(2.0, 1.0)], d, by_x(2.0, &xs)),
        ("wigley".into(), vec![wigley_midship()], d, by_x(0.3, &xs)),
        ("wigley_64".into(), vec![wigley_midship()], PanelOptions { body_panels: Some(64), ..d }, by_x(0.3, &xs)),
        ("wigley_no_lid_no_richardson".into(), vec![wigley_midship()], PanelOptions { lid: false, richardson: false, ..d }, by_x(0.3, &xs[..4])),
        ("twin".into(), vec![demihull()], d, by_x(3.4, &[0.01, 0.2, 0.8, 1.5])),
        ("submerged".into(), vec![submerged_half_circle(0.5, 1.0, 16)], d, by_x(1.0, &[0.01, 0.3, 1.0, 3.0])),
    ];
    v.push(("wigley_with_submerged".into(), vec![wigley_midship(), submerged_half_circle(0.05, 0.4, 12)], d, by_x(0.3, &[0.05, 1.0, 4.0])));
    v
}

fn push_c(out: &mut Vec<(String, Vec<f64>)>, key: String, v: &[C64]) {
    push_every(out, key, v, 1);
}

/// Every `stride`-th entry (long vectors: the file stays small, and a change that moves one
/// entry moves its neighbours too).
fn push_every(out: &mut Vec<(String, Vec<f64>)>, key: String, v: &[C64], stride: usize) {
    out.push((key, v.iter().step_by(stride).flat_map(|c| [c.re, c.im]).collect()));
}

/// Every quantity of every case, as (key, numbers).
fn results() -> Vec<(String, Vec<f64>)> {
    let (rho, g) = (1025.0, 9.81);
    let mut out = Vec::new();
    for (name, contours, opts, omegas) in cases() {
        let s = SectionSolver::new(&contours, opts).expect("valid section");
        let inf = s.infinite_frequency(rho).expect("solves");
        out.push((format!("{name} inf added_mass"), inf.added_mass.iter().flatten().copied().collect()));
        for (j, p) in inf.body_potential.iter().enumerate() {
            out.push((format!("{name} inf body_potential {j}"), p.iter().step_by(4).copied().collect()));
        }
        for (fi, &w) in omegas.iter().enumerate() {
            let with_waves = vec![Wave { k: w * w / g, heading: PI / 2.0 }, Wave { k: 1.3 * w * w / g, heading: 2.4 }];
            let sets = if fi % 2 == 0 { vec![vec![], with_waves] } else { vec![vec![]] };
            for (wi, waves) in sets.iter().enumerate() {
                let key = |q: &str| format!("{name} w{fi} waves{wi} {q}");
                let r = match s.solve(w, waves, rho, g) {
                    Ok(r) => r,
                    Err(e) => {
                        out.push((key(&format!("error {}", e.to_string().len())), vec![]));
                        continue;
                    }
                };
                out.push((key("omega body_panels extrapolated"), vec![r.omega, r.body_panels as f64, r.extrapolated as u8 as f64]));
                let rad = &r.radiation;
                out.push((key("added_mass"), rad.added_mass.iter().flatten().copied().collect()));
                out.push((key("damping"), rad.damping.iter().flatten().copied().collect()));
                out.push((key("energy_flux"), rad.energy_flux.to_vec()));
                for j in 0..3 {
                    push_every(&mut out, key(&format!("sources {j}")), &rad.sources[j], 2);
                    push_c(&mut out, key(&format!("waterline_potential {j}")), &rad.waterline_potential[j]);
                    push_c(&mut out, key(&format!("far_field {j}")), &rad.far_field[j]);
                    push_every(&mut out, key(&format!("body_potential {j}")), &rad.body_potential[j], 4);
                }
                for (k, d) in r.diffraction.iter().enumerate() {
                    push_c(&mut out, key(&format!("wave {k} froude_krylov")), &d.froude_krylov);
                    push_c(&mut out, key(&format!("wave {k} direct")), &d.direct);
                    push_c(&mut out, key(&format!("wave {k} haskind")), &d.haskind);
                    push_c(&mut out, key(&format!("wave {k} waterline_potential")), &d.waterline_potential);
                    push_c(&mut out, key(&format!("wave {k} far_field")), &d.far_field);
                    push_every(&mut out, key(&format!("wave {k} sources_port")), &d.sources_port, 2);
                    push_every(&mut out, key(&format!("wave {k} sources_starboard")), &d.sources_starboard, 2);
                }
            }
        }
    }
    out
}

fn reference_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/reference_results.txt")
}

#[test]
fn results_equal_the_reference_implementation_to_rounding() {
    let now = results();
    if std::env::var_os("STRIP_WRITE_REFERENCE").is_some() {
        let text: String = now.iter().map(|(k, v)| format!("{k}|{}\n", v.iter().map(|x| format!("{x:.14e}")).collect::<Vec<_>>().join(" "))).collect();
        std::fs::write(reference_path(), text).expect("writes the reference");
        return;
    }
    let text = std::fs::read_to_string(reference_path()).expect("reference file");
    let reference: Vec<(String, Vec<f64>)> = text
        .lines()
        .map(|l| {
            let (k, v) = l.split_once('|').expect("key|values");
            (k.to_string(), v.split_whitespace().map(|x| x.parse().expect("number")).collect())
        })
        .collect();
    assert_eq!(now.len(), reference.len(), "number of quantities");
    let mut worst = (0.0, String::new());
    for ((k, v), (kr, vr)) in now.iter().zip(&reference) {
        assert_eq!(k, kr);
        assert_eq!(v.len(), vr.len(), "{k}: length");
        // the quantity's scale: its largest entry (a 3 x 3 matrix, a potential over the body)
        let scale = vr.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (a, b) in v.iter().zip(vr) {
            let d = (a - b).abs() / scale.max(f64::MIN_POSITIVE);
            assert!(a.is_finite() && d <= RTOL, "{k}: {a:e} vs reference {b:e} ({d:.2e} of its scale {scale:e})");
            if d > worst.0 {
                worst = (d, k.clone());
            }
        }
    }
    eprintln!("largest difference from the reference: {:.2e} of the scale ({})", worst.0, worst.1);
}
