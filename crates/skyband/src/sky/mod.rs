//! Sky luminance distributions (docs/formulas.md §1–§4).
//!
//! A [`Sky`] is a relative distribution ([`SkyModel`], a closed enum with one
//! file per model, each equal to 1 at the zenith) scaled by a zenith luminance.
//! Every sky knows its unobstructed horizontal illuminance `E_h` (sky only),
//! the denominator of the daylight factor.
//!
//! ```toml
//! [sky]
//! model = "cie-general"        # uniform | cie-overcast | cie-clear | cie-general | blend | perez
//! type = 12                    # ISO 15469 type 1..15, or 16 = CIE traditional overcast
//! zenith_luminance = 8000.0    # cd/m² (or horizontal_illuminance = lux; default: from the sun)
//! ```
//!
//! Files:
//! * [`uniform`] — L = Lz everywhere;
//! * [`cie_overcast`] — Moon–Spencer / CIE traditional overcast, (1 + 2 cos Z)/3;
//! * [`cie_clear`] — CIE 1973 clear sky (corrected formula of docs/formulas.md §2.1);
//! * [`cie_general`] — ISO 15469 types 1–15 (and the shared f·φ form);
//! * [`blend`] — a weighted mean of two zenith-relative distributions;
//! * [`perez`] — the Perez all-weather sky driven by irradiance or
//!   illuminance, with [`perez_conditions`] (clearness, brightness),
//!   [`perez_efficacy`] (luminous efficacy) and [`perez_tables`];
//! * [`zenith`] — gensky's zenith luminance from the solar altitude;
//! * [`quadrature`] — Gauss–Legendre rules and the sun-centred hemisphere
//!   rule that gives E_h of the sun-dependent skies.
//!
//! Directions are world unit vectors (docs/conventions.md, "Axes and units": Z up, X east, Y north).

pub mod blend;
pub mod cie_clear;
pub mod cie_general;
pub mod cie_overcast;
pub mod perez;
pub mod perez_conditions;
pub mod perez_efficacy;
pub mod perez_tables;
pub mod quadrature;
pub mod uniform;
pub mod zenith;

use glam::DVec3;

use crate::sun::SunPosition;

pub use blend::Blend;
pub use cie_clear::CieClear;
pub use cie_general::{CieGeneral, GradationIndicatrix, IsoSkyType, ISO_15469_TYPES};
pub use perez::{Perez, PerezParameters};
pub use perez_conditions::{PerezConditions, PerezInput};
pub use zenith::ZenithFormula;

/// The closed set of relative sky luminance distributions, L/Lz.
#[derive(Clone, Debug, PartialEq)]
pub enum SkyModel {
    /// L/Lz = 1 ([`uniform`]).
    Uniform,
    /// L/Lz = (1 + 2 cos Z)/3 ([`cie_overcast`]).
    CieOvercast,
    /// CIE 1973 clear sky ([`cie_clear`]).
    CieClear(CieClear),
    /// ISO 15469 general sky, types 1–15 ([`cie_general`]).
    CieGeneral(CieGeneral),
    /// (1 − w)·first + w·second ([`blend`]).
    Blend(Blend),
    /// Perez all-weather sky ([`perez`]).
    Perez(Perez),
}

/// Skies whose band integrals have closed forms (docs/formulas.md §1.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClosedForm {
    /// L/Lz ≡ 1: E_h = πL, a band of weight d gives d·(π/2)·L.
    Uniform,
    /// L/Lz = (1 + 2 cos Z)/3: E_h = 7π/9·Lz and the band formulas of docs/formulas.md §1.3.
    Overcast,
}

impl SkyModel {
    /// The uniform sky.
    pub fn uniform() -> Self {
        SkyModel::Uniform
    }

    /// The Moon–Spencer / CIE traditional overcast sky, L = Lz(1 + 2 cos Z)/3.
    pub fn cie_overcast() -> Self {
        SkyModel::CieOvercast
    }

    /// The CIE 1973 clear sky for `sun` (corrected formula, docs/formulas.md §2.1;
    /// continuous φ → 1 at the horizon, see [`cie_clear`]). The sun is
    /// validated by [`Sky::new`].
    pub fn cie_clear(sun: SunPosition) -> Self {
        SkyModel::CieClear(CieClear::new(sun))
    }

