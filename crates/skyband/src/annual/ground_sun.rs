//! The sun on the lit ground as a sensor sees it directly, where a
//! shadow's edge crosses a ground cell (docs/annual.md, "The lit ground").
//!
//! The lit ground's exitance is bilinear between its nodes, and so would
//! be the direct sun in it: a shadow's edge smeared over a cell. A
//! single-instant evaluation puts the exact sun, by a shadow ray, at each
//! point it sees in a cell a shadow crosses (its corners and probes
//! disagree about the sun), and refines its sample planes on that light.
//! The hourly product cannot refine per hour, so it spreads each of a
//! sensor's ground samples over the patch of ground the sample stands for
//! ([`SPREAD`]² points across its plane's width and along its run) and bins
//! them into [`SUN_SUBSAMPLES`]² sub-cells of each ground cell. In an hour
//! where a cell's corners or its sub-cells' centres disagree about the
//! sun, the sunlit fraction of each sub-cell (shared by every sensor: a
//! shadow ray at its centre, and [`EDGE_SUBSAMPLES`]² rays in a sub-cell
//! whose centre disagrees with a neighbour's, where a shadow's edge passes)
//! replaces the bilinear sun of the cell, whatever the spacing of the
//! sensor's sample planes.

use std::collections::BTreeMap;

use glam::DVec3;

use super::sun_ray::SunRay;
use crate::bands::{SurfaceSample, GROUND_SAMPLE, SURFACE_OFFSET_M};
use crate::radiosity::transport::Transport;
use crate::Scene;

/// Sub-cells per side of a ground cell.
pub const SUN_SUBSAMPLES: usize = 8;
/// Rays per side of a sub-cell that a shadow's edge crosses.
pub const EDGE_SUBSAMPLES: usize = 4;
/// Points per side of the patch a ground sample is spread over.
pub const SPREAD: usize = 4;

/// A ground cell some sensor sees.
#[derive(Clone, Debug, PartialEq)]
struct Cell {
    /// The corners as positions in the lit node sides (`u32::MAX` for a
    /// corner that is not an unknown).
    corners: [u32; 4],
    /// The extent (x₀, x₁, y₀, y₁).
    bounds: (f64, f64, f64, f64),
}

/// The ground cells the sensors see, and per sensor its sample weight in
/// each of their sub-cells.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GroundSun {
    cells: Vec<Cell>,
    /// Sensor p's cells are `seen[start[p]..start[p + 1]]`: (cell, gather
    /// weight per corner, its sub-cells `subs[first..last]`).
    start: Vec<usize>,
    seen: Vec<(u32, [f64; 4], (u32, u32))>,
    /// (sub-cell, weight in lux per cd/m²).
    subs: Vec<(u8, f32)>,
}

impl GroundSun {
    /// Nothing to correct (no lit ground).
    pub fn none(sensors: usize) -> GroundSun {
        GroundSun {
            start: vec![0; sensors + 1],
            ..Default::default()
        }
    }

