//! `skyband.SunPosition` and the sky objects of `skyband.sky`: thin wrappers
//! of the engine's `SunPosition`, `SkyModel` and `Sky`.
//!
//! Every sky class derives from `skyband.sky.Sky`, which holds the model (the
//! relative distribution) and, when its level is known, the engine's `Sky`.
//! The level is set by `zenith_luminance` (cd/m²) or `horizontal_illuminance`
//! (lux, sky only), or else from the solar altitude (gensky's formulas),
//! which needs a sun. A sky with neither (e.g. `CIEOvercast()`) is a
//! distribution only: `relative_luminance` works, `luminance` and
//! `horizontal_illuminance` raise `SkyError`. That is also what the parts of
//! a `Blend` are, like `[sky.first]` and `[sky.second]` in a scene file.

use glam::DVec3;
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rayon::prelude::*;
use skyband::sky::{cie_general, Normalisation, Sky, SkyModel};
use skyband::sun::SunPosition;

use crate::arrays::{normalised, read_vectors, to_array};
use crate::errors::{sky_error, sky_error_message};

/// Directions per parallel work item of the vectorised luminance.
const DIRECTIONS_PER_TASK: usize = 4096;

/// A position in the sky: altitude in degrees above the horizon, azimuth in
/// degrees clockwise from north (0 N, 90 E, 180 S, 270 W).
#[pyclass(module = "skyband", name = "SunPosition", frozen, eq, from_py_object)]
#[derive(Clone, Copy, PartialEq)]
pub struct PySunPosition {
    pub inner: SunPosition,
}

#[pymethods]
impl PySunPosition {
    #[new]
    fn new(altitude: f64, azimuth: f64) -> Self {
        Self {
            inner: SunPosition::new(altitude, azimuth),
        }
    }

    /// Degrees above the horizon.
    #[getter]
    fn altitude(&self) -> f64 {
        self.inner.altitude_deg
    }

    /// Degrees clockwise from north.
    #[getter]
    fn azimuth(&self) -> f64 {
        self.inner.azimuth_deg
    }

    /// Degrees from the zenith, 90 − altitude.
    #[getter]
    fn zenith(&self) -> f64 {
        90.0 - self.inner.altitude_deg
    }

    /// Unit vector towards the sun (x east, y north, z up), shape (3,).
    #[getter]
    fn direction<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        to_array(py, &[3], self.inner.direction().to_array().to_vec())
    }

    fn __repr__(&self) -> String {
        format!(
            "SunPosition(altitude={}, azimuth={})",
            float_repr(self.inner.altitude_deg),
            float_repr(self.inner.azimuth_deg)
        )
    }

    fn __getnewargs__(&self) -> (f64, f64) {
        (self.inner.altitude_deg, self.inner.azimuth_deg)
    }

    /// `altitude, azimuth = sun`.
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let t = PyTuple::new(py, [self.inner.altitude_deg, self.inner.azimuth_deg])?;
        Ok(t.try_iter()?.into_any())
    }
}

/// A float literal that Python reads back exactly (`60.0`, `0.1`, `1e-7`).
fn float_repr(x: f64) -> String {
    format!("{x:?}")
}

/// A sun argument: a `SunPosition` or an `(altitude, azimuth)` pair.
pub fn sun_arg(sun: Option<&Bound<'_, PyAny>>) -> PyResult<Option<SunPosition>> {
    let Some(sun) = sun else { return Ok(None) };
    if sun.is_none() {
        return Ok(None);
    }
    if let Ok(s) = sun.cast::<PySunPosition>() {
        return Ok(Some(s.get().inner));
    }
    match sun.extract::<(f64, f64)>() {
        Ok((altitude, azimuth)) => Ok(Some(SunPosition::new(altitude, azimuth))),
        Err(_) => Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "sun must be a SunPosition or an (altitude, azimuth) pair in degrees, not {}",
            sun.repr()?
        ))),
    }
}

