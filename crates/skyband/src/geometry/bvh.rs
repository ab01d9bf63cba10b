//! A bounding-volume hierarchy over the scene's triangles.
//!
//! Built once per scene by binned surface-area-heuristic splits
//! (deterministic: the same triangles give the same tree). It answers
//! ray queries (shadow rays, primary rays), box-overlap queries, and a
//! front-to-back walk ([`Bvh::walk_front_to_back`]) with which the band
//! kernel visits only the nodes whose range of sample-plane tilts
//! ([`super::plane_query`]) can matter. Its nodes are private.

use glam::DVec3;

use super::{Material, MaterialKind, Triangle};

/// Most triangles in a leaf.
const MAX_LEAF_TRIANGLES: usize = 4;
/// Number of bins per axis for the SAH split search.
const SAH_BINS: usize = 16;
/// Relative cost of a ray–box test against a ray–triangle test (SAH).
const SAH_TRAVERSAL_COST: f64 = 1.0;

/// Axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: DVec3,
    pub max: DVec3,
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    pub fn grow_point(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    pub fn grow(&mut self, b: &Aabb) {
        self.min = self.min.min(b.min);
        self.max = self.max.max(b.max);
    }

    pub fn of_triangle(t: &Triangle) -> Aabb {
        let mut b = Aabb::EMPTY;
        for v in t.vertices {
            b.grow_point(v);
        }
        b
    }

    /// Distance from `p` to the nearest point of the box (0 inside).
    pub fn distance_to(&self, p: DVec3) -> f64 {
        (self.min - p).max(p - self.max).max(DVec3::ZERO).length()
    }

    pub fn half_area(&self) -> f64 {
        let d = (self.max - self.min).max(DVec3::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }

    pub fn corners(&self) -> [DVec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            DVec3::new(a.x, a.y, a.z),
            DVec3::new(b.x, a.y, a.z),
            DVec3::new(a.x, b.y, a.z),
            DVec3::new(b.x, b.y, a.z),
            DVec3::new(a.x, a.y, b.z),
            DVec3::new(b.x, a.y, b.z),
            DVec3::new(a.x, b.y, b.z),
            DVec3::new(b.x, b.y, b.z),
        ]
    }

    /// The box's surface as 12 triangles, wound outwards (counter-clockwise
    /// seen from outside), two per face.
    pub fn triangles(&self) -> [[DVec3; 3]; 12] {
        // Each face as a quad of `corners` indices, counter-clockwise seen
        // from outside.
        const FACES: [[usize; 4]; 6] = [
            [0, 2, 3, 1], // z = min
            [4, 5, 7, 6], // z = max
            [0, 1, 5, 4], // y = min
            [2, 6, 7, 3], // y = max
            [0, 4, 6, 2], // x = min
            [1, 3, 7, 5], // x = max
        ];
        let c = self.corners();
        std::array::from_fn(|k| {
            let q = FACES[k / 2];
            if k % 2 == 0 {
                [c[q[0]], c[q[1]], c[q[2]]]
            } else {
                [c[q[0]], c[q[2]], c[q[3]]]
            }
        })
    }

    /// Ray–box slab test; returns the entry distance if the ray hits within
    /// `t_max`. Axes along which the ray does not move are tested directly, so
    /// rays starting on a slab face are handled exactly.
    #[inline]
    fn hit(&self, origin: DVec3, inv_dir: DVec3, t_max: f64) -> Option<f64> {
        let mut enter = 0.0f64;
        let mut exit = t_max;
        for k in 0..3 {
            let (o, inv) = (origin[k], inv_dir[k]);
            if inv.is_infinite() {
                if o < self.min[k] || o > self.max[k] {
                    return None;
                }
                continue;
            }
            let t0 = (self.min[k] - o) * inv;
            let t1 = (self.max[k] - o) * inv;
            enter = enter.max(t0.min(t1));
            // Widened by the rounding bound of its computation, so that a
            // ray through the edge two flat boxes share (a floor's leaves)
            // enters at least one of them (pbrt-v4, "Bounds3::IntersectP").
            exit = exit.min(t0.max(t1) * (1.0 + 2.0 * GAMMA_3));
        }
        (enter <= exit).then_some(enter)
    }
}

/// A node: an inner node has `count == 0` and children `first` and `first + 1`;
/// a leaf holds `count` triangle indices starting at `first` in the BVH's index list ([`Bvh::leaf_triangles`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    pub bounds: Aabb,
    pub first: u32,
    pub count: u32,
}

