//! The complex exponential integral in the scaled forms the free-surface Green function needs.
//!
//! With u = nu Z (Re u <= 0 in the fluid), the wave part of the Green function is built from
//!
//!   f(u)  = e^u [E1(u) + i pi sgn(Im u)]         (sgn(0) = +1)
//!   F0(u) = f(u) + ln(-u)                          (an antiderivative up to constants)
//!
//! f is analytic in Re u < 0: the jump of E1 across its cut on the negative real axis is
//! cancelled by the sgn term. F0 stays finite at u = 0 (F0(0) = -gamma), which is what the
//! segment integrals need when a field point and a source node both lie on the free surface.
//! Both are evaluated by the power series of E1 near the origin and along the negative real
//! axis (where the terms do not cancel), by a continued fraction elsewhere, and by the
//! asymptotic series far out along the negative real axis.

use num_complex::Complex64 as C64;

/// Euler's constant.
pub const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

const SERIES_RADIUS: f64 = 6.0;
const ASYMPTOTIC_RADIUS: f64 = 50.0;
const EPS: f64 = 1e-16;

/// Sum_{k>=1} (-u)^k / (k k!), the non-logarithmic part of the series E1 = -gamma - ln u - sum.
fn e1_series_sum(u: C64) -> C64 {
    let mut term = C64::new(1.0, 0.0); // (-u)^k / k!
    let mut sum = C64::new(0.0, 0.0);
    let mu = -u;
    for k in 1..400 {
        let kf = k as f64;
        term = term * mu / kf;
        let add = term / kf;
        sum += add;
        if add.norm() <= EPS * sum.norm() {
            break;
        }
    }
    sum
}

/// e^u E1(u) by the even continued fraction (modified Lentz), for u away from the origin and
/// from the negative real axis. Principal branch.
fn exp_e1_continued_fraction(u: C64) -> C64 {
    let tiny = 1e-300;
    let mut b = u + 1.0;
    let mut c = C64::new(1.0 / tiny, 0.0);
    let mut d = C64::new(1.0, 0.0) / b;
    let mut h = d;
    for i in 1..2000 {
        let an = -((i * i) as f64);
        b += 2.0;
        d = C64::new(1.0, 0.0) / (d * an + b);
        c = b + C64::new(an, 0.0) / c;
        let del = c * d;
        h *= del;
        if (del - 1.0).norm() < EPS {
            break;
        }
    }
    h
}

/// Asymptotic series sum_k (-1)^k k! / u^(k+1), truncated at its smallest term.
fn asymptotic_series(u: C64) -> C64 {
    let inv = C64::new(1.0, 0.0) / u;
    let mut term = inv;
    let mut sum = term;
    let mut last = term.norm();
    for k in 1..200 {
        let next = -term * (k as f64) * inv;
        let n = next.norm();
        if n > last {
            break;
        }
        sum += next;
        term = next;
        last = n;
        if n <= EPS * sum.norm() {
            break;
        }
    }
    sum
}

/// True when u lies within 30 degrees of the negative real axis.
fn near_negative_axis(u: C64) -> bool {
    u.re < 0.0 && u.im.abs() < -u.re * (std::f64::consts::PI / 6.0).tan()
}

/// e^u E1(u), principal branch; on the negative real axis the value from above (Im u = +0).
/// Valid for any u != 0.
pub fn exp_e1(u: C64) -> C64 {
    let u = if u.im == 0.0 { C64::new(u.re, 0.0) } else { u }; // -0.0 -> +0.0
    if u.im < 0.0 {
        return exp_e1(u.conj()).conj();
    }
    let r = u.norm();
    if r <= SERIES_RADIUS || (near_negative_axis(u) && r <= ASYMPTOTIC_RADIUS) {
        let e1 = -EULER_GAMMA - u.ln() - e1_series_sum(u);
        u.exp() * e1
    } else if near_negative_axis(u) {
        // Far along the negative axis: e^u E1(u) = S(u) - i pi e^u up to e^u-small terms
        // (the Stokes half-jump); |e^u| < 1e-18 here.
        asymptotic_series(u) - C64::new(0.0, std::f64::consts::PI) * u.exp()
    } else {
        exp_e1_continued_fraction(u)
    }
}

/// E1(u) itself (principal branch), for tests and diagnostics.
pub fn e1(u: C64) -> C64 {
    let u0 = if u.im == 0.0 { C64::new(u.re, 0.0) } else { u };
    if u0.norm() <= SERIES_RADIUS {
        return -EULER_GAMMA - u0.ln() - e1_series_sum(u0);
    }
    exp_e1(u0) * (-u0).exp()
}

/// Values of the wave kernel at one (field point, source node) pair: f(u) (None where it is
/// singular, u = 0), and F0(u) = f(u) + ln(-u) (finite everywhere in Re u <= 0).
#[derive(Debug, Clone, Copy)]
pub struct WaveKernel {
    pub f: C64,
    pub f0: C64,
}

/// f and F0 for Re u <= 0 (the fluid side of the free surface), by direct evaluation (series,
/// continued fraction, asymptotics). The reference for the tabulated `wave_kernel`.
/// Near the origin F0 = e^u (-gamma - sum(u)) - (e^u - 1) ln(-u) avoids cancelling logarithms.
pub fn wave_kernel_exact(u: C64) -> WaveKernel {
    let u = if u.im == 0.0 { C64::new(u.re, 0.0) } else { u };
    let r = u.norm();
    if r == 0.0 {
        return WaveKernel {
            f: C64::new(f64::INFINITY, 0.0),
            f0: C64::new(-EULER_GAMMA, 0.0),
        };
    }
    if r <= SERIES_RADIUS || (near_negative_axis(u) && r <= ASYMPTOTIC_RADIUS) {
        let eu = u.exp();
        let lnm = (-u).ln();
        let core = -EULER_GAMMA - e1_series_sum(u);
        let f = eu * (core - lnm);
        let f0 = eu * core - (eu - 1.0) * lnm;
        WaveKernel { f, f0 }
    } else {
        let f = wave_f(u);
        WaveKernel { f, f0: f + (-u).ln() }
    }
}

/// f(u) = e^u [E1(u) + i pi sgn(Im u)], sgn(0) = +1.
pub fn wave_f(u: C64) -> C64 {
    let u = if u.im == 0.0 { C64::new(u.re, 0.0) } else { u };
    let s = if u.im < 0.0 { -1.0 } else { 1.0 };
    exp_e1(u) + C64::new(0.0, std::f64::consts::PI * s) * u.exp()
}

// ---- Tabulated kernel ------------------------------------------------------------------------
//
// f is analytic in Re u < 0 with f' = f - 1/u, so its derivatives at a centre u0 follow exactly
// from f(u0): f^(n)(u0) = f^(n-1)(u0) - (-1)^(n-1) (n-1)! / u0^n. Taylor series of f about
// centres on a polar grid (cells of relative size ~0.1, see below) replace the series / continued
// fraction in the quarter plane Re u <= 0 <= Im u for TABLE_R0 <= |u| <= TABLE_R1 (conjugate
// symmetry gives Im u < 0); F0 = f + ln(-u) follows with ln|u| from the float's bits and
// arg(-u) from a short series about the column's centre line. The entire part i pi e^u of f is
// not small near the imaginary axis and its Taylor series would need cells of bounded absolute
// size there: in the half of the quarter plane nearer the imaginary axis the table holds
// g = f - i pi e^u (same recursion, g' = g - 1/u), and e^u is added back exactly. The solver
// evaluates the direct and the mirror argument of a node together (`wave_kernel_pair_impl`),
// in vector registers where the CPU has avx and fma.

// The rings are the bins of `log_bins` (quarters of an octave of |u|^2, radial half-width
// <= 6 % of |u|), so that the ring index and ln|u| come from the bits of |u|^2 without a libm
// call; the columns are twentieths of q = Im u / (Im u - Re u).

