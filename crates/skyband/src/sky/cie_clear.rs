//! The CIE 1973 clear sky (Kittler 1967; gensky `±s`; the seed paper's eq. 6),
//! in its corrected form (docs/method.md, "Errata of the paper"; docs/formulas.md §2.1 [EPLUS-DF,
//! SKYBR, GENSKY]):
//!
//!   L/Lz = f(χ) φ(Z) / ( f(Zs) φ(0) ),
//!   f(χ) = 0.91 + 10 exp(−3χ) + 0.45 cos²χ,
//!   φ(Z) = 1 − exp(−0.32 / cos Z),   φ(0) = 1 − e^−0.32 = 0.27385,
//!
//! χ the angle between the sky element and the sun, Z its zenith angle,
//! Zs the sun's. (The seed's OCR prints "0.45 cos γ̄" and exp(−0.32 cos θ);
//! both are wrong.)
//!
//! ```toml
//! [sky]
//! model = "cie-clear"
//! [sun]
//! altitude = 45.0
//! azimuth = 180.0
//! ```
//!
//! Horizon: φ → 1 as cos Z → 0⁺. Radiance's skybright.cal switches to φ = 1
//! for cos Z < 0.01 (docs/formulas.md §2.1 \[SKYBR\]); we use the formula itself, whose
//! limit is 1, i.e. the continuous version: the two differ by at most
//! e^(−32) ≈ 1.3·10⁻¹⁴ relative, so nothing is lost in agreement with
//! Radiance and no step is introduced.
//!
//! ISO 15469 type 12 is the same sky with 1 − 10 e^(−3π/2) = 0.91018 in place
//! of 0.91.

use glam::DVec3;

use super::cie_general::{GradationIndicatrix, SunRelative};
use crate::sun::SunPosition;

/// Constant term of the indicatrix, 0.91 (docs/formulas.md §2.1 \[EPLUS-DF, GENSKY\]).
pub const INDICATRIX_CONSTANT: f64 = 0.91;
/// Coefficient of the circumsolar term 10 exp(−3χ) (docs/formulas.md §2.1).
pub const CIRCUMSOLAR_COEFF: f64 = 10.0;
/// Exponent rate of the circumsolar term, −3 per radian (docs/formulas.md §2.1).
pub const CIRCUMSOLAR_RATE: f64 = -3.0;
/// Coefficient of the aureole term 0.45 cos²χ (docs/formulas.md §2.1; docs/method.md, "Errata of the paper").
pub const AUREOLE_COEFF: f64 = 0.45;
/// Gradation exponent: φ(Z) = 1 − exp(−0.32 / cos Z) (docs/formulas.md §2.1; docs/method.md, "Errata of the paper").
pub const GRADATION_EXPONENT: f64 = -0.32;

/// The clear sky's [`GradationIndicatrix`]: a = −1, b = −0.32, f₀ = 0.91,
/// c = 10, d = −3, e = 0.45.
pub const CLEAR_SKY_SHAPE: GradationIndicatrix = GradationIndicatrix {
    a: -1.0,
    b: GRADATION_EXPONENT,
    f0: INDICATRIX_CONSTANT,
    c: CIRCUMSOLAR_COEFF,
    d: CIRCUMSOLAR_RATE,
    e: AUREOLE_COEFF,
};

/// The CIE clear sky for one sun position.
#[derive(Clone, Debug, PartialEq)]
pub struct CieClear {
    distribution: SunRelative,
}

impl CieClear {
    pub(crate) fn new(sun: SunPosition) -> Self {
        CieClear {
            distribution: SunRelative::new(CLEAR_SKY_SHAPE, sun),
        }
    }

    pub fn sun(&self) -> SunPosition {
        self.distribution.sun()
    }

    pub fn relative_luminance(&self, dir: DVec3) -> f64 {
        self.distribution.relative_luminance(dir)
    }

    /// Eh/Lz by the sun-centred quadrature (rel. error ~1e-13).
    pub fn horizontal_factor(&self) -> f64 {
        self.distribution.horizontal_factor()
    }
}

#[cfg(test)]
mod tests {
    use crate::math;
    use std::f64::consts::PI;

    use super::*;
    use crate::sky::{Normalisation, Sky, SkyModel};

    /// The formula of docs/formulas.md §2.1 written out independently of the code above.
    fn clear_formula(z: f64, az: f64, zs: f64, azs: f64) -> f64 {
        let cos_chi =
            math::cos(zs) * math::cos(z) + math::sin(zs) * math::sin(z) * math::cos(az - azs);
        let chi = math::acos(cos_chi.clamp(-1.0, 1.0));
        let f = |x: f64| 0.91 + 10.0 * math::exp(-3.0 * x) + 0.45 * math::cos(x).powi(2);
        let phi = |zz: f64| 1.0 - math::exp(-0.32 / math::cos(zz));
        f(chi) * phi(z) / (f(zs) * (1.0 - math::exp(-0.32f64)))
    }

    #[test]
    fn matches_the_written_out_formula() {
        let sun = SunPosition::new(35.0, 200.0);
        let m = SkyModel::cie_clear(sun);
        for (z, az) in [
            (10.0, 0.0),
            (55.0, 200.0),
            (55.0, 210.0),
            (80.0, 20.0),
            (89.0, 300.0),
            (30.0, 90.0),
        ] {
            let d = SunPosition::new(90.0 - z, az).direction();
            let expect = clear_formula(
                f64::to_radians(z),
                f64::to_radians(az),
                sun.zenith_rad(),
                sun.azimuth_deg.to_radians(),
            );
            let v = m.relative_luminance(d);
            // (55°, 200°) is the sun itself, where χ = acos(1 − ε) is
            // √(2ε) ≈ 2e-8 rad from rounding alone and d ln f/dχ ≈ −2.7:
            // 1e-7 holds that, 1e-9 held only by the rounding's luck.
            assert!(
                (v / expect - 1.0).abs() < 1e-7,
                "Z {z} Az {az}: {v} vs {expect}"
            );
        }
    }

