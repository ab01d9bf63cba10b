//! Where a shadow's edge can cross an element cell: whatever stands
//! between the cell and the sun, cast along the sun's direction onto the
//! cell's plane (docs/method.md, "Sun patches").
//!
//! The sun reaching a point of the cell is decided by which triangles its
//! shadow ray meets, and the ray from a point meets a triangle exactly when
//! the point lies in the triangle's cast. So the sun on a run over the cell
//! changes only where the run crosses a cast's outline: the run is cut
//! exactly there, and on each piece between two crossings the sun is
//! constant — no probes that a narrow shadow could slip between, no
//! bisection. The piece's sun is a test of its midpoint in the plane: 0
//! inside an opaque cast, else the transmittance of the glass cast it lies
//! in (the pane's at the sun's incidence on it, as a shadow ray weighs it);
//! behind two glass casts or more, a shadow ray (which counts a pane
//! modelled with both faces once).

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use crate::bands::SURFACE_OFFSET_M;
use crate::geometry::bvh::{Aabb, FrontToBack};
use crate::geometry::glazing::Glazing;
use crate::geometry::MaterialKind;
use crate::Scene;

/// Slack of a cell's box in its plane, relative to the cell's size, so that
/// a cast through a corner or along a side is kept.
const BOX_SLACK: f64 = 1e-9;
/// Below this |sin| of the angle between a run and a cast's edge the two
/// are parallel: the run does not cross the edge (the piece's own test
/// then tells its sun).
const PARALLEL_SINE: f64 = 1e-12;
/// Crossings closer than this (as fractions of the run) are one, and a
/// piece shorter than this is not a piece of its own.
const SAME_CROSSING: f64 = 1e-12;
/// Slack along a cast's edge, as a fraction of its length, within which a
/// run through its end point still crosses it.
const EDGE_END_SLACK: f64 = 1e-9;

/// Below this many cast edges on a cell whose points agree about the sun,
/// the cell is searched for a shadow's edge inside it (every face of the
/// casts' arrangement tested); beyond it the cell is taken to have one.
const MAX_SEARCHED_EDGES: usize = 96;
/// How far beside a cast's edge its two faces are tested, relative to the
/// cell's size.
const FACE_OFFSET: f64 = 1e-7;
/// Within this distance of a cast's outline, relative to the cell's size
/// (at least 1 m), whether a point is inside the cast depends on rounding:
/// a shadow ray decides there. Casts are computed to about 1e-15 of the
/// coordinates.
const NEAR_OUTLINE: f64 = 1e-9;

/// The sun's transmittance along the shadow ray from a point of a surface
/// whose side towards the sun has unit normal `normal` (the ray leaves
/// [`SURFACE_OFFSET_M`] above it), towards the sun in unit direction `sun`.
pub(crate) fn surface_ray(scene: &Scene, normal: DVec3, sun: DVec3) -> impl Fn(DVec3) -> f64 + '_ {
    move |p| scene.transmittance_to_infinity(p + normal * SURFACE_OFFSET_M, sun)
}

/// A cell side to cast onto: its world triangles, the unit normal of the
/// side the sun reaches, and whether its points disagree about the sun.
pub(crate) struct SunCell {
    pub cell_side: u32,
    pub triangles: Vec<[DVec3; 3]>,
    pub normal: DVec3,
    pub points_disagree: bool,
}

/// One triangle's cast onto a cell's plane: a convex polygon of up to four
/// vertices in the plane's coordinates.
#[derive(Clone, Copy, Debug)]
struct Cast {
    vertices: [DVec2; 4],
    len: u8,
    /// The sun's transmittance through the triangle (0 for an opaque one;
    /// glass's at the sun's incidence on it).
    tau: f64,
    /// Its box, for a quick answer far from it.
    lo: DVec2,
    hi: DVec2,
    /// The sign of its signed area (0 for a cast seen edge-on).
    orientation: f64,
}

/// What is cast onto one cell side a shadow's edge crosses: the cell's
/// plane and the casts that fall on it.
#[derive(Clone, Debug)]
pub(crate) struct CellShadow {
    /// The plane's origin (on the plane the shadow rays leave from) and
    /// unit axes.
    origin: DVec3,
    axes: [DVec3; 2],
    /// Within this distance of a cast's outline a shadow ray decides.
    near: f64,
    casts: Vec<Cast>,
}