/// The base class of every sky: a relative luminance distribution and, when
/// known, its absolute level.
#[pyclass(module = "skyband.sky", name = "Sky", subclass, frozen)]
pub struct PySky {
    model: SkyModel,
    sky: Option<Sky>,
    /// True when `zenith_luminance` or `horizontal_illuminance` was given.
    level_given: bool,
}

impl PySky {
    /// Builds the engine sky for `model` with the level keywords and sun.
    fn new(
        py: Python<'_>,
        model: SkyModel,
        zenith_luminance: Option<f64>,
        horizontal_illuminance: Option<f64>,
        sun: Option<SunPosition>,
    ) -> PyResult<Self> {
        let normalisation = match (zenith_luminance, horizontal_illuminance) {
            (Some(_), Some(_)) => {
                return Err(sky_error_message(
                    py,
                    "give at most one of zenith_luminance and horizontal_illuminance",
                ))
            }
            (Some(lz), None) => Normalisation::ZenithLuminance(lz),
            (None, Some(eh)) => Normalisation::HorizontalIlluminance(eh),
            (None, None) => Normalisation::SolarAltitude,
        };
        let level_given = zenith_luminance.is_some() || horizontal_illuminance.is_some();
        if !level_given && sun.is_none() && model.sun().is_none() {
            // A distribution only (see the module docs).
            return Ok(Self {
                model,
                sky: None,
                level_given,
            });
        }
        let sky = py
            .detach(|| Sky::new(model.clone(), normalisation, sun))
            .map_err(|e| sky_error(py, &e))?;
        Ok(Self {
            model,
            sky: Some(sky),
            level_given,
        })
    }

    /// The engine sky, or the `SkyError` of a distribution without a level.
    pub fn engine_sky(&self, py: Python<'_>) -> PyResult<&Sky> {
        self.sky.as_ref().ok_or_else(|| {
            sky_error_message(
                py,
                format!(
                    "the {} sky has no absolute level: give zenith_luminance= (cd/m²), \
                     horizontal_illuminance= (lux) or sun= (for the level from the solar altitude)",
                    self.model.name()
                ),
            )
        })
    }

    fn level_repr(&self) -> String {
        match &self.sky {
            None => String::new(),
            Some(sky) => {
                let mut s = format!(
                    "zenith_luminance={}",
                    float_repr(sky.zenith_luminance_cd_m2())
                );
                if self.model.sun().is_none() {
                    if let Some(sun) = sky.sun() {
                        s += &format!(", sun={}", PySunPosition { inner: sun }.__repr__());
                    }
                }
                s
            }
        }
    }
}

/// `CIEGeneral(type=12, sun=SunPosition(...)` etc., without the level.
fn model_repr(model: &SkyModel) -> String {
    let sun = |s: SunPosition| PySunPosition { inner: s }.__repr__();
    match model {
        SkyModel::Uniform => "Uniform(".to_owned(),
        SkyModel::CieOvercast => "CIEOvercast(".to_owned(),
        SkyModel::CieClear(c) => format!("CIEClear(sun={}", sun(c.sun())),
        SkyModel::CieGeneral(g) => {
            format!("CIEGeneral(type={}, sun={}", g.sky_type(), sun(g.sun()))
        }
        SkyModel::Blend(b) => format!(
            "Blend({}), {}), weight={}",
            model_repr(b.first()),
            model_repr(b.second()),
            float_repr(b.second_weight())
        ),
        SkyModel::Perez(p) => format!(
            "Sky(model=\"perez\", sun={}, clearness={}, brightness={}",
            sun(p.given_sun()),
            float_repr(p.conditions().clearness),
            float_repr(p.conditions().brightness)
        ),
    }
}

fn has_args(model: &SkyModel) -> bool {
    !matches!(model, SkyModel::Uniform | SkyModel::CieOvercast)
}

