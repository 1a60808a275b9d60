//! Frank close-fit solver: influence matrices (Rankine part once per section, wave part per
//! frequency), the symmetric / antisymmetric split, one LU per class and frequency serving the
//! radiation and every diffraction right-hand side, and the derived hydrodynamic quantities.
//!
//! Unknowns: constant source strengths on the port body panels, then on the lid panels (if the
//! irregular-frequency lid is on). The mirror panel (y -> -y) carries the same strength for the
//! symmetric class (heave, even part of diffraction) and the opposite one for the antisymmetric
//! class (sway, roll, odd part). Body rows collocate dphi/dn at panel midpoints. Lid rows
//! collocate dphi/dz = 0 just below the lid: the interior problem (phi = 0 on the body from
//! continuity when the exterior solution vanishes, no vertical flux through the lid) then has
//! only the trivial solution at every frequency, which removes the irregular frequencies, and
//! is compatible with any exterior waterline potential (a Dirichlet lid phi = 0 is not: the
//! single-layer potential is continuous at the waterline points).
//!
//! Conventions: time factor e^{+i w t}; normal out of the body into the fluid; dofs (sway,
//! heave, roll) with n = (n_y, n_z, y n_z - z n_y), roll about (0, 0) positive starboard down.
//! Waterline potentials and source strengths are per unit displacement (dphi_j/dn = i w n_j);
//! the body potentials of the Haskind quadrature (`RadiationResult::body_potential`) are per
//! unit velocity (dphi_j/dn = n_j, the displacement potential divided by i w): smooth in w and
//! real in the limit w -> infinity (`InfiniteFrequencyResult`).
//!
//! Every `SectionSolver::solve` checks each diagonal damping against the energy flux of its
//! far-field waves and re-solves with doubled body panels where they disagree (see
//! `ENERGY_RELATIVE_TOLERANCE`).

use crate::error::CoreError;
use crate::geometry::{ContourKind, PanelOptions, Panels, SectionGeometry, DEFAULT_BODY_PANELS};
use crate::green::{node_view, rankine_from_nodes, NodeValues};
use crate::lu::solve_dense;
use crate::special::{kernel_table, minus_log_and_column, wave_kernel_impl, wave_kernel_known_impl, wave_kernel_pair_impl, wave_kernel_pair_known_impl, wave_kernel_quad_known_impl, WaveKernel};
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// DOF names of the 2-D problem, in result order.
pub const DOFS: [&str; 3] = ["sway", "heave", "roll"];
/// Symmetry sign of each dof: +1 symmetric (mirror sources equal), -1 antisymmetric.
const DOF_SIGN: [f64; 3] = [-1.0, 1.0, -1.0];

/// An incident regular wave of unit amplitude: wave number k (rad/m, its own, not w^2/g) and
/// heading mu (radians: pi head seas, pi/2 travelling to +y, 0 following).
#[derive(Debug, Clone, Copy)]
pub struct Wave {
    pub k: f64,
    pub heading: f64,
}

/// Radiation results at one frequency (per unit length, per unit motion amplitude).
#[derive(Debug, Clone, PartialEq)]
pub struct RadiationResult {
    /// a[i][j]: force in dof i due to motion of dof j, kg/m (roll: kg m/m, kg m^2/m).
    pub added_mass: [[f64; 3]; 3],
    pub damping: [[f64; 3]; 3],
    /// Source strengths of the port panels (body then lid) per radiating dof, m/s per m of motion.
    pub sources: [Vec<C64>; 3],
    /// phi_j at the waterline points (port points, then their starboard mirrors), m^2/s per m.
    pub waterline_potential: [Vec<C64>; 3],
    /// Far-field wave amplitude per unit motion, [port (+y), starboard (-y)].
    pub far_field: [[C64; 2]; 3],
    /// Energy flux of the far-field waves as a damping, rho g^2 (|A+|^2 + |A-|^2) / (2 w^3)
    /// (THEORY.md section 2): what b_jj must equal.
    pub energy_flux: [f64; 3],
    /// phi_j per unit velocity at the nodes of the solver's `Quadrature` (complex, m^2/s per m/s;
    /// roll per rad/s), for the Haskind exciting force.
    pub body_potential: [Vec<C64>; 3],
}

/// Diffraction results for one incident wave of unit amplitude.
#[derive(Debug, Clone, PartialEq)]
pub struct DiffractionResult {
    pub froude_krylov: [C64; 3],
    pub direct: [C64; 3],
    pub haskind: [C64; 3],
    /// phi_D at the waterline points (same order as the radiation potentials).
    pub waterline_potential: Vec<C64>,
    /// Far-field amplitude of the scattered (diffracted) wave, [port (+y), starboard (-y)]: for
    /// a beam-sea wave travelling to +y at zero speed (k = omega^2/g) the reflection coefficient
    /// is the starboard one and the transmission coefficient 1 + the port one.
    pub far_field: [C64; 2],
    pub sources_port: Vec<C64>,
    pub sources_starboard: Vec<C64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResult {
    pub omega: f64,
    /// Body panels (port side, all contours) of the panelling that produced this result: the
    /// requested one, or a refined one where the energy check failed on it.
    pub body_panels: usize,
    /// Richardson-extrapolated (2 X(N) - X(N/2)); false for a panelling solved without a
    /// partner, and where `SectionSolver::solve` fell back on the N-panel solution alone (a
    /// sharp resonance, see there).
    pub extrapolated: bool,
    /// False where `SectionSolver::solve` answered a twin-hull frequency that no extrapolated
    /// solution passed the energy check at (a gap resonance narrower than the panels resolve,
    /// whose frequency moves with N): by the N-panel solution that balances its energy, or, where
    /// none does, with the far-field damping (`far_field_damping`); see there. True for every
    /// checked result that passed, and for unchecked ones (`Panelling::solve`, no lid).
    pub resolved: bool,
    /// The near-field/far-field disagreement of the solution that answered (before any damping
    /// was replaced): the largest over the dofs of max(0, |b_jj - F_j| - floor_j) /
    /// max(|b_jj|, F_j) (floor_j the energy check's `ENERGY_FLOOR` w S_j): at most
    /// `ENERGY_RELATIVE_TOLERANCE` where the check passed; 0 where not measured
    /// (`Panelling::solve`).
    pub energy_mismatch: f64,
    /// The N- and N/2-panel solutions' disagreement at the panelling that answered: the largest
    /// over the dofs of |a_jj(N) - a_jj(N/2)| / max(|a_jj(N)|, |a_jj(N/2)|) (see
    /// `RICHARDSON_DISAGREEMENT`); 0 without a Richardson partner.
    pub panel_disagreement: f64,
    pub radiation: RadiationResult,
    pub diffraction: Vec<DiffractionResult>,
}

/// The body as a quadrature for sums over the whole contour (port panels and their starboard
/// mirrors) of one panelling, so that for instance the Haskind force of any incident wave is
///   f_j = -rho i w sum_q weight_q phi_j,q (dphi_0/dn)_q,
/// the Froude-Krylov force f_j = -rho g sum_q weight_q e^{k z_q - i k y_q sin mu} normal_j,q
/// (phi_0 = (i g / w0) e^{k z - i k y sin mu} the incident wave of unit amplitude), and the
/// radiation force -rho (i w)^2 sum_q weight_q phi_k,q normal_j,q (phi per unit velocity).
/// With Richardson extrapolation the nodes of the N-panel solution (weight 2 x panel length)
/// are followed by those of the N/2-panel one (weight -1 x panel length), so every such sum is
/// the extrapolated 2 X(N) - X(N/2); without it the weights are the panel lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct Quadrature {
    /// Panel midpoints (y, z), m: port ones, then their mirrors (-y, z); fine, then coarse.
    pub nodes: Vec<[f64; 2]>,
    /// Mode normals (n_y, n_z, y n_z - z n_y) at the nodes, out of the body into the fluid.
    pub normals: Vec<[f64; 3]>,
    /// Panel length times the Richardson factor, m.
    pub weights: Vec<f64>,
}

impl Quadrature {
    pub fn len(&self) -> usize {
        self.nodes.len()
    }
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
    fn scaled(mut self, factor: f64) -> Self {
        self.weights.iter_mut().for_each(|w| *w *= factor);
        self
    }
    fn append(mut self, other: Quadrature) -> Self {
        self.nodes.extend(other.nodes);
        self.normals.extend(other.normals);
        self.weights.extend(other.weights);
        self
    }
}

/// The infinite-frequency problem (phi = 0 on the free surface) of one panelling.
#[derive(Debug, Clone, PartialEq)]
pub struct InfiniteFrequencyResult {
    /// a_inf[i][j] (Richardson-extrapolated when enabled), kg/m as `RadiationResult`.
    pub added_mass: [[f64; 3]; 3],
    /// phi_j,inf per unit velocity at the nodes of the panelling's `Quadrature` (real).
    pub body_potential: [Vec<f64>; 3],
    pub body_panels: usize,
}

