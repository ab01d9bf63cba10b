//! The band-source kernel (docs/method.md): illuminance at a point from the sky,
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
//! Files: [`settings`] (the band settings and their presets), `kernel`
//! (base bands, refinement, integration per plane), `traverse` (the BVH
//! walk that finds each plane's segments), [`plane`] (visibility along one
//! plane), [`occlusion`] (what nearer surfaces already hide), [`integrate`]
//! (quadrature along a line), [`frame`] (the point's axes).
//!
//! Settings (optional; the defaults need no tuning):
//! ```toml
//! [settings]
//! bands = 32              # base bands over [0, π]
//! refinement_depth = 8    # bisections where the scene changes
//! ```

pub mod frame;
pub mod integrate;
mod kernel;
pub mod occlusion;
mod patch;
pub mod plane;
mod run_splits;
pub mod settings;
mod traverse;

use crate::math;
use std::cell::RefCell;
use std::sync::OnceLock;

use glam::DVec3;

use crate::{Daylight, Scene};
use frame::Frame;
use integrate::{GaussRule, LineIntegrator, GL_ORDER_ALPHA};
use kernel::{Kernel, PlaneEval, Scratch};
use patch::{plane_hit, Hit, PatchLines};
use plane::{alpha_of_pseudo, glass_factor, Run, Seen, Segment};
use run_splits::RunSplits;
pub use settings::{BandSettings, DEFAULT_BASE_BANDS, DEFAULT_MAX_DEPTH, REFINE_TOLERANCE};

/// Offset along the normal for rays leaving a surface point (metres).
pub const SURFACE_OFFSET_M: f64 = 1e-6;

/// Diffuse illuminance at a point, by where it comes from (lux).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DiffuseParts {
    pub sky_lux: f64,
    pub ground_lux: f64,
    pub surface_lux: f64,
    /// Sample planes evaluated (a cost measure).
    pub planes: u32,
}

/// The luminance (cd/m²) over one piece of a run, as a function of the
/// point seen and the direction towards the viewer
/// ([`SurfaceLuminance::with_piece_luminance`]).
pub type PieceLuminance<'a> = dyn Fn(DVec3, DVec3) -> f64 + 'a;

/// Luminance of the scene's surfaces as seen from outside (for interreflection).
pub trait SurfaceLuminance: Sync + Send {
    /// Luminance (cd/m²) of triangle `triangle` of `scene` at world point
    /// `point`, on the side facing direction `-towards_viewer`;
    /// `sun_transmittance` is the sun's transmittance there where the
    /// caller knows it (from [`Self::surface_sun_pieces`]).
    fn luminance_cd_m2(
        &self,
        scene: &Scene,
        triangle: u32,
        point: DVec3,
        towards_viewer: DVec3,
        sun_transmittance: Option<f64>,
    ) -> f64;

