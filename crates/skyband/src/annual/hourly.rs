//! One hour's illuminance at every sensor from the coefficients: the grid's
//! luminance under the hour's sky, the ground's luminance, the direct sun on
//! each sensor by a shadow ray at the hour's exact sun position, and the sun
//! reflected by surfaces through each lit node side's direct sun.
//!
//! The daylit hours are taken [`HOUR_BLOCK`] at a time: their grid
//! luminances and their node sides' direct sun are laid side by side, node
//! by node, so that each of a sensor's coefficients multiplies all of the
//! block's hours at once (a loop the compiler vectorises). Each hour's sum
//! is still taken over the nodes in their order, so an hour's result is the
//! same bits in any block, alone or at any thread count.

use rayon::prelude::*;

use super::coefficients::Coefficients;
use super::ground_sun::GroundHour;
use super::sun_ray::SunRay;
use crate::sky::Sky;
use crate::sun::Sun;
use crate::Scene;

/// Daylit hours per block of the hourly product: enough to fill the
/// vector registers, few enough that a block's luminances (8 × 8 bytes per
/// grid node and per node side) stay in the core's cache.
pub const HOUR_BLOCK: usize = 8;

/// One value per hour of a block.
type PerHour = [f64; HOUR_BLOCK];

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
    /// over blocks of daylit hours (each hour's arithmetic its own: the same
    /// bits at any thread count). `progress(k)` is called with the number
    /// of hours finished.
    pub fn hourly(
        &self,
        scene: &Scene,
        hours: &[HourLight],
        progress: &(dyn Fn(usize) + Sync),
    ) -> HourlyResults {
        let daylit: Vec<usize> = (0..hours.len()).filter(|&h| is_daylit(&hours[h])).collect();
        progress(hours.len() - daylit.len());
        let per_block: Vec<Vec<(Vec<f32>, Vec<f32>)>> = daylit
            .par_chunks(HOUR_BLOCK)
            .map(|block| {
                let lights: Vec<&HourLight> = block.iter().map(|&h| &hours[h]).collect();
                let out = self.hour_block(scene, &lights);
                progress(block.len());
                out
            })
            .collect();
        let (np, nh) = (self.points().len(), hours.len());
        let mut total_lux = vec![0.0f32; np * nh];
        let mut direct_sun_lux = vec![0.0f32; np * nh];
        for (&h, (total, sun)) in daylit.iter().zip(per_block.iter().flatten()) {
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
        if !is_daylit(light) {
            return (vec![0.0; np], vec![0.0; np]);
        }
        let mut out = self.hour_block(scene, &[light]);
        out.pop().expect("one hour in, one out")
    }

    /// Up to [`HOUR_BLOCK`] daylit hours: (total, direct sun) per sensor
    /// for each.
    fn hour_block(&self, scene: &Scene, block: &[&HourLight]) -> Vec<(Vec<f32>, Vec<f32>)> {
        assert!(
            block.len() <= HOUR_BLOCK,
            "a block holds at most {HOUR_BLOCK} hours"
        );
        let np = self.points().len();
        let suns: Vec<Option<SunRay>> = block
            .iter()
            .map(|l| l.sun.as_ref().and_then(SunRay::of))
            .collect();
        let sky_lum = self.block_sky_luminance(block);
        let mut side_sun = self.block_side_sun(scene, &suns);
        // Each sunny hour's node-side sun (for the lit ground's cells) before
        // the surfaces' sun patches add their excess to it.
        let node_suns: Vec<Vec<f64>> = (0..block.len())
            .map(|k| match suns[k] {
                Some(_) => side_sun.iter().map(|s| s[k]).collect(),
                None => Vec::new(),
            })
            .collect();
        // Each hour's casts onto the lit ground, shared by the node sides'
        // and the sensors' gathers of it.
        let mut ground_hours: Vec<GroundHour> =
            block.iter().map(|_| GroundHour::default()).collect();
        let sensor_excess =
            self.add_surface_sun_excess(scene, &suns, &node_suns, &mut side_sun, &mut ground_hours);
        let sky_sums: Vec<PerHour> = (0..np)
            .map(|p| {
                let (nodes, weights) = self.sky(p);
                block_dot(nodes.iter().map(|&j| j as usize).zip(weights), &sky_lum)
            })
            .collect();
        let sun_sums: Vec<PerHour> = (0..np)
            .map(|p| block_dot(self.reflected_sun_weights(p).iter().enumerate(), &side_sun))
            .collect();
        let rho_g = scene.ground_reflectance();
        block
            .iter()
            .zip(&suns)
            .enumerate()
            .map(|(k, (light, sun))| {
                let mut e_global = light
                    .sky
                    .as_ref()
                    .map_or(0.0, Sky::horizontal_illuminance_lux);
                if let Some(s) = sun {
                    e_global += s.unshadowed_lux(glam::DVec3::Z);
                }
                let ground_lum = rho_g * e_global / std::f64::consts::PI;
                let node_sun = &node_suns[k];
                // The exact sun on the lit ground cells a shadow's edge
                // crosses, beyond their bilinear sun.
                let ground_excess = match (sun, node_sun.is_empty()) {
                    (Some(s), false) if !self.ground_sun().is_empty() => {
                        let hour = &mut ground_hours[k];
                        self.ground_sun()
                            .corrections_lux(scene, (s, node_sun), rho_g, hour)
                    }
                    _ => Vec::new(),
                };
                let (mut total, mut direct) = (vec![0.0f32; np], vec![0.0f32; np]);
                for p in 0..np {
                    let mut e = ground_lum * self.ground(p);
                    e += sky_sums[p][k];
                    e += sun_sums[p][k];
                    e += sensor_excess[k].get(p).copied().unwrap_or(0.0);
                    e += ground_excess.get(p).copied().unwrap_or(0.0);
                    let d = sun.map_or(0.0, |s| s.lux_at(scene, self.points()[p]));
                    total[p] = (e + d) as f32;
                    direct[p] = d as f32;
                }
                (total, direct)
            })
            .collect()
    }

    /// The surfaces' sun patches in each sunny hour of the block
    /// ([`super::surface_sun`]), and those on the lit ground that the node
    /// sides see ([`super::ground_sun`]): their excess over the
    /// interpolated sun is added to the lit node sides' direct sun in
    /// `side_sun` (so that the sensors' responses carry it); the surfaces'
    /// is returned per hour for each sensor that sees them (empty for an
    /// hour without sun, or without interreflection).
    fn add_surface_sun_excess(
        &self,
        scene: &Scene,
        suns: &[Option<SunRay>],
        node_suns: &[Vec<f64>],
        side_sun: &mut [PerHour],
        ground_hours: &mut [GroundHour],
    ) -> Vec<Vec<f64>> {
        let np = self.points().len();
        let Some((t, lit, table)) = self.surface_sun() else {
            return vec![Vec::new(); suns.len()];
        };
        suns.iter()
            .zip(node_suns)
            .enumerate()
            .map(|(k, (sun, node_sun))| {
                let Some(sun) = sun else {
                    return Vec::new();
                };
                if node_sun.is_empty() {
                    return Vec::new();
                }
                let mut node_excess = vec![0.0; lit.len()];
                let mut sensor_excess = vec![0.0; np];
                // The exact sun on the lit ground the node sides see.
                if let Some(gs) = self.node_ground_sun().filter(|g| !g.is_empty()) {
                    let rho_g = scene.ground_reflectance();
                    let corrections =
                        gs.corrections_lux(scene, (sun, node_sun), rho_g, &mut ground_hours[k]);
                    for (x, c) in node_excess.iter_mut().zip(corrections) {
                        *x += c;
                    }
                }
                table.add_excess(
                    t,
                    scene,
                    sun,
                    lit,
                    node_sun,
                    &mut node_excess,
                    &mut sensor_excess,
                );
                for (s, x) in side_sun.iter_mut().zip(&node_excess) {
                    s[k] += x;
                }
                sensor_excess
            })
            .collect()
    }

    /// The grid's luminance (cd/m²) under each hour's sky, node-major (zero
    /// for an hour without sky); empty when no hour has one.
    fn block_sky_luminance(&self, block: &[&HourLight]) -> Vec<PerHour> {
        if block.iter().all(|l| l.sky.is_none()) {
            return Vec::new();
        }
        let mut out = vec![[0.0; HOUR_BLOCK]; self.grid().len()];
        let mut lum = Vec::new();
        for (k, light) in block.iter().enumerate() {
            if let Some(sky) = &light.sky {
                self.grid().luminance_cd_m2(sky, &mut lum);
                for (o, &l) in out.iter_mut().zip(&lum) {
                    o[k] = l;
                }
            }
        }
        out
    }

    /// The direct sun (lux) on every lit node side in each hour, side-major
    /// (zero for an hour without sun); empty when no hour has sun or the
    /// scene has no reflected sun.
    fn block_side_sun(&self, scene: &Scene, suns: &[Option<SunRay>]) -> Vec<PerHour> {
        let sides = &self.reflected_sun().sides;
        if sides.is_empty() || suns.iter().all(Option::is_none) {
            return Vec::new();
        }
        sides
            .iter()
            .map(|&side| {
                let mut v = [0.0; HOUR_BLOCK];
                for (o, sun) in v.iter_mut().zip(suns) {
                    if let Some(s) = sun {
                        *o = s.lux_at(scene, side);
                    }
                }
                v
            })
            .collect()
    }
}

/// True when an hour has a sky or a sun above the horizon with direct light.
fn is_daylit(light: &HourLight) -> bool {
    light.sky.is_some() || light.sun.as_ref().and_then(SunRay::of).is_some()
}

/// Σ c_j · v_j for every hour of a block, each hour's sum in the order of
/// `terms` ((index into `values`, coefficient)); zeros when `values` is
/// empty.
fn block_dot<'a>(terms: impl Iterator<Item = (usize, &'a f32)>, values: &[PerHour]) -> PerHour {
    let mut acc = [0.0; HOUR_BLOCK];
    if values.is_empty() {
        return acc;
    }
    for (j, &c) in terms {
        let (c, v) = (c as f64, &values[j]);
        for k in 0..HOUR_BLOCK {
            acc[k] += c * v[k];
        }
    }
    acc
}
