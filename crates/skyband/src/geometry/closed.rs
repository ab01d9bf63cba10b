//! Closed opaque shells (a cabinet, a desk leg, a box): no daylight reaches
//! their inside, so the inward sides of their triangles stay dark whatever
//! the sky, and need no kernel run.
//!
//! A shell is a set of opaque triangles joined along edges (shared vertex
//! positions) in which every edge belongs to exactly two triangles and the
//! windings can be made consistent (a closed orientable surface). Its inside
//! is told by the sign of the enclosed volume.

use crate::geometry::Triangle;

type Key = [u64; 3];

fn key(p: glam::DVec3) -> Key {
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

/// For each triangle, `Some(front_is_inside)` when it belongs to a closed
/// shell of triangles with `opaque[i]` set, `None` otherwise.
pub fn inside_sides(triangles: &[Triangle], opaque: &[bool]) -> Vec<Option<bool>> {
    shells(triangles, opaque)
        .into_iter()
        .map(|s| s.map(|s| s.front_is_inside))
        .collect()
}

/// A triangle's closed shell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shell {
    /// The shell's number: the index of its first triangle.
    pub id: u32,
    /// Whether the triangle's front (its winding's normal) faces inside.
    pub front_is_inside: bool,
}

/// For each triangle, its closed shell ([`inside_sides`]), if any.
pub fn shells(triangles: &[Triangle], opaque: &[bool]) -> Vec<Option<Shell>> {
    let n = triangles.len();
    let mut out = vec![None; n];
    let edges = sorted_edges(triangles, opaque);
    // Neighbours across manifold edges. Where more than two triangles meet
    // at an edge (two boxes stacked edge to edge), each shell must have two
    // of them there, checked once the shells are known.
    let mut neighbours = vec![Adjacent::<(u32, bool)>::default(); n];
    let mut shared = vec![Adjacent::<u32>::default(); n];
    let mut edge_lists: Vec<&[EdgeEntry]> = Vec::new();
    // (The order of the edges does not matter: a closed shell's orientation
    // is fixed by its first triangle.)
    for list in edges.chunk_by(|a, b| a.edge == b.edge) {
        if let [a, b] = list {
            // Consistent windings run a shared edge in opposite directions:
            // `same` marks a pair whose windings disagree.
            let same = a.forward == b.forward;
            neighbours[a.triangle as usize].push((b.triangle, same));
            neighbours[b.triangle as usize].push((a.triangle, same));
        } else {
            for e in list {
                shared[e.triangle as usize].push(edge_lists.len() as u32);
            }
            edge_lists.push(list);
        }
    }
    // Walk each component, orienting its triangles (flip[t]).
    let mut shell = vec![u32::MAX; n];
    let mut flip = vec![false; n];
    let mut stack = Vec::new();
    let mut component = Vec::new();
    for start in 0..n {
        if shell[start] != u32::MAX || !opaque[start] {
            continue;
        }
        let id = start as u32;
        shell[start] = id;
        stack.push(start as u32);
        component.clear();
        let mut closed = true;
        while let Some(t) = stack.pop() {
            component.push(t);
            closed &= neighbours[t as usize].len() + shared[t as usize].len() == 3;
            for &(u, same) in neighbours[t as usize].as_slice() {
                let want = flip[t as usize] ^ same;
                if shell[u as usize] != u32::MAX {
                    closed &= flip[u as usize] == want;
                } else {
                    shell[u as usize] = id;
                    flip[u as usize] = want;
                    stack.push(u);
                }
            }
        }
        closed &= component.iter().all(|&t| {
            shared[t as usize]
                .as_slice()
                .iter()
                .all(|&e| pairs_within(edge_lists[e as usize], id, &shell, &flip))
        });
        if !closed {
            continue;
        }
        // Signed volume with the consistent orientation, relative to the
        // component's first vertex (for precision).
        let o = triangles[component[0] as usize].vertices[0];
        let (mut volume, mut scale) = (0.0, 0.0f64);
        for &t in &component {
            let [a, b, c] = triangles[t as usize].vertices.map(|v| v - o);
            let v = a.dot(b.cross(c));
            volume += if flip[t as usize] { -v } else { v };
            scale = scale.max(a.length()).max(b.length()).max(c.length());
        }
        if volume.abs() <= 1e-9 * scale * scale * scale {
            continue;
        }
        for &t in &component {
            // The oriented normals point out when the volume is positive.
            out[t as usize] = Some(Shell {
                id,
                front_is_inside: flip[t as usize] == (volume > 0.0),
            });
        }
    }
    out
}

/// Whether shell `id` has exactly two triangles at an edge shared by more
/// (`list`), run in opposite directions once oriented.
fn pairs_within(list: &[EdgeEntry], id: u32, shell: &[u32], flip: &[bool]) -> bool {
    let mut own = list
        .iter()
        .filter(|e| shell[e.triangle as usize] == id)
        .map(|e| e.forward ^ flip[e.triangle as usize]);
    match (own.next(), own.next(), own.next()) {
        (Some(a), Some(b), None) => a != b,
        _ => false,
    }
}

/// One triangle's side of an edge: the edge as its two vertex numbers
/// (smaller first, packed), the triangle, and whether its winding runs the
/// edge from the smaller number to the larger.
#[derive(Clone, Copy, Debug)]
struct EdgeEntry {
    edge: u64,
    triangle: u32,
    forward: bool,
}

