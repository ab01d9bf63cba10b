//! # skyband-py — the Python binding of skyband
//!
//! The extension module `skyband._skyband` of the Python package `skyband`
//! (python/, built by maturin). This crate converts and maps errors only:
//! numpy arrays and dicts in, numpy arrays and Python exceptions out; the
//! engine (`skyband`), the scene reader (`skyband-scene`) and the image
//! files (`skyband-image`) do the work, with the GIL released.
//!
//! * [`scene`]: `Scene`, `load_scene`, `Scene.from_dict`, `Scene.illuminance`,
//!   `Scene.grid`;
//! * [`image`]: `Scene.render` (an (H, W, 3) float32 array in cd/m² of the
//!   scene's camera, optionally written to a file) and `write_image`
//!   (`.hdr`/`.exr`/`.png` as `skyband render` writes them, through the
//!   `skyband-image` crate the command line uses);
//! * [`sky`]: `SunPosition` and the sky classes of `skyband.sky`;
//! * `sun`: `sun_position(latitude, longitude, when)`, NREL SPA for a
//!   timezone-aware `datetime`;
//! * [`dict`]: a Python mapping written as scene-file TOML;
//! * [`annual`]: `read_epw` and the annual metrics (`skyband.annual`);
//! * [`arrays`]: (..., 3) arrays in, float64 arrays out;
//! * [`errors`]: Rust errors to the exceptions of `skyband.errors`.

use pyo3::prelude::*;

pub mod annual;
pub mod arrays;
pub mod dict;
pub mod errors;
pub mod glare;
pub mod image;
pub mod scene;
pub mod sky;
mod sun;

/// The compiled core of the `skyband` package; import `skyband` instead.
#[pymodule]
fn _skyband(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "OUTPUT_COLUMNS",
        pyo3::types::PyTuple::new(m.py(), scene::OUTPUT_COLUMNS)?,
    )?;
    m.add_class::<scene::PyScene>()?;
    m.add_function(wrap_pyfunction!(scene::load_scene, m)?)?;
    m.add_function(wrap_pyfunction!(sun::sun_position, m)?)?;
    m.add_function(wrap_pyfunction!(scene::scene_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(image::write_image, m)?)?;
    m.add_function(wrap_pyfunction!(annual::read_epw, m)?)?;
    m.add_function(wrap_pyfunction!(annual::annual_occupied_hours, m)?)?;
    m.add_function(wrap_pyfunction!(annual::annual_point_metric, m)?)?;
    m.add_function(wrap_pyfunction!(annual::annual_sda, m)?)?;
    m.add_function(wrap_pyfunction!(annual::annual_ase, m)?)?;
    m.add_function(wrap_pyfunction!(annual::annual_daylight_hours, m)?)?;
    m.add_function(wrap_pyfunction!(annual::annual_en17037, m)?)?;
    m.add_class::<sky::PySunPosition>()?;
    m.add_class::<sky::PySky>()?;
    m.add_class::<sky::PyUniform>()?;
    m.add_class::<sky::PyCieOvercast>()?;
    m.add_class::<sky::PyCieClear>()?;
    m.add_class::<sky::PyCieGeneral>()?;
    m.add_class::<sky::PyBlend>()?;
    Ok(())
}
