//! Visibility along one sample plane: the 2-D hidden-line elimination of the
//! paper's step 5-iii, for arbitrary triangles.
//!
//! Every triangle that crosses the sample plane leaves a segment in it. In the
//! plane's own coordinates `(a, b)` — `a` along X, `b` along V(δ) — the sample
//! line is the upper half circle, so each segment is clipped to `b ≥ 0` and
//! spans an interval of α = atan2(b, a). Sweeping α, the nearest opaque
//! segment is what the point sees; where none covers α the line is open (sky
//! or ground), possibly through glass.

use crate::math;
use glam::DVec3;

/// How a segment endpoint arose: the plane cut edge 0 (v0v1), 1 (v1v2) or
/// 2 (v2v0); passed through vertex 0, 1 or 2 (codes 3–5); or was clipped at
/// the surface plane, b = 0 (code 6). Signatures compare these to tell when
/// neighbouring sample planes see different things.
pub type EdgeCode = u8;
pub const EDGE_CLIPPED: EdgeCode = 6;

/// Shortest extent of a segment that counts (pseudo angle, ≈ radians).
const MIN_SEGMENT_SPAN: f64 = 1e-13;
/// Shortest elementary interval that is resolved (pseudo angle, ≈ radians).
/// Two surfaces that meet (an overhang on a wall) meet only to rounding: a
/// crack of 1e-15 m seen from a node 10 µm away is 1e-10 wide, and resolving
/// it lets rounding decide what a plane sees and how its band is refined
/// (a scene turned by 1e-16 changed a node's reflected sun by 2 %). A real
/// feature this narrow is 1 nm wide at 10 m.
const MIN_INTERVAL: f64 = 1e-10;

/// A segment whose line passes within this (relative) of the point is
/// radial: seen end-on.
const RADIAL_DEN: f64 = 1e-300;

pub use crate::geometry::plane_query::{pseudo_alpha, PSEUDO_ALPHA_MAX, PSEUDO_ALPHA_MIN};

/// A (not normalised) direction (a, b) whose pseudo angle is `p`.
#[inline]
pub fn pseudo_direction(p: f64) -> [f64; 2] {
    if p <= 1.0 {
        [1.0 - p, p]
    } else {
        [1.0 - p, 2.0 - p]
    }
}

/// The true angle α of pseudo angle `p`.
#[inline]
pub fn alpha_of_pseudo(p: f64) -> f64 {
    let [a, b] = pseudo_direction(p);
    math::atan2(b, a)
}

/// Most panes of glass in front of a surface that are tracked one by one
/// (triple glazing); further panes count at normal incidence.
pub const MAX_GLASS_LAYERS: usize = 3;

/// Signature entry kinds (top two bits). A boundary entry is
/// `triangle << 8 | edge << 1 | opens`, where `opens` is 1 when the line
/// becomes open there.
pub const SIGNATURE_KIND_MASK: u64 = 3 << 62;
pub const SIGNATURE_BOUNDARY: u64 = 0;
pub const SIGNATURE_GLASS: u64 = 1 << 62;
pub const SIGNATURE_ENDS: u64 = 2 << 62;
/// A boundary between two surfaces (one with a free edge), named like a
/// boundary entry: where an opening may appear on a neighbouring plane.
pub const SIGNATURE_SURFACES: u64 = 3 << 62;

/// The edge code (bits 1–7) of a [`SIGNATURE_SURFACES`] entry that names
/// a shadow's edge on a surface instead of a triangle's edge
/// ([`sun_edge_entry`]).
const SUN_EDGE_CODE: u64 = 0x7f;

/// The signature entry of a shadow's edge that a run over a surface
/// crosses: a boundary between surfaces, so that planes that cross other
/// shadows' edges are split at the corners of those edges (a patch of sun
/// is a sharp-edged source that no triangle's edge bounds). The cell side
/// in bits 24–55, the cast edge in bits 8–23 (16 bits: a cell with more
/// than 16,383 casts would alias its edges, which can only cost a split).
#[inline]
pub fn sun_edge_entry(cell_side: u32, edge: u32) -> u64 {
    debug_assert!(
        edge < 1 << 16,
        "cast edge {edge} beyond the entry's 16 bits"
    );
    SIGNATURE_SURFACES
        | (cell_side as u64) << 24
        | ((edge as u64) & 0xffff) << 8
        | SUN_EDGE_CODE << 1
}

