//! The EPW reader against files written here field by field (the field
//! positions and missing codes of the EPW data dictionary, typed in by
//! hand), not by the crate's own example generator.

use skyband_weather::{EpwError, Weather, HOURS_PER_YEAR, MAX_EPW_BYTES};

const HEADER: &str = "LOCATION,Golden,CO,USA,TMY3,724666,39.74,-105.18,-7.0,1829.0
DESIGN CONDITIONS,0
TYPICAL/EXTREME PERIODS,0
GROUND TEMPERATURES,0
HOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0
COMMENTS 1,test file
COMMENTS 2,
DATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31
";

/// One 35-field row. Fields 7 and 8 (1-based) are the dry bulb and dew
/// point, 14–16 the global, direct normal and diffuse radiation, 17–19 the
/// illuminances.
#[allow(clippy::too_many_arguments)]
fn row(
    year: i32,
    month: u32,
    day: u32,
    hour: u32,
    dry: &str,
    dew: &str,
    ghi: &str,
    dni: &str,
    dhi: &str,
    illum: [&str; 3],
) -> String {
    format!(
        "{year},{month},{day},{hour},0,A7A7A7A7*0?9?9?9?9?9?9?9A7A7A7A7A7A7*0E8*0*0,\
         {dry},{dew},56,81000,0,1415,300,{ghi},{dni},{dhi},{},{},{},1000,200,3.1,4,2,\
         16.1,77777,9,999999999,12,0.08,0,88,0.16,0.0,1.0\n",
        illum[0], illum[1], illum[2]
    )
}

fn month_days(leap: bool) -> [u32; 12] {
    [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ]
}

/// A whole file; `special(month, day, hour)` may replace a row.
fn file(leap: bool, special: impl Fn(u32, u32, u32) -> Option<String>) -> String {
    let mut s = HEADER.to_owned();
    for (m, &n) in month_days(leap).iter().enumerate() {
        let m = m as u32 + 1;
        for d in 1..=n {
            for h in 1..=24 {
                s.push_str(&special(m, d, h).unwrap_or_else(|| {
                    // Irradiance encodes the position: DNI = hour, DHI = day.
                    row(
                        2001,
                        m,
                        d,
                        h,
                        "-3.5",
                        "-9.0",
                        "0",
                        &h.to_string(),
                        &d.to_string(),
                        ["0", "0", "0"],
                    )
                }));
            }
        }
    }
    s
}

fn invalid(e: EpwError) -> (usize, String, String) {
    match e {
        EpwError::Invalid {
            line,
            field,
            message,
            ..
        } => (line, field, message),
        other => panic!("expected Invalid, got {other:?}"),
    }
}

#[test]
fn header_location_and_counts() {
    let w = Weather::parse(&file(false, |_, _, _| None), "t.epw").unwrap();
    let loc = w.location();
    assert_eq!(loc.city, "Golden");
    assert_eq!(loc.country, "USA");
    assert_eq!(loc.wmo, "724666");
    assert_eq!(loc.latitude_deg, 39.74);
    assert_eq!(loc.longitude_deg, -105.18);
    assert_eq!(loc.time_zone_hours, -7.0);
    assert_eq!(loc.elevation_m, 1829.0);
    assert_eq!(w.records().len(), HOURS_PER_YEAR);
    assert!(!w.leap_day_dropped());
    assert_eq!(w.header().lines[5], "COMMENTS 1,test file");
    // Row order: index i = day i/24, hour i%24 + 1 (DNI = hour, DHI = day).
    let r = w.records()[24 * 40 + 13];
    assert_eq!((r.month, r.day, r.hour), (2, 10, 14));
    assert_eq!(r.direct_normal_w_m2, Some(14.0));
    assert_eq!(r.diffuse_horizontal_w_m2, Some(10.0));
    assert_eq!(r.global_horizontal_w_m2, Some(0.0));
}

