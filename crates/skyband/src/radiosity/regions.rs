//! Coplanar regions: the surfaces as they are, not as they were meshed.
//!
//! A wall may come as two triangles, as a hundred tiles, or ear-clipped
//! around its window into long slivers; the light on it is the same, so its
//! elements must be too. Triangles of one material and one closed-shell side
//! that share an edge, lie in one plane and sit on opposite sides of that
//! edge form a *region*; so do two whose edges overlap along a line at
//! T-junctions ([`super::junctions`]), each such edge cut at the other's
//! vertices. Its outline (the edges used once) and the outline's corners
//! (where it turns) depend only on the region's shape. A region
//! whose outline runs along two directions only — a rectangle, a wall with
//! rectangular openings, an L-shaped floor — is described by the grid of the
//! lines through its corners, each slab of which is wholly inside or
//! outside it: the elements are laid on that grid ([`super::patches`]),
//! whatever the triangles were. A region whose outline is one triangle
//! becomes that triangle. Other shapes (a gable, a disc) keep their
//! triangles as elements.
//!
//! See docs/method.md, "Meshing independence".

use std::collections::HashMap;

use glam::DVec3;

use super::junctions::{Junctions, Seams};
use crate::geometry::Triangle;

/// Coplanar triangles merge when their unit normals agree this closely
/// (1 − |cos|): 4.5e-5 rad, coordinates written to six decimals.
const COPLANAR_COS: f64 = 1e-9;
/// Edges are parallel to a grid direction, and corner lines merge, within
/// this fraction of the region's size: the rounding of coordinates written
/// to about six significant digits.
const SNAP_RELATIVE: f64 = 1e-6;
/// The slabs inside a grid region must cover the triangles' area to this
/// fraction; otherwise the region keeps its triangles.
const AREA_RELATIVE: f64 = 1e-6;
/// A grid region keeps its triangles instead when it would have more slabs
/// inside than this many per triangle (plus [`GRID_SLAB_ALLOWANCE`]): a floor
/// pierced by hundreds of columns is cheaper as its own triangles.
const GRID_SLABS_PER_TRIANGLE: usize = 4;
const GRID_SLAB_ALLOWANCE: usize = 16;
/// Another solid's section gives a region a grid line where it runs along
/// at least this fraction of the region's extent ([`cut_lines`]).
const CUT_SPAN_FRACTION: f64 = 0.5;
/// Nor when its grid, inside and outside, would have more slabs than this
/// many per triangle (plus [`GRID_SLAB_ALLOWANCE`]).
const GRID_SLABS_TOTAL_PER_TRIANGLE: usize = 16;

/// One region (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// Its scene triangles, in scene order.
    pub triangles: Vec<u32>,
    pub shape: RegionShape,
    /// Where its triangles' edges are cut at T-junctions ([`Junctions`]).
    pub seams: Seams,
}

/// What a region's outline is.
#[derive(Clone, Debug, PartialEq)]
pub enum RegionShape {
    /// One triangle: its corners.
    Triangle([DVec3; 3]),
    /// Along two directions: the slabs of a parallelogram.
    Grid(RegionGrid),
    /// Any other outline: the triangles are elements on their own.
    Loose,
    /// Inside or against other solids all over ([`super::buried`]): never
    /// lit, no elements.
    Buried,
}

/// The parallelogram `origin + s·e1 + t·e2`, s, t ∈ [0, 1], cut by the
/// lines through the region's corners.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionGrid {
    pub origin: DVec3,
    pub e1: DVec3,
    pub e2: DVec3,
    /// The lines s = const, from 0 to 1, increasing.
    pub s_lines: Vec<f64>,
    /// The lines t = const, from 0 to 1, increasing.
    pub t_lines: Vec<f64>,
    /// Per slab (row-major: t slab, then s slab), whether it is inside.
    pub inside: Vec<bool>,
    /// Other solids cross or touch it ([`super::buried`]).
    pub cut: bool,
}

impl RegionGrid {
    /// Slabs along s and t.
    pub fn slabs(&self) -> (usize, usize) {
        (self.s_lines.len() - 1, self.t_lines.len() - 1)
    }
}

/// A position as its bits: where two triangles meet exactly.
pub(super) type Key = [u64; 3];

