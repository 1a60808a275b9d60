//! Section contours: validation, a smooth corner-keeping interpolant, and the solver's panels.
//!
//! Frame: y to port, z up, z = 0 the calm waterline, fluid below. A contour starting on y = 0
//! is either the port half of a centre hull (keel to waterline) or, if it ends on y = 0 below
//! the waterline, the port half of a submerged body on the centreline (a bulb, a fin body); a
//! contour entirely in y > 0 is an off-centre demihull given as its full contour (waterline to
//! waterline), or, if it never reaches the waterline, a submerged closed loop (a SWATH's pod
//! beyond its strut). All are mirrored about y = 0 by the solver, which only panels the port
//! side. Only contours through the surface get waterline points and an irregular-frequency lid:
//! the interior of a submerged contour has no free surface, hence no irregular frequencies.

use crate::error::CoreError;

/// Relative tolerance (times the section's size) for "on the waterline" / "on the centreline".
const REL_TOL: f64 = 1e-9;
/// Turning angle above which an interior user point is kept as a corner, degrees.
pub const CORNER_ANGLE_DEG: f64 = 25.0;
/// Default number of body panels on the port side of a section (all contours together).
pub const DEFAULT_BODY_PANELS: usize = 32;
/// Default limit of the body panels the energy check may refine to (`PanelOptions::max_body_panels`).
pub const MAX_BODY_PANELS: usize = 512;
/// The most body panels any panelling may have.
pub const PANEL_LIMIT: usize = 100_000;
/// Lid panels per unit length relative to the body's: the lid only has to make the interior
/// problem uniquely solvable, so it can be coarser than the body.
const LID_PANEL_FRACTION: f64 = 0.5;
/// Grading: blend factor between uniform (0) and cosine (1) spacing towards corners and the waterline.
const GRADING: f64 = 0.5;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContourKind {
    /// Port half of a centre hull: starts on y = 0 (keel), ends on the waterline.
    CentreHalf,
    /// Off-centre demihull: full contour, both ends on the waterline, y > 0 throughout.
    Demihull,
    /// Port half of a submerged body on the centreline: starts and ends on y = 0, z < 0 throughout.
    CentreSubmerged,
    /// Off-centre submerged closed loop: y > 0 and z < 0 throughout (stored closed: the last
    /// point repeats the first).
    Submerged,
}

impl ContourKind {
    /// True for the contours through the free surface (waterline points, lid).
    pub fn pierces_surface(self) -> bool {
        matches!(self, ContourKind::CentreHalf | ContourKind::Demihull)
    }
    fn describe(self) -> &'static str {
        match self {
            ContourKind::CentreHalf => "centre hull",
            ContourKind::Demihull => "demihull",
            ContourKind::CentreSubmerged => "submerged centre body",
            ContourKind::Submerged => "submerged",
        }
    }
}

/// A validated contour (port side), oriented so that the body lies on its left when walking
/// along it (counter-clockwise seen with y right and z up); the outward normal is (t_z, -t_y).
#[derive(Debug, Clone)]
pub struct Contour {
    pub kind: ContourKind,
    pub points: Vec<[f64; 2]>,
}

/// Validated section geometry (one or more contours).
#[derive(Debug, Clone)]
pub struct SectionGeometry {
    pub contours: Vec<Contour>,
    pub scale: f64,
}

fn seg_intersect(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2], tol: f64) -> bool {
    // Proper or touching intersection of closed segments (touching within tol counts).
    let d = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let d1 = d(q1, q2, p1);
    let d2 = d(q1, q2, p2);
    let d3 = d(p1, p2, q1);
    let d4 = d(p1, p2, q2);
    if ((d1 > tol && d2 < -tol) || (d1 < -tol && d2 > tol)) && ((d3 > tol && d4 < -tol) || (d3 < -tol && d4 > tol)) {
        return true;
    }
    let on = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| point_segment_distance(c, a, b) <= tol;
    on(q1, q2, p1) || on(q1, q2, p2) || on(p1, p2, q1) || on(p1, p2, q2)
}

