//! The ground as it is lit (docs/method.md, "The ground as it is lit").
//!
//! Near the scene the ground plane z = 0 is a field of the interreflection
//! like any surface: its exitance is bilinear on a tensor grid of nodes,
//! each lit by the sky and sun with the scene's shadows and by the light
//! the scene reflects onto it. Beyond the grid, where the scene no longer
//! matters, the ground is the uniform infinite plane (ρ_g E_h / π).
//!
//! The grid covers the scene's footprint widened by [`GroundField::reach_m`]
//! on every side: the distance beyond which the scene blocks less than
//! [`FAR_OBSTRUCTION`] of a ground point's sky (a wall of width W and height
//! H at distance d ≫ W, H has the configuration factor W H² / (2π d³) from
//! a horizontal point), and at least the shadow the scene casts with the
//! sun [`SHADOW_SUN_ALTITUDE_DEG`] above the horizon. Lines are
//! [`NEAR_SPACING_OF_PATCH`] of a patch apart over the footprint and grow
//! geometrically, by [`SPACING_GROWTH`] of their distance from it, outside:
//! the field varies on the scale of that distance there.
//!
//! Nodes lying on a surface at the ground's level (a floor at z = 0, a
//! ground mesh of the user's own) are not unknowns; the bilinear weights
//! are spread over the other corners of a cell. A cell that a wall standing
//! on the ground cuts (a courtyard's, a building's) would mix the light of
//! both sides: in such a cell a point takes only the corners it sees along
//! the ground, by [`CUT_SUBCELLS`]² sub-cells whose centres were tested
//! against each corner with a ray just above the ground.

use glam::DVec3;

use crate::Scene;

/// How the ground below the horizon is lit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GroundModel {
    /// Near the scene, shadowed by it and lit by the light it reflects;
    /// uniform far away. Used with interreflection.
    #[default]
    Lit,
    /// The uniform infinite plane everywhere: CIE 171's assumption for the
    /// externally reflected component and Radiance's ground glow.
    Uniform,
}

/// Fraction of a far ground point's sky that the scene may block.
pub const FAR_OBSTRUCTION: f64 = 1e-3;
/// The grid reaches at least the shadow of the sun at this altitude.
pub const SHADOW_SUN_ALTITUDE_DEG: f64 = 10.0;
/// Line spacing over the footprint, as a fraction of the patch size (the
/// element nodes of the surfaces are a patch size apart; bilinear nodes
/// need twice as many for the same error as quadratics) ...
pub const NEAR_SPACING_OF_PATCH: f64 = 0.5;
/// ... and at most this fraction of the scene's height: in front of a wall
/// of height H the lit fraction of the sky, (1 + cos ε)/2 with
/// tan ε = H / x, has |f''| ≤ 0.43 / H², so bilinear nodes 0.2 H apart
/// miss it by at most 0.054 · 0.2² ≈ 0.2 % of the sky's light.
pub const NEAR_SPACING_OF_HEIGHT: f64 = 0.2;
/// Outside the footprint a line is this fraction of its distance from the
/// footprint beyond the previous one.
pub const SPACING_GROWTH: f64 = 0.4;
/// Grid lines stand this fraction of the near spacing outside and inside
/// the footprint's box, so that nodes never lie in the plane of a wall
/// there and a wall on the box's edge has nodes on both sides.
const FOOTPRINT_MARGIN: f64 = 1e-3;
/// Scenes reaching below z = −this fraction of their size cut the ground
/// plane: the ground stays uniform for them.
const BELOW_GROUND_FRACTION: f64 = 1e-6;
/// A surface within this fraction of the scene's size of a node's height
/// covers the node.
const COVER_FRACTION: f64 = 1e-6;
/// Most grid lines along an axis (a guard against degenerate extents).
const MAX_LINES: usize = 4096;
/// Sub-cells per side of a cell cut by a surface standing on the ground.
pub const CUT_SUBCELLS: usize = 8;

/// The lowest z of `scene` when it reaches below the ground plane (by more
/// than a millionth of its size): such a scene cuts the plane, and its
/// ground stays uniform.
pub fn reaches_below_ground(scene: &Scene) -> Option<f64> {
    let (lo, hi) = bounds(scene)?;
    (lo.z < -BELOW_GROUND_FRACTION * (hi - lo).length()).then_some(lo.z)
}

