//! One hourly data row of an EPW file.
//!
//! Fields (EPW data dictionary, 1-based field number / 0-based index):
//!
//! | N  | idx | field                                   | unit  | missing  |
//! |----|-----|-----------------------------------------|-------|----------|
//! | 1  | 0   | year                                    |       |          |
//! | 2  | 1   | month                                   | 1–12  |          |
//! | 3  | 2   | day                                     | 1–31  |          |
//! | 4  | 3   | hour (interval *ending* at this hour)   | 1–24  |          |
//! | 7  | 6   | dry bulb temperature                    | °C    | 99.9     |
//! | 8  | 7   | dew point temperature                   | °C    | 99.9     |
//! | 14 | 13  | global horizontal radiation             | W/m²  | 9999     |
//! | 15 | 14  | direct normal radiation                 | W/m²  | 9999     |
//! | 16 | 15  | diffuse horizontal radiation            | W/m²  | 9999     |
//! | 17 | 16  | global horizontal illuminance           | lux   | 999999   |
//! | 18 | 17  | direct normal illuminance               | lux   | 999999   |
//! | 19 | 18  | diffuse horizontal illuminance          | lux   | 999999   |
//!
//! The radiation fields are energies over the hour *before* the stated hour
//! (Wh/m²), i.e. the mean irradiance of that interval in W/m².
//!
//! Missing values are `None`, never zero: a value at or above the field's
//! missing code (the dictionary: irradiance "9999", illuminance "999999, will
//! be considered missing if ≥ 999900", temperature "99.9") is missing. A value
//! outside the field's valid range (negative irradiance or illuminance, a
//! temperature outside ±70 °C that is not the missing code), a non-number or
//! a non-finite number is an error naming the line and field.

use crate::error::EpwError;

/// At least this many fields: up to the diffuse horizontal radiation.
pub const MIN_FIELDS: usize = 16;

/// 0-based indices of the fields read (EPW data dictionary).
pub mod index {
    pub const YEAR: usize = 0;
    pub const MONTH: usize = 1;
    pub const DAY: usize = 2;
    pub const HOUR: usize = 3;
    pub const DRY_BULB: usize = 6;
    pub const DEW_POINT: usize = 7;
    pub const GLOBAL_HORIZONTAL_RADIATION: usize = 13;
    pub const DIRECT_NORMAL_RADIATION: usize = 14;
    pub const DIFFUSE_HORIZONTAL_RADIATION: usize = 15;
    pub const GLOBAL_HORIZONTAL_ILLUMINANCE: usize = 16;
    pub const DIRECT_NORMAL_ILLUMINANCE: usize = 17;
    pub const DIFFUSE_HORIZONTAL_ILLUMINANCE: usize = 18;
}

/// How a field marks a missing value and what it may hold otherwise.
#[derive(Clone, Copy, Debug)]
struct FieldRule {
    name: &'static str,
    /// Values ≥ this are missing.
    missing_at_or_above: f64,
    /// Valid values lie in [min, max] (below the missing code).
    min: f64,
    max: f64,
}

/// Temperatures: missing 99.9, valid −70…70 °C (EPW data dictionary).
const fn temperature(name: &'static str) -> FieldRule {
    FieldRule {
        name,
        missing_at_or_above: 99.9,
        min: -70.0,
        max: 70.0,
    }
}

/// Radiation: missing 9999, minimum 0 W/m² (EPW data dictionary).
const fn radiation(name: &'static str) -> FieldRule {
    FieldRule {
        name,
        missing_at_or_above: 9999.0,
        min: 0.0,
        max: f64::INFINITY,
    }
}

/// Illuminance: missing 999999, "considered missing if ≥ 999900", minimum 0
/// lux (EPW data dictionary).
const fn illuminance(name: &'static str) -> FieldRule {
    FieldRule {
        name,
        missing_at_or_above: 999_900.0,
        min: 0.0,
        max: f64::INFINITY,
    }
}

const DRY_BULB: FieldRule = temperature("dry bulb temperature");
const DEW_POINT: FieldRule = temperature("dew point temperature");
const GLOBAL_HORIZONTAL_RADIATION: FieldRule = radiation("global horizontal radiation");
const DIRECT_NORMAL_RADIATION: FieldRule = radiation("direct normal radiation");
const DIFFUSE_HORIZONTAL_RADIATION: FieldRule = radiation("diffuse horizontal radiation");
const GLOBAL_HORIZONTAL_ILLUMINANCE: FieldRule = illuminance("global horizontal illuminance");
const DIRECT_NORMAL_ILLUMINANCE: FieldRule = illuminance("direct normal illuminance");
const DIFFUSE_HORIZONTAL_ILLUMINANCE: FieldRule = illuminance("diffuse horizontal illuminance");

