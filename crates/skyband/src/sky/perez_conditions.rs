//! The sky condition of the Perez models: from the direct normal and diffuse
//! horizontal irradiance (or illuminance), the sun and the day of the year to
//! the sky clearness ε, the sky brightness Δ, their bin, and the diffuse and
//! direct illuminance by the efficacy model (docs/annual.md, "The Perez sky").
//!
//! * Relative optical air mass (Kasten 1966):
//!   m = 1 / (cos Z + 0.15 (93.885 − Z°)^−1.253).
//! * Eccentricity correction (Spencer 1971), Γ = 2π (J − 1)/365:
//!   E₀ = 1.00011 + 0.034221 cos Γ + 0.00128 sin Γ + 0.000719 cos 2Γ + 0.000077 sin 2Γ.
//! * Clearness (Perez 1990): ε = ((D + I)/D + κ Z³) / (1 + κ Z³), κ = 1.041,
//!   Z in radians, D diffuse horizontal, I direct normal irradiance.
//! * Brightness (Perez 1990): Δ = D m / (I₀ E₀), I₀ = 1367 W/m².
//!
//! Limits, each as Radiance applies it (docs/annual.md lists them):
//! * the model's solar zenith is kept in [3°, 90°]: a sun below the horizon
//!   is taken at it, one above 87° at 87° (gendaymtx `ComputeSky`; gendaylit
//!   caps the altitude at 87° too). Only the model's parameters use this
//!   angle; the luminance distribution is centred on the real sun
//!   ([`super::perez`]);
//! * ε ≤ 11.9 (gendaymtx); ε only selects the bin, so any ε ≥ 6.2 is bin 8;
//! * Δ ∈ [0.01, 0.6]: the lower limit is gendaymtx's, the upper the end of
//!   gendaylit's valid range (it rejects larger values; here they are
//!   clamped);
//! * from illuminance (gendaymtx `CalcSkyParamFromIllum`, the scheme of
//!   gendaylit `illu_to_irra_index`): start from I = Iv·1367/127 500,
//!   D = Dv·1367/127 500 (the solar constant in both units), then at most 5
//!   times D = Dv/K_diffuse, I = Iv/K_direct with ε, Δ and the bin
//!   recomputed, until both change by no more than 10 W/m².

use crate::math;
use std::f64::consts::PI;

use super::perez_efficacy::{
    diffuse_efficacy_lm_w, direct_efficacy_lm_w, precipitable_water_cm, EfficacyInputs,
    DEFAULT_PRECIPITABLE_WATER_CM,
};
use super::perez_tables::CLEARNESS_BIN_LOWER;
use super::SkyError;
use crate::sun::SunPosition;

