//! Back faces of closed shells, which no point outside the shell can see.
//!
//! Along any ray from a point outside a closed opaque shell
//! ([`super::closed`]), the first crossing of that shell enters it, through a
//! triangle whose outward side faces the point. A triangle of the shell whose
//! *inward* side faces the point is therefore always behind another triangle
//! of the same shell, whatever else the scene holds, and the band kernel
//! need not cut it by any sample plane (docs/method.md, "Back faces of
//! closed shells"). A street point of a city of boxes is then spared about
//! half of every block it sees.
//!
//! "Outside" is decided conservatively by the shell's bounding box: a point
//! inside the box (inside the solid itself, a node on the shell's own
//! surface, or a point in the notch of an L-shaped block) culls nothing of
//! that shell. A triangle whose plane holds the point is seen edge-on at
//! most and is kept.

use glam::DVec3;

use super::bvh::Aabb;
use super::closed::Shell;
use super::Triangle;

/// The triangles of closed shells, by shell, with each shell's bounds.
#[derive(Clone, Debug, Default)]
pub struct BackFaces {
    /// Per triangle: its shell's index into `bounds`, and whether its front
    /// (the side its winding's normal points to) faces inside.
    of_triangle: Vec<Option<(u32, bool)>>,
    /// Per shell, the bounding box of its vertices.
    bounds: Vec<Aabb>,
}

impl BackFaces {
    /// From the scene's triangles and their closed shells
    /// ([`super::closed::shells`]).
    pub fn new(triangles: &[Triangle], shells: &[Option<Shell>]) -> BackFaces {
        let mut index_of_id = std::collections::HashMap::new();
        let mut bounds: Vec<Aabb> = Vec::new();
        let of_triangle = triangles
            .iter()
            .zip(shells)
            .map(|(t, shell)| {
                let shell = (*shell)?;
                let k = *index_of_id.entry(shell.id).or_insert_with(|| {
                    bounds.push(Aabb::EMPTY);
                    bounds.len() - 1
                });
                for v in t.vertices {
                    bounds[k].grow_point(v);
                }
                Some((k as u32, shell.front_is_inside))
            })
            .collect();
        BackFaces {
            of_triangle,
            bounds,
        }
    }

    /// Whether triangle `index` (`tri`) shows `p` its inward side while `p`
    /// lies outside the bounds of the triangle's closed shell: then the
    /// triangle is hidden from `p` by its own shell.
    #[inline]
    pub fn hidden_from(&self, index: u32, tri: &Triangle, p: DVec3) -> bool {
        let Some(&Some((shell, front_is_inside))) = self.of_triangle.get(index as usize) else {
            return false;
        };
        let b = &self.bounds[shell as usize];
        if !(p.cmplt(b.min).any() || p.cmpgt(b.max).any()) {
            return false;
        }
        let [a, v1, v2] = tri.vertices;
        let side = (v1 - a).cross(v2 - a).dot(p - a);
        // `side` > 0: p is on the front side. Zero: p in the plane.
        side != 0.0 && (side > 0.0) == front_is_inside
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::closed::shells;
    use crate::geometry::mesh::cuboid;

    fn triangles(faces: Vec<[DVec3; 3]>) -> Vec<Triangle> {
        faces
            .into_iter()
            .map(|[a, b, c]| Triangle::new(a, b, c, 0))
            .collect()
    }

    fn back_faces(tris: &[Triangle]) -> BackFaces {
        BackFaces::new(tris, &shells(tris, &vec![true; tris.len()]))
    }

    /// The triangles of the unit cube whose outward normal points away
    /// from `p` are hidden from it, and only those, with the windings
    /// reversed or not.
    #[test]
    fn a_cube_hides_the_faces_turned_away_from_an_outside_point() {
        for reversed in [false, true] {
            let mut faces = cuboid(DVec3::ZERO, DVec3::ONE);
            if reversed {
                for f in &mut faces {
                    f.swap(1, 2);
                }
            }
            let tris = triangles(faces);
            let bf = back_faces(&tris);
            for p in [
                DVec3::new(0.5, 0.5, 3.0),
                DVec3::new(-2.0, 0.3, 0.4),
                DVec3::new(4.0, 5.0, -6.0),
                DVec3::new(0.5, 0.5, 1.0 + 1e-9),
            ] {
                for (i, t) in tris.iter().enumerate() {
                    let centre = (t.vertices[0] + t.vertices[1] + t.vertices[2]) / 3.0;
                    let outward = (centre - DVec3::splat(0.5)).round();
                    let turned_away = outward.dot(p - centre) < 0.0;
                    assert_eq!(bf.hidden_from(i as u32, t, p), turned_away, "{p} face {i}");
                }
            }
        }
    }

    /// Inside the shell's bounds nothing is culled (not from inside the
    /// solid, where every face shows its inward side, nor from a point on
    /// its surface), and a shell that is not closed culls nothing.
    #[test]
    fn nothing_is_hidden_within_the_shell_bounds() {
        let cube = triangles(cuboid(DVec3::ZERO, DVec3::ONE));
        let bf = back_faces(&cube);
        for p in [DVec3::splat(0.5), DVec3::new(0.5, 0.5, 1.0)] {
            for (i, t) in cube.iter().enumerate() {
                assert!(!bf.hidden_from(i as u32, t, p), "{p} face {i}");
            }
        }
        let open = triangles(cuboid(DVec3::ZERO, DVec3::ONE)[2..].to_vec());
        let bf = back_faces(&open);
        let far = DVec3::new(0.5, 0.5, 9.0);
        assert!(open
            .iter()
            .enumerate()
            .all(|(i, t)| !bf.hidden_from(i as u32, t, far)));
    }
}
