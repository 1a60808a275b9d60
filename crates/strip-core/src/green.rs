//! The deep-water free-surface Green function and its closed-form integrals over straight
//! segments.
//!
//! G(y,z; eta,zeta) = ln(r/r') + G_w, with nu = w^2/g and Z = (z + zeta) + i (y - eta):
//!   G_w = -2 Re f(Z) + 2 pi i Re e^{nu Z},   f(Z) = e^{nu Z} [E1(nu Z) + i pi sgn(y - eta)].
//! Along a straight source segment Z is linear in arclength, dZ/ds = tau = t_z - i t_y, so
//!   int f ds = [F0(nu Z)] / (nu tau)   (F0 = f + ln(-u), see `special`),
//!   d/dn_field int f ds = Re-part of (n_z + i n_y) [f(nu Z)] / tau,
//! and every wave-part integral needs the kernel only at the segment's end nodes.

use crate::special::{wave_f, wave_kernel};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// int_segment ln|p - q| ds over the straight segment a -> b (closed form).
pub fn rankine_potential(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let t = [d[0] / l, d[1] / l];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let xi = ap[0] * t[0] + ap[1] * t[1];
    let eta = (ap[0] * t[1] - ap[1] * t[0]).abs();
    let prim = |v: f64| {
        let r2 = v * v + eta * eta;
        let lg = if r2 > 0.0 { 0.5 * v * r2.ln() } else { 0.0 };
        lg - v + eta * v.atan2(eta)
    };
    prim(xi) - prim(xi - l)
}

