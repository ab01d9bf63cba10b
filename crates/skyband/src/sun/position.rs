//! The sun's position from a site and a time: NREL's Solar Position Algorithm
//! (Reda & Andreas 2004, NREL/TP-560-34302, ±0.0003° over −2000…6000), as
//! implemented by the `solar-positioning` crate and wrapped here in the
//! engine's conventions (docs/conventions.md, "Sun and sky angles": azimuth clockwise from north, altitude
//! above the horizon, longitude east-positive), plus a documented clear-sky
//! model for the direct normal illuminance.
//!
//! Time zones are not the engine's business: callers give the instant in UTC
//! ([`UtcTime`]); `skyband-scene` turns a local date-time with an offset or
//! an IANA time zone into one.
//!
//! ```toml
//! [site]
//! latitude = 39.742476                  # degrees, north positive
//! longitude = -105.1786                 # degrees, east positive
//! elevation = 1830.14                   # metres above sea level (default 0)
//! date_time = 2003-10-17T12:30:30-07:00 # or a local date-time with timezone = "America/Denver"
//!
//! [sun]
//! direct_normal_illuminance = "clear-sky"   # or lux
//! ```
//!
//! ```
//! use skyband::sun::position::{solar_position, Site, SpaOptions, UtcTime, Atmosphere};
//! // NREL's worked example (docs/formulas.md §5.2).
//! let site = Site { latitude_deg: 39.742476, longitude_deg: -105.1786, elevation_m: 1830.14 };
//! let t = UtcTime::new(2003, 10, 17, 19, 30, 30.0).unwrap();
//! let opts = SpaOptions {
//!     delta_t_s: Some(67.0),
//!     atmosphere: Some(Atmosphere { pressure_hpa: 820.0, temperature_c: 11.0 }),
//! };
//! let sun = solar_position(&site, &t, &opts).unwrap();
//! assert!((sun.zenith_deg - 50.111622).abs() < 1e-5);
//! assert!((sun.azimuth_deg - 194.340241).abs() < 1e-5);
//! ```

use crate::math;
use solar_positioning::time::JulianDate;
use solar_positioning::{Location, RefractionCorrection, SolarPositions};

use super::SunPosition;

/// Standard sea-level pressure for the refraction correction, hPa (the SPA
/// report's default, ISO 2533 standard atmosphere).
pub const STANDARD_PRESSURE_HPA: f64 = 1013.25;
/// Standard temperature for the refraction correction, °C (ISO 2533).
pub const STANDARD_TEMPERATURE_C: f64 = 15.0;

/// Solid angle of the sun's disc used by gensky for its sun and ground glow,
/// sr (Radiance `gensky.c`: `6e-5` in the ground-glow term;
/// docs/formulas.md §4.3; a 0.5° disc is 5.98e-5 sr).
pub const GENSKY_SUN_SOLID_ANGLE_SR: f64 = 6e-5;
/// Luminance scale of gensky's clear-sky sun, cd/m² (Radiance `gensky.c`:
/// `1.5e9/SUNEFFICACY` W/sr/m², i.e. 1.5e9 cd/m² before the conversion to
/// radiance; docs/formulas.md §4.3).
pub const GENSKY_SUN_LUMINANCE_CD_M2: f64 = 1.5e9;
/// gensky's air-mass correction of the sun: `1.147 − 0.147 / max(sin αs, 0.16)`.
const GENSKY_SUN_A: f64 = 1.147;
const GENSKY_SUN_B: f64 = 0.147;
const GENSKY_SUN_MIN_SIN: f64 = 0.16;

/// A place on the Earth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Degrees, north positive, [−90, 90].
    pub latitude_deg: f64,
    /// Degrees, east positive, [−180, 180].
    pub longitude_deg: f64,
    /// Metres above sea level.
    pub elevation_m: f64,
}

/// A civil instant in UTC (proleptic Gregorian calendar).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UtcTime {
    pub year: i32,
    pub month: u32,
    pub day: u32,
    pub hour: u32,
    pub minute: u32,
    /// Seconds, [0, 60).
    pub second: f64,
}

