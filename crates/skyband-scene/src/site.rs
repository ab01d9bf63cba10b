//! `[site]`: where and when, and the sun that follows from them.
//!
//! ```toml
//! [site]
//! latitude = 34.3853                       # degrees, north positive
//! longitude = 132.4553                     # degrees, east positive
//! elevation = 10.0                         # metres (default 0)
//! date_time = 1986-08-18T14:00:00+09:00    # a TOML date-time with its UTC offset, or
//! # date_time = 1986-08-18T14:00:00        # a local one, with
//! # timezone = "Asia/Tokyo"                # an IANA time zone (daylight saving applies), or
//! # utc_offset = 9.0                       # a fixed offset in hours
//! pressure = 1013.25                       # hPa, for refraction (default 1013.25)
//! temperature = 15.0                       # °C, for refraction (default 15)
//! delta_t = 69.0                           # TT − UT1, s (default: Espenak–Meeus estimate)
//! ```
//!
//! The date-time may also be written as a string in the same RFC 3339 form.
//! A local time that a daylight-saving change skips or repeats is taken as
//! `jiff` does by default ("compatible": the later of a gap, the earlier of
//! a fold). The sun's position is computed by NREL's SPA
//! ([`skyband::sun::position`]); it drives both the sky's sun (clear and
//! general skies, the solar-altitude level) and the direct sun.

use jiff::civil::DateTime;
use jiff::tz::{Offset, TimeZone};
use skyband::sun::position::{
    solar_position, Atmosphere, PositionError, Site, SolarAngles, SpaOptions, UtcTime,
};

/// Seconds per hour, for `utc_offset`.
const SECONDS_PER_HOUR: f64 = 3600.0;

/// A site, its time and the resulting sun, as read from `[site]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SiteSpec {
    pub site: Site,
    /// The instant, when `date_time` is given.
    pub time: Option<SiteTime>,
    pub options: SpaOptions,
    /// The sun at that instant (apparent, with refraction).
    pub sun: Option<SolarAngles>,
}

/// A local date-time and the instant it stands for.
#[derive(Clone, Debug, PartialEq)]
pub struct SiteTime {
    /// The local date-time with its offset (and zone), RFC 3339/9557 style.
    pub local: String,
    pub utc: UtcTime,
}

/// The parts of a TOML date-time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CivilDateTime {
    pub year: i32,
    pub month: u32,
    pub day: u32,
    pub hour: u32,
    pub minute: u32,
    pub second: u32,
    pub nanosecond: u32,
    /// UTC offset in minutes, if the date-time has one.
    pub offset_minutes: Option<i32>,
}

impl CivilDateTime {
    /// From a TOML date-time; it must have a date and a time.
    pub fn from_toml(dt: &toml::value::Datetime) -> Result<Self, String> {
        let (Some(d), Some(t)) = (dt.date, dt.time) else {
            return Err(format!(
                "{dt} is not a date and time (expected e.g. 2024-06-21T14:00:00+02:00)"
            ));
        };
        Ok(Self {
            year: d.year as i32,
            month: d.month as u32,
            day: d.day as u32,
            hour: t.hour as u32,
            minute: t.minute as u32,
            second: t.second.unwrap_or(0) as u32,
            nanosecond: t.nanosecond.unwrap_or(0),
            offset_minutes: dt.offset.map(|o| match o {
                toml::value::Offset::Z => 0,
                toml::value::Offset::Custom { minutes } => minutes as i32,
            }),
        })
    }

    /// From text such as `2003-10-17T12:30:30-07:00` (RFC 3339; the offset
    /// may be left out).
    pub fn parse(text: &str) -> Result<Self, String> {
        let dt: toml::value::Datetime = text
            .trim()
            .parse()
            .map_err(|e| format!("{text:?} is not a date-time: {e}"))?;
        Self::from_toml(&dt)
    }
}

