//! Independent numerical reference for daylight illuminance through one planar opening.
//!
//! Written without looking at the engine's kernel; it shares no code with it.
//!
//! Method (see the per-function docs for details):
//! 1. Work in the plane of the opening `W` with an orthonormal basis `(u, v)`, `u × v = m`, where
//!    `m` is the unit normal of `W`'s plane pointing away from the point `P`.
//! 2. The part of `W` that can contribute is `W ∩ {n·(Q−P) ≥ 0}`, split into a sky part
//!    `(Q−P).z ≥ 0` and a ground part `(Q−P).z ≤ 0`. These are convex polygons, obtained exactly
//!    (to rounding) by Sutherland–Hodgman clipping of `W` against the two lines (rather than by
//!    boolean operations with big half-plane quadrilaterals, which would snap them).
//! 3. Each occluder is clipped in 3-D to `(X−P)·m ≥ ε` and to the cone from `P` over the convex
//!    base polygon of step 2 (planes through `P` and each base edge), then centrally projected
//!    from `P` onto `W`'s plane. Clipping against the cone *before* projecting keeps every
//!    projected vertex inside the base polygon, so the boolean operations only ever see
//!    window-sized coordinates (projecting first would send vertices near `P`'s plane out to
//!    ~1/ε and ruin `geo`'s integer snapping grid).
//! 4. Visible region = base minus the projected occluders (`geo` BooleanOps `difference`, one
//!    occluder at a time, so overlapping occluders never cancel under the even-odd rule).
//!    `geo` snaps to a grid of ~2e-9 of the region's size, which costs up to ~1e-8 of the
//!    opening's value; `Options::exact_regions` / [`illuminance_uniform_exact`] use an exact
//!    convex decomposition instead (also used to cross-check the `geo` path).
//! 5. Uniform luminance: the exact cosine-weighted solid angle of each ring (Lambert's formula).
//! 6. Non-uniform sky: triangulate (fan for convex pieces, earcut otherwise), then recursive 4-way
//!    subdivision of each triangle in `W`'s plane; a leaf's value is `L(centroid direction) ×
//!    exact Lambert value of the leaf`. A triangle is accepted once its 4 children's estimate
//!    differs from its own by at most its share (by cosine-weighted solid angle) of the
//!    tolerance. By default a triangle's estimate is the Richardson extrapolation
//!    `Q = S1 + (S1 − S0)/3` of the one-point values over it (S0) and its children (S1), which
//!    removes the rule's h² error and makes it 20-70× cheaper at 1e-6; `extrapolate: false` gives
//!    the plain scheme (estimate S1). L ≡ const is exact either way.
//!
//! [`brute`] is an independent brute-force quadrature (ray tests only), and the `self_check_*`
//! functions check everything against closed forms and it.
#![allow(dead_code, unused_imports)]

use geo::{BooleanOps, Coord, LineString, MultiPolygon, Polygon, TriangulateEarcut};
use glam::DVec3;

pub mod brute;
mod checks;
pub use brute::self_check_quadrature_rules;
pub use checks::*;

/// One opening: its outer face (planar convex polygon) and opaque occluders (planar convex
/// polygons: overhangs, fins, reveal faces, ...). Vertex order is free for both.
#[derive(Clone, Debug)]
pub struct Opening {
    pub polygon: Vec<DVec3>,
    pub occluders: Vec<Vec<DVec3>>,
}

/// Sky and ground parts of the illuminance (lux).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parts {
    pub sky_lux: f64,
    pub ground_lux: f64,
}

impl Parts {
    pub fn total(&self) -> f64 {
        self.sky_lux + self.ground_lux
    }

    /// Uniform sky and ground luminances over cosine-weighted solid angles (sky, ground).
    fn uniform((sky_sr, ground_sr): (f64, f64), sky_luminance: f64, ground_luminance: f64) -> Self {
        Parts {
            sky_lux: sky_luminance * sky_sr,
            ground_lux: ground_luminance * ground_sr,
        }
    }
}

/// Options of the adaptive sky integration.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Target accuracy of the sky part, relative to the total (sky + ground) or to 1e-3 of the
    /// unobstructed opening's value, whichever is larger (achieved: typically ~1e-8 at 1e-6).
    pub rel_tol: f64,
    /// Every base triangle is subdivided at least this many levels before a test may accept it.
    pub min_depth: u32,
    /// Hard cap on the subdivision depth; a triangle reaching it is accepted unconverged.
    pub max_depth: u32,
    /// A triangle may only be accepted once its angular size (largest chord between its vertex
    /// directions) is at most this: guards against accidental agreement on big triangles.
    pub max_accept_size: f64,
    /// Estimate each triangle by Richardson extrapolation of the one-point rule over it and its
    /// 4 children (Q = S1 + (S1 − S0)/3) instead of the plain one-point sum S1.
    pub extrapolate: bool,
    /// Build the visible regions by the exact convex decomposition instead of `geo`'s boolean
    /// operations (whose integer snapping costs ~1e-8 of the opening's value).
    pub exact_regions: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rel_tol: 1e-6,
            min_depth: 2,
            max_depth: 12,
            max_accept_size: 0.2,
            extrapolate: true,
            exact_regions: false,
        }
    }
}

