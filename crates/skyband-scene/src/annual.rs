//! The year of a weather file as the engine's hourly daylight: for every
//! hour of an EPW file, the sun at the middle of the hour (the hour stands
//! for the interval ending at its time stamp, docs/annual.md) by NREL's SPA
//! at the site, and the Perez all-weather sky and direct sun of that hour's
//! direct normal and diffuse horizontal irradiance (with its dew point).

use skyband::annual::HourLight;
use skyband::sky::{Perez, PerezInput};
use skyband::sun::position::{solar_position, Site, SpaOptions, UtcTime};
use skyband::sun::SunPosition;
use skyband_weather::Weather;

/// The daylight of every hour of a weather year.
#[derive(Clone, Debug)]
pub struct AnnualDaylight {
    pub hours: Vec<HourLight>,
    /// Per hour, the diffuse horizontal illuminance of the sky, lux (0 in the
    /// dark, NaN where the weather file has no value): the ranking of
    /// EN 17037's daylight hours.
    pub diffuse_horizontal_lux: Vec<f64>,
    /// Per hour, whether the weather file gave the irradiances.
    pub valid: Vec<bool>,
    /// The sun of every hour (also below the horizon).
    pub suns: Vec<SunPosition>,
}

/// Why a year's daylight cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum AnnualDaylightError {
    #[error("{file}: hour {hour} ({stamp}): {message}")]
    Hour {
        file: String,
        hour: usize,
        stamp: String,
        message: String,
    },
}

/// The daylight of each hour of `weather` at `site`.
pub fn annual_daylight(
    weather: &Weather,
    site: &Site,
    options: &SpaOptions,
) -> Result<AnnualDaylight, AnnualDaylightError> {
    let n = weather.records().len();
    let mut out = AnnualDaylight {
        hours: Vec::with_capacity(n),
        diffuse_horizontal_lux: Vec::with_capacity(n),
        valid: Vec::with_capacity(n),
        suns: Vec::with_capacity(n),
    };
    for hour in weather.hours() {
        let fail = |message: String| AnnualDaylightError::Hour {
            file: weather.source().to_owned(),
            hour: hour.index + 1,
            stamp: hour.local_standard_end().to_string(),
            message,
        };
        let t = hour.utc_midpoint();
        let utc = UtcTime::new(
            i32::from(t.year()),
            t.month() as u32,
            t.day() as u32,
            t.hour() as u32,
            t.minute() as u32,
            f64::from(t.second()),
        )
        .map_err(|e| fail(e.to_string()))?;
        let sun = solar_position(site, &utc, options)
            .map_err(|e| fail(e.to_string()))?
            .position();
        out.suns.push(sun);
        let r = hour.record;
        let (Some(dni), Some(dhi)) = (r.direct_normal_w_m2, r.diffuse_horizontal_w_m2) else {
            out.hours.push(HourLight::default());
            out.diffuse_horizontal_lux.push(f64::NAN);
            out.valid.push(false);
            continue;
        };
        out.valid.push(true);
        if sun.altitude_deg <= 0.0 || dhi <= 0.0 {
            out.hours.push(HourLight::default());
            out.diffuse_horizontal_lux.push(0.0);
            continue;
        }
        let input = PerezInput::Irradiance {
            direct_normal_w_m2: dni.max(0.0),
            diffuse_horizontal_w_m2: dhi,
        };
        let perez = Perez::new(sun, hour.day_of_year(), input, r.dew_point_c)
            .map_err(|e| fail(e.to_string()))?;
        let direct = perez.direct_sun();
        let sky = perez.sky().map_err(|e| fail(e.to_string()))?;
        out.diffuse_horizontal_lux
            .push(sky.horizontal_illuminance_lux());
        let sun = (direct.direct_normal_illuminance_lux > 0.0).then_some(direct);
        out.hours.push(HourLight {
            sky: Some(sky),
            sun,
        });
    }
    Ok(out)
}