pub(super) fn key(p: DVec3) -> Key {
    // +0.0 turns −0.0 into 0.0, so the two spellings of zero meet.
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

/// An edge by its ends' bits, in either direction.
pub(super) fn edge_key(p: DVec3, q: DVec3) -> (Key, Key) {
    let (a, b) = (key(p), key(q));
    if a < b {
        (a, b)
    } else {
        (b, a)
    }
}

/// The regions of the triangles with a `class` (same class: may merge;
/// `None`: not an element, as glass). Every classed triangle is in exactly
/// one region; regions come in the order of their first triangle.
pub fn regions<C: PartialEq>(triangles: &[Triangle], class: &[Option<C>]) -> Vec<Region> {
    let mut parent: Vec<u32> = (0..triangles.len() as u32).collect();
    fn root(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    let mut by_edge: HashMap<(Key, Key), Vec<u32>> = HashMap::new();
    for (ti, t) in triangles.iter().enumerate() {
        if class[ti].is_none() {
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
    let mut edges: Vec<_> = by_edge.into_iter().collect();
    edges.sort_unstable_by_key(|e| e.0);
    for (_, list) in &edges {
        for (x, &a) in list.iter().enumerate() {
            for &b in &list[x + 1..] {
                if class[a as usize] == class[b as usize]
                    && mergeable(&triangles[a as usize], &triangles[b as usize])
                {
                    let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                    parent[ra.max(rb) as usize] = ra.min(rb);
                }
            }
        }
    }
    // Coplanar triangles whose edges overlap at T-junctions, among the
    // edges no other triangle shares.
    let open: Vec<(u32, u8)> = edges
        .iter()
        .filter(|(_, list)| list.len() == 1)
        .map(|(e, list)| {
            let v = triangles[list[0] as usize].vertices;
            let k = (0..3)
                .find(|&k| edge_key(v[k], v[(k + 1) % 3]) == *e)
                .expect("an edge of its triangle");
            (list[0], k as u8)
        })
        .collect();
    let junctions = Junctions::find(triangles, class, &open);
    for &(a, b) in &junctions.joined {
        let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
        parent[ra.max(rb) as usize] = ra.min(rb);
    }
    let mut index: HashMap<u32, usize> = HashMap::new();
    let mut members: Vec<Vec<u32>> = Vec::new();
    for ti in 0..triangles.len() as u32 {
        if class[ti as usize].is_none() {
            continue;
        }
        let r = root(&mut parent, ti);
        let k = *index.entry(r).or_insert_with(|| {
            members.push(Vec::new());
            members.len() - 1
        });
        members[k].push(ti);
    }
    members
        .into_iter()
        .map(|triangles_of| {
            let seams = junctions.seams_of(&triangles_of, triangles);
            let mut region = Region {
                triangles: triangles_of,
                shape: RegionShape::Loose,
                seams,
            };
            region.shape = shape_of(triangles, &region, Cuts::NONE);
            region
        })
        .collect()
}

/// Whether two triangles' planes are parallel (within [`COPLANAR_COS`]).
pub(super) fn mergeable_normals(a: &Triangle, b: &Triangle) -> bool {
    a.normal().dot(b.normal()).abs() > 1.0 - COPLANAR_COS
}

/// Whether two triangles that share an edge lie in one plane on opposite
/// sides of it.
fn mergeable(a: &Triangle, b: &Triangle) -> bool {
    if !mergeable_normals(a, b) {
        return false;
    }
    let na = a.normal();
    let (ka, kb) = (a.vertices.map(key), b.vertices.map(key));
    let Some(far_a) = (0..3).find(|&i| !kb.contains(&ka[i])) else {
        return false;
    };
    let Some(far_b) = (0..3).find(|&i| !ka.contains(&kb[i])) else {
        return false;
    };
    let (p, q) = (a.vertices[(far_a + 1) % 3], a.vertices[(far_a + 2) % 3]);
    let side = |x: DVec3| (q - p).cross(x - p).dot(na);
    side(a.vertices[far_a]) * side(b.vertices[far_b]) < 0.0
}

/// The pieces of each edge of `region`'s triangle `t` between its
/// T-junctions: per edge k, from vertex k.
fn edge_pieces(triangles: &[Triangle], region: &Region, t: u32) -> [Vec<(DVec3, DVec3)>; 3] {
    let v = triangles[t as usize].vertices;
    [0, 1, 2].map(|k| region.seams.pieces(t, k, v[k], v[(k + 1) % 3]))
}

/// The outline of a region: its edges (cut at its T-junctions) used once,
/// sorted.
fn outline(triangles: &[Triangle], region: &Region) -> Option<Vec<(DVec3, DVec3)>> {
    let mut count: HashMap<(Key, Key), (u32, DVec3, DVec3)> = HashMap::new();
    for &ti in &region.triangles {
        for (p, q) in edge_pieces(triangles, region, ti).into_iter().flatten() {
            count.entry(edge_key(p, q)).or_insert((0, p, q)).0 += 1;
        }
    }
    if count.values().any(|c| c.0 > 2) {
        return None;
    }
    let mut out: Vec<_> = count.into_iter().filter(|(_, c)| c.0 == 1).collect();
    out.sort_unstable_by_key(|e| e.0);
    Some(out.into_iter().map(|(_, (_, p, q))| (p, q)).collect())
}

/// Whether a vertex whose outline edges leave along `d` is no corner: two
/// edges in a straight line.
fn straight_through(d: &[DVec3], size: f64) -> bool {
    d.len() == 2
        && d[0].dot(d[1]) < 0.0
        && d[0].cross(d[1]).length() <= SNAP_RELATIVE * size * d[0].length().max(d[1].length())
}

/// Per outline vertex: its position and the directions of its outline
/// edges.
fn outline_vertices(edges: &[(DVec3, DVec3)]) -> HashMap<Key, (DVec3, Vec<DVec3>)> {
    let mut at: HashMap<Key, (DVec3, Vec<DVec3>)> = HashMap::new();
    for &(p, q) in edges {
        at.entry(key(p)).or_insert((p, Vec::new())).1.push(q - p);
        at.entry(key(q)).or_insert((q, Vec::new())).1.push(p - q);
    }
    at
}

/// The outline's corners: its vertices other than those where exactly two
/// outline edges meet in a straight line. Sorted by position.
fn corners(edges: &[(DVec3, DVec3)], size: f64) -> Vec<DVec3> {
    let mut out: Vec<(Key, DVec3)> = outline_vertices(edges)
        .into_iter()
        .filter(|(_, (_, d))| !straight_through(d, size))
        .map(|(k, (p, _))| (k, p))
        .collect();
    out.sort_unstable_by_key(|e| e.0);
    out.into_iter().map(|(_, p)| p).collect()
}

fn extent(edges: &[(DVec3, DVec3)]) -> f64 {
    let (lo, hi) = edges.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &(p, q)| (lo.min(p).min(q), hi.max(p).max(q)),
    );
    (hi - lo).length()
}

/// Per triangle of `region` and edge k (from vertex k to k + 1): the
/// straight run of the region's outline that the edge is part of, from
/// corner to corner, or `None` for an edge inside the region. However the
/// surface was cut, its outline is then the same segments (a wall's edge
/// tiled into ten pieces is one run).
pub fn outline_runs(triangles: &[Triangle], region: &Region) -> Vec<[Option<[DVec3; 2]>; 3]> {
    let mut out = vec![[None; 3]; region.triangles.len()];
    let Some(edges) = outline(triangles, region) else {
        // Edges used by more than two triangles: each edge on its own.
        for (slot, &t) in out.iter_mut().zip(&region.triangles) {
            let v = triangles[t as usize].vertices;
            *slot = [0, 1, 2].map(|k| Some([v[k], v[(k + 1) % 3]]));
        }
        return out;
    };
    let size = extent(&edges);
    let at = outline_vertices(&edges);
    // Outline edges by their endpoints, to walk along a run.
    let mut from: HashMap<Key, Vec<(Key, DVec3)>> = HashMap::new();
    for &(p, q) in &edges {
        from.entry(key(p)).or_default().push((key(q), q));
        from.entry(key(q)).or_default().push((key(p), p));
    }
    let end_of_run = |start: Key, next: (Key, DVec3)| {
        let (mut prev, mut here) = (start, next);
        for _ in 0..edges.len() {
            if !straight_through(&at[&here.0].1, size) {
                break;
            }
            let Some(&step) = from[&here.0].iter().find(|n| n.0 != prev) else {
                break;
            };
            (prev, here) = (here.0, step);
        }
        here.1
    };
    let outline_keys: std::collections::HashSet<(Key, Key)> =
        edges.iter().map(|&(p, q)| edge_key(p, q)).collect();
    for (slot, &t) in out.iter_mut().zip(&region.triangles) {
        for (k, pieces) in edge_pieces(triangles, region, t).into_iter().enumerate() {
            // An edge cut at T-junctions may be outline in part only: the
            // runs of its outline pieces together, from the first run's
            // start to the last one's end along the edge (across a joined
            // stretch between them, if any: the proximity test then errs
            // towards refining).
            let runs: Vec<[DVec3; 2]> = pieces
                .iter()
                .filter(|&&(p, q)| outline_keys.contains(&edge_key(p, q)))
                .map(|&(p, q)| {
                    [
                        end_of_run(key(q), (key(p), p)),
                        end_of_run(key(p), (key(q), q)),
                    ]
                })
                .collect();
            slot[k] = match runs[..] {
                [] => None,
                [run] => Some(run),
                _ => {
                    let (p, q) = (pieces[0].0, pieces[pieces.len() - 1].1);
                    let along = |x: DVec3| (x - p).dot(q - p);
                    let ends = runs.iter().flatten();
                    let first = ends
                        .clone()
                        .min_by(|a, b| along(**a).total_cmp(&along(**b)));
                    let last = ends.max_by(|a, b| along(**a).total_cmp(&along(**b)));
                    Some([*first.expect("runs"), *last.expect("runs")])
                }
            };
        }
    }
    out
}

fn area(triangles: &[Triangle], members: &[u32]) -> f64 {
    members
        .iter()
        .map(|&t| triangles[t as usize].area_m2())
        .sum()
}

fn shape_of(triangles: &[Triangle], region: &Region, cuts: Cuts<'_>) -> RegionShape {
    let members = &region.triangles[..];
    if members.len() == 1 {
        return RegionShape::Triangle(triangles[members[0] as usize].vertices);
    }
    let Some(edges) = outline(triangles, region) else {
        return RegionShape::Loose;
    };
    let size = extent(&edges);
    let corners = corners(&edges, size);
    let total = area(triangles, members);
    if let [a, b, c] = corners[..] {
        let corner_area = 0.5 * (b - a).cross(c - a).length();
        if (corner_area - total).abs() <= AREA_RELATIVE * total {
            return RegionShape::Triangle([a, b, c]);
        }
        return RegionShape::Loose;
    }
    let first = &triangles[members[0] as usize];
    grid(&edges, &corners, first, size, total, members.len(), cuts)
        .map_or(RegionShape::Loose, RegionShape::Grid)
}

/// Where other solids meet a region ([`super::buried`]): the segments
/// along which their faces cross or touch its plane, how many triangles
/// those come from (they raise the grid's size limits), and which points
/// of the region are buried in them.
#[derive(Clone, Copy)]
pub(super) struct Cuts<'a> {
    pub segments: &'a [[DVec3; 2]],
    pub triangles: usize,
    pub buried: &'a dyn Fn(DVec3) -> bool,
}

impl Cuts<'_> {
    /// No other solid meets the region.
    const NONE: Cuts<'static> = Cuts {
        segments: &[],
        triangles: 0,
        buried: &|_| false,
    };
}

