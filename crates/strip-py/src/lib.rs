//! Python binding of the strip-theory core: a thin adapter layer. Arrays come in as numpy
//! views, go to `strip_core`, and come back as owned numpy arrays; `CoreError` becomes a Python
//! exception; the GIL is released around long work. No physics lives here.

use num_complex::Complex64 as C64;
use numpy::ndarray::{Array1, Array2, Array3, Array4};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use strip_core::thin_ship::{self, CentreplaneGrid, ThinShipError};
use strip_core::geometry::{ContourKind, Panels, SectionGeometry};
use strip_core::{
    factor_solve_only, prepare_sections, prepare_sections_with, solve_many, solve_radiation_grid, CoreError, FrequencyResult,
    InfiniteFrequencyResult, PanelOptions, Quadrature, SectionSolver, StationGrid, Wave, MAX_BODY_PANELS,
};

mod time_domain;

/// The one place where core errors become Python exceptions (classes of striptheory.errors).
fn to_py_err(py: Python<'_>, e: CoreError) -> PyErr {
    let (class, msg) = match e {
        CoreError::Geometry(m) => ("GeometryError", m),
        CoreError::InvalidParameter(m) => ("InputError", m),
        CoreError::Numerical(m) => ("NumericalError", m),
    };
    match PyModule::import(py, "striptheory.errors").and_then(|m| m.getattr(class)).and_then(|c| c.call1((msg.clone(),))) {
        Ok(inst) => PyErr::from_value(inst),
        Err(err) => err,
    }
}

fn input_error(py: Python<'_>, msg: String) -> PyErr {
    to_py_err(py, CoreError::InvalidParameter(msg))
}

type Contours = Vec<Vec<[f64; 2]>>;

fn read_contours(py: Python<'_>, station: usize, arrs: &[PyReadonlyArray2<'_, f64>]) -> PyResult<Contours> {
    let mut out = Vec::with_capacity(arrs.len());
    for (ci, a) in arrs.iter().enumerate() {
        let v = a.as_array();
        if v.ncols() != 2 {
            return Err(to_py_err(
                py,
                CoreError::Geometry(format!("station {station} contour {ci}: array of shape {:?}, expected (n, 2) of (y, z)", v.shape())),
            ));
        }
        out.push(v.rows().into_iter().map(|r| [r[0], r[1]]).collect());
    }
    Ok(out)
}

fn options(panels: Option<usize>, remove_irregular: bool, richardson: bool) -> PanelOptions {
    PanelOptions { body_panels: panels, lid: remove_irregular, richardson, ..PanelOptions::default() }
}

fn read_sections<'py>(py: Python<'py>, sections: &[Option<Vec<PyReadonlyArray2<'py, f64>>>]) -> PyResult<Vec<Option<Contours>>> {
    let mut secs: Vec<Option<Contours>> = Vec::with_capacity(sections.len());
    for (i, s) in sections.iter().enumerate() {
        secs.push(match s {
            None => None,
            Some(a) => Some(read_contours(py, i, a)?),
        });
    }
    Ok(secs)
}

