//! A viewer's exact view of one element cell, where the whole cell is in
//! view: the moments of its cosine kernel against the cell's shape
//! functions, or, for a viewer close to the cell, the kernel at each
//! sub-cell (docs/annual.md, "Sun patches on surfaces").
//!
//! A viewer (a sensor, or a node side) gathers the light of a cell through
//! the kernel `K(q) = cos θ · cos θ' / r²` (its cosine to the surface point
//! `q`, the cell's cosine back, the distance): the illuminance from an
//! exitance field `M` over the cell is `∫ K M dA / π`. The band kernel's
//! samples give that integral well for the smooth fields of the
//! interpolation over a whole surface, but the part of it that falls in one
//! cell they give only roughly: a cell is crossed by a few sample planes,
//! each with a few points. For a sharp patch of sun inside the cell that
//! roughness is the result's error (a ceiling point 2.75 m above a 0.5 m
//! floor cell holding a strip of sun got 0 or twice its light, by where the
//! samples fell). Where the cell is wholly in view, `K` is known in closed
//! form:
//!
//! * seen from afar it is smooth over the cell, so its moments
//!   `∫ K φ_j dA` over the cell's shape functions `φ_j` (by quadrature over
//!   the sub-cells) gather the cell's own quadratic fitted to any field;
//! * seen from close by ([`NEAR_CELL_RADII`]) it varies too fast over the
//!   cell for a quadratic (a wall node 0.25 m above the corner of a 1 m
//!   floor cell got 33 % too much of its sun that way), so the hourly
//!   product weights each sub-cell's sun by `K` at its centre.

use crate::math;
use glam::DVec3;

use super::sub_cells::part_corners;
use super::Radiosity;
use crate::bands::SURFACE_OFFSET_M;
use crate::Scene;

/// How far the probes are moved from the cell's points towards its centre,
/// as a fraction of the way: off the cell's edges, where the surfaces
/// beside it meet it.
const PROBE_INSET: f64 = 1e-3;

/// A viewer nearer to a cell's centre than this many times the cell's
/// radius (its centre's distance to its farthest point) gathers the cell
/// sub-cell by sub-cell, not through moments.
pub const NEAR_CELL_RADII: f64 = 2.0;

/// How a viewer gathers a cell's sun.
#[derive(Clone, Debug, PartialEq)]
pub enum CellGather {
    /// Through its own samples (the cell is partly hidden from it, edge-on,
    /// or behind glass).
    Samples,
    /// Through its kernel's moments over the cell's shape functions (m²).
    Moments([f32; 9]),
    /// Sub-cell by sub-cell: `∫ K dA` over each (sr, in the sub-cells'
    /// order), and the moments those give (as `Moments`, for a cell
    /// wholly lit or wholly shaded).
    Near(Box<[f32]>, [f32; 9]),
}

/// One cell side's sub-cells with their shape weights, and the points that
/// decide whether a viewer sees all of it.
pub(crate) struct CellKernel {
    /// The sub-cells' centres and the cell's shape weights there, in order.
    subs: Vec<(DVec3, [f64; 9])>,
    /// The area of one sub-cell (they are equal parts), m².
    sub_area_m2: f64,
    /// The cell side's outward normal.
    normal: DVec3,
    /// The cell's frame ([`Radiosity::cell_frame`]), which gives the
    /// sub-cells' corners.
    frame: (DVec3, DVec3, DVec3, bool),
    /// The cell's centre and radius (m).
    centre: DVec3,
    radius_m: f64,
    /// The cell's corners, moved off its edges, and its centre, a hair off
    /// its surface on this side: a viewer sees the whole cell when it sees
    /// every one (the cell is convex; an obstacle that hides part of it
    /// but none of these is missed).
    probes: Vec<DVec3>,
}

