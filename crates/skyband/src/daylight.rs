//! The light of one instant: a sky and, optionally, the direct sun.
//!
//! A [`Daylight`] is an input of every evaluation, apart from the scene's
//! geometry ([`crate::Scene`]): the same scene can be evaluated under any
//! number of skies (one per hour of a year, say) without being rebuilt. The
//! ground's luminance follows from the daylight and the scene's ground
//! reflectance (the uniform infinite ground of docs/method.md, "What an
//! interval contributes").
//!
//! ```
//! use skyband::{Daylight, sky::{Sky, SkyModel, Normalisation}};
//! let sky = Sky::new(SkyModel::cie_overcast(), Normalisation::ZenithLuminance(1000.0), None).unwrap();
//! let daylight = Daylight::new(sky, None);
//! // Unobstructed horizontal illuminance 7π/9 · Lz (docs/formulas.md §1).
//! let eh = 7.0 * std::f64::consts::PI / 9.0 * 1000.0;
//! assert!((daylight.global_horizontal_illuminance_lux() / eh - 1.0).abs() < 1e-12);
//! ```

use crate::sky::Sky;
use crate::sun::Sun;

/// A sky with an optional direct sun.
#[derive(Clone, Debug, PartialEq)]
pub struct Daylight {
    sky: Sky,
    sun: Option<Sun>,
}

impl Daylight {
    pub fn new(sky: Sky, sun: Option<Sun>) -> Self {
        Daylight { sky, sun }
    }

    pub fn sky(&self) -> &Sky {
        &self.sky
    }

    pub fn sun(&self) -> Option<&Sun> {
        self.sun.as_ref()
    }

    /// Unobstructed horizontal illuminance from the sky alone, lux: the
    /// denominator of the daylight factor (docs/conventions.md).
    pub fn sky_horizontal_illuminance_lux(&self) -> f64 {
        self.sky.horizontal_illuminance_lux()
    }

    /// Global horizontal illuminance of the open site (sky plus sun), lux:
    /// what lights the infinite ground plane.
    pub fn global_horizontal_illuminance_lux(&self) -> f64 {
        self.sky.horizontal_illuminance_lux()
            + self.sun.map_or(0.0, |s| s.horizontal_illuminance_lux())
    }

    /// Luminance of the infinite uniform ground of reflectance
    /// `ground_reflectance`, ρ_g · E_gh / π (cd/m²).
    pub fn ground_luminance_cd_m2(&self, ground_reflectance: f64) -> f64 {
        ground_reflectance * self.global_horizontal_illuminance_lux() / std::f64::consts::PI
    }
}