/// Assembled systems of one frequency (the bare-LU benchmark factors these).
pub struct Assembled {
    pub nu: f64,
    pub sym: Mat<C64>,
    pub anti: Mat<C64>,
    /// Potentials at body midpoints per unknown, both classes (nb x m, row-major).
    pot_body_sym: Vec<C64>,
    pot_body_anti: Vec<C64>,
    /// Potentials at waterline points per unknown (nw x m).
    pot_wl_sym: Vec<C64>,
    pot_wl_anti: Vec<C64>,
    /// e^{nu(zeta + i eta)} at the nodes (far-field amplitudes).
    node_exp: Vec<C64>,
}

/// One panelling of a section: panels and the frequency-independent Rankine influence.
#[derive(Debug, Clone)]
pub struct CloseFit {
    pub panels: Panels,
    nb: usize,
    nl: usize,
    /// Field points: body midpoints, lid midpoints, waterline points.
    field: Vec<[f64; 2]>,
    /// Per unknown: node indices and dZ/ds of the port panel.
    ends: Vec<(usize, usize)>,
    tau: Vec<C64>,
    /// Rankine influence at body midpoints of body unknowns (nb x nb): potential and normal
    /// derivative, of the direct panel and of the mirror panel (each with its image).
    r_pot_d: Vec<f64>,
    r_pot_m: Vec<f64>,
    r_nor_d: Vec<f64>,
    r_nor_m: Vec<f64>,
    /// Per (field point, node), row-major: the frequency-independent parts of the wave kernel
    /// (see `PairLog`); empty above `PAIR_LOG_MAX_NODES` nodes (then computed per frequency).
    logs: Vec<PairLog>,
}

/// ln(-Z') and the kernel table column of the direct and the mirror Z of a (field point,
/// node) pair (Z' = Re Z + i |Im Z|, `special::minus_log_and_column`): ln(-nu Z') = ln nu +
/// ln(-Z'), so per frequency the kernel needs only ln nu.
#[derive(Debug, Clone, Copy)]
struct PairLog {
    d: C64,
    m: C64,
    iq: [u8; 2],
}

/// Panellings with more nodes than this compute the kernel's logarithms per frequency instead
/// of keeping `PairLog`s (40 bytes per field point and node: 1.2 MB at 128 body panels).
const PAIR_LOG_MAX_NODES: usize = 200;

/// The kernel values at a node for the direct and the mirror segment ends; free-surface field
/// points need the potential only (f is singular at their own node and is not used).
#[inline(always)]
fn node_values(kd: WaveKernel, km: WaveKernel, ed: C64, em: C64, on_body: bool) -> (NodeValues, NodeValues) {
    let zero = C64::new(0.0, 0.0);
    let (fd, fm) = if on_body { (kd.f, km.f) } else { (zero, zero) };
    (NodeValues { f0: kd.f0, f: fd, e: ed }, NodeValues { f0: km.f0, f: fm, e: em })
}

fn image(p: [f64; 2]) -> [f64; 2] {
    [p[0], -p[1]]
}
fn mirror(p: [f64; 2]) -> [f64; 2] {
    [-p[0], p[1]]
}
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn check_positive(name: &str, v: f64) -> Result<(), CoreError> {
    if !(v.is_finite() && v > 0.0) {
        return Err(CoreError::InvalidParameter(format!("{name} = {v}: expected a finite number > 0")));
    }
    Ok(())
}

/// Factor and solve assembled systems only (the dense-LU work of a solve), with the same
/// right-hand-side counts; returns a checksum so the work cannot be optimised away.
pub fn factor_solve_only(asm: &Assembled, n_rhs_sym: usize, n_rhs_anti: usize) -> C64 {
    CloseFit::factor_solve_only_impl(asm, n_rhs_sym, n_rhs_anti)
}

impl CloseFit {
    pub fn from_geometry(geom: &SectionGeometry, opts: PanelOptions) -> Result<Self, CoreError> {
        Self::from_panels(Panels::new(geom, opts)?)
    }

    /// Build from a given panelling (used for the halved Richardson panelling).
    pub fn from_panels(panels: Panels) -> Result<Self, CoreError> {
        // The systems are small and the batch parallelises over tasks: keep faer sequential
        // (which also keeps results bitwise reproducible).
        faer::set_global_parallelism(faer::Par::Seq);
        let nb = panels.body.len();
        let nl = panels.lid.len();
        let mut field: Vec<[f64; 2]> = panels.body.iter().map(|p| p.mid).collect();
        field.extend(panels.lid.iter().map(|p| p.mid));
        field.extend(panels.waterline.iter().copied());
        let all: Vec<_> = panels.body.iter().chain(panels.lid.iter()).collect();
        let ends = all.iter().map(|p| (p.ia, p.ib)).collect();
        let tau = all.iter().map(|p| C64::new(p.t[1], -p.t[0])).collect();
        let mut r_pot_d = vec![0.0; nb * nb];
        let mut r_pot_m = vec![0.0; nb * nb];
        let mut r_nor_d = vec![0.0; nb * nb];
        let mut r_nor_m = vec![0.0; nb * nb];
        // each field point's view of every node and of its mirror, image and mirrored image: the
        // segment integrals of neighbouring panels share their common node's logarithm and angle
        let nn = panels.nodes.len();
        let mut views = vec![[node_view([0.0, -1.0], [0.0, 0.0]); 4]; nn];
        for (i, pi) in panels.body.iter().enumerate() {
            let x = pi.mid;
            for (v, q) in views.iter_mut().zip(&panels.nodes) {
                *v = [node_view(x, *q), node_view(x, mirror(*q)), node_view(x, image(*q)), node_view(x, image(mirror(*q)))];
            }
            for (j, pj) in panels.body.iter().enumerate() {
                let (va, vb) = (&views[pj.ia], &views[pj.ib]);
                let (pd, gd) = rankine_from_nodes(&va[0], &vb[0]);
                let (pm, gm) = rankine_from_nodes(&va[1], &vb[1]);
                let (pid, gi) = rankine_from_nodes(&va[2], &vb[2]);
                let (pmi, gmi) = rankine_from_nodes(&va[3], &vb[3]);
                let k = i * nb + j;
                r_pot_d[k] = pd - pid;
                r_pot_m[k] = pm - pmi;
                // Self panel: the principal value vanishes, the jump from the fluid side is +pi.
                let gd = if i == j { [PI * pi.n[0], PI * pi.n[1]] } else { gd };
                r_nor_d[k] = dot(gd, pi.n) - dot(gi, pi.n);
                r_nor_m[k] = dot(gm, pi.n) - dot(gmi, pi.n);
            }
        }
        let logs = if nn <= PAIR_LOG_MAX_NODES {
            field
                .iter()
                .flat_map(|x| {
                    panels.nodes.iter().map(move |q| {
                        let (d, iqd) = minus_log_and_column(C64::new(x[1] + q[1], x[0] - q[0]));
                        let (m, iqm) = minus_log_and_column(C64::new(x[1] + q[1], x[0] + q[0]));
                        PairLog { d, m, iq: [iqd, iqm] }
                    })
                })
                .collect()
        } else {
            Vec::new()
        };
        let s = CloseFit { panels, nb, nl, field, ends, tau, r_pot_d, r_pot_m, r_nor_d, r_nor_m, logs };
        if s.r_pot_d.iter().chain(&s.r_nor_d).chain(&s.r_pot_m).chain(&s.r_nor_m).any(|v| !v.is_finite()) {
            return Err(CoreError::Numerical("non-finite Rankine influence coefficients (degenerate panels)".into()));
        }
        Ok(s)
    }

    pub fn n_body(&self) -> usize {
        self.nb
    }
    pub fn n_lid(&self) -> usize {
        self.nl
    }
    pub fn n_unknowns(&self) -> usize {
        self.nb + self.nl
    }
    /// Waterline points: port ones then their starboard mirrors, (y, z).
    pub fn waterline_points(&self) -> Vec<[f64; 2]> {
        self.panels.waterline_points()
    }

    /// Mode normals (n_y, n_z, y n_z - z n_y) at the port body midpoints.
    fn mode_normals(&self) -> Vec<[f64; 3]> {
        self.panels.body.iter().map(|p| [p.n[0], p.n[1], p.mid[0] * p.n[1] - p.mid[1] * p.n[0]]).collect()
    }