impl UtcTime {
    /// Checks the ranges (day against the month's length).
    pub fn new(
        year: i32,
        month: u32,
        day: u32,
        hour: u32,
        minute: u32,
        second: f64,
    ) -> Result<Self, PositionError> {
        let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
        let days = match month {
            1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
            4 | 6 | 9 | 11 => 30,
            2 if leap => 29,
            2 => 28,
            _ => 0,
        };
        if days == 0
            || day == 0
            || day > days
            || hour > 23
            || minute > 59
            || !(0.0..60.0).contains(&second)
        {
            return Err(PositionError::InvalidTime(format!(
                "{year:04}-{month:02}-{day:02} {hour:02}:{minute:02}:{second} is not a valid date and time"
            )));
        }
        Ok(Self {
            year,
            month,
            day,
            hour,
            minute,
            second,
        })
    }
}

impl std::fmt::Display for UtcTime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:04}-{:02}-{:02} {:02}:{:02}:{:02} UTC",
            self.year,
            self.month,
            self.day,
            self.hour,
            self.minute,
            self.second.floor() as u32
        )
    }
}

/// Air pressure and temperature for the refraction correction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Atmosphere {
    pub pressure_hpa: f64,
    pub temperature_c: f64,
}

impl Default for Atmosphere {
    fn default() -> Self {
        Self {
            pressure_hpa: STANDARD_PRESSURE_HPA,
            temperature_c: STANDARD_TEMPERATURE_C,
        }
    }
}

/// Options of the SPA calculation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpaOptions {
    /// ΔT = TT − UT1 in seconds; `None` takes the Espenak–Meeus estimate for
    /// the month ([`delta_t_estimate_s`]).
    pub delta_t_s: Option<f64>,
    /// Refraction correction (apparent altitude); `None` gives the true
    /// (geometric, topocentric) altitude.
    pub atmosphere: Option<Atmosphere>,
}

impl Default for SpaOptions {
    /// Estimated ΔT, refraction for the standard atmosphere.
    fn default() -> Self {
        Self {
            delta_t_s: None,
            atmosphere: Some(Atmosphere::default()),
        }
    }
}

/// The result of [`solar_position`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolarAngles {
    /// Topocentric zenith angle, degrees (apparent when refraction is on).
    pub zenith_deg: f64,
    /// Degrees clockwise from north, [0, 360).
    pub azimuth_deg: f64,
    /// The ΔT used, seconds.
    pub delta_t_s: f64,
}

impl SolarAngles {
    pub fn altitude_deg(&self) -> f64 {
        90.0 - self.zenith_deg
    }

    /// As the engine's [`SunPosition`].
    pub fn position(&self) -> SunPosition {
        SunPosition::new(self.altitude_deg(), self.azimuth_deg)
    }
}

/// Why a position could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PositionError {
    #[error("{0}")]
    InvalidTime(String),
    #[error("latitude {0}° is outside [-90, 90]")]
    Latitude(f64),
    #[error("longitude {0}° is outside [-180, 180]")]
    Longitude(f64),
    #[error("{0}")]
    Spa(String),
}

/// ΔT = TT − UT1 (seconds) for the middle of a month: Espenak & Meeus's
/// polynomials (NASA Five Millennium Canon), with the crate's updated fit
/// from 2015 on.
pub fn delta_t_estimate_s(year: i32, month: u32) -> Result<f64, PositionError> {
    solar_positioning::delta_t::estimate_from_date(year, month)
        .map_err(|e| PositionError::Spa(e.to_string()))
}

/// Julian day (UT) of a UTC instant (Meeus ch. 7, proleptic Gregorian).
pub fn julian_day(time: &UtcTime) -> Result<f64, PositionError> {
    let jd = JulianDate::from_utc(
        time.year,
        time.month,
        time.day,
        time.hour,
        time.minute,
        time.second,
        0.0,
    )
    .map_err(|e| PositionError::Spa(e.to_string()))?;
    Ok(jd.julian_date())
}