/// The grid of a region cut by other solids: the lines of the `cuts`
/// that run along its grid's directions added, and the slabs whose middle
/// is buried left out (all of them when the region is buried all over).
/// `None` when the region is no grid or the grid would be too large.
pub(super) fn cut_grid(
    triangles: &[Triangle],
    region: &Region,
    cuts: Cuts<'_>,
) -> Option<RegionGrid> {
    match shape_of(triangles, region, cuts) {
        RegionShape::Grid(g) => Some(g),
        _ => None,
    }
}

/// The two directions of an outline that runs along two only: the longest
/// edge's, and the longest edge's not parallel to it.
fn directions(edges: &[(DVec3, DVec3)]) -> Option<(DVec3, DVec3)> {
    let longest = |skip: Option<DVec3>| {
        edges
            .iter()
            .map(|&(p, q)| q - p)
            .filter(|d| skip.is_none_or(|u| !parallel(*d, u)))
            .fold(None, |best: Option<DVec3>, d| match best {
                Some(b) if b.length() >= d.length() => Some(b),
                _ => Some(d),
            })
    };
    let u = longest(None)?.normalize();
    let v = longest(Some(u))?.normalize();
    edges
        .iter()
        .all(|&(p, q)| parallel(q - p, u) || parallel(q - p, v))
        .then_some((u, v))
}

