//! Elements: how the exitance of the surfaces is represented.
//!
//! Each surface piece is an affine *domain* `p = origin + s·e₁ + t·e₂`: a
//! triangle (s, t ≥ 0, s + t ≤ 1) or a parallelogram (s, t ∈ [0, 1]) made of
//! two coplanar triangles of one material that share a diagonal — the usual
//! way a rectangle (a wall, a window strip, a desk top) comes. A domain small
//! against the patch size is one *constant* value, unless other solids cut
//! it ([`super::buried`]). Any other is cut into a
//! regular grid of base cells (about twice the patch size across; a long
//! thin strip gets few cells across it), each of which may be split in four
//! again where the light changes fast (see [`super::proximity`]).
//!
//! The exitance is quadratic on each leaf cell — through the six corners and
//! edge midpoints of a triangular cell, or the nine nodes of a parallelogram
//! cell (biquadratic) — and continuous: a node that lies inside the edge of a
//! coarser neighbour is not an unknown but follows that edge's quadratic, and
//! nodes on an edge or corner shared by coplanar domains of the same material
//! are one unknown. Quadratics keep the error second order in the cell size
//! even where the light is curved (a corner of a room, a wall next to a
//! window: the value at the edge is the value there, not a mean of patches
//! around it), and their area integrals (Simpson weights) are exact for
//! quadratics.

use crate::math;
use std::collections::HashMap;

use glam::DVec3;

use super::buried::{lit_normal, Solids};
use super::line_index::LineIndex;
use super::regions::{
    edge_key, key as position_key, outline_runs, regions, Region, RegionGrid, RegionShape,
};
use crate::geometry::Triangle;

/// Integer grid coordinates (i, j) at a domain's finest resolution:
/// (s, t) = (i / rᵢ, j / rⱼ).
pub type Coord = (u32, u32);

/// The regular barycentric grid of k × k cells on a triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Subdivision {
    /// Divisions per edge.
    pub k: u32,
}

impl Subdivision {
    /// Index of the up cell at grid cell (i, j), i + j < k (row i holds
    /// k − i up cells and k − i − 1 down cells; the down cell follows).
    fn up(&self, i: u32, j: u32) -> u32 {
        // Σ_{r<i} (2 (k − r) − 1) = i (2k − i).
        i * (2 * self.k - i) + 2 * j
    }

    /// Corners of every cell, in cell order, in grid coordinates.
    pub fn cells(&self) -> Vec<[Coord; 3]> {
        let k = self.k;
        let mut out = Vec::with_capacity((k * k) as usize);
        for i in 0..k {
            for j in 0..k - i {
                out.push([(i, j), (i + 1, j), (i, j + 1)]);
                if i + j + 1 < k {
                    out.push([(i + 1, j), (i + 1, j + 1), (i, j + 1)]);
                }
            }
        }
        out
    }

    /// The cell containing barycentric (u, v), with the point's barycentric
    /// weights over that cell's corners (in the order of [`Self::cells`]).
    pub fn locate(&self, u: f64, v: f64) -> (u32, [f64; 3]) {
        let k = self.k as f64;
        let (x, y) = ((u * k).clamp(0.0, k), (v * k).clamp(0.0, k));
        let mut i = (x.floor() as u32).min(self.k - 1);
        let mut j = (y.floor() as u32).min(self.k - 1);
        // On the hypotenuse (x + y = k) the cell may fall outside: pull it back.
        while i + j > self.k - 1 {
            if i > 0 {
                i -= 1;
            } else {
                j -= 1;
            }
        }
        let (fx, fy) = (x - i as f64, y - j as f64);
        if fx + fy <= 1.0 || i + j + 1 >= self.k {
            (self.up(i, j), [1.0 - fx - fy, fx, fy])
        } else {
            // Down cell with corners (i+1, j), (i+1, j+1), (i, j+1).
            (self.up(i, j) + 1, [1.0 - fy, fx + fy - 1.0, 1.0 - fx])
        }
    }
}

/// The shape of a domain and its base grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A triangle with k₀ × k₀ base cells.
    Triangle { k0: u32 },
    /// A parallelogram with nₛ × nₜ base cells.
    Parallelogram { ns: u32, nt: u32 },
}

/// One affine surface piece (see the module docs).
#[derive(Clone, Copy, Debug)]
pub struct Domain {
    pub shape: Shape,
    /// Corners: a triangle's vertices a, b, c (s along b − a, t along
    /// c − a), or a parallelogram's a, b, d, c (d = b + c − a).
    corners: [DVec3; 4],
    origin: DVec3,
    e1: DVec3,
    e2: DVec3,
    /// Rows of the map from p − origin to (s, t).
    to_s: DVec3,
    to_t: DVec3,
    /// Finest grid resolution along s and t.
    ri: u32,
    rj: u32,
    pub max_level: u32,
    first_cell: u32,
    /// Base cells, numbered from `first_cell`.
    base_cells: u32,
    /// A parallelogram's base lines ([`Elements::grids`]), or [`NO_GRID`].
    grid: u32,
    material: u32,
    /// Canonical unit normal; side 0 faces it.
    pub normal: DVec3,
    /// The side (canonical numbering) inside a closed shell, if any.
    inside: Option<u8>,
    triangle: u32,
    /// Its scene triangles: `Elements::members[start..end]`.
    members: (u32, u32),
    pub area_m2: f64,
}

/// A domain without base lines (a triangle).
const NO_GRID: u32 = u32::MAX;

/// A parallelogram domain's base lines and which of its base cells exist:
/// uniform and all of them for a plain parallelogram, the lines through a
/// region's corners subdivided, and only the cells inside it, for a grid
/// region ([`super::regions`]).
#[derive(Clone, Debug, Default)]
pub struct BaseGrid {
    /// The ns + 1 lines s = const, from 0 to 1.
    s: Vec<f64>,
    /// The nt + 1 lines t = const, from 0 to 1.
    t: Vec<f64>,
    /// Per base cell (row-major: t, then s), its cell, or [`NO_CHILD`].
    base: Vec<u32>,
    /// Uniform lines and every cell present.
    plain: bool,
    /// Where to start counting the lines at or below a coordinate
    /// ([`LineIndex`]), for `s` and `t`.
    s_index: LineIndex,
    t_index: LineIndex,
}

impl BaseGrid {
    fn new(s: Vec<f64>, t: Vec<f64>, base: Vec<u32>, plain: bool) -> BaseGrid {
        BaseGrid {
            s_index: LineIndex::new(&s),
            t_index: LineIndex::new(&t),
            s,
            t,
            base,
            plain,
        }
    }

    /// Line `i` of the finest grid (`scale` finest steps a base cell).
    fn at(lines: &[f64], i: u32, scale: u32) -> f64 {
        let (c, r) = ((i / scale) as usize, i % scale);
        if r == 0 {
            lines[c]
        } else {
            lines[c] + (lines[c + 1] - lines[c]) * (r as f64 / scale as f64)
        }
    }

    /// The base cells beside finest line `i` (`None` past the edge): the
    /// one it crosses, or the two on either side of a base line.
    fn beside(i: u32, scale: u32, n: usize) -> ([Option<usize>; 2], usize) {
        let c = (i / scale) as usize;
        if !i.is_multiple_of(scale) {
            ([Some(c), None], 1)
        } else {
            ([c.checked_sub(1), (c < n).then_some(c)], 2)
        }
    }

    /// Whether the finest grid point (i, j) lies on the outline: a base cell
    /// around it is missing or past the edge.
    fn on_outline(&self, (i, j): Coord, scale: u32) -> bool {
        let (ns, nt) = (self.s.len() - 1, self.t.len() - 1);
        let ((cols, nc), (rows, nr)) = (Self::beside(i, scale, ns), Self::beside(j, scale, nt));
        cols[..nc].iter().any(|c| {
            rows[..nr].iter().any(|r| match (c, r) {
                (Some(c), Some(r)) => self.base[r * ns + c] == NO_CHILD,
                _ => true,
            })
        })
    }

