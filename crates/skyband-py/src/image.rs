//! `Scene.render()` and `skyband.write_image()`: the view of a scene's
//! `[camera]` as an (H, W, 3) float32 array in cd/m², and image files
//! written as `skyband render` writes them. Camera and settings come from
//! `skyband_image::render_view` and the files from
//! `skyband_image::write_image`, the code the command line runs, so the
//! same scene gives the same pixels, bit for bit, and the same file (but
//! for the command line in the header).
//!
//! ```python
//! image = scene.render(width=480, height=320)           # (320, 480, 3) float32, cd/m²
//! scene.render(output="view.hdr")                       # also writes the file, as the CLI does
//! skyband.write_image("view.exr", image, scene=scene)   # any (H, W, 3) array in cd/m²
//! ```

use std::path::{Path, PathBuf};

use numpy::ndarray::Array3;
use numpy::{AllowTypeChange, IntoPyArray, PyArray3, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt, PyString};
use skyband::render::tonemap::{AUTO_EXPOSURE_WORD, EXPOSURE_EXPECTED};
use skyband::render::{self, Exposure, Image, MAX_SAMPLES};
use skyband_image::{write_image as write_file, write_rendered, Format, Provenance};
use skyband_scene::{
    render_view, sun_description, RenderOptions, RenderSpec, ViewError, MAX_IMAGE_SIZE,
};
use skyband_scene::{Limits, LoadedScene};

use crate::errors::{image_error, input_error, path_string, scene_key_error};
use crate::scene::{thread_pool, PyScene};

/// What `Scene.render` was given, besides the scene.
pub struct RenderArgs<'a, 'py> {
    pub width: Option<i64>,
    pub height: Option<i64>,
    pub samples: Option<i64>,
    pub tolerance: Option<f64>,
    pub exact: bool,
    pub threads: Option<usize>,
    pub output: Option<PathBuf>,
    pub exposure: Option<&'a Bound<'py, PyAny>>,
    pub belts: Option<bool>,
    pub belt_thresholds: Option<Vec<f64>>,
}

/// A width or height for `render_view`, which refuses 0 and sizes above
/// [`MAX_IMAGE_SIZE`] (so negative and huge values are clamped to those).
fn size(v: Option<i64>) -> Option<u32> {
    v.map(|v| v.clamp(0, MAX_IMAGE_SIZE as i64 + 1) as u32)
}

/// Refuses an image of more pixels than the limit in force
/// (`SKYBAND_MAX_PIXELS`, as `skyband render` does), before any work.
pub(crate) fn check_pixels(py: Python<'_>, width: u32, height: u32) -> PyResult<()> {
    let limits = Limits::from_env().map_err(|e| {
        input_error(
            py,
            format!(
                "{}={}: not a whole number of at least 1",
                e.variable, e.value
            ),
        )
    })?;
    limits
        .check_pixels(width, height, "width × height")
        .map_err(|m| input_error(py, m))
}

/// `exposure`: None, `"auto"` or a factor k > 0 in 1/(cd/m²).
fn parse_exposure(py: Python<'_>, e: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Exposure>> {
    let Some(e) = e.filter(|e| !e.is_none()) else {
        return Ok(None);
    };
    let parsed = if e.is_instance_of::<PyString>() {
        let word = e.extract::<String>()?;
        (word == AUTO_EXPOSURE_WORD).then_some(Exposure::Auto)
    } else if !e.is_instance_of::<PyBool>()
        && (e.is_instance_of::<PyFloat>() || e.is_instance_of::<PyInt>())
    {
        e.extract::<f64>().ok().and_then(Exposure::fixed)
    } else {
        None
    };
    parsed.map(Some).ok_or_else(|| {
        input_error(
            py,
            format!(
                "exposure must be {EXPOSURE_EXPECTED}, got {}",
                e.repr().map(|r| r.to_string()).unwrap_or_default()
            ),
        )
    })
}

/// The format of `path`, checked before any work.
fn check_format(py: Python<'_>, path: &Path) -> PyResult<Format> {
    Format::of(path).map_err(|e| image_error(py, &e))
}

fn view_error(py: Python<'_>, e: ViewError) -> PyErr {
    match &e {
        ViewError::NoCamera { scene } | ViewError::Camera { scene, .. } => {
            scene_key_error(py, &e, scene, "camera")
        }
        ViewError::TooSmall { .. }
        | ViewError::TooLarge { .. }
        | ViewError::BeltThresholds { .. } => input_error(py, e.to_string()),
    }
}

/// The command line of the headers of files written from Python.
pub(crate) fn made_by(what: &str, loaded: Option<&LoadedScene>) -> String {
    match loaded {
        Some(l) => format!("python: skyband {what}, scene {}", path_string(&l.source)),
        None => format!("python: skyband {what}"),
    }
}

pub(crate) fn to_array<'py>(py: Python<'py>, image: &Image) -> PyResult<Bound<'py, PyArray3<f32>>> {
    let flat: Vec<f32> = image.pixels.iter().flatten().copied().collect();
    let a = Array3::from_shape_vec((image.height as usize, image.width as usize, 3), flat)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py))
}

/// The file headers' provenance of an image of `loaded`.
pub(crate) fn provenance(
    loaded: &LoadedScene,
    made_by: String,
    camera: Option<&render::Camera>,
) -> Provenance {
    Provenance::new(
        made_by,
        loaded.sky_description.clone(),
        sun_description(loaded),
        camera,
    )
}

