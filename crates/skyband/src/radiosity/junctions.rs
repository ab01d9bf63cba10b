//! T-junctions: where a vertex of one triangle lies inside an edge of
//! another in the same plane.
//!
//! Exporters write a wall with a window as four rectangles around it: the
//! rectangle below the window spans the wall's width, the two beside it
//! stand on its top edge, and their corners lie inside that edge instead
//! of sharing it. The surface is the same as an ear-clipped wall whose
//! triangles share every edge, so its region must be too ([`super::regions`]):
//! two triangles whose edges lie on one line and overlap, one on each side
//! of it, join one region, and each such edge is cut at the other's
//! vertices, so that the region's outline (its edges used once) is the
//! surface's outline whichever way it was cut. Only edges that no other
//! triangle shares exactly are looked at (see docs/method.md, "Meshing
//! independence").

use std::collections::HashMap;

use glam::DVec3;

use super::regions::{key, mergeable_normals, Key};
use crate::geometry::{Bvh, Triangle};

/// Collinear within this fraction of the longer edge's length: the
/// rounding of coordinates written to about six significant digits (as
/// the regions' own snapping).
const COLLINEAR_RELATIVE: f64 = 1e-6;

/// The T-junctions of a scene's triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Junctions {
    /// Per triangle, per edge k (from vertex k to k + 1) that has them: the
    /// other triangles' vertices strictly inside it, in order from vertex k.
    pub(super) cuts: HashMap<u32, Vec<(u8, Vec<DVec3>)>>,
    /// Pairs of triangles whose edges overlap along a line, one on each
    /// side of it, in one plane and of one class: they join one region.
    pub(super) joined: Vec<(u32, u32)>,
    /// Ends of overlapping edges that lie within a snap of each other but
    /// differ in their bits (a corner written as x1 + (w − x1) beside one
    /// written as w): each such position's key and the position it stands
    /// for, so that the pieces of the two edges meet exactly.
    weld: HashMap<Key, DVec3>,
}

/// A region's share of the [`Junctions`]: its triangles' edges cut at
/// T-junctions, with their ends welded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Seams {
    /// (triangle, edge) and the positions inside that edge, in order.
    cuts: Vec<((u32, u8), Vec<DVec3>)>,
    /// Welded positions by key, sorted.
    weld: Vec<(Key, DVec3)>,
}

impl Seams {
    /// The pieces of triangle `t`'s edge k (from `p` to `q`) between its
    /// T-junctions, from `p`, their ends welded.
    pub(super) fn pieces(&self, t: u32, k: usize, p: DVec3, q: DVec3) -> Vec<(DVec3, DVec3)> {
        let welded = |x: DVec3| match self.weld.binary_search_by_key(&key(x), |w| w.0) {
            Ok(i) => self.weld[i].1,
            Err(_) => x,
        };
        let (p, q) = (welded(p), welded(q));
        match self.cuts.binary_search_by_key(&(t, k as u8), |e| e.0) {
            Err(_) => vec![(p, q)],
            Ok(i) => {
                let cuts = &self.cuts[i].1;
                let mut out = Vec::with_capacity(cuts.len() + 1);
                let mut from = p;
                // Two cuts welded onto one position (or onto an end) would
                // leave a piece of no length, a false corner.
                for &c in cuts {
                    let c = welded(c);
                    if key(c) != key(from) && key(c) != key(q) {
                        out.push((from, c));
                        from = c;
                    }
                }
                out.push((from, q));
                out
            }
        }
    }
}

/// An edge no other triangle shares exactly: its triangle, its index, its
/// ends and the triangle's vertex opposite it.
#[derive(Clone, Copy)]
struct OpenEdge {
    triangle: u32,
    k: u8,
    p: DVec3,
    q: DVec3,
    apex: DVec3,
}

