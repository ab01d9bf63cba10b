//! The direct sun on the lit ground's cells (docs/method.md, "The ground
//! as it is lit", "Shadows' edges").
//!
//! The ground's exitance is bilinear in its nodes, and so would be its
//! sun: a shadow's edge is smeared over a cell, and a shadow lying wholly
//! inside a cell whose corners are all in the sun (a canopy's 2 m shadow
//! between grid lines 4 m apart) is lost altogether, so the ground next to
//! it is seen too bright. Each leaf cell is therefore probed by shadow rays
//! on a regular grid besides its corners; where they disagree, the cell is
//! [`CellSun::Mixed`] and every gather (the rows and the final gather)
//! takes the exact sun at each ground sample in it, the diffuse part from
//! the nodes.

use glam::DVec3;
use rayon::prelude::*;

use super::ground::GroundField;
use crate::Scene;

/// Shadow-ray probes per side of a ground cell, at the centres of a
/// regular split, besides its corners. A shadow is found in a cell when it
/// covers a probe: a strip wider than √2 × the spacing (a cell's side over
/// this) always does. The cells in front of a tall block are a fifth of
/// its height across (0.2 × 22 m on the fig. 8 site): 16 probes a side
/// find a 0.4 m column's shadow there. 256 rays a cell cost far less than
/// the cell's own row.
pub const GROUND_SUN_PROBES_PER_SIDE: usize = 16;

/// What the sun does on a ground cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CellSun {
    /// Sunlit at every corner and probe.
    Lit,
    /// In shade at every corner and probe (or never looked up: split, or
    /// under a surface).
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
    /// Per ground cell (leaves only probed).
    cells: Vec<CellSun>,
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
        };
        out.cells = (0..ground.cell_count() as u32)
            .into_par_iter()
            .map(|c| out.probe(scene, ground, c))
            .collect();
        out
    }

    /// The state of cell `cell`: its corners that are unknowns, then its
    /// probes, until two disagree.
    fn probe(&self, scene: &Scene, ground: &GroundField, cell: u32) -> CellSun {
        let corners = ground.corner_unknowns(cell);
        // A cell under a surface (no corner an unknown) is never looked up.
        if !ground.is_leaf(cell) || corners.iter().all(Option::is_none) {
            return CellSun::Shaded;
        }
        let mut seen = [false; 2];
        for k in corners.into_iter().flatten() {
            seen[usize::from(self.node_exitance[k as usize] > 0.0)] = true;
        }
        let (x0, x1, y0, y1) = ground.cell_bounds(cell);
        let n = GROUND_SUN_PROBES_PER_SIDE;
        for i in 0..n * n {
            if seen == [true, true] {
                return CellSun::Mixed;
            }
            let (a, b) = ((i % n) as f64 + 0.5, (i / n) as f64 + 0.5);
            let p = DVec3::new(
                x0 + (x1 - x0) * a / n as f64,
                y0 + (y1 - y0) * b / n as f64,
                0.0,
            );
            seen[usize::from(self.exact_lux(scene, p) > 0.0)] = true;
        }
        match seen {
            [true, true] => CellSun::Mixed,
            [_, true] => CellSun::Lit,
            _ => CellSun::Shaded,
        }
    }

    /// The direct sun (lux) on the ground at `point`, by a shadow ray.
    pub fn exact_lux(&self, scene: &Scene, point: DVec3) -> f64 {
        let (dir, e_h) = self.sun;
        let origin = point + DVec3::Z * crate::bands::SURFACE_OFFSET_M;
        e_h * scene.transmittance_to_infinity(origin, dir)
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