    /// ISO 15469 general sky type 1..=15 for `sun`; type 16 is the CIE
    /// traditional overcast sky and returns [`SkyModel::CieOvercast`] (which
    /// carries no sun: pass it to [`Sky::new`] for `SolarAltitude`).
    ///
    /// Errors: [`SkyError::UnknownSkyType`] for 0 or > 16,
    /// [`SkyError::InvalidSun`] for a non-finite sun or an altitude outside
    /// [−90°, 90°].
    pub fn cie_general(sky_type: u8, sun: SunPosition) -> Result<Self, SkyError> {
        if sky_type == cie_general::TRADITIONAL_OVERCAST_TYPE {
            return Ok(SkyModel::CieOvercast);
        }
        cie_general::iso_type(sky_type)?;
        validate_sun(sun)?;
        Ok(SkyModel::CieGeneral(CieGeneral::new(sky_type, sun)?))
    }

    /// L/Lz = (1 − w)·first + w·second, both zenith-relative, w ∈ [0, 1].
    ///
    /// Errors: [`SkyError::BlendWeight`] for w outside [0, 1] or NaN;
    /// [`SkyError::SunMismatch`] if both parts carry different suns.
    pub fn blend(first: SkyModel, second: SkyModel, second_weight: f64) -> Result<Self, SkyError> {
        Ok(SkyModel::Blend(Blend::new(first, second, second_weight)?))
    }

    /// L/Lz in the world direction `dir` (unit vector, Z up, X east, Y north;
    /// the models are defined for dir.z > 0 — below the horizon each returns
    /// its horizon limit). Exactly 1 at the zenith for every model (except a
    /// Perez sky whose fitted model is nearly dark there, see [`perez`]).
    #[inline]
    pub fn relative_luminance(&self, dir: DVec3) -> f64 {
        match self {
            SkyModel::Uniform => uniform::relative_luminance(),
            SkyModel::CieOvercast => cie_overcast::relative_luminance(dir.z),
            SkyModel::CieClear(c) => c.relative_luminance(dir),
            SkyModel::CieGeneral(g) => g.relative_luminance(dir),
            SkyModel::Blend(b) => b.relative_luminance(dir),
            SkyModel::Perez(p) => p.relative_luminance(dir),
        }
    }

    /// L/Lz at directions of one altitude (unit, all with the same `z`),
    /// into `out` (as long as `dirs`); the same values as
    /// [`Self::relative_luminance`] of each, with what depends on the
    /// altitude alone computed once where the model allows.
    pub fn ring_relative_luminance(&self, dirs: &[DVec3], out: &mut [f64]) {
        match self {
            SkyModel::Perez(p) => p.ring_relative_luminance(dirs, out),
            _ => {
                for (o, &d) in out.iter_mut().zip(dirs) {
                    *o = self.relative_luminance(d);
                }
            }
        }
    }

    /// The sun the model was built for, if any. (ISO types 1, 3 and 5 carry
    /// their sun although their distribution does not vary with it; see
    /// [`Self::depends_on_sun`].)
    pub fn sun(&self) -> Option<SunPosition> {
        match self {
            SkyModel::Uniform | SkyModel::CieOvercast => None,
            SkyModel::CieClear(c) => Some(c.sun()),
            SkyModel::CieGeneral(g) => Some(g.sun()),
            SkyModel::Blend(b) => b.sun(),
            SkyModel::Perez(p) => Some(p.sun()),
        }
    }

    /// True when the distribution varies with the sun's position (clear sky,
    /// ISO types other than 1, 3, 5, blends containing one of them).
    pub fn depends_on_sun(&self) -> bool {
        match self {
            SkyModel::Uniform | SkyModel::CieOvercast => false,
            SkyModel::CieClear(_) | SkyModel::Perez(_) => true,
            SkyModel::CieGeneral(g) => g.depends_on_sun(),
            SkyModel::Blend(b) => b.depends_on_sun(),
        }
    }

    /// The closed form of the band integrals, for the uniform sky (also ISO
    /// type 5, which is identically 1) and the CIE traditional overcast sky.
    pub fn closed_form(&self) -> Option<ClosedForm> {
        match self {
            SkyModel::Uniform => Some(ClosedForm::Uniform),
            SkyModel::CieOvercast => Some(ClosedForm::Overcast),
            SkyModel::CieGeneral(g) if g.is_uniform() => Some(ClosedForm::Uniform),
            _ => None,
        }
    }

