//! Dense complex LU with partial pivoting for the close-fit systems (m ~ 20-130 unknowns), in
//! split storage (real and imaginary parts in separate column-major arrays), so that the
//! updates of the elimination are plain vector loops of fused multiply-adds down a column,
//! two elimination steps a pass over the trailing columns. At these sizes this right-looking
//! elimination beats the generic blocked path (faer's `partial_piv_lu`), see `SPLIT_LU_MAX`;
//! the matrices stay in the first- and second-level caches.
//!
//! A zero or non-finite pivot is not an error here: the solution then comes out non-finite,
//! and the solver reports the system as singular (`CloseFit::solve_assembled`).

use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64 as C64;

/// Up to this many unknowns `solve_dense` uses `Lu`; beyond, faer's blocked LU is faster
/// (measured, CPU time of factor and solve with two right-hand sides: n = 42 18 us against
/// faer's 27 us, n = 84 88 us against 138 us, n = 168 550 us against 360 us).
pub(crate) const SPLIT_LU_MAX: usize = 128;

/// Solve A X = B (A square, B with as many rows) by LU with partial pivoting: `Lu` for the
/// small systems, faer's `partial_piv_lu` for the large ones (see `SPLIT_LU_MAX`).
pub(crate) fn solve_dense(a: &Mat<C64>, b: &Mat<C64>) -> Mat<C64> {
    if a.nrows() <= SPLIT_LU_MAX {
        Lu::new(a).solve(b)
    } else {
        a.partial_piv_lu().solve(b)
    }
}

/// An LU factorisation P A = L U (L unit lower triangular), in split storage.
pub(crate) struct Lu {
    n: usize,
    /// Rows per column: n rounded up to a multiple of 4 (the padding rows stay 0).
    ld: usize,
    /// L below the diagonal and U on and above it, column-major (element (i, j) at j ld + i).
    re: Vec<f64>,
    im: Vec<f64>,
    /// Row exchanged with row k at step k.
    swaps: Vec<usize>,
    /// 1 / U_kk.
    inv_diag: Vec<C64>,
}

/// x -= l u over a column (complex, split): the inner loop of the solves.
#[inline(always)]
fn sub_scaled<const FMA: bool>(xr: &mut [f64], xi: &mut [f64], lr: &[f64], li: &[f64], u: C64) {
    let (ur, ui) = (u.re, u.im);
    for ((a, b), (l, m)) in xr.iter_mut().zip(xi.iter_mut()).zip(lr.iter().zip(li)) {
        if FMA {
            *a = (-l).mul_add(ur, m.mul_add(ui, *a));
            *b = (-l).mul_add(ui, (-m).mul_add(ur, *b));
        } else {
            *a -= l * ur - m * ui;
            *b -= l * ui + m * ur;
        }
    }
}