#[test]
fn field_positions_dew_point_is_field_8() {
    let text = file(false, |m, d, h| {
        (m == 7 && d == 4 && h == 15).then(|| {
            row(
                2001,
                7,
                4,
                15,
                "28.5",
                "11.25",
                "812",
                "705",
                "143",
                ["90500", "72100", "17300"],
            )
        })
    });
    let w = Weather::parse(&text, "t.epw").unwrap();
    let hour = w
        .hours()
        .find(|h| h.record.month == 7 && h.record.day == 4 && h.record.hour == 15)
        .unwrap();
    let r = hour.record;
    assert_eq!(r.dry_bulb_c, Some(28.5));
    assert_eq!(r.dew_point_c, Some(11.25));
    assert_eq!(r.global_horizontal_w_m2, Some(812.0));
    assert_eq!(r.direct_normal_w_m2, Some(705.0));
    assert_eq!(r.diffuse_horizontal_w_m2, Some(143.0));
    assert_eq!(r.global_horizontal_lux, Some(90500.0));
    assert_eq!(r.direct_normal_lux, Some(72100.0));
    assert_eq!(r.diffuse_horizontal_lux, Some(17300.0));
    // 4 July is day 185 of a 365-day year (31+28+31+30+31+30+4).
    assert_eq!(hour.day_of_year(), 185);
    assert_eq!(hour.index, 184 * 24 + 14);
}

#[test]
fn missing_values_are_none_never_zero() {
    let text = file(false, |m, d, h| {
        (m == 3 && d == 1 && h <= 2).then(|| {
            if h == 1 {
                row(
                    2001,
                    3,
                    1,
                    1,
                    "99.9",
                    "99.9",
                    "9999",
                    "9999",
                    "9999",
                    ["999999", "999900", "999999"],
                )
            } else {
                // Just below the codes: values, not missing.
                row(
                    2001,
                    3,
                    1,
                    2,
                    "69.9",
                    "-69.9",
                    "9998",
                    "0",
                    "9998.9",
                    ["999899", "0", "1"],
                )
            }
        })
    });
    let w = Weather::parse(&text, "t.epw").unwrap();
    let i = (31 + 28) * 24;
    let r = w.records()[i];
    assert_eq!((r.month, r.day, r.hour), (3, 1, 1));
    assert_eq!(r.dry_bulb_c, None);
    assert_eq!(r.dew_point_c, None);
    assert_eq!(r.global_horizontal_w_m2, None);
    assert_eq!(r.direct_normal_w_m2, None);
    assert_eq!(r.diffuse_horizontal_w_m2, None);
    assert_eq!(r.global_horizontal_lux, None);
    assert_eq!(r.direct_normal_lux, None);
    assert_eq!(r.diffuse_horizontal_lux, None);
    let r = w.records()[i + 1];
    assert_eq!(r.dry_bulb_c, Some(69.9));
    assert_eq!(r.dew_point_c, Some(-69.9));
    assert_eq!(r.global_horizontal_w_m2, Some(9998.0));
    assert_eq!(r.direct_normal_w_m2, Some(0.0));
    assert_eq!(r.diffuse_horizontal_w_m2, Some(9998.9));
    assert_eq!(r.global_horizontal_lux, Some(999_899.0));
}

#[test]
fn rows_without_illuminance_fields_read_as_missing() {
    let text = file(false, |m, d, h| {
        (m == 1 && d == 1 && h == 1)
            .then(|| "2001,1,1,1,0,flags,1.0,0.5,80,90000,0,0,300,0,0,0\n".to_owned())
    });
    let w = Weather::parse(&text, "t.epw").unwrap();
    let r = w.records()[0];
    assert_eq!(r.dew_point_c, Some(0.5));
    assert_eq!(r.diffuse_horizontal_w_m2, Some(0.0));
    assert_eq!(r.diffuse_horizontal_lux, None);
}