/// The sun's topocentric position at `site` and `time` by NREL's SPA.
pub fn solar_position(
    site: &Site,
    time: &UtcTime,
    options: &SpaOptions,
) -> Result<SolarAngles, PositionError> {
    if !(site.latitude_deg.is_finite() && (-90.0..=90.0).contains(&site.latitude_deg)) {
        return Err(PositionError::Latitude(site.latitude_deg));
    }
    if !(site.longitude_deg.is_finite() && (-180.0..=180.0).contains(&site.longitude_deg)) {
        return Err(PositionError::Longitude(site.longitude_deg));
    }
    let spa = |e: solar_positioning::Error| PositionError::Spa(e.to_string());
    let delta_t_s = match options.delta_t_s {
        Some(d) => d,
        None => delta_t_estimate_s(time.year, time.month)?,
    };
    let jd = JulianDate::from_utc(
        time.year,
        time.month,
        time.day,
        time.hour,
        time.minute,
        time.second,
        delta_t_s,
    )
    .map_err(spa)?;
    let refraction = options
        .atmosphere
        .map(|a| RefractionCorrection::new(a.pressure_hpa, a.temperature_c))
        .transpose()
        .map_err(spa)?;
    let p = SolarPositions::new()
        .at_from_julian(
            jd,
            Location {
                latitude: site.latitude_deg,
                longitude: site.longitude_deg,
            },
            site.elevation_m,
            refraction,
        )
        .map_err(spa)?;
    Ok(SolarAngles {
        zenith_deg: p.zenith_angle(),
        azimuth_deg: p.azimuth(),
        delta_t_s,
    })
}

/// Direct normal illuminance of a clear sky, lux: Radiance gensky's sun
/// (docs/formulas.md §4.3), `L_sun = 1.5e9 · (1.147 − 0.147 / max(sin αs, 0.16))`
/// cd/m² over a disc of 6e-5 sr, i.e. about 90 klx at a high sun and 79 klx
/// at 30°. gensky divides the luminance by its SUNEFFICACY (208 lm/W) to get
/// radiance; this is the photometric value that division stands for. Zero
/// with the sun at or below the horizon.
pub fn clear_sky_direct_normal_illuminance_lux(altitude_deg: f64) -> f64 {
    if altitude_deg.is_nan() || altitude_deg <= 0.0 {
        return 0.0;
    }
    let s = math::sin(altitude_deg.to_radians()).max(GENSKY_SUN_MIN_SIN);
    GENSKY_SUN_LUMINANCE_CD_M2 * (GENSKY_SUN_A - GENSKY_SUN_B / s) * GENSKY_SUN_SOLID_ANGLE_SR
}

#[cfg(test)]
mod tests {
    use super::*;

    /// NREL SPA worked example (docs/formulas.md §5.2): 2003-10-17 12:30:30
    /// local at UTC−7, ΔT 67 s, 820 hPa, 11 °C, elevation 1830.14 m.
    #[test]
    fn spa_worked_example() {
        let site = Site {
            latitude_deg: 39.742476,
            longitude_deg: -105.1786,
            elevation_m: 1830.14,
        };
        let t = UtcTime::new(2003, 10, 17, 19, 30, 30.0).unwrap();
        assert!((julian_day(&t).unwrap() - 2452930.312847).abs() < 1e-6);
        let opts = SpaOptions {
            delta_t_s: Some(67.0),
            atmosphere: Some(Atmosphere {
                pressure_hpa: 820.0,
                temperature_c: 11.0,
            }),
        };
        let a = solar_position(&site, &t, &opts).unwrap();
        // Printed to 6 decimals: half a unit of the last digit.
        assert!((a.zenith_deg - 50.111622).abs() < 5e-6, "{a:?}");
        assert!((a.azimuth_deg - 194.340241).abs() < 5e-6, "{a:?}");
        let geometric = solar_position(
            &site,
            &t,
            &SpaOptions {
                delta_t_s: Some(67.0),
                atmosphere: None,
            },
        )
        .unwrap();
        assert!((geometric.zenith_deg - 50.127954).abs() < 5e-6);
    }

