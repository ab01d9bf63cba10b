//! The sun of one hour, ready for the many shadow rays of the hourly
//! product: its direction computed once, not once per ray.

use glam::DVec3;

use crate::sun::Sun;
use crate::{bands, Scene};

/// An hour's sun above the horizon with some direct light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunRay {
    /// Unit vector towards the sun, world frame.
    direction: DVec3,
    direct_normal_lux: f64,
}

impl SunRay {
    /// The sun as a ray source, or `None` when it is at or below the
    /// horizon or gives no direct light.
    pub fn of(sun: &Sun) -> Option<SunRay> {
        (sun.position.altitude_deg > 0.0 && sun.direct_normal_illuminance_lux > 0.0).then(|| {
            SunRay {
                direction: sun.position.direction(),
                direct_normal_lux: sun.direct_normal_illuminance_lux,
            }
        })
    }

    /// Unit vector towards the sun, world frame.
    pub fn direction(&self) -> DVec3 {
        self.direction
    }

    /// Illuminance on a plane normal to the sun's rays, lux.
    pub fn direct_normal_lux(&self) -> f64 {
        self.direct_normal_lux
    }

    /// Direct illuminance on an unshadowed surface of unit `normal`, lux
    /// (as [`Sun::unshadowed_illuminance_lux`]).
    pub fn unshadowed_lux(&self, normal: DVec3) -> f64 {
        self.direct_normal_lux * normal.dot(self.direction).max(0.0)
    }

    /// Direct sun at a point with its unit normal, with a shadow ray (as
    /// [`crate::Evaluator::direct_sun_lux`]).
    pub fn lux_at(&self, scene: &Scene, (p, n): (DVec3, DVec3)) -> f64 {
        let e = self.unshadowed_lux(n);
        if e <= 0.0 {
            return 0.0;
        }
        let origin = p + n * bands::SURFACE_OFFSET_M;
        e * scene.transmittance_to_infinity(origin, self.direction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sun::SunPosition;

    #[test]
    fn the_ray_gives_what_the_sun_gives() {
        let sun = |altitude_deg, lux| Sun {
            position: SunPosition::new(altitude_deg, 151.0),
            direct_normal_illuminance_lux: lux,
        };
        let ray = SunRay::of(&sun(37.0, 80_000.0)).expect("a sun above the horizon");
        for n in [
            DVec3::Z,
            DVec3::NEG_Y,
            DVec3::new(0.3, -0.8, 0.52).normalize(),
        ] {
            let expected = sun(37.0, 80_000.0).unshadowed_illuminance_lux(n);
            assert_eq!(ray.unshadowed_lux(n), expected);
        }
        assert!(SunRay::of(&sun(-2.0, 80_000.0)).is_none());
        assert!(SunRay::of(&sun(20.0, 0.0)).is_none());
    }
}