    /// Calls `f` once with the luminance of one piece of a run over
    /// triangle `triangle`, as a function of (point, towards_viewer) equal
    /// to [`Self::luminance_cd_m2`] there, `sun_transmittance` and `cell`
    /// holding for the whole piece and `towards_viewer` giving the side
    /// seen: where the light is one smooth field over the piece, it is set
    /// up once for all the piece's quadrature nodes.
    fn with_piece_luminance(
        &self,
        scene: &Scene,
        triangle: u32,
        _towards_viewer: DVec3,
        sun_transmittance: Option<f64>,
        _cell: Option<u32>,
        f: &mut dyn FnMut(&PieceLuminance<'_>),
    ) {
        f(&|point, towards| {
            self.luminance_cd_m2(scene, triangle, point, towards, sun_transmittance)
        })
    }

    /// Luminance (cd/m²) of the ground plane z = 0 of `scene` at `point`
    /// where it is lit as it is near the scene (docs/method.md, "The ground
    /// as it is lit"); `None` where the uniform infinite plane holds.
    fn ground_luminance_cd_m2(&self, _scene: &Scene, _point: DVec3) -> Option<f64> {
        None
    }

    /// Whether the sun reaches the lit ground at `point` (`None` off the
    /// lit ground or without sun): the kernel splits its runs over the
    /// ground where this changes, at a shadow's edge.
    fn ground_sun_visible(&self, _scene: &Scene, _point: DVec3) -> Option<bool> {
        None
    }

    /// Whether [`Self::ground_luminance_cd_m2`] is ever `Some`.
    fn lights_ground(&self) -> bool {
        false
    }

    /// The pieces of the segment from `from` to `to` of triangle
    /// `triangle` (on the side facing `-towards_viewer`; the segment lies
    /// in one element cell) on which the sun is constant, where a shadow's
    /// edge may cross the cell: `piece(λ₀, τ, edge)` for each in order,
    /// λ₀ ∈ [0, 1) where it starts, τ the sun's transmittance on it (0 in
    /// shade, 1 in full sun, a glass transmittance through a pane) and
    /// `edge` the shadow's edge crossed at λ₀ (`None` for the first
    /// piece); nothing elsewhere. `cell` is the element cell of the segment
    /// where the caller knows it ([`Self::cell_pieces`]). The kernel splits
    /// its runs over surfaces at the pieces' ends, at a shadow's edge,
    /// passes τ to [`Self::luminance_cd_m2`], and tells its planes apart by
    /// the edges they cross.
    fn surface_sun_pieces(
        &self,
        _scene: &Scene,
        _triangle: u32,
        _from: DVec3,
        _to: DVec3,
        _towards_viewer: DVec3,
        _cell: Option<u32>,
        _piece: &mut dyn FnMut(f64, f64, Option<SunEdge>),
    ) {
    }

    /// The corners of what the sun casts onto element cell side
    /// `cell_side` ([`SunEdge::cell_side`]): where the edge of a patch of
    /// sun turns, so G(δ) kinks as the planes sweep over it, and a band is
    /// split at their tilts. (Where two casts' edges cross, or one meets
    /// the surface's outline, it turns too; those are not given, and the
    /// error estimate refines there as before.)
    fn sun_edge_corners(&self, _cell_side: u32, _corner: &mut dyn FnMut(DVec3)) {}

    /// Whether [`Self::surface_sun_pieces`] ever gives a piece.
    fn has_surface_sun(&self) -> bool {
        false
    }

    /// The elements of the surface's light that the segment from `from` to
    /// `to` on triangle `triangle` passes through: `piece(λ, cell)` where
    /// it enters each, in order (λ = 0 for the first, then λ ∈ (0, 1)
    /// increasing), `cell` an index [`Self::with_piece_luminance`] and
    /// [`Self::surface_sun_pieces`] take back for that piece. The light is smooth within an element
    /// and only continuous across its edges, so the kernel splits its runs
    /// there.
    fn cell_pieces(
        &self,
        _triangle: u32,
        _from: DVec3,
        _to: DVec3,
        _piece: &mut dyn FnMut(f64, u32),
    ) {
    }
}

/// A shadow's edge on a surface that a run crosses
/// ([`SurfaceLuminance::surface_sun_pieces`]): the element cell side it
/// lies in and which edge of what the sun casts onto that cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SunEdge {
    pub cell_side: u32,
    pub edge: u32,
}

/// [`SurfaceSample::triangle`] of a sample on the ground plane z = 0 (no
/// scene triangle there).
pub const GROUND_SAMPLE: u32 = u32::MAX;

/// Where the sight line from `origin` along `direction` (downwards) meets
/// the ground plane z = 0, if it does.
#[inline]
pub fn ground_point(origin: DVec3, direction: DVec3) -> Option<DVec3> {
    (origin.z > 0.0 && direction.z < 0.0).then(|| {
        let t = -origin.z / direction.z;
        DVec3::new(origin.x + t * direction.x, origin.y + t * direction.y, 0.0)
    })
}

