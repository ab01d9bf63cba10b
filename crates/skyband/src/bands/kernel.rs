//! The adaptive band kernel at one point: base bands over the tilt δ, one
//! BVH walk per refinement level for all planes of the level
//! ([`super::traverse`]), visibility and integration per plane, and the
//! bisection of bands where the planes see different things
//! (docs/method.md, "Adaptive bands").

use crate::math;
use glam::DVec3;

use super::frame::Frame;
use super::integrate::{band_weights, sin2_integral, LineIntegrator, GL_ORDER_ALPHA};
use super::occlusion::Coverage;
use super::plane::{
    alpha_of_pseudo, glass_factor, is_surfaces_entry, resolve, signature_triangle, sun_edge_cell,
    sun_edge_entry, ResolveScratch, Run, Seen, Segment,
};
use super::settings::BandSettings;
use super::{gauss_rule, ground_point, DiffuseParts, SurfaceLuminance};
use crate::geometry::plane_query::{pseudo_angle, COPLANAR_EPS_M};
use crate::{Daylight, Scene};

/// A band whose planes all see the same edges is still bisected while the
/// middle plane departs from the chord of its neighbours by more than this
/// fraction of the illuminance scale (G is then far from quadratic, as where
/// a tall wall's visible width shrinks towards its top). A smooth sky departs
/// by ~4e-4 over a base band, so this does not refine open sky.
const CURVATURE_TOLERANCE: f64 = 1e-3;
/// A band at the depth limit whose error estimate exceeds its allowance by
/// this factor is split once more at its vertex tilts
/// ([`Kernel::at_depth_limit`]).
const DEPTH_LIMIT_ERROR_FACTOR: f64 = 100.0;
/// Vertex tilts closer than this to a band edge, or to each other, count as
/// one (radians).
const KINK_MERGE_RAD: f64 = 1e-7;
/// Distance from a vertex tilt at which each side of it is evaluated
/// (radians); the sliver between is left out, an error below 1e-8 of the
/// band's share.
const KINK_OFFSET_RAD: f64 = 1e-9;
/// A vertex tilt this close to a plane lies on it (radians): well below
/// [`KINK_OFFSET_RAD`], so an offset plane is never taken for the vertex.
const KINK_AT_PLANE_RAD: f64 = 0.25 * KINK_OFFSET_RAD;
/// Two edges' great circles closer to parallel than this sine of their
/// angle meet nowhere that a split could use.
const CROSSING_MIN_SINE: f64 = 1e-12;
/// The first and last planes lie this far (radians) inside the surface's
/// own plane; the slivers left out weigh (1 − cos) ≈ 5e-19 of the
/// hemisphere.
const SURFACE_PLANE_OFFSET_RAD: f64 = KINK_OFFSET_RAD;
/// A region's base-band count is rounded up only past this fraction of a
/// band.
const BAND_COUNT_SLACK: f64 = 1e-9;
/// Regions narrower than this (radians of tilt) are dropped.
const MIN_REGION_RAD: f64 = 1e-12;
/// The sun's plane splits a region only this far (radians) inside it.
const SUN_PLANE_MARGIN_RAD: f64 = 1e-9;

/// Whether unobstructed directions of a plane see the sky or the ground.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Region {
    Sky,
    Ground,
}

