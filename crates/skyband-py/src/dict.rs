//! `Scene.from_dict`: a Python mapping, written as the TOML text of a scene
//! file, which the scene reader then reads like any file (same schema, same
//! checks, same messages).
//!
//! Values: `bool`, `int` (or anything with `__index__`), `float` (or anything
//! with `__float__`, e.g. numpy scalars), `str`, `os.PathLike` (written as its
//! `os.fspath` string), mappings with `str` keys, and lists, tuples and numpy
//! arrays. A key whose value is `None` is left out, as if it were not there.
//! Anything else is a `SceneError` naming the key.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyMapping, PyString, PyTuple};

use crate::errors::{scene_file_error, DICT_FILE};

/// The TOML text of the scene mapping `d`.
pub fn dict_to_toml(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<String> {
    let table = match value(py, d, "")? {
        Some(toml::Value::Table(t)) => t,
        _ => {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "a scene dict must be a mapping, not {}",
                type_name(d)
            )))
        }
    };
    // Every value was built from TOML types, so this cannot fail; a failure
    // would be a bug here, reported as a SceneError rather than a panic.
    toml::to_string(&table).map_err(|e| invalid(py, "", &format!("cannot write the scene: {e}")))
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_owned())
}

/// A `SceneError` about `key` of the dict.
fn invalid(py: Python<'_>, key: &str, message: &str) -> PyErr {
    let e = skyband_scene::SceneFileError::Invalid {
        file: DICT_FILE.into(),
        line: 0,
        key: if key.is_empty() {
            "(top level)".to_owned()
        } else {
            key.to_owned()
        },
        message: message.to_owned(),
    };
    scene_file_error(py, &e, true)
}

/// `parent.key`, quoting keys that are not bare words (as the scene reader
/// names them).
fn join(parent: &str, key: &str) -> String {
    let bare = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    let key = if bare {
        key.to_owned()
    } else {
        format!("{key:?}")
    };
    if parent.is_empty() {
        key
    } else {
        format!("{parent}.{key}")
    }
}

/// The TOML value of `v` at key path `path`; `None` for Python's `None`.
fn value(py: Python<'_>, v: &Bound<'_, PyAny>, path: &str) -> PyResult<Option<toml::Value>> {
    if v.is_none() {
        return Ok(None);
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(v.extract()?)));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(Some(toml::Value::String(v.extract()?)));
    }
    if v.is_instance_of::<PyInt>() {
        return integer(py, v, path).map(Some);
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Some(toml::Value::Float(v.extract()?)));
    }
    if let Ok(m) = v.cast::<PyMapping>() {
        let mut table = toml::Table::new();
        for item in m.items()?.iter() {
            let (k, x): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
            let Ok(k) = k.extract::<String>() else {
                let message = format!(
                    "keys must be strings, not {} ({})",
                    type_name(&k),
                    k.repr()?
                );
                return Err(invalid(py, path, &message));
            };
            let key_path = join(path, &k);
            if let Some(x) = value(py, &x, &key_path)? {
                table.insert(k, x);
            }
        }
        return Ok(Some(toml::Value::Table(table)));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut array = toml::value::Array::new();
        for (i, x) in v.try_iter()?.enumerate() {
            let item_path = format!("{path}[{i}]");
            match value(py, &x?, &item_path)? {
                Some(x) => array.push(x),
                None => {
                    return Err(invalid(
                        py,
                        &item_path,
                        "None is not a value (TOML has no null)",
                    ))
                }
            }
        }
        return Ok(Some(toml::Value::Array(array)));
    }
    let os = py.import("os")?;
    if v.is_instance(&os.getattr("PathLike")?)? {
        return value(py, &os.call_method1("fspath", (v,))?, path);
    }
    // numpy arrays and scalars: their tolist() gives lists and plain numbers.
    if v.hasattr("tolist")? {
        return value(py, &v.call_method0("tolist")?, path);
    }
    if v.hasattr("__index__")? {
        return integer(py, &v.call_method0("__index__")?, path).map(Some);
    }
    if v.hasattr("__float__")? {
        return Ok(Some(toml::Value::Float(
            v.call_method0("__float__")?.extract()?,
        )));
    }
    let message = format!(
        "a value of type {} cannot be written to a scene (expected bool, int, float, str, path, dict or list)",
        type_name(v)
    );
    Err(invalid(py, path, &message))
}

fn integer(py: Python<'_>, v: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    match v.extract::<i64>() {
        Ok(i) => Ok(toml::Value::Integer(i)),
        Err(_) => Err(invalid(
            py,
            path,
            &format!("integer {v} does not fit in 64 bits"),
        )),
    }
}