/// Gauss–Legendre order along surface runs when recording form factors.
const GL_ORDER_RECORD: usize = 4;
/// The order on each piece of a run cut at cell or shadow edges, where the
/// light is smooth: two nodes a piece keep the rows' cost near that of the
/// uncut runs (four nodes on each piece made the furnished office's solve
/// 1.7 times slower).
const GL_ORDER_RECORD_PIECE: usize = 2;

/// Most Gauss–Legendre orders kept as rules.
const MAX_RULE_ORDER: usize = 16;

/// The Gauss–Legendre rule of `order` (1..=[`MAX_RULE_ORDER`], clamped),
/// computed once: the kernel's lines ([`GL_ORDER_ALPHA`]), the recorded
/// form-factor samples ([`GL_ORDER_RECORD`]) and the surfaces' light of a
/// preset ([`BandSettings::surface_order`]).
fn gauss_rule(order: usize) -> &'static GaussRule {
    static RULES: [OnceLock<GaussRule>; MAX_RULE_ORDER] =
        [const { OnceLock::new() }; MAX_RULE_ORDER];
    let order = order.clamp(1, MAX_RULE_ORDER);
    RULES[order - 1].get_or_init(|| GaussRule::new(order))
}

thread_local! {
    /// The kernel's reusable buffers, one set per thread.
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// The diffuse illuminance at `p` on a surface of unit normal `normal`
/// under `daylight`, with light from `surfaces` (interreflection) when
/// given. [`crate::Evaluator::diffuse`] is the public face of this.
pub fn diffuse(
    scene: &Scene,
    daylight: &Daylight,
    surfaces: Option<&dyn SurfaceLuminance>,
    bands: BandSettings,
    p: DVec3,
    normal: DVec3,
) -> DiffuseParts {
    SCRATCH.with(|s| {
        Kernel::new(
            scene,
            daylight,
            Frame::at(p, normal),
            surfaces,
            false,
            bands,
        )
        .run(&mut s.borrow_mut())
    })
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
    /// The two sides of the patch of surface it stands for (across its
    /// sample plane and along its run; the patch is
    /// `point + spread_centre + u·spread[0] + v·spread[1]`, u, v ∈ [−½, ½]:
    /// `bands/patch.rs`); zero where unknown.
    pub spread: [DVec3; 2],
    /// From the point to its patch's centre (a node need not lie in the
    /// middle of its share of the run).
    pub spread_centre: DVec3,
}

/// The diffuse illuminance from sky and ground at `p`, and the surface points
/// it sees with their quadrature weights (appended to `samples`): the form
/// factors of interreflection, from the same band kernel.
///
/// With `split`, runs are cut where the light of the surface seen is not
/// smooth ([`SurfaceLuminance::cell_pieces`], a shadow's edge), so that the
/// samples of each piece integrate smooth light however the surface was
/// meshed.
#[allow(clippy::too_many_arguments)]
pub fn surface_samples(
    scene: &Scene,
    daylight: &Daylight,
    bands: BandSettings,
    p: DVec3,
    normal: DVec3,
    samples: &mut Vec<SurfaceSample>,
    ground: bool,
    split: Option<&dyn SurfaceLuminance>,
) -> DiffuseParts {
    record_with(
        scene,
        daylight,
        bands,
        (p, normal),
        samples,
        None,
        Listing {
            ground,
            patches: false,
        },
        split,
    )
}

/// As [`surface_samples`], and with `open` also what the point sees of the
/// open sky and the ground ([`SkyView`]), from the same kernel run. With
/// `ground`, the open ground seen is listed as samples too
/// ([`GROUND_SAMPLE`]), on top of its uniform factor.
#[allow(clippy::too_many_arguments)]
pub fn record(
    scene: &Scene,
    daylight: &Daylight,
    bands: BandSettings,
    p: DVec3,
    normal: DVec3,
    samples: &mut Vec<SurfaceSample>,
    open: Option<&mut SkyView>,
    ground: bool,
) -> DiffuseParts {
    record_with(
        scene,
        daylight,
        bands,
        (p, normal),
        samples,
        open,
        Listing {
            ground,
            patches: true,
        },
        None,
    )
}

/// What a recording run lists besides the surfaces' samples as points.
#[derive(Clone, Copy, Debug)]
struct Listing {
    /// The open ground seen, as samples ([`GROUND_SAMPLE`]).
    ground: bool,
    /// Each sample's patch ([`SurfaceSample::spread`]; zero without): the
    /// hourly product spreads samples over them, a single-instant solve
    /// takes them as points and needs none.
    patches: bool,
}

/// [`record`] with runs cut at `split`'s edges ([`surface_samples`]).
#[allow(clippy::too_many_arguments)]
fn record_with(
    scene: &Scene,
    daylight: &Daylight,
    bands: BandSettings,
    (p, normal): (DVec3, DVec3),
    samples: &mut Vec<SurfaceSample>,
    open: Option<&mut SkyView>,
    listing: Listing,
    split: Option<&dyn SurfaceLuminance>,
) -> DiffuseParts {
    SCRATCH.with(|s| {
        let s = &mut s.borrow_mut();
        let frame = Frame::at(p, normal);
        let kernel = Kernel::new(scene, daylight, frame, None, true, bands);
        let parts = kernel.run(s);
        record_samples(scene, daylight, &frame, s, samples, listing, split);
        if let Some(view) = open {
            record_open(scene, daylight, &frame, s, view);
        }
        parts
    })
}

/// The surface points of the recorded runs of an evaluated kernel, with
/// their weights.
fn record_samples(
    scene: &Scene,
    daylight: &Daylight,
    frame: &Frame,
    s: &Scratch,
    samples: &mut Vec<SurfaceSample>,
    listing: Listing,
    split: Option<&dyn SurfaceLuminance>,
) {
    let triangles = scene.triangles();
    let record_line = LineIntegrator::new(daylight.sky(), gauss_rule(GL_ORDER_RECORD));
    let piece_line = LineIntegrator::new(daylight.sky(), gauss_rule(GL_ORDER_RECORD_PIECE));
    let ground = listing.ground && frame.origin.z > 0.0;
    // The ground's samples take the final gather's rule: a shadow's edge on
    // the ground is a step along the run, which the record rule's four
    // nodes would place less well than the gather's (docs/annual.md, "The
    // lit ground").
    let ground_line = LineIntegrator::new(daylight.sky(), gauss_rule(GL_ORDER_ALPHA));
    let widths = plane_widths(s);
    for (k, plane) in s
        .planes
        .iter()
        .filter(|q| q.evaluated && q.weight != 0.0)
        .enumerate()
    {
        let runs =
            &s.rec_runs[plane.rec_runs.0 as usize..(plane.rec_runs.0 + plane.rec_runs.1) as usize];
        let segs =
            &s.rec_segs[plane.rec_segs.0 as usize..(plane.rec_segs.0 + plane.rec_segs.1) as usize];
        let line = frame.line(plane.delta);
        for r in runs {
            if ground && matches!(r.seen, Seen::Open) && !plane.is_sky() {
                let ground_run = GroundRun {
                    frame,
                    plane,
                    width: widths[k],
                    run: r,
                    patches: listing.patches,
                };
                ground_run.record(segs, triangles, &ground_line, samples);
                continue;
            }
            let Seen::Surface(tri) = r.seen else { continue };
            let seg = &segs[r.segment as usize];
            let (a0, a1) = (alpha_of_pseudo(r.p0), alpha_of_pseudo(r.p1));
            let vertices = &triangles[tri as usize].vertices;
            let hit = |d: DVec3| plane_hit(frame.origin, vertices, d);
            let lines = PatchLines::new(
                frame,
                plane.delta,
                widths[k],
                listing.patches.then_some(&hit as &Hit),
            );
            let push = |rule: &LineIntegrator<'_>,
                        from: f64,
                        to: f64,
                        samples: &mut Vec<SurfaceSample>| {
                lines.for_nodes(rule, from, to, |alpha, node_weight, patch| {
                    let (w, [sa, ca]) = line.at(alpha);
                    let g = glass_factor(r, segs, triangles, w);
                    let point = frame.origin + w * seg.depth_along([ca, sa]);
                    let patch = patch(point);
                    samples.push(SurfaceSample {
                        triangle: tri,
                        point,
                        direction: w,
                        weight: plane.weight * node_weight * r.transmittance * g * sa * sa,
                        spread: patch.spread,
                        spread_centre: patch.centre,
                    });
                });
            };
            // Split where the light seen is not smooth (as the final
            // gather does): at cell edges and shadows' edges.
            match split {
                Some(lum) => {
                    let seen = |alpha: f64| {
                        let (w, [sa, ca]) = line.at(alpha);
                        (w, frame.origin + w * seg.depth_along([ca, sa]))
                    };
                    let splits = RunSplits::of(lum, scene, tri, frame.origin, &line, &seen, a0, a1);
                    // A cell piece's light is smooth: fewer nodes each.
                    let rule = if splits.cuts(a0, a1) {
                        &piece_line
                    } else {
                        &record_line
                    };
                    splits.pieces(a0, a1, |b0, b1, _, _| push(rule, b0, b1, samples));
                }
                None => push(&record_line, a0, a1, samples),
            }
        }
    }
}

/// Below this sin δ a plane's width is its neighbours' spacing, not its
/// weight over sin δ.
const WIDTH_FROM_WEIGHT_MIN_SIN: f64 = 0.05;
/// A width from the weight is at most this many times the neighbours'
/// spacing.
const WIDTH_FROM_WEIGHT_CAP: f64 = 2.0;

/// Per weighted plane (in the order of `s.planes`), the width in tilt it
/// stands for: its weight over sin δ, or half the distance between its
/// neighbours.
fn plane_widths(s: &Scratch) -> Vec<f64> {
    let deltas: Vec<f64> = s
        .planes
        .iter()
        .filter(|q| q.evaluated && q.weight != 0.0)
        .map(|q| q.delta)
        .collect();
    let mut order: Vec<usize> = (0..deltas.len()).collect();
    order.sort_by(|&a, &b| deltas[a].total_cmp(&deltas[b]));
    let mut widths = vec![0.0; deltas.len()];
    for (i, &k) in order.iter().enumerate() {
        let lo = if i > 0 {
            deltas[order[i - 1]]
        } else {
            deltas[k]
        };
        let hi = if i + 1 < order.len() {
            deltas[order[i + 1]]
        } else {
            deltas[k]
        };
        widths[k] = 0.5 * (hi - lo);
    }
    // A plane's weight is the tilt it stands for times sin δ (the band
    // weights integrate G(δ) sin δ): a band's middle plane stands for twice
    // its ends' share. Where sin δ is small, or the weight is not positive,
    // the spacing of the neighbours says it.
    let weighted = s.planes.iter().filter(|q| q.evaluated && q.weight != 0.0);
    for (width, q) in widths.iter_mut().zip(weighted) {
        let sin_d = math::sin(q.delta);
        if sin_d > WIDTH_FROM_WEIGHT_MIN_SIN && q.weight > 0.0 {
            *width = (q.weight / sin_d).min(WIDTH_FROM_WEIGHT_CAP * *width);
        }
    }
    widths
}

/// An open run of a ground-looking plane, to be listed as samples on z = 0.
struct GroundRun<'a> {
    frame: &'a Frame,
    plane: &'a PlaneEval,
    /// The tilt width the plane stands for.
    width: f64,
    run: &'a Run,
    /// Whether the samples' patches are wanted.
    patches: bool,
}

