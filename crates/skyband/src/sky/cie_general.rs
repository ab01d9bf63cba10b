//! The CIE Standard General Sky (ISO 15469:2004 / CIE S 011/E:2003): fifteen
//! relative luminance distributions from overcast to turbid clear, each a
//! product of a *gradation* φ(Z) (how luminance changes from the horizon to
//! the zenith) and an *indicatrix* f(χ) (how it changes with the angular
//! distance χ from the sun), docs/formulas.md §2.2:
//!
//!   φ(Z) = 1 + a exp(b / cos Z),
//!   f(χ) = 1 + c [exp(d χ) − exp(d π/2)] + e cos²χ,
//!   L/Lz = f(χ) φ(Z) / ( f(Zs) φ(0) ).
//!
//! ```toml
//! [sky]
//! model = "cie-general"
//! type = 12                  # 1..=15 (ISO 15469), or 16 = CIE traditional overcast
//! [sun]
//! altitude = 60.0
//! azimuth = 180.0
//! ```
//!
//! The parameters a…e are the table of docs/formulas.md §2.2, identical in three
//! independent sources \[LTB ciesky.m\], \[RCAIMAN csv\], \[DIGRUNE\]; "type 16" is
//! the CIE traditional overcast sky of [`super::cie_overcast`] (CIE 171,
//! \[COLOUR\]), returned as [`SkyModel::CieOvercast`](super::SkyModel::CieOvercast).
//!
//! Horizon: for b < 0 (all types) exp(b / cos Z) → 0 as cos Z → 0⁺, so
//! φ → 1 continuously. We evaluate the formula as written and take that limit,
//! φ = 1, at and below the horizon — no cut-off.
//!
//! This file also holds [`GradationIndicatrix`], the shared form of the CIE
//! clear sky of [`super::cie_clear`] (Kittler's f and φ, which the ISO sky
//! generalises), and the sun-bound evaluation both use.

use crate::math;
use std::f64::consts::FRAC_PI_2;

use glam::DVec3;

use super::quadrature::sun_centred_horizontal_integral;
use super::zenith::ZenithFormula;
use super::SkyError;
use crate::sun::SunPosition;

/// One row of the ISO 15469 table (docs/formulas.md §2.2 \[LTB\], \[RCAIMAN\], \[DIGRUNE\]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsoSkyType {
    /// Type number 1..=15.
    pub number: u8,
    /// Gradation a.
    pub a: f64,
    /// Gradation b.
    pub b: f64,
    /// Indicatrix c.
    pub c: f64,
    /// Indicatrix d.
    pub d: f64,
    /// Indicatrix e.
    pub e: f64,
    /// The standard's description.
    pub description: &'static str,
}

const fn row(
    number: u8,
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    e: f64,
    description: &'static str,
) -> IsoSkyType {
    IsoSkyType {
        number,
        a,
        b,
        c,
        d,
        e,
        description,
    }
}

