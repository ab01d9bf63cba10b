//! The band-source kernel (design §1): illuminance at a point from the sky,
//! the ground and the surfaces it sees, by sample planes.
//!
//! At a point P with normal N the hemisphere is swept by sample planes of
//! tilt δ ∈ [0, π] about a horizontal axis X of the surface ([`frame`]). Each
//! plane cuts the scene's triangles into segments; the nearest segment along
//! each direction α of the sample line is what P sees there ([`plane`]). The
//! density `G(δ) = ∫ L sin²α dα` over the line is integrated with the sky's
//! luminance, the ground's or a surface's ([`integrate`]), and
//! `E = ∫ G(δ) sin δ dδ` band by band.
//!
//! Beyond the paper:
//! * bands are split exactly where the line crosses the horizon (δ_h = π − β)
//!   and at the plane through the sun, so G is smooth inside each region;
//! * a band is bisected while the planes at its edges and centre see
//!   different things (a different sequence of triangle edges bounding the
//!   open parts of the line), or while the BVH reports geometry that lies
//!   wholly between two planes, down to [`BandSettings::max_depth`];
//! * the planes are found by one BVH traversal per refinement level that
//!   serves every plane of that level: a node's box covers a range of tilts
//!   (the paper's "existing range of each object", step 3), and only the
//!   planes inside that range descend into it.
//!
//! Settings (optional; the defaults need no tuning):
//! ```toml
//! [settings]
//! bands = 32              # base bands over [0, π]
//! refinement_depth = 8    # bisections where the scene changes
//! ```

pub mod frame;
pub mod integrate;
pub mod occlusion;
pub mod plane;

use std::sync::OnceLock;

use glam::DVec3;

use crate::geometry::glazing::Glazing;
use crate::geometry::{MaterialKind, Node};
use crate::Scene;
use frame::Frame;
use integrate::{band_weights, sin2_integral, GaussRule, LineIntegrator, GL_ORDER_ALPHA};
use occlusion::{segment_min_distance, Coverage};
use plane::{
    alpha_of_pseudo, cut_triangle, pseudo_alpha, resolve, signature_triangle, ResolveScratch, Run,
    Seen, Segment, PSEUDO_ALPHA_MAX, PSEUDO_ALPHA_MIN,
};

/// Offset along the normal for rays leaving a surface point (metres).
pub const SURFACE_OFFSET_M: f64 = 1e-6;
/// Triangles whose vertices all lie within this distance of the receiving
/// plane (or behind it) cannot be seen from it (metres).
const COPLANAR_EPS_M: f64 = 1e-9;
/// Geometry lying wholly between two neighbouring planes forces a bisection
/// when its tilt range is at least this fraction of the gap.
const GAP_FEATURE_FRACTION: f64 = 1.0 / 16.0;
/// A band whose planes see different things is bisected while its estimated
/// quadrature error exceeds this fraction of the illuminance scale (sky plus
/// ground light on a horizontal plane), pro rata to the band's share of the
/// hemisphere: the estimated total error stays below 1e-5 of that scale,
/// 0.001 percentage points of daylight factor.
pub const REFINE_TOLERANCE: f64 = 1e-5;

/// A band whose planes all see the same edges is still bisected while the
/// middle plane departs from the chord of its neighbours by more than this
/// fraction of the illuminance scale (G is then far from quadratic, as where
/// a tall wall's visible width shrinks towards its top). A smooth sky departs
/// by ~4e-4 over a base band, so this does not refine open sky.
const CURVATURE_TOLERANCE: f64 = 1e-3;
/// Vertex tilts closer than this to a band edge, or to each other, count as
/// one (radians).
const KINK_MERGE_RAD: f64 = 1e-7;
/// Distance from a vertex tilt at which each side of it is evaluated
/// (radians); the sliver between is left out, an error below 1e-8 of the
/// band's share.
const KINK_OFFSET_RAD: f64 = 1e-9;

/// Pieces an opaque segment is cut into for the occlusion coverage.
const COVERAGE_PIECES: usize = 4;
/// Scenes smaller than this are not occlusion-culled: every plane sees most
/// of their triangles, and the bookkeeping would cost more than it saves.
const OCCLUSION_MIN_TRIANGLES: usize = 64;

/// Band layout and refinement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandSettings {
    /// Base bands over δ ∈ [0, π] (divided among the sky and ground regions).
    pub base_bands: u32,
    /// Most bisections of a base band.
    pub max_depth: u32,
    /// Skip geometry hidden behind nearer surfaces on each sample line (an
    /// optimisation only: results are the same with it off).
    pub occlusion_culling: bool,
    /// Estimated quadrature error allowed per band where its planes see
    /// different edges, as a fraction of the illuminance scale pro rata to
    /// the band's share of the hemisphere ([`REFINE_TOLERANCE`] by default;
    /// looser for uses that need less, such as form factors and images).
    pub tolerance: f64,
}

/// Default base band count: with bisection this meets the 1 % / 0.02 pp
/// accuracy target of the CIE 171 cases (see the tests and the closing notes).
pub const DEFAULT_BASE_BANDS: u32 = 32;
/// Default refinement depth.
pub const DEFAULT_MAX_DEPTH: u32 = 8;