    /// Eh/Lz = ∫ (L/Lz) cos Z dω over the unobstructed sky hemisphere: π and
    /// 7π/9 exactly for the closed forms, the sun-centred Gauss–Legendre rule
    /// of [`quadrature::sun_centred_horizontal_integral`] otherwise (rel.
    /// error ~1e-13, a few thousand evaluations; [`Sky`] computes it once),
    /// the weighted mean of the parts for a blend.
    pub fn horizontal_factor(&self) -> f64 {
        match self.closed_form() {
            Some(ClosedForm::Uniform) => uniform::HORIZONTAL_FACTOR,
            Some(ClosedForm::Overcast) => cie_overcast::HORIZONTAL_FACTOR,
            None => match self {
                SkyModel::CieClear(c) => c.horizontal_factor(),
                SkyModel::CieGeneral(g) => g.horizontal_factor(),
                SkyModel::Blend(b) => b.horizontal_factor(),
                SkyModel::Perez(p) => p.horizontal_factor(),
                SkyModel::Uniform | SkyModel::CieOvercast => {
                    unreachable!("closed forms handled above")
                }
            },
        }
    }

    /// Default zenith luminance in cd/m² for a sun at `solar_altitude_deg`
    /// (gensky's formulas, [`zenith`]): Krochmann–Seidl for uniform, overcast
    /// and ISO 1–5; the clear formula for the clear sky and ISO 11–15; their
    /// mean for ISO 6–10; for a blend the blend of its parts' values; for a
    /// Perez sky its own level (the efficacy model's diffuse illuminance).
    pub fn default_zenith_luminance_cd_m2(&self, solar_altitude_deg: f64) -> f64 {
        match self {
            SkyModel::Uniform | SkyModel::CieOvercast => {
                ZenithFormula::KrochmannSeidl.zenith_luminance_cd_m2(solar_altitude_deg)
            }
            SkyModel::CieClear(_) => {
                ZenithFormula::GenskyClear.zenith_luminance_cd_m2(solar_altitude_deg)
            }
            SkyModel::CieGeneral(g) => g
                .zenith_formula()
                .zenith_luminance_cd_m2(solar_altitude_deg),
            SkyModel::Blend(b) => b.mix(
                b.first().default_zenith_luminance_cd_m2(solar_altitude_deg),
                b.second()
                    .default_zenith_luminance_cd_m2(solar_altitude_deg),
            ),
            SkyModel::Perez(p) => p.zenith_luminance_cd_m2(),
        }
    }

    /// A short name: "uniform", "cie-overcast", "cie-clear",
    /// "cie-general type 12", "blend of … and … (second weight 0.3)".
    pub fn name(&self) -> String {
        match self {
            SkyModel::Uniform => "uniform".to_owned(),
            SkyModel::CieOvercast => "cie-overcast".to_owned(),
            SkyModel::CieClear(_) => "cie-clear".to_owned(),
            SkyModel::CieGeneral(g) => format!("cie-general type {}", g.sky_type()),
            SkyModel::Blend(b) => b.name(),
            SkyModel::Perez(_) => "perez".to_owned(),
        }
    }
}

/// How a sky's absolute level is set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Normalisation {
    /// Zenith luminance, cd/m².
    ZenithLuminance(f64),
    /// Unobstructed horizontal illuminance from the sky alone, lux.
    HorizontalIlluminance(f64),
    /// From the solar altitude by gensky's formulas ([`zenith`]); needs a sun.
    SolarAltitude,
}

/// Errors building a sky.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum SkyError {
    #[error("unknown CIE general sky type {0}: expected 1..=15 (ISO 15469) or 16 (CIE traditional overcast)")]
    UnknownSkyType(u8),
    #[error("blend weight {0} is outside [0, 1]")]
    BlendWeight(f64),
    #[error(
        "{what} must be positive and finite, and no brighter than the solar disc \
         (at most 1e10 cd/m², or π·1e10 lux on the horizontal), got {value}"
    )]
    InvalidLevel { what: &'static str, value: f64 },
    #[error("normalisation by solar altitude of the {model} sky needs a sun position, and none was given")]
    NeedsSun { model: String },
    #[error(
        "the sun (altitude {altitude_deg}°, azimuth {azimuth_deg}°) is not a valid position: \
         angles must be finite and the altitude within [-90°, 90°]"
    )]
    InvalidSun { altitude_deg: f64, azimuth_deg: f64 },
    #[error(
        "the {model} sky needs the sun above the horizon, but its altitude is {altitude_deg}°"
    )]
    SunBelowHorizon { model: String, altitude_deg: f64 },
    #[error(
        "two different suns: altitude {}°, azimuth {}° and altitude {}°, azimuth {}°",
        first.altitude_deg, first.azimuth_deg, second.altitude_deg, second.azimuth_deg
    )]
    SunMismatch {
        first: SunPosition,
        second: SunPosition,
    },
    #[error("{what} = {value} is out of range for the Perez sky (expected {expected})")]
    PerezInput {
        what: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("the default zenith luminance of the {model} sky at solar altitude {altitude_deg}° is {value} cd/m², not positive")]
    DefaultZenithLuminance {
        model: String,
        altitude_deg: f64,
        value: f64,
    },
}