fn point_segment_distance(c: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let l2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if l2 > 0.0 { (((c[0] - a[0]) * ab[0] + (c[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0) } else { 0.0 };
    let p = [a[0] + t * ab[0], a[1] + t * ab[1]];
    ((c[0] - p[0]).powi(2) + (c[1] - p[1]).powi(2)).sqrt()
}

/// Closed polygon of the full (mirrored) body of a contour, for containment tests.
fn closed_full_polygon(c: &Contour) -> Vec<[f64; 2]> {
    let p = &c.points;
    match c.kind {
        ContourKind::Demihull => p.clone(),
        ContourKind::Submerged => p[..p.len() - usize::from(p.len() > 1 && p[0] == p[p.len() - 1])].to_vec(),
        ContourKind::CentreHalf | ContourKind::CentreSubmerged => {
            // the port half, then the starboard one back (points on the axis once)
            let mut full = p.clone();
            let skip_last = usize::from(c.kind == ContourKind::CentreSubmerged);
            full.extend(p[1..p.len() - skip_last].iter().rev().map(|q| [-q[0], q[1]]));
            full
        }
    }
}

fn point_in_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let n = poly.len();
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn signed_area(poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    let mut s = 0.0;
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        s += a[0] * b[1] - b[0] * a[1];
    }
    0.5 * s
}

impl SectionGeometry {
    /// Validate user contours (each a list of (y, z) points) and orient them.
    pub fn new(contours: &[Vec<[f64; 2]>]) -> Result<Self, CoreError> {
        let g = |m: String| Err(CoreError::Geometry(m));
        if contours.is_empty() {
            return g("section has no contours (expected at least one contour of (y, z) points)".into());
        }
        let mut scale: f64 = 0.0;
        for (ci, c) in contours.iter().enumerate() {
            if c.len() < 2 {
                return g(format!("contour {ci}: has {} point(s), expected at least 2", c.len()));
            }
            for (k, p) in c.iter().enumerate() {
                for (name, v) in [("y", p[0]), ("z", p[1])] {
                    if !v.is_finite() {
                        return g(format!("contour {ci} point {k}: {name} = {v} is not a finite number"));
                    }
                }
                scale = scale.max(p[0].abs()).max(p[1].abs());
            }
        }
        if scale <= 0.0 || !scale.is_finite() {
            return g("section has zero size (all points at the origin)".into());
        }
        let tol = REL_TOL * scale.max(1.0);
        let mut out = Vec::with_capacity(contours.len());
        for (ci, c) in contours.iter().enumerate() {
            let mut pts: Vec<[f64; 2]> = c.clone();
            for (k, p) in pts.iter_mut().enumerate() {
                if p[1] > tol {
                    return g(format!("contour {ci} point {k}: z = {} is above the waterline (expected z <= 0)", p[1]));
                }
                p[1] = p[1].min(0.0);
            }
            for (k, p) in pts.iter().enumerate() {
                if p[0] < -tol {
                    return g(format!(
                        "contour {ci} point {k}: y = {} < 0; contours give the port side (y >= 0) and are mirrored",
                        p[0]
                    ));
                }
            }
            let kind = contour_kind(ci, &pts, tol)?;
            match kind {
                ContourKind::CentreHalf => {
                    pts[0][0] = 0.0;
                    let n = pts.len();
                    pts[n - 1][1] = 0.0;
                }
                ContourKind::Demihull => {
                    pts[0][1] = 0.0;
                    let n = pts.len();
                    pts[n - 1][1] = 0.0;
                }
                ContourKind::CentreSubmerged => {
                    pts[0][0] = 0.0;
                    let n = pts.len();
                    pts[n - 1][0] = 0.0;
                }
                ContourKind::Submerged => {
                    // a loop given closed (last point = first) is the same loop
                    let n = pts.len();
                    if n > 2 && (pts[n - 1][0] - pts[0][0]).hypot(pts[n - 1][1] - pts[0][1]) <= tol {
                        pts.pop();
                    }
                }
            }
            let n = pts.len();
            let min_points = if kind == ContourKind::CentreHalf { 2 } else { 3 };
            if n < min_points {
                return g(format!("contour {ci}: a {} contour needs at least {min_points} points, got {n}", kind.describe()));
            }
            match kind {
                ContourKind::CentreHalf | ContourKind::CentreSubmerged => {
                    if pts[0][1] >= -tol {
                        return g(format!("contour {ci}: keel point (y = 0) is on the waterline; expected z < 0"));
                    }
                    let last_on_axis = usize::from(kind == ContourKind::CentreSubmerged);
                    for k in 1..n - last_on_axis {
                        if pts[k][0] <= tol {
                            return g(format!(
                                "contour {ci} point {k}: y = {} lies on the centreline (touches its mirror image); only the {} may have y = 0",
                                pts[k][0],
                                if last_on_axis == 1 { "first and last points of a submerged centre body" } else { "first (keel) point" }
                            ));
                        }
                    }
                }
                ContourKind::Demihull => {}
                ContourKind::Submerged => {
                    for (k, p) in pts.iter().enumerate() {
                        if p[0] <= tol {
                            return g(format!(
                                "contour {ci} point {k}: y = {} reaches the centreline; an off-centre submerged contour lies in y > 0 \
                                 (a submerged body on the centreline is given as its port half, from y = 0 round to y = 0)",
                                p[0]
                            ));
                        }
                    }
                }
            }
            // Points that must lie below the waterline: all but the two ends of a contour
            // through the surface; every point of a submerged one.
            let (lo, hi) = if kind.pierces_surface() { (1, n - 1) } else { (0, n) };
            for k in lo..hi {
                if pts[k][1] >= -tol {
                    return g(if kind.pierces_surface() {
                        format!("contour {ci} point {k}: z = {} touches the waterline before the contour's end (expected z < 0)", pts[k][1])
                    } else {
                        format!(
                            "contour {ci} point {k}: z = {} touches the waterline; a {} contour lies entirely below z = 0 \
                             (a contour through the surface starts and ends on the waterline)",
                            pts[k][1],
                            kind.describe()
                        )
                    });
                }
            }
            let closed = kind == ContourKind::Submerged;
            for k in 0..if closed { n } else { n - 1 } {
                let (p, q) = (pts[k], pts[(k + 1) % n]);
                if (q[0] - p[0]).hypot(q[1] - p[1]) <= tol {
                    return g(format!("contour {ci}: points {k} and {} coincide (zero-length segment); remove the duplicate", (k + 1) % n));
                }
            }
            // Self-intersection among non-adjacent segments (the closing segment included: along
            // the waterline, the centreline, or back to the first point of a loop).
            let mut segs: Vec<([f64; 2], [f64; 2])> = (0..n - 1).map(|k| (pts[k], pts[k + 1])).collect();
            let closing = match kind {
                ContourKind::CentreHalf => (pts[n - 1], [0.0, 0.0]),
                _ => (pts[n - 1], pts[0]),
            };
            segs.push(closing);
            let m = segs.len();
            for a in 0..m {
                for b in a + 2..m {
                    if a == 0 && b == m - 1 && kind != ContourKind::CentreHalf {
                        continue; // the closing segment meets the first one at the first point
                    }
                    if seg_intersect(segs[a].0, segs[a].1, segs[b].0, segs[b].1, tol) {
                        let what = match (b == m - 1, kind) {
                            (false, _) => format!("segment {b} ({b} -> {})", b + 1),
                            (true, ContourKind::Submerged) => format!("the closing segment ({} -> 0)", n - 1),
                            (true, ContourKind::CentreSubmerged) => "the centreline between its ends".to_string(),
                            (true, _) => "the waterline between its ends".to_string(),
                        };
                        return g(format!("contour {ci}: self-intersecting, segment {a} ({a} -> {}) crosses {what}", a + 1));
                    }
                }
            }
            let mut contour = Contour { kind, points: pts };
            let area = signed_area(&closed_full_polygon(&contour));
            if area.abs() <= tol * scale {
                return g(format!("contour {ci}: encloses no area"));
            }
            if area < 0.0 {
                match kind {
                    ContourKind::CentreHalf => {
                        return g(format!("contour {ci}: the half contour runs the wrong way round (expected keel -> waterline with the body on the centreline side)"))
                    }
                    _ => contour.points.reverse(),
                }
            }
            if closed {
                contour.points = closed_loop_from_corner(&contour.points);
            }
            out.push(contour);
        }
        let n_centre = out.iter().filter(|c| c.kind == ContourKind::CentreHalf).count();
        if n_centre > 1 {
            return g(format!("{n_centre} contours start on the centreline y = 0; at most one centre hull is possible"));
        }
        // Contours must not touch or overlap each other or each other's mirror image.
        for a in 0..out.len() {
            let pa = closed_full_polygon(&out[a]);
            for b in a + 1..out.len() {
                let pb = closed_full_polygon(&out[b]);
                for i in 0..pa.len() {
                    for j in 0..pb.len() {
                        let (p1, p2) = (pa[i], pa[(i + 1) % pa.len()]);
                        let (q1, q2) = (pb[j], pb[(j + 1) % pb.len()]);
                        if seg_intersect(p1, p2, q1, q2, tol) {
                            return g(format!("contours {a} and {b} touch or overlap (including their mirror images about y = 0)"));
                        }
                    }
                }
                if point_in_polygon(pa[0], &pb) || point_in_polygon(pb[0], &pa) {
                    return g(format!("contours {a} and {b} overlap: one lies inside the other"));
                }
            }
            if out[a].kind == ContourKind::Demihull {
                // A demihull must not reach its own mirror: it lies in y > 0.
                if out[a].points.iter().any(|p| p[0] <= tol) {
                    return g(format!("contour {a}: demihull touches the centreline"));
                }
            }
        }
        Ok(SectionGeometry { contours: out, scale })
    }

    /// Beam at the waterline (outermost waterline points, both sides), m; 0 for a section whose
    /// contours are all submerged.
    pub fn waterline_beam(&self) -> f64 {
        2.0 * self
            .contours
            .iter()
            .filter(|c| c.kind.pierces_surface())
            .map(|c| c.points.last().unwrap()[0].max(c.points[0][0]))
            .fold(0.0, f64::max)
    }

    /// The breadth that scales the section's frequency range (omega^2 B / 2g): the waterline
    /// beam, or for a section of submerged contours only their overall breadth (both sides).
    pub fn reference_breadth(&self) -> f64 {
        let b = self.waterline_beam();
        if b > 0.0 {
            return b;
        }
        2.0 * self.contours.iter().flat_map(|c| c.points.iter()).map(|p| p[0]).fold(0.0, f64::max)
    }

    /// True for a section with a contour off the centreline (a demihull or a submerged loop in
    /// y > 0, mirrored): two bodies with open water between them.
    pub fn is_twin(&self) -> bool {
        self.contours.iter().any(|c| matches!(c.kind, ContourKind::Demihull | ContourKind::Submerged))
    }

    /// The breadth that says how finely the body panels resolve the radiated waves
    /// (`solver::VALIDATED_NU_HALF_BEAM`): the beam of the monohull of the same panel density.
    /// A centre hull's panels lie on its half girth, a demihull's on its whole girth (both
    /// sides): a demihull of waterline breadth b with n panels is the monohull of beam b (same
    /// shape) with n / 2 a side, as densely panelled as the monohull of beam 2 b (twice the
    /// shape) with n. The N panels are spread over the port contours by length, so a contour of
    /// length l gets N l / L of them (L all port contours): its monohull's beam is scaled by
    /// L / l. For a section with demihulls: the largest such beam over its surface-piercing
    /// contours (2 b L / l for a demihull, its waterline beam L / l for a centre hull); else
    /// `reference_breadth` (a monohull: its waterline beam, as validated). A twin hull's overall
    /// beam, outer side to outer side, would end the range several times too early.
    pub fn resolution_breadth(&self) -> f64 {
        if !self.contours.iter().any(|c| c.kind == ContourKind::Demihull) {
            return self.reference_breadth();
        }
        let length = |c: &Contour| c.points.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum::<f64>();
        let total: f64 = self.contours.iter().map(length).sum();
        self.contours
            .iter()
            .map(|c| match c.kind {
                ContourKind::Demihull => 2.0 * (c.points.last().unwrap()[0] - c.points[0][0]).abs() * total / length(c),
                ContourKind::CentreHalf => 2.0 * c.points.last().unwrap()[0] * total / length(c),
                ContourKind::CentreSubmerged | ContourKind::Submerged => 0.0,
            })
            .fold(0.0, f64::max)
    }
}

/// The kind of a validated-so-far contour from where it starts and ends (see `ContourKind`).
fn contour_kind(ci: usize, pts: &[[f64; 2]], tol: f64) -> Result<ContourKind, CoreError> {
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    let on_axis = |p: [f64; 2]| p[0].abs() <= tol;
    let on_waterline = |p: [f64; 2]| p[1].abs() <= tol;
    let g = |m: String| Err(CoreError::Geometry(m));
    if on_axis(first) {
        if on_waterline(last) {
            return Ok(ContourKind::CentreHalf);
        }
        if on_axis(last) && pts.len() > 2 {
            return Ok(ContourKind::CentreSubmerged);
        }
        return g(format!(
            "contour {ci}: last point (y = {}, z = {}) is not on the waterline z = 0 (where the half contour of a hull ends) \
             nor on the centreline y = 0 (where the port half of a submerged centre body ends)",
            last[0], last[1]
        ));
    }
    if on_waterline(first) {
        if !on_waterline(last) {
            return g(format!("contour {ci}: last point (y = {}, z = {}) is not on the waterline z = 0", last[0], last[1]));
        }
        return Ok(ContourKind::Demihull);
    }
    if on_waterline(last) {
        return g(format!(
            "contour {ci}: first point (y = {}, z = {}) is neither on the centreline y = 0 (half of a centre hull) nor on the \
             waterline z = 0 (demihull contour), but the contour ends on the waterline; a submerged contour lies entirely below it",
            first[0], first[1]
        ));
    }
    Ok(ContourKind::Submerged)
}

/// The loop (oriented, not repeating its first point) as a closed polyline that starts and ends
/// at a corner (turning angle above `CORNER_ANGLE_DEG`) if it has one: the panelling then keeps
/// every corner and a smooth loop has no artificial one.
fn closed_loop_from_corner(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let n = points.len();
    let corner = (0..n).find(|&k| turning_angle_deg(points[(k + n - 1) % n], points[k], points[(k + 1) % n]) > CORNER_ANGLE_DEG);
    let start = corner.unwrap_or(0);
    let mut loop_: Vec<[f64; 2]> = (0..=n).map(|k| points[(start + k) % n]).collect();
    loop_[n] = loop_[0];
    loop_
}

/// Monotone piecewise-cubic Hermite derivatives (Fritsch-Carlson) of values v at parameters t.
fn pchip_slopes(t: &[f64], v: &[f64], start_slope: Option<f64>, end_slope: Option<f64>) -> Vec<f64> {
    let n = t.len();
    let h: Vec<f64> = (0..n - 1).map(|k| t[k + 1] - t[k]).collect();
    let del: Vec<f64> = (0..n - 1).map(|k| (v[k + 1] - v[k]) / h[k]).collect();
    let mut d = vec![0.0; n];
    if n == 2 {
        d[0] = del[0];
        d[1] = del[0];
    } else {
        for k in 1..n - 1 {
            if del[k - 1] * del[k] > 0.0 {
                let w1 = 2.0 * h[k] + h[k - 1];
                let w2 = h[k] + 2.0 * h[k - 1];
                d[k] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
            }
        }
        let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
            let s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
            if s * d0 <= 0.0 {
                0.0
            } else if d0 * d1 <= 0.0 && s.abs() > 3.0 * d0.abs() {
                3.0 * d0
            } else {
                s
            }
        };
        d[0] = end(h[0], h[1], del[0], del[1]);
        d[n - 1] = end(h[n - 2], h[n - 3], del[n - 2], del[n - 3]);
    }
    if let Some(s) = start_slope {
        d[0] = s;
    }
    if let Some(s) = end_slope {
        d[n - 1] = s;
    }
    d
}

/// The Fritsch-Carlson interior slope at a node between segments of lengths h0, h1 and slopes
/// d0, d1 (the joint of a smooth closed loop).
fn pchip_joint_slope(h0: f64, h1: f64, d0: f64, d1: f64) -> f64 {
    if d0 * d1 > 0.0 {
        let w1 = 2.0 * h1 + h0;
        let w2 = h1 + 2.0 * h0;
        (w1 + w2) / (w1 / d0 + w2 / d1)
    } else {
        0.0
    }
}

fn hermite(t0: f64, t1: f64, v0: f64, v1: f64, d0: f64, d1: f64, t: f64) -> f64 {
    let h = t1 - t0;
    let s = (t - t0) / h;
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * v0 + (s3 - 2.0 * s2 + s) * h * d0 + (-2.0 * s3 + 3.0 * s2) * v1 + (s3 - s2) * h * d1
}

/// One smooth piece of a contour between two kept corners (or contour ends).
struct Piece {
    t: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    dy: Vec<f64>,
    dz: Vec<f64>,
    cluster_start: bool,
    cluster_end: bool,
}

impl Piece {
    fn length(&self) -> f64 {
        *self.t.last().unwrap()
    }
    fn eval(&self, s: f64) -> [f64; 2] {
        let n = self.t.len();
        let mut k = match self.t.binary_search_by(|x| x.partial_cmp(&s).unwrap_or(std::cmp::Ordering::Less)) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        if k >= n - 1 {
            k = n - 2;
        }
        [
            hermite(self.t[k], self.t[k + 1], self.y[k], self.y[k + 1], self.dy[k], self.dy[k + 1], s),
            hermite(self.t[k], self.t[k + 1], self.z[k], self.z[k + 1], self.dz[k], self.dz[k + 1], s),
        ]
    }
}

fn grade(x: f64, start: bool, end: bool) -> f64 {
    use std::f64::consts::PI;
    let c = match (start, end) {
        (true, true) => 0.5 * (1.0 - (PI * x).cos()),
        (true, false) => 1.0 - (0.5 * PI * x).cos(),
        (false, true) => (0.5 * PI * x).sin(),
        (false, false) => x,
    };
    (1.0 - GRADING) * x + GRADING * c
}

fn turning_angle_deg(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let u = [b[0] - a[0], b[1] - a[1]];
    let v = [c[0] - b[0], c[1] - b[1]];
    let cross = u[0] * v[1] - u[1] * v[0];
    let dot = u[0] * v[0] + u[1] * v[1];
    cross.atan2(dot).abs().to_degrees()
}

fn split_pieces(c: &Contour) -> Vec<Piece> {
    let p = &c.points;
    let n = p.len();
    let closed = c.kind == ContourKind::Submerged;
    let mut breaks = vec![0usize];
    for k in 1..n - 1 {
        if turning_angle_deg(p[k - 1], p[k], p[k + 1]) > CORNER_ANGLE_DEG {
            breaks.push(k);
        }
    }
    breaks.push(n - 1);
    // A loop starts at a corner if it has one (`closed_loop_from_corner`).
    let joint_is_corner = closed && turning_angle_deg(p[n - 2], p[0], p[1]) > CORNER_ANGLE_DEG;
    // The keel of a centre hull (and the top of a submerged centre body) is a corner of the full
    // section unless the contour leaves it horizontally (turning angle against the mirror image
    // = twice the slope angle).
    let on_axis_corner = |a: [f64; 2], b: [f64; 2]| 2.0 * (b[1] - a[1]).atan2((b[0] - a[0]).abs()).abs().to_degrees() > CORNER_ANGLE_DEG;
    let centre = matches!(c.kind, ContourKind::CentreHalf | ContourKind::CentreSubmerged);
    let keel_is_corner = centre && on_axis_corner(p[0], p[1]);
    let top_is_corner = c.kind == ContourKind::CentreSubmerged && on_axis_corner(p[n - 1], p[n - 2]);
    // A smooth loop is one periodic piece: its joint gets the interior slope of its neighbours.
    let periodic = closed && breaks.len() == 2 && !joint_is_corner;
    let joint = |values: &dyn Fn(&[f64; 2]) -> f64| {
        let h0 = (p[n - 1][0] - p[n - 2][0]).hypot(p[n - 1][1] - p[n - 2][1]);
        let h1 = (p[1][0] - p[0][0]).hypot(p[1][1] - p[0][1]);
        pchip_joint_slope(h0, h1, (values(&p[n - 1]) - values(&p[n - 2])) / h0, (values(&p[1]) - values(&p[0])) / h1)
    };
    let mut pieces = Vec::new();
    for w in breaks.windows(2) {
        let (a, b) = (w[0], w[1]);
        let pts = &p[a..=b];
        let mut t = vec![0.0];
        for k in 1..pts.len() {
            let d = ((pts[k][0] - pts[k - 1][0]).powi(2) + (pts[k][1] - pts[k - 1][1]).powi(2)).sqrt();
            t.push(t[k - 1] + d);
        }
        let y: Vec<f64> = pts.iter().map(|q| q[0]).collect();
        let z: Vec<f64> = pts.iter().map(|q| q[1]).collect();
        // By symmetry a smooth keel (and a smooth top of a centre body) has a horizontal tangent.
        let smooth_keel = a == 0 && centre && !keel_is_corner;
        let smooth_top = b == n - 1 && c.kind == ContourKind::CentreSubmerged && !top_is_corner;
        let (dz, mut dy) = if periodic {
            let (sz, sy) = (joint(&|q| q[1]), joint(&|q| q[0]));
            (pchip_slopes(&t, &z, Some(sz), Some(sz)), pchip_slopes(&t, &y, Some(sy), Some(sy)))
        } else {
            (pchip_slopes(&t, &z, smooth_keel.then_some(0.0), smooth_top.then_some(0.0)), pchip_slopes(&t, &y, None, None))
        };
        if smooth_keel && pts.len() > 2 {
            dy[0] = 1.0;
        }
        if smooth_top && pts.len() > 2 {
            dy[pts.len() - 1] = -1.0;
        }
        let cluster_start = match c.kind {
            ContourKind::Demihull => true,
            ContourKind::Submerged => a != 0 || joint_is_corner,
            _ => a != 0 || keel_is_corner,
        };
        let cluster_end = match c.kind {
            ContourKind::CentreHalf | ContourKind::Demihull => true,
            ContourKind::Submerged => b != n - 1 || joint_is_corner,
            ContourKind::CentreSubmerged => b != n - 1 || top_is_corner,
        };
        pieces.push(Piece { t, y, z, dy, dz, cluster_start, cluster_end });
    }
    pieces
}

/// A straight panel of the solver with its end nodes.
#[derive(Debug, Clone, Copy)]
pub struct Panel {
    pub a: [f64; 2],
    pub b: [f64; 2],
    pub mid: [f64; 2],
    pub length: f64,
    /// Unit tangent a -> b.
    pub t: [f64; 2],
    /// Unit normal out of the body into the fluid.
    pub n: [f64; 2],
    /// Node indices into `Panels::nodes`.
    pub ia: usize,
    pub ib: usize,
}

/// Panels of the port side: body panels then lid panels (z = 0 inside the waterline).
#[derive(Debug, Clone)]
pub struct Panels {
    pub nodes: Vec<[f64; 2]>,
    pub body: Vec<Panel>,
    pub lid: Vec<Panel>,
    /// Waterline points on the port side (y > 0, z = 0), in contour order.
    pub waterline: Vec<[f64; 2]>,
}

/// Panelling options.
#[derive(Debug, Clone, Copy)]
pub struct PanelOptions {
    /// Body panels on the port side, all contours together (default `DEFAULT_BODY_PANELS`).
    pub body_panels: Option<usize>,
    /// Extended-boundary lid on the interior waterline to remove irregular frequencies.
    pub lid: bool,
    /// Richardson extrapolation over N and N/2 body panels (see `solver::Panelling`).
    pub richardson: bool,
    /// Where the energy check fails, the solver doubles the body panels while they stay at or
    /// below this (default `MAX_BODY_PANELS`); at or below `body_panels` it never refines.
    pub max_body_panels: usize,
    /// Refine also beyond the validated range (omega^2 B / 2g > 6, short radiated waves;
    /// default true). False keeps such frequencies on the requested panelling, where a failed
    /// energy check is an error: for a caller that chooses the panels of short waves itself.
    pub refine_short_waves: bool,
}

impl Default for PanelOptions {
    fn default() -> Self {
        PanelOptions { body_panels: None, lid: true, richardson: true, max_body_panels: MAX_BODY_PANELS, refine_short_waves: true }
    }
}

fn add_node(nodes: &mut Vec<[f64; 2]>, p: [f64; 2]) -> usize {
    nodes.push(p);
    nodes.len() - 1
}

fn make_panel(nodes: &[[f64; 2]], ia: usize, ib: usize) -> Panel {
    let a = nodes[ia];
    let b = nodes[ib];
    let d = [b[0] - a[0], b[1] - a[1]];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let t = [d[0] / l, d[1] / l];
    Panel { a, b, mid: [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])], length: l, t, n: [t[1], -t[0]], ia, ib }
}

