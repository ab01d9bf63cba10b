//! The sun: its position in the sky and direct illumination.
//!
//! Direct sun is a parallel source (docs/method.md, "Sun"): a point receives
//! `E_n · max(0, N·s) · visibility`, where the visibility is a shadow ray
//! through the scene's BVH (see [`crate::Scene`]).
//!
//! ```toml
//! [sun]
//! altitude = 40.0                      # degrees above the horizon
//! azimuth = 180.0                      # degrees clockwise from north
//! direct_normal_illuminance = 80000.0  # lux; omit for no direct sun
//! ```

pub mod position;

use crate::math;
use glam::DVec3;

/// A direction in the sky by altitude and azimuth (docs/conventions.md, "Sun and sky angles": azimuth in
/// degrees clockwise from north, altitude in degrees above the horizon).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunPosition {
    pub altitude_deg: f64,
    pub azimuth_deg: f64,
}

impl SunPosition {
    pub fn new(altitude_deg: f64, azimuth_deg: f64) -> Self {
        Self {
            altitude_deg,
            azimuth_deg,
        }
    }

    /// Unit vector towards the sun in the world frame (X east, Y north, Z up).
    pub fn direction(&self) -> DVec3 {
        let alt = self.altitude_deg.to_radians();
        let az = self.azimuth_deg.to_radians();
        DVec3::new(
            math::sin(az) * math::cos(alt),
            math::cos(az) * math::cos(alt),
            math::sin(alt),
        )
    }

    /// Zenith angle of the sun, radians.
    pub fn zenith_rad(&self) -> f64 {
        (90.0 - self.altitude_deg).to_radians()
    }
}

/// The sun as a light source: a position and its direct normal illuminance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sun {
    pub position: SunPosition,
    /// Illuminance on a plane normal to the sun's rays, lux.
    pub direct_normal_illuminance_lux: f64,
}

impl Sun {
    /// Direct illuminance on a surface of unit normal `normal`, before shadowing.
    pub fn unshadowed_illuminance_lux(&self, normal: DVec3) -> f64 {
        if self.position.altitude_deg <= 0.0 {
            return 0.0;
        }
        self.direct_normal_illuminance_lux * normal.dot(self.position.direction()).max(0.0)
    }

    /// Direct illuminance on an unobstructed horizontal plane, lux.
    pub fn horizontal_illuminance_lux(&self) -> f64 {
        self.unshadowed_illuminance_lux(DVec3::Z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direction_follows_design_conventions() {
        // Azimuth 90° is east (+X), 180° south (−Y); altitude 90° is the zenith.
        let east = SunPosition::new(0.0, 90.0).direction();
        assert!((east - DVec3::X).length() < 1e-12);
        let south = SunPosition::new(0.0, 180.0).direction();
        assert!((south + DVec3::Y).length() < 1e-12);
        let zenith = SunPosition::new(90.0, 33.0).direction();
        assert!((zenith - DVec3::Z).length() < 1e-12);
    }

    #[test]
    fn horizontal_direct_is_en_sin_altitude() {
        let sun = Sun {
            position: SunPosition::new(30.0, 200.0),
            direct_normal_illuminance_lux: 80_000.0,
        };
        assert!((sun.horizontal_illuminance_lux() - 40_000.0).abs() < 1e-6);
    }
}