/// Result of [`illuminance_detailed`]: the parts plus a convergence report.
#[derive(Clone, Copy, Debug)]
pub struct Report {
    pub parts: Parts,
    /// True when no triangle had to be accepted at the depth cap.
    pub converged: bool,
    /// Number of triangles accepted at the depth cap without meeting the tolerance.
    pub unconverged_triangles: usize,
    /// Number of accepted triangles (each is 4 leaves).
    pub accepted_triangles: usize,
    /// Deepest level reached.
    pub max_depth_reached: u32,
    /// Sum over accepted triangles of |children estimate − own estimate| (lux): an estimate of
    /// the error of the coarser estimates, so a generous bound on the returned value's error
    /// (which is ~1/3 of it in the plain mode and ~1/100 of it in the extrapolated mode).
    pub error_estimate: f64,
    /// Base triangles the sky region was split into.
    pub base_triangles: usize,
    /// Number of sky luminance evaluations.
    pub sky_evaluations: usize,
}

/// Illuminance (lux) at `p` with unit normal `n` through `opening`, sky luminance `sky(ω)`
/// (cd/m², unit world direction, Z up) above `p`'s horizontal plane and uniform ground luminance
/// below it. The sky part is integrated adaptively (relative accuracy ~1e-6 for smooth skies).
pub fn illuminance(
    p: DVec3,
    n: DVec3,
    opening: &Opening,
    sky: &dyn Fn(DVec3) -> f64,
    ground_luminance_cd_m2: f64,
) -> Parts {
    illuminance_detailed(
        p,
        n,
        opening,
        sky,
        ground_luminance_cd_m2,
        &Options::default(),
    )
    .parts
}

/// The uniform-sky case in closed form (no subdivision): luminance × exact cosine-weighted solid
/// angle of the visible sky and ground regions (configuration-factor style: E = πL·F).
pub fn illuminance_uniform(
    p: DVec3,
    n: DVec3,
    opening: &Opening,
    sky_luminance: f64,
    ground_luminance: f64,
) -> Parts {
    Parts::uniform(
        cosine_solid_angles(p, n, opening),
        sky_luminance,
        ground_luminance,
    )
}

/// Cosine-weighted solid angles (sr) of the visible sky and ground regions: the uniform case
/// with unit luminances.
pub fn cosine_solid_angles(p: DVec3, n: DVec3, opening: &Opening) -> (f64, f64) {
    solid_angles(p, n, opening, false)
}

/// Cosine-weighted solid angles (sky, ground), the regions from `geo` or, with `exact`, from the
/// exact convex decomposition.
fn solid_angles(p: DVec3, n: DVec3, opening: &Opening, exact: bool) -> (f64, f64) {
    let vis = visible_regions(p, n, opening, exact);
    (vis.region_omega(&vis.sky), vis.region_omega(&vis.ground))
}