    /// The base cell holding (s, t) and the point's position in it, both in
    /// [0, 1]; a point in a missing cell (by rounding, at the outline) goes
    /// to the nearest cell present.
    fn locate(&self, s: f64, t: f64, e1_m: f64, e2_m: f64) -> (u32, f64, f64) {
        let (ns, nt) = (self.s.len() - 1, self.t.len() - 1);
        let slab = |lines: &[f64], index: &LineIndex, x: f64, n: usize| {
            index
                .count_at_or_below(lines, x)
                .saturating_sub(1)
                .min(n - 1)
        };
        let (c, r) = (
            slab(&self.s, &self.s_index, s, ns),
            slab(&self.t, &self.t_index, t, nt),
        );
        let mut best = (f64::INFINITY, c, r);
        if self.base[r * ns + c] != NO_CHILD {
            best = (0.0, c, r);
        } else {
            for (rr, cc) in (0..nt).flat_map(|rr| (0..ns).map(move |cc| (rr, cc))) {
                if self.base[rr * ns + cc] == NO_CHILD {
                    continue;
                }
                let gap = |x: f64, lo: f64, hi: f64| (lo - x).max(x - hi).max(0.0);
                let ds = gap(s, self.s[cc], self.s[cc + 1]) * e1_m;
                let dt = gap(t, self.t[rr], self.t[rr + 1]) * e2_m;
                let d = ds * ds + dt * dt;
                if d < best.0 {
                    best = (d, cc, rr);
                }
            }
        }
        let (_, c, r) = best;
        let frac = |x: f64, lo: f64, hi: f64| ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
        (
            self.base[r * ns + c],
            frac(s, self.s[c], self.s[c + 1]),
            frac(t, self.t[r], self.t[r + 1]),
        )
    }
}

impl Domain {
    #[inline]
    fn st(&self, p: DVec3) -> (f64, f64) {
        let d = p - self.origin;
        (d.dot(self.to_s), d.dot(self.to_t))
    }

    /// The finest grid steps per base cell.
    fn scale(&self) -> u32 {
        1u32 << (self.max_level + 1)
    }

    /// World position of grid point `c` of a triangle or a plain
    /// parallelogram, and whether it lies on the boundary.
    fn plain_position(&self, (i, j): Coord) -> (DVec3, bool) {
        let [a, b, x, y] = self.corners;
        let (ri, rj) = (self.ri, self.rj);
        match self.shape {
            Shape::Triangle { .. } => {
                // Corners a, b, c = x.
                if j == 0 {
                    return (edge_point(a, b, i, ri), true);
                }
                if i == 0 {
                    return (edge_point(a, x, j, rj), true);
                }
                if i + j == ri {
                    return (edge_point(b, x, j, ri), true);
                }
            }
            Shape::Parallelogram { .. } => {
                // Corners a, b, d = x, c = y.
                if j == 0 {
                    return (edge_point(a, b, i, ri), true);
                }
                if j == rj {
                    return (edge_point(y, x, i, ri), true);
                }
                if i == 0 {
                    return (edge_point(a, y, j, rj), true);
                }
                if i == ri {
                    return (edge_point(b, x, j, rj), true);
                }
            }
        }
        let (s, t) = (i as f64 / ri as f64, j as f64 / rj as f64);
        (self.origin + self.e1 * s + self.e2 * t, false)
    }
}

/// How one scene triangle's exitance is represented.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Element {
    /// Never lit (glass): luminance 0.
    None,
    /// One value for the whole triangle (or its parallelogram): `point`.
    Constant { point: u32 },
    /// Quadratic on the leaf cells of `domain`.
    Cells { domain: u32 },
}

/// One cell of a domain's tree: a triangle (corners 0–2; nodes 0–2 corners,
/// 3–5 edge midpoints 01, 12, 20) or a parallelogram (corners 0–3 around;
/// nodes 0–3 corners, 4–7 edge midpoints 01, 12, 23, 30, 8 centre).
#[derive(Clone, Copy, Debug)]
pub struct Cell {
    pub corners: [Coord; 4],
    pub level: u32,
    pub domain: u32,
    /// First of the four children, or `NO_CHILD`.
    pub children: u32,
    pub points: [u32; 9],
}

pub const NO_CHILD: u32 = u32::MAX;

impl Cell {
    fn quad(&self) -> bool {
        self.points[8] != u32::MAX
    }

    fn corner_count(&self) -> usize {
        if self.quad() {
            4
        } else {
            3
        }
    }

    /// Edge `e`: its end corners and the node indices of (end, midpoint, end).
    fn edge(&self, e: usize) -> (Coord, Coord, [u32; 3]) {
        let n = self.corner_count();
        let (a, b) = (e, (e + 1) % n);
        (
            self.corners[a],
            self.corners[b],
            [self.points[a], self.points[n + e], self.points[b]],
        )
    }
}

/// A surface point where the exitance is defined (a grid node).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    /// Where the kernel is run (the grid node, moved a hair into its domain
    /// when it lies on an edge, so that it is never exactly on the plane of
    /// the surface across that edge).
    pub point: DVec3,
    /// The canonical unit normal of the node's plane: side 0 faces it.
    pub normal: DVec3,
    /// The integral of the node's basis function over its surface (m²): the
    /// area integral of a field is Σ value · area.
    pub area_m2: f64,
    /// Index of the (first) scene triangle the node belongs to.
    pub triangle: u32,
    /// The side (0 or 1) that faces the inside of a closed shell, when every
    /// triangle of the node belongs to one (see [`crate::geometry::closed`]).
    pub inside: Option<u8>,
}

/// All elements of a scene, while they are being refined and once done.
#[derive(Clone, Debug, Default)]
pub struct Elements {
    /// Per scene triangle.
    pub elements: Vec<Element>,
    /// Per scene triangle: its normal points against the canonical normal of
    /// its plane (then its front is side 1 of its nodes).
    pub flipped: Vec<bool>,
    pub domains: Vec<Domain>,
    /// The base lines of parallelogram domains.
    grids: Vec<BaseGrid>,
    /// The scene triangles of the domains, domain by domain.
    members: Vec<u32>,
    /// Per scene triangle, the width of the surface it is part of (m): its
    /// region's area over its diagonal (`surface_width` in this module).
    pub widths_m: Vec<f64>,
    /// Per scene triangle and edge k (vertex k to k + 1): the straight run
    /// of its surface's outline the edge lies on, if it is on the outline
    /// ([`super::regions::outline_runs`]).
    pub outline: Vec<[Option<[DVec3; 2]>; 3]>,
    pub cells: Vec<Cell>,
    /// Every grid point made so far (refinement may leave some hanging).
    pub points: Vec<Node>,
    /// Per point, once finished: its value as a combination of unknowns,
    /// `combos[combo_start[p]..combo_start[p + 1]]`.
    combo_start: Vec<u32>,
    combos: Vec<(u32, f64)>,
    /// The unknowns: points that are not hanging.
    pub nodes: Vec<Node>,
    /// (position, material) → points there (coplanar ones weld).
    registry: HashMap<([u64; 3], u32), Vec<u32>>,
    /// Constant elements: (point, area).
    constants: Vec<(u32, f64)>,
    /// Per point: the domain that made it, and whether it is on its boundary.
    owners: Vec<(u32, bool)>,
}

/// Fraction of the way to the domain's centroid (or its cell's centre,
/// see [`Elements::inset_target`]) by which a node on an edge is moved for
/// its kernel run.
const EDGE_INSET: f64 = 1e-4;
/// Coplanar triangles share nodes when their unit normals agree this closely.
const WELD_NORMAL_DOT: f64 = 1.0 - 1e-9;
/// Two triangles form a parallelogram when the far vertices' sum matches the
/// shared edge's within this fraction of the size.
const PARALLELOGRAM_TOLERANCE: f64 = 1e-6;

/// The normal up to sign, made unique: its largest component positive.
pub fn canonical_normal(n: DVec3) -> DVec3 {
    let a = n.abs();
    let c = if a.x >= a.y && a.x >= a.z {
        n.x
    } else if a.y >= a.z {
        n.y
    } else {
        n.z
    };
    if c < 0.0 {
        -n
    } else {
        n
    }
}

fn lex_less(a: DVec3, b: DVec3) -> bool {
    a.x.total_cmp(&b.x)
        .then(a.y.total_cmp(&b.y))
        .then(a.z.total_cmp(&b.z))
        .is_lt()
}

/// Point `t` of `k` steps along the edge p → q, computed the same way from
/// both domains that share the edge (so that shared nodes weld exactly).
fn edge_point(p: DVec3, q: DVec3, t: u32, k: u32) -> DVec3 {
    let (lo, hi, s) = if lex_less(p, q) {
        (p, q, t)
    } else {
        (q, p, k - t)
    };
    if s == 0 {
        lo
    } else if s == k {
        hi
    } else {
        lo + (hi - lo) * (s as f64 / k as f64)
    }
}

fn mid(a: Coord, b: Coord) -> Coord {
    ((a.0 + b.0) / 2, (a.1 + b.1) / 2)
}