/// Gradient with respect to the field point p of int_segment ln|p - q| ds; on the segment
/// itself the normal component is the limit from the side the segment normal (t_z, -t_y)
/// points to.
pub fn rankine_gradient(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let t = [d[0] / l, d[1] / l];
    let m = [t[1], -t[0]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let xi = ap[0] * t[0] + ap[1] * t[1];
    let eta = ap[0] * m[0] + ap[1] * m[1];
    let u1 = xi;
    let u2 = xi - l;
    let r1 = u1 * u1 + eta * eta;
    let r2 = u2 * u2 + eta * eta;
    let gt = 0.5 * (r1 / r2).ln();
    let gm = if eta == 0.0 {
        if u1 > 0.0 && u2 < 0.0 { PI } else { 0.0 }
    } else {
        eta.atan2(u2) - eta.atan2(u1)
    };
    [gt * t[0] + gm * m[0], gt * t[1] + gm * m[1]]
}

/// A field point p seen from one node q: w = p - q, ln |w|^2 (0 at w = 0) and arg w, the parts
/// of the segment integrals that the two segments meeting at q share (`rankine_from_nodes`).
#[derive(Debug, Clone, Copy)]
pub struct NodeView {
    q: [f64; 2],
    w: [f64; 2],
    ln_r2: f64,
    arg: f64,
}

#[inline]
pub fn node_view(p: [f64; 2], q: [f64; 2]) -> NodeView {
    let w = [p[0] - q[0], p[1] - q[1]];
    let r2 = w[0] * w[0] + w[1] * w[1];
    NodeView { q, w, ln_r2: if r2 > 0.0 { r2.ln() } else { 0.0 }, arg: w[1].atan2(w[0]) }
}

/// `rankine_potential` and `rankine_gradient` of the segment a -> b from the field point's views
/// of its end nodes: the same closed forms, with the logarithms and angles taken per node (two
/// transcendentals a node instead of seven a segment). In the segment's frame u + i eta =
/// conj(w) (t_y + i t_z), so the angle the segment subtends, atan2(eta, u2) - atan2(eta, u1), is
/// arg w_a - arg w_b taken into (-pi, pi) with the sign of eta (it lies there: u runs over a
/// segment off p).
#[inline]
pub fn rankine_from_nodes(a: &NodeView, b: &NodeView) -> (f64, [f64; 2]) {
    // the segment from its nodes, not from p's views of them (their difference loses digits far off)
    let d = [b.q[0] - a.q[0], b.q[1] - a.q[1]];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let t = [d[0] / l, d[1] / l];
    let m = [t[1], -t[0]];
    let u1 = a.w[0] * t[0] + a.w[1] * t[1];
    let eta = a.w[0] * m[0] + a.w[1] * m[1];
    let u2 = u1 - l;
    let subtended = if eta == 0.0 {
        if u1 > 0.0 && u2 < 0.0 { PI } else { 0.0 }
    } else {
        // the angle has the sign of eta (p beside the segment: near +-pi the node angles alone
        // cannot tell the side)
        let mut s = (a.arg - b.arg).abs();
        if s > PI {
            s = 2.0 * PI - s;
        }
        s.copysign(eta)
    };
    // prim(v) = v ln r(v) - v + |eta| atan2(v, |eta|); the atan2 difference is |subtended|
    let potential = 0.5 * (u1 * a.ln_r2 - u2 * b.ln_r2) - l + eta.abs() * subtended.abs();
    let gt = 0.5 * (a.ln_r2 - b.ln_r2);
    (potential, [gt * t[0] + subtended * m[0], gt * t[1] + subtended * m[1]])
}

/// Z = (z + zeta) + i (y - eta) for field p and source q.
#[inline]
pub fn zeta_var(p: [f64; 2], q: [f64; 2]) -> C64 {
    C64::new(p[1] + q[1], p[0] - q[0])
}

/// Pointwise wave part G_w and its field-point gradient (dG_w/dy, dG_w/dz). For tests and
/// diagnostics; the solver uses the segment forms.
pub fn wave_green_pointwise(nu: f64, p: [f64; 2], q: [f64; 2]) -> (C64, [C64; 2]) {
    let z = zeta_var(p, q);
    let u = z * nu;
    let f = wave_f(u);
    let fp = (f - C64::new(1.0, 0.0) / u) * nu; // d f / dZ
    let e = u.exp();
    let i = C64::new(0.0, 1.0);
    let g = C64::new(-2.0 * f.re, 2.0 * PI * e.re);
    let dz_f = fp;
    let dy_f = i * fp;
    let dz_e = e * nu;
    let dy_e = i * e * nu;
    let gy = C64::new(-2.0 * dy_f.re, 2.0 * PI * dy_e.re);
    let gz = C64::new(-2.0 * dz_f.re, 2.0 * PI * dz_e.re);
    (g, [gy, gz])
}

/// Full Green function G = ln(r/r') + G_w at a point (tests, diagnostics).
pub fn green_pointwise(nu: f64, p: [f64; 2], q: [f64; 2]) -> C64 {
    let r = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
    let ri = ((p[0] - q[0]).powi(2) + (p[1] + q[1]).powi(2)).sqrt();
    wave_green_pointwise(nu, p, q).0 + (r / ri).ln()
}

/// Kernel values at one (field point, node) pair, shared by every segment ending at the node.
#[derive(Debug, Clone, Copy)]
pub struct NodeValues {
    /// F0(nu Z), the antiderivative part (finite at Z = 0).
    pub f0: C64,
    /// f(nu Z) (only needed, and only finite, for field points below the free surface).
    pub f: C64,
    /// e^{nu Z}.
    pub e: C64,
}

#[inline]
pub fn node_values(nu: f64, z: C64) -> NodeValues {
    let u = z * nu;
    let e = u.exp();
    let k = wave_kernel(u, e);
    NodeValues { f0: k.f0, f: k.f, e }
}

/// Wave-part potential integral int_segment G_w ds from node values at the segment ends.
/// `tau` = dZ/ds along the segment (t_z - i t_y for a source segment a -> b).
#[inline]
pub fn wave_segment_potential(nu: f64, va: &NodeValues, vb: &NodeValues, tau: C64) -> C64 {
    let inv = C64::new(1.0, 0.0) / (tau * nu);
    let pf = (vb.f0 - va.f0) * inv;
    let pe = (vb.e - va.e) * inv;
    C64::new(-2.0 * pf.re, 2.0 * PI * pe.re)
}

/// Wave-part normal derivative d/dn_field int_segment G_w ds; `nzy` = n_z + i n_y of the field normal.
#[inline]
pub fn wave_segment_normal(va: &NodeValues, vb: &NodeValues, tau: C64, nzy: C64) -> C64 {
    let w = nzy / tau;
    let df = (vb.f - va.f) * w;
    let de = (vb.e - va.e) * w;
    C64::new(-2.0 * df.re, 2.0 * PI * de.re)
}

/// Convenience: wave-part potential and normal-derivative integrals over segment a -> b at
/// field point p with field normal n (tests, diagnostics).
pub fn wave_segment(nu: f64, p: [f64; 2], n: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (C64, C64) {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let tau = C64::new(d[1] / l, -d[0] / l);
    let va = node_values(nu, zeta_var(p, a));
    let vb = node_values(nu, zeta_var(p, b));
    let nzy = C64::new(n[1], n[0]);
    let pot = wave_segment_potential(nu, &va, &vb, tau);
    let nor = if p[1] < 0.0 { wave_segment_normal(&va, &vb, tau, nzy) } else { C64::new(f64::NAN, f64::NAN) };
    (pot, nor)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Adaptive Simpson on [0, 1] of a complex integrand, for checking the closed forms.
    fn adaptive<F: Fn(f64) -> C64>(f: &F, a: f64, b: f64, tol: f64, depth: u32) -> C64 {
        fn simpson<F: Fn(f64) -> C64>(f: &F, a: f64, fa: C64, b: f64, fb: C64) -> (f64, C64, C64) {
            let m = 0.5 * (a + b);
            let fm = f(m);
            (m, fm, (fa + fm * 4.0 + fb) * ((b - a) / 6.0))
        }
        fn rec<F: Fn(f64) -> C64>(f: &F, a: f64, fa: C64, b: f64, fb: C64, m: f64, fm: C64, whole: C64, tol: f64, depth: u32) -> C64 {
            let (lm, flm, left) = simpson(f, a, fa, m, fm);
            let (rm, frm, right) = simpson(f, m, fm, b, fb);
            let delta = left + right - whole;
            if depth == 0 || delta.norm() <= 15.0 * tol {
                return left + right + delta / 15.0;
            }
            rec(f, a, fa, m, fm, lm, flm, left, 0.5 * tol, depth - 1) + rec(f, m, fm, b, fb, rm, frm, right, 0.5 * tol, depth - 1)
        }
        let fa = f(a);
        let fb = f(b);
        let (m, fm, whole) = simpson(f, a, fa, b, fb);
        rec(f, a, fa, b, fb, m, fm, whole, tol, depth)
    }

    fn segment_quadrature<F: Fn([f64; 2]) -> C64>(g: F, a: [f64; 2], b: [f64; 2]) -> C64 {
        let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let h = |s: f64| g([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]) * l;
        // split in 8 to help near-singular integrands
        (0..8).map(|k| adaptive(&h, k as f64 / 8.0, (k + 1) as f64 / 8.0, 1e-12, 40)).sum()
    }

    /// Field points, segments and frequencies: far, near, near the free surface, nearly touching.
    fn cases() -> Vec<([f64; 2], [f64; 2], [f64; 2], f64)> {
        let mut v = Vec::new();
        let segs = [
            ([0.3, -1.0], [0.8, -0.7]),
            ([1.0, -0.2], [1.0, 0.0]),   // touches the waterline
            ([0.0, -0.5], [0.6, -0.5]),  // horizontal
            ([2.0, -3.0], [1.0, -1.5]),
            ([0.5, 0.0], [0.1, 0.0]),    // on the free surface (lid)
        ];
        let pts = [[0.55, -0.9], [1.02, -0.05], [1.0, -0.001], [-0.4, -0.3], [3.0, -2.0], [0.3, -0.51], [0.8, -0.6]];
        for (a, b) in segs {
            for p in pts {
                for nu in [0.05, 0.7, 2.5, 8.0] {
                    v.push((p, a, b, nu));
                }
            }
        }
        v
    }

    #[test]
    fn rankine_closed_forms_match_quadrature() {
        for (p, a, b, _) in cases() {
            if point_on_segment(p, a, b) {
                continue;
            }
            let q = segment_quadrature(|x| C64::new(((p[0] - x[0]).powi(2) + (p[1] - x[1]).powi(2)).sqrt().ln(), 0.0), a, b);
            let c = rankine_potential(p, a, b);
            assert!((q.re - c).abs() < 1e-8 * (1.0 + c.abs()), "{p:?} {a:?} {b:?}: {q} vs {c}");
            let gq = segment_quadrature(
                |x| {
                    let r2 = (p[0] - x[0]).powi(2) + (p[1] - x[1]).powi(2);
                    C64::new((p[0] - x[0]) / r2, (p[1] - x[1]) / r2)
                },
                a,
                b,
            );
            let gc = rankine_gradient(p, a, b);
            assert!((gq.re - gc[0]).abs() < 1e-7 * (1.0 + gc[0].abs()), "grad y {p:?}: {gq} vs {gc:?}");
            assert!((gq.im - gc[1]).abs() < 1e-7 * (1.0 + gc[1].abs()), "grad z {p:?}: {gq} vs {gc:?}");
        }
    }

    #[test]
    fn rankine_from_node_views_equals_the_segment_closed_forms() {
        // every case above plus points on the segments' lines, at their ends and off to the sides
        let mut pts: Vec<([f64; 2], [f64; 2], [f64; 2])> = cases().into_iter().map(|(p, a, b, _)| (p, a, b)).collect();
        for (a, b) in [([0.2, -1.0], [0.9, -0.4]), ([0.0, -0.5], [0.5, -0.5]), ([0.5, 0.0], [0.1, 0.0]), ([0.3, -0.2], [0.3, -0.9])] {
            for s in [-2.0, -0.5, 0.0, 0.25, 0.5, 1.0, 1.5, 3.0] {
                for off in [0.0, 1e-9, -1e-6, 0.3, -2.0] {
                    let d = [b[0] - a[0], b[1] - a[1]];
                    pts.push(([a[0] + s * d[0] + off * d[1], a[1] + s * d[1] - off * d[0]], a, b));
                }
            }
        }
        // (near an end node the logarithm's argument is the difference of nearly equal points:
        // both forms are as ill-conditioned there; the solver's field points are panel midpoints)
        let near_end = |p: [f64; 2], q: [f64; 2], l: f64| (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-3 * l;
        for (p, a, b) in pts {
            let l = (b[0] - a[0]).hypot(b[1] - a[1]);
            if near_end(p, a, l) || near_end(p, b, l) {
                continue;
            }
            let (pot, grad) = rankine_from_nodes(&node_view(p, a), &node_view(p, b));
            let (pc, gc) = (rankine_potential(p, a, b), rankine_gradient(p, a, b));
            assert!((pot - pc).abs() <= 1e-13 * (1.0 + pc.abs()), "{p:?} {a:?} {b:?}: {pot} vs {pc}");
            for k in 0..2 {
                assert!((grad[k] - gc[k]).abs() <= 1e-12 * (1.0 + gc[k].abs()), "{p:?} {a:?} {b:?}: {grad:?} vs {gc:?}");
            }
        }
    }

    fn point_on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> bool {
        let cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        cross.abs() < 1e-12
    }

    #[test]
    fn rankine_self_normal_derivative_is_pi_from_fluid_side() {
        let a = [0.2, -1.0];
        let b = [0.9, -0.4];
        let mid = [0.55, -0.7];
        let gr = rankine_gradient(mid, a, b);
        let d = [b[0] - a[0], b[1] - a[1]];
        let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let n = [d[1] / l, -d[0] / l];
        let dn = gr[0] * n[0] + gr[1] * n[1];
        assert!((dn - PI).abs() < 1e-12, "{dn}");
        // And the one-sided limit approached from the fluid agrees.
        let eps = 1e-9;
        let g2 = rankine_gradient([mid[0] + eps * n[0], mid[1] + eps * n[1]], a, b);
        assert!((g2[0] * n[0] + g2[1] * n[1] - PI).abs() < 1e-6);
    }

    #[test]
    fn wave_segment_integrals_match_quadrature() {
        let n = [0.6, -0.8];
        for (p, a, b, nu) in cases() {
            let (pc, dc) = wave_segment(nu, p, n, a, b);
            let pq = segment_quadrature(|x| wave_green_pointwise(nu, p, x).0, a, b);
            let scale = 1.0 + pq.norm();
            assert!((pc - pq).norm() < 2e-8 * scale, "pot p={p:?} seg={a:?}->{b:?} nu={nu}: {pc} vs {pq}");
            if p[1] < 0.0 {
                let dq = segment_quadrature(
                    |x| {
                        let gr = wave_green_pointwise(nu, p, x).1;
                        gr[0] * n[0] + gr[1] * n[1]
                    },
                    a,
                    b,
                );
                let scale = 1.0 + dq.norm();
                assert!((dc - dq).norm() < 2e-7 * scale, "normal p={p:?} seg={a:?}->{b:?} nu={nu}: {dc} vs {dq}");
            }
        }
    }

    #[test]
    fn lid_self_potential_matches_quadrature_through_the_log_singularity() {
        // Field point in the middle of a free-surface segment: the kernel has a log singularity
        // at the field point; the closed form must still equal the integral.
        let a = [0.2, 0.0];
        let b = [1.0, 0.0];
        for nu in [0.3, 1.0, 4.0] {
            let p = [0.45, 0.0];
            let (pc, _) = wave_segment(nu, p, [0.0, 1.0], a, b);
            let f = |s: f64| wave_green_pointwise(nu, p, [a[0] + s * (b[0] - a[0]), 0.0]).0 * (b[0] - a[0]);
            // Split at the singular point, leaving out |s - s0| < 1e-12 (contributes < 1e-10).
            let s0 = (p[0] - a[0]) / (b[0] - a[0]);
            let d = 1e-12;
            let q = adaptive(&f, 0.0, s0 - d, 1e-13, 50) + adaptive(&f, s0 + d, 1.0, 1e-13, 50);
            assert!((pc - q).norm() < 1e-8 * (1.0 + q.norm()), "nu={nu}: {pc} vs {q}");
        }
    }

    #[test]
    fn green_function_satisfies_free_surface_condition() {
        // dG/dz = nu G on z = 0, with the exact gradient of G_w plus that of ln(r/r'), which is
        // -2 zeta / r^2 on z = 0 (the Rankine part itself vanishes there).
        for nu in [0.2, 1.0, 3.0] {
            for q in [[0.3, -0.5], [0.0, -1.2], [1.5, -0.1]] {
                for y in [-2.0, 0.1, 0.9, 4.0] {
                    let p = [y, 0.0];
                    let g = green_pointwise(nu, p, q);
                    let r2 = (p[0] - q[0]).powi(2) + q[1] * q[1];
                    let gz = wave_green_pointwise(nu, p, q).1[1] - 2.0 * q[1] / r2;
                    assert!((gz - g * nu).norm() < 1e-9 * (1.0 + g.norm()), "nu={nu} q={q:?} y={y}: {gz} vs {}", g * nu);
                }
            }
        }
    }

    #[test]
    fn green_function_far_field_is_outgoing_wave() {
        // G -> 2 pi i e^{nu(z+zeta)} e^{-i nu |y-eta|} for |y - eta| -> infinity.
        let nu = 1.3;
        let q = [0.4, -0.6];
        for y in [80.0, -80.0] {
            let p = [y, -0.3];
            let g = green_pointwise(nu, p, q);
            let far = C64::new(0.0, 2.0 * PI) * (nu * (p[1] + q[1])).exp() * C64::from_polar(1.0, -nu * (y - q[0]).abs());
            assert!((g - far).norm() < 2e-3 * far.norm(), "y={y}: {g} vs {far}");
        }
    }
}