/// Solve many sections x frequencies x incident waves in one parallel core call.
///
/// sections: list (one per station) of None (zero-breadth station: zeros returned) or a list
/// of (n, 2) float arrays of (y, z) contour points. omegas: (n_freq,) rad/s. wave_k,
/// wave_heading: (n_freq, n_wave) wave numbers (rad/m) and headings (radians).
///
/// Each (station, frequency) is energy-checked (diagonal damping against the energy flux of
/// the radiated waves, `energy_flux` (n_station, n_freq, 3)); where it fails, the body panels
/// of that frequency are doubled while they stay <= max_panels (default 512), but only inside
/// the validated range omega^2 B / 2g <= 6 (B the waterline beam of a monohull, twice a
/// demihull's breadth for a twin hull: the core's `resolution_breadth`): beyond it the requested
/// panelling is kept (the callers of this function choose the panels of short waves per
/// frequency band themselves) and a failed check on a single hull raises NumericalError
/// ("increase the panel count"), as before.
/// `body_panels` (n_station, n_freq) gives the count used. A twin-hull frequency that no
/// extrapolated solution passes (a gap resonance narrower than the panels resolve) is answered
/// by the N-panel solution that balances its energy or else with its far-field damping, and
/// `resolved` (n_station, n_freq) is False there; `energy_mismatch` (n_station, n_freq) is the
/// answering solution's near/far-field disagreement max_j max(0, |b_jj - F_j| - floor_j) /
/// max(|b_jj|, F_j) before any replacement (at most 0.1 where the energy check passed), `panel_disagreement` its N vs N/2 one max_j |a_jj(N) -
/// a_jj(N/2)| / max (the core's `FrequencyResult`). `source_strength` and the
/// diffraction source strengths are given on the requested panelling (`panels`) only: NaN for
/// a frequency that was solved on a refined one.
#[pyfunction]
#[pyo3(signature = (sections, omegas, wave_k, wave_heading, rho, g, panels=None, remove_irregular=true, richardson=true, parallel=true, max_panels=MAX_BODY_PANELS))]
#[allow(clippy::too_many_arguments)]
fn solve_sections<'py>(
    py: Python<'py>,
    sections: Vec<Option<Vec<PyReadonlyArray2<'py, f64>>>>,
    omegas: PyReadonlyArray1<'py, f64>,
    wave_k: PyReadonlyArray2<'py, f64>,
    wave_heading: PyReadonlyArray2<'py, f64>,
    rho: f64,
    g: f64,
    panels: Option<usize>,
    remove_irregular: bool,
    richardson: bool,
    parallel: bool,
    max_panels: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let secs = read_sections(py, &sections)?;
    let om: Vec<f64> = omegas.as_array().to_vec();
    let (kk, hh) = (wave_k.as_array(), wave_heading.as_array());
    if kk.shape() != hh.shape() || kk.nrows() != om.len() {
        return Err(input_error(
            py,
            format!("wave_k {:?} and wave_heading {:?} must both have shape (n_freq = {}, n_wave)", kk.shape(), hh.shape(), om.len()),
        ));
    }
    let nw = kk.ncols();
    let waves: Vec<Vec<Wave>> = (0..om.len()).map(|f| (0..nw).map(|w| Wave { k: kk[(f, w)], heading: hh[(f, w)] }).collect()).collect();
    let opts = PanelOptions { max_body_panels: max_panels, refine_short_waves: false, ..options(panels, remove_irregular, richardson) };
    let res = py.detach(|| -> Result<_, CoreError> {
        let solvers = prepare_sections(&secs, opts, parallel)?;
        let out = solve_many(&solvers, &om, &waves, rho, g, parallel)?;
        Ok((solvers, out))
    });
    let (solvers, out) = res.map_err(|e| to_py_err(py, e))?;
    let ns = secs.len();
    let nf = om.len();
    let np = solvers.iter().flatten().map(|s| s.waterline_points().len()).max().unwrap_or(2);
    let z = C64::new(0.0, 0.0);
    let mut am = Array4::<f64>::zeros((ns, nf, 3, 3));
    let mut bd = Array4::<f64>::zeros((ns, nf, 3, 3));
    let mut wlp = Array4::<C64>::from_elem((ns, nf, 3, np), z);
    let mut ff = Array4::<C64>::from_elem((ns, nf, 3, 2), z);
    let mut fk = Array4::<C64>::from_elem((ns, nf, nw, 3), z);
    let mut fd = Array4::<C64>::from_elem((ns, nf, nw, 3), z);
    let mut fh = Array4::<C64>::from_elem((ns, nf, nw, 3), z);
    let mut dp = Array4::<C64>::from_elem((ns, nf, nw, np), z);
    let mut dff = Array4::<C64>::from_elem((ns, nf, nw, 2), z);
    let mut extrapolated = Array2::<bool>::from_elem((ns, nf), false);
    let mut resolved = Array2::<bool>::from_elem((ns, nf), true);
    let mut mismatch = Array2::<f64>::zeros((ns, nf));
    let mut disagreement = Array2::<f64>::zeros((ns, nf));
    let mut wy = Array2::<f64>::zeros((ns, np));
    let mut wvalid = Array2::<bool>::from_elem((ns, np), false);
    let mut used = Array2::<i64>::zeros((ns, nf));
    let mut flux = Array3::<f64>::zeros((ns, nf, 3));
    let nan = C64::new(f64::NAN, f64::NAN);
    let src_list = PyList::empty(py);
    let dsrc_port = PyList::empty(py);
    let dsrc_stbd = PyList::empty(py);
    let panel_list = PyList::empty(py);
    for s in 0..ns {
        let (Some(solver), Some(rs)) = (&solvers[s], &out[s]) else {
            src_list.append(py.None())?;
            dsrc_port.append(py.None())?;
            dsrc_stbd.append(py.None())?;
            panel_list.append(py.None())?;
            continue;
        };
        let wl = solver.waterline_points();
        for (p, q) in wl.iter().enumerate() {
            wy[(s, p)] = q[0];
            wvalid[(s, p)] = true;
        }
        let m = solver.n_unknowns();
        let mut src = Array3::<C64>::from_elem((nf, 3, m), z);
        let mut sp = Array3::<C64>::from_elem((nf, nw, m), z);
        let mut ss = Array3::<C64>::from_elem((nf, nw, m), z);
        for (f, r) in rs.iter().enumerate() {
            let rad = &r.radiation;
            used[(s, f)] = r.body_panels as i64;
            extrapolated[(s, f)] = r.extrapolated;
            resolved[(s, f)] = r.resolved;
            mismatch[(s, f)] = r.energy_mismatch;
            disagreement[(s, f)] = r.panel_disagreement;
            // source strengths of a refined panelling do not fit the requested one's panels
            let refined = r.body_panels != solver.n_body();
            if refined {
                src.slice_mut(numpy::ndarray::s![f, .., ..]).fill(nan);
                sp.slice_mut(numpy::ndarray::s![f, .., ..]).fill(nan);
                ss.slice_mut(numpy::ndarray::s![f, .., ..]).fill(nan);
            }
            for i in 0..3 {
                flux[(s, f, i)] = rad.energy_flux[i];
                for j in 0..3 {
                    // Result order [influenced][radiating] -> array (radiating, influenced).
                    am[(s, f, j, i)] = rad.added_mass[i][j];
                    bd[(s, f, j, i)] = rad.damping[i][j];
                }
                for (p, v) in rad.waterline_potential[i].iter().enumerate() {
                    wlp[(s, f, i, p)] = *v;
                }
                ff[(s, f, i, 0)] = rad.far_field[i][0];
                ff[(s, f, i, 1)] = rad.far_field[i][1];
                for (k, v) in rad.sources[i].iter().enumerate().filter(|_| !refined) {
                    src[(f, i, k)] = *v;
                }
            }
            for (w, d) in r.diffraction.iter().enumerate() {
                for j in 0..3 {
                    fk[(s, f, w, j)] = d.froude_krylov[j];
                    fd[(s, f, w, j)] = d.direct[j];
                    fh[(s, f, w, j)] = d.haskind[j];
                }
                for (p, v) in d.waterline_potential.iter().enumerate() {
                    dp[(s, f, w, p)] = *v;
                }
                dff[(s, f, w, 0)] = d.far_field[0];
                dff[(s, f, w, 1)] = d.far_field[1];
                for k in (0..m).filter(|_| !refined) {
                    sp[(f, w, k)] = d.sources_port[k];
                    ss[(f, w, k)] = d.sources_starboard[k];
                }
            }
        }
        src_list.append(src.into_pyarray(py))?;
        dsrc_port.append(dsrc_to(py, sp))?;
        dsrc_stbd.append(dsrc_to(py, ss))?;
        let pan = solver.panels();
        let all: Vec<_> = pan.body.iter().chain(pan.lid.iter()).collect();
        let mut mid = Array2::<f64>::zeros((all.len(), 2));
        let mut len = Array1::<f64>::zeros(all.len());
        let mut lid = Array1::<bool>::from_elem(all.len(), false);
        for (k, p) in all.iter().enumerate() {
            mid[(k, 0)] = p.mid[0];
            mid[(k, 1)] = p.mid[1];
            len[k] = p.length;
            lid[k] = k >= pan.body.len();
        }
        let pd = PyDict::new(py);
        pd.set_item("mid", mid.into_pyarray(py))?;
        pd.set_item("length", len.into_pyarray(py))?;
        pd.set_item("is_lid", lid.into_pyarray(py))?;
        panel_list.append(pd)?;
    }
    let d = PyDict::new(py);
    d.set_item("added_mass", am.into_pyarray(py))?;
    d.set_item("radiation_damping", bd.into_pyarray(py))?;
    d.set_item("waterline_potential", wlp.into_pyarray(py))?;
    d.set_item("far_field_amplitude", ff.into_pyarray(py))?;
    d.set_item("froude_krylov_force", fk.into_pyarray(py))?;
    d.set_item("diffraction_force", fd.into_pyarray(py))?;
    d.set_item("diffraction_force_haskind", fh.into_pyarray(py))?;
    d.set_item("diffraction_potential", dp.into_pyarray(py))?;
    d.set_item("diffraction_far_field", dff.into_pyarray(py))?;
    d.set_item("extrapolated", extrapolated.into_pyarray(py))?;
    d.set_item("resolved", resolved.into_pyarray(py))?;
    d.set_item("energy_mismatch", mismatch.into_pyarray(py))?;
    d.set_item("panel_disagreement", disagreement.into_pyarray(py))?;
    d.set_item("waterline_y", wy.into_pyarray(py))?;
    d.set_item("waterline_valid", wvalid.into_pyarray(py))?;
    d.set_item("source_strength", src_list)?;
    d.set_item("diffraction_source_port", dsrc_port)?;
    d.set_item("diffraction_source_starboard", dsrc_stbd)?;
    d.set_item("panels", panel_list)?;
    d.set_item("body_panels", used.into_pyarray(py))?;
    d.set_item("energy_flux", flux.into_pyarray(py))?;
    Ok(d)
}