    /// pvlib SPA vectors of docs/formulas.md §5.4 (ΔT 69 s, 101325 Pa, 12 °C, sea level):
    /// geometric zenith, apparent zenith, azimuth, printed to 4 decimals.
    #[test]
    fn pvlib_vectors() {
        let cases = [
            (2020, 6, 21, 12, 0.0, 0.0, 23.4409, 23.4336, 1.1005),
            (2021, 12, 21, 12, 51.5, -0.12, 74.9404, 74.8796, 180.3245),
            (
                2021, 3, 20, 6, 35.6894, 139.6917, 56.9952, 56.9694, 242.0881,
            ),
            (
                2022, 1, 14, 22, -33.8688, 151.2093, 54.8537, 54.8299, 93.4192,
            ),
            (2019, 7, 1, 21, 69.6492, 18.9553, 85.2697, 85.1023, 335.2037),
        ];
        for (y, m, d, h, lat, lon, zg, za, az) in cases {
            let site = Site {
                latitude_deg: lat,
                longitude_deg: lon,
                elevation_m: 0.0,
            };
            let t = UtcTime::new(y, m, d, h, 0, 0.0).unwrap();
            let geo = solar_position(
                &site,
                &t,
                &SpaOptions {
                    delta_t_s: Some(69.0),
                    atmosphere: None,
                },
            )
            .unwrap();
            let app = solar_position(
                &site,
                &t,
                &SpaOptions {
                    delta_t_s: Some(69.0),
                    atmosphere: Some(Atmosphere {
                        pressure_hpa: 1013.25,
                        temperature_c: 12.0,
                    }),
                },
            )
            .unwrap();
            let tol = 5e-5 + 1e-6;
            assert!((geo.zenith_deg - zg).abs() < tol, "{y}-{m}-{d}: {geo:?}");
            assert!((app.zenith_deg - za).abs() < tol, "{y}-{m}-{d}: {app:?}");
            assert!((geo.azimuth_deg - az).abs() < tol, "{y}-{m}-{d}: {geo:?}");
        }
    }

    /// Meeus ch. 7 Julian days (Gregorian dates of docs/formulas.md §5.3).
    #[test]
    fn julian_days() {
        let cases = [
            ((2000, 1, 1, 12), 2451545.0),
            ((1999, 1, 1, 0), 2451179.5),
            ((1987, 1, 27, 0), 2446822.5),
            ((1987, 6, 19, 12), 2446966.0),
            ((1988, 1, 27, 0), 2447187.5),
            ((1988, 6, 19, 12), 2447332.0),
            ((1900, 1, 1, 0), 2415020.5),
            ((1600, 1, 1, 0), 2305447.5),
            ((1600, 12, 31, 0), 2305812.5),
        ];
        for ((y, m, d, h), jd) in cases {
            let t = UtcTime::new(y, m, d, h, 0, 0.0).unwrap();
            assert_eq!(julian_day(&t).unwrap(), jd, "{y}-{m}-{d}");
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(UtcTime::new(2023, 2, 29, 0, 0, 0.0).is_err());
        assert!(UtcTime::new(2024, 2, 29, 0, 0, 0.0).is_ok());
        assert!(UtcTime::new(2024, 13, 1, 0, 0, 0.0).is_err());
        assert!(UtcTime::new(2024, 1, 1, 24, 0, 0.0).is_err());
        let t = UtcTime::new(2024, 1, 1, 0, 0, 0.0).unwrap();
        let bad = Site {
            latitude_deg: 91.0,
            longitude_deg: 0.0,
            elevation_m: 0.0,
        };
        assert!(solar_position(&bad, &t, &SpaOptions::default()).is_err());
    }

    #[test]
    fn clear_sky_sun_follows_gensky() {
        // 90° → 9e4 · (1.147 − 0.147) = 90 000 lux; below 9.2° the air-mass
        // term is held at sin = 0.16.
        assert!((clear_sky_direct_normal_illuminance_lux(90.0) - 90_000.0).abs() < 1e-6);
        let low = 9e4 * (1.147 - 0.147 / 0.16);
        assert!((clear_sky_direct_normal_illuminance_lux(5.0) - low).abs() < 1e-6);
        assert_eq!(clear_sky_direct_normal_illuminance_lux(-1.0), 0.0);
    }
}