/// The cell side of a [`sun_edge_entry`].
#[inline]
pub fn sun_edge_cell(entry: u64) -> Option<u32> {
    (entry & SIGNATURE_KIND_MASK == SIGNATURE_SURFACES && (entry >> 1) & 0x7f == SUN_EDGE_CODE)
        .then_some(((entry & !SIGNATURE_KIND_MASK) >> 24) as u32)
}

/// The triangle named by a boundary entry of a signature.
#[inline]
pub fn signature_triangle(entry: u64) -> Option<u32> {
    let kind = entry & SIGNATURE_KIND_MASK;
    ((kind == SIGNATURE_BOUNDARY || kind == SIGNATURE_SURFACES) && sun_edge_cell(entry).is_none())
        .then_some(((entry & !SIGNATURE_KIND_MASK) >> 8) as u32)
}

/// Whether a signature entry is a boundary between two surfaces.
#[inline]
pub fn is_surfaces_entry(entry: u64) -> bool {
    entry & SIGNATURE_KIND_MASK == SIGNATURE_SURFACES
}

/// A triangle's trace in a sample plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub triangle: u32,
    /// Endpoints in plane coordinates (a, b), ordered by α.
    pub q0: [f64; 2],
    pub q1: [f64; 2],
    /// Pseudo angles ([`pseudo_alpha`]) of the endpoints, p0 < p1.
    pub p0: f64,
    pub p1: f64,
    pub edge0: EdgeCode,
    pub edge1: EdgeCode,
    /// `None` for an opaque surface, `Some(τ)` for glass of transmittance τ.
    pub glass: Option<f64>,
}

impl Segment {
    /// Distance from P along direction α to the segment's line.
    #[inline]
    pub fn depth(&self, alpha: f64) -> f64 {
        let (s, c) = math::sin_cos(alpha);
        self.depth_along([c, s])
    }

    /// Distance to the segment's line along the direction (c, s), in units
    /// of that direction's length (so depths along one direction compare).
    #[inline]
    pub fn depth_along(&self, [c, s]: [f64; 2]) -> f64 {
        let d = [self.q1[0] - self.q0[0], self.q1[1] - self.q0[1]];
        let num = self.q0[0] * d[1] - self.q0[1] * d[0];
        let den = c * d[1] - s * d[0];
        if den.abs() < RADIAL_DEN {
            // Radial segment: its nearer end.
            (math::hypot(self.q0[0], self.q0[1])).min(math::hypot(self.q1[0], self.q1[1]))
        } else {
            num / den
        }
    }
}

/// Cuts the triangle with local vertex coordinates `v` (each (x, y, n) in the
/// point's frame) by the sample plane of tilt δ (`cos_d`, `sin_d`); returns the
/// part of the trace with b ≥ 0.
pub fn cut_triangle(
    triangle: u32,
    v: &[DVec3; 3],
    cos_d: f64,
    sin_d: f64,
    glass: Option<f64>,
) -> Option<Segment> {
    // Signed distance to the plane along its normal W = −sin δ Y + cos δ N.
    let d = [
        -sin_d * v[0].y + cos_d * v[0].z,
        -sin_d * v[1].y + cos_d * v[1].z,
        -sin_d * v[2].y + cos_d * v[2].z,
    ];
    if d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0 {
        return None; // the triangle lies in the sample plane
    }
    let mut pts: [(DVec3, EdgeCode); 3] = [(DVec3::ZERO, 0); 3];
    let mut k = 0;
    for i in 0..3 {
        if d[i] == 0.0 {
            pts[k] = (v[i], 3 + i as EdgeCode);
            k += 1;
        }
    }
    for i in 0..3 {
        let j = (i + 1) % 3;
        if (d[i] < 0.0 && d[j] > 0.0) || (d[i] > 0.0 && d[j] < 0.0) {
            if k == 3 {
                break;
            }
            let t = d[i] / (d[i] - d[j]);
            pts[k] = (v[i] + (v[j] - v[i]) * t, i as EdgeCode);
            k += 1;
        }
    }
    if k < 2 {
        return None;
    }
    let to_plane = |p: DVec3| [p.x, p.y * cos_d + p.z * sin_d];
    let (mut p0, mut e0) = (to_plane(pts[0].0), pts[0].1);
    let (mut p1, mut e1) = (to_plane(pts[1].0), pts[1].1);
    // Clip to the half plane in front of the surface, b ≥ 0.
    if p0[1] < 0.0 && p1[1] < 0.0 {
        return None;
    }
    if p0[1] < 0.0 || p1[1] < 0.0 {
        let t = p0[1] / (p0[1] - p1[1]);
        let c = [p0[0] + (p1[0] - p0[0]) * t, 0.0];
        if p0[1] < 0.0 {
            p0 = c;
            e0 = EDGE_CLIPPED;
        } else {
            p1 = c;
            e1 = EDGE_CLIPPED;
        }
    }
    let mut a0 = pseudo_alpha(p0[0], p0[1]);
    let mut a1 = pseudo_alpha(p1[0], p1[1]);
    if a0 > a1 {
        std::mem::swap(&mut a0, &mut a1);
        std::mem::swap(&mut p0, &mut p1);
        std::mem::swap(&mut e0, &mut e1);
    }
    if a1 - a0 < MIN_SEGMENT_SPAN {
        return None;
    }
    Some(Segment {
        triangle,
        q0: p0,
        q1: p1,
        p0: a0,
        p1: a1,
        edge0: e0,
        edge1: e1,
        glass,
    })
}