impl Default for BandSettings {
    fn default() -> Self {
        Self {
            base_bands: DEFAULT_BASE_BANDS,
            max_depth: DEFAULT_MAX_DEPTH,
            occlusion_culling: true,
            tolerance: REFINE_TOLERANCE,
        }
    }
}

/// Diffuse illuminance at a point, by where it comes from (lux).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DiffuseParts {
    pub sky_lux: f64,
    pub ground_lux: f64,
    pub surface_lux: f64,
    /// Sample planes evaluated (a cost measure).
    pub planes: u32,
}

/// Luminance of the scene's surfaces as seen from outside (for interreflection).
pub trait SurfaceLuminance: Sync + Send {
    /// Luminance (cd/m²) of triangle `triangle` at world point `point`, on the
    /// side facing direction `-towards_viewer`.
    fn luminance_cd_m2(&self, triangle: u32, point: DVec3, towards_viewer: DVec3) -> f64;
}

/// Gauss–Legendre order along surface runs when recording form factors.
const GL_ORDER_RECORD: usize = 4;

fn record_rule() -> &'static GaussRule {
    static RULE: OnceLock<GaussRule> = OnceLock::new();
    RULE.get_or_init(|| GaussRule::new(GL_ORDER_RECORD))
}

fn alpha_rule() -> &'static GaussRule {
    static RULE: OnceLock<GaussRule> = OnceLock::new();
    RULE.get_or_init(|| GaussRule::new(GL_ORDER_ALPHA))
}

/// Monotone stand-in for the tilt angle φ = atan2(n, y) ∈ [0, π] of a point
/// with n ≥ 0 (no trigonometry): 0 at +Y, 1 at +N, 2 at −Y.
#[inline]
fn pseudo_angle(y: f64, n: f64) -> f64 {
    let d = y.abs() + n;
    if d <= 0.0 {
        1.0
    } else {
        1.0 - y / d
    }
}

const FULL_RANGE: (f64, f64) = (0.0, 2.0);