impl Node {
    pub fn is_leaf(&self) -> bool {
        self.count > 0
    }
}

/// The hierarchy; node 0 is the root (absent for an empty scene).
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    indices: Vec<u32>,
}

/// The nearest hit of a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    pub t: f64,
    pub triangle: u32,
    /// Barycentric coordinates of the hit (weights of vertices 1 and 2).
    pub u: f64,
    pub v: f64,
}

/// Two glass hits this close along the ray (relative) on triangles of one
/// plane and material are one pane crossed at a shared edge or vertex.
const PANE_TIE_RELATIVE: f64 = 1e-9;
/// Triangles whose unit normals agree to this in 1 − |cos| lie in one plane.
const PANE_COPLANAR_COS: f64 = 1e-9;

/// Whether the glass hits (`a` at distance `ta`, `b` at `tb`) are one pane
/// crossed where its triangles meet.
fn same_pane(a: &Triangle, ta: f64, b: &Triangle, tb: f64) -> bool {
    a.material == b.material
        && (tb - ta).abs() <= PANE_TIE_RELATIVE * ta.abs().max(tb.abs())
        && a.normal().dot(b.normal()).abs() >= 1.0 - PANE_COPLANAR_COS
}

/// Higham's bound γ(3) = 3u / (1 − 3u) on the relative rounding error of
/// three floating-point operations (u the unit roundoff).
const GAMMA_3: f64 = 3.0 * (f64::EPSILON / 2.0) / (1.0 - 3.0 * (f64::EPSILON / 2.0));

/// The ray–triangle intersection of Woop, Benthin and Wald, "Watertight
/// ray/triangle intersection", JCGT 2(1), 2013 (as pbrt-v4 uses it):
/// returns (t, u, v), the distance along `dir` and the barycentric weights
/// of vertices 1 and 2.
///
/// The ray is made the +z axis of a sheared frame, and the three edge
/// functions are 2-D cross products of the vertices there. An edge shared
/// by two triangles gives the same products in both, so a ray through it
/// meets at least one of them: a shadow ray cannot leak between the two
/// triangles of a wall, as it could with Möller–Trumbore's independent
/// tests. A point exactly on an edge is on the triangle.
#[inline]
pub fn intersect_triangle(t: &Triangle, origin: DVec3, dir: DVec3) -> Option<(f64, f64, f64)> {
    let abs = dir.abs();
    let kz = if abs.x >= abs.y && abs.x >= abs.z {
        0
    } else if abs.y >= abs.z {
        1
    } else {
        2
    };
    let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
    if dir[kz] < 0.0 {
        std::mem::swap(&mut kx, &mut ky);
    }
    let sz = 1.0 / dir[kz];
    let (sx, sy) = (dir[kx] * sz, dir[ky] * sz);
    let [a, b, c] = t.vertices.map(|v| v - origin);
    let shear = |p: DVec3| (p[kx] - sx * p[kz], p[ky] - sy * p[kz]);
    let ((ax, ay), (bx, by), (cx, cy)) = (shear(a), shear(b), shear(c));
    let u = cx * by - cy * bx;
    let v = ax * cy - ay * cx;
    let w = bx * ay - by * ax;
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 || !det.is_finite() {
        return None; // the ray lies in the triangle's plane
    }
    let dist = (u * a[kz] + v * b[kz] + w * c[kz]) * sz;
    let t_scaled = dist / det;
    (t_scaled > 0.0).then_some((t_scaled, v / det, w / det))
}

struct BuildItem {
    bounds: Aabb,
    centroid: DVec3,
    index: u32,
}