/// Evaluates `f` on every direction of `directions` (shape (..., 3),
/// normalised here), in parallel with the GIL released.
fn map_directions<'py>(
    py: Python<'py>,
    directions: &Bound<'py, PyAny>,
    f: &(dyn Fn(DVec3) -> f64 + Sync),
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let dirs = normalised(
        py,
        read_vectors(py, directions, "directions")?,
        "directions",
    )?;
    let values: Vec<f64> = py.detach(|| {
        dirs.data
            .par_chunks(DIRECTIONS_PER_TASK)
            .flat_map_iter(|c| c.iter().map(|d| f(*d)))
            .collect()
    });
    to_array(py, &dirs.shape, values)
}

#[pymethods]
impl PySky {
    /// The model's name: `uniform`, `cie-overcast`, `cie-clear`,
    /// `cie-general type 12`, `blend of … and … (second weight 0.3)`.
    #[getter]
    fn name(&self) -> String {
        self.model.name()
    }

    /// True when the absolute level is known (see the class docs).
    #[getter]
    fn has_level(&self) -> bool {
        self.sky.is_some()
    }

    /// Zenith luminance, cd/m².
    #[getter]
    fn zenith_luminance(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.engine_sky(py)?.zenith_luminance_cd_m2())
    }

    /// The sun the sky depends on or was levelled with, if any.
    #[getter]
    fn sun(&self) -> Option<PySunPosition> {
        self.sky
            .as_ref()
            .and_then(Sky::sun)
            .or_else(|| self.model.sun())
            .map(|inner| PySunPosition { inner })
    }

    /// True when the distribution varies with the sun's position.
    #[getter]
    fn depends_on_sun(&self) -> bool {
        self.model.depends_on_sun()
    }

    /// Unobstructed horizontal illuminance from the sky alone (no sun), lux:
    /// the denominator of the daylight factor.
    fn horizontal_illuminance(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.engine_sky(py)?.horizontal_illuminance_lux())
    }

    /// Luminance in cd/m² towards each of `directions` (shape (..., 3),
    /// x east, y north, z up; normalised here), shape (...); 0 below the
    /// horizon.
    fn luminance<'py>(
        &self,
        py: Python<'py>,
        directions: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let sky = self.engine_sky(py)?;
        map_directions(py, directions, &|d| sky.luminance_cd_m2(d))
    }

    /// L/Lz towards each of `directions` (shape (..., 3), normalised here),
    /// shape (...): 1 at the zenith; below the horizon each model gives its
    /// horizon limit. Needs no level.
    fn relative_luminance<'py>(
        &self,
        py: Python<'py>,
        directions: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let model = &self.model;
        map_directions(py, directions, &|d| model.relative_luminance(d))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<PySky>() {
            Ok(o) => {
                let o = o.get();
                self.model == o.model && self.sky == o.sky
            }
            Err(_) => false,
        }
    }

    fn __repr__(slf: &Bound<'_, Self>) -> String {
        let this = slf.get();
        let level = this.level_repr();
        // CIEGeneral(16) holds the overcast model but keeps its own name.
        let type_16 = slf
            .cast::<PyCieGeneral>()
            .is_ok_and(|g| g.get().sky_type == cie_general::TRADITIONAL_OVERCAST_TYPE);
        let (head, args) = if type_16 {
            ("CIEGeneral(type=16".to_owned(), true)
        } else {
            (model_repr(&this.model), has_args(&this.model))
        };
        let sep = if args && !level.is_empty() { ", " } else { "" };
        format!("{head}{sep}{level})")
    }
}

/// The uniform sky: the same luminance in every direction (E_h = πL).
#[pyclass(module = "skyband.sky", name = "Uniform", extends = PySky, frozen)]
pub struct PyUniform;