#[test]
fn bad_rows_name_file_line_and_field() {
    // Line of (month, day, hour) = 8 header lines + index + 1.
    let line_of = |doy0: usize, h: usize| 8 + doy0 * 24 + h;
    let cases: Vec<(u32, String, &str, &str)> = vec![
        (
            5,
            row(2001, 1, 1, 5, "1", "1", "0", "-2", "0", ["0", "0", "0"]),
            "direct normal radiation",
            "outside",
        ),
        (
            6,
            row(2001, 1, 1, 6, "1", "1", "0", "0", "NaN", ["0", "0", "0"]),
            "diffuse horizontal radiation",
            "finite",
        ),
        (
            7,
            row(2001, 1, 1, 7, "1", "inf", "0", "0", "0", ["0", "0", "0"]),
            "dew point temperature",
            "finite",
        ),
        (
            8,
            row(2001, 1, 1, 8, "abc", "1", "0", "0", "0", ["0", "0", "0"]),
            "dry bulb temperature",
            "not a number",
        ),
        (
            9,
            row(2001, 1, 1, 9, "1", "-80", "0", "0", "0", ["0", "0", "0"]),
            "dew point temperature",
            "outside",
        ),
        (
            10,
            "2001,1,1,10,0,flags,1.0,0.5,80\n".to_owned(),
            "row",
            "at least 16",
        ),
        (
            11,
            row(2001, 13, 1, 11, "1", "1", "0", "0", "0", ["0", "0", "0"]),
            "month",
            "1..=12",
        ),
        (
            12,
            row(2001, 1, 1, 25, "1", "1", "0", "0", "0", ["0", "0", "0"]),
            "hour",
            "1..=24",
        ),
        (
            13,
            row(2001, 4, 31, 13, "1", "1", "0", "0", "0", ["0", "0", "0"]),
            "day",
            "1..=30",
        ),
        (
            14,
            row(2001, 1, 1, 15, "1", "1", "0", "0", "0", ["0", "0", "0"]),
            "month, day, hour",
            "expected 1/1 hour 14",
        ),
        (
            15,
            row(2001, 1, 1, 15, "1", "1", "0", "0", "0", ["-1", "0", "0"]),
            "global horizontal illuminance",
            "outside",
        ),
        (16, "\n".to_owned(), "row", "fields"),
    ];
    for (hour, bad, field, words) in cases {
        let text = file(false, |m, d, h| {
            (m == 1 && d == 1 && h == hour).then(|| bad.clone())
        });
        let e = Weather::parse(&text, "site.epw").unwrap_err();
        let msg = e.to_string();
        let (line, f, m) = invalid(e);
        assert_eq!(line, line_of(0, hour as usize), "{msg}");
        assert_eq!(f, field, "{msg}");
        assert!(m.contains(words), "{msg}");
        assert!(
            msg.starts_with(&format!("site.epw:{line}: {field}: ")),
            "{msg}"
        );
    }
}

#[test]
fn wrong_row_counts() {
    let full = file(false, |_, _, _| None);
    let mut lines: Vec<&str> = full.lines().collect();
    lines.pop();
    let short = lines.join("\n");
    match Weather::parse(&short, "s.epw").unwrap_err() {
        EpwError::RowCount { found, file } => {
            assert_eq!(found, 8759);
            assert_eq!(file, "s.epw");
        }
        e => panic!("{e:?}"),
    }
    // Trailing blank lines are fine, CRLF too.
    let padded = format!("{}\r\n\r\n\n", full.replace('\n', "\r\n"));
    assert_eq!(
        Weather::parse(&padded, "p.epw").unwrap().records().len(),
        8760
    );
    // A header alone.
    let e = Weather::parse(HEADER, "h.epw").unwrap_err();
    assert!(matches!(e, EpwError::RowCount { found: 0, .. }), "{e:?}");
}

#[test]
fn header_errors() {
    let e = Weather::parse("", "e.epw").unwrap_err();
    let (line, _, m) = invalid(e);
    assert_eq!(line, 1);
    assert!(m.contains("LOCATION"), "{m}");
    let swapped = HEADER.replace("COMMENTS 2,", "COMMENTS 3,");
    let (line, _, m) = invalid(Weather::parse(&swapped, "e.epw").unwrap_err());
    assert_eq!(line, 7);
    assert!(m.contains("COMMENTS 2"), "{m}");
    let bad_lat = HEADER.replace("39.74", "95.0");
    let (line, f, _) = invalid(Weather::parse(&bad_lat, "e.epw").unwrap_err());
    assert_eq!((line, f.as_str()), (1, "LOCATION latitude"));
    let bad_tz = HEADER.replace("-7.0", "x");
    let (_, f, _) = invalid(Weather::parse(&bad_tz, "e.epw").unwrap_err());
    assert_eq!(f, "LOCATION time zone");
    let sub_hourly = HEADER.replace("DATA PERIODS,1,1,", "DATA PERIODS,1,4,");
    let (line, _, m) = invalid(Weather::parse(&sub_hourly, "e.epw").unwrap_err());
    assert_eq!(line, 8);
    assert!(m.contains("4 records per hour"), "{m}");
}