/// `Scene.render(...)`.
pub fn render<'py>(
    py: Python<'py>,
    scene: &PyScene,
    args: RenderArgs<'_, 'py>,
) -> PyResult<Bound<'py, PyArray3<f32>>> {
    let loaded = scene.loaded();
    let explicit_belts = args.belts == Some(true) || args.belt_thresholds.is_some();
    if let Some(path) = &args.output {
        if check_format(py, path)? != Format::Png && explicit_belts {
            return Err(input_error(
                py,
                format!(
                    "{}: colour belts are drawn on PNG images only (HDR and EXR hold luminance)",
                    path.display()
                ),
            ));
        }
    }
    let samples = match args.samples {
        None => None,
        Some(s) if (1..=MAX_SAMPLES as i64).contains(&s) => Some(s as u32),
        Some(s) => {
            return Err(input_error(
                py,
                format!("samples must be 1..={MAX_SAMPLES}, got {s}"),
            ))
        }
    };
    let options = RenderOptions {
        width: size(args.width),
        height: size(args.height),
        exact: args.exact,
        render: RenderSpec {
            samples,
            tolerance: args.tolerance,
            exposure: parse_exposure(py, args.exposure)?,
            belts: args
                .belts
                .or(args.belt_thresholds.is_some().then_some(true)),
            belt_thresholds: args.belt_thresholds,
        },
    };
    let view = render_view(loaded, &options).map_err(|e| view_error(py, e))?;
    check_pixels(py, view.camera.width, view.camera.height)?;
    let pool = thread_pool(py, args.threads)?;
    let rendered = py
        .detach(|| {
            let run = || {
                let radiosity = scene.radiosity();
                let evaluator = loaded.evaluator(radiosity.as_deref());
                let camera = loaded.frame.camera(&view.camera);
                render::render(&evaluator, &camera, &view.settings, &|_, _| {})
            };
            match &pool {
                Some(pool) => pool.install(run),
                None => run(),
            }
        })
        .map_err(|e| input_error(py, e.to_string()))?;
    if let Some(path) = &args.output {
        let prov = provenance(
            loaded,
            made_by("Scene.render", Some(loaded)),
            Some(&view.camera),
        );
        py.detach(|| write_rendered(path, &rendered, view.exposure, view.belts.as_ref(), &prov))
            .map_err(|e| image_error(py, &e))?;
    }
    to_array(py, &rendered.image)
}

/// Writes `image`, an array of shape (H, W, 3) in cd/m² (RGB, rows from the
/// top, as `Scene.render` returns), to `path` as `skyband render` writes
/// images: `.hdr` (Radiance RGBE, W/sr/m² at 179 lm/W), `.exr` (float RGB,
/// cd/m²) or `.png` (tone-mapped sRGB with `exposure`: `"auto"`, the 99th
/// percentile of all pixels at 80 % of white, or a factor k in 1/(cd/m²);
/// default the scene's `[render] exposure`, else `"auto"`). With `scene`,
/// the headers name its sky and sun and its camera (at the image's size).
/// The file is written to a temporary sibling and renamed into place: a
/// failed write leaves nothing behind and an existing file as it was.
/// Raises `InputError` for a bad extension, shape, non-finite values or
/// exposure, `OutputError` (an `OSError`) when the file cannot be written.
#[pyfunction]
#[pyo3(signature = (path, image, *, exposure = None, scene = None))]
pub fn write_image(
    py: Python<'_>,
    path: PathBuf,
    image: &Bound<'_, PyAny>,
    exposure: Option<&Bound<'_, PyAny>>,
    scene: Option<&Bound<'_, PyScene>>,
) -> PyResult<()> {
    check_format(py, &path)?;
    let array: PyArrayLikeDyn<'_, f32, AllowTypeChange> = image.extract()?;
    let shape = array.shape().to_vec();
    let (h, w) = match shape.as_slice() {
        [h, w, 3] if (1..=MAX_IMAGE_SIZE as usize).contains(h)
            && (1..=MAX_IMAGE_SIZE as usize).contains(w) =>
        {
            (*h, *w)
        }
        _ => {
            return Err(input_error(
                py,
                format!(
                    "image must have shape (height, width, 3) with sizes 1..={MAX_IMAGE_SIZE}, got {:?}",
                    shape
                ),
            ))
        }
    };
    let view = array.as_array();
    let mut img = Image::new(w as u32, h as u32);
    for (i, p) in img.pixels.iter_mut().enumerate() {
        let (y, x) = (i / w, i % w);
        *p = [view[[y, x, 0]], view[[y, x, 1]], view[[y, x, 2]]];
        if !p.iter().all(|c| c.is_finite()) {
            return Err(input_error(
                py,
                format!("image[{y}, {x}] = {p:?} is not finite"),
            ));
        }
    }
    let loaded = scene.map(|s| s.get().loaded());
    let exposure = parse_exposure(py, exposure)?
        .or_else(|| loaded.and_then(|l| l.render.exposure))
        .unwrap_or_default();
    let prov = match loaded {
        Some(l) => {
            let size = RenderOptions {
                width: Some(w as u32),
                height: Some(h as u32),
                ..RenderOptions::default()
            };
            let camera = render_view(l, &size).ok().map(|v| v.camera);
            provenance(l, made_by("write_image", Some(l)), camera.as_ref())
        }
        None => Provenance {
            command_line: made_by("write_image", None),
            sky: "not given (no scene)".to_owned(),
            sun: "not given (no scene)".to_owned(),
            view: None,
        },
    };
    py.detach(|| write_file(&path, &img, None, exposure, &prov, |_| {}))
        .map_err(|e| image_error(py, &e))
}