#[pymethods]
impl PyUniform {
    #[new]
    #[pyo3(signature = (*, zenith_luminance = None, horizontal_illuminance = None, sun = None))]
    fn new(
        py: Python<'_>,
        zenith_luminance: Option<f64>,
        horizontal_illuminance: Option<f64>,
        sun: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let sun = sun_arg(sun)?;
        let base = PySky::new(
            py,
            SkyModel::uniform(),
            zenith_luminance,
            horizontal_illuminance,
            sun,
        )?;
        Ok(PyClassInitializer::from(base).add_subclass(Self))
    }
}

/// The CIE traditional (Moon–Spencer) overcast sky, L = Lz (1 + 2 cos Z)/3
/// (E_h = 7π/9 Lz).
#[pyclass(module = "skyband.sky", name = "CIEOvercast", extends = PySky, frozen)]
pub struct PyCieOvercast;

#[pymethods]
impl PyCieOvercast {
    #[new]
    #[pyo3(signature = (*, zenith_luminance = None, horizontal_illuminance = None, sun = None))]
    fn new(
        py: Python<'_>,
        zenith_luminance: Option<f64>,
        horizontal_illuminance: Option<f64>,
        sun: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let sun = sun_arg(sun)?;
        let base = PySky::new(
            py,
            SkyModel::cie_overcast(),
            zenith_luminance,
            horizontal_illuminance,
            sun,
        )?;
        Ok(PyClassInitializer::from(base).add_subclass(Self))
    }
}

/// The CIE 1973 clear sky for the sun `sun`.
#[pyclass(module = "skyband.sky", name = "CIEClear", extends = PySky, frozen)]
pub struct PyCieClear;

#[pymethods]
impl PyCieClear {
    #[new]
    #[pyo3(signature = (sun, *, zenith_luminance = None, horizontal_illuminance = None))]
    fn new(
        py: Python<'_>,
        sun: &Bound<'_, PyAny>,
        zenith_luminance: Option<f64>,
        horizontal_illuminance: Option<f64>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let Some(sun) = sun_arg(Some(sun))? else {
            return Err(sky_error_message(py, "the cie-clear sky needs a sun"));
        };
        let base = PySky::new(
            py,
            SkyModel::cie_clear(sun),
            zenith_luminance,
            horizontal_illuminance,
            None,
        )?;
        Ok(PyClassInitializer::from(base).add_subclass(Self))
    }
}

/// The ISO 15469 / CIE S 011 general sky of type 1–15 for the sun `sun`, or
/// type 16, the CIE traditional overcast sky (which needs no sun).
#[pyclass(module = "skyband.sky", name = "CIEGeneral", extends = PySky, frozen)]
pub struct PyCieGeneral {
    sky_type: u8,
}

#[pymethods]
impl PyCieGeneral {
    #[new]
    #[pyo3(signature = (r#type, sun = None, *, zenith_luminance = None, horizontal_illuminance = None))]
    fn new(
        py: Python<'_>,
        r#type: i64,
        sun: Option<&Bound<'_, PyAny>>,
        zenith_luminance: Option<f64>,
        horizontal_illuminance: Option<f64>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let sky_type = u8::try_from(r#type)
            .ok()
            .filter(|t| *t == cie_general::TRADITIONAL_OVERCAST_TYPE || cie_general::iso_type(*t).is_ok())
            .ok_or_else(|| {
                sky_error_message(
                    py,
                    format!(
                        "unknown CIE general sky type {}: expected 1..=15 (ISO 15469) or 16 (CIE traditional overcast)",
                        r#type
                    ),
                )
            })?;
        let sun = sun_arg(sun)?;
        let (model, level_sun) = if sky_type == cie_general::TRADITIONAL_OVERCAST_TYPE {
            (SkyModel::cie_overcast(), sun)
        } else {
            let Some(s) = sun else {
                return Err(sky_error_message(
                    py,
                    format!("the cie-general type {sky_type} sky needs a sun"),
                ));
            };
            let model = SkyModel::cie_general(sky_type, s).map_err(|e| sky_error(py, &e))?;
            (model, None)
        };
        let base = PySky::new(
            py,
            model,
            zenith_luminance,
            horizontal_illuminance,
            level_sun,
        )?;
        Ok(PyClassInitializer::from(base).add_subclass(Self { sky_type }))
    }

    /// The sky type, 1–16.
    #[getter]
    fn r#type(&self) -> u8 {
        self.sky_type
    }
}