fn validate_sun(sun: SunPosition) -> Result<(), SkyError> {
    if sun.altitude_deg.is_finite() && sun.azimuth_deg.is_finite() && sun.altitude_deg.abs() <= 90.0
    {
        Ok(())
    } else {
        Err(SkyError::InvalidSun {
            altitude_deg: sun.altitude_deg,
            azimuth_deg: sun.azimuth_deg,
        })
    }
}

/// The brightest sky luminance accepted (cd/m²): no part of a sky is
/// brighter than the solar disc, about 1.6 × 10⁹ cd/m² seen from the ground
/// (docs/formulas.md §1.4). A level beyond it is an input error, and would
/// let the illuminances overflow.
pub const MAX_LUMINANCE_CD_M2: f64 = 1e10;
/// The brightest horizontal sky illuminance accepted (lux): π times
/// [`MAX_LUMINANCE_CD_M2`], that of a uniform sky at that luminance.
pub const MAX_HORIZONTAL_ILLUMINANCE_LUX: f64 = std::f64::consts::PI * MAX_LUMINANCE_CD_M2;

fn positive_finite(what: &'static str, value: f64, max: f64) -> Result<f64, SkyError> {
    if value.is_finite() && value > 0.0 && value <= max {
        Ok(value)
    } else {
        Err(SkyError::InvalidLevel { what, value })
    }
}

/// A sky: a relative distribution with its absolute scale. Cheap to clone
/// (blend parts are shared), `Send + Sync`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sky {
    model: SkyModel,
    sun: Option<SunPosition>,
    zenith_luminance_cd_m2: f64,
    horizontal_illuminance_lux: f64,
}

impl Sky {
    /// A sky of distribution `model` at the level given by `normalisation`.
    ///
    /// The sun is the model's own ([`SkyModel::sun`]) or else `sun`; if both
    /// are given they must agree. `sun` matters for uniform and overcast skies
    /// only with [`Normalisation::SolarAltitude`].
    ///
    /// * `ZenithLuminance(Lz)`: Lz > 0 cd/m².
    /// * `HorizontalIlluminance(Eh)`: Lz = Eh / (Eh/Lz), Eh > 0 lux; then
    ///   [`Self::horizontal_illuminance_lux`] returns exactly `Eh`.
    /// * `SolarAltitude`: [`SkyModel::default_zenith_luminance_cd_m2`] at the
    ///   sun's altitude (gensky, [`zenith`]): Krochmann–Seidl
    ///   Lz = 123 + 8600 sin αs cd/m² (uniform, overcast, ISO 1–5, 16);
    ///   ((1.376 T − 1.81) tan αs + 0.38) kcd/m², T = 2.45 (clear, ISO 11–15);
    ///   the mean of the two (ISO 6–10); the blend of its parts' values.
    ///
    /// Eh/Lz is computed here once ([`SkyModel::horizontal_factor`]).
    ///
    /// Errors: non-positive or non-finite level, `SolarAltitude` without a
    /// sun or with the sun below the horizon, a sun below the horizon for a
    /// sun-dependent model, an invalid sun, two different suns.
    pub fn new(
        model: SkyModel,
        normalisation: Normalisation,
        sun: Option<SunPosition>,
    ) -> Result<Sky, SkyError> {
        let sun = match (model.sun(), sun) {
            (Some(own), Some(given)) if !blend::same_sun(own, given) => {
                return Err(SkyError::SunMismatch {
                    first: own,
                    second: given,
                })
            }
            (Some(own), _) => Some(own),
            (None, given) => given,
        };
        if let Some(s) = sun {
            validate_sun(s)?;
            if model.depends_on_sun() && s.altitude_deg < 0.0 {
                return Err(SkyError::SunBelowHorizon {
                    model: model.name(),
                    altitude_deg: s.altitude_deg,
                });
            }
        }
        let factor = model.horizontal_factor();
        let (zenith_luminance_cd_m2, horizontal_illuminance_lux) = match normalisation {
            Normalisation::ZenithLuminance(lz) => {
                let lz = positive_finite("zenith luminance (cd/m²)", lz, MAX_LUMINANCE_CD_M2)?;
                (lz, lz * factor)
            }
            Normalisation::HorizontalIlluminance(eh) => {
                let eh = positive_finite(
                    "horizontal illuminance (lux)",
                    eh,
                    MAX_HORIZONTAL_ILLUMINANCE_LUX,
                )?;
                (eh / factor, eh)
            }
            Normalisation::SolarAltitude => {
                let s = sun.ok_or_else(|| SkyError::NeedsSun {
                    model: model.name(),
                })?;
                if s.altitude_deg < 0.0 {
                    return Err(SkyError::SunBelowHorizon {
                        model: model.name(),
                        altitude_deg: s.altitude_deg,
                    });
                }
                let lz = model.default_zenith_luminance_cd_m2(s.altitude_deg);
                if !(lz.is_finite() && lz > 0.0) {
                    return Err(SkyError::DefaultZenithLuminance {
                        model: model.name(),
                        altitude_deg: s.altitude_deg,
                        value: lz,
                    });
                }
                (lz, lz * factor)
            }
        };
        Ok(Sky {
            model,
            sun,
            zenith_luminance_cd_m2,
            horizontal_illuminance_lux,
        })
    }

