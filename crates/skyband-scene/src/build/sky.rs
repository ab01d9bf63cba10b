//! `[sky]`: the sky model (with its blend components `[sky.first]`,
//! `[sky.second]`) and its absolute level.

use std::ops::Range;

use skyband::sky::{
    Normalisation, Sky, SkyError, SkyModel, MAX_HORIZONTAL_ILLUMINANCE_LUX, MAX_LUMINANCE_CD_M2,
};
use skyband::sun::SunPosition;
use toml::Spanned;

use super::{Ctx, Result};
use crate::error::SceneFileError;
use crate::perez::{reject_perez_keys, At, PEREZ};
use crate::schema::{SkyModelKeys, SkyTable};

pub(crate) const SKY_MODELS: &str = "uniform, cie-overcast, cie-clear, cie-general, blend, perez";

/// CIE general sky types: ISO 15469:2004 / CIE S 011 types 1–15, and 16 for
/// the CIE traditional overcast sky (Moon & Spencer 1942).
const SKY_TYPES: std::ops::RangeInclusive<i64> = 1..=16;

impl Ctx<'_> {
    pub(super) fn sky(
        &self,
        table: &Spanned<SkyTable>,
        sun: Option<SunPosition>,
    ) -> Result<(Sky, String)> {
        let t = table.get_ref();
        reject_perez_keys(
            &At {
                text: self.text,
                file: self.file,
            },
            t,
        )?;
        let (model, model_description) =
            self.sky_model("sky", &table.span(), t.model_keys(), sun)?;
        let (normalisation, how) = match (&t.zenith_luminance, &t.horizontal_illuminance) {
            (Some(_), Some(h)) => {
                return Err(self.invalid(
                    &h.span(),
                    "sky.horizontal_illuminance",
                    "give zenith_luminance or horizontal_illuminance, not both",
                ))
            }
            (Some(z), None) => (
                Normalisation::ZenithLuminance(self.number(
                    z,
                    "sky.zenith_luminance",
                    |z| z > 0.0 && z <= MAX_LUMINANCE_CD_M2,
                    "cd/m² > 0, at most 1e10 (the solar disc is about 1.6e9)",
                )?),
                "zenith luminance given",
            ),
            (None, Some(h)) => (
                Normalisation::HorizontalIlluminance(self.number(
                    h,
                    "sky.horizontal_illuminance",
                    |h| h > 0.0 && h <= MAX_HORIZONTAL_ILLUMINANCE_LUX,
                    "lux > 0, at most π·1e10",
                )?),
                "horizontal illuminance given",
            ),
            (None, None) => {
                if sun.is_none() {
                    return Err(self.invalid(
                        &table.span(),
                        "sky",
                        "the sky has no level: give zenith_luminance (cd/m²) or horizontal_illuminance (lux), \
                         or a [sun] table so that the level follows from the solar altitude",
                    ));
                }
                (Normalisation::SolarAltitude, "from the solar altitude")
            }
        };
        let sky = Sky::new(model, normalisation, sun).map_err(|source| SceneFileError::Sky {
            file: self.file.to_path_buf(),
            line: self.line(&table.span()),
            key: "sky".to_owned(),
            source,
        })?;
        let description = format!(
            "{model_description} sky, zenith luminance {:.0} cd/m² ({how}), unobstructed horizontal illuminance {:.0} lux",
            sky.zenith_luminance_cd_m2(),
            sky.horizontal_illuminance_lux()
        );
        Ok((sky, description))
    }
    /// The relative sky model of `[sky]` or of a blend component at `key`.
    fn sky_model(
        &self,
        key: &str,
        table_span: &Range<usize>,
        t: SkyModelKeys<'_>,
        sun: Option<SunPosition>,
    ) -> Result<(SkyModel, String)> {
        let name = t.model.get_ref().as_str();
        self.sky_keys_of_other_models(key, &t)?;
        match name {
            "uniform" => Ok((SkyModel::uniform(), "uniform".to_owned())),
            "cie-overcast" => Ok((SkyModel::cie_overcast(), "CIE overcast".to_owned())),
            "cie-clear" => {
                let position = self.sky_needs_sun(key, &t, "\"cie-clear\"", sun)?;
                Ok((SkyModel::cie_clear(position), "CIE clear".to_owned()))
            }
            "cie-general" => self.cie_general_sky(key, table_span, &t, sun),
            "blend" => self.blend_sky(key, table_span, &t, sun),
            PEREZ => Err(self.invalid(
                &t.model.span(),
                &format!("{key}.model"),
                "model = \"perez\" is a whole sky with its own level: use it as [sky] itself, not inside a blend",
            )),
            other => Err(self.invalid(
                &t.model.span(),
                &format!("{key}.model"),
                format!("unknown sky model {other:?} (expected one of: {SKY_MODELS})"),
            )),
        }
    }

    /// Keys that belong to other models than the one named are errors.
    fn sky_keys_of_other_models(&self, key: &str, t: &SkyModelKeys<'_>) -> Result<()> {
        let name = t.model.get_ref().as_str();
        let only =
            |present: bool, span: Option<Range<usize>>, k: &str, model: &str| -> Result<()> {
                match (present, span) {
                    (true, Some(span)) => Err(self.invalid(
                        &span,
                        &format!("{key}.{k}"),
                        format!(
                            "`{k}` applies only to model = \"{model}\" (this sky is \"{name}\")"
                        ),
                    )),
                    _ => Ok(()),
                }
            };
        let is_general = name == "cie-general";
        let is_blend = name == "blend";
        only(
            !is_general,
            t.sky_type.map(|v| v.span()),
            "type",
            "cie-general",
        )?;
        only(!is_blend, t.weight.map(|v| v.span()), "weight", "blend")?;
        only(!is_blend, t.first.map(|v| v.span()), "first", "blend")?;
        only(!is_blend, t.second.map(|v| v.span()), "second", "blend")?;
        Ok(())
    }

    /// The sun's position for a model that needs it (`what` names the model).
    fn sky_needs_sun(
        &self,
        key: &str,
        t: &SkyModelKeys<'_>,
        what: &str,
        sun: Option<SunPosition>,
    ) -> Result<SunPosition> {
        sun.ok_or_else(|| {
            self.invalid(
                &t.model.span(),
                &format!("{key}.model"),
                format!("sky model {what} needs the sun's position: add a [sun] table with altitude and azimuth"),
            )
        })
    }

    /// Turns the engine's refusal of a sky into an error at `span`, `k`.
    fn sky_engine_error<'s>(
        &'s self,
        span: &Range<usize>,
        k: &str,
    ) -> impl FnOnce(SkyError) -> SceneFileError + 's {
        let line = self.line(span);
        let k = k.to_owned();
        move |source| SceneFileError::Sky {
            file: self.file.to_path_buf(),
            line,
            key: k,
            source,
        }
    }

    /// `model = "cie-general"` with its `type`.
    fn cie_general_sky(
        &self,
        key: &str,
        table_span: &Range<usize>,
        t: &SkyModelKeys<'_>,
        sun: Option<SunPosition>,
    ) -> Result<(SkyModel, String)> {
        let type_key = format!("{key}.type");
        let Some(sky_type) = t.sky_type else {
            return Err(self.invalid(
                table_span,
                &type_key,
                "missing: model = \"cie-general\" needs a type, 1..=16 (ISO 15469 types 1-15, 16 = CIE traditional overcast)",
            ));
        };
        let v = *sky_type.get_ref();
        if !SKY_TYPES.contains(&v) {
            return Err(self.invalid(
                &sky_type.span(),
                &type_key,
                format!("invalid sky type {v} (expected 1..=16: ISO 15469 types 1-15, 16 = CIE traditional overcast)"),
            ));
        }
        let position = self.sky_needs_sun(key, t, "\"cie-general\"", sun)?;
        let model = SkyModel::cie_general(v as u8, position)
            .map_err(self.sky_engine_error(&sky_type.span(), &type_key))?;
        Ok((model, format!("CIE general type {v}")))
    }

    /// `model = "blend"` of `[KEY.first]` and `[KEY.second]` with its `weight`.
    fn blend_sky(
        &self,
        key: &str,
        table_span: &Range<usize>,
        t: &SkyModelKeys<'_>,
        sun: Option<SunPosition>,
    ) -> Result<(SkyModel, String)> {
        let missing = |k: &str, what: &str| {
            self.invalid(
                table_span,
                &format!("{key}.{k}"),
                format!("missing: model = \"blend\" needs {what}"),
            )
        };
        let first = t
            .first
            .ok_or_else(|| missing("first", "a [sky.first] table"))?;
        let second = t
            .second
            .ok_or_else(|| missing("second", "a [sky.second] table"))?;
        let weight = t
            .weight
            .ok_or_else(|| missing("weight", "the weight of [sky.second], in [0, 1]"))?;
        let w = self.number(
            weight,
            &format!("{key}.weight"),
            |w| (0.0..=1.0).contains(&w),
            "a weight in [0, 1]",
        )?;
        let (a, a_desc) = self.sky_model(
            &format!("{key}.first"),
            &first.span(),
            first.get_ref().model_keys(),
            sun,
        )?;
        let (b, b_desc) = self.sky_model(
            &format!("{key}.second"),
            &second.span(),
            second.get_ref().model_keys(),
            sun,
        )?;
        let model = SkyModel::blend(a, b, w).map_err(self.sky_engine_error(table_span, key))?;
        Ok((
            model,
            format!(
                "blend of {:.0}% {a_desc} and {:.0}% {b_desc}",
                100.0 * (1.0 - w),
                100.0 * w
            ),
        ))
    }
}