/// 2^-3: the table (vectorised in pairs) serves nearly all kernel pairs at the frequencies of
/// interest; nearer the origin the series keeps F0 free of the cancellation in f + ln(-u), whose
/// rounding the potential's 1/nu would amplify at low frequency (a table down to 2^-12 made the
/// potentials of a 4 m section at w = 0.05 rad/s 3.5e-11 uncertain instead of 2e-14).
const TABLE_R0: f64 = 0.125;
const TABLE_R1: f64 = 48.0;
const TABLE_NQ: usize = 20;
/// Bins per octave of |u|^2 (2^LOG_BITS).
const LOG_BITS: u32 = 2;
const LOG_BINS: usize = 1 << LOG_BITS;
const TAYLOR_TERMS: usize = 13;

/// Taylor coefficients f^(n)(u0) / n!, n = 0..TAYLOR_TERMS-1, of f - i pi e^u in the half of
/// the quarter plane nearer the imaginary axis (columns iq >= TABLE_NQ / 2), of f elsewhere. The
/// centre u0 comes from the ring radius and the column direction (small arrays that stay in
/// the first-level cache), so a cell is its coefficients only.
struct Cell {
    df: [C64; TAYLOR_TERMS],
}

/// The tabulated kernel (built once, on first use; see `kernel_table`).
pub(crate) struct Table {
    /// `log_bins` bin of TABLE_R0^2 (ring 0) and the number of rings.
    bin0: i64,
    rings: usize,
    cells: Vec<Cell>,
    /// Radius |u0| of the cell centres of each ring.
    ring_r: Vec<f64>,
    /// Per angular column: the angle phi0 of its centre line in the first quadrant and
    /// (cos phi0, sin phi0), for reducing arg(-u) to a small angle; the cell centres of the
    /// column are u0 = |u0| (-cos phi0 + i sin phi0).
    cols: [[f64; 3]; TABLE_NQ],
}

/// Centres of the mantissa bins of `log_bins` and their logarithms.
const fn bin_centre(j: usize) -> f64 {
    1.0 + (j as f64 + 0.5) / LOG_BINS as f64
}
const LN_BIN_CENTRE: [f64; LOG_BINS] = [
    0.11778303565638346, 0.3184537311185346, 0.4855078157817008, 0.6286086594223741,
];

/// ln x for a normal positive x, and its bin (exponent * LOG_BINS + top mantissa bits):
/// ln x = e ln 2 + ln m_c + 2 atanh((m - m_c) / (m + m_c)), |(m - m_c)/(m + m_c)| < 1/32, so
/// the atanh series stops at s^11 / 11 < 1e-17.
#[inline(always)]
fn log_bins<const FMA: bool>(x: f64) -> (i64, f64) {
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let j = ((bits >> (52 - LOG_BITS)) & (LOG_BINS as u64 - 1)) as usize;
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let mc = bin_centre(j);
    let sv = (m - mc) / (m + mc);
    let s2 = sv * sv;
    const C: [f64; 7] = [1.0, 1.0 / 3.0, 1.0 / 5.0, 1.0 / 7.0, 1.0 / 9.0, 1.0 / 11.0, 1.0 / 13.0];
    let mut p = C[6];
    for k in (0..6).rev() {
        p = if FMA { p.mul_add(s2, C[k]) } else { p * s2 + C[k] };
    }
    let ln = (e as f64) * std::f64::consts::LN_2 + LN_BIN_CENTRE[j] + 2.0 * sv * p;
    (e * LOG_BINS as i64 + j as i64, ln)
}

fn build_table() -> Table {
    let bin0 = log_bins::<false>(TABLE_R0 * TABLE_R0).0;
    let rings = (log_bins::<false>(TABLE_R1 * TABLE_R1).0 - bin0 + 1) as usize;
    let mut cols = [[0.0; 3]; TABLE_NQ];
    for (iq, c) in cols.iter_mut().enumerate() {
        let q = (iq as f64 + 0.5) / TABLE_NQ as f64;
        let norm = ((1.0 - q) * (1.0 - q) + q * q).sqrt();
        *c = [q.atan2(1.0 - q), (1.0 - q) / norm, q / norm];
    }
    let mut cells = Vec::with_capacity(rings * TABLE_NQ);
    let mut ring_r = Vec::with_capacity(rings);
    for ring in 0..rings {
        // centre of the bin in |u|^2
        let bin = bin0 + ring as i64;
        let e = bin.div_euclid(LOG_BINS as i64);
        let j = bin.rem_euclid(LOG_BINS as i64) as usize;
        let r = (bin_centre(j) * 2f64.powi(e as i32)).sqrt();
        ring_r.push(r);
        for (iq, col) in cols.iter().enumerate() {
            let u0 = C64::new(-r * col[1], r * col[2]);
            let k = wave_kernel_exact(u0);
            let minus_exp = iq >= TABLE_NQ / 2;
            let shift = if minus_exp { C64::new(0.0, std::f64::consts::PI) * u0.exp() } else { C64::new(0.0, 0.0) };
            let mut deriv = [C64::new(0.0, 0.0); TAYLOR_TERMS];
            deriv[0] = k.f - shift;
            // (d/du)^(n-1) (1/u) = (-1)^(n-1) (n-1)! / u^n
            let inv = C64::new(1.0, 0.0) / u0;
            let mut p = inv; // (-1)^(n-1) (n-1)! / u^n for n = 1
            for n in 1..TAYLOR_TERMS {
                deriv[n] = deriv[n - 1] - p;
                p = -p * inv * (n as f64);
            }
            let mut df = [C64::new(0.0, 0.0); TAYLOR_TERMS];
            let mut fact = 1.0;
            for n in 0..TAYLOR_TERMS {
                df[n] = deriv[n] / fact; // f^(n) / n!
                fact *= (n + 1) as f64;
            }
            cells.push(Cell { df });
        }
    }
    Table { bin0, rings, cells, ring_r, cols }
}

/// The kernel table; hot loops fetch it once and pass it to `wave_kernel_impl`.
pub(crate) fn kernel_table() -> &'static Table {
    table()
}

fn table() -> &'static Table {
    static T: std::sync::OnceLock<Table> = std::sync::OnceLock::new();
    T.get_or_init(build_table)
}

/// atan(t) for |t| <= 0.06 by its odd series (t^15 / 15 < 3e-20).
#[inline(always)]
fn atan_small<const FMA: bool>(t: f64) -> f64 {
    const C: [f64; 7] = [1.0, -1.0 / 3.0, 1.0 / 5.0, -1.0 / 7.0, 1.0 / 9.0, -1.0 / 11.0, 1.0 / 13.0];
    let t2 = t * t;
    let mut p = C[6];
    for k in (0..6).rev() {
        p = if FMA { p.mul_add(t2, C[k]) } else { p * t2 + C[k] };
    }
    p * t
}

/// sum_n c[n] d^n as E(d^2) + d O(d^2): two independent Horner chains of half the length
/// (the evaluation is latency-bound).
#[inline(always)]
fn poly_even_odd<const FMA: bool>(c: &[C64], d: C64, d2: C64) -> C64 {
    let n = c.len();
    let last_even = if n % 2 == 1 { n - 1 } else { n - 2 };
    let last_odd = if n % 2 == 0 { n - 1 } else { n - 2 };
    let mut e = c[last_even];
    let mut o = c[last_odd];
    let mut k = last_even;
    while k >= 2 {
        k -= 2;
        e = mul_add::<FMA>(e, d2, c[k]);
    }
    let mut k = last_odd;
    while k >= 3 {
        k -= 2;
        o = mul_add::<FMA>(o, d2, c[k]);
    }
    mul_add::<FMA>(o, d, e)
}

/// `poly_even_odd` for two polynomials and arguments at once, interleaved; the same roundings
/// as two single calls. With FMA on x86_64, both run in one 256-bit register (`_avx`).
#[inline(always)]
fn poly_even_odd_pair<const FMA: bool>(c: [&[C64; TAYLOR_TERMS]; 2], d: [C64; 2], d2: [C64; 2]) -> [C64; 2] {
    #[cfg(target_arch = "x86_64")]
    if FMA {
        // SAFETY: FMA is true only in code compiled for (and run on) CPUs with avx and fma.
        return unsafe { poly_even_odd_pair_avx(c, d, d2) };
    }
    poly_even_odd_pair_scalar::<FMA>(c, d, d2)
}