    /// This panelling's body as a quadrature: port midpoints then their mirrors, weights the
    /// panel lengths (a mirror normal is the port one times the dof's symmetry sign).
    pub fn quadrature(&self) -> Quadrature {
        let body = &self.panels.body;
        let nm = self.mode_normals();
        let mut nodes: Vec<[f64; 2]> = body.iter().map(|p| p.mid).collect();
        nodes.extend(body.iter().map(|p| mirror(p.mid)));
        let mut normals = nm.clone();
        normals.extend(nm.iter().map(|n| [n[0] * DOF_SIGN[0], n[1] * DOF_SIGN[1], n[2] * DOF_SIGN[2]]));
        let mut weights: Vec<f64> = body.iter().map(|p| p.length).collect();
        weights.extend_from_within(..);
        Quadrature { nodes, normals, weights }
    }

    /// The infinite-frequency problem (phi = 0 on z = 0: Green function ln r - ln r', the
    /// Rankine part already built; no wave part, and no lid, since the interior problem with
    /// phi = 0 on the waterline has no eigenvalues). Returns a_inf per unit density and phi_j
    /// per unit velocity at `quadrature()`'s nodes.
    pub fn solve_infinite(&self) -> Result<([[f64; 3]; 3], [Vec<f64>; 3]), CoreError> {
        let nb = self.nb;
        let sym = Mat::<f64>::from_fn(nb, nb, |i, j| self.r_nor_d[i * nb + j] + self.r_nor_m[i * nb + j]);
        let anti = Mat::<f64>::from_fn(nb, nb, |i, j| self.r_nor_d[i * nb + j] - self.r_nor_m[i * nb + j]);
        let nmodes = self.mode_normals();
        let rhs_s = Mat::<f64>::from_fn(nb, 1, |i, _| nmodes[i][1]);
        let rhs_a = Mat::<f64>::from_fn(nb, 2, |i, c| nmodes[i][2 * c]);
        let xs = sym.partial_piv_lu().solve(&rhs_s);
        let xa = anti.partial_piv_lu().solve(&rhs_a);
        let cols: [(&Mat<f64>, usize); 3] = [(&xa, 0), (&xs, 0), (&xa, 1)];
        let mut potential: [Vec<f64>; 3] = Default::default();
        let mut q = [[0.0; 3]; 3];
        for (j, (x, c)) in cols.iter().enumerate() {
            let s = DOF_SIGN[j]; // mirror panel strength
            let phi: Vec<f64> =
                (0..nb).map(|i| (0..nb).map(|k| (self.r_pot_d[i * nb + k] + s * self.r_pot_m[i * nb + k]) * x[(k, *c)]).sum()).collect();
            for i in (0..3).filter(|&i| DOF_SIGN[i] == DOF_SIGN[j]) {
                q[i][j] = -(0..nb).map(|k| phi[k] * (2.0 * nmodes[k][i] * self.panels.body[k].length)).sum::<f64>();
            }
            let mut v = phi.clone();
            v.extend(phi.iter().map(|p| p * s));
            potential[j] = v;
        }
        if q.iter().flatten().chain(potential.iter().flatten()).any(|v| !v.is_finite()) {
            return Err(CoreError::Numerical(
                "infinite frequency: the Rankine system is singular (non-finite added mass or potential)".into(),
            ));
        }
        Ok((q, potential))
    }