/// Solar constant I₀, W/m² (Perez 1990; gendaylit `solar_constant_e`).
pub const SOLAR_CONSTANT_W_M2: f64 = 1367.0;
/// Photometric solar constant, lux (gendaylit `solar_constant_l` = 127.5 klx).
pub const SOLAR_CONSTANT_LUX: f64 = 127_500.0;
/// κ of the clearness, for Z in radians (Perez 1990).
pub const CLEARNESS_ZENITH_WEIGHT: f64 = 1.041;
/// Smallest model solar zenith, degrees (gendaymtx: altitude ≥ 87° → 87°).
pub const MIN_MODEL_SUN_ZENITH_DEG: f64 = 3.0;
/// Largest model solar zenith, degrees (gendaymtx: a sun below the horizon
/// is taken at it).
pub const MAX_MODEL_SUN_ZENITH_DEG: f64 = 90.0;
/// Largest clearness (gendaymtx, irradiance input).
pub const MAX_CLEARNESS: f64 = 11.9;
/// Smallest sky brightness (gendaymtx and gendaylit `skybriginf`).
pub const MIN_BRIGHTNESS: f64 = 0.01;
/// Largest sky brightness (gendaylit `skybrigsup`).
pub const MAX_BRIGHTNESS: f64 = 0.6;
/// Kasten (1966) air mass: m = 1/(cos Z + A (B − Z°)^−C).
const KASTEN_A: f64 = 0.15;
const KASTEN_B_DEG: f64 = 93.885;
const KASTEN_C: f64 = 1.253;
/// Spencer (1971) eccentricity series: E₀ = c0 + c1 cos Γ + s1 sin Γ + c2 cos 2Γ + s2 sin 2Γ.
const SPENCER: [f64; 5] = [1.00011, 0.034221, 0.00128, 0.000719, 0.000077];
/// Days per year of the day angle Γ = 2π(J − 1)/365 (Spencer 1971).
const DAYS_PER_YEAR: f64 = 365.0;
/// Days of the year accepted (1 January … 31 December of a leap year).
pub const DAY_OF_YEAR_RANGE: std::ops::RangeInclusive<u16> = 1..=366;
/// Dew points accepted, °C (the valid range of a weather file's dew point,
/// EnergyPlus EPW data dictionary).
pub const DEW_POINT_RANGE_C: (f64, f64) = (-70.0, 70.0);
/// From illuminance: at most this many efficacy updates (gendaymtx,
/// gendaylit).
pub const ILLUMINANCE_ITERATIONS: usize = 5;
/// … stopping when D and I both change by no more than this, W/m².
pub const ILLUMINANCE_TOLERANCE_W_M2: f64 = 10.0;
/// The value gendaymtx starts its convergence test from, W/m².
const ILLUMINANCE_TEST_START_W_M2: f64 = 0.1;

/// What drives a Perez sky: irradiance (as in a weather file) or
/// illuminance, direct normal and diffuse horizontal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PerezInput {
    /// W/m² (gendaylit `-W`).
    Irradiance {
        direct_normal_w_m2: f64,
        diffuse_horizontal_w_m2: f64,
    },
    /// lux (gendaylit `-L`).
    Illuminance {
        direct_normal_lux: f64,
        diffuse_horizontal_lux: f64,
    },
}

/// The sky condition: inputs, derived indices and the illuminances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerezConditions {
    /// The model's solar zenith, radians, in [3°, 90°].
    pub sun_zenith_rad: f64,
    pub day_of_year: u16,
    /// E₀ of the day.
    pub eccentricity: f64,
    /// Kasten's m at the model zenith.
    pub air_mass: f64,
    /// W, cm.
    pub precipitable_water_cm: f64,
    pub direct_normal_w_m2: f64,
    pub diffuse_horizontal_w_m2: f64,
    /// ε after the limit.
    pub clearness: f64,
    /// Δ after the limits (before the bin-2–5 floor of the distribution).
    pub brightness: f64,
    /// 1..=8.
    pub bin: usize,
    pub diffuse_efficacy_lm_w: f64,
    pub direct_efficacy_lm_w: f64,
    /// The sky's diffuse horizontal illuminance, lux: D·K_diffuse, or the
    /// input itself.
    pub diffuse_horizontal_lux: f64,
    /// The sun's direct normal illuminance, lux: I·K_direct, or the input.
    pub direct_normal_lux: f64,
}

/// Relative optical air mass at zenith angle `z_rad` (Kasten 1966).
pub fn air_mass(z_rad: f64) -> f64 {
    1.0 / (math::cos(z_rad) + KASTEN_A * math::powf(KASTEN_B_DEG - z_rad.to_degrees(), -KASTEN_C))
}

/// E₀ = (R₀/R)² on day `day_of_year` (Spencer 1971).
pub fn eccentricity(day_of_year: u16) -> f64 {
    let g = 2.0 * PI * (f64::from(day_of_year) - 1.0) / DAYS_PER_YEAR;
    let [c0, c1, s1, c2, s2] = SPENCER;
    c0 + c1 * math::cos(g) + s1 * math::sin(g) + c2 * math::cos(2.0 * g) + s2 * math::sin(2.0 * g)
}

/// ε from D, I (W/m²) and Z (radians), before limits (Perez 1990).
pub fn clearness(diffuse_w_m2: f64, direct_w_m2: f64, z_rad: f64) -> f64 {
    let kz3 = CLEARNESS_ZENITH_WEIGHT * z_rad.powi(3);
    ((diffuse_w_m2 + direct_w_m2) / diffuse_w_m2 + kz3) / (1.0 + kz3)
}