/// Range of pseudo tilt covered by a node's box (corners in the point's
/// frame), or `None` when it lies wholly behind the surface. Conservative.
fn box_range(corners: &[DVec3; 8]) -> Option<(f64, f64)> {
    let (mut ymin, mut ymax, mut nmin, mut nmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut pts = [(0.0, 0.0); 8];
    for (k, c) in corners.iter().enumerate() {
        let (y, n) = (c.y, c.z);
        pts[k] = (y, n);
        ymin = ymin.min(y);
        ymax = ymax.max(y);
        nmin = nmin.min(n);
        nmax = nmax.max(n);
    }
    if nmax <= COPLANAR_EPS_M {
        return None;
    }
    if ymin <= 0.0 && ymax >= 0.0 && nmin <= 0.0 {
        return Some(FULL_RANGE);
    }
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for &(y, n) in &pts {
        if n >= 0.0 {
            let p = pseudo_angle(y, n);
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    if nmin < 0.0 {
        if ymin > 0.0 {
            lo = 0.0;
        } else {
            hi = 2.0;
        }
    }
    Some((lo, hi))
}

/// Range of pseudo angle α on the sample plane of tilt (cos δ, sin δ) that
/// a node's box (corners in the point's frame) can occupy in front of the
/// surface (b > 0), or `None` when it has no part there. `x_range` is the
/// corners' range along the tilt axis X (the same on every plane).
///
/// Conservative: the box's section lies inside the projection of its
/// corners; where that projection crosses b = 0 wholly on one side of P it
/// reaches α = 0 (or π) there and nowhere else, and where it crosses b = 0
/// on both sides it may cover every direction.
fn box_alpha_range(
    corners: &[DVec3; 8],
    (x_min, x_max): (f64, f64),
    cos_d: f64,
    sin_d: f64,
) -> Option<(f64, f64)> {
    let straddles = x_min <= 0.0 && x_max >= 0.0;
    let (mut alo, mut ahi) = (f64::MAX, f64::MIN);
    let mut behind = false;
    for c in corners {
        let b = c.y * cos_d + c.z * sin_d;
        if b <= 0.0 {
            if straddles {
                return Some((PSEUDO_ALPHA_MIN, PSEUDO_ALPHA_MAX));
            }
            behind = true;
            continue;
        }
        let p = pseudo_alpha(c.x, b);
        alo = alo.min(p);
        ahi = ahi.max(p);
    }
    if ahi < alo {
        return None; // wholly behind
    }
    if behind {
        if x_min > 0.0 {
            alo = PSEUDO_ALPHA_MIN;
        } else {
            ahi = PSEUDO_ALPHA_MAX;
        }
    }
    Some((alo, ahi))
}

/// Range of pseudo tilt covered by a triangle (local coordinates), or `None`
/// when it cannot be seen from the surface.
fn triangle_range(v: &[DVec3; 3]) -> Option<(f64, f64)> {
    let nmax = v[0].z.max(v[1].z).max(v[2].z);
    if nmax <= COPLANAR_EPS_M {
        return None;
    }
    // Does the (y, n) projection contain the origin (the X axis through P)?
    let cross = |a: DVec3, b: DVec3| a.y * b.z - a.z * b.y;
    let (c0, c1, c2) = (cross(v[0], v[1]), cross(v[1], v[2]), cross(v[2], v[0]));
    if (c0 >= 0.0 && c1 >= 0.0 && c2 >= 0.0) || (c0 <= 0.0 && c1 <= 0.0 && c2 <= 0.0) {
        return Some(FULL_RANGE);
    }
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    let mut take = |y: f64, n: f64| {
        let p = pseudo_angle(y, n);
        lo = lo.min(p);
        hi = hi.max(p);
    };
    for i in 0..3 {
        let (a, b) = (v[i], v[(i + 1) % 3]);
        if a.z >= 0.0 {
            take(a.y, a.z);
        }
        if (a.z < 0.0) != (b.z < 0.0) {
            let t = a.z / (a.z - b.z);
            take(a.y + (b.y - a.y) * t, 0.0);
        }
    }
    Some((lo, hi))
}

/// Whether unobstructed directions of a plane see the sky or the ground.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Region {
    Sky,
    Ground,
}

#[derive(Clone, Debug)]
struct PlaneEval {
    delta: f64,
    cos_d: f64,
    sin_d: f64,
    pseudo: f64,
    region: Region,
    evaluated: bool,
    /// Geometry lies wholly between this plane and the next one in the query.
    gap_after: bool,
    g: f64,
    g_ground: f64,
    g_surface: f64,
    /// The plane's signature: `sig_len` entries of `Scratch::signatures` from `sig_start`.
    sig_start: u32,
    sig_len: u32,
    /// Quadrature weight of the plane once its bands are accepted.
    weight: f64,
    /// Recorded runs and segments (`Scratch::rec_*`), when recording.
    rec_runs: (u32, u32),
    rec_segs: (u32, u32),
}

#[derive(Clone, Copy, Debug)]
struct Band {
    a: u32,
    m: u32,
    b: u32,
    depth: u32,
}

/// Per-thread reusable buffers of the kernel.
#[derive(Default, Debug)]
pub struct Scratch {
    planes: Vec<PlaneEval>,
    bands: Vec<Band>,
    next_bands: Vec<Band>,
    query: Vec<u32>,
    query_pseudo: Vec<f64>,
    /// Segments found per query position, in traversal order.
    buckets: Vec<Vec<Segment>>,
    signatures: Vec<u64>,
    signature: Vec<u64>,
    kinks: Vec<f64>,
    /// Opaque coverage per query position, for occlusion culling.
    coverage: Vec<Coverage>,
    rec_runs: Vec<Run>,
    rec_segs: Vec<Segment>,
    plane_segments: Vec<Segment>,
    runs: Vec<Run>,
    resolve: ResolveScratch,
    /// BVH nodes to visit, with the query positions they may serve.
    stack: Vec<(u32, u32, u32)>,
}

/// The diffuse illuminance at `p` on a surface of unit normal `normal`, with
/// the scene's interreflection when it has one.
pub fn diffuse_illuminance(scene: &Scene, p: DVec3, normal: DVec3) -> DiffuseParts {
    diffuse_illuminance_banded(scene, p, normal, scene.settings().bands)
}

/// As [`diffuse_illuminance`], with explicit band settings (per-thread
/// scratch buffers).
pub fn diffuse_illuminance_banded(
    scene: &Scene,
    p: DVec3,
    normal: DVec3,
    bands: BandSettings,
) -> DiffuseParts {
    thread_local! {
        static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
    }
    SCRATCH.with(|s| diffuse_illuminance_with_bands(scene, p, normal, bands, &mut s.borrow_mut()))
}

/// As [`diffuse_illuminance`] (with the scene's interreflection), with
/// explicit band settings and scratch buffers.
pub fn diffuse_illuminance_with_bands(
    scene: &Scene,
    p: DVec3,
    normal: DVec3,
    bands: BandSettings,
    scratch: &mut Scratch,
) -> DiffuseParts {
    let surfaces = scene.radiosity().map(|r| r as &dyn SurfaceLuminance);
    Kernel::new(scene, Frame::at(p, normal), surfaces, false, bands).run(scratch)
}

/// A point on a surface seen from a calculation point, with its weight: the
/// surface part of the illuminance is `Σ weight · L(point)` (lux per cd/m²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceSample {
    pub triangle: u32,
    pub point: DVec3,
    /// Direction of sight from the calculation point (unit).
    pub direction: DVec3,
    pub weight: f64,
}

/// The diffuse illuminance from sky and ground at `p`, and the surface points
/// it sees with their quadrature weights (appended to `samples`): the form
/// factors of interreflection, from the same band kernel.
pub fn surface_samples(
    scene: &Scene,
    p: DVec3,
    normal: DVec3,
    samples: &mut Vec<SurfaceSample>,
    s: &mut Scratch,
) -> DiffuseParts {
    surface_samples_with(scene, p, normal, scene.settings().bands, samples, s)
}

/// As [`surface_samples`], with explicit band settings.
pub fn surface_samples_with(
    scene: &Scene,
    p: DVec3,
    normal: DVec3,
    bands: BandSettings,
    samples: &mut Vec<SurfaceSample>,
    s: &mut Scratch,
) -> DiffuseParts {
    let frame = Frame::at(p, normal);
    let kernel = Kernel::new(scene, frame, None, true, bands);
    let parts = kernel.run(s);
    let triangles = scene.triangles();
    let record_line = LineIntegrator::new(scene.sky(), record_rule());
    for plane in s.planes.iter().filter(|q| q.evaluated && q.weight != 0.0) {
        let runs =
            &s.rec_runs[plane.rec_runs.0 as usize..(plane.rec_runs.0 + plane.rec_runs.1) as usize];
        let segs =
            &s.rec_segs[plane.rec_segs.0 as usize..(plane.rec_segs.0 + plane.rec_segs.1) as usize];
        for r in runs {
            let Seen::Surface(tri) = r.seen else { continue };
            let seg = &segs[r.segment as usize];
            let (a0, a1) = (alpha_of_pseudo(r.p0), alpha_of_pseudo(r.p1));
            let layers = &r.glass[..r.glass_layers as usize];
            record_line.for_nodes(a0, a1, |alpha, node_weight| {
                let w = frame.direction(alpha, plane.delta);
                let g: f64 = layers
                    .iter()
                    .map(|&i| {
                        let gs = &segs[i as usize];
                        let t0 = gs.glass.unwrap_or(1.0);
                        Glazing::with_normal_transmittance(t0)
                            .transmittance(w.dot(triangles[gs.triangle as usize].normal()))
                            / t0
                    })
                    .product();
                let sa = alpha.sin();
                samples.push(SurfaceSample {
                    triangle: tri,
                    point: frame.origin + w * seg.depth(alpha),
                    direction: w,
                    weight: plane.weight * node_weight * r.transmittance * g * sa * sa,
                });
            });
        }
    }
    parts
}

struct Kernel<'a> {
    scene: &'a Scene,
    frame: Frame,
    line: LineIntegrator<'a>,
    ground_luminance: f64,
    surfaces: Option<&'a dyn SurfaceLuminance>,
    /// Keep each plane's runs so [`surface_samples`] can list what is seen.
    record: bool,
    bands: BandSettings,
}