    /// Assemble both systems and the potential-evaluation matrices at frequency omega.
    /// Uses fused multiply-adds in the kernel where the CPU has them (detected at run time; the
    /// results of a given machine are the same on every call, serial or parallel).
    pub fn assemble(&self, omega: f64, g: f64) -> Result<Assembled, CoreError> {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx") {
                // SAFETY: the avx and fma features were detected at run time.
                return unsafe { self.assemble_fma(omega, g) };
            }
        }
        self.assemble_impl::<false>(omega, g)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,fma")]
    unsafe fn assemble_fma(&self, omega: f64, g: f64) -> Result<Assembled, CoreError> {
        self.assemble_impl::<true>(omega, g)
    }

    #[inline(always)]
    fn assemble_impl<const FMA: bool>(&self, omega: f64, g: f64) -> Result<Assembled, CoreError> {
        check_positive("omega", omega)?;
        check_positive("g", g)?;
        let nu = omega * omega / g;
        let nb = self.nb;
        let m = self.nb + self.nl;
        let nodes = &self.panels.nodes;
        let nn = nodes.len();
        let nw = self.panels.waterline.len();
        let mut sym = Mat::<C64>::zeros(m, m);
        let mut anti = Mat::<C64>::zeros(m, m);
        let mut pot_body_sym = vec![C64::new(0.0, 0.0); nb * m];
        let mut pot_body_anti = vec![C64::new(0.0, 0.0); nb * m];
        let mut pot_wl_sym = vec![C64::new(0.0, 0.0); nw * m];
        let mut pot_wl_anti = vec![C64::new(0.0, 0.0); nw * m];
        let zero = C64::new(0.0, 0.0);
        let mut vd = vec![NodeValues { f0: zero, f: zero, e: zero }; nn];
        let mut vm = vd.clone();
        let kt = kernel_table();
        let body_normals: Vec<[f64; 2]> = self.panels.body.iter().map(|p| p.n).collect();
        // e^{nu Z} factorises into field and node parts: e^{nu(z + i y)} e^{nu(zeta -+ i eta)}.
        // The node parts of the direct and the mirror Z are conjugates, e^{nu zeta} e^{-+ i nu eta}.
        let en_m: Vec<C64> = nodes.iter().map(|q| (C64::new(q[1], q[0]) * nu).exp()).collect();
        let en_d: Vec<C64> = en_m.iter().map(|e| e.conj()).collect();
        // Per unknown: 1/(nu tau) and 1/tau of the port panel and of its mirror (tau -> conj tau).
        let inv_t: Vec<C64> = self.tau.iter().map(|t| C64::new(1.0, 0.0) / t).collect();
        let two_pi = 2.0 * PI;
        let inv_nu = 1.0 / nu; // a product per entry instead of two divisions
        let ln_nu = nu.ln();
        let with_logs = !self.logs.is_empty();
        for (fi, x) in self.field.iter().enumerate() {
            let ef = (C64::new(x[1], x[0]) * nu).exp();
            let on_body = fi < nb;
            let logs = if with_logs { &self.logs[fi * nn..(fi + 1) * nn] } else { &[] };
            let mut k = 0;
            while k < nn {
                // Z = (z + zeta) + i (y - eta) for the node and for its mirror (-eta, zeta).
                let q = nodes[k];
                let ud = C64::new(x[1] + q[1], x[0] - q[0]) * nu;
                let um = C64::new(x[1] + q[1], x[0] + q[0]) * nu;
                let ed = ef * en_d[k];
                let em = ef * en_m[k];
                if with_logs && k + 1 < nn && q[0] != 0.0 && nodes[k + 1][0] != 0.0 {
                    // two nodes at once (neither on the centreline)
                    let q1 = nodes[k + 1];
                    let ud1 = C64::new(x[1] + q1[1], x[0] - q1[0]) * nu;
                    let um1 = C64::new(x[1] + q1[1], x[0] + q1[0]) * nu;
                    let ed1 = ef * en_d[k + 1];
                    let em1 = ef * en_m[k + 1];
                    let (l0, l1) = (&logs[k], &logs[k + 1]);
                    let r = wave_kernel_quad_known_impl::<FMA>(
                        kt,
                        [ud, um, ud1, um1],
                        [ed, em, ed1, em1],
                        [l0.d, l0.m, l1.d, l1.m],
                        [l0.iq[0], l0.iq[1], l1.iq[0], l1.iq[1]],
                        ln_nu,
                    );
                    (vd[k], vm[k]) = node_values(r[0], r[1], ed, em, on_body);
                    (vd[k + 1], vm[k + 1]) = node_values(r[2], r[3], ed1, em1, on_body);
                    k += 2;
                    continue;
                }
                // a node on the centreline is its own mirror
                let [kd, km] = match (logs.get(k), q[0] == 0.0) {
                    (Some(l), true) => {
                        let k = wave_kernel_known_impl::<FMA>(kt, ud, ed, l.d, l.iq[0], ln_nu);
                        [k, k]
                    }
                    (Some(l), false) => wave_kernel_pair_known_impl::<FMA>(kt, [ud, um], [ed, em], [l.d, l.m], l.iq, ln_nu),
                    (None, true) => {
                        let k = wave_kernel_impl::<FMA>(kt, ud, ed);
                        [k, k]
                    }
                    (None, false) => wave_kernel_pair_impl::<FMA>(kt, [ud, um], [ed, em]),
                };
                (vd[k], vm[k]) = node_values(kd, km, ed, em, on_body);
                k += 1;
            }
            let is_body = fi < nb;
            let is_lid = fi >= nb && fi < m;
            let nzy = if is_body { C64::new(body_normals[fi][1], body_normals[fi][0]) } else { C64::new(0.0, 0.0) };
            for j in 0..m {
                let (ia, ib) = self.ends[j];
                let it = inv_t[j];
                let itm = it.conj(); // the mirror segment runs (-y_a, z_a) -> (-y_b, z_b)
                let (a, b) = (&vd[ia], &vd[ib]);
                let (am, bm) = (&vm[ia], &vm[ib]);
                // potential: -2 Re([F0]/(nu tau)) + 2 pi i Re([e]/(nu tau))
                let pfd = (b.f0 - a.f0) * it;
                let ped = (b.e - a.e) * it;
                let pfm = (bm.f0 - am.f0) * itm;
                let pem = (bm.e - am.e) * itm;
                let mut pd = C64::new(-2.0 * pfd.re * inv_nu, two_pi * ped.re * inv_nu);
                let mut pm = C64::new(-2.0 * pfm.re * inv_nu, two_pi * pem.re * inv_nu);
                if is_body && j < nb {
                    let k = fi * nb + j;
                    pd += self.r_pot_d[k];
                    pm += self.r_pot_m[k];
                }
                if is_body {
                    pot_body_sym[fi * m + j] = pd + pm;
                    pot_body_anti[fi * m + j] = pd - pm;
                    // normal derivative: -2 Re((n_z + i n_y)[f]/tau) + 2 pi i Re((n_z + i n_y)[e]/tau)
                    let wd = nzy * it;
                    let wm = nzy * itm;
                    let dfd = (b.f - a.f) * wd;
                    let ded = ped * nzy;
                    let dfm = (bm.f - am.f) * wm;
                    let dem = pem * nzy;
                    let mut dd = C64::new(-2.0 * dfd.re, two_pi * ded.re);
                    let mut dm = C64::new(-2.0 * dfm.re, two_pi * dem.re);
                    if j < nb {
                        let k = fi * nb + j;
                        dd += self.r_nor_d[k];
                        dm += self.r_nor_m[k];
                    }
                    // SAFETY: fi < nb <= m and j < m by the loop bounds.
                    unsafe {
                        *sym.get_mut_unchecked(fi, j) = dd + dm;
                        *anti.get_mut_unchecked(fi, j) = dd - dm;
                    }
                } else if is_lid {
                    // dphi/dz = nu phi - 2 pi sigma_lid just below a free-surface source sheet;
                    // the lid row imposes dphi/dz = 0 there (interior Neumann on the lid).
                    let jump = if j == fi { C64::new(-2.0 * PI, 0.0) } else { C64::new(0.0, 0.0) };
                    // SAFETY: fi < m and j < m by the loop bounds.
                    unsafe {
                        *sym.get_mut_unchecked(fi, j) = (pd + pm) * nu + jump;
                        *anti.get_mut_unchecked(fi, j) = (pd - pm) * nu + jump;
                    }
                } else {
                    let w = fi - m;
                    pot_wl_sym[w * m + j] = pd + pm;
                    pot_wl_anti[w * m + j] = pd - pm;
                }
            }
        }
        Ok(Assembled { nu, sym, anti, pot_body_sym, pot_body_anti, pot_wl_sym, pot_wl_anti, node_exp: en_m })
    }

    /// Radiation and diffraction at one frequency.
    pub fn solve(&self, omega: f64, waves: &[Wave], rho: f64, g: f64) -> Result<FrequencyResult, CoreError> {
        check_positive("rho", rho)?;
        for (w, wave) in waves.iter().enumerate() {
            check_positive(&format!("wave {w}: wave number k"), wave.k)?;
            if !wave.heading.is_finite() {
                return Err(CoreError::InvalidParameter(format!("wave {w}: heading = {} is not finite", wave.heading)));
            }
        }
        let asm = self.assemble(omega, g)?;
        self.solve_assembled(&asm, omega, waves, rho, g)
    }

    pub fn solve_assembled(&self, asm: &Assembled, omega: f64, waves: &[Wave], rho: f64, g: f64) -> Result<FrequencyResult, CoreError> {
        let nb = self.nb;
        let m = self.nb + self.nl;
        let nw = self.panels.waterline.len();
        let body = &self.panels.body;
        let nmodes = self.mode_normals();
        let nwave = waves.len();
        // Incident-wave normal velocity at port and mirror midpoints.
        let mut vi_p = vec![C64::new(0.0, 0.0); nwave * nb];
        let mut vi_m = vec![C64::new(0.0, 0.0); nwave * nb];
        let mut e_p = vec![C64::new(0.0, 0.0); nwave * nb];
        let mut e_m = vec![C64::new(0.0, 0.0); nwave * nb];
        for (w, wave) in waves.iter().enumerate() {
            let k = wave.k;
            let s = wave.heading.sin();
            let w0 = (g * k).sqrt();
            let amp = C64::new(0.0, g / w0 * k);
            for (i, p) in body.iter().enumerate() {
                let (y, z) = (p.mid[0], p.mid[1]);
                let ep = C64::from_polar((k * z).exp(), -k * y * s);
                let em = ep.conj(); // the mirror midpoint (-y, z)
                e_p[w * nb + i] = ep;
                e_m[w * nb + i] = em;
                vi_p[w * nb + i] = amp * ep * C64::new(p.n[1], -s * p.n[0]);
                vi_m[w * nb + i] = amp * em * C64::new(p.n[1], s * p.n[0]);
            }
        }
        // Right-hand sides: symmetric [heave, even diffraction...], antisymmetric [sway, roll, odd...].
        let mut rhs_s = Mat::<C64>::zeros(m, 1 + nwave);
        let mut rhs_a = Mat::<C64>::zeros(m, 2 + nwave);
        for i in 0..nb {
            rhs_s[(i, 0)] = C64::new(nmodes[i][1], 0.0);
            rhs_a[(i, 0)] = C64::new(nmodes[i][0], 0.0);
            rhs_a[(i, 1)] = C64::new(nmodes[i][2], 0.0);
            for w in 0..nwave {
                let (a, b) = (vi_p[w * nb + i], vi_m[w * nb + i]);
                rhs_s[(i, 1 + w)] = -(a + b) * 0.5;
                rhs_a[(i, 2 + w)] = -(a - b) * 0.5;
            }
        }
        let xs = solve_dense(&asm.sym, &rhs_s);
        let xa = solve_dense(&asm.anti, &rhs_a);
        for x in [&xs, &xa] {
            for j in 0..x.ncols() {
                for i in 0..m {
                    if !x[(i, j)].re.is_finite() || !x[(i, j)].im.is_finite() {
                        return Err(CoreError::Numerical(format!(
                            "omega = {omega}: the close-fit system is singular or ill-conditioned (non-finite source strength)"
                        )));
                    }
                }
            }
        }
        let iw = C64::new(0.0, omega);
        // Potential at rows of an evaluation matrix for a solution column.
        let eval = |mat: &[C64], rows: usize, x: &Mat<C64>, col: usize| -> Vec<C64> {
            let xc: Vec<C64> = (0..m).map(|j| x[(j, col)]).collect();
            mat.chunks_exact(m).take(rows).map(|row| row.iter().zip(&xc).map(|(a, b)| a * b).sum()).collect()
        };
        // Radiation (per unit displacement: phi = i w phi~).
        let cols: [(&Mat<C64>, usize, &[C64], &[C64]); 3] = [
            (&xa, 0, &asm.pot_body_anti, &asm.pot_wl_anti),
            (&xs, 0, &asm.pot_body_sym, &asm.pot_wl_sym),
            (&xa, 1, &asm.pot_body_anti, &asm.pot_wl_anti),
        ];
        // Far-field panel factors T = [e^{nu(zeta + i eta)}] / (nu conj tau), shared by the modes.
        let nu = asm.nu;
        let en = &asm.node_exp;
        let far_t: Vec<C64> = (0..m)
            .map(|k| {
                let (a, b) = self.ends[k];
                (en[b] - en[a]) / (self.tau[k].conj() * nu)
            })
            .collect();
        let mut phi_body: Vec<Vec<C64>> = Vec::with_capacity(3);
        let mut added_mass = [[0.0; 3]; 3];
        let mut damping = [[0.0; 3]; 3];
        let mut sources: [Vec<C64>; 3] = Default::default();
        let mut wl: [Vec<C64>; 3] = Default::default();
        let mut far_field = [[C64::new(0.0, 0.0); 2]; 3];
        for (j, (x, c, pb, pw)) in cols.iter().enumerate() {
            let phi = eval(pb, nb, x, *c);
            let s = DOF_SIGN[j];
            for i in 0..3 {
                if DOF_SIGN[i] != s {
                    continue;
                }
                let q: C64 = (0..nb).map(|k| phi[k] * (2.0 * nmodes[k][i] * body[k].length)).sum();
                added_mass[i][j] = -rho * q.re;
                damping[i][j] = rho * omega * q.im;
            }
            sources[j] = (0..m).map(|k| iw * x[(k, *c)]).collect();
            let pwl = eval(pw, nw, x, *c);
            let mut v: Vec<C64> = pwl.iter().map(|p| iw * p).collect();
            v.extend(pwl.iter().map(|p| iw * p * s));
            wl[j] = v;
            // Far field: C+ = sum sigma (T + s conj T), T = [e^{nu(zeta + i eta)}] / (nu conj tau).
            let mut cplus = C64::new(0.0, 0.0);
            for k in 0..m {
                let t = far_t[k];
                cplus += x[(k, *c)] * (t + t.conj() * s);
            }
            let ap = cplus * iw * (2.0 * PI * omega / g);
            far_field[j] = [ap, ap * s];
            phi_body.push(phi);
        }
        // Diffraction.
        let mut diffraction = Vec::with_capacity(nwave);
        for w in 0..nwave {
            let phe = eval(&asm.pot_body_sym, nb, &xs, 1 + w);
            let pho = eval(&asm.pot_body_anti, nb, &xa, 2 + w);
            let mut fk = [C64::new(0.0, 0.0); 3];
            let mut fd = [C64::new(0.0, 0.0); 3];
            let mut fh = [C64::new(0.0, 0.0); 3];
            for j in 0..3 {
                let s = DOF_SIGN[j];
                let even = s > 0.0;
                for k in 0..nb {
                    let l = body[k].length;
                    let nj = nmodes[k][j];
                    let part = if even { phe[k] } else { pho[k] };
                    fd[j] += iw * rho * 2.0 * part * nj * l;
                    fh[j] += -rho * iw * phi_body[j][k] * (vi_p[w * nb + k] + vi_m[w * nb + k] * s) * l;
                    fk[j] += -rho * g * (e_p[w * nb + k] + e_m[w * nb + k] * s) * nj * l;
                }
            }
            let we = eval(&asm.pot_wl_sym, nw, &xs, 1 + w);
            let wo = eval(&asm.pot_wl_anti, nw, &xa, 2 + w);
            let mut wlp: Vec<C64> = (0..nw).map(|i| we[i] + wo[i]).collect();
            wlp.extend((0..nw).map(|i| we[i] - wo[i]));
            let sp: Vec<C64> = (0..m).map(|k| xs[(k, 1 + w)] + xa[(k, 2 + w)]).collect();
            let ss: Vec<C64> = (0..m).map(|k| xs[(k, 1 + w)] - xa[(k, 2 + w)]).collect();
            // as the radiated waves, with the sources of port panels and of their mirrors
            let scale = 2.0 * PI * omega / g;
            let (mut plus, mut minus) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
            for k in 0..m {
                let t = far_t[k];
                plus += sp[k] * t + ss[k] * t.conj();
                minus += ss[k] * t + sp[k] * t.conj();
            }
            diffraction.push(DiffractionResult {
                froude_krylov: fk,
                direct: fd,
                haskind: fh,
                waterline_potential: wlp,
                far_field: [plus * scale, minus * scale],
                sources_port: sp,
                sources_starboard: ss,
            });
        }
        // per unit velocity at `quadrature()`'s nodes: port midpoints, then mirrors (s_j phi);
        // room for a Richardson partner's nodes too (`Panelling::solve` appends them)
        let mut body_potential: [Vec<C64>; 3] = Default::default();
        for (j, (phi, out)) in phi_body.into_iter().zip(body_potential.iter_mut()).enumerate() {
            *out = Vec::with_capacity(3 * nb);
            out.extend_from_slice(&phi);
            out.extend(phi.iter().map(|p| p * DOF_SIGN[j]));
        }
        let out = FrequencyResult {
            omega,
            body_panels: nb,
            extrapolated: false,
            resolved: true,
            energy_mismatch: 0.0,
            panel_disagreement: 0.0,
            radiation: RadiationResult {
                added_mass,
                damping,
                sources,
                waterline_potential: wl,
                energy_flux: energy_flux(&far_field, rho, g, omega),
                far_field,
                body_potential,
            },
            diffraction,
        };
        if !result_is_finite(&out) {
            return Err(CoreError::Numerical(format!("omega = {omega}: non-finite result")));
        }
        Ok(out)
    }

    /// Factor and solve the assembled systems only (the dense-LU work of `solve`, for the
    /// benchmark): returns a checksum so the work cannot be optimised away.
    pub fn factor_solve_only_impl(asm: &Assembled, n_rhs_sym: usize, n_rhs_anti: usize) -> C64 {
        let m = asm.sym.nrows();
        let rs = Mat::<C64>::from_fn(m, n_rhs_sym, |i, j| C64::new(1.0 + i as f64, j as f64));
        let ra = Mat::<C64>::from_fn(m, n_rhs_anti, |i, j| C64::new(1.0 - i as f64, j as f64));
        let xs = solve_dense(&asm.sym, &rs);
        let xa = solve_dense(&asm.anti, &ra);
        xs[(0, 0)] + xa[(0, 0)]
    }
}

