//! A whole EPW file: the header and one standard year of hourly records.
//!
//! Rules (docs/annual.md, "Weather files"):
//! * 8 header lines, then exactly 8760 data rows, or 8784 in a leap-year
//!   file; trailing blank lines are ignored, any other blank line is an error.
//! * Rows must run 1 January hour 1 to 31 December hour 24 in order (month,
//!   day, hour; the year field is not checked, typical-year files mix years).
//! * A leap-year file's 29 February (its 24 rows) is **dropped**, so that
//!   every [`Weather`] has 8760 hours of a 365-day year; index `i` is day
//!   `i / 24` (0 = 1 January) and EPW hour `i % 24 + 1`.
//!   [`Weather::leap_day_dropped`] says whether that happened.
//! * Hour h of a row is the interval [h − 1, h) of local standard time
//!   (no daylight saving); its midpoint, h − 0.5, is where an annual run
//!   takes the sun.

use std::path::Path;

use jiff::civil::{date, DateTime};
use jiff::SignedDuration;

use crate::error::EpwError;
use crate::header::{parse_header, Header, Location};
use crate::record::{days_in_month, parse_record, Record};

/// Hours of a 365-day year.
pub const HOURS_PER_YEAR: usize = 8760;
/// Hours of a 366-day year (a leap-year file).
pub const HOURS_PER_LEAP_YEAR: usize = 8784;
/// Header lines (EPW data dictionary).
pub const HEADER_LINES: usize = 8;
/// [`Weather::read`] refuses larger files: an hourly EPW is about 1.6 MB;
/// 32 MiB leaves room for long comment lines and still keeps a wrong path
/// (a disk image, a device) from being read into memory.
pub const MAX_EPW_BYTES: u64 = 32 * 1024 * 1024;

const SECONDS_PER_HOUR: f64 = 3600.0;
const MINUTES_PER_HOUR: i64 = 60;

/// An EPW weather file.
#[derive(Clone, Debug, PartialEq)]
pub struct Weather {
    source: String,
    header: Header,
    records: Vec<Record>,
    leap_day_dropped: bool,
}

impl Weather {
    /// Parses EPW text; `source` names it in errors (e.g. the file's path).
    pub fn parse(text: &str, source: &str) -> Result<Weather, EpwError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let lines: Vec<&str> = text.lines().collect();
        let header_lines = &lines[..lines.len().min(HEADER_LINES)];
        let header = parse_header(source, header_lines)?;
        let mut data = &lines[header_lines.len()..];
        while let Some((last, rest)) = data.split_last() {
            if last.trim().is_empty() {
                data = rest;
            } else {
                break;
            }
        }
        let leap = match data.len() {
            HOURS_PER_YEAR => false,
            HOURS_PER_LEAP_YEAR => true,
            found => {
                return Err(EpwError::RowCount {
                    file: source.to_owned(),
                    found,
                })
            }
        };
        let mut records = Vec::with_capacity(HOURS_PER_YEAR);
        let mut expected = CalendarHour::first();
        for (i, row) in data.iter().enumerate() {
            let line = HEADER_LINES + i + 1;
            let r = parse_record(source, line, row)?;
            if (r.month, r.day, r.hour) != (expected.month, expected.day, expected.hour) {
                return Err(EpwError::invalid(
                    source,
                    line,
                    "month, day, hour",
                    format!(
                        "rows must run hour by hour from 1/1 hour 1: expected {}/{} hour {} here, found {}/{} hour {}",
                        expected.month, expected.day, expected.hour, r.month, r.day, r.hour
                    ),
                ));
            }
            expected = expected.next(leap);
            if !(r.month == 2 && r.day == 29) {
                records.push(r);
            }
        }
        debug_assert_eq!(records.len(), HOURS_PER_YEAR);
        Ok(Weather {
            source: source.to_owned(),
            header,
            records,
            leap_day_dropped: leap,
        })
    }

    /// Reads an EPW file (at most [`MAX_EPW_BYTES`]). The text is UTF-8, or
    /// else taken as Latin-1 (many EPW headers name their city in Latin-1;
    /// the data rows are ASCII either way).
    pub fn read(path: impl AsRef<Path>) -> Result<Weather, EpwError> {
        use std::io::Read;
        let path = path.as_ref();
        let io = |source| EpwError::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let meta = file.metadata().map_err(io)?;
        if !meta.is_file() {
            return Err(io(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "not a regular file",
            )));
        }
        let mut bytes = Vec::new();
        file.take(MAX_EPW_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(io)?;
        if bytes.len() as u64 > MAX_EPW_BYTES {
            return Err(EpwError::TooLarge {
                path: path.to_path_buf(),
                size: meta.len().max(bytes.len() as u64),
                limit: MAX_EPW_BYTES,
            });
        }
        let text = match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(e) => e.into_bytes().iter().map(|&b| char::from(b)).collect(),
        };
        Weather::parse(&text, &path.display().to_string())
    }

    /// The name given to [`Self::parse`] or the path given to [`Self::read`].
    pub fn source(&self) -> &str {
        &self.source
    }

    pub fn header(&self) -> &Header {
        &self.header
    }

    pub fn location(&self) -> &Location {
        &self.header.location
    }

    /// The 8760 records of a 365-day year, in order.
    pub fn records(&self) -> &[Record] {
        &self.records
    }

    /// True when the file had 8784 rows and its 29 February was dropped.
    pub fn leap_day_dropped(&self) -> bool {
        self.leap_day_dropped
    }

    /// The 8760 hours with their timestamps.
    pub fn hours(&self) -> impl ExactSizeIterator<Item = Hour<'_>> + '_ {
        let tz = self.header.location.time_zone_hours;
        self.records
            .iter()
            .enumerate()
            .map(move |(index, record)| Hour {
                index,
                record,
                time_zone_hours: tz,
            })
    }
}

