//! The Perez all-weather sky (Perez, Seals and Michalsky 1993, Solar Energy
//! 50(3), 235–245; docs/annual.md, "The Perez sky"):
//!
//!   lv(ζ, γ) = [1 + a exp(b / cos ζ)] · [1 + c exp(d γ) + e cos²γ],
//!   L/Lz = lv(ζ, γ) / lv(0, Zs),
//!
//! ζ the zenith angle of the sky element, γ its angle to the sun, Zs the
//! sun's zenith angle. The parameters a…e follow from the sky condition
//! ([`super::perez_conditions`]: clearness bin, brightness Δ, model zenith
//! Z) by p = p1 + p2 Z + Δ (p3 + p4 Z) with the coefficients of
//! [`super::perez_tables`], except in bin 1:
//! c = exp[(Δ (c1 + c2 Z))^c3] − c4 and d = −exp[Δ (d1 + d2 Z)] + d3 + Δ d4.
//! The diffuse horizontal illuminance Dv and the sun's direct normal
//! illuminance come from the efficacy model ([`super::perez_efficacy`]);
//! [`Perez::sky`] scales the distribution so that the unobstructed sky gives
//! exactly Dv.
//!
//! ```toml
//! [sky]
//! model = "perez"
//! direct_normal_irradiance = 650.0      # W/m² (or direct_normal_illuminance, lux)
//! diffuse_horizontal_irradiance = 120.0 # W/m² (or diffuse_horizontal_illuminance, lux)
//! dew_point = 11.0                      # °C, optional (precipitable water; else 2 cm)
//! day_of_year = 172                     # with [sun] altitude/azimuth
//! [sun]
//! altitude = 55.0
//! azimuth = 200.0
//! ```
//!
//! Limits beyond those of the sky condition (docs/annual.md lists them all):
//! * Δ is raised to 0.2 in bins 2–5 (1.065 < ε < 2.8) for the distribution's
//!   parameters only (Perez's note, applied by gendaylit and gendaymtx);
//! * in the gradation cos ζ is taken as at least 0.01, as Radiance's
//!   perezlum.cal does (for b ≥ 0, which the table allows in bin 8 at large
//!   Δ, exp(b / cos ζ) would otherwise grow without bound at the horizon);
//! * a negative lv is taken as 0 (gendaymtx);
//! * a sun below the horizon (twilight with diffuse light) is taken on the
//!   horizon at its azimuth; a sun above 87° keeps its position (the 87°
//!   limit applies to the parameters' Z only; gendaymtx and gendaylit also
//!   move the circumsolar peak, we do not, so that it stays on the direct
//!   sun).
//!
//! Unlike gendaylit's perezlum.cal, there is no blend towards the ground
//! near the horizon: the sky is the model itself.

use crate::math;
use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec3;

use super::perez_conditions::{PerezConditions, PerezInput};
use super::perez_tables::{ParameterCoefficients, LUMINANCE_COEFFICIENTS};
use super::quadrature::sun_centred_horizontal_integral;
use super::{validate_sun, Normalisation, Sky, SkyError, SkyModel};
use crate::sun::{Sun, SunPosition};

