//! Default zenith luminance from the solar altitude, as Radiance's `gensky`
//! computes it (docs/formulas.md §4.1, source \[GENSKY\] = `src/gen/gensky.c`,
//! RCS 2.30). Used by [`Normalisation::SolarAltitude`](super::Normalisation):
//!
//! ```toml
//! [sky]
//! model = "cie-clear"      # no zenith_luminance / horizontal_illuminance given:
//! [sun]                    # the level follows from the sun's altitude
//! altitude = 45.0
//! azimuth = 180.0
//! ```
//!
//! | formula | used for | Lz |
//! |---|---|---|
//! | Krochmann–Seidl | uniform, CIE overcast, ISO types 1–5 and 16 | 123 + 8600 sin αs cd/m² |
//! | gensky clear | CIE clear, ISO types 11–15 | ((1.376 T − 1.81) tan αs + 0.38) kcd/m², T = 2.45, ≥ 0 |
//! | gensky intermediate | ISO types 6–10 | mean of the two above |
//!
//! Choices (documented here because the sources do not fix them):
//! * ISO 15469 gives no zenith-luminance formula per type (docs/formulas.md §4.1). Types
//!   1–5 are overcast or uniform skies, 11–15 clear skies, 6–10 partly cloudy
//!   ones; they take gensky's overcast, clear and intermediate (`-c`, `+s`,
//!   `+i`) formulas respectively.
//! * gensky reduces the solar altitude to 87° for every non-overcast sky
//!   ("sun too close to zenith"), before computing both terms of the clear
//!   and intermediate formulas; so do we (otherwise tan αs → ∞). The
//!   overcast/uniform formula uses the true altitude, as in gensky.
//! * gensky's values are kcd/m²; it then divides by SKYEFFICACY = 203 lm/W to
//!   print W/sr/m² (docs/formulas.md §4.4, \[COLORH\]). We return cd/m² and do not apply that
//!   conversion.

use crate::math;

/// Krochmann–Seidl overcast zenith luminance, constant term: 0.123 kcd/m²
/// (docs/formulas.md §4.1 \[GENSKY\]).
pub const KROCHMANN_SEIDL_OFFSET_CD_M2: f64 = 123.0;
/// Krochmann–Seidl overcast zenith luminance, coefficient of sin αs:
/// 8.6 kcd/m² (docs/formulas.md §4.1 \[GENSKY\]).
pub const KROCHMANN_SEIDL_SLOPE_CD_M2: f64 = 8600.0;
/// gensky's default atmospheric turbidity T (docs/formulas.md §4.1 \[GENSKY\]).
pub const GENSKY_DEFAULT_TURBIDITY: f64 = 2.45;
/// Clear-sky zenith luminance: coefficient of T in (1.376 T − 1.81) tan αs,
/// kcd/m² (docs/formulas.md §4.1 \[GENSKY\]).
pub const GENSKY_CLEAR_TURBIDITY_COEFF: f64 = 1.376;
/// Clear-sky zenith luminance: the −1.81 of (1.376 T − 1.81), kcd/m²
/// (docs/formulas.md §4.1 \[GENSKY\]).
pub const GENSKY_CLEAR_TURBIDITY_OFFSET: f64 = 1.81;
/// Clear-sky zenith luminance: constant term 0.38 kcd/m² (docs/formulas.md §4.1 \[GENSKY\]).
pub const GENSKY_CLEAR_CONSTANT_KCD_M2: f64 = 0.38;
/// gensky caps the solar altitude of non-overcast skies at 87° (docs/formulas.md §4.1
/// \[GENSKY\]).
pub const GENSKY_MAX_CLEAR_SUN_ALTITUDE_DEG: f64 = 87.0;
/// cd/m² per kcd/m².
const CD_PER_KCD: f64 = 1000.0;

/// Which of gensky's zenith-luminance formulas a sky takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZenithFormula {
    /// Lz = 123 + 8600 sin αs cd/m² (gensky `-c`, `-u`).
    KrochmannSeidl,
    /// Lz = ((1.376 T − 1.81) tan αs + 0.38) kcd/m², T = 2.45, clamped ≥ 0
    /// (gensky `±s`).
    GenskyClear,
    /// Mean of the two (gensky `±i`).
    GenskyIntermediate,
}

impl ZenithFormula {
    /// The default zenith luminance in cd/m² for a sun at `solar_altitude_deg`.
    /// The caller rejects a sun below the horizon; the result can be 0 only
    /// there (clear formula clamped).
    pub fn zenith_luminance_cd_m2(self, solar_altitude_deg: f64) -> f64 {
        match self {
            ZenithFormula::KrochmannSeidl => krochmann_seidl_cd_m2(solar_altitude_deg),
            ZenithFormula::GenskyClear => gensky_clear_cd_m2(solar_altitude_deg),
            ZenithFormula::GenskyIntermediate => gensky_intermediate_cd_m2(solar_altitude_deg),
        }
    }
}

