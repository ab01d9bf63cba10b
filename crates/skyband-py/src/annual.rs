//! `skyband.annual`: the EPW reader and the annual metrics on numpy arrays
//! (the engine's `analysis::annual` and the `skyband-weather` crate; the
//! Python wrappers with their documentation are in python/skyband/annual.py).

use std::path::PathBuf;

use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArrayLike1, PyArrayLike2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use skyband::analysis::annual::{self as metrics, AnnualError, Hourly, OccupiedHours};
use skyband_weather::{Record, Weather};

use crate::errors::input_error;

fn annual_error(py: Python<'_>, e: AnnualError) -> PyErr {
    input_error(py, e.to_string())
}

/// (points, hours) float64 values, flattened point-major.
fn matrix(values: &PyArrayLike2<'_, f64, AllowTypeChange>) -> (Vec<f64>, usize, usize) {
    let shape = values.shape();
    (
        values.as_array().iter().copied().collect(),
        shape[0],
        shape[1],
    )
}

/// The mask, or every hour.
fn mask(mask: Option<PyArrayLike1<'_, bool, AllowTypeChange>>, hours: usize) -> OccupiedHours {
    match mask {
        Some(m) => OccupiedHours::from_mask(m.as_array().iter().copied().collect()),
        None => OccupiedHours::all(hours),
    }
}

/// Reads an EPW file: header fields and float64 arrays of its 8760 hours
/// (NaN = missing).
#[pyfunction]
pub fn read_epw(py: Python<'_>, path: PathBuf) -> PyResult<Py<PyDict>> {
    let w = py
        .detach(|| Weather::read(&path))
        .map_err(|e| input_error(py, e.to_string()))?;
    let d = PyDict::new(py);
    let loc = w.location();
    d.set_item("source", w.source())?;
    d.set_item("city", &loc.city)?;
    d.set_item("state_province", &loc.state_province)?;
    d.set_item("country", &loc.country)?;
    d.set_item("wmo", &loc.wmo)?;
    d.set_item("latitude", loc.latitude_deg)?;
    d.set_item("longitude", loc.longitude_deg)?;
    d.set_item("time_zone", loc.time_zone_hours)?;
    d.set_item("elevation", loc.elevation_m)?;
    d.set_item("leap_day_dropped", w.leap_day_dropped())?;
    let r = w.records();
    let ints = |f: fn(&Record) -> i64| r.iter().map(f).collect::<Vec<i64>>().into_pyarray(py);
    d.set_item("year", ints(|x| i64::from(x.year)))?;
    d.set_item("month", ints(|x| i64::from(x.month)))?;
    d.set_item("day", ints(|x| i64::from(x.day)))?;
    d.set_item("hour", ints(|x| i64::from(x.hour)))?;
    let col = |f: fn(&Record) -> Option<f64>| {
        r.iter()
            .map(|x| f(x).unwrap_or(f64::NAN))
            .collect::<Vec<f64>>()
            .into_pyarray(py)
    };
    d.set_item("dry_bulb", col(|x| x.dry_bulb_c))?;
    d.set_item("dew_point", col(|x| x.dew_point_c))?;
    d.set_item(
        "global_horizontal_irradiance",
        col(|x| x.global_horizontal_w_m2),
    )?;
    d.set_item("direct_normal_irradiance", col(|x| x.direct_normal_w_m2))?;
    d.set_item(
        "diffuse_horizontal_irradiance",
        col(|x| x.diffuse_horizontal_w_m2),
    )?;
    d.set_item(
        "global_horizontal_illuminance",
        col(|x| x.global_horizontal_lux),
    )?;
    d.set_item("direct_normal_illuminance", col(|x| x.direct_normal_lux))?;
    d.set_item(
        "diffuse_horizontal_illuminance",
        col(|x| x.diffuse_horizontal_lux),
    )?;
    Ok(d.unbind())
}

/// The occupied-hours window [start, end) of the 8760-hour year.
#[pyfunction]
pub fn annual_occupied_hours<'py>(
    py: Python<'py>,
    start: u32,
    end: u32,
) -> PyResult<Bound<'py, PyArray1<bool>>> {
    let m = OccupiedHours::window(start, end).map_err(|e| annual_error(py, e))?;
    Ok(m.mask().to_vec().into_pyarray(py))
}