/// What a run of the sample line sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Seen {
    /// Nothing opaque: the sky or the ground, whichever the plane looks at.
    Open,
    /// The opaque triangle with this index.
    Surface(u32),
}

/// A maximal interval of the sample line that sees one thing, in pseudo
/// angles ([`pseudo_alpha`]; [`alpha_of_pseudo`] gives radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Run {
    pub p0: f64,
    pub p1: f64,
    pub seen: Seen,
    /// Product of the normal-incidence transmittances of the glass in front
    /// (1 with none); the angular transmittance comes from `glass`.
    pub transmittance: f64,
    /// Segments (indices into the plane's list) of the glass in front, the
    /// first `glass_layers` of them.
    pub glass: [u32; MAX_GLASS_LAYERS],
    pub glass_layers: u8,
    /// Index of the segment seen (into the plane's segment list), for surfaces.
    pub segment: u32,
}

/// The angular transmittance of the glass in front of `run` along the unit
/// direction `w`, relative to the normal-incidence product already in
/// `run.transmittance` (two-interface panes, docs/formulas.md §10); 1 with
/// no glass.
pub fn glass_factor(
    run: &Run,
    segments: &[Segment],
    triangles: &[crate::geometry::Triangle],
    w: DVec3,
) -> f64 {
    run.glass[..run.glass_layers as usize]
        .iter()
        .map(|&i| {
            let seg = &segments[i as usize];
            let t0 = seg.glass.unwrap_or(1.0);
            let n = triangles[seg.triangle as usize].normal();
            crate::geometry::glazing::Glazing::with_normal_transmittance(t0).transmittance(w.dot(n))
                / t0
        })
        .product()
}

/// Reusable buffers for [`resolve`].
#[derive(Default, Debug)]
pub struct ResolveScratch {
    events: Vec<f64>,
    order: Vec<u32>,
    /// Sort keys of `events` and `order` ([`total_order_key`]).
    event_keys: Vec<i64>,
    order_keys: Vec<(i64, u32, u32)>,
    active: Vec<u32>,
    glass: Vec<u32>,
}

/// Resolves the segments of one plane into runs along α ∈ [0, π] and writes
/// the plane's *signature*: the sequence of open/surface transitions, each
/// named by the triangle edge that makes it (and glass boundaries). Two planes
/// with equal signatures see the same things bounded by the same edges, so the
/// illuminance varies smoothly between them.
pub fn resolve(
    segments: &[Segment],
    scratch: &mut ResolveScratch,
    runs: &mut Vec<Run>,
    signature: &mut Vec<u64>,
    edges: SignatureEdges,
    free_edges: &[u8],
) {
    runs.clear();
    signature.clear();
    if segments.is_empty() {
        runs.push(Run {
            p0: PSEUDO_ALPHA_MIN,
            p1: PSEUDO_ALPHA_MAX,
            seen: Seen::Open,
            transmittance: 1.0,
            segment: u32::MAX,
            glass: [0; MAX_GLASS_LAYERS],
            glass_layers: 0,
        });
        return;
    }
    sweep(segments, scratch, runs);
    sign(segments, runs, signature, edges, free_edges);
}