    pub fn model(&self) -> &SkyModel {
        &self.model
    }

    /// The sun the sky was built with (the model's, or the one given to
    /// [`Self::new`]).
    pub fn sun(&self) -> Option<SunPosition> {
        self.sun
    }

    pub fn zenith_luminance_cd_m2(&self) -> f64 {
        self.zenith_luminance_cd_m2
    }

    /// Unobstructed horizontal illuminance from the sky alone (no sun), lux:
    /// πLz and 7πLz/9 exactly for the uniform and overcast skies, the
    /// sun-centred quadrature computed in [`Self::new`] otherwise.
    pub fn horizontal_illuminance_lux(&self) -> f64 {
        self.horizontal_illuminance_lux
    }

    /// Luminance in cd/m² in world direction `dir` (unit); 0 below the horizon.
    #[inline]
    pub fn luminance_cd_m2(&self, dir: DVec3) -> f64 {
        if dir.z <= 0.0 {
            0.0
        } else {
            self.zenith_luminance_cd_m2 * self.model.relative_luminance(dir)
        }
    }

    /// Luminance in cd/m² at directions of one altitude (unit, all with the
    /// same `z`), into `out` (as long as `dirs`): the same values as
    /// [`Self::luminance_cd_m2`] of each, faster for many.
    pub fn ring_luminance_cd_m2(&self, dirs: &[DVec3], out: &mut [f64]) {
        if dirs.first().is_none_or(|d| d.z <= 0.0) {
            out.fill(0.0);
            return;
        }
        self.model.ring_relative_luminance(dirs, out);
        for o in out.iter_mut() {
            *o *= self.zenith_luminance_cd_m2;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::math;
    use std::f64::consts::PI;

    use glam::DQuat;

    use super::*;

    fn all_models(sun: SunPosition) -> Vec<SkyModel> {
        let mut v = vec![
            SkyModel::uniform(),
            SkyModel::cie_overcast(),
            SkyModel::cie_clear(sun),
        ];
        v.extend((1..=16).map(|t| SkyModel::cie_general(t, sun).unwrap()));
        v.push(
            SkyModel::blend(
                SkyModel::cie_overcast(),
                SkyModel::cie_general(13, sun).unwrap(),
                0.4,
            )
            .unwrap(),
        );
        v.push(
            SkyModel::blend(
                SkyModel::blend(SkyModel::uniform(), SkyModel::cie_clear(sun), 0.5).unwrap(),
                SkyModel::cie_general(7, sun).unwrap(),
                0.8,
            )
            .unwrap(),
        );
        v
    }

    #[test]
    fn sky_is_clone_debug_partialeq_send_sync() {
        fn check<T: Clone + std::fmt::Debug + PartialEq + Send + Sync>() {}
        check::<Sky>();
        check::<SkyModel>();
        check::<SkyError>();
        let sun = SunPosition::new(30.0, 10.0);
        let b = SkyModel::blend(SkyModel::cie_clear(sun), SkyModel::uniform(), 0.5).unwrap();
        let sky = Sky::new(b, Normalisation::ZenithLuminance(10.0), None).unwrap();
        assert_eq!(sky.clone(), sky);
        assert!(format!("{sky:?}").contains("Blend"));
    }

    #[test]
    fn relative_luminance_is_one_at_the_zenith() {
        for alt in [0.0, 5.0, 30.0, 60.0, 89.0, 90.0] {
            for m in all_models(SunPosition::new(alt, 211.0)) {
                assert_eq!(
                    m.relative_luminance(DVec3::Z),
                    1.0,
                    "{} at αs {alt}",
                    m.name()
                );
            }
        }
    }

    #[test]
    fn rotating_sun_and_direction_together_changes_nothing() {
        let sun = SunPosition::new(35.0, 40.0);
        let dirs = [
            DVec3::new(0.3, -0.5, 0.8).normalize(),
            DVec3::new(-0.9, 0.1, 0.2).normalize(),
            DVec3::new(0.01, 0.99, 0.05).normalize(),
            sun.direction(),
        ];
        for rot_deg in [17.0, 90.0, 200.0, -75.0] {
            // Azimuth is clockwise from north: a +θ azimuth change is a rotation
            // by −θ about Z.
            let q = DQuat::from_rotation_z(-f64::to_radians(rot_deg));
            let turned = SunPosition::new(sun.altitude_deg, sun.azimuth_deg + rot_deg);
            for (m, mt) in all_models(sun).iter().zip(all_models(turned)) {
                for d in dirs {
                    let (a, b) = (m.relative_luminance(d), mt.relative_luminance(q * d));
                    assert!(
                        (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                        "{}: {a} vs {b}",
                        m.name()
                    );
                }
            }
        }
    }

    #[test]
    fn uniform_and_overcast_are_exact() {
        let u = Sky::new(
            SkyModel::uniform(),
            Normalisation::ZenithLuminance(1000.0),
            None,
        )
        .unwrap();
        assert_eq!(u.horizontal_illuminance_lux(), PI * 1000.0);
        let o = Sky::new(
            SkyModel::cie_overcast(),
            Normalisation::ZenithLuminance(1000.0),
            None,
        )
        .unwrap();
        assert_eq!(o.horizontal_illuminance_lux(), 7.0 * PI / 9.0 * 1000.0);
        assert_eq!(SkyModel::uniform().closed_form(), Some(ClosedForm::Uniform));
        assert_eq!(
            SkyModel::cie_overcast().closed_form(),
            Some(ClosedForm::Overcast)
        );
        let sun = SunPosition::new(20.0, 0.0);
        assert_eq!(SkyModel::cie_clear(sun).closed_form(), None);
        assert_eq!(
            SkyModel::cie_general(5, sun).unwrap().closed_form(),
            Some(ClosedForm::Uniform)
        );
        assert_eq!(SkyModel::cie_general(1, sun).unwrap().closed_form(), None);
        assert_eq!(
            SkyModel::cie_general(16, sun).unwrap(),
            SkyModel::CieOvercast
        );
        // Horizon luminance of the overcast sky is Lz/3 (docs/formulas.md §1.1).
        assert!(
            (o.luminance_cd_m2(DVec3::new(1.0, 0.0, 1e-12).normalize()) - 1000.0 / 3.0).abs()
                < 1e-6
        );
        assert_eq!(
            o.luminance_cd_m2(DVec3::new(0.0, 1.0, -0.1).normalize()),
            0.0
        );
        assert_eq!(o.luminance_cd_m2(DVec3::X), 0.0);
        assert_eq!(o.luminance_cd_m2(DVec3::Z), 1000.0);
    }

    #[test]
    fn horizontal_illuminance_normalisation_gives_it_back() {
        let sun = SunPosition::new(42.0, 130.0);
        for m in all_models(sun) {
            let name = m.name();
            let sky = Sky::new(m, Normalisation::HorizontalIlluminance(12_345.0), None).unwrap();
            assert_eq!(sky.horizontal_illuminance_lux(), 12_345.0, "{name}");
            let factor = sky.model().horizontal_factor();
            assert!(
                (sky.zenith_luminance_cd_m2() * factor / 12_345.0 - 1.0).abs() < 1e-14,
                "{name}"
            );
            let again = Sky::new(
                sky.model().clone(),
                Normalisation::ZenithLuminance(sky.zenith_luminance_cd_m2()),
                None,
            )
            .unwrap();
            assert!(
                (again.horizontal_illuminance_lux() / 12_345.0 - 1.0).abs() < 1e-14,
                "{name}"
            );
        }
    }

    #[test]
    fn solar_altitude_defaults_are_gensky_numbers() {
        let sun60 = SunPosition::new(60.0, 180.0);
        let ks60 = 123.0 + 8600.0 * math::sin(60f64.to_radians());
        for m in [SkyModel::cie_overcast(), SkyModel::uniform()] {
            let sky = Sky::new(m, Normalisation::SolarAltitude, Some(sun60)).unwrap();
            assert!((sky.zenith_luminance_cd_m2() - ks60).abs() < 1e-9);
            assert_eq!(sky.sun(), Some(sun60));
        }
        // CIE overcast at 60°: gensky `-ang 60 0 -c` prints "Ground ambient
        // level" = Lz·7/9 = 29.0070 W/sr/m² at 203 lm/W (docs/formulas.md §4.4 [GENSKY, COLORH]);
        // gensky's normfactor is 0.777778, ours 7/9 exactly.
        let o = Sky::new(
            SkyModel::cie_overcast(),
            Normalisation::SolarAltitude,
            Some(sun60),
        )
        .unwrap();
        assert!((o.horizontal_illuminance_lux() / PI / 203.0 - 29.0070).abs() < 1e-3);
        // ISO types 1–5 use the same overcast formula.
        for t in 1..=5 {
            let sky = Sky::new(
                SkyModel::cie_general(t, sun60).unwrap(),
                Normalisation::SolarAltitude,
                None,
            )
            .unwrap();
            assert!(
                (sky.zenith_luminance_cd_m2() - ks60).abs() < 1e-9,
                "type {t}"
            );
        }
        // Clear sky and ISO 11–15 at 45°: (1.376·2.45 − 1.81)·1 + 0.38 kcd/m²
        // = gensky `-ang 45 0 +s` zenith 9.5626 W/sr/m² at 203 lm/W.
        let sun45 = SunPosition::new(45.0, 180.0);
        let clear45 = 1000.0 * ((1.376 * 2.45 - 1.81) * 1.0 + 0.38);
        let mut skies = vec![SkyModel::cie_clear(sun45)];
        skies.extend((11..=15).map(|t| SkyModel::cie_general(t, sun45).unwrap()));
        for m in skies {
            let name = m.name();
            let sky = Sky::new(m, Normalisation::SolarAltitude, None).unwrap();
            assert!(
                (sky.zenith_luminance_cd_m2() - clear45).abs() < 1e-9,
                "{name}"
            );
            assert!(
                (sky.zenith_luminance_cd_m2() / 203.0 - 9.5626).abs() < 1e-4,
                "{name}"
            );
        }
        // ISO 6–10: the mean of the two formulas.
        let ks45 = 123.0 + 8600.0 * math::sin(45f64.to_radians());
        for t in 6..=10 {
            let sky = Sky::new(
                SkyModel::cie_general(t, sun45).unwrap(),
                Normalisation::SolarAltitude,
                None,
            )
            .unwrap();
            assert!(
                (sky.zenith_luminance_cd_m2() - 0.5 * (clear45 + ks45)).abs() < 1e-9,
                "type {t}"
            );
        }
        // Blend: the blend of the parts' defaults with the same weight.
        let b = SkyModel::blend(SkyModel::cie_overcast(), SkyModel::cie_clear(sun45), 0.3).unwrap();
        let sky = Sky::new(b, Normalisation::SolarAltitude, None).unwrap();
        assert!((sky.zenith_luminance_cd_m2() - (0.7 * ks45 + 0.3 * clear45)).abs() < 1e-9);
        // The clear formula is capped at 87° (gensky), so a zenith sun is finite.
        let top = SunPosition::new(90.0, 0.0);
        let sky = Sky::new(SkyModel::cie_clear(top), Normalisation::SolarAltitude, None).unwrap();
        assert!((sky.zenith_luminance_cd_m2() - zenith::gensky_clear_cd_m2(87.0)).abs() < 1e-9);
    }

    #[test]
    fn errors() {
        let sun = SunPosition::new(30.0, 0.0);
        // Bad type numbers.
        assert_eq!(
            SkyModel::cie_general(0, sun),
            Err(SkyError::UnknownSkyType(0))
        );
        assert_eq!(
            SkyModel::cie_general(17, sun),
            Err(SkyError::UnknownSkyType(17))
        );
        // Weight out of range.
        assert_eq!(
            SkyModel::blend(SkyModel::uniform(), SkyModel::cie_overcast(), 1.5),
            Err(SkyError::BlendWeight(1.5))
        );
        // Non-positive or non-finite levels.
        for bad in [f64::NAN, 0.0, -5.0, f64::INFINITY] {
            for n in [
                Normalisation::ZenithLuminance(bad),
                Normalisation::HorizontalIlluminance(bad),
            ] {
                let e = Sky::new(SkyModel::uniform(), n, None).unwrap_err();
                assert!(matches!(e, SkyError::InvalidLevel { .. }), "{e:?}");
                assert!(e.to_string().contains("positive and finite"), "{e}");
            }
        }
        // SolarAltitude without a sun.
        for m in [
            SkyModel::uniform(),
            SkyModel::cie_overcast(),
            SkyModel::cie_general(16, sun).unwrap(),
        ] {
            let e = Sky::new(m, Normalisation::SolarAltitude, None).unwrap_err();
            assert!(matches!(e, SkyError::NeedsSun { .. }), "{e:?}");
            assert!(e.to_string().contains("needs a sun"), "{e}");
        }
        // Sun below the horizon for a sun-dependent sky (any normalisation),
        // and for SolarAltitude on any sky.
        let night = SunPosition::new(-5.0, 0.0);
        let e = Sky::new(
            SkyModel::cie_clear(night),
            Normalisation::ZenithLuminance(1.0),
            None,
        )
        .unwrap_err();
        assert!(matches!(e, SkyError::SunBelowHorizon { .. }), "{e:?}");
        let e = Sky::new(
            SkyModel::cie_general(12, night).unwrap(),
            Normalisation::HorizontalIlluminance(1.0),
            None,
        )
        .unwrap_err();
        assert!(matches!(e, SkyError::SunBelowHorizon { .. }), "{e:?}");
        assert!(Sky::new(
            SkyModel::cie_general(1, night).unwrap(),
            Normalisation::ZenithLuminance(1.0),
            None
        )
        .is_ok());
        let e = Sky::new(
            SkyModel::cie_overcast(),
            Normalisation::SolarAltitude,
            Some(night),
        )
        .unwrap_err();
        assert!(matches!(e, SkyError::SunBelowHorizon { .. }), "{e:?}");
        // Invalid suns.
        let e = SkyModel::cie_general(3, SunPosition::new(f64::NAN, 0.0)).unwrap_err();
        assert!(matches!(e, SkyError::InvalidSun { .. }), "{e:?}");
        let e = Sky::new(
            SkyModel::cie_clear(SunPosition::new(95.0, 0.0)),
            Normalisation::ZenithLuminance(1.0),
            None,
        )
        .unwrap_err();
        assert!(matches!(e, SkyError::InvalidSun { .. }), "{e:?}");
        // Model and argument disagree on the sun.
        let e = Sky::new(
            SkyModel::cie_clear(sun),
            Normalisation::SolarAltitude,
            Some(SunPosition::new(50.0, 0.0)),
        )
        .unwrap_err();
        assert!(matches!(e, SkyError::SunMismatch { .. }), "{e:?}");
        assert!(Sky::new(
            SkyModel::cie_clear(sun),
            Normalisation::SolarAltitude,
            Some(sun)
        )
        .is_ok());
    }

    #[test]
    fn names() {
        let sun = SunPosition::new(30.0, 0.0);
        assert_eq!(SkyModel::uniform().name(), "uniform");
        assert_eq!(SkyModel::cie_overcast().name(), "cie-overcast");
        assert_eq!(SkyModel::cie_clear(sun).name(), "cie-clear");
        assert_eq!(
            SkyModel::cie_general(12, sun).unwrap().name(),
            "cie-general type 12"
        );
        let b = SkyModel::blend(SkyModel::cie_overcast(), SkyModel::cie_clear(sun), 0.25).unwrap();
        assert_eq!(
            b.name(),
            "blend of cie-overcast and cie-clear (second weight 0.25)"
        );
    }

    #[test]
    fn luminance_scales_the_distribution() {
        let sun = SunPosition::new(25.0, 250.0);
        let sky = Sky::new(
            SkyModel::cie_general(10, sun).unwrap(),
            Normalisation::ZenithLuminance(4000.0),
            None,
        )
        .unwrap();
        let d = DVec3::new(0.2, -0.4, 0.6).normalize();
        assert_eq!(
            sky.luminance_cd_m2(d),
            4000.0 * sky.model().relative_luminance(d)
        );
        assert_eq!(sky.luminance_cd_m2(DVec3::Z), 4000.0);
        assert_eq!(sky.luminance_cd_m2(-DVec3::Z), 0.0);
    }
}