/// In bins 2–5 (ε in this open interval) the distribution uses Δ ≥
/// [`OVERCAST_BRIGHTNESS_FLOOR`] (gendaylit, gendaymtx: "correction de modèle
/// de Perez").
pub const BRIGHTNESS_FLOOR_CLEARNESS: (f64, f64) = (1.065, 2.8);
/// See [`BRIGHTNESS_FLOOR_CLEARNESS`].
pub const OVERCAST_BRIGHTNESS_FLOOR: f64 = 0.2;
/// Smallest cos ζ in the gradation term (Radiance perezlum.cal).
pub const GRADATION_MIN_COS_ZENITH: f64 = 0.01;
/// Where the fitted model is not positive at the zenith (it happens: bin 4
/// at Δ near 0.6 and bin 6 at small Δ, both with a high sun, give a negative
/// indicatrix or gradation there), L/Lz is taken relative to this fraction
/// of the sky's mean lv instead of the zenith value, so that the sky keeps
/// its level; see [`Perez::reference_value`].
pub const REFERENCE_FLOOR_OF_MEAN: f64 = 1e-3;
/// A model whose ∫ lv cos ζ dω is at most this is nowhere (or almost
/// nowhere) positive — bin 6 at Δ near 0.01 with a high sun — and is
/// replaced by the uniform sky, as gendaymtx does ("check for zero sky —
/// make uniform in that case", its threshold FTINY = 1e-7).
pub const DARK_MODEL_INTEGRAL: f64 = 1e-7;
/// Horizon levels of the quadrature: cos ζ = |b|·4, |b|·2, … down to |b|/40
/// (as for the CIE gradation, [`super::cie_general`]).
const HORIZON_LEVEL_TOP: f64 = 4.0;
const HORIZON_LEVEL_BOTTOM: f64 = 1.0 / 40.0;
const HORIZON_LEVEL_RATIO: f64 = 0.5;

/// The five parameters of the luminance function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerezParameters {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub d: f64,
    pub e: f64,
}

impl PerezParameters {
    /// The parameters of `bin` (1..=8) at model zenith `z_rad` and
    /// brightness `brightness`, as the formulas give them (no limits).
    pub fn for_bin(bin: usize, z_rad: f64, brightness: f64) -> Self {
        let k = &LUMINANCE_COEFFICIENTS[bin.clamp(1, 8) - 1];
        let linear =
            |p: &ParameterCoefficients| p[0] + p[1] * z_rad + brightness * (p[2] + p[3] * z_rad);
        let (c, d) = if bin <= 1 {
            let [c1, c2, c3, c4] = k[2];
            let [d1, d2, d3, d4] = k[3];
            (
                math::exp(math::powf(brightness * (c1 + c2 * z_rad), c3)) - c4,
                -math::exp(brightness * (d1 + d2 * z_rad)) + d3 + brightness * d4,
            )
        } else {
            (linear(&k[2]), linear(&k[3]))
        };
        PerezParameters {
            a: linear(&k[0]),
            b: linear(&k[1]),
            c,
            d,
            e: linear(&k[4]),
        }
    }

    /// The parameters of a sky condition, with the brightness floor of bins
    /// 2–5 ([`OVERCAST_BRIGHTNESS_FLOOR`]).
    pub fn from_conditions(c: &PerezConditions) -> Self {
        let (lo, hi) = BRIGHTNESS_FLOOR_CLEARNESS;
        let brightness = if c.clearness > lo && c.clearness < hi {
            c.brightness.max(OVERCAST_BRIGHTNESS_FLOOR)
        } else {
            c.brightness
        };
        Self::for_bin(c.bin, c.sun_zenith_rad, brightness)
    }

    /// Gradation 1 + a exp(b / cos ζ), cos ζ ≥ [`GRADATION_MIN_COS_ZENITH`].
    #[inline]
    pub fn gradation(&self, cos_zeta: f64) -> f64 {
        1.0 + self.a * math::exp(self.b / cos_zeta.max(GRADATION_MIN_COS_ZENITH))
    }

    /// Indicatrix 1 + c exp(d γ) + e cos²γ for the angle γ (radians) to the
    /// sun, cos γ given.
    #[inline]
    pub fn indicatrix(&self, gamma: f64, cos_gamma: f64) -> f64 {
        1.0 + self.c * math::exp(self.d * gamma) + self.e * cos_gamma * cos_gamma
    }

    /// lv = gradation · indicatrix, never negative.
    #[inline]
    pub fn lv(&self, cos_zeta: f64, gamma: f64, cos_gamma: f64) -> f64 {
        (self.gradation(cos_zeta) * self.indicatrix(gamma, cos_gamma)).max(0.0)
    }