/// The grid's directions labelled by the region's first triangle (in the
/// scene's order), not by coordinates: s along its first edge that runs
/// along one of them, t along the other, turning as its vertices do. A
/// copy of the scene turned about any axis then labels its grids alike
/// (an order of coordinates would not: a zero turned to 1e-17 or −1e-17
/// sorts differently), and the elements' few labelling-dependent choices
/// (a cell's diagonal) come out the same.
fn labelled(u: DVec3, v: DVec3, first: &Triangle) -> (DVec3, DVec3) {
    let t = first.vertices;
    let n = (t[1] - t[0]).cross(t[2] - t[0]);
    let along = (0..3)
        .map(|k| t[(k + 1) % 3] - t[k])
        .find(|&d| parallel(d, u) || parallel(d, v));
    let (s_dir, t_dir) = match along {
        Some(d) if parallel(d, u) => (u * d.dot(u).signum(), v),
        Some(d) => (v * d.dot(v).signum(), u),
        None => (u, v),
    };
    let t_dir = if s_dir.cross(t_dir).dot(n) < 0.0 {
        -t_dir
    } else {
        t_dir
    };
    (s_dir, t_dir)
}

fn parallel(d: DVec3, unit: DVec3) -> bool {
    d.cross(unit).length() <= SNAP_RELATIVE * d.length()
}

/// Sorted values with those closer than `snap` to the previous kept merged
/// into it.
fn lines(mut values: Vec<f64>, snap: f64) -> Vec<f64> {
    values.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::new();
    for x in values {
        if out.last().is_none_or(|&l| x - l > snap) {
            out.push(x);
        }
    }
    out
}