impl Panels {
    /// The port waterline points, then their starboard mirrors.
    pub fn waterline_points(&self) -> Vec<[f64; 2]> {
        self.waterline.iter().copied().chain(self.waterline.iter().map(|p| [-p[0], p[1]])).collect()
    }

    pub fn new(geom: &SectionGeometry, opts: PanelOptions) -> Result<Self, CoreError> {
        Self::with_refinement(geom, opts, false)
    }

    /// Panels of the section; with `halve` the panelling whose nodes are every other node of
    /// the full one (every piece and lid gets an even panel count for this), so that
    /// Richardson extrapolation compares self-similar panellings.
    pub fn with_refinement(geom: &SectionGeometry, opts: PanelOptions, halve: bool) -> Result<Self, CoreError> {
        let n_target = opts.body_panels.unwrap_or(DEFAULT_BODY_PANELS);
        let even = |m: usize| if opts.richardson { m + (m % 2) } else { m };
        let div = |m: usize| if halve { m / 2 } else { m };
        if n_target < 2 || n_target > PANEL_LIMIT {
            return Err(CoreError::InvalidParameter(format!("panels = {n_target}: expected between 2 and 100000 body panels")));
        }
        let all: Vec<Vec<Piece>> = geom.contours.iter().map(split_pieces).collect();
        let total: f64 = all.iter().flatten().map(|p| p.length()).sum();
        let mut nodes = Vec::new();
        let mut body = Vec::new();
        let mut lid = Vec::new();
        let mut waterline = Vec::new();
        for (ci, pieces) in all.iter().enumerate() {
            let c = &geom.contours[ci];
            let mut prev = add_node(&mut nodes, c.points[0]);
            let first = prev;
            let closed = c.kind == ContourKind::Submerged;
            for (pi, piece) in pieces.iter().enumerate() {
                let m = ((n_target as f64) * piece.length() / total).round().max(1.0) as usize;
                let m = if piece.t.len() > 2 { m.max(2) } else { m };
                let m = div(even(m));
                for k in 1..=m {
                    let s = piece.length() * grade(k as f64 / m as f64, piece.cluster_start, piece.cluster_end);
                    let q = if k == m { [piece.y[piece.y.len() - 1], piece.z[piece.z.len() - 1]] } else { piece.eval(s) };
                    let q = [q[0], q[1].min(0.0)];
                    // a closed loop ends on its first node
                    let id = if closed && k == m && pi == pieces.len() - 1 { first } else { add_node(&mut nodes, q) };
                    let p = make_panel(&nodes, prev, id);
                    if !(p.length > 0.0) || !p.length.is_finite() {
                        return Err(CoreError::Geometry(format!("contour {ci}: panelling produced a degenerate panel")));
                    }
                    body.push(p);
                    prev = id;
                }
            }
            let last = prev;
            // Lid on z = 0 closing the contour: centre hull from the waterline point to y = 0,
            // demihull between its two waterline points; graded towards the body. Submerged
            // contours have neither.
            let (la, lb, both) = match c.kind {
                ContourKind::CentreHalf => (nodes[last], [0.0, 0.0], false),
                ContourKind::Demihull => (nodes[last], nodes[first], true),
                ContourKind::CentreSubmerged | ContourKind::Submerged => continue,
            };
            if c.kind == ContourKind::Demihull {
                waterline.push(nodes[first]);
            }
            waterline.push(nodes[last]);
            if opts.lid {
                let len = (lb[0] - la[0]).abs();
                let m = div(even((((n_target as f64) * len / total) * LID_PANEL_FRACTION).round().max(3.0) as usize));
                let mut p0 = last;
                for k in 1..=m {
                    let x = grade(k as f64 / m as f64, true, both);
                    let id = if k == m && both { first } else { add_node(&mut nodes, [la[0] + (lb[0] - la[0]) * x, 0.0]) };
                    lid.push(make_panel(&nodes, p0, id));
                    p0 = id;
                }
            }
        }
        Ok(Panels { nodes, body, lid, waterline })
    }
}