/// [`illuminance`] with explicit options and a convergence report.
pub fn illuminance_detailed(
    p: DVec3,
    n: DVec3,
    opening: &Opening,
    sky: &dyn Fn(DVec3) -> f64,
    ground_luminance_cd_m2: f64,
    options: &Options,
) -> Report {
    let vis = visible_regions(p, n, opening, options.exact_regions);
    let ground_lux = ground_luminance_cd_m2 * vis.region_omega(&vis.ground);

    // Base triangles of the sky region, as directions relative to P (unnormalised) + units.
    let mut tris: Vec<Tri> = Vec::new();
    for poly in &vis.sky.0 {
        for t in triangulate(poly) {
            let r = [
                vis.frame.rel(t[0]),
                vis.frame.rel(t[1]),
                vis.frame.rel(t[2]),
            ];
            let a = [r[0].normalize(), r[1].normalize(), r[2].normalize()];
            let n = vis.frame.n;
            let e = [
                edge_term(a[0], a[1], n),
                edge_term(a[1], a[2], n),
                edge_term(a[2], a[0], n),
            ];
            let omega = 0.5 * (e[0] + e[1] + e[2]);
            if omega > 0.0 {
                let l = sky(centroid_dir(r[0], r[1], r[2]));
                let noise = l.abs() * (e[0].abs() + e[1].abs() + e[2].abs());
                tris.push(Tri {
                    r,
                    a,
                    omega,
                    value: l * omega,
                    noise,
                });
            }
        }
    }
    let omega_total: f64 = tris.iter().map(|t| t.omega).sum();
    let mut integ = Integrator {
        sky,
        n: vis.frame.n,
        tol_per_omega: 0.0,
        tol_abs: 0.0,
        min_depth: options.min_depth.max(1),
        max_depth: options.max_depth.max(2),
        max_accept_size: options.max_accept_size,
        unconverged: 0,
        accepted: 0,
        max_depth_reached: 0,
        error_estimate: 0.0,
        evaluations: tris.len(),
    };
    // First estimates (and, for the extrapolated mode, the first level of children).
    let children: Vec<[Tri; 4]> = if options.extrapolate {
        tris.iter().map(|t| integ.split(t)).collect()
    } else {
        Vec::new()
    };
    let first: Vec<f64> = if options.extrapolate {
        tris.iter()
            .zip(&children)
            .map(|(t, ch)| richardson(t, ch))
            .collect()
    } else {
        tris.iter().map(|t| t.value).collect()
    };
    let estimate: f64 = first.iter().sum();
    if omega_total > 0.0 {
        // The accuracy target is relative to the total (sky + ground), but never finer than
        // 1e-3 of what the unobstructed opening would give at the visible sky's mean luminance,
        // so that a negligible sky sliver (say, left over by an occluder) can't demand an absurd
        // absolute accuracy.
        let mean_l = estimate.abs() / omega_total;
        let scale = (estimate.abs() + ground_lux.abs())
            .max(1e-3 * mean_l * (vis.unobstructed.0 + vis.unobstructed.1));
        let tol_total = options.rel_tol * scale;
        integ.tol_per_omega = tol_total / omega_total;
        // A small absolute floor: slivers whose whole value is below it are accepted at once,
        // and it is added to every share (≤ 1e-3 of the tolerance per 16 base triangles).
        integ.tol_abs = tol_total * 1e-3 / (16.0 * tris.len() as f64);
    }
    let mut sky_lux = 0.0;
    for (i, t) in tris.iter().enumerate() {
        sky_lux += if options.extrapolate {
            integ.extrapolated(t, first[i], &children[i], 0)
        } else {
            integ.plain(t, 0)
        };
    }
    Report {
        parts: Parts {
            sky_lux,
            ground_lux,
        },
        converged: integ.unconverged == 0,
        unconverged_triangles: integ.unconverged,
        accepted_triangles: integ.accepted,
        max_depth_reached: integ.max_depth_reached,
        error_estimate: integ.error_estimate,
        base_triangles: tris.len(),
        sky_evaluations: integ.evaluations,
    }
}

// ---------------------------------------------------------------------------------------------
// Geometry in the plane of the opening.
// ---------------------------------------------------------------------------------------------

/// Frame of the opening's plane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    pub p: DVec3,
    /// Unit normal of the receiving surface at `p`.
    pub n: DVec3,
    /// Unit normal of the opening's plane, pointing away from `p`.
    pub m: DVec3,
    pub u: DVec3,
    pub v: DVec3,
    /// Origin of the 2-D coordinates (the opening's first vertex) minus `p`.
    pub o_rel: DVec3,
    /// Distance from `p` to the opening's plane (> 0).
    pub d: f64,
    /// Geometric scale (largest distance from `p` to a vertex of the opening).
    pub scale: f64,
}

impl Frame {
    fn new(p: DVec3, n: DVec3, w: &[DVec3]) -> Frame {
        assert!(
            w.len() >= 3,
            "reference: opening polygon needs at least 3 vertices"
        );
        let nrm = newell_normal(w);
        assert!(nrm.length() > 0.0, "reference: degenerate opening polygon");
        let mut m = nrm.normalize();
        let o = w[0];
        let mut d = (o - p).dot(m);
        if d < 0.0 {
            m = -m;
            d = -d;
        }
        let scale = w.iter().map(|x| (*x - p).length()).fold(0.0, f64::max);
        assert!(
            d > 1e-12 * scale,
            "reference: the point must be strictly on one side of the opening's plane (d = {d})"
        );
        // u along the longest chord from the first vertex, projected into the plane.
        let far = w
            .iter()
            .copied()
            .max_by(|a, b| (*a - o).length().total_cmp(&(*b - o).length()))
            .unwrap();
        let chord = far - o;
        let u = (chord - m * chord.dot(m)).normalize();
        let v = m.cross(u);
        Frame {
            p,
            n: n.normalize(),
            m,
            u,
            v,
            o_rel: o - p,
            d,
            scale,
        }
    }

    /// 2-D point -> 3-D vector from `p` to it.
    #[inline]
    pub fn rel(&self, q: [f64; 2]) -> DVec3 {
        self.o_rel + self.u * q[0] + self.v * q[1]
    }

    /// 3-D point (in the plane) -> 2-D coordinates.
    #[inline]
    fn to2(&self, x: DVec3) -> [f64; 2] {
        let r = x - self.p - self.o_rel;
        [r.dot(self.u), r.dot(self.v)]
    }

    /// Central projection from `p` onto the plane of a vector `r = X − p` with `r·m > 0`.
    #[inline]
    fn project(&self, r: DVec3) -> [f64; 2] {
        let s = self.d / r.dot(self.m);
        let q = r * s - self.o_rel;
        [q.dot(self.u), q.dot(self.v)]
    }