impl GroundRun<'_> {
    fn record(
        &self,
        segs: &[Segment],
        triangles: &[crate::geometry::Triangle],
        line: &LineIntegrator<'_>,
        samples: &mut Vec<SurfaceSample>,
    ) {
        let (frame, plane, r) = (self.frame, self.plane, self.run);
        let (a0, a1) = (alpha_of_pseudo(r.p0), alpha_of_pseudo(r.p1));
        let directions = frame.line(plane.delta);
        let hit = |d: DVec3| ground_point(frame.origin, d);
        let lines = PatchLines::new(
            frame,
            plane.delta,
            self.width,
            self.patches.then_some(&hit as &Hit),
        );
        lines.for_nodes(line, a0, a1, |alpha, node_weight, patch| {
            let (w, [sa, _]) = directions.at(alpha);
            let Some(point) = ground_point(frame.origin, w) else {
                return;
            };
            let patch = patch(point);
            let g = glass_factor(r, segs, triangles, w);
            samples.push(SurfaceSample {
                triangle: GROUND_SAMPLE,
                point,
                direction: w,
                weight: plane.weight * node_weight * r.transmittance * g * sa * sa,
                spread: patch.spread,
                spread_centre: patch.centre,
            });
        });
    }
}

/// A direction of open sky seen from a calculation point, with its weight:
/// the sky part of the illuminance under any sky is `Σ weight · L(direction)`
/// (lux per cd/m²). Glazing in front (angular transmittance) is in the weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkySample {
    /// World direction (unit, above the horizon).
    pub direction: DVec3,
    pub weight: f64,
}