impl Radiosity {
    /// The kernel quadrature of cell side `cell_side` at its sub-cell
    /// centres `sub_points` ([`Radiosity::cell_sub_points`]).
    pub(crate) fn cell_kernel(&self, cell_side: u32, sub_points: &[DVec3]) -> CellKernel {
        let leaf = cell_side / 2;
        let (normal, sub_area_m2) = self.cell_side_frame(cell_side, sub_points.len());
        let tri = self.elements.cell_triangle(leaf) as usize;
        // Every sub-cell, in order (a centre outside the leaf, which rounding
        // alone could give, weighs nothing).
        let subs = sub_points
            .iter()
            .map(|&q| match self.elements.shape_at(tri, q) {
                Some((l, w)) if l == leaf => (q, w),
                _ => (q, [0.0; 9]),
            })
            .collect();
        // The corners (the first 4 or 3 of the leaf's points) and the centre.
        let points = self.elements.leaf_points(leaf);
        let corners = if points.len() == 9 { 4 } else { 3 };
        let corners: Vec<DVec3> = points[..corners]
            .iter()
            .map(|&q| self.elements.points[q as usize].point)
            .collect();
        let centre = sub_points.iter().sum::<DVec3>() / sub_points.len().max(1) as f64;
        let radius_m = corners
            .iter()
            .map(|p| p.distance(centre))
            .fold(0.0, f64::max);
        let probes = corners
            .iter()
            .map(|&q| q + (centre - q) * PROBE_INSET)
            .chain([centre])
            .map(|q| q + normal * SURFACE_OFFSET_M)
            .collect();
        CellKernel {
            subs,
            sub_area_m2,
            normal,
            frame: self.cell_frame(leaf),
            centre,
            radius_m,
            probes,
        }
    }

    /// Cell side `cell_side`'s outward normal and the area of one of its
    /// `parts` equal sub-cells (m²).
    pub(crate) fn cell_side_frame(&self, cell_side: u32, parts: usize) -> (DVec3, f64) {
        let (triangles, normal, _) = self.elements.cell_geometry(cell_side / 2);
        let normal = if cell_side.is_multiple_of(2) {
            normal
        } else {
            -normal
        };
        let area: f64 = triangles
            .iter()
            .map(|t| 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length())
            .sum();
        (normal, area / parts.max(1) as f64)
    }
}

impl CellKernel {
    /// `∫ K dA` over each sub-cell for the viewer at `point` facing
    /// `normal`: those within [`NEAR_PART_SIZES`] exactly, as polygons, the
    /// others by the kernel at their centre.
    fn part_weights(&self, point: DVec3, normal: DVec3) -> Vec<f64> {
        let near = NEAR_PART_SIZES * self.sub_area_m2.sqrt();
        self.subs
            .iter()
            .enumerate()
            .map(|(k, &(q, _))| {
                if q.distance(point) < near {
                    let (corners, count) = part_corners(self.frame, k);
                    polygon_kernel(point, normal, &corners[..count])
                } else {
                    kernel(point, normal, q, self.normal) * self.sub_area_m2
                }
            })
            .collect()
    }

    /// How the viewer at `point` facing `normal` gathers the cell: through
    /// its samples unless it sees every probe of the cell, in front of it
    /// and of the cell, through no surface (glazing included); then sub-cell
    /// by sub-cell when it is near, else through the moments.
    pub fn gather(&self, scene: &Scene, (point, normal): (DVec3, DVec3)) -> CellGather {
        let origin = point + normal * SURFACE_OFFSET_M;
        for &q in &self.probes {
            let d = q - origin;
            let dist = d.length();
            if dist <= 0.0 || normal.dot(d) <= 0.0 || self.normal.dot(d) >= 0.0 {
                return CellGather::Samples;
            }
            if scene.transmittance_to(origin, d / dist, dist) < 1.0 {
                return CellGather::Samples;
            }
        }
        let weights = self.part_weights(point, normal);
        let mut m = [0.0; 9];
        for (&w, (_, shape)) in weights.iter().zip(&self.subs) {
            for (a, &wj) in m.iter_mut().zip(shape) {
                *a += w * wj;
            }
        }
        let m = m.map(|x| x as f32);
        if point.distance(self.centre) < NEAR_CELL_RADII * self.radius_m {
            CellGather::Near(weights.into_iter().map(|w| w as f32).collect(), m)
        } else {
            CellGather::Moments(m)
        }
    }
}

/// `cos θ · cos θ' / r²` (1/m²) between a viewer at `p` facing `n` and the
/// surface point `q` facing `nq`; zero where either faces away.
#[inline]
fn kernel(p: DVec3, n: DVec3, q: DVec3, nq: DVec3) -> f64 {
    let d = q - p;
    let r2 = d.length_squared();
    let u = d / r2.sqrt();
    n.dot(u).max(0.0) * (-nq.dot(u)).max(0.0) / r2
}