/// Which transitions along a line a plane's signature records.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SignatureEdges {
    /// Between open and surface runs (where the sky or ground seen begins
    /// and ends), and changes of glazing.
    #[default]
    OpenBoundaries,
    /// Also between two surfaces, one of which has a free edge
    /// ([`crate::geometry::edges`]): an opening that exists only between
    /// two planes (a sliver of sky between a window head and an
    /// obstruction, both seen edge-on) then still changes the neighbouring
    /// planes' signatures, so the bands are split at the edges' tilts.
    /// Between triangles of closed surfaces nothing can open, and nothing
    /// is recorded.
    AllBoundaries,
}

/// The elementary intervals between segment ends, and the segments by
/// where they start, into `scratch`. Both sorts are of integer keys in the
/// order of `f64::total_cmp` (a sort with a comparison closure was 14 % of
/// a radiosity solve's time).
fn events(segments: &[Segment], scratch: &mut ResolveScratch) {
    // Keys are unique (one segment per triangle), so an unstable sort is
    // deterministic.
    let keyed = &mut scratch.order_keys;
    keyed.clear();
    keyed.extend(
        segments
            .iter()
            .enumerate()
            .map(|(i, s)| (total_order_key(s.p0), s.triangle, i as u32)),
    );
    keyed.sort_unstable();
    let order = &mut scratch.order;
    order.clear();
    order.extend(keyed.iter().map(|k| k.2));
    // The ends: the starts (in order already) merged with the sorted ends.
    let ends = &mut scratch.event_keys;
    ends.clear();
    ends.push(total_order_key(PSEUDO_ALPHA_MAX));
    ends.extend(segments.iter().map(|s| total_order_key(s.p1)));
    ends.sort_unstable();
    let ev = &mut scratch.events;
    ev.clear();
    let mut starts = std::iter::once(total_order_key(PSEUDO_ALPHA_MIN))
        .chain(keyed.iter().map(|k| k.0))
        .peekable();
    let mut ends = ends.iter().copied().peekable();
    while let (Some(&a), Some(&b)) = (starts.peek(), ends.peek()) {
        ev.push(f64_of_order_key(a.min(b)));
        if a <= b {
            starts.next();
        } else {
            ends.next();
        }
    }
    ev.extend(starts.chain(ends).map(f64_of_order_key));
    ev.dedup();
}

/// An integer that orders as `x` does under `f64::total_cmp`.
#[inline]
fn total_order_key(x: f64) -> i64 {
    flip_negative_magnitude(x.to_bits() as i64)
}

/// The inverse of [`total_order_key`].
#[inline]
fn f64_of_order_key(key: i64) -> f64 {
    f64::from_bits(flip_negative_magnitude(key) as u64)
}

/// `f64::total_cmp`'s transformation of a float's bits (its own inverse):
/// a negative value's magnitude bits flipped.
#[inline]
fn flip_negative_magnitude(bits: i64) -> i64 {
    bits ^ ((((bits >> 63) as u64) >> 1) as i64)
}