/// The highest even and odd powers of the Taylor cells (`poly_even_odd`'s two chains).
const TAYLOR_LAST_EVEN: usize = if TAYLOR_TERMS % 2 == 1 { TAYLOR_TERMS - 1 } else { TAYLOR_TERMS - 2 };
const TAYLOR_LAST_ODD: usize = if TAYLOR_TERMS % 2 == 0 { TAYLOR_TERMS - 1 } else { TAYLOR_TERMS - 2 };

#[inline(always)]
fn poly_even_odd_pair_scalar<const FMA: bool>(c: [&[C64; TAYLOR_TERMS]; 2], d: [C64; 2], d2: [C64; 2]) -> [C64; 2] {
    let (last_even, last_odd) = (TAYLOR_LAST_EVEN, TAYLOR_LAST_ODD);
    let mut e = [c[0][last_even], c[1][last_even]];
    let mut o = [c[0][last_odd], c[1][last_odd]];
    let mut k = last_even;
    while k >= 2 {
        k -= 2;
        e = [mul_add::<FMA>(e[0], d2[0], c[0][k]), mul_add::<FMA>(e[1], d2[1], c[1][k])];
    }
    let mut k = last_odd;
    while k >= 3 {
        k -= 2;
        o = [mul_add::<FMA>(o[0], d2[0], c[0][k]), mul_add::<FMA>(o[1], d2[1], c[1][k])];
    }
    [mul_add::<FMA>(o[0], d[0], e[0]), mul_add::<FMA>(o[1], d[1], e[1])]
}

/// Two complex numbers in one register, [a.re, a.im, b.re, b.im].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
unsafe fn load_pair(a: &C64, b: &C64) -> std::arch::x86_64::__m256d {
    use std::arch::x86_64::*;
    // C64 is #[repr(C)] { re, im }
    _mm256_loadu2_m128d(b as *const C64 as *const f64, a as *const C64 as *const f64)
}

/// ([a.re, a.re, b.re, b.re], [a.im, a.im, b.im, b.im]): the multipliers of `mul_add_pair`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
unsafe fn split_pair(a: C64, b: C64) -> (std::arch::x86_64::__m256d, std::arch::x86_64::__m256d) {
    use std::arch::x86_64::*;
    (_mm256_setr_pd(a.re, a.re, b.re, b.re), _mm256_setr_pd(a.im, a.im, b.im, b.im))
}