    /// Affine function on the plane: `q ↦ k·rel(q)` as (constant, du, dv).
    #[inline]
    fn affine(&self, k: DVec3) -> [f64; 3] {
        [k.dot(self.o_rel), k.dot(self.u), k.dot(self.v)]
    }

    /// Lambert's cosine-weighted solid angle of a ring (last point may repeat the first; any
    /// orientation: the sign follows it, positive for counter-clockwise in (u, v)).
    fn ring_omega(&self, ring: &[[f64; 2]]) -> f64 {
        let mut pts: &[[f64; 2]] = ring;
        if pts.len() >= 2 && pts[0] == pts[pts.len() - 1] {
            pts = &pts[..pts.len() - 1];
        }
        if pts.len() < 3 {
            return 0.0;
        }
        let dirs: Vec<DVec3> = pts.iter().map(|q| self.rel(*q).normalize()).collect();
        let k = dirs.len();
        let mut s = 0.0;
        for i in 0..k {
            s += edge_term(dirs[i], dirs[(i + 1) % k], self.n);
        }
        0.5 * s
    }
}

/// The visible sky and ground regions in the opening's plane.
pub(crate) struct Visible {
    pub frame: Frame,
    pub sky: MultiPolygon<f64>,
    pub ground: MultiPolygon<f64>,
    /// Cosine-weighted solid angle of the opening without occluders (sky and ground parts).
    pub unobstructed: (f64, f64),
}

impl Visible {
    /// Exact cosine-weighted solid angle of a region (exteriors minus holes).
    pub fn region_omega(&self, mp: &MultiPolygon<f64>) -> f64 {
        let mut total = 0.0;
        for poly in &mp.0 {
            let ext = ring_pts(poly.exterior());
            total += signed_area(&ext).signum() * self.frame.ring_omega(&ext);
            for hole in poly.interiors() {
                let h = ring_pts(hole);
                total -= signed_area(&h).signum() * self.frame.ring_omega(&h);
            }
        }
        total
    }
}

/// Computes the visible sky and ground regions of `opening` seen from `p` (normal `n`), with
/// `geo`'s boolean operations (`exact == false`, the design) or the exact convex decomposition.
pub(crate) fn visible_regions(p: DVec3, n: DVec3, opening: &Opening, exact: bool) -> Visible {
    assert_planar_convex(&opening.polygon, "opening polygon");
    for (i, o) in opening.occluders.iter().enumerate() {
        if o.len() >= 3 {
            assert_planar_convex(o, &format!("occluder {i}"));
        }
    }
    let (frame, sky_base, ground_base) = bases(p, n, opening);
    let region = |base: &[[f64; 2]]| {
        if exact {
            MultiPolygon(
                subtract_occluders_exact(&frame, base, &opening.occluders)
                    .iter()
                    .map(|pc| to_geo(pc))
                    .collect(),
            )
        } else {
            subtract_occluders(&frame, base, &opening.occluders)
        }
    };
    let sky = region(&sky_base);
    let ground = region(&ground_base);
    let unobstructed = (frame.ring_omega(&sky_base), frame.ring_omega(&ground_base));
    Visible {
        frame,
        sky,
        ground,
        unobstructed,
    }
}

/// The occluders clipped to `(X−P)·m ≥ ε` and to the cone from P over the convex base, then
/// projected from P into the opening's plane (convex, counter-clockwise, inside the base up to
/// rounding). Degenerate (edge-on) projections are dropped.
fn project_occluders(
    frame: &Frame,
    base: &[[f64; 2]],
    occluders: &[Vec<DVec3>],
) -> Vec<Vec<[f64; 2]>> {
    let base_area = signed_area(base);
    // Cone planes through P and each base edge (inward normals).
    let rel: Vec<DVec3> = base.iter().map(|q| frame.rel(*q)).collect();
    let c2 = centroid2(base);
    let c_rel = frame.rel(c2);
    let mut planes: Vec<DVec3> = Vec::with_capacity(rel.len());
    for i in 0..rel.len() {
        let a = rel[i];
        let b = rel[(i + 1) % rel.len()];
        let mut k = a.cross(b);
        let len = k.length();
        if len <= 1e-15 * a.length() * b.length() {
            continue;
        }
        k /= len;
        if k.dot(c_rel) < 0.0 {
            k = -k;
        }
        planes.push(k);
    }
    let eps = 1e-12 * frame.scale;
    let mut projected: Vec<Vec<[f64; 2]>> = Vec::new();
    for occ in occluders {
        if occ.len() < 3 {
            continue;
        }
        let mut poly: Vec<DVec3> = occ.iter().map(|x| *x - frame.p).collect();
        poly = clip3(&poly, frame.m, -eps);
        for k in &planes {
            if poly.len() < 3 {
                break;
            }
            poly = clip3(&poly, *k, 0.0);
        }
        if poly.len() < 3 {
            continue;
        }
        let mut q: Vec<[f64; 2]> = poly.iter().map(|r| frame.project(*r)).collect();
        let a = signed_area(&q);
        if a.abs() <= 1e-14 * base_area {
            continue;
        }
        if a < 0.0 {
            q.reverse();
        }
        projected.push(q);
    }
    projected
}