    #[test]
    fn phi_of_zero_is_0_27385() {
        // φ(0) = 1 − e^−0.32 = 0.27385 (docs/formulas.md §2.1).
        assert!((CLEAR_SKY_SHAPE.gradation(1.0) - 0.27385).abs() < 5e-6);
        assert_eq!(CLEAR_SKY_SHAPE.gradation(0.0), 1.0);
    }

    /// Midpoint rule on an (nz × 4nz) grid in (Z, azimuth), Richardson-
    /// extrapolated from nz and 2nz: an independent estimate of ∫L/Lz cos Z dω.
    fn brute_force(m: &SkyModel, nz: usize) -> f64 {
        let midpoint = |nz: usize| {
            let na = 4 * nz;
            let (hz, ha) = (PI / 2.0 / nz as f64, 2.0 * PI / na as f64);
            let mut s = 0.0;
            for i in 0..nz {
                let z = (i as f64 + 0.5) * hz;
                let (sz, cz) = math::sin_cos(z);
                let mut row = 0.0;
                for j in 0..na {
                    let az = (j as f64 + 0.5) * ha;
                    row += m.relative_luminance(DVec3::new(
                        sz * math::sin(az),
                        sz * math::cos(az),
                        cz,
                    ));
                }
                s += row * cz * sz;
            }
            s * hz * ha
        };
        let (coarse, fine) = (midpoint(nz), midpoint(2 * nz));
        (4.0 * fine - coarse) / 3.0
    }

    #[test]
    fn horizontal_illuminance_against_brute_force() {
        for alt in [0.0, 0.5, 5.0, 23.0, 45.0, 70.0, 88.0, 90.0] {
            let sun = SunPosition::new(alt, 147.0);
            let sky = Sky::new(
                SkyModel::cie_clear(sun),
                Normalisation::ZenithLuminance(1.0),
                None,
            )
            .unwrap();
            let reference = brute_force(sky.model(), 200);
            let ours = sky.horizontal_illuminance_lux();
            assert!(
                (ours / reference - 1.0).abs() < 1e-5,
                "αs {alt}: {ours} vs brute force {reference}"
            );
        }
    }

    #[test]
    fn gensky_normsc_check_at_45_degrees() {
        // docs/formulas.md §4.2: gensky's normsc(45°) = 2.766521 approximates
        // ∫ f φ cos Z dω, whose exact value is 2.76549. Hence
        // Eh/Lz = 2.76549 / (f(Zs) φ(0)) with Zs = 45°.
        let sun = SunPosition::new(45.0, 0.0);
        let sky = Sky::new(
            SkyModel::cie_clear(sun),
            Normalisation::ZenithLuminance(1.0),
            None,
        )
        .unwrap();
        let zs = PI / 4.0;
        let f_zs = 0.91 + 10.0 * math::exp(-3.0 * zs) + 0.45 * math::cos(zs).powi(2);
        let phi0 = 1.0 - math::exp(-0.32f64);
        let integral = sky.horizontal_illuminance_lux() * f_zs * phi0;
        assert!(
            (integral - 2.76549).abs() < 5e-6,
            "∫ f φ cos Z dω = {integral}"
        );
        assert!((sky.horizontal_illuminance_lux() - 2.76549 / (f_zs * phi0)).abs() < 1e-5);
    }

    #[test]
    fn gensky_normsc_polynomial_is_within_its_stated_error() {
        // normsc(αs) = Σ cᵢ xⁱ, x = (αs − π/4)/(π/4), approximates ∫ f φ cos Z dω
        // to −0.15 … +0.25 % for αs = 5…87° (docs/formulas.md §4.2 [GENSKY]).
        const NORMSC_CLEAR: [f64; 5] = [2.766521, 0.547665, -0.369832, 0.009237, 0.059229];
        for alt in [5.0, 15.0, 30.0, 45.0, 60.0, 75.0, 87.0] {
            let a = f64::to_radians(alt);
            let x = (a - PI / 4.0) / (PI / 4.0);
            let normsc: f64 = NORMSC_CLEAR.iter().rev().fold(0.0, |acc, c| acc * x + c);
            let sun = SunPosition::new(alt, 0.0);
            let eh = SkyModel::cie_clear(sun).horizontal_factor();
            let zs = sun.zenith_rad();
            let f_zs = 0.91 + 10.0 * math::exp(-3.0 * zs) + 0.45 * math::cos(zs).powi(2);
            let integral = eh * f_zs * (1.0 - math::exp(-0.32f64));
            let rel = normsc / integral - 1.0;
            assert!(
                (-0.0016..=0.0026).contains(&rel),
                "αs {alt}: normsc off by {rel}"
            );
        }
    }

    #[test]
    fn close_to_iso_type_12() {
        // Type 12 differs only in 0.91018 vs 0.91 (docs/formulas.md §2.1).
        let sun = SunPosition::new(45.0, 0.0);
        let clear = SkyModel::cie_clear(sun).horizontal_factor();
        let t12 = SkyModel::cie_general(12, sun).unwrap().horizontal_factor();
        assert!((clear / t12 - 1.0).abs() < 1e-3);
    }
}
