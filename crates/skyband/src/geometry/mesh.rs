//! Triangles and the triangle soup the scene is made of.

use glam::DVec3;

use super::MaterialId;

/// One triangle of the scene, in world coordinates (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    pub vertices: [DVec3; 3],
    pub material: MaterialId,
}

/// Smallest area, relative to the squared longest edge, for a triangle to
/// count as non-degenerate (a sliver thinner than this has no usable normal).
pub const DEGENERATE_RELATIVE_AREA: f64 = 1e-12;

impl Triangle {
    pub fn new(a: DVec3, b: DVec3, c: DVec3, material: MaterialId) -> Self {
        Self {
            vertices: [a, b, c],
            material,
        }
    }

    /// Twice-area vector (b − a) × (c − a).
    pub fn cross(&self) -> DVec3 {
        let [a, b, c] = self.vertices;
        (b - a).cross(c - a)
    }

    pub fn area_m2(&self) -> f64 {
        0.5 * self.cross().length()
    }

    /// Unit geometric normal (by winding; surfaces are two-sided).
    pub fn normal(&self) -> DVec3 {
        self.cross().normalize()
    }

    pub fn centroid(&self) -> DVec3 {
        (self.vertices[0] + self.vertices[1] + self.vertices[2]) / 3.0
    }

    pub fn is_finite(&self) -> bool {
        self.vertices.iter().all(|v| v.is_finite())
    }

    /// True when the triangle has (numerically) no area.
    pub fn is_degenerate(&self) -> bool {
        let [a, b, c] = self.vertices;
        let longest = (b - a)
            .length_squared()
            .max((c - b).length_squared())
            .max((a - c).length_squared());
        longest == 0.0 || self.cross().length() <= DEGENERATE_RELATIVE_AREA * longest
    }
}

/// The scene's triangles (opening triangles already removed).
#[derive(Clone, Debug, Default)]
pub struct TriangleMesh {
    pub triangles: Vec<Triangle>,
}

/// The 12 triangles of the closed axis-aligned box from `lo` to `hi`,
/// outward-facing (the unit tests' blocks and houses).
#[cfg(test)]
pub(crate) fn cuboid(lo: DVec3, hi: DVec3) -> Vec<[DVec3; 3]> {
    let c = |i: usize| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ]
    .iter()
    .flat_map(|&[a, b, c2, d]| [[c(a), c(b), c(c2)], [c(a), c(c2), c(d)]])
    .collect()
}