/// The fifteen ISO 15469 standard skies (docs/formulas.md §2.2; sources \[LTB ciesky.m\],
/// \[RCAIMAN csv\], \[DIGRUNE\]).
#[rustfmt::skip]
pub const ISO_15469_TYPES: [IsoSkyType; 15] = [
    row(1, 4.0, -0.70, 0.0, -1.0, 0.00, "CIE standard overcast, steep gradation, azimuthal uniformity"),
    row(2, 4.0, -0.70, 2.0, -1.5, 0.15, "overcast, steep gradation, slight brightening toward sun"),
    row(3, 1.1, -0.80, 0.0, -1.0, 0.00, "overcast, moderate gradation, azimuthal uniformity"),
    row(4, 1.1, -0.80, 2.0, -1.5, 0.15, "overcast, moderate gradation, slight brightening toward sun"),
    row(5, 0.0, -1.00, 0.0, -1.0, 0.00, "sky of uniform luminance"),
    row(6, 0.0, -1.00, 2.0, -1.5, 0.15, "partly cloudy, no gradation, slight brightening toward sun"),
    row(7, 0.0, -1.00, 5.0, -2.5, 0.30, "partly cloudy, no gradation, brighter circumsolar region"),
    row(8, 0.0, -1.00, 10.0, -3.0, 0.45, "partly cloudy, no gradation, distinct solar corona"),
    row(9, -1.0, -0.55, 2.0, -1.5, 0.15, "partly cloudy, obscured sun"),
    row(10, -1.0, -0.55, 5.0, -2.5, 0.30, "partly cloudy, brighter circumsolar region"),
    row(11, -1.0, -0.55, 10.0, -3.0, 0.45, "white-blue sky, distinct solar corona"),
    row(12, -1.0, -0.32, 10.0, -3.0, 0.45, "CIE standard clear sky, low turbidity"),
    row(13, -1.0, -0.32, 16.0, -3.0, 0.30, "CIE standard clear sky, polluted atmosphere"),
    row(14, -1.0, -0.15, 16.0, -3.0, 0.30, "cloudless turbid sky, broad solar corona"),
    row(15, -1.0, -0.15, 24.0, -2.8, 0.15, "white-blue turbid sky, broad solar corona"),
];

/// The "type 16" of CIE 171:2006 and colour-science: the CIE traditional
/// overcast sky (docs/formulas.md §2.2).
pub const TRADITIONAL_OVERCAST_TYPE: u8 = 16;

/// Horizon levels of the quadrature: cos Z = |b|·4, |b|·2, … down to
/// |b|/40, below which exp(b / cos Z) < e⁻⁴⁰ (see
/// [`sun_centred_horizontal_integral`]).
const HORIZON_LEVEL_TOP: f64 = 4.0;
const HORIZON_LEVEL_BOTTOM: f64 = 1.0 / 40.0;
const HORIZON_LEVEL_RATIO: f64 = 0.5;

/// Kittler's product form L ∝ f(χ) φ(Z):
/// φ(cos Z) = 1 + a exp(b / cos Z), f(χ) = f₀ + c exp(d χ) + e cos²χ.
///
/// ISO 15469 (docs/formulas.md §2.2): f₀ = 1 − c exp(d π/2); CIE 1973 clear sky
/// (docs/formulas.md §2.1): f₀ = 0.91, c = 10, d = −3, e = 0.45, a = −1, b = −0.32.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradationIndicatrix {
    pub a: f64,
    pub b: f64,
    pub f0: f64,
    pub c: f64,
    pub d: f64,
    pub e: f64,
}

impl GradationIndicatrix {
    /// The ISO 15469 form of a table row.
    pub fn iso(t: &IsoSkyType) -> Self {
        GradationIndicatrix {
            a: t.a,
            b: t.b,
            f0: 1.0 - t.c * math::exp(t.d * FRAC_PI_2),
            c: t.c,
            d: t.d,
            e: t.e,
        }
    }

    /// Gradation φ as a function of cos Z; the limit 1 at and below the
    /// horizon (exp(b / cos Z) → 0 for b < 0).
    #[inline]
    pub fn gradation(&self, cos_z: f64) -> f64 {
        if cos_z > 0.0 {
            1.0 + self.a * math::exp(self.b / cos_z)
        } else {
            1.0
        }
    }

    /// Indicatrix f of the angle χ (radians) to the sun, with cos χ given.
    #[inline]
    pub fn indicatrix(&self, chi: f64, cos_chi: f64) -> f64 {
        self.f0 + self.c * math::exp(self.d * chi) + self.e * cos_chi * cos_chi
    }

    /// f(χ) φ(Z), unnormalised.
    #[inline]
    pub fn value(&self, chi: f64, cos_chi: f64, cos_z: f64) -> f64 {
        self.indicatrix(chi, cos_chi) * self.gradation(cos_z)
    }

    /// True when f does not vary with χ (c = e = 0): the distribution does not
    /// depend on the sun (ISO types 1, 3, 5).
    pub fn is_sun_independent(&self) -> bool {
        self.c == 0.0 && self.e == 0.0
    }