/// Sweeps α. Between two events (segment ends) the nearest opaque segment
/// changes only where a segment starts or ends, or where two segments cross:
/// solids that run through each other (a slab through a fin) leave segments
/// that cross in the plane. So the nearest needs a full search only when it
/// ends; in between, segments that start are compared with it, and each
/// interval is split where another active segment crosses it (the nearest
/// is then searched again beyond the crossing).
fn sweep(segments: &[Segment], scratch: &mut ResolveScratch, runs: &mut Vec<Run>) {
    events(segments, scratch);
    let ResolveScratch {
        events: ev,
        order,
        active,
        glass,
        ..
    } = scratch;
    active.clear();
    glass.clear();
    let mut next = 0usize;
    let mut best: Option<u32> = None;
    // Whether the nearest may have been crossed where no interval looked
    // (in a skipped sliver, or within `MIN_INTERVAL` of an interval's end).
    let mut stale = false;
    for w in 0..ev.len() - 1 {
        let (mut lo, hi) = (ev[w], ev[w + 1]);
        if hi - lo < MIN_INTERVAL {
            stale = true;
            continue;
        }
        let expired = stale || best.is_some_and(|b| segments[b as usize].p1 < hi);
        stale = false;
        let first_new = active.len();
        while next < order.len() && segments[order[next] as usize].p0 <= lo {
            let i = order[next];
            if segments[i as usize].glass.is_some() {
                glass.push(i);
            } else {
                active.push(i);
            }
            next += 1;
        }
        let mid = pseudo_direction(0.5 * (lo + hi));
        if expired || best.is_none() {
            active.retain(|&i| segments[i as usize].p1 >= hi);
            best = nearest(segments, active, None, mid);
        } else {
            best = nearest(segments, &active[first_new..], best, mid);
        }
        // Where the nearest found at the middle is crossed, the interval is
        // cut at the crossing and the first part searched again, until the
        // nearest of a part crosses nothing in it.
        let mut end = hi;
        while lo < hi {
            while let Some(b) = best {
                let crossing = first_crossing(segments, active, b, lo, end);
                let Some(c) = crossing.inside else {
                    stale |= end == hi && crossing.near_end;
                    break;
                };
                end = c;
                active.retain(|&i| segments[i as usize].p1 >= hi);
                best = nearest(segments, active, None, pseudo_direction(0.5 * (lo + end)));
            }
            push_run(segments, glass, runs, lo, end, best);
            if end == hi {
                break;
            }
            (lo, end) = (end, hi);
            best = nearest(segments, active, None, pseudo_direction(0.5 * (lo + end)));
        }
    }
}

/// The nearest of `candidates` and `best` along direction `mid` (ties to
/// the lower triangle index).
fn nearest(
    segments: &[Segment],
    candidates: &[u32],
    mut best: Option<u32>,
    mid: [f64; 2],
) -> Option<u32> {
    let depth = |i: u32| segments[i as usize].depth_along(mid);
    for &i in candidates {
        let nearer = best.is_none_or(|b| {
            let (t, tb) = (depth(i), depth(b));
            t < tb || (t == tb && segments[i as usize].triangle < segments[b as usize].triangle)
        });
        if nearer {
            best = Some(i);
        }
    }
    best
}

/// Where the lines of active segments cross that of segment `b` in front
/// of the point, within an interval (lo, hi).
struct Crossings {
    /// The first crossing at least [`MIN_INTERVAL`] inside the interval.
    inside: Option<f64>,
    /// Whether one lies within [`MIN_INTERVAL`] of `hi`, on either side:
    /// not worth a part of its own, but the nearest must be searched afresh
    /// in the next interval (whose incremental search compares only the
    /// segments that start there).
    near_end: bool,
}

fn first_crossing(segments: &[Segment], active: &[u32], b: u32, lo: f64, hi: f64) -> Crossings {
    let sb = &segments[b as usize];
    let r = [sb.q1[0] - sb.q0[0], sb.q1[1] - sb.q0[1]];
    let mut out = Crossings {
        inside: None,
        near_end: false,
    };
    for &i in active {
        let si = &segments[i as usize];
        if i == b || si.p1 <= lo || si.p0 >= hi {
            continue;
        }
        let q = [si.q1[0] - si.q0[0], si.q1[1] - si.q0[1]];
        let den = r[0] * q[1] - r[1] * q[0];
        if den == 0.0 {
            continue;
        }
        let ca = [si.q0[0] - sb.q0[0], si.q0[1] - sb.q0[1]];
        let s = (ca[0] * q[1] - ca[1] * q[0]) / den;
        let x = [sb.q0[0] + s * r[0], sb.q0[1] + s * r[1]];
        if x[1].is_nan() || x[1] <= 0.0 {
            continue;
        }
        let c = pseudo_alpha(x[0], x[1]);
        if c > lo + MIN_INTERVAL && c < hi - MIN_INTERVAL {
            if out.inside.is_none_or(|f| c < f) {
                out.inside = Some(c);
            }
        } else if c >= hi - MIN_INTERVAL && c <= hi + MIN_INTERVAL {
            out.near_end = true;
        }
    }
    out
}

