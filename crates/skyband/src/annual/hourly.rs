//! One hour's illuminance at every sensor from the coefficients: the grid's
//! luminance under the hour's sky, the ground's luminance, the direct sun on
//! each sensor by a shadow ray at the hour's exact sun position, and the sun
//! reflected by surfaces through each lit node side's direct sun.

use rayon::prelude::*;

use super::coefficients::Coefficients;
use crate::sky::Sky;
use crate::sun::Sun;
use crate::{bands, Scene};

/// The light of one hour: a sky (None at night, or when the weather gives
/// none) and the direct sun (None when there is none).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HourLight {
    pub sky: Option<Sky>,
    pub sun: Option<Sun>,
}

/// Hourly illuminance, sensor-major: `value[p · hours + h]`, lux.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HourlyResults {
    pub hours: usize,
    /// Everything: sky, ground, interreflected and direct sun.
    pub total_lux: Vec<f32>,
    /// Direct sun alone (after shadowing and glazing).
    pub direct_sun_lux: Vec<f32>,
}

impl Coefficients {
    /// The illuminance of every sensor at every hour of `hours`, in parallel
    /// over hours (each hour on its own: the same bits at any thread
    /// count). `progress(k)` is called with the number of hours finished.
    pub fn hourly(
        &self,
        scene: &Scene,
        hours: &[HourLight],
        progress: &(dyn Fn(usize) + Sync),
    ) -> HourlyResults {
        let per_hour: Vec<(Vec<f32>, Vec<f32>)> = hours
            .par_iter()
            .map(|light| {
                let out = self.hour(scene, light);
                progress(1);
                out
            })
            .collect();
        let (np, nh) = (self.points().len(), hours.len());
        let mut total_lux = vec![0.0f32; np * nh];
        let mut direct_sun_lux = vec![0.0f32; np * nh];
        for (h, (total, sun)) in per_hour.iter().enumerate() {
            for p in 0..np {
                total_lux[p * nh + h] = total[p];
                direct_sun_lux[p * nh + h] = sun[p];
            }
        }
        HourlyResults {
            hours: nh,
            total_lux,
            direct_sun_lux,
        }
    }

    /// One hour: (total, direct sun) per sensor.
    pub fn hour(&self, scene: &Scene, light: &HourLight) -> (Vec<f32>, Vec<f32>) {
        let np = self.points().len();
        let (mut total, mut direct) = (vec![0.0f32; np], vec![0.0f32; np]);
        let sun = light
            .sun
            .filter(|s| s.position.altitude_deg > 0.0 && s.direct_normal_illuminance_lux > 0.0);
        if light.sky.is_none() && sun.is_none() {
            return (total, direct);
        }
        let mut grid_lum = Vec::new();
        let mut e_global = 0.0;
        if let Some(sky) = &light.sky {
            self.grid().luminance_cd_m2(sky, &mut grid_lum);
            e_global += sky.horizontal_illuminance_lux();
        }
        if let Some(s) = sun {
            e_global += s.horizontal_illuminance_lux();
        }
        let ground_lum = scene.ground_reflectance() * e_global / std::f64::consts::PI;
        let node_sun = self.reflected_sun_on_sides(scene, sun);
        // The hour's sun averaged over the ground cells a shadow's edge
        // crosses, computed when a sensor first needs it.
        let mut ground_cells = vec![None; self.ground_sun().cells()];
        for p in 0..np {
            let mut e = ground_lum * self.ground(p);
            if !grid_lum.is_empty() {
                let (nodes, weights) = self.sky(p);
                e += nodes
                    .iter()
                    .zip(weights)
                    .map(|(&j, &c)| c as f64 * grid_lum[j as usize])
                    .sum::<f64>();
            }
            if !node_sun.is_empty() {
                e += self
                    .reflected_sun_weights(p)
                    .iter()
                    .zip(&node_sun)
                    .map(|(&z, &s)| z as f64 * s)
                    .sum::<f64>();
            }
            if let (Some(s), false) = (&sun, node_sun.is_empty()) {
                e += self.ground_sun().correction_lux(
                    scene,
                    s,
                    &node_sun,
                    scene.ground_reflectance(),
                    p,
                    &mut ground_cells,
                );
            }
            let d = sun.map_or(0.0, |s| direct_sun_lux(scene, &s, self.points()[p]));
            total[p] = (e + d) as f32;
            direct[p] = d as f32;
        }
        (total, direct)
    }

    /// The direct sun on every lit node side (empty without reflected sun).
    fn reflected_sun_on_sides(&self, scene: &Scene, sun: Option<Sun>) -> Vec<f64> {
        let Some(sun) = sun else {
            return Vec::new();
        };
        self.reflected_sun()
            .sides
            .iter()
            .map(|&side| direct_sun_lux(scene, &sun, side))
            .collect()
    }
}

/// Direct sun at a point with its normal, with a shadow ray (as
/// [`crate::Evaluator::direct_sun_lux`]).
fn direct_sun_lux(scene: &Scene, sun: &Sun, (p, n): (glam::DVec3, glam::DVec3)) -> f64 {
    let e = sun.unshadowed_illuminance_lux(n);
    if e <= 0.0 {
        return 0.0;
    }
    let origin = p + n * bands::SURFACE_OFFSET_M;
    e * scene.transmittance_to_infinity(origin, sun.position.direction())
}