/// p d + c lane-pairwise for two complex numbers per register, with dre = [d.re, d.re, ..] and
/// dim = [d.im, d.im, ..]: re = p.re d.re - (p.im d.im - c.re), im = p.im d.re + (p.re d.im + c.im),
/// the roundings of the scalar `mul_add::<true>`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
#[inline]
unsafe fn mul_add_pair(p: std::arch::x86_64::__m256d, dre: std::arch::x86_64::__m256d, dim: std::arch::x86_64::__m256d, c: std::arch::x86_64::__m256d) -> std::arch::x86_64::__m256d {
    use std::arch::x86_64::*;
    let sw = _mm256_permute_pd(p, 0b0101); // [p.im, p.re] in each half
    let t = _mm256_fmaddsub_pd(sw, dim, c); // [p.im d.im - c.re, p.re d.im + c.im]
    _mm256_fmaddsub_pd(p, dre, t)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
#[inline]
unsafe fn poly_even_odd_pair_avx(c: [&[C64; TAYLOR_TERMS]; 2], d: [C64; 2], d2: [C64; 2]) -> [C64; 2] {
    use std::arch::x86_64::*;
    let (last_even, last_odd) = (TAYLOR_LAST_EVEN, TAYLOR_LAST_ODD);
    let (d2re, d2im) = split_pair(d2[0], d2[1]);
    let mut e = load_pair(&c[0][last_even], &c[1][last_even]);
    let mut o = load_pair(&c[0][last_odd], &c[1][last_odd]);
    let mut k = last_even;
    while k >= 2 {
        k -= 2;
        e = mul_add_pair(e, d2re, d2im, load_pair(&c[0][k], &c[1][k]));
    }
    let mut k = last_odd;
    while k >= 3 {
        k -= 2;
        o = mul_add_pair(o, d2re, d2im, load_pair(&c[0][k], &c[1][k]));
    }
    let (dre, dim) = split_pair(d[0], d[1]);
    let r = mul_add_pair(o, dre, dim, e);
    let mut out = [C64::new(0.0, 0.0); 2];
    _mm256_storeu_pd(out.as_mut_ptr() as *mut f64, r);
    out
}

/// `poly_even_odd_pair_avx` for two pairs at once, their four chains interleaved (one pair's
/// chains alone are latency-bound); bitwise the results of two pair calls.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
#[inline]
unsafe fn poly_even_odd_quad_avx(c: [&[C64; TAYLOR_TERMS]; 4], d: [C64; 4], d2: [C64; 4]) -> [C64; 4] {
    use std::arch::x86_64::*;
    let (last_even, last_odd) = (TAYLOR_LAST_EVEN, TAYLOR_LAST_ODD);
    let (lo, hi) = (split_pair(d2[0], d2[1]), split_pair(d2[2], d2[3]));
    let (d2re, d2im) = ([lo.0, hi.0], [lo.1, hi.1]);
    let mut e = [load_pair(&c[0][last_even], &c[1][last_even]), load_pair(&c[2][last_even], &c[3][last_even])];
    let mut o = [load_pair(&c[0][last_odd], &c[1][last_odd]), load_pair(&c[2][last_odd], &c[3][last_odd])];
    let mut k = last_even;
    while k >= 2 {
        k -= 2;
        e[0] = mul_add_pair(e[0], d2re[0], d2im[0], load_pair(&c[0][k], &c[1][k]));
        e[1] = mul_add_pair(e[1], d2re[1], d2im[1], load_pair(&c[2][k], &c[3][k]));
    }
    let mut k = last_odd;
    while k >= 3 {
        k -= 2;
        o[0] = mul_add_pair(o[0], d2re[0], d2im[0], load_pair(&c[0][k], &c[1][k]));
        o[1] = mul_add_pair(o[1], d2re[1], d2im[1], load_pair(&c[2][k], &c[3][k]));
    }
    let (lo, hi) = (split_pair(d[0], d[1]), split_pair(d[2], d[3]));
    let (dre, dim) = ([lo.0, hi.0], [lo.1, hi.1]);
    let r = [mul_add_pair(o[0], dre[0], dim[0], e[0]), mul_add_pair(o[1], dre[1], dim[1], e[1])];
    let mut out = [C64::new(0.0, 0.0); 4];
    _mm256_storeu_pd(out.as_mut_ptr() as *mut f64, r[0]);
    _mm256_storeu_pd(out.as_mut_ptr().add(2) as *mut f64, r[1]);
    out
}

/// a b + c for complex numbers; with FMA the four real products fuse (only called from code
/// compiled with the fma target feature when FMA is true).
#[inline(always)]
fn mul_add<const FMA: bool>(a: C64, b: C64, c: C64) -> C64 {
    if FMA {
        // the same roundings as the paired vector form (`poly_even_odd_pair_avx`)
        C64::new(a.re.mul_add(b.re, (-a.im).mul_add(b.im, c.re)), a.im.mul_add(b.re, a.re.mul_add(b.im, c.im)))
    } else {
        a * b + c
    }
}

/// f(u) = e^u [E1(u) + i pi sgn(Im u)] and F0(u) = f(u) + ln(-u) for Re u <= 0, given
/// eu = e^u: tabulated Taylor expansions of f (validated against `wave_kernel_exact` to 1e-11
/// relative in the tests) with F0 from the logarithm (mild cancellation only, see TABLE_R0),
/// the series near the origin, the asymptotic series far out.
#[inline]
pub fn wave_kernel(u: C64, eu: C64) -> WaveKernel {
    wave_kernel_impl::<false>(table(), u, eu)
}

/// `wave_kernel`, with fused multiply-adds when FMA is true (callers must have the fma feature).
#[inline(always)]
pub(crate) fn wave_kernel_impl<const FMA: bool>(t: &Table, u: C64, eu: C64) -> WaveKernel {
    prepare::<FMA>(t, u, eu).resolve::<FMA>(t)
}

/// `wave_kernel_impl` at two arguments, with the two Taylor polynomials evaluated side by side
/// (independent chains the CPU overlaps); the same results as two single calls.
#[inline(always)]
pub(crate) fn wave_kernel_pair_impl<const FMA: bool>(t: &Table, u: [C64; 2], eu: [C64; 2]) -> [WaveKernel; 2] {
    #[cfg(target_arch = "x86_64")]
    if FMA {
        // SAFETY: FMA is true only in code compiled for (and run on) CPUs with avx and fma.
        if let Some([a, b]) = unsafe { prepare_pair_avx(t, u, eu) } {
            let [fa, fb] = poly_even_odd_pair::<FMA>([&t.cells[a.cell].df, &t.cells[b.cell].df], [a.d, b.d], [a.d * a.d, b.d * b.d]);
            return [a.finish(fa), b.finish(fb)];
        }
    }
    match (prepare::<FMA>(t, u[0], eu[0]), prepare::<FMA>(t, u[1], eu[1])) {
        (Prepared::Table(a), Prepared::Table(b)) => {
            let [fa, fb] = poly_even_odd_pair::<FMA>([&t.cells[a.cell].df, &t.cells[b.cell].df], [a.d, b.d], [a.d * a.d, b.d * b.d]);
            [a.finish(fa), b.finish(fb)]
        }
        // (no closures here: they would not inherit the caller's fma target feature)
        (pa, pb) => [pa.resolve::<FMA>(t), pb.resolve::<FMA>(t)],
    }
}

/// A kernel argument either evaluated already (outside the table) or reduced to its table
/// cell, the offset from the cell centre and the parts added after the Taylor polynomial.
enum Prepared {
    Done(WaveKernel),
    Table(TableArg),
    /// |u| < TABLE_R0 with ln(-u) known (`prepare_known`): the series is still to be summed.
    Small(SmallArg),
}

impl Prepared {
    #[inline(always)]
    fn resolve<const FMA: bool>(self, t: &Table) -> WaveKernel {
        match self {
            Prepared::Done(k) => k,
            Prepared::Table(p) => p.finish(poly_even_odd::<FMA>(&t.cells[p.cell].df, p.d, p.d * p.d)),
            Prepared::Small(p) => p.finish(small_series::<FMA>(p.v)),
        }
    }
}

/// A small argument (quarter-plane v, e^v, ln(-v), whether u was conjugated).
struct SmallArg {
    v: C64,
    ev: C64,
    lnm: C64,
    flip: bool,
}

impl SmallArg {
    /// The kernel from the series sum (`small_series`), as `small_kernel`.
    #[inline(always)]
    fn finish(&self, s: C64) -> WaveKernel {
        let core = -EULER_GAMMA - s;
        let (ev, lnm) = (self.ev, self.lnm);
        let k = WaveKernel { f: ev * (core - lnm), f0: ev * core - (ev - 1.0) * lnm };
        if self.flip {
            WaveKernel { f: k.f.conj(), f0: k.f0.conj() }
        } else {
            k
        }
    }
}

/// `small_series` at four arguments (v, v^2 given), two per 256-bit register: bitwise the
/// scalar fma form (`mul_add::<true>`), without the final product by v.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
#[inline]
unsafe fn small_series_quad_avx(v: [C64; 4], v2: [C64; 4]) -> [C64; 4] {
    use std::arch::x86_64::*;
    let v2re = [_mm256_setr_pd(v2[0].re, v2[0].re, v2[1].re, v2[1].re), _mm256_setr_pd(v2[2].re, v2[2].re, v2[3].re, v2[3].re)];
    let v2im = [_mm256_setr_pd(v2[0].im, v2[0].im, v2[1].im, v2[1].im), _mm256_setr_pd(v2[2].im, v2[2].im, v2[3].im, v2[3].im)];
    let coef = |k: usize| _mm256_setr_pd(SMALL_COEF[k], 0.0, SMALL_COEF[k], 0.0);
    let mut e = [coef(SMALL_TERMS - 2); 2];
    let mut o = [coef(SMALL_TERMS - 1); 2];
    let mut k = SMALL_TERMS - 2;
    while k >= 2 {
        k -= 2;
        let (ce, co) = (coef(k), coef(k + 1));
        e[0] = mul_add_pair(e[0], v2re[0], v2im[0], ce);
        e[1] = mul_add_pair(e[1], v2re[1], v2im[1], ce);
        o[0] = mul_add_pair(o[0], v2re[0], v2im[0], co);
        o[1] = mul_add_pair(o[1], v2re[1], v2im[1], co);
    }
    let vre = [_mm256_setr_pd(v[0].re, v[0].re, v[1].re, v[1].re), _mm256_setr_pd(v[2].re, v[2].re, v[3].re, v[3].re)];
    let vim = [_mm256_setr_pd(v[0].im, v[0].im, v[1].im, v[1].im), _mm256_setr_pd(v[2].im, v[2].im, v[3].im, v[3].im)];
    let r = [mul_add_pair(o[0], vre[0], vim[0], e[0]), mul_add_pair(o[1], vre[1], vim[1], e[1])];
    let mut out = [C64::new(0.0, 0.0); 4];
    _mm256_storeu_pd(out.as_mut_ptr() as *mut f64, r[0]);
    _mm256_storeu_pd(out.as_mut_ptr().add(2) as *mut f64, r[1]);
    out
}

struct TableArg {
    cell: usize,
    d: C64,
    /// i pi e^v where the cell tabulates f - i pi e^u, else 0
    shift: C64,
    /// ln(-v)
    lnm: C64,
    /// Im u < 0: v = conj u, results conjugated back
    flip: bool,
}

impl TableArg {
    #[inline(always)]
    fn finish(&self, poly: C64) -> WaveKernel {
        let f = poly + self.shift;
        let k = WaveKernel { f, f0: f + self.lnm };
        if self.flip {
            WaveKernel { f: k.f.conj(), f0: k.f0.conj() }
        } else {
            k
        }
    }
}

#[inline(always)]
fn prepare<const FMA: bool>(t: &Table, u: C64, eu: C64) -> Prepared {
    let flip = u.im < 0.0;
    let v = if flip { u.conj() } else { C64::new(u.re, u.im.abs()) };
    let ev = if flip { eu.conj() } else { eu };
    let xp = -v.re;
    let y = v.im;
    if !(xp >= 0.0 && y >= 0.0) {
        // outside the fluid side, or NaN (keeps `column` defined: below, xp and y are non-negative numbers)
        return Prepared::Done(wave_kernel_exact(u));
    }
    let r2 = xp * xp + y * y;
    let k = if r2 < TABLE_R0 * TABLE_R0 {
        small_kernel::<FMA>(t, v, ev, r2)
    } else if r2 > TABLE_R1 * TABLE_R1 {
        let f = asymptotic_series(v) + C64::new(0.0, std::f64::consts::PI) * ev;
        WaveKernel { f, f0: f + (-v).ln() }
    } else {
        let (bin, l2) = log_bins::<FMA>(r2); // the ring, and ln|u| (the real part of ln(-u))
        let ring = ((bin - t.bin0).max(0) as usize).min(t.rings - 1);
        let iq = column(xp, y);
        let [phi0, c0, s0] = t.cols[iq];
        let r0 = t.ring_r[ring];
        let d = v - C64::new(-r0 * c0, r0 * s0);
        let shift = if iq >= TABLE_NQ / 2 { C64::new(0.0, std::f64::consts::PI) * ev } else { C64::new(0.0, 0.0) };
        // arg(-u) = -atan2(y, xp) = -(phi0 + atan(t)), t = tan of the angle from the column's
        // centre line (|t| <= 0.05 inside the column)
        let tn = (y * c0 - xp * s0) / (xp * c0 + y * s0);
        let arg = -(phi0 + atan_small::<FMA>(tn));
        return Prepared::Table(TableArg { cell: ring * TABLE_NQ + iq, d, shift, lnm: C64::new(0.5 * l2, arg), flip });
    };
    Prepared::Done(if flip { WaveKernel { f: k.f.conj(), f0: k.f0.conj() } } else { k })
}

/// `prepare` of two arguments that both lie in the table region, with the divisions and the
/// short series of both in one 128-bit register (the same operations, so the same roundings,
/// as two `prepare::<true>` calls); None if either lies outside (then use `prepare`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
#[inline]
unsafe fn prepare_pair_avx(t: &Table, u: [C64; 2], eu: [C64; 2]) -> Option<[TableArg; 2]> {
    use std::arch::x86_64::*;
    let flip = [u[0].im < 0.0, u[1].im < 0.0];
    let xp = [-u[0].re, -u[1].re];
    let y = [u[0].im.abs(), u[1].im.abs()];
    let r2 = [xp[0] * xp[0] + y[0] * y[0], xp[1] * xp[1] + y[1] * y[1]];
    let inside = |k: usize| xp[k] >= 0.0 && y[k] >= 0.0 && r2[k] >= TABLE_R0 * TABLE_R0 && r2[k] <= TABLE_R1 * TABLE_R1;
    if !(inside(0) && inside(1)) {
        return None;
    }
    let vx = _mm_setr_pd(xp[0], xp[1]);
    let vy = _mm_setr_pd(y[0], y[1]);
    // columns (as `column`)
    let q = _mm_mul_pd(_mm_div_pd(vy, _mm_add_pd(vx, vy)), _mm_set1_pd(TABLE_NQ as f64));
    let mut qa = [0.0; 2];
    _mm_storeu_pd(qa.as_mut_ptr(), q);
    // SAFETY (conversion): q is finite and in [0, TABLE_NQ] for these u.
    let iq = qa.map(|v| (v.to_int_unchecked::<u32>() as usize).min(TABLE_NQ - 1));
    // rings and ln|u|^2 (as `log_bins`)
    let bits = [r2[0].to_bits(), r2[1].to_bits()];
    let e = bits.map(|b| ((b >> 52) & 0x7ff) as i64 - 1023);
    let j = bits.map(|b| ((b >> (52 - LOG_BITS)) & (LOG_BINS as u64 - 1)) as usize);
    let m = bits.map(|b| f64::from_bits((b & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000));
    let vm = _mm_setr_pd(m[0], m[1]);
    let vmc = _mm_setr_pd(bin_centre(j[0]), bin_centre(j[1]));
    let sv = _mm_div_pd(_mm_sub_pd(vm, vmc), _mm_add_pd(vm, vmc));
    let s2 = _mm_mul_pd(sv, sv);
    const CL: [f64; 7] = [1.0, 1.0 / 3.0, 1.0 / 5.0, 1.0 / 7.0, 1.0 / 9.0, 1.0 / 11.0, 1.0 / 13.0];
    let mut p = _mm_set1_pd(CL[6]);
    for k in (0..6).rev() {
        p = _mm_fmadd_pd(p, s2, _mm_set1_pd(CL[k]));
    }
    let base = _mm_add_pd(
        _mm_mul_pd(_mm_setr_pd(e[0] as f64, e[1] as f64), _mm_set1_pd(std::f64::consts::LN_2)),
        _mm_setr_pd(LN_BIN_CENTRE[j[0]], LN_BIN_CENTRE[j[1]]),
    );
    let l2 = _mm_add_pd(base, _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(2.0), sv), p));
    // arg(-u) (as in `prepare`)
    let col = [t.cols[iq[0]], t.cols[iq[1]]];
    let c0 = _mm_setr_pd(col[0][1], col[1][1]);
    let s0 = _mm_setr_pd(col[0][2], col[1][2]);
    let tn = _mm_div_pd(_mm_sub_pd(_mm_mul_pd(vy, c0), _mm_mul_pd(vx, s0)), _mm_add_pd(_mm_mul_pd(vx, c0), _mm_mul_pd(vy, s0)));
    let t2 = _mm_mul_pd(tn, tn);
    const CA: [f64; 7] = [1.0, -1.0 / 3.0, 1.0 / 5.0, -1.0 / 7.0, 1.0 / 9.0, -1.0 / 11.0, 1.0 / 13.0];
    let mut pa = _mm_set1_pd(CA[6]);
    for k in (0..6).rev() {
        pa = _mm_fmadd_pd(pa, t2, _mm_set1_pd(CA[k]));
    }
    let at = _mm_mul_pd(pa, tn);
    let mut l2a = [0.0; 2];
    let mut ata = [0.0; 2];
    _mm_storeu_pd(l2a.as_mut_ptr(), l2);
    _mm_storeu_pd(ata.as_mut_ptr(), at);
    let arg = |k: usize| {
        let (bin, ring_col) = (e[k] * LOG_BINS as i64 + j[k] as i64, iq[k]);
        let ring = ((bin - t.bin0).max(0) as usize).min(t.rings - 1);
        let [phi0, c0, s0] = col[k];
        let r0 = t.ring_r[ring];
        let v = C64::new(-xp[k], y[k]);
        let ev = if flip[k] { eu[k].conj() } else { eu[k] };
        let d = v - C64::new(-r0 * c0, r0 * s0);
        let shift = if ring_col >= TABLE_NQ / 2 { C64::new(0.0, std::f64::consts::PI) * ev } else { C64::new(0.0, 0.0) };
        let a = -(phi0 + ata[k]);
        TableArg { cell: ring * TABLE_NQ + ring_col, d, shift, lnm: C64::new(0.5 * l2a[k], a), flip: flip[k] }
    };
    Some([arg(0), arg(1)])
}