/// rho g^2 (|A+|^2 + |A-|^2) / (2 w^3) per dof: the damping the far-field waves carry away.
fn energy_flux(far_field: &[[C64; 2]; 3], rho: f64, g: f64, omega: f64) -> [f64; 3] {
    far_field.map(|a| rho * g * g * (a[0].norm_sqr() + a[1].norm_sqr()) / (2.0 * omega.powi(3)))
}

fn result_is_finite(r: &FrequencyResult) -> bool {
    let c = |v: &C64| v.re.is_finite() && v.im.is_finite();
    let rad = &r.radiation;
    rad.added_mass.iter().flatten().all(|v| v.is_finite())
        && rad.damping.iter().flatten().all(|v| v.is_finite())
        && rad.sources.iter().flatten().all(c)
        && rad.waterline_potential.iter().flatten().all(c)
        && rad.far_field.iter().flatten().all(c)
        && rad.energy_flux.iter().all(|v| v.is_finite())
        && rad.body_potential.iter().flatten().all(c)
        && r.diffraction.iter().all(|d| {
            d.froude_krylov.iter().all(c)
                && d.direct.iter().all(c)
                && d.haskind.iter().all(c)
                && d.waterline_potential.iter().all(c)
                && d.far_field.iter().all(c)
                && d.sources_port.iter().all(c)
                && d.sources_starboard.iter().all(c)
        })
}

/// Energy check: a diagonal damping b_jj agrees with the energy flux F_j of its far-field waves
/// (`RadiationResult::energy_flux`) when
///   |b_jj - F_j| <= ENERGY_RELATIVE_TOLERANCE max(|b_jj|, F_j) + ENERGY_FLOOR w S_j,
/// S_j = |a_jj| for sway and heave and max(|a44|, L^2 |a22|) for roll (L the section's size:
/// the largest |y| or |z| of its points), so that values tiny against the section's reactive
/// force do not trigger: a deep section's heave damping (e^{-2 nu T}) or the roll damping of a
/// shape whose roll hardly radiates is resolved only to that floor. Measured at the default
/// panelling over omega^2 B/2g = 0.01..6 (400 frequencies, with Richardson and without):
/// semicircles and boxes of B/T = 1..8 pass with a floor of 3e-5 and fail with 1e-5 (boxes of
/// B/T = 3 and 4: heave near omega^2 B/2g = 5-6, where b33 is 1e-3 of its peak, and roll near
/// the zero of b44), so 1e-4 keeps a margin of 3 over the validated shapes.
pub const ENERGY_RELATIVE_TOLERANCE: f64 = 0.1;
/// See `ENERGY_RELATIVE_TOLERANCE`.
pub const ENERGY_FLOOR: f64 = 1e-4;
/// The range of omega^2 B / (2 g) (B the waterline beam) where the default panelling is
/// validated: there sway and heave damping must come out >= 0 to rounding (ROUNDOFF_FLOOR);
/// beyond it, and for roll everywhere (a circle centred on the roll axis does not radiate at
/// all), a value negative by less than the energy check's floor is zero to the method's
/// resolution and accepted. An accepted negative diagonal damping is returned as 0.
pub const VALIDATED_NU_HALF_BEAM: f64 = 6.0;
/// Rounding of a diagonal damping against w S_j (see `ENERGY_RELATIVE_TOLERANCE`): the S-175's
/// bow station at 0.34 rad/s gives heave damping -2e-9 w a33 at every panel count, its flux 1e-11;
/// the deep narrow superellipse that the strict sign rule must refuse, -6e-6 w a33.
pub const ROUNDOFF_FLOOR: f64 = 1e-7;

/// One failed energy check (the first failing dof, in dof order).
#[derive(Debug, Clone, Copy)]
struct EnergyMismatch {
    dof: usize,
    damping: f64,
    flux: f64,
    tolerance: f64,
}

