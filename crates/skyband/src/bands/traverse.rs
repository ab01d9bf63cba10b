//! Finding each sample plane's segments: one front-to-back BVH walk per
//! refinement level serves every plane of the level. A node descends only
//! for the planes inside the range of tilts its box covers
//! ([`crate::geometry::plane_query`]) and, with occlusion culling, only for
//! those on which nearer surfaces do not already hide it.

use super::kernel::{Kernel, Scratch};
use super::occlusion::{segment_min_distance, Coverage};
use super::plane::{cut_triangle, pseudo_alpha, Segment};
use crate::geometry::plane_query::{box_alpha_range, box_tilt_range, triangle_tilt_range};
use crate::geometry::{Aabb, FrontToBack, MaterialKind};

/// Geometry lying wholly between two neighbouring planes forces a bisection
/// when its tilt range is at least this fraction of the gap.
const GAP_FEATURE_FRACTION: f64 = 1.0 / 16.0;
/// Pieces an opaque segment is cut into for the occlusion coverage.
const COVERAGE_PIECES: usize = 4;
/// Scenes smaller than this are not occlusion-culled: every plane sees most
/// of their triangles, and the bookkeeping would cost more than it saves.
/// Measured on images (docs/benchmarks.md, "Images"): the fig. 9 office
/// (284 triangles) renders 20 % faster without culling, the fig. 8
/// exterior (1,008) 26 % slower.
const OCCLUSION_MIN_TRIANGLES: usize = 512;

/// Fills `s.buckets[q]` with the segments of the unevaluated plane at query
/// position `q`, for every position of `s.query`.
pub(super) fn find_segments(kernel: &Kernel<'_>, s: &mut Scratch) {
    let nq = s.query.len();
    if s.coverage.len() < nq {
        s.coverage.resize_with(nq, Coverage::default);
    }
    for c in &mut s.coverage[..nq] {
        c.clear();
    }
    let cull =
        kernel.bands.occlusion_culling && kernel.scene.triangles().len() >= OCCLUSION_MIN_TRIANGLES;
    let mut stack = std::mem::take(&mut s.stack);
    let mut visitor = PlaneQuery { kernel, s, cull };
    let root = (0, nq.saturating_sub(1) as u32);
    kernel
        .scene
        .bvh()
        .walk_front_to_back(kernel.frame.origin, root, &mut visitor, &mut stack);
    s.stack = stack;
}

/// The walk's visitor: the state a node passes down is the range of query
/// positions (planes) it may serve.
struct PlaneQuery<'k, 's> {
    kernel: &'k Kernel<'k>,
    s: &'s mut Scratch,
    cull: bool,
}

impl FrontToBack for PlaneQuery<'_, '_> {
    type State = (u32, u32);

    fn enter(&mut self, bounds: &Aabb, (qlo, qhi): (u32, u32)) -> Option<(u32, u32)> {
        let frame = &self.kernel.frame;
        let corners = bounds.corners().map(|c| frame.local(c));
        let (lo, hi) = box_tilt_range(&corners)?;
        let (i0, i1) = planes_in(self.s, lo, hi)?;
        // Only the planes the parent may be seen on.
        let (i0, i1) = (i0.max(qlo as usize), i1.min(qhi as usize));
        if i0 > i1 {
            return None;
        }
        // Occlusion: the first of those planes on which the node is not
        // hidden; its children and triangles need none before it.
        let near = bounds.distance_to(frame.origin);
        let x_range = corners.iter().fold((f64::MAX, f64::MIN), |(lo, hi), c| {
            (lo.min(c.x), hi.max(c.x))
        });
        let s = &*self.s;
        let needs = |q: usize| -> bool {
            let plane = &s.planes[s.query[q] as usize];
            if plane.evaluated {
                return false;
            }
            if !self.cull {
                return true;
            }
            let Some((alo, ahi)) = box_alpha_range(&corners, x_range, plane.cos_d, plane.sin_d)
            else {
                return false;
            };
            !s.coverage[q].hides(alo, ahi, near)
        };
        let first = (i0..=i1).find(|&q| needs(q))?;
        Some((first as u32, i1 as u32))
    }

    fn leaf(&mut self, triangles: &[u32], (qlo, qhi): (u32, u32)) {
        let frame = &self.kernel.frame;
        let tris = self.kernel.scene.triangles();
        let materials = self.kernel.scene.materials();
        let back_faces = self
            .kernel
            .bands
            .back_face_culling
            .then(|| self.kernel.scene.back_faces());
        for &ti in triangles {
            let tri = &tris[ti as usize];
            let v = tri.vertices.map(|p| frame.local(p));
            let Some((lo, hi)) = triangle_tilt_range(&v) else {
                continue;
            };
            // A back face still flags the gap it lies in, so the planes are
            // chosen as without culling: the gap rule judges geometry by
            // each triangle's tilt range, and a shell's back faces span
            // ranges its front faces do not (without them a roof point of
            // the generated city lost bands it needed: 1e-4 off, 3e-6 with).
            let Some((j0, j1)) = planes_in(self.s, lo, hi) else {
                continue;
            };
            if back_faces.is_some_and(|b| b.hidden_from(ti, tri, frame.origin)) {
                continue;
            }
            let (j0, j1) = (j0.max(qlo as usize), j1.min(qhi as usize));
            let glass = match materials[tri.material as usize].kind {
                MaterialKind::Glass {
                    normal_transmittance,
                } => Some(normal_transmittance),
                _ => None,
            };
            for q in j0..=j1 {
                let plane = &self.s.planes[self.s.query[q] as usize];
                if plane.evaluated {
                    continue;
                }
                let Some(seg) = cut_triangle(ti, &v, plane.cos_d, plane.sin_d, glass) else {
                    continue;
                };
                self.add(q, seg);
            }
        }
    }
}

impl PlaneQuery<'_, '_> {
    /// Adds a segment to plane `q` unless nearer surfaces hide it; an opaque
    /// one then covers what lies behind it.
    fn add(&mut self, q: usize, seg: Segment) {
        let cover = &mut self.s.coverage[q];
        if !self.cull {
            self.s.buckets[q].push(seg);
            return;
        }
        if cover.hides(seg.p0, seg.p1, segment_min_distance(seg.q0, seg.q1)) {
            return;
        }
        if seg.glass.is_none() {
            cover.add_pieces(&coverage_pieces(&seg));
        }
        self.s.buckets[q].push(seg);
    }
}

/// An opaque segment in [`COVERAGE_PIECES`] pieces (α range and farthest
/// distance each), so a segment seen at a grazing angle bounds the depth
/// tightly near its near end. Along a line the angle is monotone: the
/// pieces come sorted and disjoint.
fn coverage_pieces(seg: &Segment) -> [(f64, f64, f64); COVERAGE_PIECES] {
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
    pieces
}

/// Query positions of the planes with pseudo tilt in [lo, hi]; `None` when
/// there are none (then geometry that big in a gap flags the gap).
fn planes_in(s: &mut Scratch, lo: f64, hi: f64) -> Option<(usize, usize)> {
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