impl Bvh {
    /// Builds the hierarchy over `triangles`.
    pub fn build(triangles: &[Triangle]) -> Bvh {
        let mut items: Vec<BuildItem> = triangles
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let bounds = Aabb::of_triangle(t);
                BuildItem {
                    bounds,
                    centroid: (bounds.min + bounds.max) * 0.5,
                    index: i as u32,
                }
            })
            .collect();
        let mut bvh = Bvh::default();
        if items.is_empty() {
            return bvh;
        }
        bvh.nodes.push(Node {
            bounds: Aabb::EMPTY,
            first: 0,
            count: 0,
        });
        let n = items.len();
        bvh.split(0, &mut items, 0, n);
        bvh.indices = items.iter().map(|it| it.index).collect();
        bvh
    }

    fn split(&mut self, node: usize, items: &mut [BuildItem], start: usize, end: usize) {
        let slice = &mut items[start..end];
        let mut bounds = Aabb::EMPTY;
        let mut cbounds = Aabb::EMPTY;
        for it in slice.iter() {
            bounds.grow(&it.bounds);
            cbounds.grow_point(it.centroid);
        }
        self.nodes[node].bounds = bounds;
        let count = slice.len();
        let make_leaf = |bvh: &mut Bvh| {
            bvh.nodes[node].first = start as u32;
            bvh.nodes[node].count = count as u32;
        };
        if count <= MAX_LEAF_TRIANGLES {
            make_leaf(self);
            return;
        }
        // Binned SAH over the widest centroid axis.
        let extent = cbounds.max - cbounds.min;
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        let lo = cbounds.min[axis];
        let width = extent[axis];
        let mid = if width <= 0.0 {
            count / 2
        } else {
            let mut bin_bounds = [Aabb::EMPTY; SAH_BINS];
            let mut bin_count = [0usize; SAH_BINS];
            let bin_of = |c: f64| (((c - lo) / width * SAH_BINS as f64) as usize).min(SAH_BINS - 1);
            for it in slice.iter() {
                let b = bin_of(it.centroid[axis]);
                bin_bounds[b].grow(&it.bounds);
                bin_count[b] += 1;
            }
            let mut best = (f64::INFINITY, 0usize);
            for cut in 1..SAH_BINS {
                let (mut lb, mut rb) = (Aabb::EMPTY, Aabb::EMPTY);
                let (mut lc, mut rc) = (0, 0);
                for b in 0..cut {
                    lb.grow(&bin_bounds[b]);
                    lc += bin_count[b];
                }
                for b in cut..SAH_BINS {
                    rb.grow(&bin_bounds[b]);
                    rc += bin_count[b];
                }
                if lc == 0 || rc == 0 {
                    continue;
                }
                let cost = lb.half_area() * lc as f64 + rb.half_area() * rc as f64;
                if cost < best.0 {
                    best = (cost, cut);
                }
            }
            let leaf_cost = bounds.half_area() * count as f64;
            if best.0 == f64::INFINITY {
                count / 2
            } else if best.0 + SAH_TRAVERSAL_COST * bounds.half_area() >= leaf_cost
                && count <= 2 * MAX_LEAF_TRIANGLES
            {
                make_leaf(self);
                return;
            } else {
                // Stable partition keeps the build deterministic.
                let cut = best.1;
                slice.sort_by_key(|it| bin_of(it.centroid[axis]) >= cut);
                slice
                    .iter()
                    .position(|it| bin_of(it.centroid[axis]) >= cut)
                    .unwrap_or(count / 2)
            }
        };
        // Degenerate partitions (all centroids in one bin) split by index order.
        let mid = if mid == 0 || mid == count {
            count / 2
        } else {
            mid
        };
        self.push_children(node, items, start, start + mid, end);
    }

    fn push_children(
        &mut self,
        node: usize,
        items: &mut [BuildItem],
        start: usize,
        mid: usize,
        end: usize,
    ) {
        let left = self.nodes.len();
        let empty = Node {
            bounds: Aabb::EMPTY,
            first: 0,
            count: 0,
        };
        self.nodes.push(empty);
        self.nodes.push(empty);
        self.nodes[node].first = left as u32;
        self.nodes[node].count = 0;
        self.split(left, items, start, mid);
        self.split(left + 1, items, mid, end);
    }

    /// The leaf triangle indices of node `node` (empty for inner nodes).
    pub fn leaf_triangles(&self, node: &Node) -> &[u32] {
        &self.indices[node.first as usize..(node.first + node.count) as usize]
    }

    /// True when the BVH holds no triangle.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Walks the nodes nearest first (the nearer child of each node, by the
    /// distance of its box from `origin`, is visited first). `visit.enter`
    /// decides from a node's box and the state its parent passed down
    /// whether to go on, and with which state; `visit.leaf` gets the
    /// triangles of every leaf entered. `stack` is reusable memory.
    pub fn walk_front_to_back<V: FrontToBack>(
        &self,
        origin: DVec3,
        root: V::State,
        visit: &mut V,
        stack: &mut Vec<(u32, V::State)>,
    ) {
        stack.clear();
        if self.nodes.is_empty() {
            return;
        }
        stack.push((0, root));
        while let Some((ni, state)) = stack.pop() {
            let node = &self.nodes[ni as usize];
            let Some(state) = visit.enter(&node.bounds, state) else {
                continue;
            };
            if node.is_leaf() {
                visit.leaf(self.leaf_triangles(node), state);
                continue;
            }
            // The nearer child is popped first.
            let (l, r) = (node.first, node.first + 1);
            let near = |i: u32| self.nodes[i as usize].bounds.distance_to(origin);
            if near(l) <= near(r) {
                stack.push((r, state));
                stack.push((l, state));
            } else {
                stack.push((l, state));
                stack.push((r, state));
            }
        }
    }

    /// Calls `leaf` with the triangles of every leaf whose box overlaps the
    /// box `[lo, hi]`, until it returns true.
    pub fn for_each_overlapping(&self, lo: DVec3, hi: DVec3, mut leaf: impl FnMut(&[u32]) -> bool) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = vec![0u32];
        while let Some(ni) = stack.pop() {
            let node = &self.nodes[ni as usize];
            if node.bounds.max.cmplt(lo).any() || node.bounds.min.cmpgt(hi).any() {
                continue;
            }
            if node.is_leaf() {
                if leaf(self.leaf_triangles(node)) {
                    return;
                }
            } else {
                stack.push(node.first);
                stack.push(node.first + 1);
            }
        }
    }

    /// Nearest triangle hit by the ray `origin + t·dir`, 0 < t < `t_max`.
    pub fn closest_hit(
        &self,
        triangles: &[Triangle],
        origin: DVec3,
        dir: DVec3,
        t_max: f64,
    ) -> Option<RayHit> {
        let mut best: Option<RayHit> = None;
        let mut limit = t_max;
        self.walk_ray(origin, dir, &mut limit, |i, limit| {
            if let Some((t, u, v)) = intersect_triangle(&triangles[i as usize], origin, dir) {
                if t < *limit {
                    *limit = t;
                    best = Some(RayHit {
                        t,
                        triangle: i,
                        u,
                        v,
                    });
                }
            }
            false
        });
        best
    }

    /// Fraction of light that passes along the ray within `t_max`: 0 when an
    /// opaque triangle blocks it, else the product of the angular
    /// transmittances of the glass it crosses.
    pub fn transmittance(
        &self,
        triangles: &[Triangle],
        materials: &[Material],
        origin: DVec3,
        dir: DVec3,
        t_max: f64,
    ) -> f64 {
        let mut blocked = false;
        // Glass met: (distance, triangle).
        let mut panes: Vec<(f64, u32)> = Vec::new();
        self.walk_ray_within(origin, dir, t_max, |i| {
            let tri = &triangles[i as usize];
            let kind = materials[tri.material as usize].kind;
            if matches!(kind, MaterialKind::Opening) {
                return false;
            }
            match intersect_triangle(tri, origin, dir) {
                Some((t, _, _)) if t < t_max => match kind {
                    MaterialKind::Glass { .. } => {
                        panes.push((t, i));
                        false
                    }
                    _ => {
                        blocked = true;
                        true
                    }
                },
                _ => false,
            }
        });
        if blocked {
            return 0.0;
        }
        // In order along the ray (the same product whatever the traversal
        // order); a ray through an edge or a vertex that triangles of one
        // pane share meets each of them (the test is watertight) and counts
        // the pane once.
        panes.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut tau = 1.0;
        let mut counted: Option<(f64, u32)> = None;
        for &(t, i) in &panes {
            let tri = &triangles[i as usize];
            if let Some((t0, j)) = counted {
                if same_pane(&triangles[j as usize], t0, tri, t) {
                    continue;
                }
            }
            if let MaterialKind::Glass {
                normal_transmittance,
            } = materials[tri.material as usize].kind
            {
                let g = super::glazing::Glazing::with_normal_transmittance(normal_transmittance);
                tau *= g.transmittance(dir.dot(tri.normal()));
            }
            counted = Some((t, i));
        }
        tau
    }

    /// Front-to-back traversal; `visit` returns true to stop.
    fn walk_ray(
        &self,
        origin: DVec3,
        dir: DVec3,
        limit: &mut f64,
        mut visit: impl FnMut(u32, &mut f64) -> bool,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let inv_dir = DVec3::ONE / dir;
        let mut stack = NodeStack::default();
        stack.push(0);
        while let Some(ni) = stack.pop() {
            let node = &self.nodes[ni as usize];
            if node.bounds.hit(origin, inv_dir, *limit).is_none() {
                continue;
            }
            if node.is_leaf() {
                for &i in self.leaf_triangles(node) {
                    if visit(i, limit) {
                        return;
                    }
                }
            } else {
                let hit = |n: u32| self.nodes[n as usize].bounds.hit(origin, inv_dir, *limit);
                stack.push_hit_children(node.first, hit);
            }
        }
    }

    /// Calls `visit(triangle)` for the triangles of every leaf whose box
    /// the ray meets within `t_max`, nearer boxes first, until it returns
    /// true. Nothing shortens the ray here (a shadow ray wants every
    /// blocker or pane up to `t_max`), so each box is tested once, when its
    /// parent is opened, and the stack lives on the call's stack frame:
    /// the shadow rays of sun patches are most of a sunny solve's time.
    fn walk_ray_within(
        &self,
        origin: DVec3,
        dir: DVec3,
        t_max: f64,
        mut visit: impl FnMut(u32) -> bool,
    ) {
        let inv_dir = DVec3::ONE / dir;
        let hit = |n: u32| self.nodes[n as usize].bounds.hit(origin, inv_dir, t_max);
        if self.nodes.is_empty() || hit(0).is_none() {
            return;
        }
        let mut stack = NodeStack::default();
        stack.push(0);
        while let Some(ni) = stack.pop() {
            let node = &self.nodes[ni as usize];
            if node.is_leaf() {
                if self.leaf_triangles(node).iter().any(|&i| visit(i)) {
                    return;
                }
                continue;
            }
            stack.push_hit_children(node.first, hit);
        }
    }
}