impl<'a> Kernel<'a> {
    fn new(
        scene: &'a Scene,
        frame: Frame,
        surfaces: Option<&'a dyn SurfaceLuminance>,
        record: bool,
        bands: BandSettings,
    ) -> Self {
        Kernel {
            scene,
            frame,
            line: LineIntegrator::new(scene.sky(), alpha_rule()),
            ground_luminance: scene.ground_luminance_cd_m2(),
            surfaces,
            record,
            bands,
        }
    }

    fn run(&self, s: &mut Scratch) -> DiffuseParts {
        s.planes.clear();
        s.bands.clear();
        s.signatures.clear();
        s.rec_runs.clear();
        s.rec_segs.clear();
        let settings = self.bands;
        let pi = std::f64::consts::PI;

        // Region boundaries: 0, the sun's plane, the horizon, π.
        let dh = self.frame.horizon_delta();
        let mut cuts: Vec<(f64, f64)> = Vec::with_capacity(3);
        cuts.push((0.0, dh));
        cuts.push((dh, pi));
        let mut regions: Vec<(f64, f64, Region)> = Vec::with_capacity(4);
        for (k, &(a, b)) in cuts.iter().enumerate() {
            if b - a <= 1e-12 {
                continue;
            }
            let region = if k == 0 { Region::Sky } else { Region::Ground };
            if region == Region::Sky {
                if let Some(sun) = self.scene.sky().model().sun() {
                    let l = self.frame.local(self.frame.origin + sun.direction());
                    if l.z > 0.0 {
                        let ds = l.z.atan2(l.y);
                        if ds > a + 1e-9 && ds < b - 1e-9 {
                            regions.push((a, ds, region));
                            regions.push((ds, b, region));
                            continue;
                        }
                    }
                }
            }
            regions.push((a, b, region));
        }
        for &(a, b, region) in &regions {
            let n = ((settings.base_bands.max(1) as f64) * (b - a) / pi)
                .ceil()
                .max(1.0) as usize;
            let step = (b - a) / n as f64;
            let mut prev = self.push_plane(s, a, region);
            for k in 0..n {
                let m = self.push_plane(s, a + step * (k as f64 + 0.5), region);
                let end = if k + 1 == n {
                    b
                } else {
                    a + step * (k + 1) as f64
                };
                let e = self.push_plane(s, end, region);
                s.bands.push(Band {
                    a: prev,
                    m,
                    b: e,
                    depth: 0,
                });
                prev = e;
            }
        }

        let scale = self.scene.sky().horizontal_illuminance_lux() + self.ground_luminance * pi;
        let mut parts = DiffuseParts::default();
        loop {
            self.evaluate_level(s);
            s.next_bands.clear();
            let bands = std::mem::take(&mut s.bands);
            for band in &bands {
                let (pa, pm, pb) = (
                    &s.planes[band.a as usize],
                    &s.planes[band.m as usize],
                    &s.planes[band.b as usize],
                );
                let sig = |q: &PlaneEval| {
                    &s.signatures[q.sig_start as usize..(q.sig_start + q.sig_len) as usize]
                };
                let same = sig(pa) == sig(pm) && sig(pm) == sig(pb);
                let gaps = pa.gap_after || pm.gap_after;
                let total = |q: &PlaneEval| q.g + q.g_ground + q.g_surface;
                // Deviation of the middle from the chord, over the band's weight.
                let weight = pa.delta.cos() - pb.delta.cos();
                let error =
                    (total(pm) - 0.5 * (total(pa) + total(pb))).abs() * weight * (2.0 / 3.0);
                let tolerance = if same {
                    CURVATURE_TOLERANCE.max(settings.tolerance)
                } else {
                    settings.tolerance
                };
                let small = error <= tolerance * scale * weight * 0.5;
                if (!gaps && small) || band.depth >= settings.max_depth {
                    let w = band_weights(pa.delta, pb.delta);
                    for (k, id) in [band.a, band.m, band.b].into_iter().enumerate() {
                        s.planes[id as usize].weight += w[k];
                    }
                    let (pa, pm, pb) = (
                        &s.planes[band.a as usize],
                        &s.planes[band.m as usize],
                        &s.planes[band.b as usize],
                    );
                    let acc =
                        |f: &dyn Fn(&PlaneEval) -> f64| w[0] * f(pa) + w[1] * f(pm) + w[2] * f(pb);
                    parts.sky_lux += acc(&|q| q.g);
                    parts.ground_lux += acc(&|q| q.g_ground);
                    parts.surface_lux += acc(&|q| q.g_surface);
                    continue;
                }
                let region = pa.region;
                let (da, dm, db) = (pa.delta, pm.delta, pb.delta);
                let depth = band.depth + 1;
                // Where the planes see different edges, G changes form at the
                // tilts of the vertices of the triangles that bound the open
                // parts (a kink, or a jump where an edge lies in a sample
                // plane): split there exactly, evaluating each side a hair
                // away from the vertex, unless geometry hides between planes.
                s.kinks.clear();
                let (mut start_kink, mut end_kink) = (false, false);
                if !gaps && !same {
                    let margin = 4.0 * KINK_MERGE_RAD;
                    let (pseudo_lo, pseudo_hi) = (pa.pseudo - margin, pb.pseudo + margin);
                    for q in [pa, pm, pb] {
                        for &entry in sig(q) {
                            let Some(t) = signature_triangle(entry) else {
                                continue;
                            };
                            for v in self.scene.triangles()[t as usize].vertices {
                                let l = self.frame.local(v);
                                if l.z <= COPLANAR_EPS_M {
                                    continue;
                                }
                                // Cheap rejection of tilts well outside the band
                                // (the pseudo tilt is monotone, within a factor
                                // of 2 of radians).
                                let pv = pseudo_angle(l.y, l.z);
                                if pv < pseudo_lo || pv > pseudo_hi {
                                    continue;
                                }
                                let d = l.z.atan2(l.y);
                                if (d - da).abs() <= KINK_MERGE_RAD {
                                    start_kink = true;
                                } else if (d - db).abs() <= KINK_MERGE_RAD {
                                    end_kink = true;
                                } else if d > da && d < db {
                                    s.kinks.push(d);
                                }
                            }
                        }
                    }
                }
                if !s.kinks.is_empty() || start_kink || end_kink {
                    s.kinks.sort_by(|x, y| x.total_cmp(y));
                    s.kinks.dedup_by(|x, y| *x - *y <= KINK_MERGE_RAD);
                    let kinks = std::mem::take(&mut s.kinks);
                    let count = kinks.len() + 1;
                    for k in 0..count {
                        let lo = if k == 0 { da } else { kinks[k - 1] };
                        let hi = if k == count - 1 { db } else { kinks[k] };
                        let left = if k == 0 && !start_kink {
                            band.a
                        } else {
                            self.push_plane(s, lo + KINK_OFFSET_RAD, region)
                        };
                        let mid = self.push_plane(s, 0.5 * (lo + hi), region);
                        let right = if k == count - 1 && !end_kink {
                            band.b
                        } else {
                            self.push_plane(s, hi - KINK_OFFSET_RAD, region)
                        };
                        s.next_bands.push(Band {
                            a: left,
                            m: mid,
                            b: right,
                            depth,
                        });
                    }
                    s.kinks = kinks;
                    continue;
                }
                let m1 = self.push_plane(s, 0.5 * (da + dm), region);
                let m2 = self.push_plane(s, 0.5 * (dm + db), region);
                s.next_bands.push(Band {
                    a: band.a,
                    m: m1,
                    b: band.m,
                    depth,
                });
                s.next_bands.push(Band {
                    a: band.m,
                    m: m2,
                    b: band.b,
                    depth,
                });
            }
            s.bands = bands;
            std::mem::swap(&mut s.bands, &mut s.next_bands);
            if s.bands.is_empty() {
                break;
            }
        }
        parts.planes = s.planes.iter().filter(|p| p.evaluated).count() as u32;
        parts
    }