/// The frame and the convex base polygons (2-D, counter-clockwise): the opening cut to the
/// front of the surface (n·(Q−P) ≥ 0), then to above / below P's horizontal plane.
fn bases(p: DVec3, n: DVec3, opening: &Opening) -> (Frame, Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let frame = Frame::new(p, n, &opening.polygon);
    let mut w2: Vec<[f64; 2]> = opening.polygon.iter().map(|x| frame.to2(*x)).collect();
    if signed_area(&w2) < 0.0 {
        w2.reverse();
    }
    let front = clip2(&w2, frame.affine(frame.n));
    let sky_base = clip2(&front, frame.affine(DVec3::Z));
    let ground_base = clip2(&front, frame.affine(-DVec3::Z));
    (frame, sky_base, ground_base)
}

/// Base convex polygon (2-D, counter-clockwise) minus the projections of the occluders.
fn subtract_occluders(
    frame: &Frame,
    base: &[[f64; 2]],
    occluders: &[Vec<DVec3>],
) -> MultiPolygon<f64> {
    let base_area = signed_area(base);
    if base.len() < 3 || base_area <= 1e-15 * frame.scale * frame.scale {
        return MultiPolygon(vec![]);
    }
    let projected = project_occluders(frame, base, occluders);
    let mut region = MultiPolygon(vec![to_geo(base)]);
    if projected.is_empty() {
        return region;
    }
    for q in &projected {
        region = region.difference(&to_geo(q));
        if region.0.is_empty() {
            break;
        }
    }
    // Drop numerically empty pieces (snapping slivers).
    region.0.retain(|poly| {
        let a = signed_area(&ring_pts(poly.exterior())).abs();
        poly.exterior().0.len() >= 4 && a > 1e-14 * base_area
    });
    region
}

/// Exact counterpart of [`subtract_occluders`] without `geo` (used to cross-check it): the
/// visible region as disjoint convex pieces, from the convex-difference decomposition
/// `piece − O = ∪_k piece ∩ in_1 ∩ … ∩ in_{k−1} ∩ out_k` over the edges k of each projected
/// occluder O, all by Sutherland–Hodgman clipping in double precision (no integer snapping).
fn subtract_occluders_exact(
    frame: &Frame,
    base: &[[f64; 2]],
    occluders: &[Vec<DVec3>],
) -> Vec<Vec<[f64; 2]>> {
    let base_area = signed_area(base);
    if base.len() < 3 || base_area <= 1e-15 * frame.scale * frame.scale {
        return vec![];
    }
    // Pieces below 1e-13 of the base (rounding slivers along shared edges) are dropped.
    let tiny = 1e-13 * base_area;
    let mut pieces = vec![base.to_vec()];
    for q in project_occluders(frame, base, occluders) {
        let (qmin, qmax) = bbox2(&q);
        let mut next = Vec::with_capacity(pieces.len() + 4);
        for piece in pieces {
            let (pmin, pmax) = bbox2(&piece);
            if pmin[0] >= qmax[0] || pmin[1] >= qmax[1] || qmin[0] >= pmax[0] || qmin[1] >= pmax[1]
            {
                next.push(piece);
                continue;
            }
            let mut rest = piece;
            for k in 0..q.len() {
                let (a, b) = (q[k], q[(k + 1) % q.len()]);
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                if dx == 0.0 && dy == 0.0 {
                    continue;
                }
                // Left of a→b (inside a counter-clockwise polygon): f ≥ 0.
                let f = [dy * a[0] - dx * a[1], -dy, dx];
                let out = clip2(&rest, [-f[0], -f[1], -f[2]]);
                if out.len() >= 3 && signed_area(&out) > tiny {
                    next.push(out);
                }
                rest = clip2(&rest, f);
                if rest.len() < 3 || signed_area(&rest) <= tiny {
                    break;
                }
            }
        }
        pieces = next;
    }
    pieces
}

/// Cosine-weighted solid angles (sky, ground) from the exact convex decomposition (no `geo`);
/// agrees with [`cosine_solid_angles`] up to `geo`'s snapping (~1e-8 of the opening's value).
pub fn cosine_solid_angles_exact(p: DVec3, n: DVec3, opening: &Opening) -> (f64, f64) {
    solid_angles(p, n, opening, true)
}

/// [`illuminance_uniform`] with the exact convex decomposition instead of `geo` (no snapping:
/// accurate to ~1e-12 even when almost everything is occluded).
pub fn illuminance_uniform_exact(
    p: DVec3,
    n: DVec3,
    opening: &Opening,
    sky_luminance: f64,
    ground_luminance: f64,
) -> Parts {
    Parts::uniform(
        cosine_solid_angles_exact(p, n, opening),
        sky_luminance,
        ground_luminance,
    )
}

fn bbox2(p: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for q in p {
        for i in 0..2 {
            lo[i] = lo[i].min(q[i]);
            hi[i] = hi[i].max(q[i]);
        }
    }
    (lo, hi)
}