/// Depth of a ray walk's stack held inline; deeper trees spill to the heap.
const INLINE_STACK_NODES: usize = 64;

/// The nodes still to visit in a ray walk.
struct NodeStack {
    inline: [u32; INLINE_STACK_NODES],
    len: usize,
    spill: Vec<u32>,
}

impl Default for NodeStack {
    fn default() -> Self {
        NodeStack {
            inline: [0; INLINE_STACK_NODES],
            len: 0,
            spill: Vec::new(),
        }
    }
}

impl NodeStack {
    #[inline]
    fn push(&mut self, n: u32) {
        if self.len < INLINE_STACK_NODES {
            self.inline[self.len] = n;
            self.len += 1;
        } else {
            self.spill.push(n);
        }
    }

    /// Pushes the children `first` and `first + 1` whose boxes the ray
    /// meets (`hit`: the distance to a node's box), the farther first so
    /// that the nearer is visited first.
    #[inline]
    fn push_hit_children(&mut self, first: u32, hit: impl Fn(u32) -> Option<f64>) {
        let (l, r) = (first, first + 1);
        match (hit(l), hit(r)) {
            (Some(a), Some(b)) if a <= b => {
                self.push(r);
                self.push(l);
            }
            (Some(_), Some(_)) => {
                self.push(l);
                self.push(r);
            }
            (Some(_), None) => self.push(l),
            (None, Some(_)) => self.push(r),
            (None, None) => {}
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<u32> {
        if let Some(n) = self.spill.pop() {
            return Some(n);
        }
        self.len = self.len.checked_sub(1)?;
        Some(self.inline[self.len])
    }
}

/// What a front-to-back walk ([`Bvh::walk_front_to_back`]) does at each node.
pub trait FrontToBack {
    /// What a node passes down to its children.
    type State: Copy;
    /// Whether to enter the node of box `bounds`, and with which state.
    fn enter(&mut self, bounds: &Aabb, state: Self::State) -> Option<Self::State>;
    /// The triangles of a leaf that was entered.
    fn leaf(&mut self, triangles: &[u32], state: Self::State);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math;

    /// Numbers uniform in [0, 1) from `seed` (xorshift64).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Rays aimed at the edges and corners a 40 × 40 floor of quads shares
    /// (its leaves' flat boxes meet there) all hit it through the BVH, and a
    /// glass pane crossed at its diagonal or a corner counts once.
    #[test]
    fn rays_at_shared_edges_hit_through_the_bvh_and_cross_a_pane_once() {
        let n = 40;
        let mut tris = Vec::new();
        for i in 0..n {
            for j in 0..n {
                // Corners computed alike from both sides: the quads share them.
                let (x0, y0) = (i as f64 * 0.37, j as f64 * 0.29);
                let (x1, y1) = ((i + 1) as f64 * 0.37, (j + 1) as f64 * 0.29);
                let c = [
                    DVec3::new(x0, y0, 0.3),
                    DVec3::new(x1, y0, 0.3),
                    DVec3::new(x1, y1, 0.3),
                    DVec3::new(x0, y1, 0.3),
                ];
                tris.push(Triangle::new(c[0], c[1], c[2], 0));
                tris.push(Triangle::new(c[0], c[2], c[3], 0));
            }
        }
        let bvh = Bvh::build(&tris);
        let opaque = [Material::opaque("floor", 0.5)];
        let mut next = uniform(0x9e37_79b9_7f4a_7c15u64);
        for k in 0..20_000 {
            let (i, j) = (1 + (next() * 38.0) as usize, 1 + (next() * 38.0) as usize);
            let (x, y) = (i as f64 * 0.37, j as f64 * 0.29);
            let (x1, y1) = ((i + 1) as f64 * 0.37, (j + 1) as f64 * 0.29);
            let target = match k % 3 {
                0 => DVec3::new(x, y + next() * (y1 - y), 0.3),
                1 => DVec3::new(x + next() * (x1 - x), y, 0.3),
                _ => DVec3::new(x, y, 0.3),
            };
            let origin = DVec3::new(next() * 20.0 - 3.0, next() * 16.0 - 2.0, 1.0 + next() * 9.0);
            let dir = target - origin;
            assert!(
                bvh.closest_hit(&tris, origin, dir, f64::INFINITY).is_some(),
                "a ray from {origin} to {target} missed the floor"
            );
            let tau = bvh.transmittance(&tris, &opaque, origin, dir, f64::INFINITY);
            assert_eq!(tau, 0.0, "a ray from {origin} to {target} passed the floor");
        }
        let glass = [Material::glass("pane", 0.8)];
        let pane = [
            Triangle::new(DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), 0),
            Triangle::new(DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0), DVec3::Y, 0),
        ];
        let bvh = Bvh::build(&pane);
        let through = |target: DVec3| {
            let origin = target + DVec3::new(0.1, -0.2, 1.0);
            bvh.transmittance(&pane, &glass, origin, target - origin, f64::INFINITY)
        };
        let inside = through(DVec3::new(0.7, 0.2, 0.0));
        assert!(inside > 0.7 && inside < 0.81, "{inside}");
        for target in [
            DVec3::new(0.5, 0.5, 0.0),
            DVec3::ZERO,
            DVec3::new(1.0, 1.0, 0.0),
        ] {
            assert!(
                (through(target) - inside).abs() < 1e-12,
                "through {target}: {} against {inside} inside the pane",
                through(target)
            );
        }
    }

