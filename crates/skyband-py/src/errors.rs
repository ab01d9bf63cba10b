//! Error mapping: engine and scene-file errors to the Python exception
//! classes of `skyband.errors` (defined in Python, so that they can derive
//! from both `SkybandError` and the matching built-in class).
//!
//! | Rust error                                   | Python exception            |
//! |----------------------------------------------|-----------------------------|
//! | `SceneFileError::Read`, `ObjRead` (not found) | `SceneNotFoundError`        |
//! | `SceneFileError::Read`, `ObjRead` (other)     | `SceneReadError`            |
//! | every other `SceneFileError`                  | `SceneError`                |
//! | no `[camera]` to render, a camera it refuses  | `SceneError` (key `camera`) |
//! | `SkyError` (sky objects)                      | `SkyError`                  |
//! | bad arrays, shapes, thread counts, options, image file extensions | `InputError` |
//! | `ImageError` (an image file cannot be written) | `OutputError`              |
//!
//! A `SceneError` carries `file`, `line`, `key`, `obj_file` and `obj_line`;
//! an `OutputError` `errno`, `strerror` and `filename` (the file asked for).

use std::path::Path;

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyType};
use skyband::sky::SkyError;
use skyband_image::ImageError;
use skyband_scene::SceneFileError;

/// The name `Scene.from_dict` gives its scene in messages.
pub const DICT_FILE: &str = "<dict>";

macro_rules! exception_class {
    ($fn_name:ident, $class:literal) => {
        fn $fn_name(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
            static CLASS: PyOnceLock<Py<PyType>> = PyOnceLock::new();
            CLASS.import(py, "skyband.errors", $class)
        }
    };
}

exception_class!(scene_error_class, "SceneError");
exception_class!(scene_read_error_class, "SceneReadError");
exception_class!(scene_not_found_class, "SceneNotFoundError");
exception_class!(sky_error_class, "SkyError");
exception_class!(input_error_class, "InputError");
exception_class!(output_error_class, "OutputError");

/// Builds an exception of `class` with `message` and keyword attributes.
fn make(class: &Bound<'_, PyType>, message: String, kwargs: &Bound<'_, PyDict>) -> PyErr {
    match class.call((message,), Some(kwargs)) {
        Ok(exc) => PyErr::from_value(exc),
        Err(e) => e,
    }
}

/// `InputError(message)`: bad arrays, shapes or options.
pub fn input_error(py: Python<'_>, message: impl Into<String>) -> PyErr {
    match input_error_class(py) {
        Ok(class) => make(class, message.into(), &PyDict::new(py)),
        Err(e) => e,
    }
}

/// `SkyError(message)`: a sky the engine refuses.
pub fn sky_error(py: Python<'_>, e: &SkyError) -> PyErr {
    sky_error_message(py, e.to_string())
}

/// `SkyError(message)` with a message of the binding's own.
pub fn sky_error_message(py: Python<'_>, message: impl Into<String>) -> PyErr {
    match sky_error_class(py) {
        Ok(class) => make(class, message.into(), &PyDict::new(py)),
        Err(e) => e,
    }
}

/// `e` and its sources, joined by ": " (as the command line prints errors).
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut out = e.to_string();
    let mut next = e.source();
    while let Some(s) = next {
        out.push_str(": ");
        out.push_str(&s.to_string());
        next = s.source();
    }
    out
}

/// `SceneError(message)` about the table `key` of the loaded scene `file`
/// (no line: the table was read, it just cannot serve).
pub fn scene_key_error(py: Python<'_>, e: &dyn std::error::Error, file: &Path, key: &str) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let kwargs = PyDict::new(py);
        kwargs.set_item("file", path_string(file))?;
        kwargs.set_item("line", None::<usize>)?;
        kwargs.set_item("key", key)?;
        Ok(make(scene_error_class(py)?, error_chain(e), &kwargs))
    };
    build().unwrap_or_else(|err| err)
}

