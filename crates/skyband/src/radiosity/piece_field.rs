//! The interpolated light of one leaf cell side, set up once for the many
//! quadrature nodes of a run's piece that lie in it.
//!
//! A run over a surface is split at the edges of the element cells it
//! crosses (`bands/run_splits.rs`), so every node of a piece lies in one
//! leaf. Each node's luminance is the quadratic field of that leaf's
//! points; looking the leaf up, reading its points' values and finding the
//! side seen once per piece instead of once per node leaves each node its
//! local coordinates, nine shape functions and their sum.

use glam::DVec3;

use super::patches::LeafMap;

/// The field of one leaf cell side over a piece of a run.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PieceField {
    /// From world points to the leaf's local coordinates.
    pub map: LeafMap,
    /// Exitance at the leaf's points, on the side seen.
    pub exitance_lm_m2: [f64; 9],
    /// Where a shadow's edge crosses the cell, the sun's part of it.
    pub sun: Option<MixedSun>,
}

/// The sun's part of the exitance of a leaf cell side that a shadow's
/// edge crosses: interpolated, it is replaced by the piece's exact sun.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MixedSun {
    /// ρ × the sun's illuminance at the leaf's points.
    pub sun_lm_m2: [f64; 9],
    /// ρ × the sun's illuminance on the piece (its known transmittance).
    pub exact_sun_lm_m2: f64,
}

impl PieceField {
    /// The luminance (cd/m²) at world point `point` of the leaf, as
    /// [`super::Radiosity`]'s per-point luminance gives it; `None` where
    /// the point lies outside the leaf.
    #[inline]
    pub fn luminance_cd_m2(&self, point: DVec3) -> Option<f64> {
        let w = self.map.weights(point)?;
        let field = |values: &[f64; 9]| {
            let mut v = 0.0;
            for (wk, vk) in w.iter().zip(values) {
                v += wk * vk;
            }
            v
        };
        let mut m = field(&self.exitance_lm_m2);
        if let Some(sun) = &self.sun {
            m = (m - field(&sun.sun_lm_m2)).max(0.0) + sun.exact_sun_lm_m2;
        }
        // Quadratics may undershoot a little next to a sharp change.
        Some(m.max(0.0) / std::f64::consts::PI)
    }
}