impl CellShadow {
    /// What the sun (unit direction `sun`, towards it) casts onto `cell`,
    /// where a shadow's edge crosses it: where its points disagree about
    /// the sun, or where the casts' arrangement has faces of different sun
    /// (a shadow, or a patch of sun, wholly inside the cell); `None` where
    /// the sun is the same all over the cell.
    pub(crate) fn of(scene: &Scene, sun: DVec3, cell: &SunCell) -> Option<CellShadow> {
        let (frame, casts) = casts_onto(scene, sun, &cell.triangles, cell.normal)?;
        let shadow = CellShadow {
            origin: frame.origin,
            axes: frame.axes,
            near: NEAR_OUTLINE * frame.size().max(1.0),
            casts,
        };
        let ray = |p: DVec2| scene.transmittance_to_infinity(frame.world(p), sun);
        let crossed = cell.points_disagree
            || (!shadow.casts.is_empty()
                && shadow.varies(&frame.outline(&cell.triangles), frame.size(), &ray));
        crossed.then_some(shadow)
    }

    /// The sun's transmittance at `point` of the cell (on the side of unit
    /// normal `normal`): from the casts, or `ray(point)` where the point
    /// lies on a cast's outline.
    pub(crate) fn sun_at(&self, point: DVec3, normal: DVec3, ray: &dyn Fn(DVec3) -> f64) -> f64 {
        self.sun_in_plane(self.plane(point, normal), || ray(point))
    }

    /// The sun's transmittance at plane point `p`: 0 inside an opaque
    /// cast, else the transmittance of the one glass cast that holds it (1
    /// outside all, what a ray that meets nothing passes); `ray()` inside
    /// two glass casts or more, and where the answer depends on rounding
    /// (within `near` of a cast's outline and inside no opaque one: a ray
    /// through the edge two triangles of one pane share counts the pane
    /// once; a wall standing on a
    /// floor casts its base onto the floor's own edge, where the gathers of
    /// the nodes in the corner put many of their samples).
    fn sun_in_plane(&self, p: DVec2, ray: impl FnOnce() -> f64) -> f64 {
        let mut unsure = false;
        let (mut tau, mut panes) = (1.0, 0);
        for c in &self.casts {
            match c.place(p, self.near) {
                Place::Inside if c.tau == 0.0 => return 0.0,
                Place::Inside => {
                    tau = c.tau;
                    panes += 1;
                }
                Place::Near => unsure = true,
                Place::Outside => {}
            }
        }
        // Behind two panes or more the ray decides: it counts a pane
        // modelled twice (both faces, or overlapping triangles) once.
        if unsure || panes > 1 {
            ray()
        } else {
            tau
        }
    }