/// Coefficients (-1)^k / (k k!) of the E1 series, k = 1..SMALL_TERMS.
const SMALL_TERMS: usize = 14;
const SMALL_COEF: [f64; SMALL_TERMS] = {
    let mut c = [0.0; SMALL_TERMS];
    let mut fact = 1.0;
    let mut k = 1;
    while k <= SMALL_TERMS {
        fact *= k as f64;
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        c[k - 1] = sign / (k as f64 * fact);
        k += 1;
    }
    c
};

/// f and F0 for |u| < TABLE_R0 by the fixed-length series (|u|^15 / (15 15!) < 1e-17), for u
/// in the quarter plane Re u <= 0 <= Im u with r2 = |u|^2.
#[inline(always)]
fn small_kernel<const FMA: bool>(t: &Table, u: C64, eu: C64, r2: f64) -> WaveKernel {
    if u.re == 0.0 && u.im == 0.0 {
        return wave_kernel_exact(u);
    }
    let s = small_series::<FMA>(u);
    let lr = if r2 >= f64::MIN_POSITIVE { 0.5 * log_bins::<FMA>(r2).1 } else { 0.5 * r2.ln() };
    let lnm = C64::new(lr, minus_arg::<FMA>(t, -u.re, u.im)); // ln(-u) without hypot
    let core = -EULER_GAMMA - s;
    WaveKernel { f: eu * (core - lnm), f0: eu * core - (eu - 1.0) * lnm }
}

/// sum_{k>=1} (-u)^k / (k k!) = u sum_k SMALL_COEF[k] u^k, as even + u odd (two short chains).
#[inline(always)]
fn small_series<const FMA: bool>(u: C64) -> C64 {
    small_series_unscaled::<FMA>(u) * u
}

/// `small_series` without its final product by u.
#[inline(always)]
fn small_series_unscaled<const FMA: bool>(u: C64) -> C64 {
    let u2 = u * u;
    let mut e = C64::new(SMALL_COEF[SMALL_TERMS - 2], 0.0);
    let mut o = C64::new(SMALL_COEF[SMALL_TERMS - 1], 0.0);
    let mut k = SMALL_TERMS - 2;
    while k >= 2 {
        k -= 2;
        e = mul_add::<FMA>(e, u2, C64::new(SMALL_COEF[k], 0.0));
        o = mul_add::<FMA>(o, u2, C64::new(SMALL_COEF[k + 1], 0.0));
    }
    mul_add::<FMA>(o, u, e)
}

/// Table column of u = -xp + i y in the quarter plane (xp, y >= 0, not both 0).
#[inline(always)]
fn column(xp: f64, y: f64) -> usize {
    let q = y / (xp + y) * TABLE_NQ as f64;
    debug_assert!((0.0..=TABLE_NQ as f64).contains(&q));
    // SAFETY: q is finite and in [0, TABLE_NQ] for such u (a plain `as` adds saturation code).
    (unsafe { q.to_int_unchecked::<u32>() } as usize).min(TABLE_NQ - 1)
}