/// Δ = D m / (I₀ E₀), before limits (Perez 1990).
pub fn brightness(diffuse_w_m2: f64, air_mass: f64, eccentricity: f64) -> f64 {
    diffuse_w_m2 * air_mass / (SOLAR_CONSTANT_W_M2 * eccentricity)
}

/// The clearness bin 1..=8 of ε (values below 1 are bin 1).
pub fn clearness_bin(clearness: f64) -> usize {
    CLEARNESS_BIN_LOWER
        .iter()
        .rposition(|&lo| clearness >= lo)
        .map_or(1, |i| i + 1)
}

/// The model's solar zenith for a sun at `altitude_deg`: in [3°, 90°].
pub fn model_sun_zenith_rad(altitude_deg: f64) -> f64 {
    (90.0 - altitude_deg)
        .clamp(MIN_MODEL_SUN_ZENITH_DEG, MAX_MODEL_SUN_ZENITH_DEG)
        .to_radians()
}

fn out_of_range(what: &'static str, value: f64, expected: &'static str) -> SkyError {
    SkyError::PerezInput {
        what,
        value,
        expected,
    }
}

impl PerezConditions {
    /// The condition for `sun`, `day_of_year` (1..=366), the input and an
    /// optional dew point (°C; W = 2 cm without).
    ///
    /// Errors ([`SkyError::PerezInput`]): a day outside 1..=366; a diffuse
    /// value not positive and finite (a dark hour has no Perez sky); a direct
    /// value negative, non-finite or above the extraterrestrial value
    /// (solar constant × E₀); a dew point outside −70…70 °C.
    pub fn new(
        sun: SunPosition,
        day_of_year: u16,
        input: PerezInput,
        dew_point_c: Option<f64>,
    ) -> Result<Self, SkyError> {
        if !DAY_OF_YEAR_RANGE.contains(&day_of_year) {
            return Err(out_of_range(
                "day of year",
                f64::from(day_of_year),
                "1..=366",
            ));
        }
        let precipitable_water_cm = match dew_point_c {
            None => DEFAULT_PRECIPITABLE_WATER_CM,
            Some(t) if t.is_finite() && t >= DEW_POINT_RANGE_C.0 && t <= DEW_POINT_RANGE_C.1 => {
                precipitable_water_cm(t)
            }
            Some(t) => return Err(out_of_range("dew point (°C)", t, "-70..=70 °C")),
        };
        let z = model_sun_zenith_rad(sun.altitude_deg);
        let e0 = eccentricity(day_of_year);
        let m = air_mass(z);
        let mut c = PerezConditions {
            sun_zenith_rad: z,
            day_of_year,
            eccentricity: e0,
            air_mass: m,
            precipitable_water_cm,
            direct_normal_w_m2: 0.0,
            diffuse_horizontal_w_m2: 0.0,
            clearness: 1.0,
            brightness: MIN_BRIGHTNESS,
            bin: 1,
            diffuse_efficacy_lm_w: 0.0,
            direct_efficacy_lm_w: 0.0,
            diffuse_horizontal_lux: 0.0,
            direct_normal_lux: 0.0,
        };
        match input {
            PerezInput::Irradiance {
                direct_normal_w_m2,
                diffuse_horizontal_w_m2,
            } => {
                check_levels(
                    direct_normal_w_m2,
                    diffuse_horizontal_w_m2,
                    SOLAR_CONSTANT_W_M2 * e0,
                    (
                        "direct normal irradiance (W/m²)",
                        "diffuse horizontal irradiance (W/m²)",
                    ),
                    "0 ≤ value ≤ the extraterrestrial 1367·E₀ W/m²",
                )?;
                c.set_irradiance(direct_normal_w_m2, diffuse_horizontal_w_m2);
                c.diffuse_horizontal_lux = diffuse_horizontal_w_m2 * c.diffuse_efficacy_lm_w;
                c.direct_normal_lux = direct_normal_w_m2 * c.direct_efficacy_lm_w;
            }
            PerezInput::Illuminance {
                direct_normal_lux,
                diffuse_horizontal_lux,
            } => {
                check_levels(
                    direct_normal_lux,
                    diffuse_horizontal_lux,
                    SOLAR_CONSTANT_LUX * e0,
                    (
                        "direct normal illuminance (lux)",
                        "diffuse horizontal illuminance (lux)",
                    ),
                    "0 ≤ value ≤ the extraterrestrial 127 500·E₀ lux",
                )?;
                c.iterate_from_illuminance(direct_normal_lux, diffuse_horizontal_lux);
                c.diffuse_horizontal_lux = diffuse_horizontal_lux;
                c.direct_normal_lux = direct_normal_lux;
            }
        }
        Ok(c)
    }