/// Radiation only, each station on its own frequency grid with its own body panel count, with
/// the Haskind quadrature and the infinite-frequency problem: one parallel core call (rayon over
/// (station, frequency) tasks, results bitwise identical to `parallel=False`; the GIL is released).
///
/// sections: list (one per station) of None (zero-breadth station) or a list of (n, 2) float
/// arrays of (y, z) contour points (as `solve_sections`). omegas: list (one per station) of
/// (n_freq_s,) arrays of encounter frequencies, rad/s > 0 (ignored for None stations). panels:
/// None (the default panelling everywhere) or a list with one body panel count (or None) per
/// station. max_panels: where a frequency fails the energy check (damping against the far-field
/// energy flux), its body panels are doubled while the count stays <= max_panels (see the core's
/// ENERGY_RELATIVE_TOLERANCE); if none passes, NumericalError naming station, frequency, dof
/// (a single hull), or (a twin hull) the frequency answered with its far-field damping and
/// flagged in `resolved`.
///
/// Returns a list, one entry per station: None for a zero-breadth station, else a dict
///   omega                 (n_f,) rad/s
///   added_mass, radiation_damping  (n_f, radiating 3, influenced 3), per unit length, dofs
///                         (sway, heave, roll), roll about (0, 0); kg/m, kg m/m, kg m^2/m (/s)
///   far_field_amplitude   (n_f, 3, 2) complex, radiated wave per unit motion, [port, starboard]
///   energy_flux           (n_f, 3) rho g^2 (|A+|^2 + |A-|^2) / (2 w^3), what b_jj must equal
///   waterline_potential   (n_f, 3, n_wl) complex, per unit displacement (as solve_sections)
///   waterline_y           (n_wl,) port points, then their starboard mirrors
///   body_panels           (n_f,) int, body panels of the panelling that answered
///   quadrature_index      (n_f,) int, the entry of `quadratures` holding that panelling
///   resolved              (n_f,) bool, False where no extrapolated solution passed the energy
///                         check (a twin hull's unresolved gap resonance; as solve_sections)
///   energy_mismatch, panel_disagreement  (n_f,) the answering solution's near/far-field and
///                         N vs N/2 disagreements (as solve_sections)
///   added_mass_inf        (3, 3) the requested panelling's a(inf) (phi = 0 on z = 0), [radiating, influenced]
///   quadratures           list, the requested panelling first, one dict per panelling used:
///       body_panels       int
///       nodes             (Q, 2) (y, z) panel midpoints: port, then mirrors (-y, z); N-panel
///                         solution, then (Richardson) the N/2 one
///       normals           (Q, 3) (n_y, n_z, y n_z - z n_y), out of the body
///       weights           (Q,) m, panel length times 2 (N panels) or -1 (N/2), or 1 without
///                         Richardson: any sum over the nodes is the extrapolated one
///       frequency_index   (n_q,) int, the frequencies (indices into omega) solved on it
///       body_potential    (n_q, 3, Q) complex, phi_j per unit VELOCITY (the displacement
///                         potential divided by i omega), m^2/s per m/s (roll per rad/s)
///       body_potential_inf (3, Q) float, phi_j at infinite frequency, per unit velocity
///       added_mass_inf    (3, 3) a(inf) of this panelling, [radiating, influenced]
/// With these, for an incident wave of unit amplitude, wave number k, heading mu (incident
/// potential phi_0 = (i g / w0) e^{k z - i k y sin mu}, w0 = sqrt(g k)) at encounter frequency
/// omega, the Haskind diffraction force is f_j = -rho i omega sum_q w_q phi_j,q dphi_0/dn_q and
/// the Froude-Krylov force f_j = -rho g sum_q w_q e^{k z_q - i k y_q sin mu} normal_j,q, equal
/// to the core's own (solve_sections' diffraction_force_haskind, froude_krylov_force).
#[pyfunction]
#[pyo3(signature = (sections, omegas, rho, g, panels=None, remove_irregular=true, richardson=true, max_panels=MAX_BODY_PANELS, parallel=true))]
#[allow(clippy::too_many_arguments)]
fn solve_radiation_grids<'py>(
    py: Python<'py>,
    sections: Vec<Option<Vec<PyReadonlyArray2<'py, f64>>>>,
    omegas: Vec<PyReadonlyArray1<'py, f64>>,
    rho: f64,
    g: f64,
    panels: Option<Vec<Option<usize>>>,
    remove_irregular: bool,
    richardson: bool,
    max_panels: usize,
    parallel: bool,
) -> PyResult<Bound<'py, PyList>> {
    // before the sections are prepared: a miscounted call fails at once
    check_one_per_station(py, omegas.len(), sections.len())?;
    let solver = RadiationGridSolver::new(py, sections, panels, remove_irregular, richardson, max_panels, parallel)?;
    solver.solve_grids(py, omegas, rho, g, parallel, false)
}