    /// Whether the sun differs between faces of the casts' arrangement on
    /// the cell (`outline` in plane coordinates, `size` across), `ray(p)`
    /// giving the sun at plane point `p`. Every stretch of a cast's edge
    /// inside the cell, between its crossings with the others, is tested on
    /// both sides: where the sun changes inside the cell it changes across
    /// one of them.
    fn varies(&self, outline: &[DVec2], size: f64, ray: &dyn Fn(DVec2) -> f64) -> bool {
        let sun = |p: DVec2| self.sun_in_plane(p, || ray(p));
        let edges: Vec<(DVec2, DVec2)> = self
            .casts
            .iter()
            .flat_map(|c| polygon_edges(c.outline()))
            .filter_map(|(p, q)| clip_to_convex(p, q, outline))
            .collect();
        if edges.is_empty() {
            return false;
        }
        if edges.len() > MAX_SEARCHED_EDGES {
            return true;
        }
        let centre = outline.iter().copied().sum::<DVec2>() / outline.len() as f64;
        let reference = sun(centre);
        for (i, &(p, q)) in edges.iter().enumerate() {
            let mut at: Vec<f64> = vec![0.0, 1.0];
            for (j, &(r, s)) in edges.iter().enumerate() {
                if i != j {
                    at.extend(crossing(p, q - p, r, s - r));
                }
            }
            at.sort_by(f64::total_cmp);
            let side = (q - p).perp().normalize_or_zero() * (FACE_OFFSET * size);
            for w in at.windows(2) {
                if w[1] - w[0] < SAME_CROSSING {
                    continue;
                }
                let m = p + (q - p) * (0.5 * (w[0] + w[1]));
                for probe in [m + side, m - side] {
                    if inside_convex(probe, outline) && sun(probe) != reference {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The pieces of the segment `from`–`to` (in the cell, on the side of
    /// unit normal `normal`) on which the sun is constant, as
    /// [`ShadowLines::pieces`].
    pub(crate) fn pieces(
        &self,
        from: DVec3,
        to: DVec3,
        normal: DVec3,
        ray: &dyn Fn(DVec3) -> f64,
        piece: &mut dyn FnMut(f64, f64, u32),
    ) {
        let cell = self;
        let (a, b) = (cell.plane(from, normal), cell.plane(to, normal));
        let mut at: Vec<(f64, u32)> = cell
            .casts
            .iter()
            .enumerate()
            .flat_map(|(k, c)| {
                polygon_edges(c.outline())
                    .enumerate()
                    .map(move |(e, edge)| (4 * k as u32 + e as u32, edge))
            })
            .filter_map(|(id, (p, q))| Some((crossing(a, b - a, p, q - p)?, id)))
            .collect();
        at.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        at.dedup_by(|later, earlier| later.0 - earlier.0 < SAME_CROSSING);
        at.push((1.0, NO_EDGE));
        let sun = |l: f64| cell.sun_in_plane(a + (b - a) * l, || ray(from + (to - from) * l));
        let (mut start, mut start_edge) = (0.0, NO_EDGE);
        let mut before: Option<f64> = None;
        for &(end, edge) in &at {
            if end - start < SAME_CROSSING {
                continue;
            }
            let here = sun(0.5 * (start + end));
            if before != Some(here) {
                match before {
                    None => piece(0.0, here, NO_EDGE),
                    Some(_) => piece(start, here, start_edge),
                }
            }
            before = Some(here);
            start = end;
            start_edge = edge;
        }
    }

    /// Plane coordinates of `x`, a point of the cell (on the side of unit
    /// normal `normal`), moved to the plane the shadow rays leave from.
    fn plane(&self, x: DVec3, normal: DVec3) -> DVec2 {
        let d = x + normal * SURFACE_OFFSET_M - self.origin;
        DVec2::new(d.dot(self.axes[0]), d.dot(self.axes[1]))
    }
}

/// The casts onto the cells a shadow's edge crosses, per cell side.
#[derive(Clone, Debug, Default)]
pub(crate) struct ShadowLines {
    /// Per cell side (2·leaf + side), its entry in `cells`, or
    /// [`NO_CELL`] (looked up at every sample a gather takes).
    index: Vec<u32>,
    cells: Vec<CellShadow>,
}

/// No entry in [`ShadowLines::cells`].
const NO_CELL: u32 = u32::MAX;
/// No cast edge: the first piece of [`ShadowLines::pieces`].
pub(crate) const NO_EDGE: u32 = u32::MAX;

impl ShadowLines {
    /// What is cast onto those of `cells` (in ascending `cell_side`) that a
    /// shadow's edge crosses ([`CellShadow::of`]), under the sun in the
    /// unit direction `sun` (towards it).
    pub(crate) fn new(scene: &Scene, sun: DVec3, cells: &[SunCell]) -> ShadowLines {
        Self::from_found(
            cells
                .par_iter()
                .filter_map(|c| Some((c.cell_side, CellShadow::of(scene, sun, c)?)))
                .collect(),
        )
    }

    /// The casts `found` onto cells (by cell index, ascending).
    pub(crate) fn from_found(found: Vec<(u32, CellShadow)>) -> ShadowLines {
        let mut out = ShadowLines::default();
        for (cell_side, shadow) in found {
            let k = cell_side as usize;
            if out.index.len() <= k {
                out.index.resize(k + 1, NO_CELL);
            }
            out.index[k] = out.cells.len() as u32;
            out.cells.push(shadow);
        }
        out
    }

    /// Whether a shadow's edge crosses cell side `cell_side`.
    pub(crate) fn has(&self, cell_side: u32) -> bool {
        self.cell(cell_side).is_some()
    }

    /// The sun's transmittance at `point` of cell side `cell_side` (on the
    /// side of unit normal `normal`, [`CellShadow::sun_at`]); `None` for a
    /// cell side no shadow's edge crosses.
    pub(crate) fn sun_at(
        &self,
        cell_side: u32,
        point: DVec3,
        normal: DVec3,
        ray: &dyn Fn(DVec3) -> f64,
    ) -> Option<f64> {
        Some(self.cell(cell_side)?.sun_at(point, normal, ray))
    }

    fn cell(&self, cell_side: u32) -> Option<&CellShadow> {
        match self.index.get(cell_side as usize) {
            Some(&k) if k != NO_CELL => Some(&self.cells[k as usize]),
            _ => None,
        }
    }

    /// The pieces of the segment `from`–`to` (inside cell side
    /// `cell_side`, on the side of unit normal `normal`) on which the sun
    /// is constant: `piece(λ₀, τ, edge)` for each in order, λ₀ where it
    /// starts (0 for the first), τ the sun's transmittance on it, at its
    /// midpoint ([`CellShadow::sun_at`]), and `edge` the cast edge crossed
    /// at λ₀ (`4 · cast + edge`; [`NO_EDGE`] for the first). Nothing for a
    /// cell side without casts.
    pub(crate) fn pieces(
        &self,
        cell_side: u32,
        from: DVec3,
        to: DVec3,
        normal: DVec3,
        ray: &dyn Fn(DVec3) -> f64,
        piece: &mut dyn FnMut(f64, f64, u32),
    ) {
        if let Some(cell) = self.cell(cell_side) {
            cell.pieces(from, to, normal, ray, piece);
        }
    }

    /// The corners of what the sun casts onto cell side `cell_side` (the
    /// casts' vertices, on the plane the shadow rays leave from): where the
    /// edge of a patch of sun on the cell turns.
    pub(crate) fn corners(&self, cell_side: u32, corner: &mut dyn FnMut(DVec3)) {
        if let Some(cell) = self.cell(cell_side) {
            for c in &cell.casts {
                for v in c.outline() {
                    corner(cell.origin + cell.axes[0] * v.x + cell.axes[1] * v.y);
                }
            }
        }
    }
}

/// The edges of the polygon `v`, each from a vertex to the next.
fn polygon_edges(v: &[DVec2]) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
    (0..v.len()).map(move |j| (v[j], v[(j + 1) % v.len()]))
}

/// The part of the segment `p`–`q` inside the convex polygon `outline`
/// (counter-clockwise or clockwise), if any of positive length.
fn clip_to_convex(p: DVec2, q: DVec2, outline: &[DVec2]) -> Option<(DVec2, DVec2)> {
    let orientation = signed_area(outline).signum();
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    let d = q - p;
    for (a, b) in polygon_edges(outline) {
        // Inside where orientation · (b − a) × (x − a) ≥ 0.
        let num = orientation * (b - a).perp_dot(p - a);
        let den = orientation * (b - a).perp_dot(d);
        if den == 0.0 {
            if num < 0.0 {
                return None;
            }
            continue;
        }
        let t = -num / den;
        if den > 0.0 {
            t0 = t0.max(t);
        } else {
            t1 = t1.min(t);
        }
        if t1 - t0 <= SAME_CROSSING {
            return None;
        }
    }
    Some((p + d * t0, p + d * t1))
}

fn signed_area(outline: &[DVec2]) -> f64 {
    polygon_edges(outline).map(|(a, b)| a.perp_dot(b)).sum()
}

/// Whether `p` lies strictly inside the convex polygon `outline`.
fn inside_convex(p: DVec2, outline: &[DVec2]) -> bool {
    let orientation = signed_area(outline).signum();
    polygon_edges(outline).all(|(a, b)| orientation * (b - a).perp_dot(p - a) > 0.0)
}

/// Where a point lies against a cast ([`Cast::place`]).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Place {
    Inside,
    Near,
    Outside,
}

impl Cast {
    /// The cast of `len` (≤ 4) `vertices`, of a triangle that passes `tau`
    /// of the sun.
    fn new(vertices: [DVec2; 4], len: usize, tau: f64) -> Cast {
        let v = &vertices[..len];
        let lo = v.iter().fold(DVec2::splat(f64::INFINITY), |m, &p| m.min(p));
        let hi = v
            .iter()
            .fold(DVec2::splat(f64::NEG_INFINITY), |m, &p| m.max(p));
        Cast {
            vertices,
            len: len as u8,
            tau,
            lo,
            hi,
            orientation: signed_area(v).signum(),
        }
    }

    fn outline(&self) -> &[DVec2] {
        &self.vertices[..self.len as usize]
    }

    /// Where `p` lies against the (convex) cast: inside or outside by
    /// more than `near`, or nearer its outline than that.
    fn place(&self, p: DVec2, near: f64) -> Place {
        if (p + DVec2::splat(near)).cmplt(self.lo).any()
            || (p - DVec2::splat(near)).cmpgt(self.hi).any()
        {
            return Place::Outside;
        }
        let mut inside = self.orientation != 0.0;
        for (a, b) in polygon_edges(self.outline()) {
            let e = b - a;
            let length = e.length();
            if length == 0.0 {
                continue;
            }
            // Signed distance from the edge's line, positive inwards.
            let d = self.orientation * e.perp_dot(p - a) / length;
            let t = (p - a).dot(e) / (length * length);
            let beside = (-near / length..=1.0 + near / length).contains(&t);
            if d.abs() <= near && beside {
                return Place::Near;
            }
            inside &= d > near;
        }
        if inside {
            Place::Inside
        } else {
            Place::Outside
        }
    }
}

/// Where the run `a + λ·run` crosses the edge `p + μ·e`: λ ∈ (0, 1),
/// μ ∈ [0, 1].
fn crossing(a: DVec2, run: DVec2, p: DVec2, e: DVec2) -> Option<f64> {
    let den = run.perp_dot(e);
    if den.abs() <= PARALLEL_SINE * run.length() * e.length() {
        return None;
    }
    let ap = p - a;
    let lambda = ap.perp_dot(e) / den;
    let mu = ap.perp_dot(run) / den;
    (lambda > 0.0 && lambda < 1.0 && (-EDGE_END_SLACK..=1.0 + EDGE_END_SLACK).contains(&mu))
        .then_some(lambda)
}

/// The casts onto the cell (`triangles`, side of unit normal `normal`) of
/// every triangle between it and the sun (unit direction `sun`) whose cast
/// falls on the cell's box. A triangle is clipped to the half-space the
/// cell's shadow rays travel in (they leave the surface
/// [`SURFACE_OFFSET_M`] above it); openings stop no light and cast nothing.
fn casts_onto(
    scene: &Scene,
    sun: DVec3,
    triangles: &[[DVec3; 3]],
    normal: DVec3,
) -> Option<(CastFrame, Vec<Cast>)> {
    if sun.dot(normal) <= 0.0 || triangles.is_empty() {
        return None;
    }
    let frame = CastFrame::new(sun, triangles, normal);
    let mut visit = CastVisit {
        scene,
        frame: &frame,
        casts: Vec::new(),
    };
    let mut stack = Vec::new();
    scene
        .bvh()
        .walk_front_to_back(frame.origin, (), &mut visit, &mut stack);
    let casts = visit.casts;
    Some((frame, casts))
}

/// The cell's plane, the cast along the sun onto it, and the cell's box in
/// the plane's coordinates.
struct CastFrame {
    /// A point of the plane the shadow rays leave from (the cell's plane
    /// moved [`SURFACE_OFFSET_M`] along the normal).
    origin: DVec3,
    normal: DVec3,
    sun: DVec3,
    /// sun · normal (> 0).
    sun_normal: f64,
    /// Unit axes of the plane.
    axes: [DVec3; 2],
    /// The cell's box in the plane's coordinates, with slack.
    lo: DVec2,
    hi: DVec2,
}

impl CastFrame {
    fn new(sun: DVec3, triangles: &[[DVec3; 3]], normal: DVec3) -> CastFrame {
        let origin = triangles[0][0] + normal * SURFACE_OFFSET_M;
        let u = (triangles[0][1] - triangles[0][0]).normalize();
        let axes = [u, normal.cross(u)];
        let mut frame = CastFrame {
            origin,
            normal,
            sun,
            sun_normal: sun.dot(normal),
            axes,
            lo: DVec2::splat(f64::INFINITY),
            hi: DVec2::splat(f64::NEG_INFINITY),
        };
        for v in triangles.iter().flatten() {
            let p = frame.plane(*v + normal * SURFACE_OFFSET_M);
            frame.lo = frame.lo.min(p);
            frame.hi = frame.hi.max(p);
        }
        let slack = BOX_SLACK * frame.size().max(1.0);
        frame.lo -= DVec2::splat(slack);
        frame.hi += DVec2::splat(slack);
        frame
    }

    /// Height above the plane the shadow rays leave from.
    fn height(&self, x: DVec3) -> f64 {
        (x - self.origin).dot(self.normal)
    }

    /// Plane coordinates of `x` cast along the sun onto the rays' plane.
    fn cast(&self, x: DVec3) -> DVec2 {
        self.plane(x - self.sun * (self.height(x) / self.sun_normal))
    }

    /// Plane coordinates of a point of the rays' plane.
    fn plane(&self, x: DVec3) -> DVec2 {
        let d = x - self.origin;
        DVec2::new(d.dot(self.axes[0]), d.dot(self.axes[1]))
    }

    /// The point of the rays' plane at plane coordinates `p`.
    fn world(&self, p: DVec2) -> DVec3 {
        self.origin + self.axes[0] * p.x + self.axes[1] * p.y
    }

    /// The cell's outline (a triangle, or the parallelogram of two) in
    /// plane coordinates.
    fn outline(&self, triangles: &[[DVec3; 3]]) -> Vec<DVec2> {
        let up = self.normal * SURFACE_OFFSET_M;
        let mut out: Vec<DVec2> = triangles[0].iter().map(|&v| self.plane(v + up)).collect();
        if let Some(t) = triangles.get(1) {
            // [p0, p1, p2] and [p0, p2, p3]: p3 closes the outline.
            out.push(self.plane(t[2] + up));
        }
        out
    }

    fn overlaps(&self, lo: DVec2, hi: DVec2) -> bool {
        lo.cmple(self.hi).all() && hi.cmpge(self.lo).all()
    }

    /// The cell's size across (its box's longer side).
    fn size(&self) -> f64 {
        (self.hi - self.lo).max_element()
    }
}

struct CastVisit<'a> {
    scene: &'a Scene,
    frame: &'a CastFrame,
    casts: Vec<Cast>,
}

impl FrontToBack for CastVisit<'_> {
    type State = ();

    /// A box is entered when some of it lies above the plane and its cast
    /// (within the hull of its cast corners) overlaps the cell.
    fn enter(&mut self, bounds: &Aabb, _: ()) -> Option<()> {
        let corners = bounds.corners();
        if corners.iter().all(|&c| self.frame.height(c) <= 0.0) {
            return None;
        }
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for c in corners {
            let p = self.frame.cast(c);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        self.frame.overlaps(lo, hi).then_some(())
    }

    fn leaf(&mut self, triangles: &[u32], _: ()) {
        let all = self.scene.triangles();
        let materials = self.scene.materials();
        for &i in triangles {
            let t = &all[i as usize];
            let tau = match materials[t.material as usize].kind {
                MaterialKind::Opening => continue,
                // As a shadow ray weighs the pane (geometry/bvh.rs).
                MaterialKind::Glass {
                    normal_transmittance,
                } => Glazing::with_normal_transmittance(normal_transmittance)
                    .transmittance(self.frame.sun.dot(t.normal())),
                _ => 0.0,
            };
            let (poly, n) = clip_above(&t.vertices, |x| self.frame.height(x));
            if n == 0 {
                continue;
            }
            let mut vertices = [DVec2::ZERO; 4];
            for (slot, &x) in vertices.iter_mut().zip(&poly[..n]) {
                *slot = self.frame.cast(x);
            }
            let cast = Cast::new(vertices, n, tau);
            if self.frame.overlaps(cast.lo, cast.hi) {
                self.casts.push(cast);
            }
        }
    }
}

/// The part of the triangle `v` where `height` > 0 (Sutherland–Hodgman
/// against one plane): up to four vertices, and how many (none when less
/// than a triangle is left).
fn clip_above(v: &[DVec3; 3], height: impl Fn(DVec3) -> f64) -> ([DVec3; 4], usize) {
    let h = v.map(&height);
    let mut out = [DVec3::ZERO; 4];
    let mut n = 0;
    for i in 0..3 {
        let j = (i + 1) % 3;
        if h[i] > 0.0 {
            out[n] = v[i];
            n += 1;
        }
        if (h[i] > 0.0) != (h[j] > 0.0) {
            let s = h[i] / (h[i] - h[j]);
            out[n] = v[i] + (v[j] - v[i]) * s;
            n += 1;
        }
    }
    if n < 3 {
        n = 0;
    }
    (out, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_crosses_an_edge_where_the_two_meet() {
        let a = DVec2::new(0.0, 0.0);
        let run = DVec2::new(4.0, 0.0);
        let p = DVec2::new(1.0, -1.0);
        let e = DVec2::new(0.0, 2.0);
        let l = crossing(a, run, p, e).unwrap();
        assert!((l - 0.25).abs() < 1e-15);
        // Beyond the edge's end: no crossing.
        assert!(crossing(a, run, p + DVec2::Y * 1.5, e).is_none());
        // Parallel: none.
        assert!(crossing(a, run, p, DVec2::X).is_none());
    }

    /// A square at height `z` over 0.5..1.5 in x and y as two triangles,
    /// facing up (or down, `flip`).
    fn square(z: f64, flip: bool) -> [[DVec3; 3]; 2] {
        let c = |x: f64, y: f64| DVec3::new(x, y, z);
        let (a, b, d, e) = (c(0.5, 0.5), c(1.5, 0.5), c(1.5, 1.5), c(0.5, 1.5));
        if flip {
            [[a, d, b], [a, e, d]]
        } else {
            [[a, b, d], [a, d, e]]
        }
    }

    /// Behind glass the casts give what a shadow ray gives: one pane (two
    /// triangles), two panes, and one pane modelled with both faces (which
    /// the ray counts once).
    #[test]
    fn the_sun_behind_glass_from_the_casts_is_the_rays() {
        use crate::geometry::Material;
        let sun = DVec3::new(0.3, 0.2, 1.0).normalize();
        for panes in [
            vec![(1.0, false)],
            vec![(1.0, false), (1.2, false)],
            vec![(1.0, false), (1.0, true)],
        ] {
            let mut b = Scene::builder();
            let floor = b.material(Material::opaque("floor", 0.3));
            let glass = b.material(Material::glass("glass", 0.8));
            let cell = square(0.0, false).map(|t| t.map(|p| (p - DVec3::new(0.5, 0.5, 0.0)) * 2.0));
            for t in cell {
                b.triangle(t, floor);
            }
            for &(z, flip) in &panes {
                for t in square(z, flip) {
                    b.triangle(t, glass);
                }
            }
            let scene = b.build().unwrap();
            let sun_cell = SunCell {
                cell_side: 0,
                triangles: cell.to_vec(),
                normal: DVec3::Z,
                points_disagree: true,
            };
            let shadow = CellShadow::of(&scene, sun, &sun_cell).unwrap();
            let ray = surface_ray(&scene, DVec3::Z, sun);
            let mut behind = 0;
            for i in 0..20 {
                for j in 0..20 {
                    let p = DVec3::new(0.05 + 0.1 * i as f64, 0.05 + 0.1 * j as f64, 0.0);
                    let (cast, traced) = (shadow.sun_at(p, DVec3::Z, &ray), ray(p));
                    assert!(
                        (cast - traced).abs() < 1e-15,
                        "{panes:?} at {p}: {cast} vs {traced}"
                    );
                    behind += usize::from(traced < 1.0);
                }
            }
            assert!(behind > 50, "{panes:?}: {behind} points behind the glass");
        }
    }

    #[test]
    fn clipping_keeps_the_part_above() {
        let v = [
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
        ];
        let (p, n) = clip_above(&v, |x| x.z);
        assert_eq!(n, 4);
        assert!(p[..n].iter().all(|x| x.z >= 0.0));
        let (_, n) = clip_above(&v, |x| x.z - 2.0);
        assert_eq!(n, 0);
    }

    #[test]
    fn a_cast_contains_its_inside_only() {
        let cast = Cast::new(
            [
                DVec2::new(0.0, 0.0),
                DVec2::new(0.0, 1.0),
                DVec2::new(1.0, 0.0),
                DVec2::ZERO,
            ],
            3,
            0.0,
        );
        let near = 1e-9;
        assert_eq!(cast.place(DVec2::new(0.25, 0.25), near), Place::Inside);
        assert_eq!(cast.place(DVec2::new(0.75, 0.75), near), Place::Outside);
        assert_eq!(cast.place(DVec2::new(-0.1, 0.5), near), Place::Outside);
        assert_eq!(cast.place(DVec2::new(1e-17, 0.5), near), Place::Near);
        assert_eq!(cast.place(DVec2::new(-1e-17, 0.5), near), Place::Near);
    }
}
