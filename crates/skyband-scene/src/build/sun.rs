//! `[sun]`: the sun's position (given, or from `[site]`) and its direct
//! normal illuminance.

use skyband::sun::position::clear_sky_direct_normal_illuminance_lux;
use skyband::sun::{Sun, SunPosition};
use toml::Spanned;

use super::{Ctx, Result};
use crate::schema::{NumberOrWord, SunTable};
use crate::site::SiteSpec;

/// `[sun] direct_normal_illuminance = "clear-sky"`: gensky's clear-sky sun
/// (see `skyband::sun::position::clear_sky_direct_normal_illuminance_lux`).
const CLEAR_SKY_SUN: &str = "clear-sky";

impl Ctx<'_> {
    pub(super) fn sun(
        &mut self,
        table: Option<&Spanned<SunTable>>,
        site: Option<&SiteSpec>,
    ) -> Result<Option<(SunPosition, Option<Sun>)>> {
        let from_site = site.and_then(|s| s.sun).map(|a| a.position());
        let Some(table) = table else {
            return Ok(from_site.map(|p| (p, None)));
        };
        let t = table.get_ref();
        let position = match from_site {
            Some(p) => {
                for (v, k) in [(&t.altitude, "sun.altitude"), (&t.azimuth, "sun.azimuth")] {
                    if let Some(v) = v {
                        return Err(self.invalid(
                            &v.span(),
                            k,
                            "the sun's position follows from [site] date_time: remove altitude and azimuth",
                        ));
                    }
                }
                p
            }
            None => {
                fn need<'v>(
                    ctx: &Ctx<'_>,
                    table: &Spanned<SunTable>,
                    v: &'v Option<Spanned<f64>>,
                    k: &str,
                ) -> Result<&'v Spanned<f64>> {
                    v.as_ref().ok_or_else(|| {
                        ctx.invalid(
                            &table.span(),
                            k,
                            "missing: give the sun's altitude and azimuth, or [site] with date_time",
                        )
                    })
                }
                let altitude = self.number(
                    need(self, table, &t.altitude, "sun.altitude")?,
                    "sun.altitude",
                    |a| (-90.0..=90.0).contains(&a),
                    "degrees in [-90, 90]",
                )?;
                let azimuth = self.number(
                    need(self, table, &t.azimuth, "sun.azimuth")?,
                    "sun.azimuth",
                    |_| true,
                    "degrees clockwise from north",
                )?;
                SunPosition::new(altitude, azimuth)
            }
        };
        let altitude = position.altitude_deg;
        let sun = match &t.direct_normal_illuminance {
            Some(e) => {
                let key = "sun.direct_normal_illuminance";
                let lux = match e.get_ref() {
                    NumberOrWord::Number(v) => {
                        let v = Spanned::new(e.span(), *v);
                        self.number(&v, key, |e| e >= 0.0, "lux ≥ 0, or \"clear-sky\"")?
                    }
                    NumberOrWord::Word(w) if w == CLEAR_SKY_SUN => {
                        clear_sky_direct_normal_illuminance_lux(altitude)
                    }
                    NumberOrWord::Word(w) => {
                        return Err(self.invalid(
                            &e.span(),
                            key,
                            format!(
                            "unknown direct-sun model {w:?} (expected lux, or \"{CLEAR_SKY_SUN}\")"
                        ),
                        ))
                    }
                };
                let span = t.altitude.as_ref().map_or(e.span(), |a| a.span());
                if altitude <= 0.0 && lux > 0.0 {
                    self.warn(
                        &span,
                        "sun.altitude",
                        format!("the sun is at or below the horizon (altitude {altitude}°): no direct sun"),
                    );
                }
                Some(Sun {
                    position,
                    direct_normal_illuminance_lux: lux,
                })
            }
            None => None,
        };
        Ok(Some((position, sun)))
    }
}