fn check_one_per_station(py: Python<'_>, n_arrays: usize, n_stations: usize) -> PyResult<()> {
    if n_arrays != n_stations {
        return Err(input_error(py, format!("{n_arrays} frequency arrays for {n_stations} stations: expected one array per station")));
    }
    Ok(())
}

/// Sections prepared once for many radiation-grid solves: `solve_radiation_grids` in steps.
///
/// RadiationGridSolver(sections, panels=None, remove_irregular=True, richardson=True,
/// max_panels=MAX_BODY_PANELS, parallel=True) validates and panels the sections (arguments as
/// solve_radiation_grids) and computes their Rankine influence; ``solve(omegas, rho, g,
/// parallel=True)`` then solves station s at ``omegas[s]`` and returns solve_radiation_grids'
/// list, None for a station without frequencies in this call. The panellings, the refined ones
/// built when an energy check fails and their infinite-frequency solutions are kept between
/// calls: a frequency grid refined in rounds pays them once, and its results are the same as
/// separate solve_radiation_grids calls give.
#[pyclass(module = "striptheory._core", frozen)]
struct RadiationGridSolver {
    solvers: Vec<Option<SectionSolver>>,
}

impl RadiationGridSolver {
    fn solve_grids<'py>(
        &self,
        py: Python<'py>,
        omegas: Vec<PyReadonlyArray1<'py, f64>>,
        rho: f64,
        g: f64,
        parallel: bool,
        skip_empty: bool,
    ) -> PyResult<Bound<'py, PyList>> {
        check_one_per_station(py, omegas.len(), self.solvers.len())?;
        let om: Vec<Vec<f64>> = omegas.iter().map(|a| a.as_array().to_vec()).collect();
        let out = py.detach(|| solve_radiation_grid(&self.solvers, &om, rho, g, parallel)).map_err(|e| to_py_err(py, e))?;
        let list = PyList::empty(py);
        for (s, (solver, grid)) in self.solvers.iter().zip(&out).enumerate() {
            match (solver, grid) {
                (Some(solver), Some(grid)) if !(skip_empty && om[s].is_empty()) => list.append(station_grid_dict(py, solver, grid, &om[s])?)?,
                _ => list.append(py.None())?,
            }
        }
        Ok(list)
    }
}