    /// Rays aimed at points of the diagonal two triangles share, from many
    /// origins: each meets at least one of them (Möller–Trumbore let about
    /// one in ten of these through).
    #[test]
    fn no_ray_slips_between_two_triangles_through_their_shared_edge() {
        let (a, b, c, d) = (
            DVec3::new(0.0, 0.0, 0.3),
            DVec3::new(7.3, 0.0, 0.3),
            DVec3::new(7.3, 0.0, 3.1),
            DVec3::new(0.0, 0.0, 3.1),
        );
        let pair = [Triangle::new(a, b, c, 0), Triangle::new(a, c, d, 0)];
        let mut next = uniform(0x2545_f491_4f6c_dd1du64);
        for _ in 0..20_000 {
            let on_edge = a + (c - a) * next();
            let origin = DVec3::new(
                next() * 20.0 - 10.0,
                -0.5 - next() * 10.0,
                next() * 8.0 - 4.0,
            );
            let dir = on_edge - origin;
            let hit = pair
                .iter()
                .any(|t| intersect_triangle(t, origin, dir).is_some());
            assert!(hit, "a ray from {origin} through {on_edge} slipped through");
        }
    }

    #[test]
    fn box_faces_point_outwards() {
        let (lo, hi) = (DVec3::new(-1.0, -2.0, 0.0), DVec3::new(1.0, 2.0, 3.0));
        let centre = (lo + hi) / 2.0;
        let mut area = 0.0;
        for t in &(Aabb { min: lo, max: hi }).triangles() {
            let n = (t[1] - t[0]).cross(t[2] - t[0]);
            let c = (t[0] + t[1] + t[2]) / 3.0;
            assert!(n.dot(c - centre) > 0.0, "{t:?}");
            area += n.length() / 2.0;
        }
        assert!((area - 2.0 * (2.0 * 4.0 + 2.0 * 3.0 + 4.0 * 3.0)).abs() < 1e-12);
    }

