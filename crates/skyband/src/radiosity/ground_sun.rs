//! The direct sun on the lit ground's cells (docs/method.md, "The ground
//! as it is lit", "Shadows' edges").
//!
//! The ground's exitance is bilinear in its nodes, and so would be its
//! sun: a shadow's edge is smeared over a cell, and a shadow lying wholly
//! inside a cell whose corners are all in the sun (a canopy's 2 m shadow
//! between grid lines 4 m apart) is lost altogether, so the ground next to
//! it is seen too bright. So each leaf cell is checked with what the sun
//! casts onto it (`radiosity/shadow_lines.rs`): where its corners disagree
//! about the sun, or the casts' faces inside it differ, the cell is
//! [`CellSun::Mixed`] and every gather (the rows and the final gather)
//! takes the exact sun at each ground sample in it, from the casts, the
//! diffuse part from the nodes.

use glam::DVec3;
use rayon::prelude::*;

use super::ground::GroundField;
use super::shadow_lines::{surface_ray, CellShadow, ShadowLines, SunCell};
use super::sub_cells::mean_sun;
use crate::Scene;

/// What the sun does on a ground cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CellSun {
    /// Sunlit all over.
    Lit,
    /// In shade all over (or never looked up: split, or under a surface).
    Shaded,
    /// A shadow's edge crosses the cell.
    Mixed,
}

/// The sun on the lit ground: per unknown and per cell.
#[derive(Clone, Debug)]
pub(crate) struct GroundSun {
    /// The sun's direction and unshadowed horizontal illuminance (lux).
    sun: (DVec3, f64),
    /// Per ground unknown: the exitance its direct sun gives, ρ_g E_sun.
    node_exitance: Vec<f64>,
    /// Per ground cell (leaves only looked at).
    cells: Vec<CellSun>,
    /// What the sun casts onto the mixed cells, by cell.
    shadows: ShadowLines,
}

impl GroundSun {
    /// The sun of direction `direction` and unshadowed horizontal
    /// illuminance `horizontal_lux` on `ground`, with `node_exitance`
    /// (ρ_g E_sun per unknown) already computed.
    pub fn new(
        scene: &Scene,
        ground: &GroundField,
        (direction, horizontal_lux): (DVec3, f64),
        node_exitance: Vec<f64>,
    ) -> Self {
        let mut out = GroundSun {
            sun: (direction, horizontal_lux),
            node_exitance,
            cells: Vec::new(),
            shadows: ShadowLines::default(),
        };
        let states: Vec<(CellSun, Option<CellShadow>)> = (0..ground.cell_count() as u32)
            .into_par_iter()
            .map(|c| out.look(scene, ground, c))
            .collect();
        let mut found = Vec::new();
        for (cell, (state, shadow)) in states.into_iter().enumerate() {
            out.cells.push(state);
            found.extend(shadow.map(|s| (cell as u32, s)));
        }
        out.shadows = ShadowLines::from_found(found);
        out
    }

    /// The state of cell `cell`, and what the sun casts onto it where a
    /// shadow's edge crosses it.
    fn look(
        &self,
        scene: &Scene,
        ground: &GroundField,
        cell: u32,
    ) -> (CellSun, Option<CellShadow>) {
        let corners = ground.corner_unknowns(cell);
        // A cell under a surface (no corner an unknown) is never looked up.
        if !ground.is_leaf(cell) || corners.iter().all(Option::is_none) {
            return (CellSun::Shaded, None);
        }
        let mut seen = [false; 2];
        for k in corners.into_iter().flatten() {
            seen[usize::from(self.node_exitance[k as usize] > 0.0)] = true;
        }
        let square = ground_square(cell, ground.cell_bounds(cell), seen == [true, true]);
        match CellShadow::of(scene, self.sun.0, &square) {
            Some(shadow) => (CellSun::Mixed, Some(shadow)),
            None if seen[1] => (CellSun::Lit, None),
            None => (CellSun::Shaded, None),
        }
    }

    /// The direct sun (lux) on the ground at `point` of cell `cell`: from
    /// what the sun casts onto the cell where it is mixed, else by a
    /// shadow ray.
    pub fn exact_lux(&self, scene: &Scene, cell: u32, point: DVec3) -> f64 {
        let (dir, e_h) = self.sun;
        let ray = surface_ray(scene, DVec3::Z, dir);
        let t = self.shadows.sun_at(cell, point, DVec3::Z, &ray);
        e_h * t.unwrap_or_else(|| ray(point))
    }