/// arg(-u) = -atan2(y, xp) for u = -xp + i y in the quarter plane (xp, y >= 0, not both 0):
/// reduced to the angle from the centre line of the table column holding u.
#[inline(always)]
fn minus_arg<const FMA: bool>(t: &Table, xp: f64, y: f64) -> f64 {
    let [phi0, c0, s0] = t.cols[column(xp, y)];
    let tn = (y * c0 - xp * s0) / (xp * c0 + y * s0);
    -(phi0 + atan_small::<FMA>(tn))
}

// ---- The kernel with its logarithm known -----------------------------------------------------
//
// ln(-u) = ln nu + ln(-Z) for u = nu Z, and the table column of u is that of Z (it depends on
// the direction only): both are frequency-independent for a (field point, node) pair, so the
// solver computes them once per panelling (`minus_log_and_column`) and each frequency needs
// only ln nu. That leaves the Taylor polynomial, the ring (from the bits of |u|^2) and the
// offset from the cell centre per evaluation.

/// ln(-Z') and the table column of Z' = Re Z + i |Im Z| (the quarter-plane argument that
/// `prepare` works with: Im u < 0 is conjugated), for Re Z <= 0; (NaN, 0) elsewhere and at 0.
pub(crate) fn minus_log_and_column(z: C64) -> (C64, u8) {
    let (xp, y) = (-z.re, z.im.abs());
    if !(xp >= 0.0 && y >= 0.0) || (xp == 0.0 && y == 0.0) {
        return (C64::new(f64::NAN, f64::NAN), 0);
    }
    // the inline logarithm and arctangent of the per-frequency path (`small_kernel`): a few
    // times cheaper than libm's, which made these once-per-panelling logarithms a quarter of
    // the standard case's core time (solvers serve only 7-12 frequencies a call there)
    let r2 = xp * xp + y * y;
    let lr = if r2 >= f64::MIN_POSITIVE { 0.5 * log_bins::<false>(r2).1 } else { 0.5 * r2.ln() };
    (C64::new(lr, minus_arg::<false>(table(), xp, y)), column(xp, y) as u8)
}

/// `prepare` with ln(-v) (v the quarter-plane argument) and the column given.
#[inline(always)]
fn prepare_known<const FMA: bool>(t: &Table, u: C64, eu: C64, lnm: C64, iq: usize) -> Prepared {
    let flip = u.im < 0.0;
    let v = if flip { u.conj() } else { C64::new(u.re, u.im.abs()) };
    let ev = if flip { eu.conj() } else { eu };
    let xp = -v.re;
    let y = v.im;
    let r2 = xp * xp + y * y;
    if !(xp >= 0.0 && y >= 0.0) || r2 > TABLE_R1 * TABLE_R1 || !(lnm.re.is_finite() && lnm.im.is_finite()) {
        // outside the fluid side, NaN, or the rare far arguments: the general path
        return prepare::<FMA>(t, u, eu);
    }
    let k = if r2 < TABLE_R0 * TABLE_R0 {
        if xp == 0.0 && y == 0.0 {
            wave_kernel_exact(v)
        } else {
            return Prepared::Small(SmallArg { v, ev, lnm, flip });
        }
    } else {
        return Prepared::Table(table_arg_known(t, v, ev, r2, lnm, iq, flip));
    };
    Prepared::Done(if flip { WaveKernel { f: k.f.conj(), f0: k.f0.conj() } } else { k })
}

/// The table cell and offset of a quarter-plane v with TABLE_R0^2 <= r2 = |v|^2 <= TABLE_R1^2.
#[inline(always)]
fn table_arg_known(t: &Table, v: C64, ev: C64, r2: f64, lnm: C64, iq: usize, flip: bool) -> TableArg {
    let bits = r2.to_bits();
    let bin = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let bin = bin * LOG_BINS as i64 + ((bits >> (52 - LOG_BITS)) & (LOG_BINS as u64 - 1)) as i64;
    let ring = ((bin - t.bin0).max(0) as usize).min(t.rings - 1);
    let iq = iq.min(TABLE_NQ - 1);
    let [_, c0, s0] = t.cols[iq];
    let r0 = t.ring_r[ring];
    let d = v - C64::new(-r0 * c0, r0 * s0);
    let shift = if iq >= TABLE_NQ / 2 { C64::new(0.0, std::f64::consts::PI) * ev } else { C64::new(0.0, 0.0) };
    TableArg { cell: ring * TABLE_NQ + iq, d, shift, lnm, flip }
}

/// Which path four arguments take together: 2 all in the table, 1 all small (not 0), 0 mixed
/// or anything else (each by `prepare_known`).
#[inline(always)]
fn quad_regime(u: &[C64; 4], lnz: &[C64; 4]) -> u8 {
    let mut table = true;
    let mut small = true;
    for k in 0..4 {
        let (xp, y) = (-u[k].re, u[k].im.abs());
        let r2 = xp * xp + y * y;
        let ok = xp >= 0.0 && y >= 0.0 && lnz[k].re.is_finite() && lnz[k].im.is_finite();
        table &= ok && r2 >= TABLE_R0 * TABLE_R0 && r2 <= TABLE_R1 * TABLE_R1;
        small &= ok && r2 < TABLE_R0 * TABLE_R0 && r2 > 0.0;
    }
    if table {
        2
    } else if small {
        1
    } else {
        0
    }
}

/// `wave_kernel_pair_impl` given ln(-Z') and the column of each argument's Z (from
/// `minus_log_and_column`) and ln nu, u = nu Z: the same values to rounding.
#[inline(always)]
pub(crate) fn wave_kernel_pair_known_impl<const FMA: bool>(t: &Table, u: [C64; 2], eu: [C64; 2], lnz: [C64; 2], iq: [u8; 2], ln_nu: f64) -> [WaveKernel; 2] {
    let a = prepare_known::<FMA>(t, u[0], eu[0], C64::new(ln_nu + lnz[0].re, lnz[0].im), iq[0] as usize);
    let b = prepare_known::<FMA>(t, u[1], eu[1], C64::new(ln_nu + lnz[1].re, lnz[1].im), iq[1] as usize);
    resolve_pair::<FMA>(t, a, b)
}