/// A part nearer to the viewer than this many times its size (the square
/// root of its area) is integrated exactly, as a polygon; farther ones by
/// the kernel at their centre (a midpoint rule, within about 1 % there).
pub const NEAR_PART_SIZES: f64 = 5.0;

/// `∫ K dA` over the polygon `corners` wholly in front of the viewer at `p`
/// facing `n` and seen whole (m⁰: π × the form factor, by Lambert's
/// contour formula, `½ Σ θ_i n · ĝ_i` over the edges, θ_i the angle an edge
/// subtends and ĝ_i the unit normal of the plane through it and `p`).
pub fn polygon_kernel(p: DVec3, n: DVec3, corners: &[DVec3]) -> f64 {
    let mut sum = 0.0;
    for (i, &a) in corners.iter().enumerate() {
        let b = corners[(i + 1) % corners.len()];
        let (ra, rb) = ((a - p).normalize(), (b - p).normalize());
        let g = ra.cross(rb);
        let len = g.length();
        if len > 0.0 {
            sum += math::acos(ra.dot(rb).clamp(-1.0, 1.0)) * n.dot(g / len);
        }
    }
    0.5 * sum.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point at height c above the corner of an a × b rectangle, facing
    /// it: π × the closed-form form factor (Howell's catalogue, case B-3,
    /// "differential planar element parallel to a rectangle, normal through
    /// its corner").
    #[test]
    fn polygon_kernel_is_the_form_factor_of_a_parallel_rectangle() {
        for (a, b, c) in [(1.0f64, 2.0f64, 0.5f64), (0.3, 0.3, 2.0), (4.0, 0.1, 0.05)] {
            let (x, y) = (a / c, b / c);
            let f = (x / (1.0 + x * x).sqrt() * math::atan(y / (1.0 + x * x).sqrt())
                + y / (1.0 + y * y).sqrt() * math::atan(x / (1.0 + y * y).sqrt()))
                / (2.0 * std::f64::consts::PI);
            let corners = [
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(a, 0.0, 0.0),
                DVec3::new(a, b, 0.0),
                DVec3::new(0.0, b, 0.0),
            ];
            let got = polygon_kernel(DVec3::new(0.0, 0.0, c), -DVec3::Z, &corners);
            let want = std::f64::consts::PI * f;
            assert!(
                (got - want).abs() < 1e-12 * want.max(1.0),
                "{a} {b} {c}: {got} vs {want}"
            );
        }
    }

    /// Close to a cell, the sub-cells' weights (the nearest parts as
    /// polygons) sum to a fine midpoint quadrature of the kernel over the
    /// cell, for a wall point 0.05–1 m from a floor cell's edge (measured
    /// within 1.3e-3).
    #[test]
    fn part_weights_integrate_the_kernel_over_the_cell() {
        let n = crate::radiosity::CELL_SUN_SUBSAMPLES;
        let parts: Vec<DVec3> = (0..n * n)
            .map(|i| {
                DVec3::new(
                    ((i % n) as f64 + 0.5) / n as f64,
                    ((i / n) as f64 + 0.5) / n as f64,
                    0.0,
                )
            })
            .collect();
        let cell = CellKernel {
            subs: parts.into_iter().map(|q| (q, [0.0; 9])).collect(),
            sub_area_m2: 1.0 / (n * n) as f64,
            normal: DVec3::Z,
            frame: (DVec3::ZERO, DVec3::X, DVec3::Y, true),
            centre: DVec3::new(0.5, 0.5, 0.0),
            radius_m: 0.5f64.sqrt(),
            probes: Vec::new(),
        };
        for h in [0.05, 0.25, 1.0] {
            let (p, n) = (DVec3::new(0.3, -1e-6, h), DVec3::Y);
            let got: f64 = cell.part_weights(p, n).iter().sum();
            let fine = 2000;
            let mut want = 0.0;
            for i in 0..fine {
                for j in 0..fine {
                    let q = DVec3::new(
                        (i as f64 + 0.5) / fine as f64,
                        (j as f64 + 0.5) / fine as f64,
                        0.0,
                    );
                    want += kernel(p, n, q, DVec3::Z);
                }
            }
            want /= (fine * fine) as f64;
            assert!((got - want).abs() < 5e-3 * want, "h {h}: {got} vs {want}");
        }
    }
}