/// Quadratic Lagrange basis on nodes 0, ½, 1.
#[inline]
fn lagrange(x: f64) -> [f64; 3] {
    [
        (1.0 - x) * (1.0 - 2.0 * x),
        4.0 * x * (1.0 - x),
        x * (2.0 * x - 1.0),
    ]
}

/// The quadratic shape functions of a triangle cell at barycentric `l`:
/// corners 0–2, then the midpoints of edges 01, 12 and 20.
#[inline]
fn triangle_weights(l: [f64; 3]) -> [f64; 9] {
    [
        l[0] * (2.0 * l[0] - 1.0),
        l[1] * (2.0 * l[1] - 1.0),
        l[2] * (2.0 * l[2] - 1.0),
        4.0 * l[0] * l[1],
        4.0 * l[1] * l[2],
        4.0 * l[2] * l[0],
        0.0,
        0.0,
        0.0,
    ]
}

/// The biquadratic shape functions of a parallelogram cell at local (x, y)
/// ∈ [0, 1]²: corners (0,0) (1,0) (1,1) (0,1), midpoints of the edges
/// along them, centre.
#[inline]
fn quad_weights(x: f64, y: f64) -> [f64; 9] {
    let (a, b) = (lagrange(x), lagrange(y));
    [
        a[0] * b[0],
        a[2] * b[0],
        a[2] * b[2],
        a[0] * b[2],
        a[1] * b[0],
        a[2] * b[1],
        a[1] * b[2],
        a[0] * b[1],
        a[1] * b[1],
    ]
}

/// The affine map from world points to a leaf cell's local coordinates
/// (barycentric l₁, l₂ of a triangle cell; x, y ∈ [0, 1] of a
/// parallelogram cell), for its shape functions at many of its points
/// ([`Elements::leaf_map`]).
#[derive(Clone, Copy, Debug)]
pub struct LeafMap {
    rows: [DVec3; 2],
    offsets: [f64; 2],
    triangle: bool,
}

impl LeafMap {
    /// The shape weights at world point `p` of the leaf (as
    /// [`Elements::shape_at`]), its local coordinates clamped into the
    /// leaf; `None` where `p` lies farther than [`HINT_SLACK`] outside it.
    #[inline]
    pub fn weights(&self, p: DVec3) -> Option<[f64; 9]> {
        let u = self.rows[0].dot(p) + self.offsets[0];
        let v = self.rows[1].dot(p) + self.offsets[1];
        let inside = |x: f64| (-HINT_SLACK..=1.0 + HINT_SLACK).contains(&x);
        if self.triangle {
            if !(inside(u) && inside(v) && inside(1.0 - u - v)) {
                return None;
            }
            let (u, v) = (u.clamp(0.0, 1.0), v.clamp(0.0, 1.0));
            let sum = u + v;
            let (u, v) = if sum > 1.0 {
                (u / sum, v / sum)
            } else {
                (u, v)
            };
            Some(triangle_weights([1.0 - u - v, u, v]))
        } else {
            if !(inside(u) && inside(v)) {
                return None;
            }
            Some(quad_weights(u.clamp(0.0, 1.0), v.clamp(0.0, 1.0)))
        }
    }
}

/// How a domain is represented at patch size h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sizing {
    /// Node spacing of the base cells (m).
    pub patch_size_m: f64,
    /// Most splits of a base cell.
    pub max_level: u32,
    /// Domains smaller than this fraction of h² (a desk leg's side, the edge
    /// of a desk top) are one constant value.
    pub constant_area_fraction: f64,
    /// Most base cells along a side.
    pub max_cells: u32,
}

fn longest_edge(t: &Triangle) -> f64 {
    let [a, b, c] = t.vertices;
    (b - a).length().max((c - b).length()).max((a - c).length())
}

/// Pairs of triangles that form parallelograms (same material, coplanar,
/// sharing the diagonal): per triangle, its partner and the corners
/// [a, b, c, d], a the far vertex of the first of the pair, b–c the
/// diagonal and d = b + c − a the far vertex of the second.
fn parallelograms(triangles: &[Triangle], usable: &[bool]) -> Vec<Option<(u32, [DVec3; 4])>> {
    let mut partner: Vec<Option<(u32, [DVec3; 4])>> = vec![None; triangles.len()];
    let mut by_edge: HashMap<([u64; 3], [u64; 3]), Vec<u32>> = HashMap::new();
    for (ti, t) in triangles.iter().enumerate() {
        if !usable[ti] {
            continue;
        }
        let v = t.vertices;
        for e in 0..3 {
            by_edge
                .entry(edge_key(v[e], v[(e + 1) % 3]))
                .or_default()
                .push(ti as u32);
        }
    }
    for (ti, t) in triangles.iter().enumerate() {
        if !usable[ti] || partner[ti].is_some() {
            continue;
        }
        let v = t.vertices;
        // Edges longest first: a rectangle's diagonal is its longest edge.
        let mut order = [0usize, 1, 2];
        order.sort_by(|&x, &y| {
            let lx = (v[(x + 1) % 3] - v[x]).length();
            let ly = (v[(y + 1) % 3] - v[y]).length();
            ly.total_cmp(&lx).then(x.cmp(&y))
        });
        let n = t.normal();
        let size = longest_edge(t);
        'edges: for e in order {
            let (b, c, a) = (v[e], v[(e + 1) % 3], v[(e + 2) % 3]);
            let Some(list) = by_edge.get(&edge_key(b, c)) else {
                continue;
            };
            for &u in list {
                let u = u as usize;
                if u == ti
                    || partner[u].is_some()
                    || triangles[u].material != t.material
                    || triangles[u].normal().dot(n).abs() <= WELD_NORMAL_DOT
                {
                    continue;
                }
                let Some(&d) = triangles[u].vertices.iter().find(|&&p| {
                    position_key(p) != position_key(b) && position_key(p) != position_key(c)
                }) else {
                    continue;
                };
                if (a + d - b - c).length() > PARALLELOGRAM_TOLERANCE * size {
                    continue;
                }
                partner[ti] = Some((u as u32, [a, b, c, d]));
                partner[u] = Some((ti as u32, [a, b, c, d]));
                break 'edges;
            }
        }
    }
    partner
}

/// How wide the surface of triangle `k` of `region` is: its area over its
/// diagonal — for a rectangle a × b, ab / √(a² + b²), the height of each
/// of its two triangles over their common diagonal; for a triangle, its
/// height over its longest edge. Triangles of a loose region are measured
/// on their own.
fn surface_width(triangles: &[Triangle], region: &Region, k: usize) -> f64 {
    let area: f64 = region
        .triangles
        .iter()
        .map(|&t| triangles[t as usize].area_m2())
        .sum();
    match &region.shape {
        RegionShape::Triangle([a, b, c]) => {
            2.0 * area
                / (*b - *a)
                    .length()
                    .max((*c - *b).length())
                    .max((*a - *c).length())
        }
        RegionShape::Grid(g) => area / (g.e1 + g.e2).length().max((g.e1 - g.e2).length()),
        RegionShape::Loose | RegionShape::Buried => {
            2.0 * triangles[k].area_m2() / longest_edge(&triangles[k])
        }
    }
}

/// Base cells along a side of `length_m`: about two patch sizes each.
fn cells_along(length_m: f64, sizing: &Sizing) -> u32 {
    ((length_m / (2.0 * sizing.patch_size_m)).ceil() as u32).clamp(1, sizing.max_cells)
}

fn uniform_lines(n: u32) -> Vec<f64> {
    (0..=n).map(|k| k as f64 / n as f64).collect()
}

fn uniform_grid(ns: u32, nt: u32) -> BaseGrid {
    BaseGrid::new(
        uniform_lines(ns),
        uniform_lines(nt),
        vec![0; (ns * nt) as usize],
        true,
    )
}

/// A grid region's corners (a, b, d, c) and base grid: each slab between
/// two corner lines is cut into [`cells_along`] its width.
fn base_grid(g: &RegionGrid, sizing: &Sizing) -> ([DVec3; 4], BaseGrid) {
    let subdivide = |lines: &[f64], length_m: f64| {
        let mut out = vec![0.0];
        for w in lines.windows(2) {
            let n = cells_along((w[1] - w[0]) * length_m, sizing);
            out.extend((1..=n).map(|k| {
                if k == n {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * (k as f64 / n as f64)
                }
            }));
        }
        out
    };
    let (s, t) = (
        subdivide(&g.s_lines, g.e1.length()),
        subdivide(&g.t_lines, g.e2.length()),
    );
    let (ns_slabs, _) = g.slabs();
    let slab_of = |lines: &[f64], x: f64| lines.partition_point(|&l| l <= x).saturating_sub(1);
    let mut base = Vec::with_capacity((s.len() - 1) * (t.len() - 1));
    for j in 0..t.len() - 1 {
        let row = slab_of(&g.t_lines, 0.5 * (t[j] + t[j + 1]));
        for i in 0..s.len() - 1 {
            let col = slab_of(&g.s_lines, 0.5 * (s[i] + s[i + 1]));
            base.push(if g.inside[row * ns_slabs + col] {
                0
            } else {
                NO_CHILD
            });
        }
    }
    let plain = g.inside.len() == 1;
    let o = g.origin;
    (
        [o, o + g.e1, o + g.e1 + g.e2, o + g.e2],
        BaseGrid::new(s, t, base, plain),
    )
}