    fn grid(n: usize) -> Vec<Triangle> {
        let mut tris = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (i as f64, j as f64);
                let z = ((i * 7 + j * 3) % 5) as f64 * 0.1;
                tris.push(Triangle::new(
                    DVec3::new(x, y, z),
                    DVec3::new(x + 1.0, y, z),
                    DVec3::new(x, y + 1.0, z),
                    0,
                ));
            }
        }
        tris
    }

    #[test]
    fn closest_hit_matches_brute_force() {
        let tris = grid(12);
        let bvh = Bvh::build(&tris);
        for k in 0..200 {
            let f = k as f64;
            let origin = DVec3::new((f * 0.37) % 12.0, (f * 0.61) % 12.0, 5.0);
            let dir =
                DVec3::new(math::sin(f * 0.13) * 0.3, math::cos(f * 0.29) * 0.3, -1.0).normalize();
            let brute = tris
                .iter()
                .enumerate()
                .filter_map(|(i, t)| intersect_triangle(t, origin, dir).map(|h| (h.0, i)))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let hit = bvh.closest_hit(&tris, origin, dir, f64::INFINITY);
            assert_eq!(
                hit.map(|h| h.triangle as usize),
                brute.map(|b| b.1),
                "ray {k}"
            );
        }
    }

    /// Shadow rays of any length through a field of opaque and glass
    /// triangles at several heights: the BVH's walk gives what testing
    /// every triangle gives (blocked, or the product of the panes crossed
    /// before the ray ends).
    #[test]
    fn shadow_rays_match_brute_force() {
        let mut tris = grid(12);
        for (k, t) in tris.iter_mut().enumerate() {
            t.material = (k % 3 == 0) as u32;
        }
        let materials = [Material::glass("pane", 0.8), Material::opaque("wall", 0.5)];
        let bvh = Bvh::build(&tris);
        let mut next = uniform(0x2545_f491_4f6c_dd1du64);
        for k in 0..2_000 {
            let origin = DVec3::new(next() * 14.0 - 1.0, next() * 14.0 - 1.0, 0.2 + next() * 2.0);
            let dir = DVec3::new(next() - 0.5, next() - 0.5, -next()).normalize();
            let t_max = next() * 3.0;
            let mut hits: Vec<(f64, usize)> = tris
                .iter()
                .enumerate()
                .filter_map(|(i, t)| intersect_triangle(t, origin, dir).map(|h| (h.0, i)))
                .filter(|h| h.0 < t_max)
                .collect();
            hits.sort_by(|a, b| a.0.total_cmp(&b.0));
            let brute = if hits.iter().any(|h| tris[h.1].material == 1) {
                0.0
            } else {
                let g = super::super::glazing::Glazing::with_normal_transmittance(0.8);
                hits.iter()
                    .map(|h| g.transmittance(dir.dot(tris[h.1].normal())))
                    .product()
            };
            let tau = bvh.transmittance(&tris, &materials, origin, dir, t_max);
            assert_eq!(tau, brute, "ray {k} from {origin} along {dir} to {t_max}");
        }
    }

    /// A walk's stack spills past its inline part and still pops last in,
    /// first out.
    #[test]
    fn node_stack_spills_in_order() {
        let mut stack = NodeStack::default();
        let n = 3 * INLINE_STACK_NODES as u32;
        for k in 0..n {
            stack.push(k);
        }
        for k in (0..n).rev() {
            assert_eq!(stack.pop(), Some(k));
        }
        assert_eq!(stack.pop(), None);
    }

    #[test]
    fn every_triangle_is_in_exactly_one_leaf() {
        let tris = grid(9);
        let bvh = Bvh::build(&tris);
        let mut seen = vec![0; tris.len()];
        for n in bvh.nodes.iter().filter(|n| n.is_leaf()) {
            for &i in bvh.leaf_triangles(n) {
                seen[i as usize] += 1;
                let b = Aabb::of_triangle(&tris[i as usize]);
                assert!(n.bounds.min.cmple(b.min).all() && n.bounds.max.cmpge(b.max).all());
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
    }
}