/// One hour of weather. `None` = missing in the file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record {
    /// The year as written (typical-year files mix years from month to month).
    pub year: i32,
    /// 1..=12.
    pub month: u8,
    /// 1..=31 (checked against the month).
    pub day: u8,
    /// 1..=24: the hour interval [hour − 1, hour) of local standard time.
    pub hour: u8,
    pub dry_bulb_c: Option<f64>,
    pub dew_point_c: Option<f64>,
    pub global_horizontal_w_m2: Option<f64>,
    pub direct_normal_w_m2: Option<f64>,
    pub diffuse_horizontal_w_m2: Option<f64>,
    /// `None` also when the row has no illuminance fields.
    pub global_horizontal_lux: Option<f64>,
    pub direct_normal_lux: Option<f64>,
    pub diffuse_horizontal_lux: Option<f64>,
}

/// Days in `month` of a year with 28 February days (29 February is handled
/// by the reader, see [`crate::Weather`]).
pub(crate) fn days_in_month(month: u8, leap: bool) -> u8 {
    match month {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        _ => 28,
    }
}

/// Parses data row `text` at 1-based `line`.
pub(crate) fn parse_record(file: &str, line: usize, text: &str) -> Result<Record, EpwError> {
    let f: Vec<&str> = crate::header::fields(text);
    if f.len() < MIN_FIELDS {
        return Err(EpwError::invalid(
            file,
            line,
            "row",
            format!(
                "{} fields; an EPW data row has 35, at least {MIN_FIELDS} (up to the diffuse \
                 horizontal radiation) are needed",
                f.len()
            ),
        ));
    }
    let int = |i: usize, name: &str, lo: i64, hi: i64| -> Result<i64, EpwError> {
        let v: i64 = f[i].parse().map_err(|_| {
            EpwError::invalid(file, line, name, format!("{:?} is not an integer", f[i]))
        })?;
        if (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(EpwError::invalid(
                file,
                line,
                name,
                format!("{v} is outside {lo}..={hi}"),
            ))
        }
    };
    let year = int(index::YEAR, "year", -9999, 9999)? as i32;
    let month = int(index::MONTH, "month", 1, 12)? as u8;
    // 29 February is accepted whatever the year field says (typical-year
    // files mix years); whether the file is a leap-year file is told by its
    // row count (see `crate::Weather`).
    let day = int(index::DAY, "day", 1, i64::from(days_in_month(month, true)))? as u8;
    let hour = int(index::HOUR, "hour", 1, 24)? as u8;
    let value = |i: usize, rule: FieldRule| -> Result<Option<f64>, EpwError> {
        let Some(text) = f.get(i) else {
            return Ok(None);
        };
        field_value(file, line, text, rule)
    };
    Ok(Record {
        year,
        month,
        day,
        hour,
        dry_bulb_c: value(index::DRY_BULB, DRY_BULB)?,
        dew_point_c: value(index::DEW_POINT, DEW_POINT)?,
        global_horizontal_w_m2: value(
            index::GLOBAL_HORIZONTAL_RADIATION,
            GLOBAL_HORIZONTAL_RADIATION,
        )?,
        direct_normal_w_m2: value(index::DIRECT_NORMAL_RADIATION, DIRECT_NORMAL_RADIATION)?,
        diffuse_horizontal_w_m2: value(
            index::DIFFUSE_HORIZONTAL_RADIATION,
            DIFFUSE_HORIZONTAL_RADIATION,
        )?,
        global_horizontal_lux: value(
            index::GLOBAL_HORIZONTAL_ILLUMINANCE,
            GLOBAL_HORIZONTAL_ILLUMINANCE,
        )?,
        direct_normal_lux: value(index::DIRECT_NORMAL_ILLUMINANCE, DIRECT_NORMAL_ILLUMINANCE)?,
        diffuse_horizontal_lux: value(
            index::DIFFUSE_HORIZONTAL_ILLUMINANCE,
            DIFFUSE_HORIZONTAL_ILLUMINANCE,
        )?,
    })
}

/// One numeric field under its rule: `None` if missing, an error if not a
/// finite number or out of range.
fn field_value(
    file: &str,
    line: usize,
    text: &str,
    rule: FieldRule,
) -> Result<Option<f64>, EpwError> {
    let v: f64 = text.parse().map_err(|_| {
        EpwError::invalid(file, line, rule.name, format!("{text:?} is not a number"))
    })?;
    if !v.is_finite() {
        return Err(EpwError::invalid(
            file,
            line,
            rule.name,
            format!("{text:?} is not a finite number"),
        ));
    }
    if v >= rule.missing_at_or_above {
        return Ok(None);
    }
    if v < rule.min || v > rule.max {
        return Err(EpwError::invalid(
            file,
            line,
            rule.name,
            format!(
                "{v} is outside the valid range [{}, {}] (missing values are written {})",
                rule.min, rule.max, rule.missing_at_or_above
            ),
        ));
    }
    Ok(Some(v))
}

/// Gregorian leap year.
pub fn is_leap_year(year: i32) -> bool {
    (year % 4 == 0 && year % 100 != 0) || year % 400 == 0
}