impl Junctions {
    /// The T-junctions among the triangles with a `class` (same class: may
    /// join, as in [`super::regions::regions`]), whose edges no other
    /// classed triangle shares exactly are `open`: (triangle, edge k).
    pub fn find<C: PartialEq>(
        triangles: &[Triangle],
        class: &[Option<C>],
        open: &[(u32, u8)],
    ) -> Junctions {
        let open: Vec<OpenEdge> = open
            .iter()
            .map(|&(t, k)| {
                let v = triangles[t as usize].vertices;
                let k = k as usize;
                OpenEdge {
                    triangle: t,
                    k: k as u8,
                    p: v[k],
                    q: v[(k + 1) % 3],
                    apex: v[(k + 2) % 3],
                }
            })
            .collect();
        let mut out = Junctions::default();
        if open.len() < 2 {
            return out;
        }
        // Each open edge as a flat triangle, to find those whose boxes meet.
        let flat: Vec<Triangle> = open
            .iter()
            .map(|e| Triangle::new(e.p, e.q, e.q, 0))
            .collect();
        let bvh = Bvh::build(&flat);
        let mut weld_pairs: Vec<(DVec3, DVec3)> = Vec::new();
        for (i, e) in open.iter().enumerate() {
            let length = (e.q - e.p).length();
            let pad = DVec3::splat(COLLINEAR_RELATIVE * length);
            let mut inside: Vec<(f64, DVec3)> = Vec::new();
            bvh.for_each_overlapping(e.p.min(e.q) - pad, e.p.max(e.q) + pad, |leaf| {
                for &j in leaf {
                    let f = &open[j as usize];
                    if j as usize == i
                        || f.triangle == e.triangle
                        || class[f.triangle as usize] != class[e.triangle as usize]
                        || !overlapping(e, f)
                    {
                        continue;
                    }
                    if !mergeable_normals(
                        &triangles[e.triangle as usize],
                        &triangles[f.triangle as usize],
                    ) {
                        continue;
                    }
                    let along = (e.q - e.p) / length;
                    let snap = COLLINEAR_RELATIVE * length.max((f.q - f.p).length());
                    for x in [f.p, f.q] {
                        let t = (x - e.p).dot(along);
                        if t > snap && t < length - snap {
                            inside.push((t, x));
                        }
                        for end in [e.p, e.q] {
                            if (x - end).length() <= snap && key(x) != key(end) {
                                weld_pairs.push((x, end));
                            }
                        }
                    }
                    let (a, b) = (e.triangle.min(f.triangle), e.triangle.max(f.triangle));
                    out.joined.push((a, b));
                }
                false
            });
            if !inside.is_empty() {
                inside.sort_by(|a, b| a.0.total_cmp(&b.0));
                inside.dedup_by(|a, b| a.1 == b.1);
                out.cuts
                    .entry(e.triangle)
                    .or_default()
                    .push((e.k, inside.into_iter().map(|x| x.1).collect()));
            }
        }
        out.joined.sort_unstable();
        out.joined.dedup();
        out.weld = weld(&weld_pairs);
        out
    }

    /// The share of the region of `members` (sorted).
    pub(super) fn seams_of(&self, members: &[u32], triangles: &[Triangle]) -> Seams {
        let mut cuts: Vec<((u32, u8), Vec<DVec3>)> = members
            .iter()
            .filter_map(|t| Some((*t, self.cuts.get(t)?)))
            .flat_map(|(t, edges)| edges.iter().map(move |(k, c)| ((t, *k), c.clone())))
            .collect();
        cuts.sort_unstable_by_key(|e| e.0);
        let mut weld: Vec<(Key, DVec3)> = Vec::new();
        if !self.weld.is_empty() {
            let positions = members
                .iter()
                .flat_map(|&t| triangles[t as usize].vertices)
                .chain(cuts.iter().flat_map(|c| c.1.iter().copied()));
            for x in positions {
                if let Some(&to) = self.weld.get(&key(x)) {
                    weld.push((key(x), to));
                }
            }
            weld.sort_unstable_by_key(|w| w.0);
            weld.dedup_by_key(|w| w.0);
        }
        Seams { cuts, weld }
    }

    /// Whether none were found.
    #[cfg(test)]
    fn is_empty(&self) -> bool {
        self.cuts.is_empty() && self.joined.is_empty()
    }
}

/// Positions that stand for one another (pairs within a snap), each
/// mapped to the one of its group with the smallest key.
fn weld(pairs: &[(DVec3, DVec3)]) -> HashMap<Key, DVec3> {
    let mut parent: HashMap<Key, (Key, DVec3)> = HashMap::new();
    fn root(parent: &HashMap<Key, (Key, DVec3)>, mut k: Key) -> (Key, DVec3) {
        loop {
            let (up, at) = parent[&k];
            if up == k {
                return (up, at);
            }
            k = up;
        }
    }
    for &(a, b) in pairs {
        for x in [a, b] {
            parent.entry(key(x)).or_insert((key(x), x));
        }
        let (ra, rb) = (root(&parent, key(a)), root(&parent, key(b)));
        if ra.0 != rb.0 {
            let (low, high) = if ra.0 < rb.0 { (ra, rb) } else { (rb, ra) };
            parent.insert(high.0, low);
        }
    }
    let keys: Vec<Key> = parent.keys().copied().collect();
    keys.into_iter()
        .filter_map(|k| {
            let (r, at) = root(&parent, k);
            (r != k).then_some((k, at))
        })
        .collect()
}