#[pymethods]
impl RadiationGridSolver {
    #[new]
    #[pyo3(signature = (sections, panels=None, remove_irregular=true, richardson=true, max_panels=MAX_BODY_PANELS, parallel=true))]
    fn new<'py>(
        py: Python<'py>,
        sections: Vec<Option<Vec<PyReadonlyArray2<'py, f64>>>>,
        panels: Option<Vec<Option<usize>>>,
        remove_irregular: bool,
        richardson: bool,
        max_panels: usize,
        parallel: bool,
    ) -> PyResult<Self> {
        let secs = read_sections(py, &sections)?;
        let ns = secs.len();
        let panels = panels.unwrap_or_else(|| vec![None; ns]);
        if panels.len() != ns {
            return Err(input_error(py, format!("{} panel counts for {ns} stations: expected one (or None) per station", panels.len())));
        }
        let opts: Vec<PanelOptions> =
            panels.iter().map(|&n| PanelOptions { max_body_panels: max_panels, ..options(n, remove_irregular, richardson) }).collect();
        let solvers = py.detach(|| prepare_sections_with(&secs, &opts, parallel)).map_err(|e| to_py_err(py, e))?;
        Ok(RadiationGridSolver { solvers })
    }

    #[pyo3(signature = (omegas, rho, g, parallel=true))]
    fn solve<'py>(&self, py: Python<'py>, omegas: Vec<PyReadonlyArray1<'py, f64>>, rho: f64, g: f64, parallel: bool) -> PyResult<Bound<'py, PyList>> {
        self.solve_grids(py, omegas, rho, g, parallel, true)
    }

    fn __len__(&self) -> usize {
        self.solvers.len()
    }
}