    /// True when L/Lz ≡ 1 (ISO type 5).
    pub fn is_uniform(&self) -> bool {
        self.is_sun_independent() && self.a == 0.0
    }

    /// Values of cos Z where the gradation changes quickly near the horizon
    /// (none when a = 0).
    fn horizon_levels(&self) -> Vec<f64> {
        let mut levels = Vec::new();
        if self.a != 0.0 && self.b < 0.0 {
            let scale = self.b.abs();
            let mut u = HORIZON_LEVEL_TOP * scale;
            while u > HORIZON_LEVEL_BOTTOM * scale {
                if u < 1.0 {
                    levels.push(u);
                }
                u *= HORIZON_LEVEL_RATIO;
            }
        }
        levels
    }
}

/// A [`GradationIndicatrix`] bound to a sun and normalised to 1 at the zenith.
#[derive(Clone, Debug, PartialEq)]
pub struct SunRelative {
    shape: GradationIndicatrix,
    sun: SunPosition,
    sun_dir: DVec3,
    /// f(Zs) φ(0), computed through [`Self::unnormalised`] at the zenith so
    /// that L/Lz there is exactly 1.
    zenith_value: f64,
}

impl SunRelative {
    pub fn new(shape: GradationIndicatrix, sun: SunPosition) -> Self {
        let sun_dir = sun.direction();
        let mut s = SunRelative {
            shape,
            sun,
            sun_dir,
            zenith_value: 1.0,
        };
        s.zenith_value = s.unnormalised(DVec3::Z);
        s
    }

    pub fn shape(&self) -> &GradationIndicatrix {
        &self.shape
    }

    pub fn sun(&self) -> SunPosition {
        self.sun
    }

    /// f(χ) φ(Z) for the unit direction `dir`; χ by atan2(|d × s|, d·s),
    /// accurate also next to the sun (acos is not).
    #[inline]
    fn unnormalised(&self, dir: DVec3) -> f64 {
        let cos_chi = dir.dot(self.sun_dir);
        let chi = math::atan2(dir.cross(self.sun_dir).length(), cos_chi);
        self.shape.value(chi, cos_chi, dir.z)
    }

    /// L/Lz for the unit direction `dir`.
    #[inline]
    pub fn relative_luminance(&self, dir: DVec3) -> f64 {
        self.unnormalised(dir) / self.zenith_value
    }

    /// Eh/Lz = ∫ L/Lz cos Z dω over the sky hemisphere, by
    /// [`sun_centred_horizontal_integral`] (the sun must not be below the
    /// horizon; it is clamped to it).
    pub fn horizontal_factor(&self) -> f64 {
        let zs = self.sun.zenith_rad().clamp(0.0, FRAC_PI_2);
        let shape = self.shape;
        let integral =
            sun_centred_horizontal_integral(zs, &shape.horizon_levels(), |chi, cos_z| {
                shape.value(chi, math::cos(chi), cos_z)
            });
        integral / self.zenith_value
    }
}

/// ISO 15469 general sky of one type (1..=15) with its sun.
#[derive(Clone, Debug, PartialEq)]
pub struct CieGeneral {
    sky_type: u8,
    distribution: SunRelative,
}

impl CieGeneral {
    /// Type 1..=15 (16 is handled by [`super::SkyModel::cie_general`]).
    pub(crate) fn new(sky_type: u8, sun: SunPosition) -> Result<Self, SkyError> {
        let row = iso_type(sky_type)?;
        Ok(CieGeneral {
            sky_type,
            distribution: SunRelative::new(GradationIndicatrix::iso(row), sun),
        })
    }

    /// The ISO type number, 1..=15.
    pub fn sky_type(&self) -> u8 {
        self.sky_type
    }

