//! `skyband.sun_position(latitude, longitude, when)`: NREL SPA through the
//! engine's `sun::position`, for a timezone-aware `datetime`.

use pyo3::prelude::*;
use skyband::sun::position::{solar_position, Site, SpaOptions, UtcTime};

use crate::errors::input_error;
use crate::sky::PySunPosition;

/// The sun's apparent altitude and azimuth (degrees; azimuth clockwise from
/// north) at `latitude`, `longitude` (degrees, east positive) and the instant
/// `when`, a timezone-aware `datetime.datetime` (naive ones raise
/// `InputError`). `elevation` in metres above sea level.
#[pyfunction]
#[pyo3(signature = (latitude, longitude, when, *, elevation = 0.0))]
pub fn sun_position(
    py: Python<'_>,
    latitude: f64,
    longitude: f64,
    when: &Bound<'_, PyAny>,
    elevation: f64,
) -> PyResult<PySunPosition> {
    if when.getattr("utcoffset")?.call0()?.is_none() {
        return Err(input_error(
            py,
            "when must be a timezone-aware datetime (give it a tzinfo, e.g. datetime.timezone.utc)",
        ));
    }
    let utc_tz = py.import("datetime")?.getattr("timezone")?.getattr("utc")?;
    let utc = when.call_method1("astimezone", (utc_tz,))?;
    let get = |name: &str| -> PyResult<i64> { utc.getattr(name)?.extract() };
    let second = get("second")? as f64 + get("microsecond")? as f64 * 1e-6;
    let time = UtcTime::new(
        get("year")? as i32,
        get("month")? as u32,
        get("day")? as u32,
        get("hour")? as u32,
        get("minute")? as u32,
        second,
    )
    .map_err(|e| input_error(py, e.to_string()))?;
    let site = Site {
        latitude_deg: latitude,
        longitude_deg: longitude,
        elevation_m: elevation,
    };
    let angles = solar_position(&site, &time, &SpaOptions::default())
        .map_err(|e| input_error(py, e.to_string()))?;
    Ok(PySunPosition {
        inner: angles.position(),
    })
}