/// `wave_kernel_pair_known_impl` at two pairs of arguments (two nodes, each direct and mirror),
/// the Taylor polynomials of all four interleaved where the CPU has avx and fma: the same
/// results as two pair calls.
#[inline(always)]
pub(crate) fn wave_kernel_quad_known_impl<const FMA: bool>(t: &Table, u: [C64; 4], eu: [C64; 4], lnz: [C64; 4], iq: [u8; 4], ln_nu: f64) -> [WaveKernel; 4] {
    #[cfg(target_arch = "x86_64")]
    if FMA {
        // (no closures here: they would not inherit the caller's fma target feature)
        let regime = quad_regime(&u, &lnz);
        let lnm = [
            C64::new(ln_nu + lnz[0].re, lnz[0].im),
            C64::new(ln_nu + lnz[1].re, lnz[1].im),
            C64::new(ln_nu + lnz[2].re, lnz[2].im),
            C64::new(ln_nu + lnz[3].re, lnz[3].im),
        ];
        let flip = [u[0].im < 0.0, u[1].im < 0.0, u[2].im < 0.0, u[3].im < 0.0];
        let v = [
            if flip[0] { u[0].conj() } else { C64::new(u[0].re, u[0].im.abs()) },
            if flip[1] { u[1].conj() } else { C64::new(u[1].re, u[1].im.abs()) },
            if flip[2] { u[2].conj() } else { C64::new(u[2].re, u[2].im.abs()) },
            if flip[3] { u[3].conj() } else { C64::new(u[3].re, u[3].im.abs()) },
        ];
        let ev = [
            if flip[0] { eu[0].conj() } else { eu[0] },
            if flip[1] { eu[1].conj() } else { eu[1] },
            if flip[2] { eu[2].conj() } else { eu[2] },
            if flip[3] { eu[3].conj() } else { eu[3] },
        ];
        if regime == 2 {
            let r2 = [v[0].norm_sqr(), v[1].norm_sqr(), v[2].norm_sqr(), v[3].norm_sqr()];
            let a = table_arg_known(t, v[0], ev[0], r2[0], lnm[0], iq[0] as usize, flip[0]);
            let b = table_arg_known(t, v[1], ev[1], r2[1], lnm[1], iq[1] as usize, flip[1]);
            let c = table_arg_known(t, v[2], ev[2], r2[2], lnm[2], iq[2] as usize, flip[2]);
            let d = table_arg_known(t, v[3], ev[3], r2[3], lnm[3], iq[3] as usize, flip[3]);
            let cells = [&t.cells[a.cell].df, &t.cells[b.cell].df, &t.cells[c.cell].df, &t.cells[d.cell].df];
            // SAFETY: FMA is true only in code compiled for (and run on) CPUs with avx and fma.
            let f = unsafe { poly_even_odd_quad_avx(cells, [a.d, b.d, c.d, d.d], [a.d * a.d, b.d * b.d, c.d * c.d, d.d * d.d]) };
            return [a.finish(f[0]), b.finish(f[1]), c.finish(f[2]), d.finish(f[3])];
        }
        if regime == 1 {
            // SAFETY: as above.
            let s = unsafe { small_series_quad_avx(v, [v[0] * v[0], v[1] * v[1], v[2] * v[2], v[3] * v[3]]) };
            let arg = |k: usize| SmallArg { v: v[k], ev: ev[k], lnm: lnm[k], flip: flip[k] };
            return [arg(0).finish(s[0] * v[0]), arg(1).finish(s[1] * v[1]), arg(2).finish(s[2] * v[2]), arg(3).finish(s[3] * v[3])];
        }
        let p = [
            prepare_known::<FMA>(t, u[0], eu[0], lnm[0], iq[0] as usize),
            prepare_known::<FMA>(t, u[1], eu[1], lnm[1], iq[1] as usize),
            prepare_known::<FMA>(t, u[2], eu[2], lnm[2], iq[2] as usize),
            prepare_known::<FMA>(t, u[3], eu[3], lnm[3], iq[3] as usize),
        ];
        let [pa, pb, pc, pd] = p;
        let first = resolve_pair::<FMA>(t, pa, pb);
        let second = resolve_pair::<FMA>(t, pc, pd);
        return [first[0], first[1], second[0], second[1]];
    }
    let a = wave_kernel_pair_known_impl::<FMA>(t, [u[0], u[1]], [eu[0], eu[1]], [lnz[0], lnz[1]], [iq[0], iq[1]], ln_nu);
    let b = wave_kernel_pair_known_impl::<FMA>(t, [u[2], u[3]], [eu[2], eu[3]], [lnz[2], lnz[3]], [iq[2], iq[3]], ln_nu);
    [a[0], a[1], b[0], b[1]]
}

/// Two prepared arguments evaluated, their polynomials side by side where both are tabulated.
#[inline(always)]
fn resolve_pair<const FMA: bool>(t: &Table, a: Prepared, b: Prepared) -> [WaveKernel; 2] {
    match (a, b) {
        (Prepared::Table(a), Prepared::Table(b)) => {
            let [fa, fb] = poly_even_odd_pair::<FMA>([&t.cells[a.cell].df, &t.cells[b.cell].df], [a.d, b.d], [a.d * a.d, b.d * b.d]);
            [a.finish(fa), b.finish(fb)]
        }
        (pa, pb) => [pa.resolve::<FMA>(t), pb.resolve::<FMA>(t)],
    }
}

/// `wave_kernel_pair_known_impl` at one argument.
#[inline(always)]
pub(crate) fn wave_kernel_known_impl<const FMA: bool>(t: &Table, u: C64, eu: C64, lnz: C64, iq: u8, ln_nu: f64) -> WaveKernel {
    prepare_known::<FMA>(t, u, eu, C64::new(ln_nu + lnz.re, lnz.im), iq as usize).resolve::<FMA>(t)
}