/// Appends the run [lo, hi] seeing `best` (open where `None`), with the
/// glass in front of it, merged into the last run when it sees the same.
fn push_run(
    segments: &[Segment],
    glass: &mut Vec<u32>,
    runs: &mut Vec<Run>,
    lo: f64,
    hi: f64,
    best: Option<u32>,
) {
    let mid = pseudo_direction(0.5 * (lo + hi));
    let depth = |i: u32| segments[i as usize].depth_along(mid);
    let (tau, layers, nlayers) = glass_in_front(
        segments,
        glass,
        hi,
        best.map_or(f64::INFINITY, depth),
        depth,
    );
    let (seen, seg) = match best {
        Some(i) => (Seen::Surface(segments[i as usize].triangle), i),
        None => (Seen::Open, u32::MAX),
    };
    match runs.last_mut() {
        Some(r)
            if r.seen == seen
                && r.transmittance == tau
                && r.glass[..r.glass_layers as usize] == layers[..nlayers]
                && r.p1 == lo =>
        {
            r.p1 = hi
        }
        _ => runs.push(Run {
            p0: lo,
            p1: hi,
            seen,
            transmittance: tau,
            segment: seg,
            glass: layers,
            glass_layers: nlayers as u8,
        }),
    }
}

/// The panes of glass nearer than `limit` over an interval ending at `hi`
/// (`glass` drops those that ended): the product of their normal-incidence
/// transmittances, and the first [`MAX_GLASS_LAYERS`] of them.
fn glass_in_front(
    segments: &[Segment],
    glass: &mut Vec<u32>,
    hi: f64,
    limit: f64,
    depth: impl Fn(u32) -> f64,
) -> (f64, [u32; MAX_GLASS_LAYERS], usize) {
    let mut tau = 1.0;
    let mut layers = [0u32; MAX_GLASS_LAYERS];
    let mut nlayers = 0usize;
    if glass.is_empty() {
        return (tau, layers, nlayers);
    }
    glass.retain(|&i| segments[i as usize].p1 >= hi);
    for &i in glass.iter() {
        if depth(i) < limit {
            let t0 = segments[i as usize].glass.unwrap_or(1.0);
            if nlayers < MAX_GLASS_LAYERS {
                layers[nlayers] = i;
                nlayers += 1;
            } else {
                tau *= t0;
            }
        }
    }
    for &i in &layers[..nlayers] {
        tau *= segments[i as usize].glass.unwrap_or(1.0);
    }
    (tau, layers, nlayers)
}