/// S_j of the energy checks' floor ENERGY_FLOOR w S_j: the diagonal added masses, roll's at
/// least size^2 times sway's (a roll added mass can vanish where its damping does not).
fn energy_scales(r: &RadiationResult, size: f64) -> [f64; 3] {
    let a = &r.added_mass;
    [a[0][0].abs(), a[1][1].abs(), a[2][2].abs().max(size * size * a[0][0].abs())]
}

/// The first diagonal damping that disagrees with its energy flux or is negative (see
/// `ENERGY_RELATIVE_TOLERANCE`, `VALIDATED_NU_HALF_BEAM`), if any.
fn energy_mismatch(r: &RadiationResult, omega: f64, size: f64, strict_sign: bool) -> Option<EnergyMismatch> {
    let scale = energy_scales(r, size);
    (0..3).find_map(|j| {
        let (b, flux) = (r.damping[j][j], r.energy_flux[j]);
        let floor = ENERGY_FLOOR * omega * scale[j];
        let tolerance = ENERGY_RELATIVE_TOLERANCE * b.abs().max(flux) + floor;
        let lowest = if strict_sign && j < 2 { -ROUNDOFF_FLOOR * omega * scale[j] } else { -floor };
        let ok = (b - flux).abs() <= tolerance && b >= lowest;
        (!ok).then_some(EnergyMismatch { dof: j, damping: b, flux, tolerance })
    })
}

/// The energy check without its floor as a tolerance: every diagonal damping whose value or flux
/// exceeds the floor (`ENERGY_FLOOR` w S_j) within `ENERGY_RELATIVE_TOLERANCE` of its flux. What
/// an N-panel solution must meet to stand in for a failed extrapolation (`SectionSolver::solve`).
fn balances_its_energy(r: &RadiationResult, omega: f64, size: f64) -> bool {
    let scale = energy_scales(r, size);
    (0..3).all(|j| {
        let (b, flux) = (r.damping[j][j], r.energy_flux[j]);
        let big = b.abs().max(flux);
        big <= ENERGY_FLOOR * omega * scale[j] || (b - flux).abs() <= ENERGY_RELATIVE_TOLERANCE * big
    })
}