    /// Values of cos ζ where the gradation changes quickly near the horizon,
    /// and its floor.
    fn horizon_levels(&self) -> Vec<f64> {
        let mut levels = vec![GRADATION_MIN_COS_ZENITH];
        let scale = self.b.abs();
        let mut u = HORIZON_LEVEL_TOP * scale;
        while u > (HORIZON_LEVEL_BOTTOM * scale).max(GRADATION_MIN_COS_ZENITH) {
            if u < 1.0 {
                levels.push(u);
            }
            u *= HORIZON_LEVEL_RATIO;
        }
        levels
    }
}

/// A Perez all-weather sky: its condition, parameters and sun.
#[derive(Clone, Debug, PartialEq)]
pub struct Perez {
    /// The sun as given.
    given_sun: SunPosition,
    /// The distribution's sun: the given one, or its horizon point at night.
    sun: SunPosition,
    sun_dir: DVec3,
    conditions: PerezConditions,
    parameters: PerezParameters,
    /// lv at the zenith, or [`REFERENCE_FLOOR_OF_MEAN`] of the mean lv if
    /// that is larger.
    reference_value: f64,
    /// ∫ (L/Lz) cos ζ dω over the sky hemisphere.
    horizontal_factor: f64,
    /// The model is dark everywhere: the distribution is uniform.
    uniform_fallback: bool,
}

impl Perez {
    /// The Perez sky for `sun` on `day_of_year` (1..=366) driven by `input`,
    /// with the dew point (°C) for the efficacy model's precipitable water
    /// (W = 2 cm without).
    ///
    /// Errors: an invalid sun ([`SkyError::InvalidSun`]); an input out of
    /// range ([`SkyError::PerezInput`], see [`PerezConditions::new`]); a
    /// non-finite integral of the distribution ([`SkyError::PerezInput`]).
    /// A model that is nowhere positive becomes uniform
    /// ([`DARK_MODEL_INTEGRAL`], [`Self::is_uniform_fallback`]).
    pub fn new(
        sun: SunPosition,
        day_of_year: u16,
        input: PerezInput,
        dew_point_c: Option<f64>,
    ) -> Result<Perez, SkyError> {
        validate_sun(sun)?;
        let conditions = PerezConditions::new(sun, day_of_year, input, dew_point_c)?;
        let parameters = PerezParameters::from_conditions(&conditions);
        let distribution_sun = SunPosition::new(sun.altitude_deg.max(0.0), sun.azimuth_deg);
        let zs = distribution_sun.zenith_rad().clamp(0.0, FRAC_PI_2);
        let integral =
            sun_centred_horizontal_integral(zs, &parameters.horizon_levels(), |chi, cos_z| {
                parameters.lv(cos_z, chi, math::cos(chi))
            });
        if !integral.is_finite() {
            return Err(SkyError::PerezInput {
                what: "horizontal integral of the relative Perez luminance",
                value: integral,
                expected: "> 0",
            });
        }
        let mut p = Perez {
            given_sun: sun,
            sun: distribution_sun,
            sun_dir: distribution_sun.direction(),
            conditions,
            parameters,
            reference_value: 1.0,
            horizontal_factor: PI,
            uniform_fallback: integral <= DARK_MODEL_INTEGRAL,
        };
        if p.uniform_fallback {
            return Ok(p);
        }
        // Through the same evaluation as every direction, so that L/Lz at the
        // zenith is exactly 1.
        let zenith_value = p.relative_luminance(DVec3::Z);
        p.reference_value = zenith_value.max(REFERENCE_FLOOR_OF_MEAN * integral / PI);
        p.horizontal_factor = integral / p.reference_value;
        Ok(p)
    }

    /// The distribution's sun (the given sun, on the horizon if it was
    /// below).
    pub fn sun(&self) -> SunPosition {
        self.sun
    }

    /// The sun as given to [`Self::new`].
    pub fn given_sun(&self) -> SunPosition {
        self.given_sun
    }

    pub fn conditions(&self) -> &PerezConditions {
        &self.conditions
    }