/// Triangles (2-D, counter-clockwise) covering a polygon with holes.
fn triangulate(poly: &Polygon<f64>) -> Vec<[[f64; 2]; 3]> {
    let mut out = Vec::new();
    let mut ext = ring_pts(poly.exterior());
    if ext.len() >= 2 && ext[0] == ext[ext.len() - 1] {
        ext.pop();
    }
    if ext.len() < 3 {
        return out;
    }
    if poly.interiors().is_empty() && is_convex(&ext) {
        if signed_area(&ext) < 0.0 {
            ext.reverse();
        }
        for i in 1..ext.len() - 1 {
            let t = [ext[0], ext[i], ext[i + 1]];
            if cross2(t[0], t[1], t[2]) > 0.0 {
                out.push(t);
            }
        }
        return out;
    }
    for t in poly.earcut_triangles_iter() {
        let (v1, v2, v3) = (t.v1(), t.v2(), t.v3());
        let mut a = [v1.x, v1.y];
        let b = [v2.x, v2.y];
        let mut c = [v3.x, v3.y];
        let s = cross2(a, b, c);
        if s == 0.0 {
            continue;
        }
        if s < 0.0 {
            std::mem::swap(&mut a, &mut c);
        }
        out.push([a, b, c]);
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Adaptive integration over spherical triangles.
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy)]
struct Tri {
    /// Vectors from P to the vertices (planar triangle in the opening's plane).
    r: [DVec3; 3],
    /// Their unit directions.
    a: [DVec3; 3],
    /// Exact cosine-weighted solid angle.
    omega: f64,
    /// Its one-point estimate: L(centroid) × omega.
    value: f64,
    /// Rounding scale of `value`: |L| × Σ|edge terms| of its boundary (`omega`'s rounding
    /// error is a few ulps of the edge terms, which for a sliver exceed `omega` itself).
    noise: f64,
}

struct Integrator<'a> {
    sky: &'a dyn Fn(DVec3) -> f64,
    n: DVec3,
    tol_per_omega: f64,
    tol_abs: f64,
    min_depth: u32,
    max_depth: u32,
    max_accept_size: f64,
    unconverged: usize,
    accepted: usize,
    max_depth_reached: u32,
    error_estimate: f64,
    evaluations: usize,
}

