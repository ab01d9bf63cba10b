//! `[site]`: place and time, and the sun they give (see `crate::site`).

use std::ops::Range;

use skyband::sun::position::{Site, SpaOptions};
use toml::Spanned;

use super::{Ctx, Result};
use crate::schema::SiteTable;
use crate::site::{atmosphere, site_sun, to_utc, CivilDateTime, SiteSpec, SiteTime};

impl Ctx<'_> {
    pub(super) fn site(&self, table: &Spanned<SiteTable>) -> Result<SiteSpec> {
        let t = table.get_ref();
        let opt = |v: &Option<Spanned<f64>>,
                   key: &str,
                   ok: fn(f64) -> bool,
                   expected: &str|
         -> Result<Option<f64>> {
            v.as_ref()
                .map(|v| self.number(v, key, ok, expected))
                .transpose()
        };
        let latitude = self.number(
            &t.latitude,
            "site.latitude",
            |v| (-90.0..=90.0).contains(&v),
            "degrees in [-90, 90], north positive",
        )?;
        let longitude = self.number(
            &t.longitude,
            "site.longitude",
            |v| (-180.0..=180.0).contains(&v),
            "degrees in [-180, 180], east positive",
        )?;
        let elevation = opt(
            &t.elevation,
            "site.elevation",
            |v| (-1000.0..=10_000.0).contains(&v),
            "metres above sea level, -1000..=10000",
        )?;
        let pressure = opt(
            &t.pressure,
            "site.pressure",
            |v| v > 0.0 && v <= 2000.0,
            "hPa in (0, 2000]",
        )?;
        let temperature = opt(
            &t.temperature,
            "site.temperature",
            |v| v > -273.15 && v <= 100.0,
            "°C in (-273.15, 100]",
        )?;
        let delta_t = opt(&t.delta_t, "site.delta_t", |_| true, "seconds")?;
        let utc_offset = opt(
            &t.utc_offset,
            "site.utc_offset",
            |v| v.abs() <= 25.0,
            "hours in [-25, 25]",
        )?;
        let timezone = t.timezone.as_ref();
        let time = match &t.date_time {
            None => {
                if let Some(z) = timezone {
                    return Err(self.invalid(
                        &z.span(),
                        "site.timezone",
                        "a time zone needs date_time",
                    ));
                }
                if let Some(o) = &t.utc_offset {
                    return Err(self.invalid(
                        &o.span(),
                        "site.utc_offset",
                        "a UTC offset needs date_time",
                    ));
                }
                None
            }
            Some(dt) => {
                let at = |key: &str, span: &Range<usize>, m: String| self.invalid(span, key, m);
                let civil = CivilDateTime::from_toml(&dt.get_ref().0)
                    .map_err(|m| at("site.date_time", &dt.span(), m))?;
                let (utc, local) =
                    to_utc(&civil, timezone.map(|z| z.get_ref().as_str()), utc_offset).map_err(
                        |m| match (timezone, m.starts_with("unknown time zone")) {
                            (Some(z), true) => at("site.timezone", &z.span(), m),
                            _ => at("site.date_time", &dt.span(), m),
                        },
                    )?;
                Some(SiteTime { local, utc })
            }
        };
        let span = t.date_time.as_ref().map_or(table.span(), |d| d.span());
        site_sun(
            Site {
                latitude_deg: latitude,
                longitude_deg: longitude,
                elevation_m: elevation.unwrap_or(0.0),
            },
            time,
            SpaOptions {
                delta_t_s: delta_t,
                atmosphere: Some(atmosphere(pressure, temperature)),
            },
        )
        .map_err(|e| self.invalid(&span, "site.date_time", e.to_string()))
    }
}