/// The edges of the opaque triangles, sorted by edge and triangle, with the
/// vertices numbered by position (equal coordinates, one number). A sort of
/// small records instead of a map of lists: a city of a million triangles
/// takes a fraction of a second.
fn sorted_edges(triangles: &[Triangle], opaque: &[bool]) -> Vec<EdgeEntry> {
    let mut corners: Vec<(Key, u32)> = triangles
        .iter()
        .enumerate()
        .filter(|&(ti, _)| opaque[ti])
        .flat_map(|(ti, t)| (0..3).map(move |c| (key(t.vertices[c]), (3 * ti + c) as u32)))
        .collect();
    corners.sort_unstable();
    let mut number = vec![u32::MAX; 3 * triangles.len()];
    for (vertex, group) in corners.chunk_by(|a, b| a.0 == b.0).enumerate() {
        for &(_, slot) in group {
            number[slot as usize] = vertex as u32;
        }
    }
    let mut edges = Vec::with_capacity(corners.len());
    for (ti, _) in triangles.iter().enumerate().filter(|&(ti, _)| opaque[ti]) {
        for c in 0..3 {
            let (a, b) = (number[3 * ti + c], number[3 * ti + (c + 1) % 3]);
            if a == b {
                continue;
            }
            edges.push(EdgeEntry {
                edge: (u64::from(a.min(b)) << 32) | u64::from(a.max(b)),
                triangle: ti as u32,
                forward: a < b,
            });
        }
    }
    edges.sort_unstable_by_key(|e| (e.edge, e.triangle, e.forward));
    edges
}

/// Up to three entries of a triangle (one per edge), without allocating.
#[derive(Clone, Copy, Debug, Default)]
struct Adjacent<T: Copy + Default> {
    items: [T; 3],
    len: u8,
}

impl<T: Copy + Default> Adjacent<T> {
    /// Adds an entry. Each of a triangle's edges adds one to its
    /// neighbours or its shared edges, so a fourth cannot come; were it to,
    /// it would be counted but not kept, and the shell's edge count fail.
    fn push(&mut self, item: T) {
        if (self.len as usize) < 3 {
            self.items[self.len as usize] = item;
        }
        self.len = self.len.saturating_add(1);
    }
    fn len(&self) -> usize {
        self.len as usize
    }
    fn as_slice(&self) -> &[T] {
        &self.items[..self.len().min(3)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn quad(out: &mut Vec<Triangle>, p: [DVec3; 4], flip_second: bool) {
        out.push(Triangle::new(p[0], p[1], p[2], 0));
        if flip_second {
            out.push(Triangle::new(p[0], p[3], p[2], 0));
        } else {
            out.push(Triangle::new(p[0], p[2], p[3], 0));
        }
    }

    fn cube(open_top: bool) -> Vec<Triangle> {
        let v = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        let mut t = Vec::new();
        // Mixed windings on purpose.
        quad(
            &mut t,
            [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)],
            false,
        );
        if !open_top {
            quad(
                &mut t,
                [v(0., 0., 1.), v(1., 0., 1.), v(1., 1., 1.), v(0., 1., 1.)],
                true,
            );
        }
        quad(
            &mut t,
            [v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 1.), v(0., 0., 1.)],
            false,
        );
        quad(
            &mut t,
            [v(0., 1., 0.), v(0., 1., 1.), v(1., 1., 1.), v(1., 1., 0.)],
            true,
        );
        quad(
            &mut t,
            [v(0., 0., 0.), v(0., 1., 0.), v(0., 1., 1.), v(0., 0., 1.)],
            false,
        );
        quad(
            &mut t,
            [v(1., 0., 0.), v(1., 0., 1.), v(1., 1., 1.), v(1., 1., 0.)],
            false,
        );
        t
    }

    #[test]
    fn a_closed_cube_knows_its_inside_whatever_the_windings() {
        let t = cube(false);
        let sides = inside_sides(&t, &vec![true; t.len()]);
        let centre = DVec3::splat(0.5);
        for (tri, s) in t.iter().zip(&sides) {
            let front_faces_centre = tri.normal().dot(centre - tri.centroid()) > 0.0;
            assert_eq!(*s, Some(front_faces_centre));
        }
    }

    #[test]
    fn an_open_box_or_a_glass_lid_is_not_closed() {
        let t = cube(true);
        assert!(inside_sides(&t, &vec![true; t.len()])
            .iter()
            .all(|s| s.is_none()));
        let t = cube(false);
        let mut opaque = vec![true; t.len()];
        opaque[2] = false;
        assert!(inside_sides(&t, &opaque).iter().all(|s| s.is_none()));
    }

    /// Two unit cubes stacked edge to edge (as a parapet stands on a
    /// block): four triangles meet along each shared edge, two of each
    /// cube, and both are closed.
    #[test]
    fn boxes_that_share_an_edge_are_both_closed() {
        let mut t = cube(false);
        let shift = DVec3::new(0.0, 1.0, 1.0);
        let n = t.len();
        for k in 0..n {
            let [a, b, c] = t[k].vertices.map(|v| v + shift);
            t.push(Triangle::new(a, b, c, 0));
        }
        let sides = inside_sides(&t, &vec![true; t.len()]);
        for (k, (tri, s)) in t.iter().zip(&sides).enumerate() {
            let centre = DVec3::splat(0.5) + if k < n { DVec3::ZERO } else { shift };
            let front_faces_centre = tri.normal().dot(centre - tri.centroid()) > 0.0;
            assert_eq!(*s, Some(front_faces_centre), "triangle {k}");
        }
        // With one face of the upper cube gone, it is open; the lower is not.
        let open: Vec<Triangle> = t
            .iter()
            .take(n + 2)
            .chain(t.iter().skip(n + 4))
            .copied()
            .collect();
        let sides = inside_sides(&open, &vec![true; open.len()]);
        assert!(sides[..n].iter().all(|s| s.is_some()));
        assert!(sides[n..].iter().all(|s| s.is_none()));
    }
}
