//! # skyband-weather — EnergyPlus EPW weather files
//!
//! Reads the EPW format (EnergyPlus Auxiliary Programs, "EnergyPlus Weather
//! File (EPW) Data Dictionary"): the eight header lines with the site of the
//! LOCATION line, and one year of hourly rows with the fields an annual
//! daylight run needs (temperatures, the three irradiance and the three
//! illuminance components). Missing values are `None`; malformed input is an
//! [`EpwError`] naming the file, the line and the field. This crate knows
//! nothing of the engine; docs/annual.md describes the rules.
//!
//! ```
//! use skyband_weather::Weather;
//! # let text = skyband_weather::example_epw();
//! let weather = Weather::parse(&text, "example.epw").unwrap();
//! assert_eq!(weather.records().len(), 8760);
//! for hour in weather.hours().take(13).skip(12) {
//!     // EPW hour 13 of 1 January: the interval 12:00–13:00 local standard time.
//!     assert_eq!(hour.record.hour, 13);
//!     assert_eq!(hour.local_standard_midpoint().to_string(), "1999-01-01T12:30:00");
//!     let _dni = hour.record.direct_normal_w_m2; // Option<f64>: None = missing
//! }
//! ```

pub mod error;
pub mod header;
pub mod record;
pub mod weather;

pub use error::EpwError;
pub use header::{Header, Location};
pub use record::{is_leap_year, Record};
pub use weather::{Hour, Weather, HOURS_PER_LEAP_YEAR, HOURS_PER_YEAR, MAX_EPW_BYTES};

/// A synthetic, valid EPW text (one 365-day year, site at 40° N, 105° W,
/// UTC−7), for examples and tests: the sun-up hours (EPW hours 7 to 18)
/// carry a smooth daily irradiance, the others zero. Not a real climate.
#[doc(hidden)]
pub fn example_epw() -> String {
    let mut s = String::new();
    s.push_str("LOCATION,Example City,CO,USA,synthetic,000000,40.00,-105.00,-7.0,1600.0\n");
    s.push_str("DESIGN CONDITIONS,0\n");
    s.push_str("TYPICAL/EXTREME PERIODS,0\n");
    s.push_str("GROUND TEMPERATURES,0\n");
    s.push_str("HOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0\n");
    s.push_str("COMMENTS 1,synthetic example\n");
    s.push_str("COMMENTS 2,\n");
    s.push_str("DATA PERIODS,1,1,Data,Friday, 1/ 1,12/31\n");
    let days = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    for (m, &n) in days.iter().enumerate() {
        for d in 1..=n {
            for h in 1..=24u32 {
                let sunny = (7..=18).contains(&h);
                let shape = if sunny {
                    ((f64::from(h) - 6.5) / 12.0 * std::f64::consts::PI).sin()
                } else {
                    0.0
                };
                let (ghi, dni, dhi) = (500.0 * shape, 600.0 * shape, 100.0 * shape);
                s.push_str(&format!(
                    "1999,{},{d},{h},60,?9?9?9?9E0?9?9?9?9?9?9?9?9?9?9?9?9?9?9?9*9*9?9*9*9,\
                     10.0,2.0,60,83000,0,1415,300,{ghi:.0},{dni:.0},{dhi:.0},\
                     {:.0},{:.0},{:.0},0,180,2.0,5,3,16.0,77777,9,999999999,10,0.1,0,88,0.2,0.0,1.0\n",
                    m + 1,
                    ghi * 110.0,
                    dni * 100.0,
                    dhi * 120.0,
                ));
            }
        }
    }
    s
}
