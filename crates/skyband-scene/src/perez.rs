//! `[sky] model = "perez"`: the Perez all-weather sky from a scene file
//! (docs/scene-reference.md, "Perez sky"; docs/annual.md).
//!
//! ```toml
//! [sky]
//! model = "perez"
//! direct_normal_irradiance = 650.0       # W/m², with
//! diffuse_horizontal_irradiance = 120.0  # W/m²
//! dew_point = 11.0                       # °C, optional (else 2 cm of precipitable water)
//! # or direct_normal_illuminance / diffuse_horizontal_illuminance in lux
//! day_of_year = 172                      # 1..=366, with [sun] altitude and azimuth
//! ```
//!
//! The sun's position is the scene's (`[sun]` or `[site]`); with `[site]`
//! and its date-time the day of the year is that date's (in UTC) and
//! `day_of_year` must not be given. The direct sun gets the Perez direct
//! normal illuminance, unless `[sun] direct_normal_illuminance` is given: an
//! explicit value wins (e.g. 0 for the sky alone), with a warning that says
//! so.

use std::ops::Range;
use std::path::Path;

use skyband::sky::{Perez, PerezInput, Sky};
use skyband::sun::position::UtcTime;
use skyband::sun::{Sun, SunPosition};
use toml::Spanned;

use crate::error::SceneFileError;
use crate::locate::line_of;
use crate::schema::SkyTable;

/// The model name.
pub(crate) const PEREZ: &str = "perez";

/// Where a key is: the scene text and file, for errors.
pub(crate) struct At<'a> {
    pub text: &'a str,
    pub file: &'a Path,
}

impl At<'_> {
    fn invalid(
        &self,
        span: &Range<usize>,
        key: &str,
        message: impl Into<String>,
    ) -> SceneFileError {
        SceneFileError::Invalid {
            file: self.file.to_path_buf(),
            line: line_of(self.text, span.start),
            key: key.to_owned(),
            message: message.into(),
        }
    }

    fn number(
        &self,
        v: &Spanned<f64>,
        key: &str,
        ok: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<f64, SceneFileError> {
        let x = *v.get_ref();
        if x.is_finite() && ok(x) {
            Ok(x)
        } else {
            Err(self.invalid(
                &v.span(),
                key,
                format!("{x} is out of range (expected {expected})"),
            ))
        }
    }
}