    fn push_plane(&self, s: &mut Scratch, delta: f64, region: Region) -> u32 {
        let (sd, cd) = delta.sin_cos();
        s.planes.push(PlaneEval {
            delta,
            cos_d: cd,
            sin_d: sd,
            pseudo: pseudo_angle(cd, sd.max(0.0)),
            region,
            evaluated: false,
            gap_after: false,
            g: 0.0,
            g_ground: 0.0,
            g_surface: 0.0,
            sig_start: 0,
            sig_len: 0,
            weight: 0.0,
            rec_runs: (0, 0),
            rec_segs: (0, 0),
        });
        (s.planes.len() - 1) as u32
    }

    /// Finds the segments of every unevaluated plane of the active bands in one
    /// BVH traversal, then resolves and integrates each plane.
    fn evaluate_level(&self, s: &mut Scratch) {
        s.query.clear();
        for b in &s.bands {
            s.query.extend([b.a, b.m, b.b]);
        }
        s.query.sort_unstable();
        s.query.dedup();
        {
            let planes = &s.planes;
            s.query.sort_unstable_by(|&i, &j| {
                planes[i as usize]
                    .pseudo
                    .total_cmp(&planes[j as usize].pseudo)
                    .then(i.cmp(&j))
            });
        }
        s.query_pseudo.clear();
        s.query_pseudo
            .extend(s.query.iter().map(|&i| s.planes[i as usize].pseudo));
        for &i in &s.query {
            s.planes[i as usize].gap_after = false;
        }
        let nq = s.query.len();
        if s.buckets.len() < nq {
            s.buckets.resize_with(nq, Vec::new);
        }
        for b in &mut s.buckets[..nq] {
            b.clear();
        }
        self.traverse(s);
        // Planes in index order (each bucket holds its plane's segments in
        // traversal order: deterministic).
        let query = std::mem::take(&mut s.query);
        let mut plane_ids: Vec<(u32, usize)> = query
            .iter()
            .enumerate()
            .filter(|&(_, &i)| !s.planes[i as usize].evaluated)
            .map(|(q, &i)| (i, q))
            .collect();
        plane_ids.sort_unstable();
        for &(pi, q) in &plane_ids {
            std::mem::swap(&mut s.plane_segments, &mut s.buckets[q]);
            resolve(
                &s.plane_segments,
                &mut s.resolve,
                &mut s.runs,
                &mut s.signature,
            );
            let plane = &s.planes[pi as usize];
            let (g, gg, gs) =
                self.integrate_plane(plane.delta, plane.region, &s.runs, &s.plane_segments);
            let plane = &mut s.planes[pi as usize];
            if self.record {
                plane.rec_runs = (s.rec_runs.len() as u32, s.runs.len() as u32);
                plane.rec_segs = (s.rec_segs.len() as u32, s.plane_segments.len() as u32);
                s.rec_runs.extend_from_slice(&s.runs);
                s.rec_segs.extend_from_slice(&s.plane_segments);
            }
            plane.sig_start = s.signatures.len() as u32;
            plane.sig_len = s.signature.len() as u32;
            s.signatures.extend_from_slice(&s.signature);
            plane.g = g;
            plane.g_ground = gg;
            plane.g_surface = gs;
            plane.evaluated = true;
        }
        s.query = query;
    }