impl Integrator<'_> {
    /// The 4 children (midpoints of the planar edges), each with its exact Lambert value and
    /// its one-point estimate. The 9 distinct edge terms are computed once.
    fn split(&mut self, t: &Tri) -> [Tri; 4] {
        let n = self.n;
        let [r0, r1, r2] = t.r;
        let [a0, a1, a2] = t.a;
        let r01 = (r0 + r1) * 0.5;
        let r12 = (r1 + r2) * 0.5;
        let r20 = (r2 + r0) * 0.5;
        let a01 = r01.normalize();
        let a12 = r12.normalize();
        let a20 = r20.normalize();
        // Outer half edges and the three inner edges (each shared by the middle child and
        // one corner child, with opposite orientation).
        let e0_01 = edge_term(a0, a01, n);
        let e01_1 = edge_term(a01, a1, n);
        let e1_12 = edge_term(a1, a12, n);
        let e12_2 = edge_term(a12, a2, n);
        let e2_20 = edge_term(a2, a20, n);
        let e20_0 = edge_term(a20, a0, n);
        let i01_12 = edge_term(a01, a12, n);
        let i12_20 = edge_term(a12, a20, n);
        let i20_01 = edge_term(a20, a01, n);
        let om = [
            0.5 * (e0_01 - i20_01 + e20_0),   // (0, 01, 20)
            0.5 * (e01_1 + e1_12 - i01_12),   // (01, 1, 12)
            0.5 * (e12_2 + e2_20 - i12_20),   // (12, 2, 20)
            0.5 * (i01_12 + i12_20 + i20_01), // (01, 12, 20)
        ];
        let rs = [
            [r0, r01, r20],
            [r01, r1, r12],
            [r12, r2, r20],
            [r01, r12, r20],
        ];
        let us = [
            [a0, a01, a20],
            [a01, a1, a12],
            [a12, a2, a20],
            [a01, a12, a20],
        ];
        let inner = i01_12.abs() + i12_20.abs() + i20_01.abs();
        let abs_e = [
            e0_01.abs() + i20_01.abs() + e20_0.abs(),
            e01_1.abs() + e1_12.abs() + i01_12.abs(),
            e12_2.abs() + e2_20.abs() + i12_20.abs(),
            inner,
        ];
        self.evaluations += 4;
        std::array::from_fn(|k| {
            let c = rs[k];
            let l = (self.sky)(centroid_dir(c[0], c[1], c[2]));
            Tri {
                r: c,
                a: us[k],
                omega: om[k],
                value: l * om[k],
                noise: l.abs() * abs_e[k],
            }
        })
    }

    /// Acceptance test shared by both modes.
    fn accept(&mut self, t: &Tri, diff: f64, noise: f64, depth: u32) -> bool {
        self.max_depth_reached = self.max_depth_reached.max(depth);
        let omega = t.omega;
        let [a0, a1, a2] = t.a;
        let size = (a0 - a1)
            .length()
            .max((a1 - a2).length())
            .max((a2 - a0).length());
        // NOISE_ULPS × noise: differences below the rounding level of the Lambert values can't
        // be resolved by refining (slivers); for ordinary triangles this floor is ~1e-10 of
        // their value even at the depth cap.
        if depth >= self.min_depth
            && size <= self.max_accept_size
            && diff <= self.tol_per_omega * omega + self.tol_abs + NOISE_ULPS * f64::EPSILON * noise
        {
            self.accepted += 1;
            self.error_estimate += diff;
            return true;
        }
        if depth >= self.max_depth {
            self.accepted += 1;
            self.unconverged += 1;
            self.error_estimate += diff;
            return true;
        }
        false
    }

    /// A triangle whose whole contribution is below the absolute floor (a sliver) is accepted
    /// as it is: refining it can't matter.
    fn negligible(&mut self, a: f64, b: f64, depth: u32) -> bool {
        if a.abs().max(b.abs()) <= self.tol_abs {
            self.max_depth_reached = self.max_depth_reached.max(depth);
            self.accepted += 1;
            self.error_estimate += (a - b).abs();
            return true;
        }
        false
    }

    /// Plain mode: estimate = sum of one-point leaf values; `t` is at `depth`.
    fn plain(&mut self, t: &Tri, depth: u32) -> f64 {
        let ch = self.split(t);
        let s1: f64 = ch.iter().map(|c| c.value).sum();
        let noise = t.noise + ch.iter().map(|c| c.noise).sum::<f64>();
        if self.negligible(s1, t.value, depth + 1)
            || self.accept(t, (s1 - t.value).abs(), noise, depth + 1)
        {
            return s1;
        }
        ch.iter().map(|c| self.plain(c, depth + 1)).sum()
    }

    /// Extrapolated mode: a triangle's estimate is Q = S1 + (S1 − S0)/3 from its own one-point
    /// value S0 and its children's S1 (Richardson on the h² error of the centroid rule; exact
    /// wherever the one-point rule is, e.g. constant L). `q` and `ch` are `t`'s Q and children.
    fn extrapolated(&mut self, t: &Tri, q: f64, ch: &[Tri; 4], depth: u32) -> f64 {
        let grand: [[Tri; 4]; 4] = std::array::from_fn(|k| self.split(&ch[k]));
        let qs: [f64; 4] = std::array::from_fn(|k| richardson(&ch[k], &grand[k]));
        let q1: f64 = qs.iter().sum();
        let noise = t.noise
            + ch.iter().map(|c| c.noise).sum::<f64>()
            + grand.iter().flatten().map(|g| g.noise).sum::<f64>();
        // Richardson is only trusted in the asymptotic regime: the one-point rule's correction
        // must shrink by about 4 from this level to the next (ratio in [2, 8]), unless it is
        // already within the tolerance (then the plain sum is accurate anyway).
        let d0 = ch.iter().map(|c| c.value).sum::<f64>() - t.value;
        let d1: f64 = (0..4)
            .map(|k| grand[k].iter().map(|g| g.value).sum::<f64>() - ch[k].value)
            .sum();
        let share = self.tol_per_omega * t.omega + self.tol_abs + NOISE_ULPS * f64::EPSILON * noise;
        let asymptotic = d0.abs() <= share || (d0 * d1 > 0.0 && (2.0..=8.0).contains(&(d0 / d1)));
        if self.negligible(q1, q, depth + 2)
            || ((asymptotic || depth + 2 >= self.max_depth)
                && self.accept(t, (q1 - q).abs(), noise, depth + 2))
        {
            return q1;
        }
        (0..4)
            .map(|k| self.extrapolated(&ch[k], qs[k], &grand[k], depth + 1))
            .sum()
    }
}

/// Multiple of the rounding scale below which a difference is treated as noise.
const NOISE_ULPS: f64 = 64.0;

#[inline]
fn richardson(t: &Tri, ch: &[Tri; 4]) -> f64 {
    let s1: f64 = ch.iter().map(|c| c.value).sum();
    s1 + (s1 - t.value) / 3.0
}

// ---------------------------------------------------------------------------------------------
// Small helpers.
// ---------------------------------------------------------------------------------------------

/// One edge's term of Lambert's formula: θ · n·(a × b)/|a × b| for unit directions a, b.
#[inline]
fn edge_term(a: DVec3, b: DVec3, n: DVec3) -> f64 {
    let c = a.cross(b);
    let s = c.length();
    if s == 0.0 {
        return 0.0;
    }
    let theta = s.atan2(a.dot(b));
    theta * n.dot(c) / s
}

#[inline]
fn centroid_dir(a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    (a + b + c).normalize()
}

