//! Per-node cost of the frequency-grid path (`solve_radiation_grid`): one radiation solve of a
//! Wigley I midship section (B = 0.3 m, T = 0.1875 m) at 32 and 64 body panels, with the
//! irregular-frequency lid and the N/2 Richardson partner (the defaults), split into the
//! influence-matrix assembly of both panellings, their dense LU (one system per symmetry class,
//! the radiation right-hand sides only) and the whole energy-checked node solve. Every figure
//! is the time of one node, the mean over 12 frequencies omega^2 B / 2g = 0.02..9 (log-spaced,
//! the span of the stations' grids), in the thread's CPU time (on the shared machine other
//! processes then inflate it less than the wall time).
//!
//!     RAYON_NUM_THREADS=1 cargo bench -p strip-core --bench node_solve
//!     ... -- --save-baseline main     (then --baseline main to compare)

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use strip_core::geometry::{PanelOptions, Panels, SectionGeometry};
use strip_core::solver::{factor_solve_only, SectionSolver};
use std::time::Duration;

/// The calling thread's CPU time.
fn cpu_now() -> Duration {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid pointer to a timespec; CLOCK_THREAD_CPUTIME_ID exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

const G: f64 = 9.81;
const RHO: f64 = 1000.0;
const BEAM: f64 = 0.3;
const DRAUGHT: f64 = 0.1875;

/// Port half of the Wigley I midship section y = B/2 (1 - (z/T)^2), keel to waterline.
fn wigley_midship(n: usize) -> Vec<[f64; 2]> {
    (0..=n)
        .map(|i| {
            let z = -DRAUGHT * (1.0 - i as f64 / n as f64);
            let y = 0.5 * BEAM * (1.0 - (z / DRAUGHT).powi(2));
            [if i == 0 { 0.0 } else { y }, if i == n { 0.0 } else { z }]
        })
        .collect()
}

fn omegas() -> Vec<f64> {
    let n = 12;
    (0..n)
        .map(|i| {
            let x = 0.02 * (9.0f64 / 0.02).powf(i as f64 / (n - 1) as f64); // omega^2 B / 2g
            (x * 2.0 * G / BEAM).sqrt()
        })
        .collect()
}

/// Time per node: `f` run over every frequency, `iters` times, divided by the frequencies.
fn per_node(iters: u64, omegas: &[f64], mut f: impl FnMut(f64)) -> Duration {
    let t = cpu_now();
    for _ in 0..iters {
        for &w in omegas {
            f(w);
        }
    }
    (cpu_now() - t) / omegas.len() as u32
}

fn bench(c: &mut Criterion) {
    let om = omegas();
    for panels in [32, 64] {
        let opts = PanelOptions { body_panels: Some(panels), ..PanelOptions::default() };
        let solver = SectionSolver::new(&[wigley_midship(20)], opts).expect("valid section");
        solver.solve(om[0], &[], RHO, G).expect("solves"); // builds the kernel table
        let mut group = c.benchmark_group(format!("node_{panels}_panels"));
        group.sample_size(30).measurement_time(Duration::from_secs(4));
        group.bench_function("assembly", |b| {
            b.iter_custom(|iters| per_node(iters, &om, |w| drop(black_box(solver.assemble_all(w, G).expect("assembles")))))
        });
        let asm: Vec<_> = om.iter().map(|&w| solver.assemble_all(w, G).expect("assembles")).collect();
        group.bench_function("lu", |b| {
            b.iter_custom(|iters| {
                let t = cpu_now();
                for _ in 0..iters {
                    for a in asm.iter().flatten() {
                        black_box(factor_solve_only(a, 1, 2));
                    }
                }
                (cpu_now() - t) / om.len() as u32
            })
        });
        group.bench_function("node_solve", |b| b.iter_custom(|iters| per_node(iters, &om, |w| drop(black_box(solver.solve(w, &[], RHO, G).expect("solves"))))));
        // a station's set-up, once per band of a frequency grid: the panels, then the solver
        // (both panellings' Rankine influence and the kernel's per-panelling logarithms)
        let geometry = SectionGeometry::new(&[wigley_midship(20)]).expect("valid section");
        group.bench_function("set_up_panels", |b| b.iter(|| black_box(Panels::new(&geometry, opts).expect("panels"))));
        group.bench_function("set_up_solver", |b| b.iter(|| black_box(SectionSolver::from_geometry(&geometry, opts).expect("solver"))));
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
