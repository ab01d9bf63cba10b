//! The position index P of a glare source: how much less a source glares
//! the farther it lies from the line of sight (docs/glare.md, "Position
//! index"). Above the line of sight Guth's index in the form of the IES
//! Lighting Handbook; below it the index of Iwata and Tokura, as evalglare
//! uses them.

use crate::math;
use glam::DVec3;

/// Largest position index (evalglare's cap).
pub const MAX_POSITION_INDEX: f64 = 16.0;
/// Iwata's index below the line of sight: P = 1 + k·r with r the distance
/// from the line of sight in the plane one unit ahead (tan-coordinates,
/// capped at [`IWATA_R_CAP`]); k is [`IWATA_K_NEAR`] up to
/// [`IWATA_R_KNEE`] and [`IWATA_K_FAR`] beyond.
pub const IWATA_K_NEAR: f64 = 0.8;
pub const IWATA_K_FAR: f64 = 1.2;
pub const IWATA_R_KNEE: f64 = 0.6;
pub const IWATA_R_CAP: f64 = 3.0;

/// The view's frame: the line of sight and the up direction (unit and
/// perpendicular).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewFrame {
    pub forward: DVec3,
    pub up: DVec3,
}

impl ViewFrame {
    fn right(&self) -> DVec3 {
        self.forward.cross(self.up)
    }
}

/// Guth's position index for a source σ degrees from the line of sight,
/// τ degrees around it from the upward vertical (IES Lighting Handbook):
/// ln P = (35.2 − 0.31889 τ − 1.22 e^(−2τ/9)) 10⁻³ σ + (21 + 0.26667 τ − 0.002963 τ²) 10⁻⁵ σ².
pub fn guth(sigma_deg: f64, tau_deg: f64) -> f64 {
    let t = tau_deg;
    let a = (35.2 - 0.31889 * t - 1.22 * math::exp(-2.0 * t / 9.0)) * 1e-3;
    let b = (21.0 + 0.26667 * t - 0.002963 * t * t) * 1e-5;
    math::exp(a * sigma_deg + b * sigma_deg * sigma_deg)
}

/// Iwata and Tokura's index below the line of sight, at distance `r` from
/// it in the plane one unit ahead.
pub fn iwata(r: f64) -> f64 {
    let k = if r > IWATA_R_KNEE {
        IWATA_K_FAR
    } else {
        IWATA_K_NEAR
    };
    1.0 + k * r.min(IWATA_R_CAP)
}

/// The position index of unit direction `v` in `view`.
pub fn position_index(view: &ViewFrame, v: DVec3) -> f64 {
    let cos_sigma = view.forward.dot(v).clamp(-1.0, 1.0);
    let elevation = math::asin(view.up.dot(v).clamp(-1.0, 1.0));
    let p = if elevation < 0.0 {
        let azimuth = math::asin(view.right().dot(v).clamp(-1.0, 1.0));
        let r = (math::tan(elevation).powi(2) + math::tan(azimuth).powi(2)).sqrt();
        iwata(r)
    } else {
        // τ: the angle about the line of sight between the upward vertical
        // and the source (0° straight above the line of sight).
        let across = v - view.forward * cos_sigma;
        let tau = if across.length_squared() > 0.0 {
            math::acos(view.up.dot(across.normalize()).clamp(-1.0, 1.0))
        } else {
            0.0
        };
        guth(math::acos(cos_sigma).to_degrees(), tau.to_degrees())
    };
    p.min(MAX_POSITION_INDEX)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view() -> ViewFrame {
        ViewFrame {
            forward: DVec3::Y,
            up: DVec3::Z,
        }
    }

    #[test]
    fn the_line_of_sight_has_index_one_and_it_grows_away_from_it() {
        assert!((position_index(&view(), DVec3::Y) - 1.0).abs() < 1e-12);
        let mut last = 1.0;
        for deg in [10.0f64, 20.0, 40.0, 60.0] {
            let r = deg.to_radians();
            let above = DVec3::new(0.0, math::cos(r), math::sin(r));
            let p = position_index(&view(), above);
            assert!(p > last, "{deg}°: {p}");
            last = p;
        }
    }

    #[test]
    fn guth_matches_its_formula_at_hand_computed_points() {
        // σ = 30°, τ = 90° (level, to the side): a = (35.2 − 28.7001 −
        // 1.22 e^−20) 10⁻³ = 6.4999e-3; b = (21 + 24.0003 − 24.0003) 10⁻⁵
        // = 2.1e-4; ln P = 0.194997 + 0.189 = 0.383997.
        assert!((guth(30.0, 90.0) - math::exp(0.383997f64)).abs() < 1e-5);
        // σ = 30° straight up (τ = 0): a = 33.98e-3, b = 21e-5.
        assert!((guth(30.0, 0.0) - math::exp(1.0194f64 + 0.189)).abs() < 1e-4);
    }

    #[test]
    fn below_the_line_of_sight_iwata_applies() {
        // 20° below the line of sight, straight ahead: r = tan 20° = 0.364.
        let r = 20f64.to_radians();
        let v = DVec3::new(0.0, math::cos(r), -math::sin(r));
        let p = position_index(&view(), v);
        assert!((p - (1.0 + 0.8 * math::tan(r))).abs() < 1e-12);
        // Far below: the cap of r at 3 gives 1 + 1.2·3.
        let v = DVec3::new(0.0, 0.05, -1.0).normalize();
        assert!((position_index(&view(), v) - 4.6).abs() < 1e-12);
    }
}