fn grid(
    edges: &[(DVec3, DVec3)],
    corners: &[DVec3],
    first: &Triangle,
    size: f64,
    total_area: f64,
    triangle_count: usize,
    cuts: Cuts<'_>,
) -> Option<RegionGrid> {
    let (u, v) = directions(edges)?;
    let (u, v) = labelled(u, v, first);
    // Affine coordinates (a, b) of p − o in the basis u, v.
    let o = first.vertices[0];
    let (d11, d12, d22) = (u.dot(u), u.dot(v), v.dot(v));
    let det = d11 * d22 - d12 * d12;
    let (to_a, to_b) = ((u * d22 - v * d12) / det, (v * d11 - u * d12) / det);
    let ab = |p: DVec3| ((p - o).dot(to_a), (p - o).dot(to_b));
    let snap = SNAP_RELATIVE * size;
    let (cut_a, cut_b) = cut_lines(cuts.segments, corners, (u, v), &ab, snap);
    let mut cut = !(cut_a.is_empty() && cut_b.is_empty());
    let a_lines = lines(
        corners.iter().map(|&p| ab(p).0).chain(cut_a).collect(),
        snap,
    );
    let b_lines = lines(
        corners.iter().map(|&p| ab(p).1).chain(cut_b).collect(),
        snap,
    );
    let (ns, nt) = (a_lines.len().checked_sub(1)?, b_lines.len().checked_sub(1)?);
    let triangle_count = triangle_count + cuts.triangles;
    if ns == 0
        || nt == 0
        || ns * nt > GRID_SLABS_TOTAL_PER_TRIANGLE * triangle_count + GRID_SLAB_ALLOWANCE
    {
        return None;
    }
    // Edges along v cross the rows; inside runs between crossings. Each
    // edge holds its lower end and not its upper, so that a row's middle at
    // a vertex between two collinear outline edges meets one of them.
    let along_v: Vec<(f64, f64, f64)> = edges
        .iter()
        .filter(|&&(p, q)| !parallel(q - p, u))
        .map(|&(p, q)| {
            let ((ap, bp), (aq, bq)) = (ab(p), ab(q));
            (0.5 * (ap + aq), bp.min(bq), bp.max(bq))
        })
        .collect();
    let mut inside = vec![false; ns * nt];
    let mut crossings = Vec::new();
    for row in 0..nt {
        let mid = 0.5 * (b_lines[row] + b_lines[row + 1]);
        crossings.clear();
        crossings.extend(
            along_v
                .iter()
                .filter(|e| e.1 <= mid && mid < e.2)
                .map(|e| e.0),
        );
        if crossings.len() % 2 != 0 {
            return None;
        }
        for col in 0..ns {
            let x = 0.5 * (a_lines[col] + a_lines[col + 1]);
            inside[row * ns + col] = crossings.iter().filter(|&&c| c < x).count() % 2 == 1;
        }
    }
    let (a0, a1, b0, b1) = (a_lines[0], a_lines[ns], b_lines[0], b_lines[nt]);
    let cell = u.cross(v).length();
    let covered: f64 = (0..nt)
        .flat_map(|r| (0..ns).map(move |c| (r, c)))
        .filter(|&(r, c)| inside[r * ns + c])
        .map(|(r, c)| (a_lines[c + 1] - a_lines[c]) * (b_lines[r + 1] - b_lines[r]) * cell)
        .sum();
    if (covered - total_area).abs() > AREA_RELATIVE * total_area {
        return None;
    }
    let at = |a: f64, b: f64| o + u * a + v * b;
    cut |= bury_slabs(&mut inside, &a_lines, &b_lines, &|a, b| {
        (cuts.buried)(at(a, b))
    });
    let slabs = inside.iter().filter(|&&x| x).count();
    if slabs > GRID_SLABS_PER_TRIANGLE * triangle_count + GRID_SLAB_ALLOWANCE {
        return None;
    }
    let norm = |l: &[f64], lo: f64, hi: f64| -> Vec<f64> {
        let n = l.len() - 1;
        l.iter()
            .enumerate()
            .map(|(k, &x)| match k {
                0 => 0.0,
                k if k == n => 1.0,
                _ => (x - lo) / (hi - lo),
            })
            .collect()
    };
    // The parallelogram's corners: the region's own vertices where it has
    // them (a plain rectangle), so that the domain is its geometry exactly.
    let vertex = |p: DVec3| {
        corners
            .iter()
            .copied()
            .find(|c| (*c - p).length() <= snap)
            .unwrap_or(p)
    };
    let origin = vertex(o + u * a0 + v * b0);
    let e1 = vertex(o + u * a1 + v * b0) - origin;
    let e2 = vertex(o + u * a0 + v * b1) - origin;
    Some(RegionGrid {
        origin,
        e1,
        e2,
        s_lines: norm(&a_lines, a0, a1),
        t_lines: norm(&b_lines, b0, b1),
        inside,
        cut,
    })
}

/// The lines of the segments that run along the grid's directions
/// `(u, v)`, in its affine coordinates `ab`: segments along u give the
/// line b = const they lie on, those along v the line a = const, where
/// they run along at least [`CUT_SPAN_FRACTION`] of the region's extent
/// (collinear pieces together). Where a solid crosses the region, the
/// outline of its section is such segments, so its corners need no lines
/// of their own; a small solid standing on a large face (a desk's leg on a
/// floor) gives none, whose lines would cut the whole face into slivers.
/// A shorter segment becomes a line too when both its ends lie on such
/// lines or on the region's bounds: it closes a cell of that grid (the
/// edge of a fin in front of the slab it runs through, between the lines
/// of the fin's sides), so no slab is left half buried. A desk leg's
/// footprint on a floor cuts nothing: its sides are no lines.
fn cut_lines(
    segments: &[[DVec3; 2]],
    corners: &[DVec3],
    (u, v): (DVec3, DVec3),
    ab: &dyn Fn(DVec3) -> (f64, f64),
    snap: f64,
) -> (Vec<f64>, Vec<f64>) {
    let range = |k: usize| {
        corners
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &p| {
                let x = if k == 0 { ab(p).0 } else { ab(p).1 };
                (lo.min(x), hi.max(x))
            })
    };
    let ranges = [range(0), range(1)];
    // Per direction of the lines (0: a = const, 1: b = const): each
    // segment's line coordinate and its ends along that line.
    let mut spans: [Vec<Span>; 2] = [Vec::new(), Vec::new()];
    for &[p, q] in segments {
        let d = q - p;
        if d.length() <= snap {
            continue;
        }
        let ((ap, bp), (aq, bq)) = (ab(p), ab(q));
        let (k, at, ends) = if parallel(d, u) {
            (1, 0.5 * (bp + bq), (ap.min(aq), ap.max(aq)))
        } else if parallel(d, v) {
            (0, 0.5 * (ap + aq), (bp.min(bq), bp.max(bq)))
        } else {
            continue;
        };
        let (lo, hi) = ranges[k];
        let (alo, ahi) = ranges[1 - k];
        if at > lo + snap && at < hi - snap && ends.1.min(ahi) > ends.0.max(alo) {
            spans[k].push((at, ends));
        }
    }
    // Collinear pieces (a section's edge comes in one piece per triangle
    // it crosses), and those that run along enough of the region.
    let groups = spans.each_mut().map(|list| collinear(list, snap));
    let long = |k: usize, g: &std::ops::Range<usize>| {
        let (alo, ahi) = ranges[1 - k];
        let covered: f64 = spans[k][g.clone()]
            .iter()
            .map(|(_, (e0, e1))| e1.min(ahi) - e0.max(alo))
            .sum();
        covered >= CUT_SPAN_FRACTION * (ahi - alo)
    };
    let [a, b] = [0, 1].map(|k| {
        let lines = groups[k].iter().filter(|g| long(k, g));
        lines.map(|g| spans[k][g.start].0).collect::<Vec<f64>>()
    });
    // Shorter ones that close a cell of those lines.
    let with_closing = |k: usize, own: &[f64], across: &[f64]| {
        let short = groups[k].iter().filter(|g| !long(k, g));
        let closing =
            short.filter(|g| closes(&spans[k][(*g).clone()], across, ranges[1 - k], snap));
        let mut lines: Vec<f64> = own
            .iter()
            .copied()
            .chain(closing.map(|g| spans[k][g.start].0))
            .collect();
        lines.sort_by(f64::total_cmp);
        lines
    };
    (with_closing(0, &a, &b), with_closing(1, &b, &a))
}