/// The bounding box of a scene's triangles.
fn bounds(scene: &Scene) -> Option<(DVec3, DVec3)> {
    let tris = scene.triangles();
    if tris.is_empty() {
        return None;
    }
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for v in tris.iter().flat_map(|t| t.vertices) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    Some((lo, hi))
}

/// The grid of ground nodes near a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundField {
    /// Grid lines (m), increasing.
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// Per grid node (index i + j · xs.len()): its unknown, or `None` when
    /// a surface lies on it.
    unknown: Vec<Option<u32>>,
    /// Per unknown: its grid node.
    nodes: Vec<u32>,
    reach_m: f64,
    /// Cells cut by a surface at ground level: per cell (by the index of
    /// its lower-left node), the index of its masks in `cut_masks`, or
    /// [`NOT_CUT`].
    cut: Vec<u32>,
    /// Per cut cell and sub-cell, which corners the sub-cell's centre sees
    /// (bit k for corner k of [`Self::cell_weights`]).
    cut_masks: Vec<CutMasks>,
}

/// [`GroundField::cut`] of a cell no surface cuts.
const NOT_CUT: u32 = u32::MAX;

impl GroundField {
    /// The lit ground of `scene` with patches of `patch_size_m`, or `None`
    /// when the uniform plane is exact or the only choice: no geometry
    /// above the ground, a black ground, or a scene that reaches below it.
    pub fn new(scene: &Scene, patch_size_m: f64) -> Option<GroundField> {
        let tris = scene.triangles();
        let (lo, hi) = bounds(scene)?;
        let size = (hi - lo).length();
        if scene.ground_reflectance() == 0.0
            || reaches_below_ground(scene).is_some()
            || hi.z <= BELOW_GROUND_FRACTION * size
        {
            return None;
        }
        let reach_m = Self::reach(hi.x - lo.x, hi.y - lo.y, hi.z);
        let near = (NEAR_SPACING_OF_PATCH * patch_size_m).min(NEAR_SPACING_OF_HEIGHT * hi.z);
        let xs = grid_lines(lo.x, hi.x, near, reach_m)?;
        let ys = grid_lines(lo.y, hi.y, near, reach_m)?;
        let cover = COVER_FRACTION * size;
        let (mut unknown, mut nodes) = (Vec::new(), Vec::new());
        for (j, &y) in ys.iter().enumerate() {
            for (i, &x) in xs.iter().enumerate() {
                let below = DVec3::new(x, y, -cover);
                let covered = scene
                    .bvh()
                    .closest_hit(tris, below, DVec3::Z, 2.0 * cover)
                    .is_some();
                if covered {
                    unknown.push(None);
                } else {
                    unknown.push(Some(nodes.len() as u32));
                    nodes.push((i + j * xs.len()) as u32);
                }
            }
        }
        let (cut, cut_masks) = cut_cells(scene, &xs, &ys, cover);
        Some(GroundField {
            xs,
            ys,
            unknown,
            nodes,
            reach_m,
            cut,
            cut_masks,
        })
    }

    /// How far beyond a footprint of `width_m` × `depth_m` and a height of
    /// `height_m` the ground is modelled (see the module docs).
    pub fn reach(width_m: f64, depth_m: f64, height_m: f64) -> f64 {
        let w = width_m.max(depth_m).max(height_m);
        let obstruction =
            (w * height_m * height_m / (2.0 * std::f64::consts::PI * FAR_OBSTRUCTION)).cbrt();
        let shadow = height_m / SHADOW_SUN_ALTITUDE_DEG.to_radians().tan();
        obstruction.max(shadow)
    }

    /// The distance the grid reaches beyond the footprint (m).
    pub fn reach_m(&self) -> f64 {
        self.reach_m
    }

    /// Number of ground unknowns.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The point of ground unknown `k` (on z = 0).
    pub fn point(&self, k: usize) -> DVec3 {
        let g = self.nodes[k] as usize;
        let nx = self.xs.len();
        DVec3::new(self.xs[g % nx], self.ys[g / nx], 0.0)
    }