/// (1 − weight)·first + weight·second, both zenith-relative distributions
/// given without a level (like `[sky.first]` and `[sky.second]`).
#[pyclass(module = "skyband.sky", name = "Blend", extends = PySky, frozen)]
pub struct PyBlend;

#[pymethods]
impl PyBlend {
    #[new]
    #[pyo3(signature = (first, second, weight, *, zenith_luminance = None, horizontal_illuminance = None, sun = None))]
    fn new(
        py: Python<'_>,
        first: PyRef<'_, PySky>,
        second: PyRef<'_, PySky>,
        weight: f64,
        zenith_luminance: Option<f64>,
        horizontal_illuminance: Option<f64>,
        sun: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        for (part, name) in [(&first, "first"), (&second, "second")] {
            if part.level_given {
                return Err(sky_error_message(
                    py,
                    format!(
                        "the {name} part of a blend takes no level (zenith_luminance or \
                         horizontal_illuminance): give the level to the Blend"
                    ),
                ));
            }
        }
        let model = SkyModel::blend(first.model.clone(), second.model.clone(), weight)
            .map_err(|e| sky_error(py, &e))?;
        let sun = sun_arg(sun)?;
        let base = PySky::new(py, model, zenith_luminance, horizontal_illuminance, sun)?;
        Ok(PyClassInitializer::from(base).add_subclass(Self))
    }

    /// The first distribution (weight 1 − `weight`).
    #[getter]
    fn first(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let SkyModel::Blend(b) = &slf.as_super().model else {
            unreachable!("a Blend holds a blend model")
        };
        wrap_model(py, b.first().clone(), None)
    }

    /// The second distribution (weight `weight`).
    #[getter]
    fn second(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let SkyModel::Blend(b) = &slf.as_super().model else {
            unreachable!("a Blend holds a blend model")
        };
        wrap_model(py, b.second().clone(), None)
    }

    /// The weight of `second`, in [0, 1].
    #[getter]
    fn weight(slf: PyRef<'_, Self>) -> f64 {
        let SkyModel::Blend(b) = &slf.as_super().model else {
            unreachable!("a Blend holds a blend model")
        };
        b.second_weight()
    }
}

/// The sky object of the right class for `model` (with `sky` its level, if any).
pub fn wrap_model(py: Python<'_>, model: SkyModel, sky: Option<Sky>) -> PyResult<Py<PyAny>> {
    let base = PySky {
        level_given: sky.is_some(),
        model: model.clone(),
        sky,
    };
    let init = PyClassInitializer::from(base);
    Ok(match model {
        SkyModel::Uniform => Py::new(py, init.add_subclass(PyUniform))?.into_any(),
        SkyModel::CieOvercast => Py::new(py, init.add_subclass(PyCieOvercast))?.into_any(),
        SkyModel::CieClear(_) => Py::new(py, init.add_subclass(PyCieClear))?.into_any(),
        SkyModel::CieGeneral(g) => Py::new(
            py,
            init.add_subclass(PyCieGeneral {
                sky_type: g.sky_type(),
            }),
        )?
        .into_any(),
        SkyModel::Blend(_) => Py::new(py, init.add_subclass(PyBlend))?.into_any(),
        // A Perez sky (from a scene file) has no class of its own: the base
        // Sky object.
        SkyModel::Perez(_) => Py::new(py, init)?.into_any(),
    })
}

/// The sky object of an engine sky (e.g. a scene's).
pub fn wrap_sky(py: Python<'_>, sky: &Sky) -> PyResult<Py<PyAny>> {
    wrap_model(py, sky.model().clone(), Some(sky.clone()))
}