/// Two elimination steps on two columns at once: x -= l u_0 then x -= m u_1, and y likewise
/// with v_0, v_1 (l, m the multipliers of steps k and k + 1, split), over whole groups of four
/// rows (the padded columns of `Lu`: lengths that are multiples of 4). Each element is loaded
/// and stored once for the two steps; in 256-bit registers where the CPU has avx2 and fma.
#[inline(always)]
fn sub_scaled_2x2<const FMA: bool>(x: [&mut [f64]; 2], y: [&mut [f64]; 2], l: [&[f64]; 2], m: [&[f64]; 2], u: [C64; 2], v: [C64; 2]) {
    let [xr, xi] = x;
    let [yr, yi] = y;
    let len = xr.len().min(xi.len()).min(yr.len()).min(yi.len()).min(l[0].len()).min(l[1].len()).min(m[0].len()).min(m[1].len()) & !3;
    #[cfg(target_arch = "x86_64")]
    if FMA {
        // SAFETY: FMA is true only in code compiled for (and run on) CPUs with avx2 and fma;
        // every slice holds at least `len` elements.
        unsafe {
            sub_scaled_2x2_avx(len, [xr.as_mut_ptr(), xi.as_mut_ptr(), yr.as_mut_ptr(), yi.as_mut_ptr()], [l[0].as_ptr(), l[1].as_ptr(), m[0].as_ptr(), m[1].as_ptr()], u, v)
        };
        return;
    }
    for t in 0..len {
        for (mr, mi, w) in [(l[0][t], l[1][t], [u[0], v[0]]), (m[0][t], m[1][t], [u[1], v[1]])] {
            if FMA {
                xr[t] = (-mr).mul_add(w[0].re, mi.mul_add(w[0].im, xr[t]));
                xi[t] = (-mr).mul_add(w[0].im, (-mi).mul_add(w[0].re, xi[t]));
                yr[t] = (-mr).mul_add(w[1].re, mi.mul_add(w[1].im, yr[t]));
                yi[t] = (-mr).mul_add(w[1].im, (-mi).mul_add(w[1].re, yi[t]));
            } else {
                xr[t] -= mr * w[0].re - mi * w[0].im;
                xi[t] -= mr * w[0].im + mi * w[0].re;
                yr[t] -= mr * w[1].re - mi * w[1].im;
                yi[t] -= mr * w[1].im + mi * w[1].re;
            }
        }
    }
}

/// # Safety
/// avx2 and fma available; the four destinations and the four sources valid for `len`
/// (a multiple of 4) elements, the destinations distinct.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn sub_scaled_2x2_avx(len: usize, dst: [*mut f64; 4], src: [*const f64; 4], u: [C64; 2], v: [C64; 2]) {
    use std::arch::x86_64::*;
    let [xr, xi, yr, yi] = dst;
    let [lr, li, mr, mi] = src;
    let s = _mm256_set1_pd;
    let (u0r, u0i, u1r, u1i) = (s(u[0].re), s(u[0].im), s(u[1].re), s(u[1].im));
    let (v0r, v0i, v1r, v1i) = (s(v[0].re), s(v[0].im), s(v[1].re), s(v[1].im));
    let mut t = 0;
    while t < len {
        let (l, li_) = (_mm256_loadu_pd(lr.add(t)), _mm256_loadu_pd(li.add(t)));
        let (m, mi_) = (_mm256_loadu_pd(mr.add(t)), _mm256_loadu_pd(mi.add(t)));
        // re -= l u.re - l' u.im, im -= l u.im + l' u.re, step k then step k + 1 (the roundings
        // of the scalar form)
        let a = _mm256_fnmadd_pd(l, u0r, _mm256_fmadd_pd(li_, u0i, _mm256_loadu_pd(xr.add(t))));
        _mm256_storeu_pd(xr.add(t), _mm256_fnmadd_pd(m, u1r, _mm256_fmadd_pd(mi_, u1i, a)));
        let a = _mm256_fnmadd_pd(l, u0i, _mm256_fnmadd_pd(li_, u0r, _mm256_loadu_pd(xi.add(t))));
        _mm256_storeu_pd(xi.add(t), _mm256_fnmadd_pd(m, u1i, _mm256_fnmadd_pd(mi_, u1r, a)));
        let a = _mm256_fnmadd_pd(l, v0r, _mm256_fmadd_pd(li_, v0i, _mm256_loadu_pd(yr.add(t))));
        _mm256_storeu_pd(yr.add(t), _mm256_fnmadd_pd(m, v1r, _mm256_fmadd_pd(mi_, v1i, a)));
        let a = _mm256_fnmadd_pd(l, v0i, _mm256_fnmadd_pd(li_, v0r, _mm256_loadu_pd(yi.add(t))));
        _mm256_storeu_pd(yi.add(t), _mm256_fnmadd_pd(m, v1i, _mm256_fnmadd_pd(mi_, v1r, a)));
        t += 4;
    }
}

