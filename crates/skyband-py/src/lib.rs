//! # skyband-py — the Python binding of skyband
//!
//! The extension module `skyband._skyband` of the Python package `skyband`
//! (python/, built by maturin). This crate converts and maps errors only:
//! numpy arrays and dicts in, numpy arrays and Python exceptions out; the
//! engine (`skyband`) and the scene reader (`skyband-scene`) do the work,
//! with the GIL released.
//!
//! * [`scene`]: `Scene`, `load_scene`, `Scene.from_dict`, `Scene.illuminance`;
//! * [`sky`]: `SunPosition` and the sky classes of `skyband.sky`;
//! * [`dict`]: a Python mapping written as scene-file TOML;
//! * [`arrays`]: (..., 3) arrays in, float64 arrays out;
//! * [`errors`]: Rust errors to the exceptions of `skyband.errors`.
//!
//! Not bound yet, because the engine does not have them yet (their Python
//! tests are in python/tests/test_pending.py and run once they are bound):
//!
//! * `skyband.sun_position(latitude, longitude, when)` → `SunPosition`, from
//!   the engine's SPA (`skyband::sun::position`): `when` a timezone-aware
//!   `datetime`, converted to UTC in Python; a naive one raises `InputError`;
//! * `Scene.render()` → (H, W, 3) float32 array in cd/m² of the scene's
//!   camera (`skyband::render`), with the GIL released, and writing it as
//!   `.png`/`.hdr`/`.exr` the way `skyband render` does;
//! * `Scene.grid(name)` → the columns of `skyband grid` for a `[[grid]]`,
//!   and `skyband.plot` using the CLI's daylight-factor palette.

use pyo3::prelude::*;

pub mod arrays;
pub mod dict;
pub mod errors;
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
    m.add_class::<sky::PySunPosition>()?;
    m.add_class::<sky::PySky>()?;
    m.add_class::<sky::PyUniform>()?;
    m.add_class::<sky::PyCieOvercast>()?;
    m.add_class::<sky::PyCieClear>()?;
    m.add_class::<sky::PyCieGeneral>()?;
    m.add_class::<sky::PyBlend>()?;
    Ok(())
}