/// One of the per-point metrics: "da", "cda", "mean", "sunlit", "udi_below",
/// "udi_useful", "udi_above"; `a`, `b` its thresholds.
#[pyfunction]
#[pyo3(signature = (metric, values, hours_mask=None, a=0.0, b=0.0))]
pub fn annual_point_metric<'py>(
    py: Python<'py>,
    metric: &str,
    values: PyArrayLike2<'py, f64, AllowTypeChange>,
    hours_mask: Option<PyArrayLike1<'py, bool, AllowTypeChange>>,
    a: f64,
    b: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (v, points, hours) = matrix(&values);
    let m = mask(hours_mask, hours);
    let metric = metric.to_owned();
    let out = py.detach(|| -> Result<Vec<f64>, AnnualError> {
        let e = Hourly::new(&v, points, hours)?;
        Ok(match metric.as_str() {
            "da" => metrics::daylight_autonomy(&e, &m, a)?,
            "cda" => metrics::continuous_daylight_autonomy(&e, &m, a)?,
            "mean" => metrics::mean_illuminance(&e, &m)?,
            "sunlit" => metrics::sunlit_hours(&e, &m, a)?
                .into_iter()
                .map(f64::from)
                .collect(),
            "udi_below" | "udi_useful" | "udi_above" => {
                metrics::useful_daylight_illuminance(&e, &m, a, b)?
                    .into_iter()
                    .map(|u| match metric.as_str() {
                        "udi_below" => u.below,
                        "udi_useful" => u.useful,
                        _ => u.above,
                    })
                    .collect()
            }
            _ => {
                return Err(AnnualError::Parameter {
                    what: "metric",
                    value: f64::NAN,
                    expected: "da, cda, mean, sunlit, udi_below, udi_useful, udi_above",
                })
            }
        })
    });
    Ok(out.map_err(|e| annual_error(py, e))?.into_pyarray(py))
}

/// sDA from per-point DA percentages.
#[pyfunction]
pub fn annual_sda(py: Python<'_>, da: Vec<f64>, fraction: f64) -> PyResult<f64> {
    metrics::spatial_daylight_autonomy(&da, fraction).map_err(|e| annual_error(py, e))
}

/// ASE from per-point sunlit hours.
#[pyfunction]
pub fn annual_ase(sunlit_hours: Vec<u32>, hours_limit: u32) -> f64 {
    metrics::annual_sunlight_exposure(&sunlit_hours, hours_limit)
}

/// The `count` hours with the highest diffuse horizontal illuminance.
#[pyfunction]
pub fn annual_daylight_hours<'py>(
    py: Python<'py>,
    diffuse: Vec<f64>,
    count: usize,
) -> Bound<'py, PyArray1<bool>> {
    metrics::daylight_hours(&diffuse, count)
        .mask()
        .to_vec()
        .into_pyarray(py)
}

/// EN 17037 daylight provision over the daylight-hour mask.
#[pyfunction]
pub fn annual_en17037<'py>(
    py: Python<'py>,
    values: PyArrayLike2<'py, f64, AllowTypeChange>,
    daylight_mask: PyArrayLike1<'py, bool, AllowTypeChange>,
) -> PyResult<Bound<'py, PyDict>> {
    let (v, points, hours) = matrix(&values);
    let m = mask(Some(daylight_mask), hours);
    let p = py
        .detach(|| {
            let e = Hourly::new(&v, points, hours)?;
            metrics::daylight_provision(&e, &m)
        })
        .map_err(|e| annual_error(py, e))?;
    let d = PyDict::new(py);
    d.set_item("hours", p.hours)?;
    d.set_item("level", p.level.map(|l| l.name()))?;
    for l in p.levels {
        let t = PyDict::new(py);
        t.set_item("target_hours_percent", l.target_hours_percent)?;
        t.set_item("minimum_hours_percent", l.minimum_hours_percent)?;
        t.set_item("met", l.met)?;
        d.set_item(l.level.name(), t)?;
    }
    Ok(d)
}