/// One hour of the year: its record and when it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hour<'a> {
    /// 0..8760 (day `index / 24`, EPW hour `index % 24 + 1`).
    pub index: usize,
    pub record: &'a Record,
    /// The file's time zone, hours east of UTC.
    pub time_zone_hours: f64,
}

impl Hour<'_> {
    /// Day of the 365-day year, 1..=365 (29 February dropped).
    pub fn day_of_year(&self) -> u16 {
        (self.index / 24 + 1) as u16
    }

    /// The end of the hour's interval, local standard time (hour 24 is
    /// 00:00 of the next day).
    pub fn local_standard_end(&self) -> DateTime {
        self.start() + SignedDuration::from_hours(i64::from(self.record.hour))
    }

    /// The middle of the hour's interval, h − 0.5, local standard time.
    pub fn local_standard_midpoint(&self) -> DateTime {
        self.start()
            + SignedDuration::from_mins(
                (i64::from(self.record.hour) - 1) * MINUTES_PER_HOUR + MINUTES_PER_HOUR / 2,
            )
    }

    /// The middle of the interval in UTC: local standard time minus the
    /// time zone.
    pub fn utc_midpoint(&self) -> DateTime {
        let offset_s = (self.time_zone_hours * SECONDS_PER_HOUR).round() as i64;
        self.local_standard_midpoint() - SignedDuration::from_secs(offset_s)
    }

    /// 00:00 of the record's day in its own year.
    fn start(&self) -> DateTime {
        let r = self.record;
        date(r.year as i16, r.month as i8, r.day as i8).at(0, 0, 0, 0)
    }
}

/// The (month, day, hour) the next row must have.
#[derive(Clone, Copy, Debug)]
struct CalendarHour {
    month: u8,
    day: u8,
    hour: u8,
}

impl CalendarHour {
    fn first() -> Self {
        CalendarHour {
            month: 1,
            day: 1,
            hour: 1,
        }
    }

    fn next(self, leap: bool) -> Self {
        if self.hour < 24 {
            return CalendarHour {
                hour: self.hour + 1,
                ..self
            };
        }
        if self.day < days_in_month(self.month, leap) {
            return CalendarHour {
                day: self.day + 1,
                hour: 1,
                ..self
            };
        }
        CalendarHour {
            month: self.month % 12 + 1,
            day: 1,
            hour: 1,
        }
    }
}
