//! The year of a weather file as the engine's hourly daylight: for every
//! hour of an EPW file, the sun at the middle of the hour (the hour stands
//! for the interval ending at its time stamp, docs/annual.md) by NREL's SPA
//! at the site, and the Perez all-weather sky and direct sun of that hour's
//! direct normal and diffuse horizontal irradiance (with its dew point).

use rayon::prelude::*;
use skyband::annual::HourLight;
use skyband::sky::{Perez, PerezInput};
use skyband::sun::position::{solar_position, Site, SpaOptions, UtcTime};
use skyband::sun::SunPosition;
use skyband_weather::{Hour, Weather};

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

/// The daylight of each hour of `weather` at `site`, the hours computed in
/// parallel (each on its own: the same result at any thread count; an
/// error names the first hour that fails).
pub fn annual_daylight(
    weather: &Weather,
    site: &Site,
    options: &SpaOptions,
) -> Result<AnnualDaylight, AnnualDaylightError> {
    let hours: Vec<Hour<'_>> = weather.hours().collect();
    let per_hour: Vec<Result<HourDaylight, AnnualDaylightError>> = hours
        .par_iter()
        .map(|hour| hour_daylight(weather, site, options, hour))
        .collect();
    let n = hours.len();
    let mut out = AnnualDaylight {
        hours: Vec::with_capacity(n),
        diffuse_horizontal_lux: Vec::with_capacity(n),
        valid: Vec::with_capacity(n),
        suns: Vec::with_capacity(n),
    };
    for hour in per_hour {
        let hour = hour?;
        out.hours.push(hour.light);
        out.diffuse_horizontal_lux.push(hour.diffuse_horizontal_lux);
        out.valid.push(hour.valid);
        out.suns.push(hour.sun);
    }
    Ok(out)
}

/// One hour of [`AnnualDaylight`].
struct HourDaylight {
    light: HourLight,
    diffuse_horizontal_lux: f64,
    valid: bool,
    sun: SunPosition,
}

/// The sun, sky and direct sun of one hour of `weather`.
fn hour_daylight(
    weather: &Weather,
    site: &Site,
    options: &SpaOptions,
    hour: &Hour<'_>,
) -> Result<HourDaylight, AnnualDaylightError> {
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
    let dark = |diffuse_horizontal_lux: f64, valid: bool| HourDaylight {
        light: HourLight::default(),
        diffuse_horizontal_lux,
        valid,
        sun,
    };
    let r = hour.record;
    let (Some(dni), Some(dhi)) = (r.direct_normal_w_m2, r.diffuse_horizontal_w_m2) else {
        return Ok(dark(f64::NAN, false));
    };
    if sun.altitude_deg <= 0.0 || dhi <= 0.0 {
        return Ok(dark(0.0, true));
    }
    let input = PerezInput::Irradiance {
        direct_normal_w_m2: dni.max(0.0),
        diffuse_horizontal_w_m2: dhi,
    };
    let perez = Perez::new(sun, hour.day_of_year(), input, r.dew_point_c)
        .map_err(|e| fail(e.to_string()))?;
    let direct = perez.direct_sun();
    let sky = perez.sky().map_err(|e| fail(e.to_string()))?;
    Ok(HourDaylight {
        diffuse_horizontal_lux: sky.horizontal_illuminance_lux(),
        light: HourLight {
            sky: Some(sky),
            sun: (direct.direct_normal_illuminance_lux > 0.0).then_some(direct),
        },
        valid: true,
        sun,
    })
}