/// A segment's line coordinate and its ends along the line.
type Span = (f64, (f64, f64));

/// Sorts `list` by line and returns its runs of lines within `snap` of
/// the run's first.
fn collinear(list: &mut [Span], snap: f64) -> Vec<std::ops::Range<usize>> {
    list.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out = Vec::new();
    let mut i = 0;
    while i < list.len() {
        let mut j = i + 1;
        while j < list.len() && list[j].0 - list[i].0 <= snap {
            j += 1;
        }
        out.push(i..j);
        i = j;
    }
    out
}

/// Whether collinear pieces `run`, joined where they touch, give a stretch
/// whose two ends lie on lines `across` or on the bounds `(lo, hi)`
/// ([`cut_lines`]).
fn closes(run: &[Span], across: &[f64], (lo, hi): (f64, f64), snap: f64) -> bool {
    let on_line = |x: f64| {
        (x - lo).abs() <= snap
            || (x - hi).abs() <= snap
            || across.iter().any(|&l| (x - l).abs() <= snap)
    };
    let mut run = run.to_vec();
    run.sort_by(|x, y| x.1 .0.total_cmp(&y.1 .0));
    let (mut start, mut end) = run[0].1;
    for &(_, (e0, e1)) in &run[1..] {
        if e0 > end + snap {
            if on_line(start) && on_line(end) {
                return true;
            }
            start = e0;
        }
        end = end.max(e1);
    }
    on_line(start) && on_line(end)
}

/// Marks the inside slabs whose middle (a, b) is `buried` as outside;
/// whether there were any.
fn bury_slabs(
    inside: &mut [bool],
    a_lines: &[f64],
    b_lines: &[f64],
    buried: &dyn Fn(f64, f64) -> bool,
) -> bool {
    let ns = a_lines.len() - 1;
    let mut any = false;
    for (k, slab) in inside.iter_mut().enumerate() {
        let (col, row) = (k % ns, k / ns);
        let a = 0.5 * (a_lines[col] + a_lines[col + 1]);
        let b = 0.5 * (b_lines[row] + b_lines[row + 1]);
        if *slab && buried(a, b) {
            *slab = false;
            any = true;
        }
    }
    any
}