/// The Perez-only keys of `[sky]` that are present, with their spans.
fn perez_keys(t: &SkyTable) -> Vec<(&'static str, Range<usize>)> {
    let f = |k: &'static str, v: &Option<Spanned<f64>>| v.as_ref().map(|v| (k, v.span()));
    [
        f("direct_normal_irradiance", &t.direct_normal_irradiance),
        f(
            "diffuse_horizontal_irradiance",
            &t.diffuse_horizontal_irradiance,
        ),
        f("dew_point", &t.dew_point),
        f("direct_normal_illuminance", &t.direct_normal_illuminance),
        f(
            "diffuse_horizontal_illuminance",
            &t.diffuse_horizontal_illuminance,
        ),
        t.day_of_year.as_ref().map(|v| ("day_of_year", v.span())),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// For a sky that is not Perez: its keys must not be there.
pub(crate) fn reject_perez_keys(at: &At<'_>, t: &SkyTable) -> Result<(), SceneFileError> {
    match perez_keys(t).into_iter().next() {
        Some((k, span)) => Err(at.invalid(
            &span,
            &format!("sky.{k}"),
            format!(
                "`{k}` applies only to model = \"perez\" (this sky is \"{}\")",
                t.model.get_ref()
            ),
        )),
        None => Ok(()),
    }
}

/// Day of the year (1..=366) of a UTC date.
pub(crate) fn day_of_year(t: &UtcTime) -> u16 {
    const CUMULATIVE: [u16; 12] = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];
    let leap = (t.year % 4 == 0 && t.year % 100 != 0) || t.year % 400 == 0;
    let m = (t.month.clamp(1, 12) - 1) as usize;
    CUMULATIVE[m] + t.day as u16 + u16::from(leap && m >= 2)
}

/// What `[sky] model = "perez"` builds.
pub(crate) struct PerezSky {
    pub sky: Sky,
    pub description: String,
    /// The direct sun with the Perez direct normal illuminance.
    pub sun: Sun,
}

/// The scene's sun: its position and, if any, the direct sun.
pub(crate) type SceneSun = Option<(SunPosition, Option<Sun>)>;

/// The scene's sky and direct sun under a Perez sky: `sun` is the scene's
/// sun position with its explicit `[sun] direct_normal_illuminance`, if
/// any, which then wins; `warnings` receives the note that it does.
pub(crate) fn scene_sky_and_sun(
    at: &At<'_>,
    table: &Spanned<SkyTable>,
    sun: SceneSun,
    site_day: Option<u16>,
    sun_span: Option<Range<usize>>,
    warnings: &mut Vec<String>,
) -> Result<(Sky, String, SceneSun), SceneFileError> {
    let p = perez_sky(at, table, sun.map(|(pos, _)| pos), site_day)?;
    let explicit = sun.and_then(|(_, s)| s);
    let direct = match explicit {
        Some(s) => {
            let span = sun_span.unwrap_or(table.span());
            warnings.push(format!(
                "{}:{}: sun.direct_normal_illuminance: {} lux given explicitly; it replaces the Perez direct normal illuminance of {:.0} lux",
                at.file.display(),
                line_of(at.text, span.start),
                s.direct_normal_illuminance_lux,
                p.sun.direct_normal_illuminance_lux
            ));
            s
        }
        None => p.sun,
    };
    Ok((p.sky, p.description, Some((direct.position, Some(direct)))))
}

/// Builds the Perez sky of `table` for the scene's sun; `site_day` is the
/// day of the year of `[site] date_time` when the sun comes from it.
pub(crate) fn perez_sky(
    at: &At<'_>,
    table: &Spanned<SkyTable>,
    sun: Option<SunPosition>,
    site_day: Option<u16>,
) -> Result<PerezSky, SceneFileError> {
    let t = table.get_ref();
    let span = table.span();
    let other = [
        ("type", t.sky_type.as_ref().map(|v| v.span())),
        (
            "zenith_luminance",
            t.zenith_luminance.as_ref().map(|v| v.span()),
        ),
        (
            "horizontal_illuminance",
            t.horizontal_illuminance.as_ref().map(|v| v.span()),
        ),
        ("weight", t.weight.as_ref().map(|v| v.span())),
        ("first", t.first.as_ref().map(|v| v.span())),
        ("second", t.second.as_ref().map(|v| v.span())),
    ];
    if let Some((k, Some(s))) = other.into_iter().find(|(_, s)| s.is_some()) {
        return Err(at.invalid(
            &s,
            &format!("sky.{k}"),
            format!("`{k}` does not apply to model = \"perez\": its level is the diffuse horizontal value"),
        ));
    }
    let Some(sun) = sun else {
        return Err(at.invalid(
            &t.model.span(),
            "sky.model",
            "sky model \"perez\" needs the sun's position: add a [sun] table with altitude and azimuth, or [site] with date_time",
        ));
    };
    let day = match (site_day, &t.day_of_year) {
        (Some(_), Some(d)) => {
            return Err(at.invalid(
                &d.span(),
                "sky.day_of_year",
                "the day follows from [site] date_time: remove day_of_year",
            ))
        }
        (Some(d), None) => d,
        (None, Some(d)) => {
            let v = *d.get_ref();
            if !(1..=366).contains(&v) {
                return Err(at.invalid(&d.span(), "sky.day_of_year", format!("{v} is out of range (expected 1..=366)")));
            }
            v as u16
        }
        (None, None) => {
            return Err(at.invalid(
                &span,
                "sky.day_of_year",
                "missing: model = \"perez\" with [sun] altitude and azimuth needs the day of the year, 1..=366 (for the extraterrestrial irradiance)",
            ))
        }
    };
    let (input, units) = input(at, t, &span)?;
    let dew_point = t
        .dew_point
        .as_ref()
        .map(|d| {
            at.number(
                d,
                "sky.dew_point",
                |v| (-70.0..=70.0).contains(&v),
                "°C in [-70, 70]",
            )
        })
        .transpose()?;
    let engine = |source| SceneFileError::Sky {
        file: at.file.to_path_buf(),
        line: line_of(at.text, span.start),
        key: "sky".to_owned(),
        source,
    };
    let perez = Perez::new(sun, day, input, dew_point).map_err(engine)?;
    let c = *perez.conditions();
    let direct = perez.direct_sun();
    let sky = perez.sky().map_err(engine)?;
    let description = format!(
        "Perez sky from {units} (day {day}, clearness {:.3}, brightness {:.3}, bin {}), zenith luminance {:.0} cd/m², \
         unobstructed horizontal illuminance {:.0} lux; Perez direct normal illuminance {:.0} lux",
        c.clearness,
        c.brightness,
        c.bin,
        sky.zenith_luminance_cd_m2(),
        sky.horizontal_illuminance_lux(),
        c.direct_normal_lux
    );
    Ok(PerezSky {
        sky,
        description,
        sun: direct,
    })
}

/// The irradiance or the illuminance pair, exactly one of them.
fn input(
    at: &At<'_>,
    t: &SkyTable,
    span: &Range<usize>,
) -> Result<(PerezInput, &'static str), SceneFileError> {
    let irr = (
        &t.direct_normal_irradiance,
        &t.diffuse_horizontal_irradiance,
    );
    let ill = (
        &t.direct_normal_illuminance,
        &t.diffuse_horizontal_illuminance,
    );
    let any_irr = irr.0.is_some() || irr.1.is_some();
    let any_ill = ill.0.is_some() || ill.1.is_some();
    if any_irr && any_ill {
        let s = ill
            .0
            .as_ref()
            .or(ill.1.as_ref())
            .map(|v| v.span())
            .unwrap_or(span.clone());
        return Err(at.invalid(
            &s,
            "sky",
            "give the irradiance pair or the illuminance pair, not both",
        ));
    }
    let pair = |(dn, dh): (&Option<Spanned<f64>>, &Option<Spanned<f64>>),
                kdn: &str,
                kdh: &str,
                unit: &str| {
        let missing = |k: &str| {
            at.invalid(
                span,
                &format!("sky.{k}"),
                format!("missing: model = \"perez\" needs {kdn} and {kdh} ({unit})"),
            )
        };
        let dn = dn.as_ref().ok_or_else(|| missing(kdn))?;
        let dh = dh.as_ref().ok_or_else(|| missing(kdh))?;
        let dn = at.number(
            dn,
            &format!("sky.{kdn}"),
            |v| v >= 0.0,
            &format!("{unit} ≥ 0"),
        )?;
        let dh = at.number(
            dh,
            &format!("sky.{kdh}"),
            |v| v > 0.0,
            &format!("{unit} > 0"),
        )?;
        Ok::<_, SceneFileError>((dn, dh))
    };
    if any_ill {
        let (dn, dh) = pair(
            ill,
            "direct_normal_illuminance",
            "diffuse_horizontal_illuminance",
            "lux",
        )?;
        Ok((
            PerezInput::Illuminance {
                direct_normal_lux: dn,
                diffuse_horizontal_lux: dh,
            },
            "illuminance",
        ))
    } else {
        let (dn, dh) = pair(
            irr,
            "direct_normal_irradiance",
            "diffuse_horizontal_irradiance",
            "W/m²",
        )?;
        Ok((
            PerezInput::Irradiance {
                direct_normal_w_m2: dn,
                diffuse_horizontal_w_m2: dh,
            },
            "irradiance",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn day_of_year_of_dates() {
        let d = |y, m, d| day_of_year(&UtcTime::new(y, m, d, 12, 0, 0.0).unwrap());
        assert_eq!(d(2023, 1, 1), 1);
        assert_eq!(d(2023, 3, 1), 60);
        assert_eq!(d(2024, 3, 1), 61);
        assert_eq!(d(2023, 6, 21), 172);
        assert_eq!(d(2024, 12, 31), 366);
    }
}