    /// Sets D, I and everything that follows from them (ε, Δ, bin, K).
    fn set_irradiance(&mut self, direct_w_m2: f64, diffuse_w_m2: f64) {
        self.direct_normal_w_m2 = direct_w_m2;
        self.diffuse_horizontal_w_m2 = diffuse_w_m2;
        self.clearness =
            clearness(diffuse_w_m2, direct_w_m2, self.sun_zenith_rad).min(MAX_CLEARNESS);
        self.brightness = brightness(diffuse_w_m2, self.air_mass, self.eccentricity)
            .clamp(MIN_BRIGHTNESS, MAX_BRIGHTNESS);
        self.bin = clearness_bin(self.clearness);
        let x = self.efficacy_inputs();
        self.diffuse_efficacy_lm_w = diffuse_efficacy_lm_w(&x);
        self.direct_efficacy_lm_w = direct_efficacy_lm_w(&x);
    }

    /// gendaymtx's illuminance-to-irradiance iteration (module docs).
    fn iterate_from_illuminance(&mut self, direct_lux: f64, diffuse_lux: f64) {
        let to_w = SOLAR_CONSTANT_W_M2 / SOLAR_CONSTANT_LUX;
        self.set_irradiance(direct_lux * to_w, diffuse_lux * to_w);
        let (mut test_d, mut test_i) = (ILLUMINANCE_TEST_START_W_M2, ILLUMINANCE_TEST_START_W_M2);
        for _ in 0..ILLUMINANCE_ITERATIONS {
            let (d, i) = (self.diffuse_horizontal_w_m2, self.direct_normal_w_m2);
            if (d - test_d).abs() <= ILLUMINANCE_TOLERANCE_W_M2
                && (i - test_i).abs() <= ILLUMINANCE_TOLERANCE_W_M2
            {
                break;
            }
            (test_d, test_i) = (d, i);
            let new_d = diffuse_lux / self.diffuse_efficacy_lm_w;
            // K_direct = 0 (possible only at extreme inputs): keep I.
            let new_i = if self.direct_efficacy_lm_w > 0.0 {
                direct_lux / self.direct_efficacy_lm_w
            } else {
                i
            };
            self.set_irradiance(new_i, new_d);
        }
    }

    /// The efficacy model's inputs for this condition.
    pub fn efficacy_inputs(&self) -> EfficacyInputs {
        EfficacyInputs {
            bin: self.bin,
            precipitable_water_cm: self.precipitable_water_cm,
            sun_zenith_rad: self.sun_zenith_rad,
            brightness: self.brightness,
        }
    }
}

fn check_levels(
    direct: f64,
    diffuse: f64,
    direct_max: f64,
    (direct_what, diffuse_what): (&'static str, &'static str),
    direct_expected: &'static str,
) -> Result<(), SkyError> {
    if !(diffuse.is_finite() && diffuse > 0.0) {
        return Err(out_of_range(
            diffuse_what,
            diffuse,
            "> 0 (a dark hour has no Perez sky)",
        ));
    }
    if !(direct.is_finite() && (0.0..=direct_max).contains(&direct)) {
        return Err(out_of_range(direct_what, direct, direct_expected));
    }
    Ok(())
}