impl Elements {
    /// Lays out the base elements. `opaque[t]` marks the triangles that
    /// reflect; `inside[t]` is `Some(front_is_inside)` for triangles of
    /// closed shells. Coplanar pieces of one surface are laid out as the
    /// surface they make ([`super::regions`]), without the parts inside or
    /// against other `solids` ([`super::buried`]) when those are given;
    /// `sizing_of(t)` sizes the surface of scene triangle `t`.
    pub fn new(
        triangles: &[Triangle],
        opaque: &[bool],
        inside: &[Option<bool>],
        sizing_of: &dyn Fn(usize) -> Sizing,
        solids: Option<&Solids<'_>>,
    ) -> Elements {
        let mut out = Elements {
            elements: vec![Element::None; triangles.len()],
            ..Default::default()
        };
        for t in triangles {
            let n = t.normal();
            out.flipped.push(n.dot(canonical_normal(n)) < 0.0);
        }
        let inside_of: Vec<Option<u8>> = (0..triangles.len())
            .map(|k| inside[k].map(|front| (front == out.flipped[k]) as u8))
            .collect();
        let class: Vec<Option<(u32, Option<u8>)>> = (0..triangles.len())
            .map(|k| opaque[k].then_some((triangles[k].material, inside_of[k])))
            .collect();
        let mut loose = vec![false; triangles.len()];
        out.widths_m = vec![0.0; triangles.len()];
        out.outline = vec![[None; 3]; triangles.len()];
        let mut regions = regions(triangles, &class);
        if let Some(solids) = solids {
            let lit_normal: Vec<Option<DVec3>> = regions
                .iter()
                .map(|r| {
                    let first = r.triangles[0] as usize;
                    lit_normal(
                        canonical_normal(triangles[first].normal()),
                        inside_of[first],
                    )
                })
                .collect();
            solids.cut_regions(&mut regions, &lit_normal);
        }
        for region in regions {
            let members: Vec<usize> = region.triangles.iter().map(|&t| t as usize).collect();
            for (&k, runs) in members.iter().zip(outline_runs(triangles, &region)) {
                out.widths_m[k] = surface_width(triangles, &region, k);
                out.outline[k] = runs;
            }
            let side = inside_of[members[0]];
            // A region's triangles touch, so they share one neighbourhood.
            let sizing = sizing_of(members[0]);
            match region.shape {
                RegionShape::Triangle([a, b, c]) => {
                    let longest = (b - a).length().max((c - b).length()).max((a - c).length());
                    let k0 = cells_along(longest, &sizing);
                    let shape = Shape::Triangle { k0 };
                    out.add_domain(
                        triangles,
                        &members,
                        [a, b, c, c],
                        shape,
                        None,
                        side,
                        &sizing,
                    );
                }
                RegionShape::Grid(g) => {
                    let (corners, grid) = base_grid(&g, &sizing);
                    // A face other solids cross is never one value: its
                    // light changes where they do.
                    let sizing = if g.cut {
                        Sizing {
                            constant_area_fraction: 0.0,
                            ..sizing
                        }
                    } else {
                        sizing
                    };
                    let shape = Shape::Parallelogram {
                        ns: (grid.s.len() - 1) as u32,
                        nt: (grid.t.len() - 1) as u32,
                    };
                    out.add_domain(
                        triangles,
                        &members,
                        corners,
                        shape,
                        Some(grid),
                        side,
                        &sizing,
                    );
                }
                RegionShape::Loose => members.iter().for_each(|&k| loose[k] = true),
                // Never lit: its triangles keep no elements.
                RegionShape::Buried => {}
            }
        }
        let pairs = parallelograms(triangles, &loose);
        for ti in 0..triangles.len() {
            if !loose[ti] || out.elements[ti] != Element::None {
                continue;
            }
            let sizing = sizing_of(ti);
            match pairs[ti] {
                Some((u, [a, b, c, d])) => {
                    let (ns, nt) = (
                        cells_along((b - a).length(), &sizing),
                        cells_along((c - a).length(), &sizing),
                    );
                    let side = if inside_of[ti] == inside_of[u as usize] {
                        inside_of[ti]
                    } else {
                        None
                    };
                    let grid = uniform_grid(ns, nt);
                    let shape = Shape::Parallelogram { ns, nt };
                    out.add_domain(
                        triangles,
                        &[ti, u as usize],
                        [a, b, d, c],
                        shape,
                        Some(grid),
                        side,
                        &sizing,
                    );
                }
                None => {
                    let [a, b, c] = triangles[ti].vertices;
                    let shape = Shape::Triangle {
                        k0: cells_along(longest_edge(&triangles[ti]), &sizing),
                    };
                    out.add_domain(
                        triangles,
                        &[ti],
                        [a, b, c, c],
                        shape,
                        None,
                        inside_of[ti],
                        &sizing,
                    );
                }
            }
        }
        out
    }

    /// Adds the domain of the scene triangles `members` (their union is the
    /// shape with `corners`), or one constant value if it is small.
    #[allow(clippy::too_many_arguments)]
    fn add_domain(
        &mut self,
        triangles: &[Triangle],
        members: &[usize],
        corners: [DVec3; 4],
        shape: Shape,
        grid: Option<BaseGrid>,
        inside_side: Option<u8>,
        sizing: &Sizing,
    ) {
        let h = sizing.patch_size_m;
        let first = &triangles[members[0]];
        let canon = canonical_normal(first.normal());
        let area: f64 = members.iter().map(|&k| triangles[k].area_m2()).sum();
        if area < sizing.constant_area_fraction * h * h {
            let point = self.points.len() as u32;
            let centre = members.iter().fold(DVec3::ZERO, |acc, &k| {
                acc + triangles[k].centroid() * triangles[k].area_m2()
            }) / area;
            self.points.push(Node {
                point: centre,
                normal: canon,
                area_m2: 0.0,
                triangle: members[0] as u32,
                inside: inside_side,
            });
            self.owners.push((u32::MAX, false));
            for &k in members {
                self.elements[k] = Element::Constant { point };
            }
            self.constants.push((point, area));
            return;
        }
        let origin = corners[0];
        let (e1, e2) = match shape {
            Shape::Triangle { .. } => (corners[1] - origin, corners[2] - origin),
            Shape::Parallelogram { .. } => (corners[1] - origin, corners[3] - origin),
        };
        let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let inv = 1.0 / (d11 * d22 - d12 * d12);
        let scale = 1u32 << (sizing.max_level + 1);
        let (ri, rj) = match shape {
            Shape::Triangle { k0 } => (k0 * scale, k0 * scale),
            Shape::Parallelogram { ns, nt } => (ns * scale, nt * scale),
        };
        let di = self.domains.len() as u32;
        let member_start = self.members.len() as u32;
        self.members.extend(members.iter().map(|&k| k as u32));
        let mut domain = Domain {
            shape,
            corners,
            origin,
            e1,
            e2,
            to_s: (e1 * d22 - e2 * d12) * inv,
            to_t: (e2 * d11 - e1 * d12) * inv,
            ri,
            rj,
            max_level: sizing.max_level,
            first_cell: self.cells.len() as u32,
            base_cells: 0,
            grid: NO_GRID,
            material: first.material,
            normal: canon,
            inside: inside_side,
            triangle: members[0] as u32,
            members: (member_start, self.members.len() as u32),
            area_m2: area,
        };
        if let Some(mut g) = grid {
            // Base cells are made in row order; note each one's index.
            let present = g.base.iter_mut().filter(|b| **b != NO_CHILD);
            for (next, b) in (domain.first_cell..).zip(present) {
                *b = next;
            }
            domain.grid = self.grids.len() as u32;
            self.grids.push(g);
        }
        self.domains.push(domain);
        for &k in members {
            self.elements[k] = Element::Cells { domain: di };
        }
        match shape {
            Shape::Triangle { k0 } => {
                for c in (Subdivision { k: k0 }).cells() {
                    let c = c.map(|(i, j)| (i * scale, j * scale));
                    self.push_cell(di, [c[0], c[1], c[2], c[2]], false, 0);
                }
            }
            Shape::Parallelogram { ns, nt } => {
                for j in 0..nt {
                    for i in 0..ns {
                        let g = &self.grids[domain.grid as usize];
                        if g.base[(j * ns + i) as usize] == NO_CHILD {
                            continue;
                        }
                        let (i0, j0, i1, j1) =
                            (i * scale, j * scale, (i + 1) * scale, (j + 1) * scale);
                        self.push_cell(di, [(i0, j0), (i1, j0), (i1, j1), (i0, j1)], true, 0);
                    }
                }
            }
        }
        self.domains[di as usize].base_cells = self.cells.len() as u32 - domain.first_cell;
    }