/// Turns a local date-time into UTC: by its own offset, or else by
/// `timezone` (IANA name) or `utc_offset_h` (hours). Exactly one of the three
/// must be there. Returns the instant and a description of the local time.
pub fn to_utc(
    dt: &CivilDateTime,
    timezone: Option<&str>,
    utc_offset_h: Option<f64>,
) -> Result<(UtcTime, String), String> {
    let tz = match (dt.offset_minutes, timezone, utc_offset_h) {
        (Some(m), None, None) => TimeZone::fixed(
            Offset::from_seconds(m * 60).map_err(|e| format!("bad UTC offset: {e}"))?,
        ),
        (None, Some(name), None) => TimeZone::get(name).map_err(|e| {
            format!("unknown time zone {name:?} ({e}); use an IANA name such as \"Europe/Paris\"")
        })?,
        (None, None, Some(h)) => {
            let secs = (h * SECONDS_PER_HOUR).round();
            if !(h.is_finite() && secs.abs() < 26.0 * SECONDS_PER_HOUR) {
                return Err(format!(
                    "utc_offset {h} h is out of range (expected −25…25)"
                ));
            }
            TimeZone::fixed(
                Offset::from_seconds(secs as i32).map_err(|e| format!("bad UTC offset: {e}"))?,
            )
        }
        (None, None, None) => {
            return Err(
                "a local date-time needs a time zone: add an offset (…T14:00:00+02:00), \
                 timezone = \"Area/City\" or utc_offset = hours"
                    .to_owned(),
            )
        }
        _ => {
            return Err(
                "give the UTC offset once: in date_time, or timezone, or utc_offset".to_owned(),
            )
        }
    };
    let civil = DateTime::new(
        dt.year as i16,
        dt.month as i8,
        dt.day as i8,
        dt.hour as i8,
        dt.minute as i8,
        dt.second as i8,
        dt.nanosecond as i32,
    )
    .map_err(|e| format!("not a valid date and time: {e}"))?;
    let zoned = civil
        .to_zoned_datetime(tz)
        .map_err(|e| format!("cannot place the date-time in its time zone: {e}"))?;
    let utc = zoned.with_time_zone(TimeZone::UTC).datetime();
    let time = UtcTime::new(
        utc.year() as i32,
        utc.month() as u32,
        utc.day() as u32,
        utc.hour() as u32,
        utc.minute() as u32,
        utc.second() as f64 + utc.subsec_nanosecond() as f64 * 1e-9,
    )
    .map_err(|e| e.to_string())?;
    Ok((time, zoned.to_string()))
}

/// The site and, with a time, the sun: SPA with the given options.
pub fn site_sun(
    site: Site,
    time: Option<SiteTime>,
    options: SpaOptions,
) -> Result<SiteSpec, PositionError> {
    let sun = time
        .as_ref()
        .map(|t| solar_position(&site, &t.utc, &options))
        .transpose()?;
    Ok(SiteSpec {
        site,
        time,
        options,
        sun,
    })
}

/// Refraction options from optional pressure (hPa) and temperature (°C).
pub fn atmosphere(pressure_hpa: Option<f64>, temperature_c: Option<f64>) -> Atmosphere {
    let d = Atmosphere::default();
    Atmosphere {
        pressure_hpa: pressure_hpa.unwrap_or(d.pressure_hpa),
        temperature_c: temperature_c.unwrap_or(d.temperature_c),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_zones_and_fixed_hours_agree() {
        let with_offset = CivilDateTime::parse("2003-10-17T12:30:30-07:00").unwrap();
        let (a, _) = to_utc(&with_offset, None, None).unwrap();
        assert_eq!(
            (a.year, a.month, a.day, a.hour, a.minute),
            (2003, 10, 17, 19, 30)
        );
        let local = CivilDateTime::parse("2003-10-17T12:30:30").unwrap();
        // Denver keeps daylight saving (UTC−6) in October 2003.
        let (b, desc) = to_utc(&local, Some("America/Denver"), None).unwrap();
        assert_eq!((b.hour, b.minute), (18, 30), "{desc}");
        let (c, _) = to_utc(&local, None, Some(-7.0)).unwrap();
        assert_eq!((c.hour, c.minute, c.second), (19, 30, 30.0));
    }

    #[test]
    fn missing_or_doubled_zones_are_errors() {
        let local = CivilDateTime::parse("2024-06-21T12:00:00").unwrap();
        assert!(to_utc(&local, None, None).is_err());
        assert!(to_utc(&local, Some("Mars/Olympus"), None).is_err());
        let z = CivilDateTime::parse("2024-06-21T12:00:00Z").unwrap();
        assert!(to_utc(&z, Some("Europe/Paris"), None).is_err());
        assert!(CivilDateTime::parse("2024-06-21").is_err());
    }
}