#[derive(Clone, Debug)]
pub(super) struct PlaneEval {
    pub delta: f64,
    pub cos_d: f64,
    pub sin_d: f64,
    pub pseudo: f64,
    region: Region,
    pub evaluated: bool,
    /// Geometry lies wholly between this plane and the next one in the query.
    pub gap_after: bool,
    g: f64,
    g_ground: f64,
    g_surface: f64,
    /// The plane's signature: `sig_len` entries of `Scratch::signatures` from `sig_start`.
    sig_start: u32,
    sig_len: u32,
    /// Quadrature weight of the plane once its bands are accepted.
    pub weight: f64,
    /// Recorded runs and segments (`Scratch::rec_*`), when recording.
    pub rec_runs: (u32, u32),
    pub rec_segs: (u32, u32),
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
pub(crate) struct Scratch {
    pub(super) planes: Vec<PlaneEval>,
    bands: Vec<Band>,
    next_bands: Vec<Band>,
    pub(super) query: Vec<u32>,
    pub(super) query_pseudo: Vec<f64>,
    /// Segments found per query position, in traversal order.
    pub(super) buckets: Vec<Vec<Segment>>,
    signatures: Vec<u64>,
    signature: Vec<u64>,
    kinks: Vec<f64>,
    /// Triangles whose boundaries differ between a band's planes.
    changed: Vec<u32>,
    sorted_signatures: Vec<u64>,
    /// Vertices of changed triangles inside a band: pseudo tilt, y, n.
    inside: Vec<(f64, f64, f64)>,
    /// Opaque coverage per query position, for occlusion culling.
    pub(super) coverage: Vec<Coverage>,
    pub(super) rec_runs: Vec<Run>,
    pub(super) rec_segs: Vec<Segment>,
    plane_segments: Vec<Segment>,
    runs: Vec<Run>,
    resolve: ResolveScratch,
    /// BVH nodes to visit, with the query positions they may serve.
    pub(super) stack: Vec<(u32, (u32, u32))>,
}

/// The kernel at one point under one daylight.
pub(super) struct Kernel<'a> {
    pub scene: &'a Scene,
    daylight: &'a Daylight,
    pub frame: Frame,
    line: LineIntegrator<'a>,
    /// The same lines at the order of the surfaces' light.
    surface_line: LineIntegrator<'a>,
    ground_luminance: f64,
    surfaces: Option<&'a dyn SurfaceLuminance>,
    /// Keep each plane's runs so [`super::surface_samples`] can list what is seen.
    record: bool,
    pub bands: BandSettings,
}

/// What becomes of a band after its planes are evaluated.
enum Verdict {
    Accept,
    /// Split at the vertex tilts found (with whether the band's own ends
    /// carry one).
    SplitAtKinks {
        start_kink: bool,
        end_kink: bool,
    },
    Bisect,
}

impl PlaneEval {
    /// Whether the plane's open directions see the sky (else the ground).
    pub fn is_sky(&self) -> bool {
        self.region == Region::Sky
    }
}

impl<'a> Kernel<'a> {
    pub fn new(
        scene: &'a Scene,
        daylight: &'a Daylight,
        frame: Frame,
        surfaces: Option<&'a dyn SurfaceLuminance>,
        record: bool,
        bands: BandSettings,
    ) -> Self {
        Kernel {
            scene,
            daylight,
            frame,
            line: LineIntegrator::new(daylight.sky(), gauss_rule(GL_ORDER_ALPHA)),
            surface_line: LineIntegrator::new(daylight.sky(), gauss_rule(bands.surface_order)),
            ground_luminance: daylight.ground_luminance_cd_m2(scene.ground_reflectance()),
            surfaces,
            record,
            bands,
        }
    }