#[test]
fn leap_year_files_drop_29_february() {
    let text = file(true, |_, _, _| None);
    let w = Weather::parse(&text, "leap.epw").unwrap();
    assert!(w.leap_day_dropped());
    assert_eq!(w.records().len(), 8760);
    assert!(!w.records().iter().any(|r| r.month == 2 && r.day == 29));
    // 1 March follows 28 February directly: index 59·24.
    let r = w.records()[59 * 24];
    assert_eq!((r.month, r.day, r.hour), (3, 1, 1));
    // A 365-day file with 29 February in it is out of sequence.
    let text = file(false, |m, d, h| {
        (m == 3 && d == 1).then(|| row(2004, 2, 29, h, "1", "1", "0", "0", "0", ["0", "0", "0"]))
    });
    let (line, f, _) = invalid(Weather::parse(&text, "x.epw").unwrap_err());
    assert_eq!((line, f.as_str()), (8 + 59 * 24 + 1, "month, day, hour"));
}

#[test]
fn timestamps_local_standard_and_utc() {
    let w = Weather::parse(&file(false, |_, _, _| None), "t.epw").unwrap();
    let hours: Vec<_> = w.hours().collect();
    assert_eq!(hours.len(), 8760);
    // Hour 1 of 1 January is 00:00–01:00; the sun is taken at 00:30.
    let h = hours[0];
    assert_eq!(h.local_standard_end().to_string(), "2001-01-01T01:00:00");
    assert_eq!(
        h.local_standard_midpoint().to_string(),
        "2001-01-01T00:30:00"
    );
    // UTC−7: 07:30 UTC.
    assert_eq!(h.utc_midpoint().to_string(), "2001-01-01T07:30:00");
    // Hour 24 of 31 December ends at midnight of the next year.
    let last = hours[8759];
    assert_eq!(last.local_standard_end().to_string(), "2002-01-01T00:00:00");
    assert_eq!(
        last.local_standard_midpoint().to_string(),
        "2001-12-31T23:30:00"
    );
    assert_eq!(last.utc_midpoint().to_string(), "2002-01-01T06:30:00");
    assert_eq!(last.day_of_year(), 365);
    // A half-hour zone (UTC+5:30): 00:30 local is 19:00 UTC the day before.
    let india = HEADER.replace("-7.0", "5.5");
    let text = file(false, |_, _, _| None).replacen(HEADER, &india, 1);
    let w = Weather::parse(&text, "t.epw").unwrap();
    let first = w.hours().next().unwrap();
    assert_eq!(first.utc_midpoint().to_string(), "2000-12-31T19:00:00");
}

#[test]
fn read_from_disk_latin1_size_limit_and_non_files() {
    let dir = tempfile::tempdir().unwrap();
    // A Latin-1 city name ("Zürich" with ü = 0xFC) is read, not refused.
    let text = file(false, |_, _, _| None).replacen("Golden", "Z\u{fc}rich", 1);
    let bytes: Vec<u8> = text.chars().map(|c| c as u32 as u8).collect();
    let p = dir.path().join("zurich.epw");
    std::fs::write(&p, &bytes).unwrap();
    let w = Weather::read(&p).unwrap();
    assert_eq!(w.location().city, "Zürich");
    assert_eq!(w.source(), p.display().to_string());
    // Errors carry the path.
    let bad = dir.path().join("bad.epw");
    std::fs::write(&bad, text.replacen("2001,1,1,3,", "2001,1,1,4,", 1)).unwrap();
    let msg = Weather::read(&bad).unwrap_err().to_string();
    assert!(msg.starts_with(&format!("{}:11: ", bad.display())), "{msg}");
    // Too large (sparse file, nothing written).
    let big = dir.path().join("big.epw");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(MAX_EPW_BYTES + 10)
        .unwrap();
    assert!(matches!(
        Weather::read(&big).unwrap_err(),
        EpwError::TooLarge { .. }
    ));
    // Missing file and a directory.
    assert!(matches!(
        Weather::read(dir.path().join("none.epw")).unwrap_err(),
        EpwError::Io { .. }
    ));
    assert!(matches!(
        Weather::read(dir.path()).unwrap_err(),
        EpwError::Io { .. }
    ));
}