    /// From each sensor's recorded samples; `lit` is the sorted list of
    /// lit node sides whose hourly direct sun the product computes.
    pub fn new<'s>(
        t: &Transport,
        lit: &[usize],
        sensors: impl Iterator<Item = &'s [SurfaceSample]>,
    ) -> GroundSun {
        let mut out = GroundSun {
            start: vec![0],
            ..Default::default()
        };
        let mut table: BTreeMap<u32, u32> = BTreeMap::new();
        let n = SUN_SUBSAMPLES;
        for samples in sensors {
            // Per cell: the spread points' gather weight per corner and per
            // sub-cell.
            let mut cells: BTreeMap<u32, ([f64; 4], BTreeMap<u8, f64>)> = BTreeMap::new();
            for s in samples.iter().filter(|s| s.triangle == GROUND_SAMPLE) {
                let w = s.weight / (SPREAD * SPREAD) as f64;
                for (u, v) in spread_offsets() {
                    let q = s.point + u * s.spread[0] + v * s.spread[1];
                    let Some((cell, corners)) = t.ground_cell(q.x, q.y) else {
                        continue;
                    };
                    let id = *table.entry(cell).or_insert_with(|| {
                        out.cells.push(Self::cell(t, lit, cell, corners));
                        (out.cells.len() - 1) as u32
                    });
                    let entry = cells.entry(id).or_default();
                    for (a, (_, b)) in entry.0.iter_mut().zip(corners) {
                        *a += w * b;
                    }
                    let (x0, x1, y0, y1) = out.cells[id as usize].bounds;
                    let sub = |v: f64, lo: f64, hi: f64| {
                        (((v - lo) / (hi - lo) * n as f64) as usize).min(n - 1)
                    };
                    let k = (sub(q.x, x0, x1) + n * sub(q.y, y0, y1)) as u8;
                    *entry.1.entry(k).or_insert(0.0) += w;
                }
            }
            for (id, (corners, subs)) in cells {
                let first = out.subs.len() as u32;
                out.subs
                    .extend(subs.into_iter().map(|(k, w)| (k, w as f32)));
                out.seen.push((id, corners, (first, out.subs.len() as u32)));
            }
            out.start.push(out.seen.len());
        }
        out
    }

    fn cell(t: &Transport, lit: &[usize], cell: u32, corners: [(usize, f64); 4]) -> Cell {
        let position = |side: usize| lit.binary_search(&side).map_or(u32::MAX, |i| i as u32);
        Cell {
            corners: corners.map(|(side, _)| position(side)),
            bounds: t.ground_cell_bounds(cell).expect("a lit ground"),
        }
    }

    /// The direct sun (lux) per sub-cell of cell `c`, by its sunlit
    /// fraction; `None` where the corners and the sub-cells' centres all
    /// agree about the sun (the bilinear sun holds). The centres find a
    /// shadow lying wholly between the corners, as the single-instant
    /// solve's probes do (docs/method.md, "The ground as it is lit").
    fn sub_sun(&self, scene: &Scene, sun: &SunRay, side_sun: &[f64], c: u32) -> Option<Vec<f64>> {
        let cell = &self.cells[c as usize];
        let corners = cell.corners.iter().filter(|&&k| k != u32::MAX);
        let lit = corners.clone().any(|&k| side_sun[k as usize] > 0.0);
        let shaded = corners.clone().any(|&k| side_sun[k as usize] == 0.0);
        let n = SUN_SUBSAMPLES;
        let (x0, x1, y0, y1) = cell.bounds;
        let (dx, dy) = ((x1 - x0) / n as f64, (y1 - y0) / n as f64);
        let centre: Vec<f64> = (0..n * n)
            .map(|i| {
                let (x, y) = (
                    x0 + dx * ((i % n) as f64 + 0.5),
                    y0 + dy * ((i / n) as f64 + 0.5),
                );
                ground_sun_lux(scene, sun, x, y)
            })
            .collect();
        let agreed = |lit_corners: bool| centre.iter().all(|&e| (e > 0.0) == lit_corners);
        if !(lit && shaded) && agreed(lit) {
            return None;
        }
        let m = EDGE_SUBSAMPLES;
        Some(
            (0..n * n)
                .map(|i| {
                    let (ix, iy) = (i % n, i / n);
                    let neighbours = [
                        (ix > 0).then(|| i - 1),
                        (ix + 1 < n).then(|| i + 1),
                        (iy > 0).then(|| i - n),
                        (iy + 1 < n).then(|| i + n),
                    ];
                    let edge = neighbours
                        .iter()
                        .flatten()
                        .any(|&j| (centre[j] > 0.0) != (centre[i] > 0.0));
                    if !edge {
                        return centre[i];
                    }
                    let (sx, sy) = (x0 + dx * ix as f64, y0 + dy * iy as f64);
                    let total: f64 = (0..m * m)
                        .map(|k| {
                            let x = sx + dx * ((k % m) as f64 + 0.5) / m as f64;
                            let y = sy + dy * ((k / m) as f64 + 0.5) / m as f64;
                            ground_sun_lux(scene, sun, x, y)
                        })
                        .sum();
                    total / (m * m) as f64
                })
                .collect(),
        )
    }

    /// The illuminance (lux) to add to sensor `p` in an hour with `sun`,
    /// where the direct sun of the lit node sides is `side_sun` and the
    /// ground's reflectance `rho_g`; `cache` holds the hour's
    /// sub-cell sun per cell (one slot per cell, `None` until
    /// computed).
    pub fn correction_lux(
        &self,
        scene: &Scene,
        sun: &SunRay,
        side_sun: &[f64],
        rho_g: f64,
        p: usize,
        cache: &mut [Option<Option<Vec<f64>>>],
    ) -> f64 {
        let mut excess = 0.0;
        for &(c, corner_weights, (a, b)) in &self.seen[self.start[p]..self.start[p + 1]] {
            let sub =
                cache[c as usize].get_or_insert_with(|| self.sub_sun(scene, sun, side_sun, c));
            let Some(sub) = sub else { continue };
            let exact: f64 = self.subs[a as usize..b as usize]
                .iter()
                .map(|&(k, w)| w as f64 * sub[k as usize])
                .sum();
            let corners = &self.cells[c as usize].corners;
            let bilinear: f64 = (0..4)
                .filter(|&k| corners[k] != u32::MAX)
                .map(|k| corner_weights[k] * side_sun[corners[k] as usize])
                .sum();
            excess += exact - bilinear;
        }
        rho_g * excess / std::f64::consts::PI
    }

    /// Number of cells some sensor sees (the length of a cache).
    pub fn cells(&self) -> usize {
        self.cells.len()
    }
}

/// Offsets (u, v) ∈ (−½, ½)² of the points a ground sample is spread over.
fn spread_offsets() -> impl Iterator<Item = (f64, f64)> {
    let at = |i: usize| (i as f64 + 0.5) / SPREAD as f64 - 0.5;
    (0..SPREAD * SPREAD).map(move |i| (at(i % SPREAD), at(i / SPREAD)))
}

/// Direct sun on the ground at (x, y), with a shadow ray.
fn ground_sun_lux(scene: &Scene, sun: &SunRay, x: f64, y: f64) -> f64 {
    let e = sun.unshadowed_lux(DVec3::Z);
    if e <= 0.0 {
        return 0.0;
    }
    let origin = DVec3::new(x, y, SURFACE_OFFSET_M);
    e * scene.transmittance_to_infinity(origin, sun.direction())
}