/// A 5 × 3 m wall in the plane y = 0 (x along it, z up) with a 2.4 ×
/// 1.4 m window, ear-clipped into eight triangles from the wall's corners
/// to the window's: a test surface of this module and of `patches.rs`.
#[cfg(test)]
pub(crate) fn window_wall() -> Vec<Triangle> {
    let v = |x: f64, z: f64| DVec3::new(x, 0.0, z);
    let (w, h) = (
        [v(0., 0.), v(5., 0.), v(5., 3.), v(0., 3.)],
        [v(1.3, 0.9), v(3.7, 0.9), v(3.7, 2.3), v(1.3, 2.3)],
    );
    let mut t = Vec::new();
    for k in 0..4 {
        let (a, b) = (w[k], w[(k + 1) % 4]);
        let (c, d) = (h[k], h[(k + 1) % 4]);
        t.push(Triangle::new(a, b, d, 0));
        t.push(Triangle::new(a, d, c, 0));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, z: f64) -> DVec3 {
        DVec3::new(x, 0.0, z)
    }

    /// The quad p0 p1 p2 p3 as two triangles.
    fn quad(p: [DVec3; 4], material: u32) -> [Triangle; 2] {
        [
            Triangle::new(p[0], p[1], p[2], material),
            Triangle::new(p[0], p[2], p[3], material),
        ]
    }

    /// A 5 × 3 m wall cut into n × n tiles.
    fn tiles(n: usize) -> Vec<Triangle> {
        let at = |a: f64, b: f64| v(5.0 * a / n as f64, 3.0 * b / n as f64);
        let mut out = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (a, b) = (i as f64, j as f64);
                out.extend(quad(
                    [
                        at(a, b),
                        at(a + 1.0, b),
                        at(a + 1.0, b + 1.0),
                        at(a, b + 1.0),
                    ],
                    0,
                ));
            }
        }
        out
    }

    /// A region of the triangles `members` without T-junctions (its shape
    /// not yet known).
    fn plain_region(members: &[u32]) -> Region {
        Region {
            triangles: members.to_vec(),
            shape: RegionShape::Loose,
            seams: Seams::default(),
        }
    }

    fn one_region(t: &[Triangle]) -> Region {
        let class = vec![Some(0u32); t.len()];
        let mut r = regions(t, &class);
        assert_eq!(r.len(), 1, "{r:?}");
        r.pop().unwrap()
    }

    fn grid_of(r: &Region) -> &RegionGrid {
        match &r.shape {
            RegionShape::Grid(g) => g,
            other => panic!("not a grid: {other:?}"),
        }
    }

    #[test]
    fn a_tiled_wall_is_one_parallelogram_however_it_was_cut() {
        for n in [1, 2, 10] {
            let r = one_region(&tiles(n));
            let g = grid_of(&r);
            assert_eq!(
                (g.s_lines.len(), g.t_lines.len(), g.inside.clone()),
                (2, 2, vec![true])
            );
            let area = g.e1.cross(g.e2).length();
            assert!((area - 15.0).abs() < 1e-9, "{n}: {area}");
            // Every outline run is a whole side of the wall.
            for runs in outline_runs(&tiles(n), &r) {
                for [a, b] in runs.into_iter().flatten() {
                    let len = (b - a).length();
                    assert!(
                        (len - 5.0).abs() < 1e-9 || (len - 3.0).abs() < 1e-9,
                        "{n}: {len}"
                    );
                }
            }
        }
    }

    /// A wall with a window, ear-clipped into eight triangles from the
    /// wall's corners to the window's: one region, a 3 × 3 grid of slabs
    /// with the window's slab outside.
    #[test]
    fn a_wall_clipped_around_its_window_is_a_grid_with_a_hole() {
        let t = window_wall();
        let r = one_region(&t);
        let g = grid_of(&r);
        assert_eq!(g.slabs(), (3, 3));
        let expected: Vec<bool> = (0..9).map(|k| k != 4).collect();
        assert_eq!(g.inside, expected);
        let s_m: Vec<f64> = g.s_lines.iter().map(|s| s * g.e1.length()).collect();
        for (got, want) in s_m.iter().zip([0.0, 1.3, 3.7, 5.0]) {
            assert!((got - want).abs() < 1e-12, "{s_m:?}");
        }
    }

    #[test]
    fn an_l_shaped_floor_is_a_grid_and_a_gable_keeps_its_triangles() {
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let mut floor = quad([p(0., 0.), p(4., 0.), p(4., 2.), p(0., 2.)], 0).to_vec();
        floor.extend(quad([p(0., 2.), p(2., 2.), p(2., 5.), p(0., 5.)], 0));
        // The second quad shares only part of the first's edge (a
        // T-junction); the same floor with the first cut at x = 2 shares it.
        let mut shared = quad([p(0., 0.), p(2., 0.), p(2., 2.), p(0., 2.)], 0).to_vec();
        shared.extend(quad([p(2., 0.), p(4., 0.), p(4., 2.), p(2., 2.)], 0));
        shared.extend(quad([p(0., 2.), p(2., 2.), p(2., 5.), p(0., 5.)], 0));
        let r = one_region(&shared);
        let g = grid_of(&r);
        assert_eq!(g.slabs(), (2, 2));
        assert_eq!(g.inside.iter().filter(|&&x| x).count(), 3);
        // Joined across the T-junction: the same grid.
        assert_eq!(one_region(&floor).shape, r.shape);
        // A gable end: a rectangle under a triangle.
        let mut gable = quad([v(0., 0.), v(6., 0.), v(6., 3.), v(0., 3.)], 0).to_vec();
        gable.push(Triangle::new(v(0., 3.), v(6., 3.), v(3., 5.), 0));
        assert_eq!(one_region(&gable).shape, RegionShape::Loose);
    }

    #[test]
    fn materials_planes_and_folds_keep_regions_apart() {
        let t = quad([v(0., 0.), v(2., 0.), v(2., 1.), v(0., 1.)], 0);
        let class_pair = |a: u32, b: u32| vec![Some(a), Some(b)];
        assert_eq!(regions(&t, &class_pair(0, 0)).len(), 1);
        assert_eq!(regions(&t, &class_pair(0, 1)).len(), 2);
        assert_eq!(regions(&t, &[Some(0), None]).len(), 1);
        // Folded over the shared edge: coplanar but overlapping.
        let folded = [
            Triangle::new(v(0., 0.), v(2., 0.), v(2., 1.), 0),
            Triangle::new(v(0., 0.), v(2., 1.), v(1.5, 0.2), 0),
        ];
        assert_eq!(regions(&folded, &class_pair(0, 0)).len(), 2);
        // Bent along the shared edge.
        let bent = [
            Triangle::new(v(0., 0.), v(2., 0.), v(2., 1.), 0),
            Triangle::new(v(0., 0.), v(2., 1.), DVec3::new(0.0, 0.5, 1.0), 0),
        ];
        assert_eq!(regions(&bent, &class_pair(0, 0)).len(), 2);
    }

    /// A 6 × 3 m wall (x, z) that a fin's section (0.3 m wide, full
    /// height) and a short stub (0.2 m of the height) meet: the fin's sides
    /// become grid lines and its slab is left out when buried; the stub,
    /// along less than half the wall, gives no line.
    #[test]
    fn solids_that_cut_a_region_give_lines_and_buried_slabs() {
        let wall = quad([v(0., 0.), v(6., 0.), v(6., 3.), v(0., 3.)], 0);
        let members = plain_region(&[0, 1]);
        let segments = [
            [v(2.0, 0.0), v(2.0, 3.0)],
            [v(2.3, 0.0), v(2.3, 3.0)],
            [v(4.0, 0.0), v(4.0, 0.2)],
        ];
        let buried = |p: DVec3| p.x > 2.0 && p.x < 2.3;
        let cuts = Cuts {
            segments: &segments,
            triangles: 2,
            buried: &buried,
        };
        let g = cut_grid(&wall, &members, cuts).expect("a grid");
        assert!(g.cut);
        let lines: Vec<f64> = g.s_lines.iter().map(|s| 6.0 * s).collect();
        let (ns, nt) = g.slabs();
        let (axis, n) = if (g.e1.length() - 6.0).abs() < 1e-9 {
            (lines, ns)
        } else {
            (g.t_lines.iter().map(|t| 6.0 * t).collect(), nt)
        };
        assert_eq!(n, 3, "{axis:?}");
        assert!((axis[1] - 2.0).abs() < 1e-9 && (axis[2] - 2.3).abs() < 1e-9);
        assert_eq!(g.inside.iter().filter(|&&x| x).count(), 2);
        // Nothing buried and no line: the region is not cut.
        let cuts = Cuts {
            segments: &segments[2..],
            triangles: 1,
            buried: &|_| false,
        };
        assert!(!cut_grid(&wall, &members, cuts).expect("a grid").cut);
    }

    /// A fin through the front half of a slab's face: its sides give lines,
    /// and its front edge (short, in two pieces, its ends on those lines)
    /// closes the cell under the fin, so only that cell is left out. A
    /// small square standing on the face (a desk's leg) gives no line.
    #[test]
    fn a_short_edge_between_two_lines_closes_their_cell() {
        let face = quad([v(0., 0.), v(6., 0.), v(6., 1.2), v(0., 1.2)], 0);
        let members = plain_region(&[0, 1]);
        let segments = [
            [v(2.0, 0.0), v(2.0, 0.6)],
            [v(2.3, 0.0), v(2.3, 0.6)],
            [v(2.0, 0.6), v(2.1, 0.6)],
            [v(2.1, 0.6), v(2.3, 0.6)],
            // The leg: a 0.1 m square.
            [v(4.0, 0.9), v(4.1, 0.9)],
            [v(4.1, 0.9), v(4.1, 1.0)],
            [v(4.1, 1.0), v(4.0, 1.0)],
            [v(4.0, 1.0), v(4.0, 0.9)],
        ];
        let buried = |p: DVec3| {
            (p.x > 2.0 && p.x < 2.3 && p.z < 0.6)
                || (p.x > 4.0 && p.x < 4.1 && p.z > 0.9 && p.z < 1.0)
        };
        let cuts = Cuts {
            segments: &segments,
            triangles: 2,
            buried: &buried,
        };
        let g = cut_grid(&face, &members, cuts).expect("a grid");
        assert!(g.cut);
        // Lines in metres along x and along z, whichever axis is which.
        let along = |lines: &[f64], e: DVec3| -> (bool, Vec<f64>) {
            (
                e.x.abs() > e.z.abs(),
                lines.iter().map(|l| l * e.length()).collect(),
            )
        };
        let (s_is_x, s) = along(&g.s_lines, g.e1);
        let (_, t) = along(&g.t_lines, g.e2);
        let (xs, zs) = if s_is_x { (s, t) } else { (t, s) };
        let near = |list: &[f64], x: f64| list.iter().any(|&l| (l - x).abs() < 1e-9);
        assert!(near(&xs, 2.0) && near(&xs, 2.3), "{xs:?}");
        assert!(
            near(&zs, 0.6),
            "the fin's front edge closes its cell: {zs:?}"
        );
        assert!(
            !near(&xs, 4.0) && !near(&zs, 0.9),
            "the leg cuts nothing: {xs:?} {zs:?}"
        );
        let (ns, nt) = g.slabs();
        assert_eq!(ns * nt, 6);
        assert_eq!(g.inside.iter().filter(|&&x| x).count(), 5);
    }
}
