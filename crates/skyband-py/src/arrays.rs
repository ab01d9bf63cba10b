//! numpy arrays of 3-vectors in, numpy arrays of numbers out.

use glam::DVec3;
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayDyn, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::input_error;

/// Vectors read from an array of shape (..., 3).
pub struct Vectors {
    pub data: Vec<DVec3>,
    /// The array's shape without its last axis (empty for a single (3,) vector).
    pub shape: Vec<usize>,
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Reads `obj` (a numpy array or anything `numpy.asarray` takes, converted
/// to float64) of shape (..., 3). `what` names it in errors.
pub fn read_vectors(py: Python<'_>, obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vectors> {
    let array: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj.extract()?;
    let shape = array.shape().to_vec();
    if shape.last() != Some(&3) {
        return Err(input_error(
            py,
            format!(
                "{what} must have shape (..., 3) (x, y, z in the last axis), got shape {}",
                shape_text(&shape)
            ),
        ));
    }
    let view = array.as_array();
    let flat: Vec<f64> = view.iter().copied().collect();
    let data = flat
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect();
    Ok(Vectors {
        data,
        shape: shape[..shape.len() - 1].to_vec(),
    })
}

/// Index `i` of a flat list of vectors of array shape `shape`, as `[a, b]`.
pub fn index_text(shape: &[usize], mut i: usize) -> String {
    let mut parts = vec![0; shape.len()];
    for (k, n) in shape.iter().enumerate().rev() {
        if *n > 0 {
            parts[k] = i % n;
            i /= n;
        }
    }
    format!(
        "[{}]",
        parts
            .iter()
            .map(|n| n.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Checks that every vector is finite.
pub fn check_finite(py: Python<'_>, v: &Vectors, what: &str) -> PyResult<()> {
    match v.data.iter().position(|d| !d.is_finite()) {
        None => Ok(()),
        Some(i) => Err(input_error(
            py,
            format!(
                "{what}{} = {:?} is not finite",
                index_text(&v.shape, i),
                v.data[i].to_array()
            ),
        )),
    }
}

/// Normalises every vector (as the CLI does with normals), refusing zero and
/// non-finite ones.
pub fn normalised(py: Python<'_>, mut v: Vectors, what: &str) -> PyResult<Vectors> {
    check_finite(py, &v, what)?;
    for (i, d) in v.data.iter_mut().enumerate() {
        *d = skyband::geometry::unit_direction(*d).ok_or_else(|| {
            input_error(
                py,
                format!("{what}{} is the zero vector", index_text(&v.shape, i)),
            )
        })?;
    }
    Ok(v)
}

/// A float64 numpy array of shape `shape` holding `values` (row-major).
pub fn to_array<'py>(
    py: Python<'py>,
    shape: &[usize],
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = ArrayD::from_shape_vec(IxDyn(shape), values)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py))
}