    /// The table row of this type.
    pub fn parameters(&self) -> &'static IsoSkyType {
        &ISO_15469_TYPES[usize::from(self.sky_type) - 1]
    }

    pub fn sun(&self) -> SunPosition {
        self.distribution.sun()
    }

    pub fn relative_luminance(&self, dir: DVec3) -> f64 {
        self.distribution.relative_luminance(dir)
    }

    pub fn horizontal_factor(&self) -> f64 {
        self.distribution.horizontal_factor()
    }

    pub fn depends_on_sun(&self) -> bool {
        !self.distribution.shape().is_sun_independent()
    }

    pub fn is_uniform(&self) -> bool {
        self.distribution.shape().is_uniform()
    }

    /// gensky formula for the default zenith luminance: types 1–5 overcast
    /// (Krochmann–Seidl), 6–10 intermediate, 11–15 clear (see
    /// [`super::zenith`]).
    pub fn zenith_formula(&self) -> ZenithFormula {
        match self.sky_type {
            1..=5 => ZenithFormula::KrochmannSeidl,
            6..=10 => ZenithFormula::GenskyIntermediate,
            _ => ZenithFormula::GenskyClear,
        }
    }
}

/// The table row for `sky_type` ∈ 1..=15.
pub fn iso_type(sky_type: u8) -> Result<&'static IsoSkyType, SkyError> {
    match sky_type {
        1..=15 => Ok(&ISO_15469_TYPES[usize::from(sky_type) - 1]),
        _ => Err(SkyError::UnknownSkyType(sky_type)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sky::{Normalisation, Sky, SkyModel};

    fn dir(zenith_deg: f64, azimuth_deg: f64) -> DVec3 {
        SunPosition::new(90.0 - zenith_deg, azimuth_deg).direction()
    }

    #[test]
    fn table_rows_are_in_order() {
        for (i, t) in ISO_15469_TYPES.iter().enumerate() {
            assert_eq!(usize::from(t.number), i + 1);
        }
    }

    #[test]
    fn colour_science_gradation_vector() {
        // φ(0; a = 4, b = −0.7) = 2.9863412, φ(π/2) = 1 (docs/formulas.md §2.2 [COLOUR]).
        let g = GradationIndicatrix::iso(&ISO_15469_TYPES[0]);
        assert!((g.gradation(1.0) - 2.9863412).abs() < 5e-8);
        assert_eq!(g.gradation(0.0), 1.0);
        // Continuous at the horizon: 1 + 4 e^(−700) rounds to 1.
        assert_eq!(g.gradation(1e-3), 1.0);
        assert_eq!(g.gradation(-0.0), 1.0);
    }

    #[test]
    fn colour_science_distribution_vectors() {
        // L/Lz at Z = 45°, Az = 180°, sun Zs = 30°, Az_s = 0° (docs/formulas.md §2.2 [COLOUR]).
        let sun = SunPosition::new(60.0, 0.0);
        let d = dir(45.0, 180.0);
        for (t, expect) in [
            (1u8, 0.8325846),
            (12, 0.4544524),
            (5, 1.0),
            (15, 0.2869260),
            (16, 0.8047379),
        ] {
            let m = SkyModel::cie_general(t, sun).unwrap();
            let v = m.relative_luminance(d);
            assert!((v - expect).abs() < 5e-8, "type {t}: {v} vs {expect}");
        }
    }

    /// Eh/Lz table of docs/formulas.md §2.3 (numerical integration, 1500×3000 grid,
    /// converged to 1e-5), printed to 4 decimals and kept verbatim (type 5
    /// is π to 4 decimals, hence the allow).
    #[allow(clippy::approx_constant)]
    #[rustfmt::skip]
    const EH_OVER_LZ: [[f64; 7]; 16] = [
        [2.4495, 2.4495, 2.4495, 2.4495, 2.4495, 2.4495, 2.4495],
        [2.6787, 2.6358, 2.5566, 2.3635, 2.0860, 1.7464, 1.4536],
        [2.7700, 2.7700, 2.7700, 2.7700, 2.7700, 2.7700, 2.7700],
        [3.0535, 2.9949, 2.8901, 2.6467, 2.3154, 1.9268, 1.6006],
        [3.1416, 3.1416, 3.1416, 3.1416, 3.1416, 3.1416, 3.1416],
        [3.4865, 3.4109, 3.2778, 2.9775, 2.5842, 2.1385, 1.7730],
        [3.9101, 3.8613, 3.6730, 3.1431, 2.4212, 1.6713, 1.1498],
        [4.4027, 4.3829, 4.1231, 3.3387, 2.3284, 1.4030, 0.8516],
        [4.9211, 4.7849, 4.5528, 4.0587, 3.4593, 2.8266, 2.3333],
        [5.6233, 5.5041, 5.1449, 4.2534, 3.1703, 2.1391, 1.4604],
        [6.4527, 6.3441, 5.8176, 4.4854, 2.9891, 1.7468, 1.0495],
        [7.2294, 7.0519, 6.3941, 4.8485, 3.1906, 1.8505, 1.1091],
        [8.0835, 7.8784, 6.9952, 4.9827, 3.0259, 1.6309, 0.9357],
        [9.1908, 8.8269, 7.7081, 5.3753, 3.2170, 1.7195, 0.9840],
        [10.6262, 9.7809, 8.1160, 5.2711, 3.0159, 1.5926, 0.9206],
        [2.4435, 2.4435, 2.4435, 2.4435, 2.4435, 2.4435, 2.4435],
    ];
    const ALTITUDES_DEG: [f64; 7] = [10.0, 20.0, 30.0, 45.0, 60.0, 75.0, 87.0];

    #[test]
    fn horizontal_illuminance_matches_reference_table() {
        for t in 1..=16u8 {
            for (j, &alt) in ALTITUDES_DEG.iter().enumerate() {
                let sun = SunPosition::new(alt, 123.0);
                let model = SkyModel::cie_general(t, sun).unwrap();
                let sky =
                    Sky::new(model, Normalisation::ZenithLuminance(1000.0), Some(sun)).unwrap();
                let ratio = sky.horizontal_illuminance_lux() / sky.zenith_luminance_cd_m2();
                let expect = EH_OVER_LZ[usize::from(t) - 1][j];
                // Printed to 4 decimals: half a unit of the last digit.
                assert!(
                    (ratio - expect).abs() <= 0.5e-4 + 1e-9,
                    "type {t} at {alt}°: {ratio:.6} vs {expect}"
                );
            }
        }
    }

    #[test]
    fn type_one_is_not_the_traditional_overcast_sky() {
        let sun = SunPosition::new(40.0, 0.0);
        let t1 = SkyModel::cie_general(1, sun).unwrap().horizontal_factor();
        let t16 = SkyModel::cie_general(16, sun).unwrap().horizontal_factor();
        assert!((t1 - 2.4495).abs() < 5e-5 && (t16 - 2.4435).abs() < 5e-5);
    }

    #[test]
    fn bad_type_numbers_are_errors() {
        let sun = SunPosition::new(40.0, 0.0);
        for t in [0u8, 17, 255] {
            let err = SkyModel::cie_general(t, sun).unwrap_err();
            assert_eq!(err, SkyError::UnknownSkyType(t));
            let msg = err.to_string();
            assert!(
                msg.contains(&t.to_string()) && msg.contains("1..=15"),
                "{msg}"
            );
        }
    }

    #[test]
    fn sun_independent_types() {
        let sun = SunPosition::new(40.0, 0.0);
        for t in 1..=15u8 {
            let SkyModel::CieGeneral(g) = SkyModel::cie_general(t, sun).unwrap() else {
                panic!("type {t} is not a CieGeneral");
            };
            assert_eq!(!g.depends_on_sun(), matches!(t, 1 | 3 | 5), "type {t}");
            assert_eq!(g.is_uniform(), t == 5);
            assert_eq!(g.sky_type(), t);
            assert_eq!(g.parameters().number, t);
        }
    }
}
