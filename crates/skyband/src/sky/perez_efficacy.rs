//! The Perez luminous efficacy model (Perez, Ineichen, Seals, Michalsky and
//! Stewart 1990, Solar Energy 44(5), 271–289): lumens per watt of the
//! diffuse, direct and global daylight, by sky-clearness bin, from the
//! precipitable water W (cm), the solar zenith angle Z (radians) and the sky
//! brightness Δ (docs/annual.md, "Luminous efficacy"):
//!
//!   K_global  = a + b·W + c·cos Z + d·ln Δ,
//!   K_diffuse = a + b·W + c·cos Z + d·ln Δ,
//!   K_direct  = max(0, a + b·W + c·exp(5.73 Z − 5) + d·Δ),
//!
//! with the coefficients of [`super::perez_tables`]. W follows from the
//! surface dew point T_d (°C) by W = exp(0.07 T_d − 0.075) (Perez 1990, after
//! Wright, Perez and Michalsky 1989); without a dew point W = 2 cm, the value
//! gendaylit fixes.

use super::perez_tables::{
    EfficacyCoefficients, DIFFUSE_EFFICACY, DIRECT_EFFICACY, GLOBAL_EFFICACY,
};
use crate::math;

/// Precipitable water assumed without a dew point, cm (gendaylit's fixed
/// `atm_preci_water = 2`).
pub const DEFAULT_PRECIPITABLE_WATER_CM: f64 = 2.0;
/// W = exp(DEW_POINT_SLOPE · T_d + DEW_POINT_OFFSET) cm, T_d in °C (Perez
/// 1990).
pub const DEW_POINT_SLOPE_PER_C: f64 = 0.07;
/// See [`DEW_POINT_SLOPE_PER_C`].
pub const DEW_POINT_OFFSET: f64 = -0.075;
/// K_direct's zenith term is c·exp(DIRECT_ZENITH_RATE · Z − DIRECT_ZENITH_SHIFT)
/// (Perez 1990).
pub const DIRECT_ZENITH_RATE_PER_RAD: f64 = 5.73;
/// See [`DIRECT_ZENITH_RATE_PER_RAD`].
pub const DIRECT_ZENITH_SHIFT: f64 = 5.0;

/// Precipitable water in cm from the surface dew point in °C:
/// W = exp(0.07 T_d − 0.075) (Perez 1990).
pub fn precipitable_water_cm(dew_point_c: f64) -> f64 {
    math::exp(DEW_POINT_SLOPE_PER_C * dew_point_c + DEW_POINT_OFFSET)
}

/// What the efficacy models need: bin (1..=8), precipitable water (cm),
/// solar zenith (radians), sky brightness Δ (> 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EfficacyInputs {
    pub bin: usize,
    pub precipitable_water_cm: f64,
    pub sun_zenith_rad: f64,
    pub brightness: f64,
}

fn row(table: &[EfficacyCoefficients; 8], bin: usize) -> EfficacyCoefficients {
    table[bin.clamp(1, 8) - 1]
}

/// K_global, lm/W.
pub fn global_efficacy_lm_w(x: &EfficacyInputs) -> f64 {
    let [a, b, c, d] = row(&GLOBAL_EFFICACY, x.bin);
    a + b * x.precipitable_water_cm + c * math::cos(x.sun_zenith_rad) + d * math::ln(x.brightness)
}

/// K_diffuse, lm/W.
pub fn diffuse_efficacy_lm_w(x: &EfficacyInputs) -> f64 {
    let [a, b, c, d] = row(&DIFFUSE_EFFICACY, x.bin);
    a + b * x.precipitable_water_cm + c * math::cos(x.sun_zenith_rad) + d * math::ln(x.brightness)
}

/// K_direct, lm/W, never negative (the max(0, …) of Perez 1990, kept by
/// gendaylit and gendaymtx).
pub fn direct_efficacy_lm_w(x: &EfficacyInputs) -> f64 {
    let [a, b, c, d] = row(&DIRECT_EFFICACY, x.bin);
    let zenith_term =
        math::exp(DIRECT_ZENITH_RATE_PER_RAD * x.sun_zenith_rad - DIRECT_ZENITH_SHIFT);
    (a + b * x.precipitable_water_cm + c * zenith_term + d * x.brightness).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precipitable_water_from_dew_point() {
        // exp(0.07·11 − 0.075) = exp(0.695) = 2.00371: gendaymtx's default
        // dew point of 11 °C gives gendaylit's 2 cm to 0.2 %.
        assert!((precipitable_water_cm(11.0) - math::exp(0.695f64)).abs() < 1e-15);
        assert!((precipitable_water_cm(11.0) - 2.003_71).abs() < 1e-5);
        // T_d = 0: exp(−0.075) = 0.927743.
        assert!((precipitable_water_cm(0.0) - 0.927_743).abs() < 1e-6);
        // Doubling per ln 2 / 0.07 = 9.902 °C.
        let r = precipitable_water_cm(20.0 + math::ln(2f64) / 0.07) / precipitable_water_cm(20.0);
        assert!((r - 2.0).abs() < 1e-12);
    }

    #[test]
    fn efficacies_by_hand() {
        // Bin 4, W = 2, Z = 45°, Δ = 0.2: typed from the table by hand.
        let x = EfficacyInputs {
            bin: 4,
            precipitable_water_cm: 2.0,
            sun_zenith_rad: std::f64::consts::FRAC_PI_4,
            brightness: 0.2,
        };
        let c45 = std::f64::consts::FRAC_1_SQRT_2;
        let ln02 = math::ln(0.2f64);
        let k_g = 92.72 + 0.56 * 2.0 + 8.36 * c45 - 8.31 * ln02;
        let k_d = 102.39 + 5.59 * 2.0 - 13.95 * c45 - 13.90 * ln02;
        let k_b = 110.34
            - 5.84 * 2.0
            - 1.99 * math::exp(5.73 * std::f64::consts::FRAC_PI_4 - 5.0)
            - 4.56 * 0.2;
        assert!((global_efficacy_lm_w(&x) - k_g).abs() < 1e-12);
        assert!((diffuse_efficacy_lm_w(&x) - k_d).abs() < 1e-12);
        assert!((direct_efficacy_lm_w(&x) - k_b).abs() < 1e-12);
        // Rounded: K_g = 113.1258, K_d = 126.0771, K_b = 96.5406 lm/W.
        assert!((k_g - 113.1258).abs() < 1e-4, "{k_g}");
        assert!((k_d - 126.0771).abs() < 1e-4, "{k_d}");
        assert!((k_b - 96.5406).abs() < 1e-4, "{k_b}");
    }

    #[test]
    fn direct_efficacy_is_clamped_at_zero() {
        // Bin 1 at the horizon with much water: 57.20 − 4.55·10 − 2.98·e^(5.73·π/2 − 5)
        // + 117.12·0.01 < 0.
        let x = EfficacyInputs {
            bin: 1,
            precipitable_water_cm: 10.0,
            sun_zenith_rad: std::f64::consts::FRAC_PI_2,
            brightness: 0.01,
        };
        let raw =
            57.20 - 45.5 - 2.98 * math::exp(5.73 * std::f64::consts::FRAC_PI_2 - 5.0) + 1.1712;
        assert!(raw < 0.0);
        assert_eq!(direct_efficacy_lm_w(&x), 0.0);
    }
}