    /// G(δ) split into sky, ground and surface parts (cd/m² · rad).
    fn integrate_plane(
        &self,
        delta: f64,
        region: Region,
        runs: &[Run],
        segments: &[Segment],
    ) -> (f64, f64, f64) {
        let (mut sky, mut ground, mut surface) = (0.0, 0.0, 0.0);
        let triangles = self.scene.triangles();
        for r in runs {
            let (a0, a1) = (alpha_of_pseudo(r.p0), alpha_of_pseudo(r.p1));
            // Angular transmittance of the glass in front (sheet §7), relative
            // to the normal-incidence product already in `r.transmittance`.
            let layers = &r.glass[..r.glass_layers as usize];
            let glass = |w: DVec3| -> f64 {
                layers
                    .iter()
                    .map(|&i| {
                        let seg = &segments[i as usize];
                        let t0 = seg.glass.unwrap_or(1.0);
                        let n = triangles[seg.triangle as usize].normal();
                        Glazing::with_normal_transmittance(t0).transmittance(w.dot(n)) / t0
                    })
                    .product()
            };
            match r.seen {
                Seen::Open if layers.is_empty() => match region {
                    Region::Sky => {
                        sky += r.transmittance * self.line.sky(&self.frame, delta, a0, a1)
                    }
                    Region::Ground => {
                        ground += r.transmittance
                            * self.ground_luminance
                            * (sin2_integral(a1) - sin2_integral(a0))
                    }
                },
                Seen::Open => {
                    let value = r.transmittance
                        * self.line.pieces(a0, a1, |alpha| {
                            let w = self.frame.direction(alpha, delta);
                            let l = match region {
                                Region::Sky => self.scene.sky().luminance_cd_m2(w),
                                Region::Ground => self.ground_luminance,
                            };
                            let sa = alpha.sin();
                            l * glass(w) * sa * sa
                        });
                    match region {
                        Region::Sky => sky += value,
                        Region::Ground => ground += value,
                    }
                }
                Seen::Surface(tri) => {
                    if let Some(lum) = self.surfaces {
                        let seg = &segments[r.segment as usize];
                        surface += r.transmittance
                            * self.line.pieces(a0, a1, |alpha| {
                                let w = self.frame.direction(alpha, delta);
                                let t = seg.depth(alpha);
                                let sa = alpha.sin();
                                let g = if layers.is_empty() { 1.0 } else { glass(w) };
                                lum.luminance_cd_m2(tri, self.frame.origin + w * t, w) * g * sa * sa
                            });
                    }
                }
            }
        }
        (sky, ground, surface)
    }