/// The exception for an image file that cannot be written: `InputError`
/// for an unknown extension, else `OutputError` (an `OSError`).
pub fn image_error(py: Python<'_>, e: &ImageError) -> PyErr {
    if let ImageError::UnknownFormat { .. } = e {
        return input_error(py, e.to_string());
    }
    let build = || -> PyResult<PyErr> {
        let kwargs = PyDict::new(py);
        kwargs.set_item("filename", path_string(e.path()))?;
        if let Some(io) = e.io_error() {
            kwargs.set_item("errno", io.raw_os_error())?;
            kwargs.set_item("strerror", io.to_string())?;
        }
        Ok(make(output_error_class(py)?, error_chain(e), &kwargs))
    };
    build().unwrap_or_else(|err| err)
}

/// Replaces `<dict>:LINE` and `<dict>:LINE:COLUMN` by `<dict>`, and drops
/// ` at line LINE` (the lines of the TOML that `from_dict` writes mean
/// nothing to the caller, who wrote a dict).
pub fn strip_dict_lines(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    let marker_dict = DICT_FILE;
    let marker_line = " at line ";
    loop {
        let next_dict = rest.find(marker_dict).map(|i| (i, marker_dict.len()));
        let next_line = rest.find(marker_line).map(|i| (i, marker_line.len()));
        let next = match (next_dict, next_line) {
            (Some(a), Some(b)) => Some(if a.0 <= b.0 { (a, true) } else { (b, false) }),
            (Some(a), None) => Some((a, true)),
            (None, Some(b)) => Some((b, false)),
            (None, None) => None,
        };
        let Some(((at, len), is_dict)) = next else {
            out.push_str(rest);
            return out;
        };
        let after = &rest[at + len..];
        if is_dict {
            out.push_str(&rest[..at + len]);
            // Up to two `:DIGITS` groups (line, column).
            let mut tail = after;
            for _ in 0..2 {
                let digits = tail
                    .strip_prefix(':')
                    .map(|t| t.len() - t.trim_start_matches(|c: char| c.is_ascii_digit()).len())
                    .unwrap_or(0);
                if digits == 0 {
                    break;
                }
                tail = &tail[1 + digits..];
            }
            rest = tail;
        } else {
            let digits = after.len() - after.trim_start_matches(|c: char| c.is_ascii_digit()).len();
            if digits == 0 {
                out.push_str(&rest[..at + len]);
                rest = after;
            } else {
                out.push_str(&rest[..at]);
                rest = &after[digits..];
            }
        }
    }
}

/// The Python exception for a scene error. `from_dict` is true for scenes
/// given as dicts: then `line` is None and messages name `<dict>` without
/// lines.
pub fn scene_file_error(py: Python<'_>, e: &SceneFileError, from_dict: bool) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let (class, io) = match e {
            SceneFileError::Read { source, .. } | SceneFileError::ObjRead { source, .. } => {
                let class = if source.kind() == std::io::ErrorKind::NotFound {
                    scene_not_found_class(py)?
                } else {
                    scene_read_error_class(py)?
                };
                (class, Some(source))
            }
            _ => (scene_error_class(py)?, None),
        };
        let message = if from_dict {
            strip_dict_lines(&e.to_string())
        } else {
            e.to_string()
        };
        let kwargs = PyDict::new(py);
        kwargs.set_item("file", path_string(e.file()))?;
        kwargs.set_item("line", if from_dict { None } else { e.line() })?;
        kwargs.set_item("key", e.key())?;
        kwargs.set_item("obj_file", e.obj_file().map(path_string))?;
        kwargs.set_item("obj_line", e.obj_line())?;
        if let Some(source) = io {
            kwargs.set_item("errno", source.raw_os_error())?;
            kwargs.set_item("strerror", source.to_string())?;
            let filename = e.obj_file().unwrap_or_else(|| e.file());
            kwargs.set_item("filename", path_string(filename))?;
        }
        Ok(make(class, message, &kwargs))
    };
    build().unwrap_or_else(|err| err)
}

pub fn path_string(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}