    /// Bilinear weights of the ground unknowns at ground point (x, y),
    /// spread over the cell's corners that are unknowns; `None` outside
    /// the grid or where no corner is one.
    pub fn weights(&self, x: f64, y: f64) -> Option<[(u32, f64); 4]> {
        self.cell_weights(x, y).map(|(_, w)| w)
    }

    /// The extent (x₀, x₁, y₀, y₁) of grid cell `cell` (as
    /// [`Self::cell_weights`] numbers them).
    pub fn cell_bounds(&self, cell: u32) -> (f64, f64, f64, f64) {
        let nx = self.xs.len();
        let (i, j) = (cell as usize % nx, cell as usize / nx);
        (self.xs[i], self.xs[i + 1], self.ys[j], self.ys[j + 1])
    }

    /// [`Self::weights`] with the index of the grid cell holding (x, y).
    pub fn cell_weights(&self, x: f64, y: f64) -> Option<(u32, [(u32, f64); 4])> {
        let (i, fx) = locate(&self.xs, x)?;
        let (j, fy) = locate(&self.ys, y)?;
        let nx = self.xs.len();
        let corners = [
            (i + j * nx, (1.0 - fx) * (1.0 - fy)),
            (i + 1 + j * nx, fx * (1.0 - fy)),
            (i + (j + 1) * nx, (1.0 - fx) * fy),
            (i + 1 + (j + 1) * nx, fx * fy),
        ];
        let cell = (i + j * nx) as u32;
        let seen = match self.cut[cell as usize] {
            NOT_CUT => 0b1111,
            c => {
                let n = CUT_SUBCELLS;
                let sub = |f: f64| ((f * n as f64) as usize).min(n - 1);
                match self.cut_masks[c as usize][sub(fx) + n * sub(fy)] {
                    0 => 0b1111,
                    mask => mask,
                }
            }
        };
        let mut out = [(0u32, 0.0); 4];
        let mut total = 0.0;
        for (k, (slot, (g, w))) in out.iter_mut().zip(corners).enumerate() {
            if let (Some(u), true) = (self.unknown[g], seen & (1 << k) != 0) {
                *slot = (u, w);
                total += w;
            }
        }
        if total <= 0.0 {
            return None;
        }
        for slot in &mut out {
            slot.1 /= total;
        }
        Some((cell, out))
    }
}

/// Per sub-cell of a cut cell, the corners its centre sees.
type CutMasks = [u8; CUT_SUBCELLS * CUT_SUBCELLS];

/// The cells a surface crosses at ground level ([`GroundField::cut`]), with
/// what each sub-cell's centre sees of the cell's corners (rays `cover`
/// above the ground).
fn cut_cells(scene: &Scene, xs: &[f64], ys: &[f64], cover: f64) -> (Vec<u32>, Vec<CutMasks>) {
    let tris = scene.triangles();
    let bvh = scene.bvh();
    let nx = xs.len();
    let mut index = vec![NOT_CUT; xs.len() * ys.len()];
    let mut masks = Vec::new();
    let z = cover;
    for j in 0..ys.len() - 1 {
        for i in 0..nx - 1 {
            let lo = DVec3::new(xs[i], ys[j], 0.0);
            let hi = DVec3::new(xs[i + 1], ys[j + 1], 2.0 * z);
            let mut crossed = false;
            bvh.for_each_overlapping(lo, hi, |leaf| {
                crossed = leaf.iter().any(|&t| {
                    let b = crate::geometry::bvh::Aabb::of_triangle(&tris[t as usize]);
                    b.max.cmpge(lo).all() && b.min.cmple(hi).all() && b.max.z > z
                });
                crossed
            });
            if !crossed {
                continue;
            }
            let corners = [
                DVec3::new(xs[i], ys[j], z),
                DVec3::new(xs[i + 1], ys[j], z),
                DVec3::new(xs[i], ys[j + 1], z),
                DVec3::new(xs[i + 1], ys[j + 1], z),
            ];
            let n = CUT_SUBCELLS;
            let subs: CutMasks = std::array::from_fn(|s| {
                let fx = ((s % n) as f64 + 0.5) / n as f64;
                let fy = ((s / n) as f64 + 0.5) / n as f64;
                let p = DVec3::new(
                    xs[i] + fx * (xs[i + 1] - xs[i]),
                    ys[j] + fy * (ys[j + 1] - ys[j]),
                    z,
                );
                corners.iter().enumerate().fold(0u8, |mask, (k, &c)| {
                    let d = c - p;
                    let len = d.length();
                    let blocked = len > 0.0 && bvh.closest_hit(tris, p, d / len, len).is_some();
                    if blocked {
                        mask
                    } else {
                        mask | (1 << k)
                    }
                })
            });
            index[i + j * nx] = masks.len() as u32;
            masks.push(subs);
        }
    }
    (index, masks)
}