    fn traverse(&self, s: &mut Scratch) {
        let bvh = self.scene.bvh();
        if bvh.nodes.is_empty() {
            return;
        }
        let tris = self.scene.triangles();
        let materials = self.scene.materials();
        let nq = s.query.len();
        if s.coverage.len() < nq {
            s.coverage.resize_with(nq, Coverage::default);
        }
        for c in &mut s.coverage[..nq] {
            c.clear();
        }
        let cull = self.bands.occlusion_culling && tris.len() >= OCCLUSION_MIN_TRIANGLES;
        let origin = self.frame.origin;
        let distance = |n: &Node| {
            (n.bounds.min - origin)
                .max(origin - n.bounds.max)
                .max(DVec3::ZERO)
                .length()
        };
        s.stack.clear();
        s.stack.push((0, 0, nq.saturating_sub(1) as u32));
        while let Some((ni, qlo, qhi)) = s.stack.pop() {
            let node = &bvh.nodes[ni as usize];
            let corners = node.bounds.corners().map(|c| self.frame.local(c));
            let Some((lo, hi)) = box_range(&corners) else {
                continue;
            };
            let Some((i0, i1)) = self.planes_in(s, lo, hi) else {
                continue;
            };
            // Only the planes the parent may be seen on.
            let (i0, i1) = (i0.max(qlo as usize), i1.min(qhi as usize));
            if i0 > i1 {
                continue;
            }
            // Occlusion: the first of those planes on which the node is not
            // hidden; its children and triangles need none before it.
            let near = distance(node);
            let x_range = corners.iter().fold((f64::MAX, f64::MIN), |(lo, hi), c| {
                (lo.min(c.x), hi.max(c.x))
            });
            let needs = |q: usize| -> bool {
                let plane = &s.planes[s.query[q] as usize];
                if plane.evaluated {
                    return false;
                }
                if !cull {
                    return true;
                }
                let Some((alo, ahi)) = box_alpha_range(&corners, x_range, plane.cos_d, plane.sin_d)
                else {
                    return false;
                };
                !s.coverage[q].hides(alo, ahi, near)
            };
            let Some(first) = (i0..=i1).find(|&q| needs(q)) else {
                continue;
            };
            let (qlo, qhi) = (first as u32, i1 as u32);
            if !node.is_leaf() {
                // Front to back: the nearer child is popped first.
                let (l, r) = (node.first, node.first + 1);
                if distance(&bvh.nodes[l as usize]) <= distance(&bvh.nodes[r as usize]) {
                    s.stack.push((r, qlo, qhi));
                    s.stack.push((l, qlo, qhi));
                } else {
                    s.stack.push((l, qlo, qhi));
                    s.stack.push((r, qlo, qhi));
                }
                continue;
            }
            for &ti in bvh.leaf_triangles(node) {
                let tri = &tris[ti as usize];
                let v = [
                    self.frame.local(tri.vertices[0]),
                    self.frame.local(tri.vertices[1]),
                    self.frame.local(tri.vertices[2]),
                ];
                let Some((lo, hi)) = triangle_range(&v) else {
                    continue;
                };
                let Some((j0, j1)) = self.planes_in(s, lo, hi) else {
                    continue;
                };
                let (j0, j1) = (j0.max(qlo as usize), j1.min(qhi as usize));
                let glass = match materials[tri.material as usize].kind {
                    MaterialKind::Glass {
                        normal_transmittance,
                    } => Some(normal_transmittance),
                    _ => None,
                };
                for q in j0..=j1 {
                    let pi = s.query[q];
                    let plane = &s.planes[pi as usize];
                    if plane.evaluated {
                        continue;
                    }
                    let Some(seg) = cut_triangle(ti, &v, plane.cos_d, plane.sin_d, glass) else {
                        continue;
                    };
                    let cover = &mut s.coverage[q];
                    if !cull {
                        s.buckets[q].push(seg);
                        continue;
                    }
                    if cover.hides(seg.p0, seg.p1, segment_min_distance(seg.q0, seg.q1)) {
                        continue;
                    }
                    if glass.is_none() {
                        // Cover in pieces, so a segment seen at a grazing
                        // angle bounds the depth tightly near its near end.
                        // Along a line the angle is monotone: the pieces
                        // come sorted and disjoint.
                        let mut pieces = [(0.0, 0.0, 0.0); COVERAGE_PIECES];
                        let mut prev = (seg.q0, seg.p0);
                        for (k, piece) in pieces.iter_mut().enumerate() {
                            let t = (k + 1) as f64 / COVERAGE_PIECES as f64;
                            let q = [
                                seg.q0[0] + (seg.q1[0] - seg.q0[0]) * t,
                                seg.q0[1] + (seg.q1[1] - seg.q0[1]) * t,
                            ];
                            let p = if k + 1 == COVERAGE_PIECES {
                                seg.p1
                            } else {
                                pseudo_alpha(q[0], q[1]).clamp(prev.1, seg.p1)
                            };
                            let far = (prev.0[0] * prev.0[0] + prev.0[1] * prev.0[1])
                                .max(q[0] * q[0] + q[1] * q[1])
                                .sqrt();
                            *piece = (prev.1, p, far);
                            prev = (q, p);
                        }
                        cover.add_pieces(&pieces);
                    }
                    s.buckets[q].push(seg);
                }
            }
        }
    }