    /// World position of grid point `c` of domain `di`, and whether it lies
    /// on the domain's boundary.
    fn position(&self, di: u32, c: Coord) -> (DVec3, bool) {
        let d = &self.domains[di as usize];
        if d.grid == NO_GRID || self.grids[d.grid as usize].plain {
            return d.plain_position(c);
        }
        let g = &self.grids[d.grid as usize];
        let scale = d.scale();
        let (s, t) = (
            BaseGrid::at(&g.s, c.0, scale),
            BaseGrid::at(&g.t, c.1, scale),
        );
        (d.origin + d.e1 * s + d.e2 * t, g.on_outline(c, scale))
    }

    /// The point at grid coordinate `c` of domain `di`, made if new. Points
    /// of other domains weld only on both boundaries, between coplanar
    /// domains of one material with the same inside (never where coplanar
    /// faces overlap, as a desk leg's top on the desk's underside).
    fn point_at(&mut self, di: u32, c: Coord, centre: DVec3) -> u32 {
        let (p, edge) = self.position(di, c);
        let d = &self.domains[di as usize];
        let (canon, inside, triangle) = (d.normal, d.inside, d.triangle);
        let list = self
            .registry
            .entry((position_key(p), d.material))
            .or_default();
        if let Some(&u) = list.iter().find(|&&u| {
            let (owner, boundary) = self.owners[u as usize];
            let node = &self.points[u as usize];
            owner == di
                || (edge
                    && boundary
                    && node.inside == inside
                    && node.normal.dot(canon) > WELD_NORMAL_DOT)
        }) {
            return u;
        }
        let id = self.points.len() as u32;
        list.push(id);
        let point = if edge {
            p + (self.inset_target(di, centre) - p) * EDGE_INSET
        } else {
            p
        };
        self.points.push(Node {
            point,
            normal: canon,
            area_m2: 0.0,
            triangle,
            inside,
        });
        self.owners.push((di, edge));
        id
    }

    /// Where a node on the edge of domain `di` is moved towards for its
    /// kernel run: the domain's centre, or for a region with holes or
    /// notches (whose centre may lie outside it, beyond a wall standing on
    /// its edge) the centre of the cell that made the node.
    fn inset_target(&self, di: u32, cell_centre: DVec3) -> DVec3 {
        let d = &self.domains[di as usize];
        match d.shape {
            Shape::Triangle { .. } => d.origin + (d.e1 + d.e2) / 3.0,
            Shape::Parallelogram { .. } if self.grids[d.grid as usize].plain => {
                d.origin + (d.e1 + d.e2) * 0.5
            }
            Shape::Parallelogram { .. } => cell_centre,
        }
    }

    fn push_cell(&mut self, domain: u32, corners: [Coord; 4], quad: bool, level: u32) -> u32 {
        let mut points = [u32::MAX; 9];
        if quad {
            let [c0, c1, c2, c3] = corners;
            let coords = [
                c0,
                c1,
                c2,
                c3,
                mid(c0, c1),
                mid(c1, c2),
                mid(c2, c3),
                mid(c3, c0),
                mid(c0, c2),
            ];
            let centre = self.position(domain, mid(c0, c2)).0;
            for (k, c) in coords.into_iter().enumerate() {
                points[k] = self.point_at(domain, c, centre);
            }
        } else {
            let [c0, c1, c2, _] = corners;
            let coords = [c0, c1, c2, mid(c0, c1), mid(c1, c2), mid(c2, c0)];
            let centre = [c0, c1, c2]
                .iter()
                .fold(DVec3::ZERO, |acc, &c| acc + self.position(domain, c).0)
                / 3.0;
            for (k, c) in coords.into_iter().enumerate() {
                points[k] = self.point_at(domain, c, centre);
            }
        }
        self.cells.push(Cell {
            corners,
            level,
            domain,
            children: NO_CHILD,
            points,
        });
        (self.cells.len() - 1) as u32
    }

    /// Splits leaf `cell` into four; returns the first child.
    pub fn split(&mut self, cell: u32) -> u32 {
        let c = self.cells[cell as usize];
        let level = c.level + 1;
        let first = if c.quad() {
            let [c0, c1, c2, c3] = c.corners;
            let (m01, m12, m23, m30, m) = (
                mid(c0, c1),
                mid(c1, c2),
                mid(c2, c3),
                mid(c3, c0),
                mid(c0, c2),
            );
            let first = self.push_cell(c.domain, [c0, m01, m, m30], true, level);
            self.push_cell(c.domain, [m01, c1, m12, m], true, level);
            self.push_cell(c.domain, [m30, m, m23, c3], true, level);
            self.push_cell(c.domain, [m, m12, c2, m23], true, level);
            first
        } else {
            let [c0, c1, c2, _] = c.corners;
            let (m01, m12, m20) = (mid(c0, c1), mid(c1, c2), mid(c2, c0));
            let first = self.push_cell(c.domain, [c0, m01, m20, m20], false, level);
            self.push_cell(c.domain, [m01, c1, m12, m12], false, level);
            self.push_cell(c.domain, [m20, m12, c2, c2], false, level);
            self.push_cell(c.domain, [m12, m20, m01, m01], false, level);
            first
        };
        self.cells[cell as usize].children = first;
        first
    }

    /// The scene triangles of domain `d`.
    pub fn domain_triangles(&self, d: u32) -> &[u32] {
        let (start, end) = self.domains[d as usize].members;
        &self.members[start as usize..end as usize]
    }

    /// All leaf cells, domain by domain.
    pub fn leaves(&self) -> Vec<u32> {
        (0..self.domains.len())
            .flat_map(|d| self.leaves_of(d))
            .collect()
    }

    fn leaves_of(&self, di: usize) -> Vec<u32> {
        let d = &self.domains[di];
        let mut out = Vec::new();
        let mut stack: Vec<u32> = (d.first_cell..d.first_cell + d.base_cells).rev().collect();
        while let Some(c) = stack.pop() {
            let ch = self.cells[c as usize].children;
            if ch == NO_CHILD {
                out.push(c);
            } else {
                stack.extend((ch..ch + 4).rev());
            }
        }
        out
    }

    /// The cell as world triangles (one, or two for a parallelogram), its
    /// canonical normal and the sides (canonical numbering) not inside a
    /// closed shell.
    pub fn cell_geometry(&self, cell: u32) -> (Vec<[DVec3; 3]>, DVec3, [bool; 2]) {
        let c = &self.cells[cell as usize];
        let d = &self.domains[c.domain as usize];
        let p = |k: usize| self.position(c.domain, c.corners[k]).0;
        let tris = if c.quad() {
            vec![[p(0), p(1), p(2)], [p(0), p(2), p(3)]]
        } else {
            vec![[p(0), p(1), p(2)]]
        };
        (tris, d.normal, [d.inside != Some(0), d.inside != Some(1)])
    }