/// F0(u) only (field points on the free surface need no normal derivative): as `wave_kernel`.
#[inline]
pub fn wave_kernel_f0(u: C64, eu: C64) -> C64 {
    wave_kernel_impl::<false>(table(), u, eu).f0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// e^u E1(u) = int_0^inf e^{-t} / (u + t) dt for |arg u| < pi: composite Gauss-Legendre on a
    /// mapped interval, an evaluation independent of the series and the continued fraction.
    fn exp_e1_by_quadrature(u: C64) -> C64 {
        // t = x / (1 - x) maps [0, 1) to [0, inf); split into many panels.
        let gl_x = [
            -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
            0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363,
        ];
        let gl_w = [
            0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
            0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763,
        ];
        let n = 4000;
        let mut sum = C64::new(0.0, 0.0);
        for p in 0..n {
            let a = p as f64 / n as f64;
            let b = (p + 1) as f64 / n as f64;
            for (x, w) in gl_x.iter().zip(gl_w.iter()) {
                let s = 0.5 * (a + b) + 0.5 * (b - a) * x;
                if s >= 1.0 {
                    continue;
                }
                let t = s / (1.0 - s);
                let dt = 1.0 / ((1.0 - s) * (1.0 - s));
                sum += (-t as f64).exp() / (u + t) * dt * (0.5 * (b - a) * w);
            }
        }
        sum
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,fma")]
    unsafe fn fma_pair(u: C64) -> (C64, C64) {
        let k = wave_kernel_impl::<true>(table(), u, u.exp());
        (k.f, k.f0)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,fma")]
    unsafe fn fma_pair_and_singles(u: [C64; 2]) -> ([WaveKernel; 2], [WaveKernel; 2]) {
        let t = table();
        let e = [u[0].exp(), u[1].exp()];
        (wave_kernel_pair_impl::<true>(t, u, e), [wave_kernel_impl::<true>(t, u[0], e[0]), wave_kernel_impl::<true>(t, u[1], e[1])])
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,fma")]
    unsafe fn fma_quad_and_pairs(u: [C64; 4], lnz: [C64; 4], iq: [u8; 4], ln_nu: f64) -> ([WaveKernel; 4], [WaveKernel; 4]) {
        let t = table();
        let e = u.map(|v| v.exp());
        let a = wave_kernel_pair_known_impl::<true>(t, [u[0], u[1]], [e[0], e[1]], [lnz[0], lnz[1]], [iq[0], iq[1]], ln_nu);
        let b = wave_kernel_pair_known_impl::<true>(t, [u[2], u[3]], [e[2], e[3]], [lnz[2], lnz[3]], [iq[2], iq[3]], ln_nu);
        (wave_kernel_quad_known_impl::<true>(t, u, e, lnz, iq, ln_nu), [a[0], a[1], b[0], b[1]])
    }

    /// n points of Re <= 0 (the imaginary axis included), moduli log-spaced over [r_min, r_max],
    /// moduli and angles in scattered order so neighbours differ in region.
    fn scattered_left_half_plane(n: usize, r_min: f64, r_max: f64) -> Vec<C64> {
        let last = (n - 1) as f64;
        (0..n)
            .map(|i| {
                let r = (r_min.ln() + (r_max / r_min).ln() * ((i * 37) % n) as f64 / last).exp();
                C64::from_polar(r, std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * ((i * 101) % n) as f64 / last)
            })
            .map(|z| C64::new(z.re.min(0.0), z.im))
            .collect()
    }

    #[test]
    fn kernel_with_known_logarithm_matches_the_general_one_and_quads_are_bitwise_pairs() {
        // u = nu Z across every region, ln(-Z') and the column from Z, and ln nu: the same kernel
        // to rounding; four at once bitwise two pairs.
        let nu = 2.7;
        let zs = scattered_left_half_plane(400, 0.01, 30.0);
        let t = table();
        for z in &zs {
            let u = z * nu;
            let (lnz, iq) = minus_log_and_column(*z);
            let a = wave_kernel_known_impl::<false>(t, u, u.exp(), lnz, iq, nu.ln());
            let b = wave_kernel_exact(u);
            for (x, y) in [(a.f, b.f), (a.f0, b.f0)] {
                assert!((x - y).norm() <= 1e-11 * (1.0 + y.norm()), "{u}: {x} vs {y}");
            }
        }
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx") {
            for w in zs.windows(4) {
                let l = [0, 1, 2, 3].map(|k| minus_log_and_column(w[k]));
                // SAFETY: the features were detected at run time.
                let (q, p) = unsafe { fma_quad_and_pairs([w[0] * nu, w[1] * nu, w[2] * nu, w[3] * nu], l.map(|v| v.0), l.map(|v| v.1), nu.ln()) };
                for k in 0..4 {
                    assert!(q[k].f == p[k].f && q[k].f0 == p[k].f0, "{w:?}");
                }
            }
        }
    }

    #[test]
    fn paired_kernel_evaluation_is_bitwise_the_single_one() {
        // Pairs across every region (series, table, asymptotic, the real axis, mixed pairs).
        let pts = scattered_left_half_plane(300, 0.05, 80.0);
        let same = |a: WaveKernel, b: WaveKernel| a.f == b.f && a.f0 == b.f0;
        for w in pts.windows(2) {
            let u = [w[0], w[1]];
            let t = table();
            let e = [u[0].exp(), u[1].exp()];
            let p = wave_kernel_pair_impl::<false>(t, u, e);
            assert!(same(p[0], wave_kernel(u[0], e[0])) && same(p[1], wave_kernel(u[1], e[1])), "{u:?}");
            #[cfg(target_arch = "x86_64")]
            if std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx") {
                // SAFETY: the features were detected at run time.
                let (p, s) = unsafe { fma_pair_and_singles(u) };
                assert!(same(p[0], s[0]) && same(p[1], s[1]), "fma {u:?}");
            }
        }
    }

    #[test]
    fn tabulated_kernel_matches_exact_evaluation_to_1e_11() {
        // Dense polar sweep of the left half plane, across every table cell and its edges.
        let mut worst: f64 = 0.0;
        for i in 0..800 {
            let r = (1e-4f64.ln() + (70.0f64 / 1e-4).ln() * i as f64 / 799.0).exp();
            for j in 0..=90 {
                let th = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * j as f64 / 90.0;
                let u = C64::from_polar(r, th);
                let u = C64::new(u.re.min(0.0), u.im);
                let a = wave_kernel(u, u.exp());
                let b = wave_kernel_exact(u);
                assert_eq!(wave_kernel_f0(u, u.exp()), a.f0);
                #[cfg(target_arch = "x86_64")]
                if std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx") {
                    // SAFETY: the features were detected at run time.
                    let (ff, f0) = unsafe { fma_pair(u) };
                    worst = worst.max((ff - b.f).norm() / b.f.norm()).max((f0 - b.f0).norm() / b.f0.norm().max(1.0));
                }
                let e = ((a.f - b.f).norm() / b.f.norm()).max((a.f0 - b.f0).norm() / b.f0.norm().max(1.0));
                worst = worst.max(e);
            }
        }
        assert!(worst < 1e-11, "worst relative difference {worst:e}");
    }

    #[test]
    fn inline_logarithm_matches_libm_and_its_bin_constants_are_the_logs_of_the_centres() {
        for j in 0..LOG_BINS {
            assert!((LN_BIN_CENTRE[j] - bin_centre(j).ln()).abs() <= 2e-16, "bin {j}");
        }
        let mut x = 1e-300;
        while x < 1e300 {
            let (_, l) = log_bins::<false>(x);
            assert!((l - x.ln()).abs() <= 1e-15 * x.ln().abs().max(1.0), "x={x:e}: {l} vs {}", x.ln());
            x *= 1.0137;
        }
    }

    #[test]
    fn e1_of_one_matches_known_value() {
        let v = e1(C64::new(1.0, 0.0));
        assert!((v.re - 0.219_383_934_395_520_3).abs() < 1e-14, "{v}");
        assert!(v.im.abs() < 1e-15);
    }

    #[test]
    fn e1_on_negative_axis_equals_minus_ei_minus_i_pi() {
        // Ei(1) = 1.8951178163559368, Ei(5) = 40.185275355803177 (tabulated values).
        let v = e1(C64::new(-1.0, 0.0));
        assert!((v.re + 1.895_117_816_355_936_8).abs() < 1e-13, "{v}");
        assert!((v.im + std::f64::consts::PI).abs() < 1e-13);
        let v = e1(C64::new(-5.0, 0.0));
        assert!((v.re + 40.185_275_355_803_18).abs() < 1e-11, "{v}");
    }

    #[test]
    fn exp_e1_agrees_with_integral_representation_in_left_half_plane() {
        for &(re, im) in &[
            (-0.5, 0.3), (-3.0, 2.0), (-0.1, 7.0), (-6.5, 6.5), (-10.0, 20.0), (-25.0, 15.0),
            (-2.0, 0.9), (0.0, 3.0), (0.0, 12.0), (-4.0, 9.0), (-14.0, 10.0), (-1e-3, 30.0),
        ] {
            let u = C64::new(re, im);
            let a = exp_e1(u);
            let b = exp_e1_by_quadrature(u);
            assert!((a - b).norm() <= 1e-9 * b.norm(), "u={u}: {a} vs {b}");
        }
    }

    #[test]
    fn series_and_continued_fraction_agree_where_both_converge() {
        for k in 0..40 {
            let th = 0.5 * std::f64::consts::PI + k as f64 * 0.045 * std::f64::consts::PI / 2.0;
            let r = 5.5 + 0.1 * k as f64;
            let u = C64::from_polar(r, th.min(0.82 * std::f64::consts::PI));
            let s = u.exp() * (-EULER_GAMMA - u.ln() - e1_series_sum(u));
            let c = exp_e1_continued_fraction(u);
            assert!((s - c).norm() <= 1e-11 * c.norm(), "u={u}: {s} vs {c}");
        }
    }

    #[test]
    fn wave_f_is_continuous_across_negative_real_axis() {
        for &x in &[0.3, 2.0, 5.9, 6.1, 20.0, 49.0, 51.0, 80.0] {
            let up = wave_f(C64::new(-x, 1e-10));
            let on = wave_f(C64::new(-x, 0.0));
            let dn = wave_f(C64::new(-x, -1e-10));
            assert!((up - dn).norm() <= 1e-8 * on.norm(), "x={x}: {up} {dn}");
            assert!((up - on).norm() <= 1e-8 * on.norm());
            assert!(on.im.abs() <= 1e-12 * on.norm(), "real on the axis: {on}");
        }
    }

    #[test]
    fn wave_f_satisfies_its_differential_equation() {
        // f'(u) = f(u) - 1/u, checked by a central difference in every evaluation region.
        for &(re, im) in &[(-0.2, 0.1), (-3.0, 4.0), (-8.0, 3.0), (-30.0, 1.0), (-60.0, 5.0), (-2.0, 15.0), (-0.0, 9.0)] {
            let u = C64::new(re, im);
            let h = 1e-5 * u.norm().max(1.0);
            let d = (wave_f(u + C64::new(0.0, h)) - wave_f(u - C64::new(0.0, h))) / C64::new(0.0, 2.0 * h);
            let expect = wave_f(u) - C64::new(1.0, 0.0) / u;
            assert!((d - expect).norm() <= 1e-6 * expect.norm().max(1e-3), "u={u}: {d} vs {expect}");
        }
    }

    #[test]
    fn f0_is_f_plus_log_and_finite_at_origin() {
        for &(re, im) in &[(-0.5, 0.5), (-2.0, -3.0), (-7.0, 1.0), (0.0, 4.0), (-20.0, 30.0)] {
            let u = C64::new(re, im);
            let k = wave_kernel_exact(u);
            let direct = wave_f(u) + (-u).ln();
            assert!((k.f0 - direct).norm() <= 1e-12 * direct.norm().max(1.0), "u={u}");
            assert!((k.f - wave_f(u)).norm() <= 1e-12 * k.f.norm());
        }
        let k0 = wave_kernel_exact(C64::new(0.0, 0.0));
        assert!((k0.f0.re + EULER_GAMMA).abs() < 1e-15 && k0.f0.im == 0.0);
        let k1 = wave_kernel_exact(C64::new(-1e-9, 1e-9));
        assert!((k1.f0 - k0.f0).norm() < 1e-7);
    }
}
