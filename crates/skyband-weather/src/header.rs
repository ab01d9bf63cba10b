//! The eight header lines of an EPW file and the site of its LOCATION line.
//!
//! EnergyPlus Auxiliary Programs, "EnergyPlus Weather File (EPW) Data
//! Dictionary": the header is eight comma-separated lines, each starting
//! with its keyword, in this order:
//!
//! ```text
//! LOCATION,City,State/Province,Country,Source,WMO,Latitude,Longitude,TimeZone,Elevation
//! DESIGN CONDITIONS,...
//! TYPICAL/EXTREME PERIODS,...
//! GROUND TEMPERATURES,...
//! HOLIDAYS/DAYLIGHT SAVINGS,LeapYearObserved,DST start,DST end,...
//! COMMENTS 1,...
//! COMMENTS 2,...
//! DATA PERIODS,N periods,records per hour,name,start weekday,start date,end date
//! ```
//!
//! Latitude is north positive, longitude east positive (degrees), the time
//! zone is the standard-time offset from UTC in hours (e.g. −5 for US
//! Eastern, 5.5 for India) and the elevation is metres above sea level. The
//! data rows are in local *standard* time: daylight saving is never applied
//! to them.

use crate::error::EpwError;

/// The header keywords, in file order (EPW data dictionary).
pub const HEADER_KEYWORDS: [&str; 8] = [
    "LOCATION",
    "DESIGN CONDITIONS",
    "TYPICAL/EXTREME PERIODS",
    "GROUND TEMPERATURES",
    "HOLIDAYS/DAYLIGHT SAVINGS",
    "COMMENTS 1",
    "COMMENTS 2",
    "DATA PERIODS",
];

/// Valid latitude, degrees (EPW data dictionary: −90 to +90).
const LATITUDE_RANGE_DEG: (f64, f64) = (-90.0, 90.0);
/// Valid longitude, degrees east (EPW data dictionary: −180 to +180).
const LONGITUDE_RANGE_DEG: (f64, f64) = (-180.0, 180.0);
/// Valid time zone, hours from UTC (EPW data dictionary: −12 to +14).
const TIME_ZONE_RANGE_H: (f64, f64) = (-12.0, 14.0);
/// Valid elevation, metres (EPW data dictionary: −1000 to < 9999.9).
const ELEVATION_RANGE_M: (f64, f64) = (-1000.0, 9999.9);

/// The site of the LOCATION line.
#[derive(Clone, Debug, PartialEq)]
pub struct Location {
    pub city: String,
    pub state_province: String,
    pub country: String,
    /// Data source, e.g. "TMY3", "IWEC".
    pub source: String,
    /// WMO station number, as written.
    pub wmo: String,
    /// Degrees, north positive.
    pub latitude_deg: f64,
    /// Degrees, east positive.
    pub longitude_deg: f64,
    /// Offset of local standard time from UTC, hours (east positive).
    pub time_zone_hours: f64,
    /// Metres above sea level.
    pub elevation_m: f64,
}

/// The header as read: the location, the records per hour of the DATA
/// PERIODS line and the eight lines verbatim.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    pub location: Location,
    /// The eight header lines as they are in the file.
    pub lines: [String; 8],
}

/// Splits an EPW line at its commas (fields carry no quoted commas in EPW).
pub(crate) fn fields(line: &str) -> Vec<&str> {
    line.split(',').map(str::trim).collect()
}

/// Reads the eight header lines; `lines` are the file's first eight lines.
pub(crate) fn parse_header(file: &str, lines: &[&str]) -> Result<Header, EpwError> {
    for (i, keyword) in HEADER_KEYWORDS.iter().enumerate() {
        let line = lines.get(i).copied().unwrap_or("");
        let first = fields(line).first().copied().unwrap_or("").to_owned();
        if !first.eq_ignore_ascii_case(keyword) {
            let found = if lines.get(i).is_none() {
                "the file ends".to_owned()
            } else {
                format!("found {first:?}")
            };
            return Err(EpwError::invalid(
                file,
                i + 1,
                "header",
                format!(
                    "expected the {keyword} line (header line {} of 8), {found}",
                    i + 1
                ),
            ));
        }
    }
    let location = parse_location(file, lines[0])?;
    check_data_periods(file, lines[7])?;
    Ok(Header {
        location,
        lines: std::array::from_fn(|i| lines[i].to_owned()),
    })
}

fn parse_location(file: &str, line: &str) -> Result<Location, EpwError> {
    let f = fields(line);
    if f.len() < 10 {
        return Err(EpwError::invalid(
            file,
            1,
            "LOCATION",
            format!(
                "{} fields; expected 10: LOCATION, city, state, country, source, WMO, \
                 latitude, longitude, time zone, elevation",
                f.len()
            ),
        ));
    }
    let number = |index: usize, name: &str, (lo, hi): (f64, f64), unit: &str| {
        let text = f[index];
        let v: f64 = text.parse().map_err(|_| {
            EpwError::invalid(
                file,
                1,
                format!("LOCATION {name}"),
                format!("{text:?} is not a number"),
            )
        })?;
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(EpwError::invalid(
                file,
                1,
                format!("LOCATION {name}"),
                format!("{text} is outside [{lo}, {hi}] {unit}"),
            ))
        }
    };
    Ok(Location {
        city: f[1].to_owned(),
        state_province: f[2].to_owned(),
        country: f[3].to_owned(),
        source: f[4].to_owned(),
        wmo: f[5].to_owned(),
        latitude_deg: number(6, "latitude", LATITUDE_RANGE_DEG, "degrees")?,
        longitude_deg: number(7, "longitude", LONGITUDE_RANGE_DEG, "degrees")?,
        time_zone_hours: number(8, "time zone", TIME_ZONE_RANGE_H, "hours")?,
        elevation_m: number(9, "elevation", ELEVATION_RANGE_M, "metres")?,
    })
}

/// Hourly files only: the DATA PERIODS line's "records per hour" must be 1.
fn check_data_periods(file: &str, line: &str) -> Result<(), EpwError> {
    let f = fields(line);
    match f.get(2).map(|s| s.parse::<u32>()) {
        Some(Ok(1)) => Ok(()),
        Some(Ok(n)) => Err(EpwError::invalid(
            file,
            8,
            "DATA PERIODS records per hour",
            format!("{n} records per hour; only hourly files (1) are read"),
        )),
        _ => Err(EpwError::invalid(
            file,
            8,
            "DATA PERIODS records per hour",
            format!(
                "{:?} is not a number of records per hour",
                f.get(2).copied().unwrap_or("")
            ),
        )),
    }
}