    /// Decides which points are unknowns and which follow the edge of a
    /// coarser neighbour, and computes the unknowns' areas.
    pub fn finish(&mut self) {
        // A point strictly inside a leaf's edge, other than its midpoint,
        // follows that edge's quadratic (the coarsest such edge wins):
        // (level, [end, midpoint, end], t along the edge).
        let mut hanging: Vec<Option<(u32, [u32; 3], f64)>> = vec![None; self.points.len()];
        for leaf in self.leaves() {
            let cell = self.cells[leaf as usize];
            let d = self.domains[cell.domain as usize];
            for e in 0..cell.corner_count() {
                let (a, b, ends) = cell.edge(e);
                // Edge length in grid units (a power of two).
                let len = a.0.abs_diff(b.0).max(a.1.abs_diff(b.1));
                let mut step = len / 4;
                while step >= 1 {
                    let n = len / step;
                    for q in (1..n).step_by(2) {
                        let c = ((a.0 * (n - q) + b.0 * q) / n, (a.1 * (n - q) + b.1 * q) / n);
                        let (p, _) = self.position(cell.domain, c);
                        let Some(list) = self.registry.get(&(position_key(p), d.material)) else {
                            continue;
                        };
                        for &u in list {
                            // Only points of the same domain hang on its edges
                            // (across domains the grids need not nest).
                            if self.owners[u as usize].0 != cell.domain {
                                continue;
                            }
                            let slot = &mut hanging[u as usize];
                            if slot.is_none_or(|h| h.0 > cell.level) {
                                *slot = Some((cell.level, ends, q as f64 / n as f64));
                            }
                        }
                    }
                    step /= 2;
                }
            }
        }
        let mut unknown = vec![u32::MAX; self.points.len()];
        self.nodes.clear();
        for (p, h) in hanging.iter().enumerate() {
            if h.is_none() {
                unknown[p] = self.nodes.len() as u32;
                self.nodes.push(self.points[p]);
            }
        }
        // Combinations, expanding hanging points recursively (each refers to
        // a coarser edge; the depth guard only stops pathological meshes).
        fn expand(
            p: u32,
            hanging: &[Option<(u32, [u32; 3], f64)>],
            unknown: &[u32],
            weight: f64,
            depth: u32,
            out: &mut Vec<(u32, f64)>,
        ) {
            match hanging[p as usize] {
                Some((_, ends, t)) if depth < 32 => {
                    for (q, wq) in ends.into_iter().zip(lagrange(t)) {
                        expand(q, hanging, unknown, weight * wq, depth + 1, out);
                    }
                }
                _ if unknown[p as usize] != u32::MAX => out.push((unknown[p as usize], weight)),
                _ => {}
            }
        }
        self.combo_start.clear();
        self.combos.clear();
        let mut scratch = Vec::new();
        for p in 0..self.points.len() as u32 {
            self.combo_start.push(self.combos.len() as u32);
            scratch.clear();
            expand(p, &hanging, &unknown, 1.0, 0, &mut scratch);
            scratch.sort_by_key(|e| e.0);
            let begin = self.combos.len();
            for &(u, w) in &scratch {
                if self.combos.len() > begin && self.combos[self.combos.len() - 1].0 == u {
                    self.combos.last_mut().unwrap().1 += w;
                } else {
                    self.combos.push((u, w));
                }
            }
        }
        self.combo_start.push(self.combos.len() as u32);
        // Areas: the integral of each unknown's basis function (Simpson).
        for (point, area) in self.constants.clone() {
            self.add_area(point, area);
        }
        for leaf in self.leaves() {
            let cell = self.cells[leaf as usize];
            let d = &self.domains[cell.domain as usize];
            let split = (1u64 << (2 * cell.level)) as f64;
            let a = match d.shape {
                Shape::Triangle { k0 } => d.area_m2 / (k0 * k0) as f64 / split,
                Shape::Parallelogram { ns, nt } => {
                    let g = &self.grids[d.grid as usize];
                    if g.plain {
                        d.area_m2 / (ns * nt) as f64 / split
                    } else {
                        let (scale, [c0, _, c2, _]) = (d.scale(), cell.corners);
                        let ds = BaseGrid::at(&g.s, c2.0, scale) - BaseGrid::at(&g.s, c0.0, scale);
                        let dt = BaseGrid::at(&g.t, c2.1, scale) - BaseGrid::at(&g.t, c0.1, scale);
                        d.e1.cross(d.e2).length() * ds * dt
                    }
                }
            };
            if cell.quad() {
                for k in 0..9 {
                    let w = match k {
                        0..=3 => 1.0 / 36.0,
                        4..=7 => 4.0 / 36.0,
                        _ => 16.0 / 36.0,
                    };
                    self.add_area(cell.points[k], w * a);
                }
            } else {
                // Corners integrate to 0, midpoints to a third.
                for k in 3..6 {
                    self.add_area(cell.points[k], a / 3.0);
                }
            }
        }
    }

    fn add_area(&mut self, point: u32, area: f64) {
        let (s, e) = (
            self.combo_start[point as usize] as usize,
            self.combo_start[point as usize + 1] as usize,
        );
        for k in s..e {
            let (u, w) = self.combos[k];
            self.nodes[u as usize].area_m2 += w * area;
        }
    }

    /// The leaf containing `p` on scene triangle `tri`, with the values of its
    /// nodes' shape functions there (`None` for unlit triangles).
    #[inline]
    pub fn shape_at(&self, tri: usize, p: DVec3) -> Option<(u32, [f64; 9])> {
        match self.elements[tri] {
            Element::None => None,
            Element::Constant { point } => {
                let mut w = [0.0; 9];
                w[0] = 1.0;
                Some((point | CONSTANT_BIT, w))
            }
            Element::Cells { domain } => {
                let d = &self.domains[domain as usize];
                let (s, t) = d.st(p);
                Some(self.shape_in(d, s, t))
            }
        }
    }

    /// The map from world points to the local coordinates of leaf `leaf`
    /// (from [`Self::cell_pieces`] along a segment through it), where it is
    /// a leaf of scene triangle `tri`'s domain: the shape weights of many
    /// points of the leaf without descending the tree for each.
    pub fn leaf_map(&self, tri: usize, leaf: u32) -> Option<LeafMap> {
        let Element::Cells { domain } = self.elements[tri] else {
            return None;
        };
        let c = self.cells.get(leaf as usize)?;
        if c.domain != domain || c.children != NO_CHILD {
            return None;
        }
        let d = &self.domains[domain as usize];
        // s(p) = p·to_s − o·to_s, t(p) likewise.
        let (os, ot) = (d.origin.dot(d.to_s), d.origin.dot(d.to_t));
        Some(match d.shape {
            Shape::Triangle { .. } => {
                // Barycentric (l₁, l₂) over the corners p₀, p₁, p₂ in (s, t).
                let [p0, p1, p2] = [0, 1, 2].map(|k| self.coord_st(d, c.corners[k]));
                let (e1, e2) = ((p1.0 - p0.0, p1.1 - p0.1), (p2.0 - p0.0, p2.1 - p0.1));
                let det = e1.0 * e2.1 - e1.1 * e2.0;
                let (cs, ct) = (os + p0.0, ot + p0.1);
                LeafMap {
                    rows: [
                        (d.to_s * e2.1 - d.to_t * e2.0) / det,
                        (d.to_t * e1.0 - d.to_s * e1.1) / det,
                    ],
                    offsets: [(ct * e2.0 - cs * e2.1) / det, (cs * e1.1 - ct * e1.0) / det],
                    triangle: true,
                }
            }
            Shape::Parallelogram { .. } => {
                let (a, b) = (
                    self.coord_st(d, c.corners[0]),
                    self.coord_st(d, c.corners[2]),
                );
                let (ds, dt) = (b.0 - a.0, b.1 - a.1);
                LeafMap {
                    rows: [d.to_s / ds, d.to_t / dt],
                    offsets: [-(os + a.0) / ds, -(ot + a.1) / dt],
                    triangle: false,
                }
            }
        })
    }

    #[inline]
    fn shape_in(&self, d: &Domain, s: f64, t: f64) -> (u32, [f64; 9]) {
        match d.shape {
            Shape::Triangle { k0 } => {
                let (base, mut l) = Subdivision { k: k0 }.locate(s, t);
                let mut cell = d.first_cell + base;
                loop {
                    let ch = self.cells[cell as usize].children;
                    if ch == NO_CHILD {
                        break;
                    }
                    let [l0, l1, l2] = l;
                    (cell, l) = if l0 >= 0.5 {
                        (ch, [2.0 * l0 - 1.0, 2.0 * l1, 2.0 * l2])
                    } else if l1 >= 0.5 {
                        (ch + 1, [2.0 * l0, 2.0 * l1 - 1.0, 2.0 * l2])
                    } else if l2 >= 0.5 {
                        (ch + 2, [2.0 * l0, 2.0 * l1, 2.0 * l2 - 1.0])
                    } else {
                        (ch + 3, [1.0 - 2.0 * l0, 1.0 - 2.0 * l1, 1.0 - 2.0 * l2])
                    };
                }
                (cell, triangle_weights(l))
            }
            Shape::Parallelogram { ns, nt } => {
                let g = &self.grids[d.grid as usize];
                let (mut cell, mut x, mut y) = if g.plain {
                    let (x, y) = (
                        (s * ns as f64).clamp(0.0, ns as f64),
                        (t * nt as f64).clamp(0.0, nt as f64),
                    );
                    let (i, j) = ((x as u32).min(ns - 1), (y as u32).min(nt - 1));
                    (d.first_cell + j * ns + i, x - i as f64, y - j as f64)
                } else {
                    g.locate(s, t, d.e1.length(), d.e2.length())
                };
                loop {
                    let ch = self.cells[cell as usize].children;
                    if ch == NO_CHILD {
                        break;
                    }
                    let (right, up) = (x >= 0.5, y >= 0.5);
                    cell = ch + [[0, 1], [2, 3]][up as usize][right as usize];
                    x = if right { 2.0 * x - 1.0 } else { 2.0 * x };
                    y = if up { 2.0 * y - 1.0 } else { 2.0 * y };
                }
                (cell, quad_weights(x, y))
            }
        }
    }