/// Newell's normal (2 × area × unit normal, following the vertex order).
pub(crate) fn newell_normal(w: &[DVec3]) -> DVec3 {
    let c = w.iter().copied().sum::<DVec3>() / w.len() as f64;
    let mut s = DVec3::ZERO;
    for i in 0..w.len() {
        s += (w[i] - c).cross(w[(i + 1) % w.len()] - c);
    }
    s
}

/// Panics unless the polygon is planar and convex (to 1e-9 of its size; collinear vertices and
/// either orientation allowed). Catches malformed test input, which the method would silently
/// misinterpret.
pub(crate) fn assert_planar_convex(w: &[DVec3], what: &str) {
    assert!(w.len() >= 3, "reference: {what} needs at least 3 vertices");
    let nrm = newell_normal(w);
    let c = w.iter().copied().sum::<DVec3>() / w.len() as f64;
    let size = w.iter().map(|x| (*x - c).length()).fold(0.0, f64::max);
    assert!(
        nrm.length() > 1e-18 * size * size,
        "reference: {what} is degenerate: {w:?}"
    );
    let un = nrm.normalize();
    for x in w {
        let off = (*x - c).dot(un).abs();
        assert!(
            off <= 1e-9 * size,
            "reference: {what} is not planar (vertex {x} is {off:e} off its plane)"
        );
    }
    let k = w.len();
    for i in 0..k {
        let e1 = w[(i + 1) % k] - w[i];
        let e2 = w[(i + 2) % k] - w[(i + 1) % k];
        let turn = e1.cross(e2).dot(un);
        assert!(
            turn >= -1e-9 * size * size,
            "reference: {what} is not convex at vertex {}",
            (i + 1) % k
        );
    }
}

/// Sutherland–Hodgman clip of a 2-D polygon to {q : f0 + f1 x + f2 y ≥ 0}.
fn clip2(poly: &[[f64; 2]], f: [f64; 3]) -> Vec<[f64; 2]> {
    let val = |q: &[f64; 2]| f[0] + f[1] * q[0] + f[2] * q[1];
    clip_generic(poly, val, |a, b, t| {
        [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
    })
}

/// Sutherland–Hodgman clip of a 3-D polygon to {r : k·r + c ≥ 0}.
fn clip3(poly: &[DVec3], k: DVec3, c: f64) -> Vec<DVec3> {
    clip_generic(poly, |r| k.dot(*r) + c, |a, b, t| *a + (*b - *a) * t)
}

fn clip_generic<T: Copy>(
    poly: &[T],
    f: impl Fn(&T) -> f64,
    lerp: impl Fn(&T, &T, f64) -> T,
) -> Vec<T> {
    let k = poly.len();
    let mut out = Vec::with_capacity(k + 2);
    if k == 0 {
        return out;
    }
    let vals: Vec<f64> = poly.iter().map(&f).collect();
    for i in 0..k {
        let j = (i + 1) % k;
        let (fi, fj) = (vals[i], vals[j]);
        if fi >= 0.0 {
            out.push(poly[i]);
        }
        if (fi > 0.0 && fj < 0.0) || (fi < 0.0 && fj > 0.0) {
            // Interpolate from the endpoint nearer the line: no cancellation when one endpoint
            // is (almost) on it, e.g. an occluder vertex at P clipped at ε.
            if fi.abs() <= fj.abs() {
                out.push(lerp(&poly[i], &poly[j], fi / (fi - fj)));
            } else {
                out.push(lerp(&poly[j], &poly[i], fj / (fj - fi)));
            }
        }
    }
    out
}

fn signed_area(p: &[[f64; 2]]) -> f64 {
    let k = p.len();
    if k < 3 {
        return 0.0;
    }
    let o = p[0];
    let mut s = 0.0;
    for i in 1..k - 1 {
        s += cross2(o, p[i], p[i + 1]);
    }
    0.5 * s
}

#[inline]
fn cross2(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn centroid2(p: &[[f64; 2]]) -> [f64; 2] {
    let k = p.len() as f64;
    let sx: f64 = p.iter().map(|q| q[0]).sum();
    let sy: f64 = p.iter().map(|q| q[1]).sum();
    [sx / k, sy / k]
}

fn is_convex(p: &[[f64; 2]]) -> bool {
    let k = p.len();
    let (mut pos, mut neg) = (false, false);
    for i in 0..k {
        let c = cross2(p[i], p[(i + 1) % k], p[(i + 2) % k]);
        if c > 0.0 {
            pos = true;
        } else if c < 0.0 {
            neg = true;
        }
    }
    !(pos && neg)
}

fn to_geo(p: &[[f64; 2]]) -> Polygon<f64> {
    let coords: Vec<Coord<f64>> = p.iter().map(|q| Coord { x: q[0], y: q[1] }).collect();
    Polygon::new(LineString::from(coords), vec![])
}

fn ring_pts(ls: &LineString<f64>) -> Vec<[f64; 2]> {
    ls.0.iter().map(|c| [c.x, c.y]).collect()
}