/// What a point sees of the open sky and of the ground, independent of the
/// sky: the sky as weighted directions, the ground as one factor (the
/// ground part of the illuminance is `ground_factor · L_ground`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SkyView {
    pub sky: Vec<SkySample>,
    /// Lux per cd/m² of a uniform ground luminance.
    pub ground_factor: f64,
}

/// The open (sky and ground) runs of an evaluated, recording kernel.
fn record_open(scene: &Scene, daylight: &Daylight, frame: &Frame, s: &Scratch, view: &mut SkyView) {
    let triangles = scene.triangles();
    let line = LineIntegrator::new(daylight.sky(), gauss_rule(GL_ORDER_ALPHA));
    for plane in s.planes.iter().filter(|q| q.evaluated && q.weight != 0.0) {
        let runs =
            &s.rec_runs[plane.rec_runs.0 as usize..(plane.rec_runs.0 + plane.rec_runs.1) as usize];
        let segs =
            &s.rec_segs[plane.rec_segs.0 as usize..(plane.rec_segs.0 + plane.rec_segs.1) as usize];
        for r in runs {
            if !matches!(r.seen, Seen::Open) {
                continue;
            }
            let (a0, a1) = (alpha_of_pseudo(r.p0), alpha_of_pseudo(r.p1));
            let layers = &r.glass[..r.glass_layers as usize];
            let glass = |w: DVec3| glass_factor(r, segs, triangles, w);
            let sky = plane.is_sky();
            if !sky && layers.is_empty() {
                view.ground_factor += plane.weight
                    * r.transmittance
                    * (integrate::sin2_integral(a1) - integrate::sin2_integral(a0));
                continue;
            }
            let directions = frame.line(plane.delta);
            line.for_nodes(a0, a1, |alpha, node_weight| {
                let (w, [sa, _]) = directions.at(alpha);
                let weight = plane.weight * node_weight * r.transmittance * glass(w) * sa * sa;
                if sky {
                    view.sky.push(SkySample {
                        direction: w,
                        weight,
                    });
                } else {
                    view.ground_factor += weight;
                }
            });
        }
    }
}