impl Lu {
    /// Factor a square matrix (fused multiply-adds where the CPU has them, detected at run time).
    pub(crate) fn new(a: &Mat<C64>) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx2") {
                // SAFETY: the features were detected at run time.
                return unsafe { Self::new_fma(a) };
            }
        }
        Self::new_impl::<false>(a)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn new_fma(a: &Mat<C64>) -> Self {
        Self::new_impl::<true>(a)
    }

    #[inline(always)]
    fn new_impl<const FMA: bool>(a: &Mat<C64>) -> Self {
        let n = a.nrows().min(a.ncols());
        let ld = (n + 3) & !3;
        // one spare column, so that the column pairs of the update never run past the end
        let mut re = vec![0.0; ld * (n + 1)];
        let mut im = vec![0.0; ld * (n + 1)];
        for j in 0..n {
            for i in 0..n {
                let v = a[(i, j)];
                re[j * ld + i] = v.re;
                im[j * ld + i] = v.im;
            }
        }
        let mut lu = Lu { n, ld, re, im, swaps: vec![0; n], inv_diag: vec![C64::new(0.0, 0.0); n] };
        // the multipliers of steps k and k + 1, zero outside their rows
        let mut l = [vec![0.0; ld], vec![0.0; ld]];
        let mut m = [vec![0.0; ld], vec![0.0; ld]];
        let mut k = 0;
        while k + 1 < n {
            // step k on its own column, then on column k + 1, then step k + 1 there
            lu.pivot_and_scale(k, &mut l);
            let c1 = (k + 1) * ld;
            let u = C64::new(lu.re[c1 + k], lu.im[c1 + k]);
            sub_scaled::<FMA>(&mut lu.re[c1 + k + 1..c1 + n], &mut lu.im[c1 + k + 1..c1 + n], &l[0][k + 1..n], &l[1][k + 1..n], u);
            let p = lu.pivot_and_scale(k + 1, &mut m);
            // the row exchange of step k + 1 applies to step k's multipliers too
            l[0].swap(k + 1, p);
            l[1].swap(k + 1, p);
            // step k on row k + 1 of the trailing columns is done first (it gives their u_1);
            // the two-step pass then starts below it
            let lk1 = [l[0][k + 1], l[1][k + 1]];
            l[0][k + 1] = 0.0;
            l[1][k + 1] = 0.0;
            let s = (k + 2) & !3;
            let mut j = k + 2;
            while j < n {
                // columns j and j + 1 (the spare column, or a padding one, when j + 1 = n: its
                // u = 0 leaves it unchanged)
                let mut u = [C64::new(0.0, 0.0); 2];
                let mut v = [C64::new(0.0, 0.0); 2];
                for (c, w) in [(j, &mut u), (j + 1, &mut v)] {
                    let cj = c * ld;
                    w[0] = C64::new(lu.re[cj + k], lu.im[cj + k]);
                    sub_scaled::<FMA>(&mut lu.re[cj + k + 1..cj + k + 2], &mut lu.im[cj + k + 1..cj + k + 2], &lk1[..1], &lk1[1..], w[0]);
                    w[1] = C64::new(lu.re[cj + k + 1], lu.im[cj + k + 1]);
                }
                let (cr, ci) = (&mut lu.re[j * ld..(j + 2) * ld], &mut lu.im[j * ld..(j + 2) * ld]);
                let (xr, yr) = cr.split_at_mut(ld);
                let (xi, yi) = ci.split_at_mut(ld);
                sub_scaled_2x2::<FMA>([&mut xr[s..], &mut xi[s..]], [&mut yr[s..], &mut yi[s..]], [&l[0][s..], &l[1][s..]], [&m[0][s..], &m[1][s..]], u, v);
                j += 2;
            }
            k += 2;
        }
        if k < n {
            lu.pivot_and_scale(k, &mut l);
        }
        lu
    }

    /// Step k's pivot (the largest |a_ik|^2 on and below the diagonal; a NaN never wins), its
    /// row exchange, 1 / u_kk and the multipliers, stored in L and copied to `buf` (zero in
    /// every other row); returns the pivot row.
    fn pivot_and_scale(&mut self, k: usize, buf: &mut [Vec<f64>; 2]) -> usize {
        let (n, ld) = (self.n, self.ld);
        let col = k * ld;
        let (re, im) = (&mut self.re, &mut self.im);
        let mut p = k;
        let mut best = -1.0;
        for i in k..n {
            let v = re[col + i] * re[col + i] + im[col + i] * im[col + i];
            if v > best {
                best = v;
                p = i;
            }
        }
        self.swaps[k] = p;
        if p != k {
            for j in 0..n {
                re.swap(j * ld + k, j * ld + p);
                im.swap(j * ld + k, j * ld + p);
            }
        }
        let inv = C64::new(1.0, 0.0) / C64::new(re[col + k], im[col + k]);
        self.inv_diag[k] = inv;
        buf[0].iter_mut().for_each(|v| *v = 0.0);
        buf[1].iter_mut().for_each(|v| *v = 0.0);
        for i in k + 1..n {
            let l = C64::new(re[col + i], im[col + i]) * inv;
            re[col + i] = l.re;
            im[col + i] = l.im;
            buf[0][i] = l.re;
            buf[1][i] = l.im;
        }
        p
    }

    /// Solve A X = B for the columns of B (B with n rows).
    pub(crate) fn solve(&self, b: &Mat<C64>) -> Mat<C64> {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx2") {
                // SAFETY: the features were detected at run time.
                return unsafe { self.solve_fma(b) };
            }
        }
        self.solve_impl::<false>(b)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn solve_fma(&self, b: &Mat<C64>) -> Mat<C64> {
        self.solve_impl::<true>(b)
    }

    #[inline(always)]
    fn solve_impl<const FMA: bool>(&self, b: &Mat<C64>) -> Mat<C64> {
        let n = self.n;
        let nc = b.ncols();
        let mut out = Mat::<C64>::zeros(n, nc);
        if b.nrows() != n {
            return Mat::from_fn(n, nc, |_, _| C64::new(f64::NAN, f64::NAN));
        }
        let mut xr = vec![0.0; n];
        let mut xi = vec![0.0; n];
        for c in 0..nc {
            for i in 0..n {
                xr[i] = b[(i, c)].re;
                xi[i] = b[(i, c)].im;
            }
            for (k, &p) in self.swaps.iter().enumerate() {
                xr.swap(k, p);
                xi.swap(k, p);
            }
            // L y = P b (unit diagonal), column by column
            for k in 0..n {
                let col = k * self.ld;
                let y = C64::new(xr[k], xi[k]);
                sub_scaled::<FMA>(&mut xr[k + 1..], &mut xi[k + 1..], &self.re[col + k + 1..col + n], &self.im[col + k + 1..col + n], y);
            }
            // U x = y
            for k in (0..n).rev() {
                let col = k * self.ld;
                let x = C64::new(xr[k], xi[k]) * self.inv_diag[k];
                xr[k] = x.re;
                xi[k] = x.im;
                sub_scaled::<FMA>(&mut xr[..k], &mut xi[..k], &self.re[col..col + k], &self.im[col..col + k], x);
            }
            for i in 0..n {
                out[(i, c)] = C64::new(xr[i], xi[i]);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pseudo-random complex matrix (a fixed linear congruential sequence), diagonally
    /// weighted by `diag`.
    fn matrix(n: usize, diag: f64, seed: u64) -> Mat<C64> {
        let mut s = seed;
        let mut next = move || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        Mat::from_fn(n, n, |i, j| C64::new(next() + if i == j { diag } else { 0.0 }, next()))
    }

    fn residual(a: &Mat<C64>, x: &Mat<C64>, b: &Mat<C64>) -> f64 {
        let r = a * x - b;
        let norm = |m: &Mat<C64>| (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| (i, j))).map(|(i, j)| m[(i, j)].norm()).fold(0.0, f64::max);
        norm(&r) / (norm(a) * norm(x) + norm(b))
    }

    #[test]
    fn lu_solution_satisfies_the_system_and_equals_faers_to_rounding() {
        for (n, diag) in [(1, 1.0), (2, 0.0), (7, 0.3), (21, 0.0), (42, 2.0), (84, 0.0), (131, 0.5)] {
            let a = matrix(n, diag, n as u64);
            let b = matrix(n, 0.0, 7 + n as u64);
            let b = Mat::from_fn(n, 3, |i, j| b[(i, j.min(n - 1))]);
            let x = Lu::new(&a).solve(&b);
            assert!(residual(&a, &x, &b) < 1e-15 * (n as f64 + 10.0), "n {n}: residual {:e}", residual(&a, &x, &b));
            let xf = a.partial_piv_lu().solve(&b);
            let scale = (0..n).map(|i| xf[(i, 0)].norm()).fold(0.0, f64::max);
            for i in 0..n {
                for j in 0..3 {
                    assert!((x[(i, j)] - xf[(i, j)]).norm() < 1e-11 * scale, "n {n}: x[{i},{j}] {} vs faer {}", x[(i, j)], xf[(i, j)]);
                }
            }
        }
    }

    #[test]
    fn portable_lu_agrees_with_the_fma_one() {
        let a = matrix(42, 0.0, 3);
        let b = matrix(42, 0.0, 4);
        let p = Lu::new_impl::<false>(&a).solve_impl::<false>(&b);
        let v = Lu::new(&a).solve(&b);
        let scale = (0..42).map(|i| p[(i, 0)].norm()).fold(0.0, f64::max);
        for i in 0..42 {
            for j in 0..42 {
                assert!((p[(i, j)] - v[(i, j)]).norm() < 1e-12 * scale);
            }
        }
    }

    #[test]
    fn singular_system_gives_a_non_finite_solution_not_a_panic() {
        let mut a = matrix(5, 0.0, 9);
        for i in 0..5 {
            a[(i, 3)] = C64::new(0.0, 0.0);
        }
        let x = Lu::new(&a).solve(&Mat::from_fn(5, 1, |i, _| C64::new(i as f64, 0.0)));
        assert!((0..5).any(|i| !x[(i, 0)].re.is_finite() || !x[(i, 0)].im.is_finite()));
        let nan = Mat::from_fn(4, 4, |_, _| C64::new(f64::NAN, 0.0));
        let x = Lu::new(&nan).solve(&Mat::from_fn(4, 1, |_, _| C64::new(1.0, 0.0)));
        assert!(!x[(0, 0)].re.is_finite());
        let empty = Lu::new(&Mat::<C64>::zeros(0, 0)).solve(&Mat::<C64>::zeros(0, 2));
        assert_eq!(empty.nrows(), 0);
    }
}
#[cfg(test)]
mod timing {
    use super::*;
    fn cpu() -> f64 {
        let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: a valid timespec.
        unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
        t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
    }
    #[test]
    #[ignore]
    fn time_lu() {
        for n in [21, 42, 84, 168] {
            let a = Mat::from_fn(n, n, |i, j| C64::new(((i * 7 + j * 13) % 17) as f64 + if i == j { 5.0 } else { 0.0 }, ((i * 3 + j * 5) % 11) as f64));
            let b = Mat::from_fn(n, 2, |i, j| C64::new(i as f64, j as f64));
            let reps = 2_000_000 / (n * n);
            let t = cpu();
            let mut c = 0.0;
            for _ in 0..reps { c += Lu::new(&a).solve(&b)[(0, 0)].re; }
            let mine = (cpu() - t) / reps as f64;
            let t = cpu();
            for _ in 0..reps { c += a.partial_piv_lu().solve(&b)[(0, 0)].re; }
            let faer = (cpu() - t) / reps as f64;
            let t = cpu();
            for _ in 0..reps { c += Lu::new(&a).n as f64; }
            let fac = (cpu() - t) / reps as f64;
            println!("n {n}: mine {:.1} us (factor {:.1}) faer {:.1} us {c}", mine * 1e6, fac * 1e6, faer * 1e6);
        }
    }
}