    /// The scene triangle that made the domain of cell `leaf`.
    pub fn cell_triangle(&self, leaf: u32) -> u32 {
        self.domains[self.cells[leaf as usize].domain as usize].triangle
    }

    /// Number of cells (leaves and their parents).
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }

    /// The grid points of leaf cell `leaf` (not a constant element): a
    /// triangle's three corners then its edges' midpoints (6), or a
    /// parallelogram's corners (0,0) (1,0) (1,1) (0,1), its edges'
    /// midpoints and its centre (9).
    pub fn leaf_points(&self, leaf: u32) -> &[u32] {
        let c = &self.cells[leaf as usize];
        &c.points[..if c.quad() { 9 } else { 6 }]
    }

    /// Calls `f(point, weight)` for every point of `leaf` (from
    /// [`Self::shape_at`]) with weight `w[k]`.
    #[inline]
    pub fn for_each_point(&self, leaf: u32, w: &[f64; 9], mut f: impl FnMut(u32, f64)) {
        if leaf & CONSTANT_BIT != 0 {
            f(leaf & !CONSTANT_BIT, w[0]);
            return;
        }
        let c = &self.cells[leaf as usize];
        let n = if c.quad() { 9 } else { 6 };
        for (&p, &wk) in c.points.iter().zip(w).take(n) {
            f(p, wk);
        }
    }

    /// Calls `f(unknown, weight)` for the unknowns that make up the value of
    /// `point` (after [`Self::finish`]).
    #[inline]
    pub fn for_each_unknown_of(&self, point: u32, mut f: impl FnMut(u32, f64)) {
        let (s, e) = (
            self.combo_start[point as usize] as usize,
            self.combo_start[point as usize + 1] as usize,
        );
        for &(n, w) in &self.combos[s..e] {
            f(n, w);
        }
    }

    /// The values at every grid point, per side (index 2·point + side), of
    /// the field whose unknowns have `values` (index 2·unknown + side),
    /// after [`Self::finish`]: a final gather then reads a point's value
    /// without expanding its combination each time.
    pub fn point_values(&self, values: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; 2 * self.points.len()];
        for (p, pair) in out.chunks_exact_mut(2).enumerate() {
            self.for_each_unknown_of(p as u32, |n, w| {
                pair[0] += w * values[2 * n as usize];
                pair[1] += w * values[2 * n as usize + 1];
            });
        }
        out
    }

    /// The leaf cells the segment from `from` to `to` on scene triangle
    /// `tri` passes through: `f(λ, leaf)` where it enters each, in order,
    /// λ = 0 for the first and λ ∈ (0, 1) increasing after it (nothing on
    /// constant and unlit elements). The exitance is smooth within a leaf
    /// and only continuous across its edges, so a quadrature along the
    /// segment is split there, and the leaf is a hint to
    /// [`Self::leaf_map`] for the points of its piece.
    pub fn cell_pieces(&self, tri: usize, from: DVec3, to: DVec3, f: &mut dyn FnMut(f64, u32)) {
        let Element::Cells { domain } = self.elements[tri] else {
            return;
        };
        let d = &self.domains[domain as usize];
        let (a, b) = (d.st(from), d.st(to));
        let at = |l: f64| (a.0 + (b.0 - a.0) * l, a.1 + (b.1 - a.1) * l);
        let mut lambda = 0.0;
        for crossings in 0..=MAX_CELL_CROSSINGS {
            let (s, t) = at((lambda + CROSSING_STEP).min(1.0));
            let (leaf, _) = self.shape_in(d, s, t);
            f(lambda, leaf);
            let probe = lambda + CROSSING_STEP;
            if crossings == MAX_CELL_CROSSINGS || probe >= 1.0 {
                return;
            }
            let exit = self.leaf_exit(d, leaf, a, b, probe);
            if exit >= 1.0 {
                return;
            }
            lambda = exit;
        }
    }

    /// Where the segment a + λ(b − a) in (s, t), inside leaf `leaf` at λ =
    /// `from`, leaves it (a value ≥ 1 when it does not).
    fn leaf_exit(&self, d: &Domain, leaf: u32, a: (f64, f64), b: (f64, f64), from: f64) -> f64 {
        let c = &self.cells[leaf as usize];
        let n = c.corner_count();
        let mut corners = [(0.0, 0.0); 4];
        for (slot, &k) in corners.iter_mut().zip(&c.corners[..n]) {
            *slot = self.coord_st(d, k);
        }
        let corners = &corners[..n];
        let centre = corners.iter().fold((0.0, 0.0), |acc, p| {
            (acc.0 + p.0 / n as f64, acc.1 + p.1 / n as f64)
        });
        let cross =
            |o: (f64, f64), e: (f64, f64), p: (f64, f64)| e.0 * (p.1 - o.1) - e.1 * (p.0 - o.0);
        let dir = (b.0 - a.0, b.1 - a.1);
        let dir_length = math::hypot(dir.0, dir.1);
        let mut exit = f64::INFINITY;
        for k in 0..n {
            let (p, q) = (corners[k], corners[(k + 1) % n]);
            let e = (q.0 - p.0, q.1 - p.1);
            let inside = cross(p, e, centre);
            // f(λ) = cross(e, a + λ dir − p): leaving where it turns from
            // the inside's sign to the other; a segment along the edge (to
            // rounding) does not cross it.
            let slope = e.0 * dir.1 - e.1 * dir.0;
            let along = PARALLEL_SINE * (math::hypot(e.0, e.1) * dir_length);
            if slope.abs() <= along || slope.signum() == inside.signum() {
                continue;
            }
            let l = -cross(p, e, a) / slope;
            if l > from {
                exit = exit.min(l);
            }
        }
        exit
    }

    /// (s, t) of grid point `c` of domain `d`.
    fn coord_st(&self, d: &Domain, (i, j): Coord) -> (f64, f64) {
        match d.shape {
            Shape::Parallelogram { .. } if !self.grids[d.grid as usize].plain => {
                let (g, scale) = (&self.grids[d.grid as usize], d.scale());
                (BaseGrid::at(&g.s, i, scale), BaseGrid::at(&g.t, j, scale))
            }
            _ => (i as f64 / d.ri as f64, j as f64 / d.rj as f64),
        }
    }

    /// Calls `f(unknown, weight)` for the unknowns whose values make up the
    /// field of scene triangle `tri` at `p` (after [`Self::finish`]).
    #[inline]
    pub fn for_each_unknown(&self, tri: usize, p: DVec3, mut f: impl FnMut(u32, f64)) {
        if let Some((leaf, w)) = self.shape_at(tri, p) {
            self.for_each_point(leaf, &w, |q, wq| {
                self.for_each_unknown_of(q, |n, wn| f(n, wq * wn))
            });
        }
    }
}

/// A segment within this sine of a cell edge's direction runs along it
/// and does not cross it (rounding would otherwise cut it anywhere).
const PARALLEL_SINE: f64 = 1e-9;
/// A leaf's map holds a point that lies within this fraction of the leaf's
/// size outside it (rounding at its edges); farther, the tree is descended.
pub const HINT_SLACK: f64 = 1e-6;
/// Most cell crossings reported along one segment.
const MAX_CELL_CROSSINGS: usize = 64;
/// A crossing is looked for from this far (in the segment's fraction)
/// past the last one, inside the next cell.
const CROSSING_STEP: f64 = 1e-9;