/// Krochmann–Seidl: Lz = 123 + 8600 sin αs cd/m² (docs/formulas.md §4.1 \[GENSKY\]).
pub fn krochmann_seidl_cd_m2(solar_altitude_deg: f64) -> f64 {
    KROCHMANN_SEIDL_OFFSET_CD_M2
        + KROCHMANN_SEIDL_SLOPE_CD_M2 * math::sin(solar_altitude_deg.to_radians())
}

/// gensky clear sky: Lz = ((1.376 T − 1.81) tan αs + 0.38) kcd/m² with
/// T = 2.45, αs capped at 87°, clamped at ≥ 0 (docs/formulas.md §4.1 \[GENSKY\]).
pub fn gensky_clear_cd_m2(solar_altitude_deg: f64) -> f64 {
    let alt = solar_altitude_deg
        .min(GENSKY_MAX_CLEAR_SUN_ALTITUDE_DEG)
        .to_radians();
    let kcd = (GENSKY_CLEAR_TURBIDITY_COEFF * GENSKY_DEFAULT_TURBIDITY
        - GENSKY_CLEAR_TURBIDITY_OFFSET)
        * math::tan(alt)
        + GENSKY_CLEAR_CONSTANT_KCD_M2;
    (kcd * CD_PER_KCD).max(0.0)
}

/// gensky intermediate sky: the mean of the clear and the Krochmann–Seidl
/// formulas, both at the altitude capped at 87°, clamped at ≥ 0 (docs/formulas.md §4.1
/// \[GENSKY\]: `zenithbr = (zenithbr + 8.6*sundir[2] + .123)/2.0`).
pub fn gensky_intermediate_cd_m2(solar_altitude_deg: f64) -> f64 {
    let capped = solar_altitude_deg.min(GENSKY_MAX_CLEAR_SUN_ALTITUDE_DEG);
    let alt = capped.to_radians();
    let clear_kcd = (GENSKY_CLEAR_TURBIDITY_COEFF * GENSKY_DEFAULT_TURBIDITY
        - GENSKY_CLEAR_TURBIDITY_OFFSET)
        * math::tan(alt)
        + GENSKY_CLEAR_CONSTANT_KCD_M2;
    (0.5 * (clear_kcd * CD_PER_KCD + krochmann_seidl_cd_m2(capped))).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Radiance converts kcd/m² to W/sr/m² with SKYEFFICACY = 203 lm/W
    /// (docs/formulas.md §4.4 \[COLORH\]); the gensky vectors of docs/formulas.md §4.4 are in W/sr/m².
    const SKYEFFICACY_LM_PER_W: f64 = 203.0;

    #[test]
    fn gensky_test_vectors() {
        // `gensky -ang 60 0 -c`: zenith 37.2947 W/sr/m² (docs/formulas.md §4.4).
        let lz = krochmann_seidl_cd_m2(60.0);
        assert!((lz - (123.0 + 8600.0 * math::sin(60f64.to_radians()))).abs() < 1e-9);
        assert!((lz / SKYEFFICACY_LM_PER_W - 37.2947).abs() < 5e-5);
        // `gensky -ang 45 0 +s` (T = 2.45): zenith 9.5626 W/sr/m².
        let lz = gensky_clear_cd_m2(45.0);
        assert!((lz - 1000.0 * (1.376 * 2.45 - 1.81 + 0.38)).abs() < 1e-9);
        assert!((lz / SKYEFFICACY_LM_PER_W - 9.5626).abs() < 5e-5);
        // `gensky -ang 30 0 -i`: zenith 14.0501 W/sr/m².
        let lz = gensky_intermediate_cd_m2(30.0);
        assert!(
            (lz / SKYEFFICACY_LM_PER_W - 14.0501).abs() < 1e-4,
            "{}",
            lz / SKYEFFICACY_LM_PER_W
        );
    }

    #[test]
    fn clear_formula_is_capped_at_87_degrees_and_clamped() {
        assert_eq!(gensky_clear_cd_m2(90.0), gensky_clear_cd_m2(87.0));
        assert!(gensky_clear_cd_m2(90.0).is_finite());
        assert_eq!(gensky_clear_cd_m2(-30.0), 0.0);
        assert_eq!(
            gensky_intermediate_cd_m2(89.0),
            gensky_intermediate_cd_m2(87.0)
        );
        // The overcast formula is not capped.
        assert!(krochmann_seidl_cd_m2(90.0) > krochmann_seidl_cd_m2(87.0));
    }
}