/// Whether edge `f` lies on the line of edge `e` and overlaps it over more
/// than a snap's length, their triangles on opposite sides of that line.
fn overlapping(e: &OpenEdge, f: &OpenEdge) -> bool {
    let d = e.q - e.p;
    let length = d.length();
    let f_length = (f.q - f.p).length();
    if length == 0.0 || f_length == 0.0 {
        return false;
    }
    let along = d / length;
    let snap = COLLINEAR_RELATIVE * length.max(f_length);
    let off_line = |x: DVec3| {
        let r = x - e.p;
        (r - along * r.dot(along)).length()
    };
    if off_line(f.p) > snap || off_line(f.q) > snap {
        return false;
    }
    let (a, b) = ((f.p - e.p).dot(along), (f.q - e.p).dot(along));
    let overlap = a.max(b).min(length) - a.min(b).max(0.0);
    if overlap <= snap {
        return false;
    }
    // Opposite sides: the apexes' offsets from the line point apart.
    let side = |x: DVec3| {
        let r = x - e.p;
        r - along * r.dot(along)
    };
    side(e.apex).dot(side(f.apex)) < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::radiosity::regions::edge_key;

    fn v(x: f64, z: f64) -> DVec3 {
        DVec3::new(x, 0.0, z)
    }

    /// [`Junctions::find`] with the open edges found here.
    fn find(t: &[Triangle], class: &[Option<u32>]) -> Junctions {
        let mut uses: HashMap<(Key, Key), u32> = HashMap::new();
        let edge = |i: usize, k: usize| {
            let v = t[i].vertices;
            edge_key(v[k], v[(k + 1) % 3])
        };
        for i in 0..t.len() {
            for k in 0..3 {
                *uses.entry(edge(i, k)).or_default() += 1;
            }
        }
        let open: Vec<(u32, u8)> = (0..t.len())
            .flat_map(|i| (0..3).map(move |k| (i, k)))
            .filter(|&(i, k)| class[i].is_some() && uses[&edge(i, k)] == 1)
            .map(|(i, k)| (i as u32, k as u8))
            .collect();
        Junctions::find(t, class, &open)
    }

    fn quad(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> [Triangle; 2] {
        [Triangle::new(a, b, c, 0), Triangle::new(a, c, d, 0)]
    }

    /// A 6 × 3 m wall with a window from x 2 to 4, z 1 to 2, as the four
    /// rectangles around it.
    fn rectangles() -> Vec<Triangle> {
        let mut t = Vec::new();
        t.extend(quad(v(0., 0.), v(6., 0.), v(6., 1.), v(0., 1.)));
        t.extend(quad(v(0., 2.), v(6., 2.), v(6., 3.), v(0., 3.)));
        t.extend(quad(v(0., 1.), v(2., 1.), v(2., 2.), v(0., 2.)));
        t.extend(quad(v(4., 1.), v(6., 1.), v(6., 2.), v(4., 2.)));
        t
    }

    #[test]
    fn the_rectangles_around_a_window_meet_at_their_t_junctions() {
        let t = rectangles();
        let j = find(&t, &vec![Some(0); t.len()]);
        // The bottom rectangle's top edge (triangle 1, edge 1: (6, 1) to
        // (0, 1)) is cut at the side rectangles' corners, from its start.
        assert_eq!(j.cuts.get(&1), Some(&vec![(1, vec![v(4., 1.), v(2., 1.)])]));
        // And so is the top rectangle's bottom edge (triangle 2, edge 0).
        assert_eq!(j.cuts.get(&2), Some(&vec![(0, vec![v(2., 2.), v(4., 2.)])]));
        // The side rectangles join the bottom and top ones; the bottom and
        // top ones meet nothing of each other.
        for pair in [(1, 4), (1, 6), (2, 5), (2, 7)] {
            assert!(j.joined.contains(&pair), "{pair:?} in {:?}", j.joined);
        }
        assert!(!j.joined.iter().any(|&(a, b)| a < 2 && (2..4).contains(&b)));
        assert_eq!(
            j.seams_of(&(0..8).collect::<Vec<u32>>(), &t)
                .pieces(1, 1, v(6., 1.), v(0., 1.)),
            vec![
                (v(6., 1.), v(4., 1.)),
                (v(4., 1.), v(2., 1.)),
                (v(2., 1.), v(0., 1.))
            ]
        );
    }

    /// The wall of a room as four rectangles around its window, each cut
    /// into 2 × 2 tiles whose corners are computed from the rectangle's
    /// (c0 + (c1 − c0)·a/2 + (c3 − c0)·b/2): corners that should meet
    /// come out a rounding apart (x1 + (w − x1) is not w). Welded, the
    /// wall is one grid region with the window's slab left out.
    #[test]
    fn corners_a_rounding_apart_are_welded_into_one_grid() {
        let (w, h) = (3.3507183177920408, 2.892833455854393);
        let (x0, x1, z0, z1) = (
            1.1485193334817203,
            1.925048406649086,
            0.5311627782084921,
            1.8245277471363217,
        );
        let rects = [
            [v(0., 0.), v(w, 0.), v(w, z0), v(0., z0)],
            [v(0., z1), v(w, z1), v(w, h), v(0., h)],
            [v(0., z0), v(x0, z0), v(x0, z1), v(0., z1)],
            [v(x1, z0), v(w, z0), v(w, z1), v(x1, z1)],
        ];
        let mut t = Vec::new();
        for c in rects {
            let at = |a: f64, b: f64| c[0] + (c[1] - c[0]) * (a / 2.0) + (c[3] - c[0]) * (b / 2.0);
            for (a, b) in [(0., 0.), (1., 0.), (0., 1.), (1., 1.)] {
                t.extend(quad(
                    at(a, b),
                    at(a + 1., b),
                    at(a + 1., b + 1.),
                    at(a, b + 1.),
                ));
            }
        }
        let r = super::super::regions::regions(&t, &vec![Some(0); t.len()]);
        assert_eq!(r.len(), 1);
        match &r[0].shape {
            super::super::regions::RegionShape::Grid(g) => {
                assert_eq!(g.slabs(), (3, 3));
                assert_eq!(g.inside.iter().filter(|&&x| x).count(), 8);
            }
            other => panic!("not a grid: {other:?}"),
        }
    }

    /// Two panels side by side on a long rectangle's top edge, their
    /// shared side a rounding apart (x = 3 on one, the next float on the
    /// other): both corners cut the long edge, and welded they are one
    /// position, not a piece of no length (a false corner, a grid line).
    #[test]
    fn cuts_welded_onto_one_position_leave_no_empty_piece() {
        let next = f64::from_bits(3.0f64.to_bits() + 1);
        let mut t = Vec::new();
        t.extend(quad(v(0., 0.), v(6., 0.), v(6., 1.), v(0., 1.)));
        t.extend(quad(v(0., 1.), v(3., 1.), v(3., 2.), v(0., 2.)));
        t.extend(quad(v(next, 1.), v(6., 1.), v(6., 2.), v(next, 2.)));
        let r = super::super::regions::regions(&t, &vec![Some(0); t.len()]);
        assert_eq!(r.len(), 1);
        match &r[0].shape {
            super::super::regions::RegionShape::Grid(g) => {
                assert_eq!((g.slabs(), g.inside.clone()), ((1, 1), vec![true]))
            }
            other => panic!("not a grid: {other:?}"),
        }
    }

    #[test]
    fn edges_shared_exactly_or_on_one_side_or_another_class_are_no_junctions() {
        // Two tiles sharing a whole edge.
        let mut t = Vec::new();
        t.extend(quad(v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)));
        t.extend(quad(v(1., 0.), v(2., 0.), v(2., 1.), v(1., 1.)));
        assert!(find(&t, &vec![Some(0); t.len()]).is_empty());
        // A small tile lying on a large one (the same side of the line).
        let mut over = Vec::new();
        over.extend(quad(v(0., 0.), v(4., 0.), v(4., 1.), v(0., 1.)));
        over.extend(quad(v(1., 0.), v(2., 0.), v(2., 0.5), v(1., 0.5)));
        assert!(find(&over, &vec![Some(0); over.len()]).joined.is_empty());
        // The rectangles, the side ones of another material.
        let r = rectangles();
        let class: Vec<_> = (0..r.len()).map(|k| Some((k >= 4) as u32)).collect();
        assert!(find(&r, &class).is_empty());
        // A perpendicular face along the same line.
        let mut bent = Vec::new();
        bent.extend(quad(v(0., 0.), v(4., 0.), v(4., 1.), v(0., 1.)));
        bent.extend(quad(
            v(1., 1.),
            v(2., 1.),
            DVec3::new(2., 1., 1.),
            DVec3::new(1., 1., 1.),
        ));
        assert!(find(&bent, &vec![Some(0); bent.len()]).is_empty());
    }
}
