//! A blend of two sky distributions, each relative to its own zenith:
//!
//!   L/Lz = (1 − w) · (L/Lz)_first + w · (L/Lz)_second,   w ∈ [0, 1],
//!
//! e.g. a partly cloudy sky between overcast and clear. It is 1 at the zenith
//! because both parts are. Its horizontal factor is the same blend of the
//! parts' factors (the integral is linear), so no new quadrature is needed;
//! its default zenith luminance (`Normalisation::SolarAltitude`) is the same
//! blend of the parts' default zenith luminances.
//!
//! ```toml
//! [sky]
//! model = "blend"
//! first = { model = "cie-overcast" }
//! second = { model = "cie-general", type = 12 }
//! second_weight = 0.3
//! ```
//! (the scene schema is owned by `skyband-scene`; this is the shape of it.)
//!
//! Both parts see one sun: if both depend on a sun, the suns must be the
//! same direction ([`SkyError::SunMismatch`]).
//! Parts are shared through `Arc`, so cloning a blend is cheap.

use std::sync::Arc;

use glam::DVec3;

use super::{SkyError, SkyModel};
use crate::sun::SunPosition;

/// Two suns count as the same when their unit vectors differ by less than
/// this (≈ 2e-10 degrees; so 0° and 360° azimuth are the same sun).
pub(crate) const SAME_SUN_TOLERANCE: f64 = 1e-12;

/// True when `a` and `b` are the same direction.
pub(crate) fn same_sun(a: SunPosition, b: SunPosition) -> bool {
    (a.direction() - b.direction()).length() < SAME_SUN_TOLERANCE
}

/// `(1 − w)·first + w·second`.
#[derive(Clone, Debug, PartialEq)]
pub struct Blend {
    first: Arc<SkyModel>,
    second: Arc<SkyModel>,
    second_weight: f64,
}

impl Blend {
    pub(crate) fn new(
        first: SkyModel,
        second: SkyModel,
        second_weight: f64,
    ) -> Result<Self, SkyError> {
        if !(0.0..=1.0).contains(&second_weight) {
            return Err(SkyError::BlendWeight(second_weight));
        }
        if let (Some(a), Some(b)) = (first.sun(), second.sun()) {
            if !same_sun(a, b) {
                return Err(SkyError::SunMismatch {
                    first: a,
                    second: b,
                });
            }
        }
        Ok(Blend {
            first: Arc::new(first),
            second: Arc::new(second),
            second_weight,
        })
    }

    pub fn first(&self) -> &SkyModel {
        &self.first
    }

    pub fn second(&self) -> &SkyModel {
        &self.second
    }

    /// w, the weight of the second part.
    pub fn second_weight(&self) -> f64 {
        self.second_weight
    }

    /// (1 − w)·a + w·b.
    #[inline]
    pub fn mix(&self, a: f64, b: f64) -> f64 {
        (1.0 - self.second_weight) * a + self.second_weight * b
    }

    pub fn relative_luminance(&self, dir: DVec3) -> f64 {
        self.mix(
            self.first.relative_luminance(dir),
            self.second.relative_luminance(dir),
        )
    }

    /// The first part's sun, else the second's.
    pub fn sun(&self) -> Option<SunPosition> {
        self.first.sun().or(self.second.sun())
    }

    pub fn depends_on_sun(&self) -> bool {
        self.first.depends_on_sun() || self.second.depends_on_sun()
    }

    pub fn horizontal_factor(&self) -> f64 {
        self.mix(
            self.first.horizontal_factor(),
            self.second.horizontal_factor(),
        )
    }

    pub fn name(&self) -> String {
        format!(
            "blend of {} and {} (second weight {})",
            self.first.name(),
            self.second.name(),
            self.second_weight
        )
    }
}

#[cfg(test)]
mod tests {
    use crate::math;
    use std::f64::consts::PI;

    use super::*;
    use crate::sky::{Normalisation, Sky};

    #[test]
    fn blend_is_the_weighted_mean() {
        let sun = SunPosition::new(40.0, 100.0);
        let b = SkyModel::blend(SkyModel::cie_overcast(), SkyModel::cie_clear(sun), 0.25).unwrap();
        let d = SunPosition::new(20.0, 250.0).direction();
        let expect =
            0.75 * (1.0 + 2.0 * d.z) / 3.0 + 0.25 * SkyModel::cie_clear(sun).relative_luminance(d);
        assert!((b.relative_luminance(d) - expect).abs() < 1e-15);
        assert_eq!(b.sun(), Some(sun));
        assert!(b.depends_on_sun());
        assert_eq!(b.closed_form(), None);
    }

    #[test]
    fn blend_horizontal_factor_against_brute_force() {
        // Independent midpoint rule in (Z, azimuth) on the blended distribution.
        let sun = SunPosition::new(30.0, 200.0);
        let model = SkyModel::blend(
            SkyModel::uniform(),
            SkyModel::cie_general(9, sun).unwrap(),
            0.6,
        )
        .unwrap();
        let (nz, na) = (400, 1600);
        let (hz, ha) = (PI / 2.0 / nz as f64, 2.0 * PI / na as f64);
        let mut brute = 0.0;
        for i in 0..nz {
            let z = (i as f64 + 0.5) * hz;
            for j in 0..na {
                let az = (j as f64 + 0.5) * ha;
                let d = DVec3::new(
                    math::sin(z) * math::sin(az),
                    math::sin(z) * math::cos(az),
                    math::cos(z),
                );
                brute += model.relative_luminance(d) * math::cos(z) * math::sin(z) * hz * ha;
            }
        }
        let sky = Sky::new(model, Normalisation::ZenithLuminance(1.0), None).unwrap();
        assert!((sky.horizontal_illuminance_lux() / brute - 1.0).abs() < 2e-5);
    }

    #[test]
    fn weight_out_of_range_and_sun_mismatch_are_errors() {
        for w in [1.5, -0.1, f64::NAN, f64::INFINITY] {
            let e = SkyModel::blend(SkyModel::uniform(), SkyModel::cie_overcast(), w).unwrap_err();
            assert!(matches!(e, SkyError::BlendWeight(_)), "{e:?}");
            assert!(e.to_string().contains("[0, 1]"), "{e}");
        }
        let e = SkyModel::blend(
            SkyModel::cie_clear(SunPosition::new(30.0, 0.0)),
            SkyModel::cie_clear(SunPosition::new(31.0, 0.0)),
            0.5,
        )
        .unwrap_err();
        assert!(matches!(e, SkyError::SunMismatch { .. }), "{e:?}");
        // 0° and 360° azimuth are one sun.
        assert!(SkyModel::blend(
            SkyModel::cie_clear(SunPosition::new(30.0, 0.0)),
            SkyModel::cie_clear(SunPosition::new(30.0, 360.0)),
            0.5,
        )
        .is_ok());
    }

    #[test]
    fn end_weights_reproduce_the_parts() {
        let sun = SunPosition::new(50.0, 10.0);
        let d = SunPosition::new(33.0, 77.0).direction();
        let clear = SkyModel::cie_clear(sun);
        let b0 = SkyModel::blend(clear.clone(), SkyModel::uniform(), 0.0).unwrap();
        let b1 = SkyModel::blend(SkyModel::uniform(), clear.clone(), 1.0).unwrap();
        assert_eq!(b0.relative_luminance(d), clear.relative_luminance(d));
        assert_eq!(b1.relative_luminance(d), clear.relative_luminance(d));
    }
}
