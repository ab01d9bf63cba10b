//! `Scene.glare()`: the daylight glare probability and vertical eye
//! illuminance of a view, from the 180° fisheye that `skyband glare`
//! renders (the same engine function, so the same numbers).
//!
//! ```python
//! g = scene.glare("desk")                                   # a [[view]] of the scene
//! g = scene.glare(position=[2, 2.5, 1.2], direction=[0, -1, 0], output="desk.hdr")
//! g["dgp"], g["class"], g["ev_lux"], g["sources"]
//! ```

use std::path::PathBuf;

use glam::DVec3;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use skyband::analysis::glare::{glare_of_view, GlareClass, GlareSettings, GlareView};
use skyband::render::Exposure;
use skyband_image::write_rendered;

use crate::errors::{image_error, input_error};
use crate::image::{check_pixels, made_by, provenance, to_array};
use crate::scene::{thread_pool, PyScene};

/// What `Scene.glare` was given.
pub struct GlareArgs {
    pub view: Option<String>,
    pub position: Option<[f64; 3]>,
    pub direction: Option<[f64; 3]>,
    pub up: Option<[f64; 3]>,
    pub size: i64,
    pub threads: Option<usize>,
    pub output: Option<PathBuf>,
}

/// The view asked for: a `[[view]]` by name, or position and direction.
fn view_of(py: Python<'_>, scene: &PyScene, a: &GlareArgs) -> PyResult<GlareView> {
    let loaded = scene.loaded();
    match (&a.view, a.position, a.direction) {
        (Some(name), None, None) => loaded
            .views
            .iter()
            .find(|v| &v.name == name)
            .map(|v| v.view)
            .ok_or_else(|| {
                let known: Vec<&str> = loaded.views.iter().map(|v| v.name.as_str()).collect();
                input_error(
                    py,
                    format!(
                        "no [[view]] named {name:?} (the scene has: {})",
                        known.join(", ")
                    ),
                )
            }),
        (None, Some(p), Some(d)) => GlareView::new(
            DVec3::from_array(p),
            DVec3::from_array(d),
            a.up.map_or(scene.loaded().frame.orientation().up, DVec3::from_array),
        )
        .map_err(|e| input_error(py, e.to_string())),
        _ => Err(input_error(
            py,
            "give a [[view]] name, or position and direction (not both)",
        )),
    }
}

/// `Scene.glare(...)`.
pub fn glare<'py>(py: Python<'py>, scene: &PyScene, a: GlareArgs) -> PyResult<Bound<'py, PyDict>> {
    let view = view_of(py, scene, &a)?;
    let size = u32::try_from(a.size)
        .ok()
        .filter(|&s| s >= 1)
        .ok_or_else(|| {
            input_error(
                py,
                format!("size must be a whole number of pixels ≥ 1, got {}", a.size),
            )
        })?;
    check_pixels(py, size, size)?;
    let pool = thread_pool(py, a.threads)?;
    let loaded = scene.loaded();
    let (rendered, camera, g) = py
        .detach(|| {
            let run = || {
                let radiosity = scene.radiosity();
                let evaluator = loaded.evaluator(radiosity.as_deref());
                glare_of_view(
                    &evaluator,
                    &loaded.frame.view(&view),
                    size,
                    &GlareSettings::default(),
                    &|_, _| {},
                )
            };
            match &pool {
                Some(pool) => pool.install(run),
                None => run(),
            }
        })
        .map_err(|e| input_error(py, e.to_string()))?;
    if let Some(path) = &a.output {
        let file_camera = loaded.frame.camera_to_file(&camera);
        let prov = provenance(
            loaded,
            made_by("Scene.glare", Some(loaded)),
            Some(&file_camera),
        );
        py.detach(|| write_rendered(path, &rendered, Exposure::Auto, None, &prov))
            .map_err(|e| image_error(py, &e))?;
    }
    let d = PyDict::new(py);
    d.set_item("dgp", g.dgp)?;
    d.set_item("class", GlareClass::of(g.dgp).name())?;
    d.set_item("ev_lux", g.vertical_illuminance_lux)?;
    let sources = PyList::empty(py);
    for s in &g.sources {
        let e = PyDict::new(py);
        e.set_item("luminance", s.luminance_cd_m2)?;
        e.set_item("solid_angle", s.solid_angle_sr)?;
        e.set_item(
            "direction",
            loaded.frame.direction_to_file(s.direction).to_array(),
        )?;
        e.set_item("position_index", s.position_index)?;
        sources.append(e)?;
    }
    d.set_item("sources", sources)?;
    d.set_item("image", to_array(py, &rendered.image)?)?;
    Ok(d)
}