/// `FrequencyResult::energy_mismatch` of radiation results: the largest over the dofs of
/// max(0, |b_jj - F_j| - ENERGY_FLOOR w S_j) / max(|b_jj|, F_j), S_j as in `energy_mismatch`:
/// the relative disagreement beyond the energy check's floor, at most
/// `ENERGY_RELATIVE_TOLERANCE` where the check passes (its sign rule aside).
fn relative_energy_mismatch(r: &RadiationResult, omega: f64, size: f64) -> f64 {
    let scale = energy_scales(r, size);
    (0..3)
        .map(|j| {
            let (b, flux) = (r.damping[j][j], r.energy_flux[j]);
            let excess = ((b - flux).abs() - ENERGY_FLOOR * omega * scale[j]).max(0.0);
            if excess > 0.0 {
                excess / b.abs().max(flux)
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// The damping matrix of the far-field waves: the energy the radiated waves of motions j and k
/// carry away together, b_jk = rho g^2 / (2 w^3) Re sum_sides A_j conj(A_k) (the diagonal is
/// `RadiationResult::energy_flux`). A Gram matrix: symmetric and positive semi-definite by
/// construction, whatever the near field's resolution; equal to the near-field damping where
/// the panels resolve the radiation (tests).
pub fn far_field_damping(far_field: &[[C64; 2]; 3], rho: f64, g: f64, omega: f64) -> [[f64; 3]; 3] {
    let c = rho * g * g / (2.0 * omega.powi(3));
    std::array::from_fn(|j| std::array::from_fn(|k| c * (0..2).map(|s| (far_field[j][s] * far_field[k][s].conj()).re).sum::<f64>()))
}

/// A diagonal damping that passed the energy check while negative is zero to the method's
/// resolution: return it as 0, so no negative diagonal damping leaves the solver.
fn clamp_negative_damping(mut r: FrequencyResult) -> FrequencyResult {
    for j in 0..3 {
        let b = &mut r.radiation.damping[j][j];
        if *b < 0.0 {
            *b = 0.0;
        }
    }
    r
}

/// Largest relative difference of the N- and N/2-panel solutions' diagonal added masses at the
/// finest panelling tried (512 by default) that Richardson extrapolation still treats as O(1/N)
/// (see `outside_asymptotic_regime`): 1-3 % at the default 32 panels on semicircles and boxes,
/// halving with every doubling; 1.5 % at 512 for the slowly converging small-waterplane section
/// of the tests (whose dampings converge slowly, its added masses do not); 10 % and more beside
/// the gap resonances of twin boxes.
pub const RICHARDSON_DISAGREEMENT: f64 = 0.05;

/// True where the N- and N/2-panel solutions differ in a diagonal added mass by more than
/// `RICHARDSON_DISAGREEMENT` of the larger: there they are not in the O(1/N) regime (a sharp
/// resonance, whose frequency moves with N, puts the reactive peak of one where the other has
/// none) and 2 X(N) - X(N/2) estimates nothing.
fn outside_asymptotic_regime(fine: &RadiationResult, coarse: &RadiationResult) -> bool {
    let (a, ac) = (&fine.added_mass, &coarse.added_mass);
    (0..3).any(|j| (a[j][j] - ac[j][j]).abs() > RICHARDSON_DISAGREEMENT * a[j][j].abs().max(ac[j][j].abs()))
}

/// `FrequencyResult::panel_disagreement` of an N- (fine) and N/2-panel (coarse) solution.
fn added_mass_disagreement(fine: &RadiationResult, coarse: &RadiationResult) -> f64 {
    let (a, ac) = (&fine.added_mass, &coarse.added_mass);
    (0..3)
        .map(|j| {
            let big = a[j][j].abs().max(ac[j][j].abs());
            if big > 0.0 {
                (a[j][j] - ac[j][j]).abs() / big
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// Richardson extrapolation of an O(1/N) quantity from N (fine) and N/2 (coarse) panels.
#[inline]
fn rich(fine: C64, coarse: C64) -> C64 {
    fine * 2.0 - coarse
}

fn rich_vec(fine: &mut [C64], coarse: &[C64]) {
    for (f, c) in fine.iter_mut().zip(coarse) {
        *f = rich(*f, *c);
    }
}

/// One panelling of a section with its Richardson partner. Plain constant-strength close-fit
/// converges as O(1/N) on curved sections, so by default the section is solved with N and N/2
/// body panels and the coefficients, forces, far-field amplitudes and waterline potentials are
/// extrapolated, X = 2 X(N) - X(N/2) (error O(1/N^2)); source strengths are those of the
/// N-panel solution; body potentials are given on both (the quadrature weights extrapolate).
#[derive(Debug, Clone)]
pub struct Panelling {
    pub fine: CloseFit,
    pub coarse: Option<CloseFit>,
    quadrature: Quadrature,
    /// Infinite-frequency added mass per unit density and potentials, built on first use.
    infinite: OnceLock<Result<([[f64; 3]; 3], [Vec<f64>; 3]), CoreError>>,
}

impl Panelling {
    fn new(geom: &SectionGeometry, opts: PanelOptions) -> Result<Self, CoreError> {
        let fine = CloseFit::from_geometry(geom, opts)?;
        let n = opts.body_panels.unwrap_or(DEFAULT_BODY_PANELS);
        let coarse = if opts.richardson && n >= 8 {
            Some(CloseFit::from_panels(Panels::with_refinement(geom, opts, true)?)?)
        } else {
            None
        };
        let quadrature = match &coarse {
            Some(c) => fine.quadrature().scaled(2.0).append(c.quadrature().scaled(-1.0)),
            None => fine.quadrature(),
        };
        Ok(Panelling { fine, coarse, quadrature, infinite: OnceLock::new() })
    }

    pub fn n_body(&self) -> usize {
        self.fine.n_body()
    }

    /// The body quadrature whose nodes carry `RadiationResult::body_potential`.
    pub fn quadrature(&self) -> &Quadrature {
        &self.quadrature
    }

    /// Radiation and diffraction at one frequency (extrapolated when enabled), unchecked.
    pub fn solve(&self, omega: f64, waves: &[Wave], rho: f64, g: f64) -> Result<FrequencyResult, CoreError> {
        self.solve_with_fine(omega, waves, rho, g, false).map(|(r, _)| r)
    }

    /// `solve`, and if `keep_fine` and with Richardson extrapolation, the N-panel solution alone
    /// with whether it and the N/2 one are outside the asymptotic regime (`outside_asymptotic_regime`).
    fn solve_with_fine(
        &self,
        omega: f64,
        waves: &[Wave],
        rho: f64,
        g: f64,
        keep_fine: bool,
    ) -> Result<(FrequencyResult, Option<(FrequencyResult, bool)>), CoreError> {
        let mut r = self.fine.solve(omega, waves, rho, g)?;
        let mut fine = None;
        if let Some(c) = &self.coarse {
            let rc = c.solve(omega, waves, rho, g)?;
            if rc.radiation.waterline_potential[0].len() != r.radiation.waterline_potential[0].len() {
                return Err(CoreError::Numerical("Richardson panellings disagree on the waterline points".into()));
            }
            r.panel_disagreement = added_mass_disagreement(&r.radiation, &rc.radiation);
            if keep_fine {
                fine = Some((r.clone(), outside_asymptotic_regime(&r.radiation, &rc.radiation)));
            }
            for i in 0..3 {
                for j in 0..3 {
                    r.radiation.added_mass[i][j] = 2.0 * r.radiation.added_mass[i][j] - rc.radiation.added_mass[i][j];
                    r.radiation.damping[i][j] = 2.0 * r.radiation.damping[i][j] - rc.radiation.damping[i][j];
                }
                rich_vec(&mut r.radiation.waterline_potential[i], &rc.radiation.waterline_potential[i]);
                rich_vec(&mut r.radiation.far_field[i], &rc.radiation.far_field[i]);
                r.radiation.body_potential[i].extend_from_slice(&rc.radiation.body_potential[i]);
            }
            r.radiation.energy_flux = energy_flux(&r.radiation.far_field, rho, g, omega);
            for (d, dc) in r.diffraction.iter_mut().zip(rc.diffraction.iter()) {
                rich_vec(&mut d.froude_krylov, &dc.froude_krylov);
                rich_vec(&mut d.direct, &dc.direct);
                rich_vec(&mut d.haskind, &dc.haskind);
                rich_vec(&mut d.waterline_potential, &dc.waterline_potential);
                rich_vec(&mut d.far_field, &dc.far_field);
            }
            r.extrapolated = true;
        }
        Ok((r, fine))
    }

    /// The N-panel solution alone as a result of this panelling: its body potentials carried to
    /// the Richardson quadrature's N/2-panel nodes too, each the length-weighted mean over the
    /// two N-panel panels it spans (its nodes are every other node of the N-panel panelling),
    /// so that the quadrature's sums 2 S(N) - S(N/2) are the N-panel sums S(N) to O(h^2).
    fn fine_on_quadrature(&self, mut fine: FrequencyResult) -> Option<FrequencyResult> {
        let coarse = self.coarse.as_ref()?;
        let (nb, nc) = (self.fine.n_body(), coarse.n_body());
        if 2 * nc != nb {
            return None;
        }
        let len: Vec<f64> = self.fine.panels.body.iter().map(|p| p.length).collect();
        for (j, pot) in fine.radiation.body_potential.iter_mut().enumerate() {
            let port: Vec<C64> = (0..nc).map(|i| (pot[2 * i] * len[2 * i] + pot[2 * i + 1] * len[2 * i + 1]) / (len[2 * i] + len[2 * i + 1])).collect();
            pot.extend(port.iter().copied());
            pot.extend(port.iter().map(|p| p * DOF_SIGN[j]));
        }
        Some(fine)
    }
    /// The infinite-frequency problem (see `CloseFit::solve_infinite`), extrapolated like `solve`.
    pub fn infinite_frequency(&self, rho: f64) -> Result<InfiniteFrequencyResult, CoreError> {
        check_positive("rho", rho)?;
        let (q, body_potential) = self
            .infinite
            .get_or_init(|| {
                let (mut q, mut pot) = self.fine.solve_infinite()?;
                if let Some(c) = &self.coarse {
                    let (qc, pc) = c.solve_infinite()?;
                    for (row, rc) in q.iter_mut().zip(&qc) {
                        for (v, vc) in row.iter_mut().zip(rc) {
                            *v = 2.0 * *v - vc;
                        }
                    }
                    for (p, c) in pot.iter_mut().zip(pc) {
                        p.extend(c);
                    }
                }
                Ok((q, pot))
            })
            .clone()?;
        Ok(InfiniteFrequencyResult { added_mass: q.map(|row| row.map(|v| rho * v)), body_potential, body_panels: self.n_body() })
    }
}

/// A section prepared for solving: its requested panelling (see `Panelling`), and the refined
/// ones (body panels doubled, up to `PanelOptions::max_body_panels`) that `solve` builds on
/// first need, when the energy check fails (see `ENERGY_RELATIVE_TOLERANCE`).
#[derive(Debug, Clone)]
pub struct SectionSolver {
    geom: SectionGeometry,
    opts: PanelOptions,
    /// [0] the requested panelling (built by `new`); [k] 2^k times its body panels.
    levels: Vec<OnceLock<Result<Panelling, CoreError>>>,
}

impl SectionSolver {
    /// Validate the contours, panel them, and compute the Rankine influence once.
    pub fn new(contours: &[Vec<[f64; 2]>], opts: PanelOptions) -> Result<Self, CoreError> {
        let geom = SectionGeometry::new(contours)?;
        Self::from_geometry(&geom, opts)
    }

    pub fn from_geometry(geom: &SectionGeometry, opts: PanelOptions) -> Result<Self, CoreError> {
        let base = Panelling::new(geom, opts)?;
        let n = opts.body_panels.unwrap_or(DEFAULT_BODY_PANELS);
        let mut levels = vec![OnceLock::from(Ok(base))];
        let limit = opts.max_body_panels.min(crate::geometry::PANEL_LIMIT);
        let mut m = n;
        while m * 2 <= limit {
            m *= 2;
            levels.push(OnceLock::new());
        }
        Ok(SectionSolver { geom: geom.clone(), opts, levels })
    }

    /// The panelling of refinement level k (0: the requested one), built on first use.
    pub fn panelling(&self, level: usize) -> Result<&Panelling, CoreError> {
        let cell = self.levels.get(level).ok_or_else(|| CoreError::InvalidParameter(format!("refinement level {level} does not exist")))?;
        let n = self.opts.body_panels.unwrap_or(DEFAULT_BODY_PANELS) << level;
        let opts = PanelOptions { body_panels: Some(n), ..self.opts };
        cell.get_or_init(|| Panelling::new(&self.geom, opts)).as_ref().map_err(|e| e.clone())
    }

    /// The panelling (already built) whose fine body panel count is `body_panels`, e.g. the
    /// one a `FrequencyResult` names.
    pub fn panelling_with(&self, body_panels: usize) -> Option<&Panelling> {
        self.levels.iter().filter_map(|c| c.get()).filter_map(|r| r.as_ref().ok()).find(|p| p.n_body() == body_panels)
    }

    fn base(&self) -> &Panelling {
        match self.levels[0].get() {
            Some(Ok(p)) => p,
            _ => unreachable!("level 0 is built by the constructor"),
        }
    }

    pub fn panels(&self) -> &Panels {
        &self.base().fine.panels
    }
    /// The validated contours (oriented; closed loops repeat their first point).
    pub fn geometry(&self) -> &SectionGeometry {
        &self.geom
    }
    pub fn n_body(&self) -> usize {
        self.base().n_body()
    }
    pub fn n_lid(&self) -> usize {
        self.base().fine.n_lid()
    }
    pub fn n_unknowns(&self) -> usize {
        self.base().fine.n_unknowns()
    }
    pub fn waterline_points(&self) -> Vec<[f64; 2]> {
        self.base().fine.waterline_points()
    }
    /// The requested panelling's body quadrature.
    pub fn quadrature(&self) -> &Quadrature {
        self.base().quadrature()
    }

    /// Radiation and diffraction at one frequency (extrapolated when enabled), energy-checked:
    /// where a diagonal damping disagrees with its far-field energy flux, or is negative (see
    /// `energy_mismatch`), the frequency is solved again with doubled body panels, up to
    /// `PanelOptions::max_body_panels` (beyond the validated range only with
    /// `PanelOptions::refine_short_waves`). The validated range is omega^2 B / 2g <=
    /// `VALIDATED_NU_HALF_BEAM`: for the sign rule B is the waterline beam
    /// (`SectionGeometry::reference_breadth`), for the refinement the beam of the monohull of the
    /// same panel density (`SectionGeometry::resolution_breadth`: the same for a monohull; for a
    /// twin hull twice a demihull's breadth, not the overall beam). In the validated range a
    /// twin-hull frequency that no extrapolation passes but whose N-panel solution alone passes
    /// (a sharp resonance of the gap between twin hulls, whose frequency moves with N) is
    /// answered by the finest such N-panel solution (`FrequencyResult::extrapolated` false; not
    /// converged in N: flagged `FrequencyResult::resolved` false).
    /// A twin-hull frequency (`SectionGeometry::is_twin`) that no panelling passes (a gap
    /// resonance narrower than the panels resolve: its frequency moves with N, so no refinement
    /// converges at a fixed frequency; or waves too short for the panels allowed) is answered,
    /// not refused: by the finest tried panelling's extrapolated or N-panel solution,
    /// whichever disagrees less with its energy flux, its damping replaced by the far-field
    /// damping (`far_field_damping`: energy-conserving and positive semi-definite by
    /// construction), flagged `FrequencyResult::resolved` false with the disagreement measured in
    /// `FrequencyResult::energy_mismatch`. A single hull keeps the strict rule: if none passes,
    /// a `CoreError::Numerical` names the dof, the values and the panel counts tried.
    /// `FrequencyResult::body_panels` says which panelling answered. Without the lid (irregular
    /// frequencies kept by the caller's choice) the check is not acted on.
    pub fn solve(&self, omega: f64, waves: &[Wave], rho: f64, g: f64) -> Result<FrequencyResult, CoreError> {
        let nu_half = |breadth: f64| omega * omega * breadth / (2.0 * g);
        let strict = nu_half(self.geom.reference_breadth()) <= VALIDATED_NU_HALF_BEAM;
        let resolving = strict || nu_half(self.geom.resolution_breadth()) <= VALIDATED_NU_HALF_BEAM;
        let twin = self.geom.is_twin();
        let levels = if resolving || self.opts.refine_short_waves { self.levels.len() } else { 1 };
        let size = self.geom.scale;
        let measured = |mut r: FrequencyResult| {
            r.energy_mismatch = relative_energy_mismatch(&r.radiation, omega, size);
            r
        };
        let mut tried = Vec::new();
        let mut last = None;
        let mut finest = None;
        for level in 0..levels {
            let p = self.panelling(level)?;
            let (r, fine) = p.solve_with_fine(omega, waves, rho, g, resolving || twin)?;
            if !self.opts.lid {
                return Ok(measured(r));
            }
            match energy_mismatch(&r.radiation, omega, size, strict) {
                None => return Ok(clamp_negative_damping(measured(r))),
                Some(m) => tried.push((p.n_body(), m)),
            }
            last = Some((p, fine));
            finest = Some(r);
        }
        // Richardson extrapolation assumes the asymptotic O(1/N) regime. A sharp resonance (the
        // gap between twin hulls) leaves it: its frequency moves with N, so 2 X(N) - X(N/2) is no
        // solution at all near it, while the N-panel solution itself still carries its radiated
        // energy; beside the resonance the zeros of the radiation move with N as well, and the
        // extrapolated damping comes out slightly negative. Where no extrapolation passed, the
        // finest N-panel solution answers: only in the validated range, where the panels resolve
        // the radiated waves (beyond it the N-panel energy balance alone would not show an
        // unresolved wave); only on sections with a gap between surface-piercing hulls (a slowly
        // converging single hull has no resonance: its extrapolation is right to refuse, as on the
        // small-waterplane five-point section of the tests); only where the finest N and N/2 still
        // disagree in an added mass; and where the N-panel damping balances its energy flux
        // without the floor's allowance, and is not negative.
        let stands_in = |f: &FrequencyResult| {
            energy_mismatch(&f.radiation, omega, size, strict).is_none() && balances_its_energy(&f.radiation, omega, size)
        };
        // Gap resonances need open water between surface-piercing hulls: a demihull and its mirror.
        let has_gap = self.geom.contours.iter().any(|c| c.kind == ContourKind::Demihull);
        // The finest N-panel solution on the Richardson quadrature, if any.
        let fine_alone = match &last {
            Some((p, Some((f, disagree)))) => p.fine_on_quadrature(f.clone()).map(|f| (f, *disagree)),
            _ => None,
        };
        if let Some((f, disagree)) = &fine_alone {
            if resolving && has_gap && *disagree && stands_in(f) {
                let mut f = clamp_negative_damping(measured(f.clone()));
                f.resolved = false;
                return Ok(f);
            }
        }
        // Beside a gap resonance a twin hull's sway (or heave) radiation passes through a zero
        // (the waves of the two demihulls cancel); there the finest extrapolated damping may stay
        // negative by less than the energy floor at every panelling while meeting its flux. It is
        // zero to the method's resolution, as beyond the validated range: answered as 0. A single
        // hull keeps the strict sign rule (its tiny damping is an unresolved one).
        if let Some(r) = &finest {
            if has_gap && energy_mismatch(&r.radiation, omega, size, false).is_none() {
                return Ok(clamp_negative_damping(measured(r.clone())));
            }
        }
        // Unresolved on a twin hull: answered with the far-field damping and flagged (see above).
        if twin {
            let candidates = finest.into_iter().chain(fine_alone.map(|(f, _)| f)).map(measured);
            let best = candidates.reduce(|a, b| if b.energy_mismatch < a.energy_mismatch { b } else { a });
            if let Some(mut r) = best {
                r.resolved = false;
                r.radiation.damping = far_field_damping(&r.radiation.far_field, rho, g, omega);
                return Ok(r);
            }
        }
        let (n_last, m) = tried[tried.len() - 1];
        let counts: Vec<String> = tried.iter().map(|(n, _)| n.to_string()).collect();
        Err(CoreError::Numerical(format!(
            "omega = {omega} rad/s: {} damping {:.4e} disagrees with the energy flux of its radiated waves {:.4e} \
             (tolerance {:.2e}{}) at {n_last} body panels, after trying {} body panels: the panels do not resolve \
             this section's radiation at this frequency (radiated wavelength {:.4e} m); increase the panel count \
             (max_body_panels = {}{})",
            DOFS[m.dof],
            m.damping,
            m.flux,
            m.tolerance,
            if m.damping < 0.0 { ", and negative" } else { "" },
            counts.join(", "),
            2.0 * PI * g / (omega * omega),
            self.opts.max_body_panels,
            if levels < self.levels.len() { "; short waves are not refined: refine_short_waves = false" } else { "" },
        )))
    }

    /// The infinite-frequency added mass and potentials of the requested panelling.
    pub fn infinite_frequency(&self, rho: f64) -> Result<InfiniteFrequencyResult, CoreError> {
        self.base().infinite_frequency(rho)
    }

    /// Assemble the systems of every panelling at omega (for the bare-LU benchmark).
    pub fn assemble_all(&self, omega: f64, g: f64) -> Result<Vec<Assembled>, CoreError> {
        let base = self.base();
        let mut v = vec![base.fine.assemble(omega, g)?];
        if let Some(c) = &base.coarse {
            v.push(c.assemble(omega, g)?);
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PanelOptions;

    fn max_rel_diff(a: &[C64], b: &[C64]) -> f64 {
        let scale = a.iter().map(|v| v.norm()).fold(0.0, f64::max);
        a.iter().zip(b).map(|(x, y)| (x - y).norm() / scale).fold(0.0, f64::max)
    }

    fn mat_entries(m: &Mat<C64>) -> Vec<C64> {
        (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| (i, j))).map(|(i, j)| m[(i, j)]).collect()
    }

    #[test]
    fn portable_assembly_agrees_with_the_fma_vectorised_one() {
        // Machines without fma run the scalar code: both paths must give the same systems to
        // rounding, also at a very low frequency, where the wave-part potential ([F0] / nu)
        // amplifies the kernel's absolute rounding (measured ~2e-14).
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx") {
            let semicircle: Vec<[f64; 2]> = (0..=12)
                .map(|k| {
                    let t = -std::f64::consts::FRAC_PI_2 * (1.0 - k as f64 / 12.0);
                    [if k == 0 { 0.0 } else { 2.0 * t.cos() }, if k == 12 { 0.0 } else { 2.0 * t.sin() }]
                })
                .collect();
            let rect = vec![[0.0, -1.0], [2.0, -1.0], [2.0, 0.0]];
            for c in [semicircle, rect] {
                let fit = CloseFit::from_geometry(&SectionGeometry::new(&[c]).unwrap(), PanelOptions::default()).unwrap();
                for omega in [0.05, 0.4, 0.8, 1.0, 1.5, 3.5] {
                    let p = fit.assemble_impl::<false>(omega, 9.81).unwrap();
                    // SAFETY: the features were detected at run time.
                    let v = unsafe { fit.assemble_fma(omega, 9.81) }.unwrap();
                    for (a, b) in [(&p.sym, &v.sym), (&p.anti, &v.anti)] {
                        let d = max_rel_diff(&mat_entries(a), &mat_entries(b));
                        assert!(d < 1e-12, "omega {omega}: systems differ by {d:e}");
                    }
                    for (a, b) in [(&p.pot_body_sym, &v.pot_body_sym), (&p.pot_body_anti, &v.pot_body_anti), (&p.pot_wl_sym, &v.pot_wl_sym)] {
                        let d = max_rel_diff(a, b);
                        assert!(d < 1e-12, "omega {omega}: potentials differ by {d:e}");
                    }
                }
            }
        }
    }
}