/// (3, 3) [influenced][radiating] of the core -> array [radiating, influenced].
fn radiating_first(m: &[[f64; 3]; 3]) -> Array2<f64> {
    Array2::from_shape_fn((3, 3), |(j, i)| m[i][j])
}

fn quadrature_dict<'py>(
    py: Python<'py>,
    q: &Quadrature,
    inf: &InfiniteFrequencyResult,
    freq: &[(usize, &FrequencyResult)],
) -> PyResult<Bound<'py, PyDict>> {
    let nq = q.len();
    let d = PyDict::new(py);
    d.set_item("body_panels", inf.body_panels)?;
    d.set_item("nodes", Array2::from_shape_fn((nq, 2), |(k, c)| q.nodes[k][c]).into_pyarray(py))?;
    d.set_item("normals", Array2::from_shape_fn((nq, 3), |(k, c)| q.normals[k][c]).into_pyarray(py))?;
    d.set_item("weights", Array1::from(q.weights.clone()).into_pyarray(py))?;
    d.set_item("frequency_index", Array1::from_iter(freq.iter().map(|(f, _)| *f as i64)).into_pyarray(py))?;
    let pot = Array3::from_shape_fn((freq.len(), 3, nq), |(f, j, k)| freq[f].1.radiation.body_potential[j][k]);
    d.set_item("body_potential", pot.into_pyarray(py))?;
    d.set_item("body_potential_inf", Array2::from_shape_fn((3, nq), |(j, k)| inf.body_potential[j][k]).into_pyarray(py))?;
    d.set_item("added_mass_inf", radiating_first(&inf.added_mass).into_pyarray(py))?;
    Ok(d)
}