/// Grid lines over [lo, hi] at most `near` apart, then outwards on both
/// sides with spacing growing with the distance, to `reach` beyond.
fn grid_lines(lo: f64, hi: f64, near: f64, reach: f64) -> Option<Vec<f64>> {
    if !(near > 0.0 && near.is_finite() && reach.is_finite()) {
        return None;
    }
    let margin = FOOTPRINT_MARGIN * near;
    let (a, b) = (lo - margin, hi + margin);
    let inner = ((b - a) / near).ceil().max(1.0) as usize;
    let mut outer = vec![0.0];
    while *outer.last()? < reach && outer.len() < MAX_LINES {
        let d = *outer.last()?;
        outer.push(d + near.max(SPACING_GROWTH * d));
    }
    if inner + 2 * outer.len() > MAX_LINES {
        return None;
    }
    let mut lines: Vec<f64> = outer.iter().rev().map(|d| a - d).collect();
    // Lines a hair inside the box's edges too: walls there (a courtyard's)
    // get nodes on both sides.
    if hi - lo > 4.0 * margin {
        lines.push(lo + margin);
        lines.extend((1..inner).map(|k| a + (b - a) * k as f64 / inner as f64));
        lines.push(hi - margin);
    }
    lines.extend(outer.iter().map(|d| b + d));
    lines.sort_by(f64::total_cmp);
    lines.dedup();
    Some(lines)
}

/// The cell of sorted `lines` holding `x` and the fraction across it.
fn locate(lines: &[f64], x: f64) -> Option<(usize, f64)> {
    let (first, last) = (*lines.first()?, *lines.last()?);
    if !(x >= first && x <= last) {
        return None;
    }
    let i = lines.partition_point(|&l| l <= x).clamp(1, lines.len() - 1) - 1;
    let f = (x - lines[i]) / (lines[i + 1] - lines[i]);
    Some((i, f.clamp(0.0, 1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_cover_the_footprint_finely_and_grow_outside() {
        let lines = grid_lines(0.0, 10.0, 0.5, 40.0).unwrap();
        assert!(lines.windows(2).all(|w| w[1] > w[0]));
        assert!(lines[0] <= -40.0 && *lines.last().unwrap() >= 50.0);
        let inside: Vec<_> = lines
            .windows(2)
            .filter(|w| w[0] >= 0.0 && w[1] <= 10.0)
            .collect();
        assert!(inside.iter().all(|w| w[1] - w[0] <= 0.5 + 1e-9));
        // Far from the footprint the spacing grows with the distance.
        let last = &lines[lines.len() - 2..];
        assert!(last[1] - last[0] <= SPACING_GROWTH * (last[0] - 10.0) + 0.5 + 1e-9);
        assert!(lines.len() < 60, "{} lines", lines.len());
    }

    #[test]
    fn the_reach_bounds_the_far_obstruction() {
        // A 10 m wide, 8 m high block: W H² / (2π d³) = 1e-3 at the reach.
        let d = GroundField::reach(10.0, 6.0, 8.0);
        let f = 10.0 * 64.0 / (2.0 * std::f64::consts::PI * d.powi(3));
        assert!(f <= FAR_OBSTRUCTION * (1.0 + 1e-12));
        assert!(d >= 8.0 / 10f64.to_radians().tan() - 1e-9);
    }

    #[test]
    fn locate_finds_the_cell_and_refuses_outside() {
        let lines = [0.0, 1.0, 3.0];
        assert_eq!(locate(&lines, 2.0), Some((1, 0.5)));
        assert_eq!(locate(&lines, 3.0), Some((1, 1.0)));
        assert_eq!(locate(&lines, 0.0), Some((0, 0.0)));
        assert_eq!(locate(&lines, 3.5), None);
        assert_eq!(locate(&lines, f64::NAN), None);
    }
}