/// The signature of a plane's runs: transitions between open and surface
/// runs, by the edge that makes them; changes of transmittance within open
/// runs, by the glass edge; and whether the ends of the line are open, so an
/// occluder that grows over an end is noticed.
fn sign(
    segments: &[Segment],
    runs: &[Run],
    signature: &mut Vec<u64>,
    edges: SignatureEdges,
    free_edges: &[u8],
) {
    let has_free_edge = |s: &Segment| free_edges.get(s.triangle as usize).is_none_or(|&m| m != 0);
    let key = |s: &Segment, e: EdgeCode| ((s.triangle as u64) << 8) | ((e as u64) << 1);
    let mut prev_open: Option<bool> = None;
    for (k, r) in runs.iter().enumerate() {
        let open = matches!(r.seen, Seen::Open);
        if let Some(po) = prev_open {
            if !po && !open && edges == SignatureEdges::AllBoundaries {
                let (a, b) = (
                    &segments[runs[k - 1].segment as usize],
                    &segments[r.segment as usize],
                );
                if a.triangle != b.triangle && (has_free_edge(a) || has_free_edge(b)) {
                    signature.push(SIGNATURE_SURFACES | key(a, a.edge1));
                    signature.push(SIGNATURE_SURFACES | key(b, b.edge0));
                }
            } else if po != open {
                let edge = if open {
                    let s = &segments[runs[k - 1].segment as usize];
                    key(s, s.edge1)
                } else {
                    let s = &segments[r.segment as usize];
                    key(s, s.edge0)
                };
                signature.push(edge | open as u64);
            } else if open && runs[k - 1].transmittance != r.transmittance {
                signature.push(SIGNATURE_GLASS | (r.transmittance.to_bits() >> 2));
            }
        }
        prev_open = Some(open);
    }
    if let (Some(first), Some(last)) = (runs.first(), runs.last()) {
        signature.push(
            SIGNATURE_ENDS
                | matches!(first.seen, Seen::Open) as u64
                | (2 * matches!(last.seen, Seen::Open) as u64),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(t: u32, q0: [f64; 2], q1: [f64; 2]) -> Segment {
        let (a0, a1) = (pseudo_alpha(q0[0], q0[1]), pseudo_alpha(q1[0], q1[1]));
        Segment {
            triangle: t,
            q0,
            q1,
            p0: a0,
            p1: a1,
            edge0: 0,
            edge1: 1,
            glass: None,
        }
    }

    /// Two solids that run through each other (a slab through a fin) leave
    /// segments that cross: the nearest changes at the crossing, between
    /// two segment ends, wherever the middle of the interval lies.
    #[test]
    fn crossing_segments_swap_at_the_crossing() {
        // A fin's face at a = 1 (b from 0.1 to 5) and a slab's underside at
        // b = 1 (a from 3 to -3): they cross at (1, 1), pseudo angle 0.5.
        let fin = seg(1, [1.0, 0.1], [1.0, 5.0]);
        let slab = seg(2, [3.0, 1.0], [-3.0, 1.0]);
        for segments in [[fin, slab], [slab, fin]] {
            let mut runs = Vec::new();
            resolve(
                &segments,
                &mut ResolveScratch::default(),
                &mut runs,
                &mut Vec::new(),
                SignatureEdges::OpenBoundaries,
                &[],
            );
            let seen = |p: f64| runs.iter().find(|r| r.p0 <= p && p < r.p1).map(|r| r.seen);
            // Below the crossing the ray reaches a = 1 first, above it b = 1.
            assert_eq!(
                seen(pseudo_alpha(3.0f64.sqrt(), 1.0)),
                Some(Seen::Surface(1))
            );
            assert_eq!(
                seen(pseudo_alpha(1.0, 3.0f64.sqrt())),
                Some(Seen::Surface(2))
            );
            let swap = runs
                .iter()
                .find(|r| r.seen == Seen::Surface(2))
                .expect("the slab is seen");
            assert!((swap.p0 - 0.5).abs() < 1e-12, "{runs:?}");
        }
    }

    #[test]
    fn nearer_segment_hides_farther_one() {
        // Far segment spans α ∈ [45°, 135°]; a near one spans [80°, 100°].
        let far = seg(0, [10.0, 10.0], [-10.0, 10.0]);
        let a = 80f64.to_radians();
        let b = 100f64.to_radians();
        let near = seg(
            1,
            [math::cos(a), math::sin(a)],
            [math::cos(b), math::sin(b)],
        );
        let mut runs = Vec::new();
        let mut sig = Vec::new();
        resolve(
            &[far, near],
            &mut ResolveScratch::default(),
            &mut runs,
            &mut sig,
            SignatureEdges::OpenBoundaries,
            &[],
        );
        let seen: Vec<_> = runs.iter().map(|r| r.seen).collect();
        assert_eq!(
            seen,
            vec![
                Seen::Open,
                Seen::Surface(0),
                Seen::Surface(1),
                Seen::Surface(0),
                Seen::Open
            ]
        );
        assert!((alpha_of_pseudo(runs[2].p0) - a).abs() < 1e-12);
        assert!((alpha_of_pseudo(runs[2].p1) - b).abs() < 1e-12);
        // Two open/surface transitions plus the end record.
        assert_eq!(sig.len(), 3);
    }

    #[test]
    fn cut_gives_the_trace_of_a_vertical_wall() {
        // Wall in the plane y = 2 (in front of a horizontal point), n from 0 to 3.
        let v = [
            DVec3::new(-1.0, 2.0, 0.0),
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(0.0, 2.0, 3.0),
        ];
        let d = 45f64.to_radians();
        let s = cut_triangle(7, &v, math::cos(d), math::sin(d), None).unwrap();
        // The plane at 45° meets y = 2 at n = 2: b = 2√2, a ∈ [−1/3, 1/3].
        assert!((s.q0[1] - 2.0 * 2f64.sqrt()).abs() < 1e-12);
        assert!((s.q0[0].abs() - 1.0 / 3.0).abs() < 1e-12);
        assert!(s.p0 < 1.0 && s.p1 > 1.0);
    }
}
