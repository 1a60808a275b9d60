//! Sections shared by the integration tests.
#![allow(dead_code)]

use std::f64::consts::FRAC_PI_2;

/// Unit-radius half circle, n segments from the keel to the waterline.
pub fn semicircle(n: usize) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = (0..=n)
        .map(|k| {
            let t = -FRAC_PI_2 + FRAC_PI_2 * k as f64 / n as f64;
            [t.cos(), t.sin()]
        })
        .collect();
    v[0][0] = 0.0;
    v[n][1] = 0.0;
    v
}

/// Half of a rectangle of beam b and draught t.
pub fn box_half(b: f64, t: f64) -> Vec<[f64; 2]> {
    vec![[0.0, -t], [b / 2.0, -t], [b / 2.0, 0.0]]
}

/// Deep narrow half superellipse |y/b|^p + |z/T|^p = 1 (b = 0.3807 m, T = 4.3154 m,
/// p = 4.0028), 20 points from the keel to the waterline: its heave radiates almost nothing.
pub fn deep_superellipse() -> Vec<[f64; 2]> {
    let (b, t, p) = (0.3807, 4.3154, 4.0028);
    (0..20)
        .map(|i| {
            let th = FRAC_PI_2 * i as f64 / 19.0;
            let (y, z) = (b * th.sin().powf(2.0 / p), -t * th.cos().powf(2.0 / p));
            [if i == 0 { 0.0 } else { y }, if i == 19 { 0.0 } else { z }]
        })
        .collect()
}

/// A five-point section with a small waterplane over a wide body: its roll about the
/// waterline point radiates 4e-4 of omega a44 at 3.666 rad/s.
pub fn five_point() -> Vec<[f64; 2]> {
    vec![[0.0, -2.7483], [0.3475, -2.0931], [2.3793, -2.8039], [2.7014, -0.2129], [0.2373, 0.0]]
}

/// Port half of a circle of radius r centred on the centreline at depth h: n segments from its
/// bottom (0, -h - r) round to its top (0, -h + r), a submerged centre body.
pub fn submerged_half_circle(r: f64, h: f64, n: usize) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = (0..=n)
        .map(|k| {
            let t = -FRAC_PI_2 + std::f64::consts::PI * k as f64 / n as f64;
            [r * t.cos(), -h + r * t.sin()]
        })
        .collect();
    v[0][0] = 0.0;
    v[n][0] = 0.0;
    v
}

/// Closed loop (n points, not repeated) of a circle of radius r centred at (y, -h).
pub fn circle_loop(r: f64, y: f64, h: f64, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            [y + r * t.cos(), -h + r * t.sin()]
        })
        .collect()
}