/// Marks a constant element's point in place of a leaf index.
pub const CONSTANT_BIT: u32 = 1 << 31;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_finds_the_cell_whose_corners_contain_the_point() {
        let s = Subdivision { k: 4 };
        let cells = s.cells();
        assert_eq!(cells.len(), 16);
        for a in 0..40 {
            for b in 0..40 - a {
                let (u, v) = (a as f64 / 40.0 + 0.003, b as f64 / 40.0 + 0.001);
                if u + v > 1.0 {
                    continue;
                }
                let (idx, w) = s.locate(u, v);
                let corners = cells[idx as usize];
                let (pu, pv) = corners.iter().zip(w).fold((0.0, 0.0), |acc, (&(i, j), w)| {
                    (acc.0 + w * i as f64 / 4.0, acc.1 + w * j as f64 / 4.0)
                });
                assert!((pu - u).abs() < 1e-12 && (pv - v).abs() < 1e-12, "{u} {v}");
                assert!(w.iter().all(|&x| x >= -1e-12));
            }
        }
    }

    fn rectangle() -> [Triangle; 2] {
        let (p0, p1, p2, p3) = (
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        );
        // Opposite windings: the second triangle's normal points down.
        [Triangle::new(p0, p1, p2, 0), Triangle::new(p0, p3, p2, 0)]
    }

    fn sizing(h: f64, max_level: u32) -> Sizing {
        Sizing {
            patch_size_m: h,
            max_level,
            constant_area_fraction: 0.0,
            max_cells: 64,
        }
    }

    #[test]
    fn a_rectangle_is_one_parallelogram_with_a_grid_of_nodes() {
        let tris = rectangle();
        let mut e = Elements::new(
            &tris,
            &[true, true],
            &[None, None],
            &|_| sizing(0.25, 1),
            None,
        );
        e.finish();
        assert_eq!(e.domains.len(), 1);
        // 4 × 2 base cells of 0.5 m: a 9 × 5 grid of nodes.
        assert_eq!(e.nodes.len(), 45);
        assert_eq!(e.flipped, vec![false, true]);
        let area: f64 = e.nodes.iter().map(|n| n.area_m2).sum();
        assert!((area - 2.0).abs() < 1e-12);
    }

    /// A quadratic field is reproduced exactly, refined or not, on both
    /// triangles and on a lone triangle; the area weights integrate it.
    #[test]
    fn refined_cells_keep_quadratics_exact_and_the_field_continuous() {
        let (tris, e) = refined_pair();
        assert_eq!(e.domains.len(), 2);
        let f = |p: DVec3| 1.0 + 0.5 * p.x - 0.3 * p.y + 0.2 * p.x * p.x + 0.1 * p.x * p.y;
        let values: Vec<f64> = e.nodes.iter().map(|n| f(n.point)).collect();
        for a in 0..=75 {
            for b in 0..=25 {
                let p = DVec3::new(a as f64 / 25.0, b as f64 / 25.0, 0.0);
                for (ti, t) in tris.iter().enumerate() {
                    let (u, v) = barycentric(t, p);
                    if u < -1e-12 || v < -1e-12 || u + v > 1.0 + 1e-12 {
                        continue;
                    }
                    let mut value = 0.0;
                    e.for_each_unknown(ti, p, |n, w| value += w * values[n as usize]);
                    // Node points sit a hair inside for the kernel: 1e-4 of
                    // the way to the centroid.
                    assert!((value - f(p)).abs() < 1e-3, "{p}: {value} vs {}", f(p));
                }
            }
        }
        let area: f64 = e.nodes.iter().map(|n| n.area_m2).sum();
        assert!((area - 2.5).abs() < 1e-12, "{area}");
    }

    /// A rectangle and a lone triangle beside it, each with a cell split
    /// and one of its children split again (the triangle's inverted middle
    /// child among them).
    fn refined_pair() -> (Vec<Triangle>, Elements) {
        let mut tris = rectangle().to_vec();
        tris.push(Triangle::new(
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(3.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            0,
        ));
        let mut e = Elements::new(&tris, &[true; 3], &[None; 3], &|_| sizing(0.25, 2), None);
        for d in 0..2 {
            let first_leaf = e.leaves_of(d)[0];
            let first = e.split(first_leaf);
            e.split(first + 3);
        }
        e.finish();
        (tris, e)
    }

    #[test]
    fn a_leaf_map_gives_the_weights_of_the_tree_descent() {
        let (tris, e) = refined_pair();
        let mut checked = 0;
        for a in 0..=150 {
            for b in 0..=50 {
                let p = DVec3::new(a as f64 / 50.0 + 1e-3, b as f64 / 50.0 + 1e-3, 0.0);
                for (ti, t) in tris.iter().enumerate() {
                    let (u, v) = barycentric(t, p);
                    if u < 0.0 || v < 0.0 || u + v > 1.0 {
                        continue;
                    }
                    let (leaf, w) = e.shape_at(ti, p).expect("a lit triangle");
                    let map = e.leaf_map(ti, leaf).expect("a leaf of the triangle");
                    let wm = map.weights(p).expect("the point is in its leaf");
                    for (x, y) in w.iter().zip(&wm) {
                        assert!((x - y).abs() < 1e-12, "{p}: {w:?} vs {wm:?}");
                    }
                    checked += 1;
                    // Another leaf of the domain, away from the point,
                    // refuses it; a constant element's mark names no leaf.
                    assert!(e.leaves().into_iter().any(|l| {
                        l != leaf
                            && e.cells[l as usize].domain == e.cells[leaf as usize].domain
                            && e.leaf_map(ti, l).and_then(|m| m.weights(p)).is_none()
                    }));
                    assert!(e.leaf_map(ti, leaf | CONSTANT_BIT).is_none());
                }
            }
        }
        assert!(checked > 2000, "{checked}");
    }

    /// The same on a wall ear-clipped around its window: one grid region
    /// whose base grid has uneven lines and a missing slab (not plain), so
    /// that the leaves' corners come from the grid's own lines.
    #[test]
    fn a_leaf_map_holds_on_a_base_grid_with_a_hole() {
        let tris = super::super::regions::window_wall();
        let p = |x: f64, z: f64| DVec3::new(x, 0.0, z);
        let n = tris.len();
        let mut e = Elements::new(
            &tris,
            &vec![true; n],
            &vec![None; n],
            &|_| sizing(0.4, 2),
            None,
        );
        assert_eq!(e.domains.len(), 1);
        assert!(!e.grids[e.domains[0].grid as usize].plain);
        let first = e.split(e.leaves_of(0)[3]);
        e.split(first + 2);
        e.finish();
        let mut checked = 0;
        for a in 0..100 {
            for b in 0..60 {
                let q = p((a as f64 + 0.31) / 20.0, (b as f64 + 0.57) / 20.0);
                let Some(ti) = tris.iter().position(|t| {
                    let (u, v) = barycentric(t, q);
                    u >= 0.0 && v >= 0.0 && u + v <= 1.0
                }) else {
                    continue;
                };
                let (leaf, w) = e.shape_at(ti, q).expect("a lit wall");
                let wm = e
                    .leaf_map(ti, leaf)
                    .and_then(|m| m.weights(q))
                    .expect("in its leaf");
                for (x, y) in w.iter().zip(&wm) {
                    assert!((x - y).abs() < 1e-12, "{q}: {w:?} vs {wm:?}");
                }
                checked += 1;
            }
        }
        assert!(checked > 3000, "{checked}");
    }

    #[test]
    fn cell_pieces_name_the_leaf_of_each_piece() {
        let (_, e) = refined_pair();
        let segments = [
            (0, DVec3::new(0.01, 0.13, 0.0), DVec3::new(1.97, 0.41, 0.0)),
            (1, DVec3::new(0.03, 0.02, 0.0), DVec3::new(0.11, 0.93, 0.0)),
            (2, DVec3::new(2.01, 0.02, 0.0), DVec3::new(2.6, 0.35, 0.0)),
            (2, DVec3::new(2.9, 0.05, 0.0), DVec3::new(2.05, 0.9, 0.0)),
        ];
        for (tri, from, to) in segments {
            let mut pieces = Vec::new();
            e.cell_pieces(tri, from, to, &mut |l, leaf| pieces.push((l, leaf)));
            assert!(pieces.len() > 1 && pieces[0].0 == 0.0, "{pieces:?}");
            for (k, &(l, leaf)) in pieces.iter().enumerate() {
                let end = pieces.get(k + 1).map_or(1.0, |p| p.0);
                assert!(end > l, "{pieces:?}");
                let mid = from + (to - from) * (0.5 * (l + end));
                assert_eq!(e.shape_at(tri, mid).map(|s| s.0), Some(leaf), "{mid}");
            }
        }
    }

    fn barycentric(t: &Triangle, p: DVec3) -> (f64, f64) {
        let [a, b, c] = t.vertices;
        let (e1, e2, d) = (b - a, c - a, p - a);
        let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (d1, d2) = (d.dot(e1), d.dot(e2));
        let den = d11 * d22 - d12 * d12;
        ((d22 * d1 - d12 * d2) / den, (d11 * d2 - d12 * d1) / den)
    }
}