    pub fn run(&self, s: &mut Scratch) -> DiffuseParts {
        s.planes.clear();
        s.bands.clear();
        s.signatures.clear();
        s.rec_runs.clear();
        s.rec_segs.clear();
        self.base_bands(s);
        let scale = self.daylight.sky().horizontal_illuminance_lux()
            + self.ground_luminance * std::f64::consts::PI;
        let mut parts = DiffuseParts::default();
        loop {
            self.evaluate_level(s);
            s.next_bands.clear();
            let bands = std::mem::take(&mut s.bands);
            for band in &bands {
                match self.verdict(s, band, scale) {
                    Verdict::Accept => Self::accept(s, band, &mut parts),
                    Verdict::SplitAtKinks {
                        start_kink,
                        end_kink,
                    } => self.split_at_kinks(s, band, start_kink, end_kink),
                    Verdict::Bisect => self.bisect(s, band),
                }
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

    /// Region boundaries (0, the sun's plane, the horizon, π) and the base
    /// bands of each region. The planes at 0 and π are the surface's own
    /// plane, where everything is seen edge on and what a plane cuts hangs
    /// on rounding (a vertex exactly in it or 1e-16 m off); they are taken
    /// [`SURFACE_PLANE_OFFSET_RAD`] inside, the limit of G from within.
    fn base_bands(&self, s: &mut Scratch) {
        let pi = std::f64::consts::PI;
        let (lo, hi) = (SURFACE_PLANE_OFFSET_RAD, pi - SURFACE_PLANE_OFFSET_RAD);
        let dh = self.frame.horizon_delta().clamp(lo, hi);
        let cuts = [(lo, dh, Region::Sky), (dh, hi, Region::Ground)];
        let mut regions: Vec<(f64, f64, Region)> = Vec::with_capacity(4);
        for &(a, b, region) in &cuts {
            if b - a <= MIN_REGION_RAD {
                continue;
            }
            if region == Region::Sky {
                if let Some(ds) = self.sun_plane_tilt() {
                    if ds > a + SUN_PLANE_MARGIN_RAD && ds < b - SUN_PLANE_MARGIN_RAD {
                        regions.push((a, ds, region));
                        regions.push((ds, b, region));
                        continue;
                    }
                }
            }
            regions.push((a, b, region));
        }
        for &(a, b, region) in &regions {
            // A region of exactly a whole number of bands (the half of a
            // vertical wall's) keeps that number when rounding moves its
            // ends: the layout must not hang on the scene's orientation.
            let bands = (self.bands.base_bands.max(1) as f64) * (b - a) / pi;
            let n = (bands - BAND_COUNT_SLACK).ceil().max(1.0) as usize;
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
    }

    /// The tilt of the sample plane through the sun of the sky's model, when
    /// the sun is in front of the surface.
    fn sun_plane_tilt(&self) -> Option<f64> {
        let sun = self.daylight.sky().model().sun()?;
        let l = self.frame.local(self.frame.origin + sun.direction());
        (l.z > 0.0).then(|| math::atan2(l.z, l.y))
    }

    fn signature<'s>(s: &'s Scratch, q: &PlaneEval) -> &'s [u64] {
        &s.signatures[q.sig_start as usize..(q.sig_start + q.sig_len) as usize]
    }

    /// Accept a band when its estimated error is small and no geometry hides
    /// between its planes (or at the depth limit); else split it at the
    /// vertex tilts that bound what its planes see, or bisect it.
    fn verdict(&self, s: &mut Scratch, band: &Band, scale: f64) -> Verdict {
        let (pa, pm, pb) = (
            &s.planes[band.a as usize],
            &s.planes[band.m as usize],
            &s.planes[band.b as usize],
        );
        let sig = |q: &PlaneEval| Self::signature(s, q);
        let same = sig(pa) == sig(pm) && sig(pm) == sig(pb);
        let gaps = pa.gap_after || pm.gap_after;
        let total = |q: &PlaneEval| q.g + q.g_ground + q.g_surface;
        // Deviation of the middle from the chord, over the band's weight.
        let weight = math::cos(pa.delta) - math::cos(pb.delta);
        let error = (total(pm) - 0.5 * (total(pa) + total(pb))).abs() * weight * (2.0 / 3.0);
        let tolerance = if same {
            CURVATURE_TOLERANCE.max(self.bands.refine_tolerance)
        } else {
            self.bands.refine_tolerance
        };
        let small = error <= tolerance * scale * weight * 0.5;
        // Where the planes see different boundaries between surfaces (one
        // with a free edge), the band is split at the edges' tilts even
        // when its error estimate is small: an opening between the planes
        // cannot show in it. A change of open boundaries does show.
        // (Only `SignatureEdges::AllBoundaries` records those boundaries.)
        let surfaces = |q: &PlaneEval| sig(q).iter().copied().filter(|&e| is_surfaces_entry(e));
        let strict = !(surfaces(pa).eq(surfaces(pm)) && surfaces(pm).eq(surfaces(pb)));
        if band.depth >= self.bands.max_depth {
            return self.at_depth_limit(s, band, error, tolerance * scale * weight * 0.5, same);
        }
        if !gaps && small && !strict {
            return Verdict::Accept;
        }
        if gaps || same {
            return Verdict::Bisect;
        }
        let otherwise = if small {
            Verdict::Accept
        } else {
            Verdict::Bisect
        };
        self.kinks_or(s, band, otherwise)
    }

    /// A split at the vertex tilts that bound what the band's planes see
    /// ([`Self::collect_kinks`]), or `otherwise` where there are none.
    fn kinks_or(&self, s: &mut Scratch, band: &Band, otherwise: Verdict) -> Verdict {
        let (start_kink, end_kink) = self.collect_kinks(s, band);
        if !s.kinks.is_empty() || start_kink || end_kink {
            Verdict::SplitAtKinks {
                start_kink,
                end_kink,
            }
        } else {
            otherwise
        }
    }

    /// A band at the depth limit is accepted, unless its error is more than
    /// [`DEPTH_LIMIT_ERROR_FACTOR`] times what it may have (`allowed`) and
    /// its planes see different edges: then it is split once more at their
    /// vertex tilts (the pieces are accepted as they come; a limit of 0
    /// keeps plain bands, no refinement at all). A bisection
    /// forced by geometry between the planes (a piece of a wall cut into
    /// four) can leave an edge seen inside the last band, where the same
    /// surfaces uncut would have been split at its tilt.
    fn at_depth_limit(
        &self,
        s: &mut Scratch,
        band: &Band,
        error: f64,
        allowed: f64,
        same: bool,
    ) -> Verdict {
        let plain = self.bands.max_depth == 0;
        if plain
            || band.depth > self.bands.max_depth
            || same
            || error <= DEPTH_LIMIT_ERROR_FACTOR * allowed
        {
            return Verdict::Accept;
        }
        self.kinks_or(s, band, Verdict::Accept)
    }

    /// Adds an accepted band's quadrature (Simpson in cos δ) to the planes'
    /// weights and to the result.
    fn accept(s: &mut Scratch, band: &Band, parts: &mut DiffuseParts) {
        let (da, db) = (
            s.planes[band.a as usize].delta,
            s.planes[band.b as usize].delta,
        );
        let w = band_weights(da, db);
        for (k, id) in [band.a, band.m, band.b].into_iter().enumerate() {
            s.planes[id as usize].weight += w[k];
        }
        let (pa, pm, pb) = (
            &s.planes[band.a as usize],
            &s.planes[band.m as usize],
            &s.planes[band.b as usize],
        );
        let acc = |f: &dyn Fn(&PlaneEval) -> f64| w[0] * f(pa) + w[1] * f(pm) + w[2] * f(pb);
        parts.sky_lux += acc(&|q| q.g);
        parts.ground_lux += acc(&|q| q.g_ground);
        parts.surface_lux += acc(&|q| q.g_surface);
    }

    /// Where the planes see different edges, G changes form at the tilts of
    /// the vertices of the triangles whose edges bound what is seen (a kink,
    /// or a jump where an edge lies in a sample plane). Only the boundaries
    /// that are not the same on all three planes can change inside the
    /// band; the vertices of their triangles strictly inside it go into
    /// `s.kinks`, and the result says whether the band's ends carry one.
    fn collect_kinks(&self, s: &mut Scratch, band: &Band) -> (bool, bool) {
        let mut kinks = std::mem::take(&mut s.kinks);
        let mut changed = std::mem::take(&mut s.changed);
        let mut sorted = std::mem::take(&mut s.sorted_signatures);
        let (pa, pm, pb) = (
            &s.planes[band.a as usize],
            &s.planes[band.m as usize],
            &s.planes[band.b as usize],
        );
        let (da, db) = (pa.delta, pb.delta);
        kinks.clear();
        let (mut start_kink, mut end_kink) = (false, false);
        let margin = 4.0 * KINK_MERGE_RAD;
        let (pseudo_lo, pseudo_hi) = (pa.pseudo - margin, pb.pseudo + margin);
        let (sa, sm, sb) = (
            Self::signature(s, pa),
            Self::signature(s, pm),
            Self::signature(s, pb),
        );
        changed.clear();
        // Boundaries on all three planes are the same edge throughout:
        // sorted copies find the others in n log n.
        sorted.clear();
        for sig in [sa, sm, sb] {
            let start = sorted.len();
            sorted.extend_from_slice(sig);
            sorted[start..].sort_unstable();
        }
        let (na, nm) = (sa.len(), sm.len());
        let (ka, km, kb) = (&sorted[..na], &sorted[na..na + nm], &sorted[na + nm..]);
        for &entry in sa.iter().chain(sm).chain(sb) {
            let Some(t) = signature_triangle(entry) else {
                continue;
            };
            let common = ka.binary_search(&entry).is_ok()
                && km.binary_search(&entry).is_ok()
                && kb.binary_search(&entry).is_ok();
            if !common {
                changed.push(t);
            }
        }
        changed.sort_unstable();
        changed.dedup();
        // An entry not on all three planes.
        let is_changed = |e: u64| {
            ka.binary_search(&e).is_err()
                || km.binary_search(&e).is_err()
                || kb.binary_search(&e).is_err()
        };
        // Shadows' edges not crossed on all three planes: the corners of
        // what the sun casts onto their cells.
        let mut sun_cells: Vec<u32> = sa
            .iter()
            .chain(sm)
            .chain(sb)
            .filter(|&&e| is_changed(e))
            .filter_map(|&e| sun_edge_cell(e))
            .collect();
        sun_cells.sort_unstable();
        sun_cells.dedup();
        // Where two boundaries that are neighbours on a plane meet, what is
        // seen between them appears or vanishes: G has a kink at the tilt
        // where the two edges cross as seen from the point, which need not
        // be any vertex's tilt (a gap opening between a window's jamb and an
        // overhang's edge).
        for sig in [sa, sm, sb] {
            // Neighbours among the boundaries (a glass entry between two of
            // them does not part them).
            let mut boundaries = sig.iter().filter(|&&e| signature_triangle(e).is_some());
            let Some(mut prev) = boundaries.next().copied() else {
                continue;
            };
            for &entry in boundaries {
                let pair = (prev, entry);
                prev = entry;
                if !(is_changed(pair.0) || is_changed(pair.1)) {
                    continue;
                }
                let (Some(e0), Some(e1)) = (self.entry_edge(pair.0), self.entry_edge(pair.1))
                else {
                    continue;
                };
                if let Some(d) = self.crossing_tilt(e0, e1) {
                    if d > da + KINK_MERGE_RAD && d < db - KINK_MERGE_RAD {
                        kinks.push(d);
                    }
                }
            }
        }
        // Vertices inside the band (by the cheap, monotone pseudo tilt),
        // each once however many triangles share it.
        let mut inside = std::mem::take(&mut s.inside);
        inside.clear();
        let mut vertex = |v: DVec3| {
            let l = self.frame.local(v);
            if l.z <= COPLANAR_EPS_M {
                return;
            }
            let pv = pseudo_angle(l.y, l.z);
            if pv >= pseudo_lo && pv <= pseudo_hi {
                inside.push((pv, l.y, l.z));
            }
        };
        for &t in &changed {
            for v in self.scene.triangles()[t as usize].vertices {
                vertex(v);
            }
        }
        if let Some(lum) = self.surfaces {
            for &cell_side in &sun_cells {
                lum.sun_edge_corners(cell_side, &mut vertex);
            }
        }
        inside.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        inside.dedup_by(|a, b| a.1 == b.1 && a.2 == b.2);
        for &(_, y, z) in &inside {
            let d = math::atan2(z, y);
            // A vertex at an end plane (within rounding) needs that plane
            // re-evaluated a hair inside; one within the merge distance of
            // an end (as where the end plane is itself the offset plane of
            // an earlier split) is that end.
            if (d - da).abs() <= KINK_AT_PLANE_RAD {
                start_kink = true;
            } else if (d - db).abs() <= KINK_AT_PLANE_RAD {
                end_kink = true;
            } else if d > da + KINK_MERGE_RAD && d < db - KINK_MERGE_RAD {
                kinks.push(d);
            }
        }
        s.inside = inside;
        s.kinks = kinks;
        s.changed = changed;
        s.sorted_signatures = sorted;
        (start_kink, end_kink)
    }

    /// The edge (its two vertices) that a boundary entry of a signature
    /// names, when the entry is a cut through a triangle's edge.
    fn entry_edge(&self, entry: u64) -> Option<[DVec3; 2]> {
        let t = signature_triangle(entry)?;
        let code = ((entry >> 1) & 0x7f) as usize;
        if code > 2 {
            return None; // through a vertex, or clipped at the surface plane
        }
        let v = self.scene.triangles()[t as usize].vertices;
        Some([v[code], v[(code + 1) % 3]])
    }

    /// The tilt of the sample plane in which the edges `e0` and `e1` cross
    /// as seen from the point (their great-circle arcs meet in front of the
    /// surface), if they do.
    fn crossing_tilt(&self, e0: [DVec3; 2], e1: [DVec3; 2]) -> Option<f64> {
        let [a0, b0] = e0.map(|v| self.frame.local(v));
        let [a1, b1] = e1.map(|v| self.frame.local(v));
        let (n0, n1) = (a0.cross(b0), a1.cross(b1));
        let w = n0.cross(n1);
        let scale = n0.length() * n1.length();
        // One great circle, a degenerate edge, or a non-finite coordinate.
        if w.length().is_nan() || w.length() <= CROSSING_MIN_SINE * scale {
            return None;
        }
        let on_arc = |w: DVec3, a: DVec3, b: DVec3, n: DVec3| {
            a.cross(w).dot(n) >= 0.0 && w.cross(b).dot(n) >= 0.0
        };
        let w = [w, -w]
            .into_iter()
            .find(|&w| on_arc(w, a0, b0, n0) && on_arc(w, a1, b1, n1))?;
        (w.z > 0.0).then(|| math::atan2(w.z, w.y))
    }

    /// Splits a band exactly at the vertex tilts in `s.kinks`, evaluating
    /// each side a hair away from the vertex.
    fn split_at_kinks(&self, s: &mut Scratch, band: &Band, start_kink: bool, end_kink: bool) {
        let region = s.planes[band.a as usize].region;
        let (da, db) = (
            s.planes[band.a as usize].delta,
            s.planes[band.b as usize].delta,
        );
        let depth = band.depth + 1;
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
    }

    /// Splits a band in two at its middle plane.
    fn bisect(&self, s: &mut Scratch, band: &Band) {
        let region = s.planes[band.a as usize].region;
        let (da, dm, db) = (
            s.planes[band.a as usize].delta,
            s.planes[band.m as usize].delta,
            s.planes[band.b as usize].delta,
        );
        let depth = band.depth + 1;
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

    fn push_plane(&self, s: &mut Scratch, delta: f64, region: Region) -> u32 {
        let (sd, cd) = math::sin_cos(delta);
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
        super::traverse::find_segments(self, s);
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
                self.bands.signature_edges,
                self.scene.free_edges(),
            );
            let plane = &s.planes[pi as usize];
            let (g, gg, gs) = self.integrate_plane(
                plane.delta,
                plane.region,
                &s.runs,
                &s.plane_segments,
                &mut s.signature,
            );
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

    /// What the lit ground near the scene adds over the uniform plane along
    /// an open ground run α ∈ [a0, a1] of the plane at tilt `delta`
    /// (cd/m² · rad; zero without a lit ground), each direction weighted by
    /// `glass` (docs/method.md, "The ground as it is lit"). The run is split
    /// where the sun on the ground it sees comes or goes (a shadow's edge),
    /// so that each piece's integrand is smooth.
    fn lit_ground_excess(&self, delta: f64, a0: f64, a1: f64, glass: &dyn Fn(DVec3) -> f64) -> f64 {
        let Some(lum) = self.surfaces.filter(|l| l.lights_ground()) else {
            return 0.0;
        };
        if self.frame.origin.z <= 0.0 {
            return 0.0;
        }
        let line = self.frame.line(delta);
        let excess = |b0: f64, b1: f64| {
            self.line.pieces(b0, b1, |alpha| {
                let (w, [sa, _]) = line.at(alpha);
                let Some(l) = ground_point(self.frame.origin, w)
                    .and_then(|q| lum.ground_luminance_cd_m2(self.scene, q))
                else {
                    return 0.0;
                };
                (l - self.ground_luminance) * glass(w) * sa * sa
            })
        };
        let sun = |alpha: f64| {
            ground_point(self.frame.origin, line.at(alpha).0)
                .and_then(|q| lum.ground_sun_visible(self.scene, q))
        };
        let (mut start, mut total) = (a0, 0.0);
        shadow_edges(a0, a1, &sun, &mut |edge| {
            total += excess(start, edge);
            start = edge;
        });
        total + excess(start, a1)
    }

    /// G(δ) of the plane at tilt `delta` from its `runs`, split into sky,
    /// ground and surface parts (cd/m² · rad); the shadows' edges its runs
    /// over surfaces cross are added to its `signature`.
    fn integrate_plane(
        &self,
        delta: f64,
        region: Region,
        runs: &[Run],
        segments: &[Segment],
        signature: &mut Vec<u64>,
    ) -> (f64, f64, f64) {
        let (mut sky, mut ground, mut surface) = (0.0, 0.0, 0.0);
        let triangles = self.scene.triangles();
        for r in runs {
            let (a0, a1) = (alpha_of_pseudo(r.p0), alpha_of_pseudo(r.p1));
            let layers = &r.glass[..r.glass_layers as usize];
            let glass = |w: DVec3| glass_factor(r, segments, triangles, w);
            match r.seen {
                Seen::Open if layers.is_empty() => match region {
                    Region::Sky => {
                        sky += r.transmittance * self.line.sky(&self.frame, delta, a0, a1)
                    }
                    Region::Ground => {
                        ground += r.transmittance
                            * (self.ground_luminance * (sin2_integral(a1) - sin2_integral(a0))
                                + self.lit_ground_excess(delta, a0, a1, &|_| 1.0))
                    }
                },
                Seen::Open => {
                    let line = self.frame.line(delta);
                    let value = r.transmittance
                        * self.line.pieces(a0, a1, |alpha| {
                            let (w, [sa, _]) = line.at(alpha);
                            let l = match region {
                                Region::Sky => self.daylight.sky().luminance_cd_m2(w),
                                Region::Ground => self.ground_luminance,
                            };
                            l * glass(w) * sa * sa
                        });
                    match region {
                        Region::Sky => sky += value,
                        Region::Ground => {
                            ground += value
                                + r.transmittance * self.lit_ground_excess(delta, a0, a1, &glass)
                        }
                    }
                }
                Seen::Surface(tri) => {
                    if let Some(lum) = self.surfaces {
                        let seg = &segments[r.segment as usize];
                        let line = self.frame.line(delta);
                        let seen = |alpha: f64| {
                            let (w, [sa, ca]) = line.at(alpha);
                            (w, sa, self.frame.origin + w * seg.depth_along([ca, sa]))
                        };
                        // The side seen, the same along the whole run.
                        let towards = line.at(a0).0;
                        let piece = |b0: f64, b1: f64, sun: Option<f64>, cell: Option<u32>| {
                            let mut value = 0.0;
                            lum.with_piece_luminance(
                                self.scene,
                                tri,
                                towards,
                                sun,
                                cell,
                                &mut |l| {
                                    value = self.surface_line.pieces(b0, b1, |alpha| {
                                        let (w, sa, q) = seen(alpha);
                                        let g = if layers.is_empty() { 1.0 } else { glass(w) };
                                        l(q, w) * g * sa * sa
                                    })
                                },
                            );
                            value
                        };
                        let mut total = 0.0;
                        let seen_at = |alpha: f64| {
                            let (w, _, q) = seen(alpha);
                            (w, q)
                        };
                        let splits = super::run_splits::RunSplits::of(
                            lum,
                            self.scene,
                            tri,
                            self.frame.origin,
                            &line,
                            &seen_at,
                            a0,
                            a1,
                        );
                        splits.pieces(a0, a1, |b0, b1, sun, cell| {
                            total += piece(b0, b1, sun, cell)
                        });
                        if self.bands.signature_edges
                            == super::settings::SignatureEdges::AllBoundaries
                        {
                            signature.extend(
                                splits
                                    .sun_edges()
                                    .iter()
                                    .map(|e| sun_edge_entry(e.cell_side, e.edge)),
                            );
                        }
                        surface += r.transmittance * total;
                    }
                }
            }
        }
        (sky, ground, surface)
    }
}

/// Probes along an open ground run for a shadow's edge.
const GROUND_SUN_PROBES: usize = 16;
/// Bisections that place a shadow's edge along a run: to 2⁻²⁴ (6e-8) of
/// the probe spacing, so that the sun's step moves the run's integral by
/// less than 1e-7 of its value, a hundredth of the kernel's tolerance.
/// (Forty, as before, cost 40 shadow rays an edge: with the runs over
/// surfaces split at shadows' edges, the bisections were the larger part
/// of an image's shadow rays.)
const SHADOW_EDGE_BISECTIONS: usize = 24;

/// The tilts α in (a0, a1) where `sun(α)` (whether, or through how much
/// glass, the sun reaches the ground or surface seen there; `None` where
/// it does not say) changes, found among
/// [`GROUND_SUN_PROBES`] probes and placed by bisection; given to `edge` in
/// order.
pub(crate) fn shadow_edges<T: PartialEq + Copy>(
    a0: f64,
    a1: f64,
    sun: &dyn Fn(f64) -> Option<T>,
    edge: &mut dyn FnMut(f64),
) {
    let step = (a1 - a0) / GROUND_SUN_PROBES as f64;
    let mut prev = (a0, sun(a0));
    for i in 1..=GROUND_SUN_PROBES {
        let a = if i == GROUND_SUN_PROBES {
            a1
        } else {
            a0 + step * i as f64
        };
        let here = sun(a);
        if let (Some(x), Some(y)) = (prev.1, here) {
            if x != y {
                let (mut lo, mut hi) = (prev.0, a);
                for _ in 0..SHADOW_EDGE_BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    match sun(mid) {
                        Some(v) if v == x => lo = mid,
                        Some(_) => hi = mid,
                        None => break,
                    }
                }
                edge(0.5 * (lo + hi));
            }
        }
        prev = (a, here);
    }
}
