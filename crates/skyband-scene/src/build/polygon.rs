//! `[[polygon]]`: a planar convex polygon, fan-triangulated.

use glam::DVec3;
use skyband::geometry::MaterialId;

use super::materials::Materials;
use super::{Ctx, Result};
use crate::schema::PolygonTable;

/// Relative tolerance of the planarity and convexity checks of `[[polygon]]`.
const POLYGON_TOLERANCE: f64 = 1e-6;

impl Ctx<'_> {
    pub(super) fn polygon(
        &self,
        t: &PolygonTable,
        key: &str,
        materials: &Materials,
    ) -> Result<Vec<([DVec3; 3], MaterialId)>> {
        let id = self.material_id(materials, &t.material, &format!("{key}.material"))?;
        let vertices_key = format!("{key}.vertices");
        let list = t.vertices.get_ref();
        if list.len() < 3 {
            return Err(self.invalid(
                &t.vertices.span(),
                &vertices_key,
                format!("a polygon needs at least 3 vertices, got {}", list.len()),
            ));
        }
        let mut vertices = Vec::with_capacity(list.len());
        for (j, v) in list.iter().enumerate() {
            vertices.push(self.point(v, &format!("{vertices_key}[{j}]"))?);
        }
        // Newell's normal; its length is twice the polygon's area.
        let n = (0..vertices.len()).fold(DVec3::ZERO, |n, j| {
            let (a, b) = (vertices[j], vertices[(j + 1) % vertices.len()]);
            n + DVec3::new(
                (a.y - b.y) * (a.z + b.z),
                (a.z - b.z) * (a.x + b.x),
                (a.x - b.x) * (a.y + b.y),
            )
        });
        let (lo, hi) = vertices
            .iter()
            .fold((vertices[0], vertices[0]), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let size = (hi - lo).length();
        if n.length() > 0.0 && size > 0.0 {
            let normal = n.normalize();
            let tolerance = POLYGON_TOLERANCE * size;
            // The plane of vertex 0, vertex 1 and the first vertex not in line
            // with them: a vertex off it is named as the culprit.
            let e1 = vertices[1] - vertices[0];
            let plane_normal = vertices[2..]
                .iter()
                .map(|&v| e1.cross(v - vertices[0]))
                .find(|c| c.length() > tolerance * size)
                .map_or(normal, |c| c.normalize());
            for (j, &v) in vertices.iter().enumerate() {
                let off = (v - vertices[0]).dot(plane_normal);
                if off.abs() > tolerance {
                    return Err(self.invalid(
                        &list[j].span(),
                        &format!("{vertices_key}[{j}]"),
                        format!("the polygon is not planar: vertex {j} is {:.3e} m off the plane of the vertices before it", off.abs()),
                    ));
                }
            }
            let count = vertices.len();
            for j in 0..count {
                let (a, b, c) = (
                    vertices[j],
                    vertices[(j + 1) % count],
                    vertices[(j + 2) % count],
                );
                if (b - a).cross(c - b).dot(normal) < -POLYGON_TOLERANCE * size * size {
                    let k = (j + 1) % count;
                    return Err(self.invalid(
                        &list[k].span(),
                        &format!("{vertices_key}[{k}]"),
                        format!(
                            "the polygon is not convex at vertex {k} (it is fan-triangulated; split it into convex polygons or use an OBJ mesh)"
                        ),
                    ));
                }
            }
        }
        Ok((1..vertices.len() - 1)
            .map(|j| ([vertices[0], vertices[j], vertices[j + 1]], id))
            .collect())
    }
}