fn station_grid_dict<'py>(py: Python<'py>, solver: &SectionSolver, grid: &StationGrid, omega: &[f64]) -> PyResult<Bound<'py, PyDict>> {
    let r = &grid.frequencies;
    let nf = r.len();
    let wl: Vec<f64> = solver.waterline_points().iter().map(|p| p[0]).collect();
    let np = wl.len();
    let mut am = Array3::<f64>::zeros((nf, 3, 3));
    let mut bd = Array3::<f64>::zeros((nf, 3, 3));
    let mut ff = Array3::<C64>::from_elem((nf, 3, 2), C64::new(0.0, 0.0));
    let mut flux = Array2::<f64>::zeros((nf, 3));
    let mut wlp = Array3::<C64>::from_elem((nf, 3, np), C64::new(0.0, 0.0));
    for (f, res) in r.iter().enumerate() {
        let rad = &res.radiation;
        am.slice_mut(numpy::ndarray::s![f, .., ..]).assign(&radiating_first(&rad.added_mass));
        bd.slice_mut(numpy::ndarray::s![f, .., ..]).assign(&radiating_first(&rad.damping));
        for j in 0..3 {
            ff[(f, j, 0)] = rad.far_field[j][0];
            ff[(f, j, 1)] = rad.far_field[j][1];
            flux[(f, j)] = rad.energy_flux[j];
            for (p, v) in rad.waterline_potential[j].iter().enumerate().take(np) {
                wlp[(f, j, p)] = *v;
            }
        }
    }
    let quads = PyList::empty(py);
    let mut qindex = Array1::<i64>::zeros(nf);
    for (k, inf) in grid.infinite.iter().enumerate() {
        let panelling = solver
            .panelling_with(inf.body_panels)
            .ok_or_else(|| to_py_err(py, CoreError::Numerical(format!("no panelling of {} body panels", inf.body_panels))))?;
        let freq: Vec<(usize, &FrequencyResult)> = r.iter().enumerate().filter(|(_, x)| x.body_panels == inf.body_panels).collect();
        for (f, _) in &freq {
            qindex[*f] = k as i64;
        }
        quads.append(quadrature_dict(py, panelling.quadrature(), inf, &freq)?)?;
    }
    let d = PyDict::new(py);
    d.set_item("omega", Array1::from(omega.to_vec()).into_pyarray(py))?;
    d.set_item("added_mass", am.into_pyarray(py))?;
    d.set_item("radiation_damping", bd.into_pyarray(py))?;
    d.set_item("far_field_amplitude", ff.into_pyarray(py))?;
    d.set_item("energy_flux", flux.into_pyarray(py))?;
    d.set_item("waterline_potential", wlp.into_pyarray(py))?;
    d.set_item("waterline_y", Array1::from(wl).into_pyarray(py))?;
    d.set_item("body_panels", Array1::from_iter(r.iter().map(|x| x.body_panels as i64)).into_pyarray(py))?;
    d.set_item("quadrature_index", qindex.into_pyarray(py))?;
    d.set_item("resolved", Array1::from_iter(r.iter().map(|x| x.resolved)).into_pyarray(py))?;
    d.set_item("energy_mismatch", Array1::from_iter(r.iter().map(|x| x.energy_mismatch)).into_pyarray(py))?;
    d.set_item("panel_disagreement", Array1::from_iter(r.iter().map(|x| x.panel_disagreement)).into_pyarray(py))?;
    let base = grid.infinite.first().ok_or_else(|| to_py_err(py, CoreError::Numerical("no infinite-frequency result".into())))?;
    d.set_item("added_mass_inf", radiating_first(&base.added_mass).into_pyarray(py))?;
    d.set_item("quadratures", quads)?;
    Ok(d)
}

fn dsrc_to<'py>(py: Python<'py>, a: Array3<C64>) -> Bound<'py, PyAny> {
    a.into_pyarray(py).into_any()
}

/// CPU time of the calling thread, s (unaffected by other processes sharing the cores).
fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes into the timespec we own; the clock id is a constant.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// Time the bare dense-LU work of the solves of one section: the same matrices (assembled
/// beforehand, untimed) factored and solved with the same right-hand-side counts, `repeats`
/// times over all frequencies. Returns thread CPU seconds per section-frequency solve.
#[pyfunction]
#[pyo3(signature = (contours, omegas, n_waves, g, panels=None, remove_irregular=true, richardson=true, repeats=10))]
#[allow(clippy::too_many_arguments)]
fn bare_lu_seconds<'py>(
    py: Python<'py>,
    contours: Vec<PyReadonlyArray2<'py, f64>>,
    omegas: PyReadonlyArray1<'py, f64>,
    n_waves: usize,
    g: f64,
    panels: Option<usize>,
    remove_irregular: bool,
    richardson: bool,
    repeats: usize,
) -> PyResult<f64> {
    let c = read_contours(py, 0, &contours)?;
    let om: Vec<f64> = omegas.as_array().to_vec();
    let opts = options(panels, remove_irregular, richardson);
    let r = py.detach(|| -> Result<f64, CoreError> {
        let solver = SectionSolver::new(&c, opts)?;
        let mut asm = Vec::new();
        for &w in &om {
            asm.extend(solver.assemble_all(w, g)?);
        }
        let t0 = thread_cpu_seconds();
        let mut check = C64::new(0.0, 0.0);
        for _ in 0..repeats.max(1) {
            for a in &asm {
                check += factor_solve_only(a, 1 + n_waves, 2 + n_waves);
            }
        }
        let dt = thread_cpu_seconds() - t0;
        if !check.re.is_finite() {
            return Err(CoreError::Numerical("bare LU produced a non-finite checksum".into()));
        }
        Ok(dt / (repeats.max(1) * om.len().max(1)) as f64)
    });
    r.map_err(|e| to_py_err(py, e))
}