    /// Query positions of the planes with pseudo tilt in [lo, hi]; `None` when
    /// there are none (then geometry that big in a gap flags the gap).
    fn planes_in(&self, s: &mut Scratch, lo: f64, hi: f64) -> Option<(usize, usize)> {
        let qp = &s.query_pseudo;
        let i0 = qp.partition_point(|&p| p < lo);
        let i1 = qp.partition_point(|&p| p <= hi);
        if i0 < i1 {
            return Some((i0, i1 - 1));
        }
        // Wholly inside the gap between query[i0 − 1] and query[i0].
        if i0 > 0 && i0 < qp.len() {
            let gap = qp[i0] - qp[i0 - 1];
            if hi - lo >= GAP_FEATURE_FRACTION * gap {
                let pi = s.query[i0 - 1];
                s.planes[pi as usize].gap_after = true;
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Aabb;
    use proptest::prelude::*;

    proptest! {
        /// Every point of a box's section by a sample plane that lies in
        /// front of the surface (b > 0) has its pseudo angle inside the
        /// range `box_alpha_range` gives, and there is no such point when
        /// it gives none. The points are sampled on a grid over the box and
        /// projected onto the plane, a superset of the section.
        #[test]
        fn box_alpha_range_bounds_the_section(
            lo in prop::array::uniform3(-5.0f64..5.0),
            size in prop::array::uniform3(0.01f64..4.0),
            delta in 0.0f64..std::f64::consts::PI,
        ) {
            let lo = DVec3::from_array(lo);
            let hi = lo + DVec3::from_array(size);
            let corners = Aabb { min: lo, max: hi }.corners();
            let (cos_d, sin_d) = (delta.cos(), delta.sin());
            let x_range = (lo.x, hi.x);
            let range = box_alpha_range(&corners, x_range, cos_d, sin_d);
            const STEPS: usize = 12;
            for i in 0..=STEPS {
                for j in 0..=STEPS {
                    for k in 0..=STEPS {
                        let t = DVec3::new(i as f64, j as f64, k as f64) / STEPS as f64;
                        let p = lo + (hi - lo) * t;
                        let b = p.y * cos_d + p.z * sin_d;
                        if b <= 0.0 {
                            continue;
                        }
                        let alpha = pseudo_alpha(p.x, b);
                        let (alo, ahi) = range.expect("a point in front, so a range");
                        prop_assert!(
                            alo - 1e-12 <= alpha && alpha <= ahi + 1e-12,
                            "{alpha} outside [{alo}, {ahi}] at {p}"
                        );
                    }
                }
            }
        }
    }

    /// A box beside P on the +X side, reaching behind the sample plane,
    /// extends to α = 0 and no further than its front corners allow.
    #[test]
    fn a_box_beside_the_point_reaches_alpha_zero_only() {
        let corners = Aabb {
            min: DVec3::new(2.0, -1.0, 0.0),
            max: DVec3::new(3.0, 1.0, 1.0),
        }
        .corners();
        // δ = 0: b = y, so the corners with y = −1 are behind.
        let (alo, ahi) = box_alpha_range(&corners, (2.0, 3.0), 1.0, 0.0).expect("in front");
        assert_eq!(alo, PSEUDO_ALPHA_MIN);
        assert!((ahi - pseudo_alpha(2.0, 1.0)).abs() < 1e-15, "{ahi}");
        // Straddling P along X: every direction.
        let wide = corners.map(|c| c - DVec3::new(2.5, 0.0, 0.0));
        assert_eq!(
            box_alpha_range(&wide, (-0.5, 0.5), 1.0, 0.0),
            Some((PSEUDO_ALPHA_MIN, PSEUDO_ALPHA_MAX))
        );
        // Wholly behind: nothing.
        let below = corners.map(|c| c - DVec3::new(0.0, 2.0, 0.0));
        assert_eq!(box_alpha_range(&below, (2.0, 3.0), 1.0, 0.0), None);
    }
}