    pub fn parameters(&self) -> &PerezParameters {
        &self.parameters
    }

    /// The lv that L/Lz is relative to: lv(0, Zs), the unnormalised
    /// luminance at the zenith, except where the model is nearly dark there
    /// ([`REFERENCE_FLOOR_OF_MEAN`]; then L/Lz < 1 at the zenith).
    pub fn reference_value(&self) -> f64 {
        self.reference_value
    }

    /// L/Lz in the world direction `dir` (unit); below the horizon the
    /// horizon value (cos ζ floor).
    #[inline]
    pub fn relative_luminance(&self, dir: DVec3) -> f64 {
        if self.uniform_fallback {
            return 1.0;
        }
        let gradation = self.parameters.gradation(dir.z);
        self.relative_luminance_after_gradation(gradation, dir)
    }

    /// L/Lz at directions of one altitude (unit, all with the same `z`),
    /// into `out` (as long as `dirs`): the gradation computed once for all
    /// of them, each value the same bits as [`Self::relative_luminance`].
    pub fn ring_relative_luminance(&self, dirs: &[DVec3], out: &mut [f64]) {
        let Some(first) = dirs.first() else {
            return;
        };
        if self.uniform_fallback {
            out.fill(1.0);
            return;
        }
        let gradation = self.parameters.gradation(first.z);
        for (o, &d) in out.iter_mut().zip(dirs) {
            debug_assert_eq!(d.z, first.z, "a ring shares one altitude");
            *o = self.relative_luminance_after_gradation(gradation, d);
        }
    }

    /// L/Lz in `dir` given the gradation of its altitude.
    #[inline]
    fn relative_luminance_after_gradation(&self, gradation: f64, dir: DVec3) -> f64 {
        let cos_gamma = dir.dot(self.sun_dir);
        let gamma = math::acos(cos_gamma.clamp(-1.0, 1.0));
        let lv = (gradation * self.parameters.indicatrix(gamma, cos_gamma)).max(0.0);
        lv / self.reference_value
    }

    /// True when the fitted model is dark everywhere and the distribution is
    /// the uniform sky instead ([`DARK_MODEL_INTEGRAL`]).
    pub fn is_uniform_fallback(&self) -> bool {
        self.uniform_fallback
    }

    /// Eh/Lz = ∫ (L/Lz) cos ζ dω, by the sun-centred rule (computed once in
    /// [`Self::new`]).
    pub fn horizontal_factor(&self) -> f64 {
        self.horizontal_factor
    }

    /// The sky's diffuse horizontal illuminance, lux (efficacy model, or the
    /// illuminance input).
    pub fn diffuse_horizontal_illuminance_lux(&self) -> f64 {
        self.conditions.diffuse_horizontal_lux
    }

    /// The sun's direct normal illuminance, lux.
    pub fn direct_normal_illuminance_lux(&self) -> f64 {
        self.conditions.direct_normal_lux
    }

    /// The zenith luminance that gives the model's diffuse illuminance, cd/m².
    pub fn zenith_luminance_cd_m2(&self) -> f64 {
        self.conditions.diffuse_horizontal_lux / self.horizontal_factor
    }

    /// The direct sun at the given position with the Perez direct normal
    /// illuminance (nothing reaches the ground from a sun below the horizon:
    /// [`Sun`] gives 0 there).
    pub fn direct_sun(&self) -> Sun {
        Sun {
            position: self.given_sun,
            direct_normal_illuminance_lux: self.conditions.direct_normal_lux,
        }
    }

    /// The [`Sky`] of this model, normalised so that its unobstructed
    /// horizontal illuminance is exactly the diffuse illuminance.
    pub fn sky(self) -> Result<Sky, SkyError> {
        let dv = self.conditions.diffuse_horizontal_lux;
        Sky::new(
            SkyModel::Perez(self),
            Normalisation::HorizontalIlluminance(dv),
            None,
        )
    }
}