/// Panels the solver places on a section (for plots and checks): body nodes per contour and
/// the lid nodes, as a dict of arrays.
#[pyfunction]
#[pyo3(signature = (contours, panels=None, remove_irregular=true))]
fn section_panels<'py>(
    py: Python<'py>,
    contours: Vec<PyReadonlyArray2<'py, f64>>,
    panels: Option<usize>,
    remove_irregular: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let c = read_contours(py, 0, &contours)?;
    // the geometry and its panels only: the influence matrices a solver would build are not needed
    let geometry = SectionGeometry::new(&c).map_err(|e| to_py_err(py, e))?;
    let pan = &Panels::new(&geometry, options(panels, remove_irregular, false)).map_err(|e| to_py_err(py, e))?;
    let mut a = Array2::<f64>::zeros((pan.body.len(), 4));
    for (k, p) in pan.body.iter().enumerate() {
        a[(k, 0)] = p.a[0];
        a[(k, 1)] = p.a[1];
        a[(k, 2)] = p.b[0];
        a[(k, 3)] = p.b[1];
    }
    let mut l = Array2::<f64>::zeros((pan.lid.len(), 4));
    for (k, p) in pan.lid.iter().enumerate() {
        l[(k, 0)] = p.a[0];
        l[(k, 1)] = p.a[1];
        l[(k, 2)] = p.b[0];
        l[(k, 3)] = p.b[1];
    }
    let wl: Vec<f64> = pan.waterline_points().iter().map(|p| p[0]).collect();
    let kinds = PyList::empty(py);
    for c in &geometry.contours {
        kinds.append(match c.kind {
            ContourKind::CentreHalf => "centre_half",
            ContourKind::Demihull => "demihull",
            ContourKind::CentreSubmerged => "centre_submerged",
            ContourKind::Submerged => "submerged",
        })?;
    }
    let d = PyDict::new(py);
    d.set_item("waterline_y", Array1::from(wl).into_pyarray(py))?;
    d.set_item("contour_kind", kinds)?;
    d.set_item("reference_breadth", geometry.reference_breadth())?;
    d.set_item("body", a.into_pyarray(py))?;
    d.set_item("lid", l.into_pyarray(py))?;
    Ok(d)
}

/// Michell thin-ship steady wave elevation (m, z up) at hull-side points x (m) for one speed.
///
/// xi: (n_x,) station positions (m, increasing); zeta: (n_z,) depth levels (m, increasing, the
/// last <= 0); half_breadth: (n_x, n_z) centreplane half-breadths (m); speed m/s > 0; g m/s^2.
#[pyfunction]
fn michell_wave_elevation<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    xi: PyReadonlyArray1<'py, f64>,
    zeta: PyReadonlyArray1<'py, f64>,
    half_breadth: PyReadonlyArray2<'py, f64>,
    speed: f64,
    g: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let points = x.as_array().to_vec();
    let xi = xi.as_array().to_vec();
    let zeta = zeta.as_array().to_vec();
    let f = half_breadth.as_array();
    if f.shape() != [xi.len(), zeta.len()] {
        return Err(input_error(py, format!(
            "michell_wave_elevation: half_breadth has shape {:?}, expected ({}, {}) (stations, depth levels)",
            f.shape(), xi.len(), zeta.len()
        )));
    }
    let values: Vec<f64> = f.iter().copied().collect();
    let result = py.detach(|| -> Result<Vec<f64>, ThinShipError> {
        let grid = CentreplaneGrid::new(xi, zeta, values)?;
        thin_ship::michell_wave_elevation(&grid, &points, speed, g)
    });
    match result {
        Ok(v) if v.iter().all(|e| e.is_finite()) => Ok(Array1::from(v).into_pyarray(py)),
        Ok(_) => Err(to_py_err(py, CoreError::Numerical(
            "michell_wave_elevation: the thin-ship integral gave a non-finite elevation".into(),
        ))),
        Err(ThinShipError::Input(m)) => Err(input_error(py, m)),
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DEFAULT_BODY_PANELS", strip_core::DEFAULT_BODY_PANELS)?;
    m.add("MAX_BODY_PANELS", MAX_BODY_PANELS)?;
    m.add_function(wrap_pyfunction!(solve_sections, m)?)?;
    m.add_function(wrap_pyfunction!(solve_radiation_grids, m)?)?;
    m.add_class::<RadiationGridSolver>()?;
    m.add_function(wrap_pyfunction!(bare_lu_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(section_panels, m)?)?;
    m.add_function(wrap_pyfunction!(michell_wave_elevation, m)?)?;
    time_domain::register(m)?;
    Ok(())
}
