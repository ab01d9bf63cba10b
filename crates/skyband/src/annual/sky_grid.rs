//! The sky between the sample directions of the points and the hours of a
//! year: a regular grid of altitude and azimuth nodes with bilinear hat
//! functions (docs/annual.md, "Sky-independent coefficients").
//!
//! A point's sky samples (directions with weights, [`crate::bands::SkyView`])
//! are spread over the four nodes around each direction with the bilinear
//! weights, so that `E_sky = Σ_j c_j L(d_j)` for any sky luminance `L`
//! sampled at the nodes `d_j`. The hat functions sum to 1 everywhere, so a
//! uniform sky is reproduced exactly and any sky to within the error of
//! linear interpolation over a cell, `h²/8 · |L''|`. The rings are closer
//! near the horizon, where the gradation of clear and turbid skies is
//! steepest (ISO type 15: `1 − exp(−0.15/sin h)` falls from 1 to 0.76 over
//! the first 6°): 0.5° up to 6°, 1° up to 20°, 2° above; in azimuth 2°,
//! which holds the sharpest circumsolar term of the Perez model
//! (|d| ≈ 7 per radian) to about 0.7 % at its peak.

use crate::math;
use glam::DVec3;

use crate::sky::Sky;

/// Ring spacing in altitude, degrees, up to each limit (degrees): 0.5° up to
/// 6°, 1° up to 20°, 2° up to the zenith.
pub const ALTITUDE_BANDS_DEG: [(f64, f64); 3] = [(6.0, 0.5), (20.0, 1.0), (90.0, 2.0)];
/// Grid spacing in azimuth, degrees.
pub const AZIMUTH_STEP_DEG: f64 = 2.0;
/// The horizon ring's luminance is the sky's limit at the horizon, taken
/// this far above it (radians): the sky itself is zero at and below the
/// horizon, and a zero there would pull the interpolation down across the
/// first cell, where walls facing a window see most of their sky.
pub const HORIZON_LIMIT_ALTITUDE_RAD: f64 = 1e-9;

/// The grid: rings of altitude from 0° to 90° ([`ALTITUDE_BANDS_DEG`]) with
/// the same azimuth nodes 0°, 2°, …, 358° on each (clockwise from north).
#[derive(Clone, Debug, PartialEq)]
pub struct SkyGrid {
    /// Ring altitudes, degrees, increasing from 0 to 90.
    altitudes_deg: Vec<f64>,
    per_ring: usize,
    directions: Vec<DVec3>,
}

impl Default for SkyGrid {
    fn default() -> Self {
        Self::new()
    }
}

impl SkyGrid {
    pub fn new() -> Self {
        let mut altitudes_deg = vec![0.0];
        let mut lo = 0.0;
        for (hi, step) in ALTITUDE_BANDS_DEG {
            let n = ((hi - lo) / step).round() as usize;
            altitudes_deg.extend((1..=n).map(|k| lo + step * k as f64));
            lo = hi;
        }
        let per_ring = (360.0 / AZIMUTH_STEP_DEG).round() as usize;
        let mut directions = Vec::with_capacity(altitudes_deg.len() * per_ring);
        for &alt in &altitudes_deg {
            let (sa, ca) = math::sin_cos(alt.to_radians());
            for j in 0..per_ring {
                let (sz, cz) = math::sin_cos((j as f64 * AZIMUTH_STEP_DEG).to_radians());
                directions.push(DVec3::new(ca * sz, ca * cz, sa));
            }
        }
        SkyGrid {
            altitudes_deg,
            per_ring,
            directions,
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.directions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.directions.is_empty()
    }

    /// The node directions (unit, world frame).
    pub fn directions(&self) -> &[DVec3] {
        &self.directions
    }

    /// The four nodes around the unit direction `d` (above the horizon; a
    /// direction below counts as on it) and their bilinear weights, which
    /// sum to 1.
    pub fn weights(&self, d: DVec3) -> [(u32, f64); 4] {
        let alt = math::asin(d.z.clamp(0.0, 1.0)).to_degrees();
        let rings = &self.altitudes_deg;
        let i0 = rings
            .partition_point(|&a| a <= alt)
            .clamp(1, rings.len() - 1)
            - 1;
        let t = ((alt - rings[i0]) / (rings[i0 + 1] - rings[i0])).clamp(0.0, 1.0);
        let mut az = math::atan2(d.x, d.y).to_degrees();
        if az < 0.0 {
            az += 360.0;
        }
        let a = az / AZIMUTH_STEP_DEG;
        let j0 = (a.floor() as usize) % self.per_ring;
        let u = (a - a.floor()).clamp(0.0, 1.0);
        let j1 = (j0 + 1) % self.per_ring;
        let node = |i: usize, j: usize| (i * self.per_ring + j) as u32;
        [
            (node(i0, j0), (1.0 - t) * (1.0 - u)),
            (node(i0, j1), (1.0 - t) * u),
            (node(i0 + 1, j0), t * (1.0 - u)),
            (node(i0 + 1, j1), t * u),
        ]
    }

    /// The luminance of `sky` at every node, cd/m² (on the horizon ring,
    /// its limit from above, [`HORIZON_LIMIT_ALTITUDE_RAD`]), ring by ring.
    pub fn luminance_cd_m2(&self, sky: &Sky, out: &mut Vec<f64>) {
        out.clear();
        out.resize(self.directions.len(), 0.0);
        let (s, c) = math::sin_cos(HORIZON_LIMIT_ALTITUDE_RAD);
        let rings = self.directions.chunks(self.per_ring);
        for (ring, values) in rings.zip(out.chunks_mut(self.per_ring)) {
            if ring[0].z > 0.0 {
                sky.ring_luminance_cd_m2(ring, values);
            } else {
                let lifted: Vec<DVec3> = ring
                    .iter()
                    .map(|d| DVec3::new(d.x * c, d.y * c, s))
                    .collect();
                sky.ring_luminance_cd_m2(&lifted, values);
            }
        }
    }
}