    /// ρ_g E_sun at ground unknown `k`.
    pub fn node_exitance(&self, k: u32) -> f64 {
        self.node_exitance[k as usize]
    }

    /// The state of ground cell `cell`.
    pub fn cell(&self, cell: u32) -> CellSun {
        self.cells[cell as usize]
    }

    /// The bilinear ρ_g E_sun with `weights` (as [`GroundField::weights`]).
    pub fn interpolated(&self, weights: &[(u32, f64); 4]) -> f64 {
        weights
            .iter()
            .map(|&(k, w)| w * self.node_exitance(k))
            .sum()
    }
}

/// Ground cell `cell` of extent (x₀, x₁, y₀, y₁) as a cell to cast onto.
fn ground_square(cell: u32, (x0, x1, y0, y1): (f64, f64, f64, f64), disagree: bool) -> SunCell {
    let at = |x: f64, y: f64| DVec3::new(x, y, 0.0);
    SunCell {
        cell_side: cell,
        triangles: vec![
            [at(x0, y0), at(x1, y0), at(x1, y1)],
            [at(x0, y0), at(x1, y1), at(x0, y1)],
        ],
        normal: DVec3::Z,
        points_disagree: disagree,
    }
}

/// What the sun casts onto one ground cell that a shadow's edge crosses,
/// for the mean sun over its parts ([`Self::part_suns`]).
#[derive(Clone, Debug)]
pub(crate) struct GroundCast {
    shadow: CellShadow,
    /// The sun's unit direction (towards it).
    sun: DVec3,
    bounds: (f64, f64, f64, f64),
}

impl GroundCast {
    /// What the sun (unit direction `sun`, towards it) casts onto ground
    /// cell `cell` of extent (x₀, x₁, y₀, y₁) where a shadow's edge
    /// crosses it: where its corners disagree about the sun
    /// (`corners_disagree`) or what is cast onto it varies over it; `None`
    /// where the sun is the same all over the cell.
    pub(crate) fn of(
        scene: &Scene,
        sun: DVec3,
        cell: u32,
        bounds: (f64, f64, f64, f64),
        corners_disagree: bool,
    ) -> Option<GroundCast> {
        let square = ground_square(cell, bounds, corners_disagree);
        Some(GroundCast {
            shadow: CellShadow::of(scene, sun, &square)?,
            sun,
            bounds,
        })
    }

    /// The sun's transmittance at the centre of each of `parts`² equal
    /// parts of the cell (in the order of [`Self::part_suns`]), from the
    /// casts (a ray only on an outline): a coarser answer, for gathers
    /// whose error is reflected once more before it reaches a sensor.
    pub(crate) fn part_centre_suns(&self, scene: &Scene, parts: usize) -> Vec<f64> {
        let ray = surface_ray(scene, DVec3::Z, self.sun);
        let (x0, x1, y0, y1) = self.bounds;
        let (dx, dy) = ((x1 - x0) / parts as f64, (y1 - y0) / parts as f64);
        (0..parts * parts)
            .map(|k| {
                let (i, j) = ((k % parts) as f64 + 0.5, (k / parts) as f64 + 0.5);
                let p = DVec3::new(x0 + dx * i, y0 + dy * j, 0.0);
                self.shadow.sun_at(p, DVec3::Z, &ray)
            })
            .collect()
    }

    /// The mean transmittance of the sun over each of `parts`² equal parts
    /// of the cell (part `i + parts·j` at column i along x, row j along y),
    /// exact along lines through the rows (`radiosity/sub_cells.rs`).
    pub(crate) fn part_suns(&self, scene: &Scene, parts: usize) -> Vec<f64> {
        let ray = surface_ray(scene, DVec3::Z, self.sun);
        let (x0, x1, y0, y1) = self.bounds;
        let frame = (
            DVec3::new(x0, y0, 0.0),
            DVec3::X * (x1 - x0),
            DVec3::Y * (y1 - y0),
            true,
        );
        mean_sun(frame, parts, &mut |from, to, piece| {
            self.shadow
                .pieces(from, to, DVec3::Z, &ray, &mut |start, tau, _| {
                    piece(start, tau)
                });
        })
    }
}
