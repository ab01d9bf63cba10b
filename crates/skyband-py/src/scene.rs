//! `skyband.Scene`, `skyband.load_scene` and `Scene.from_dict`: a loaded
//! scene file and the illuminance query on numpy arrays (`Scene.render` is
//! in [`crate::image`]).

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use numpy::{IntoPyArray, PyArray3, PyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use skyband::radiosity::Radiosity;
use skyband::sun::Sun;
use skyband::{Daylight, Illuminance};
use skyband_scene::LoadedScene;

use crate::arrays::{check_finite, normalised, read_vectors, to_array};
use crate::dict::dict_to_toml;
use crate::errors::{input_error, path_string, scene_file_error, strip_dict_lines, DICT_FILE};
use crate::image::{render, RenderArgs};
use crate::sky::{wrap_sky, PySky, PySunPosition};

/// The result columns of `Scene.illuminance`, in the order of the CLI's CSV
/// output (`skyband points`, crates/skyband-cli/src/points.rs, docs/conventions.md, "Result columns").
pub const OUTPUT_COLUMNS: [&str; 6] = Illuminance::COLUMNS;

fn columns(e: &Illuminance) -> [f64; 6] {
    e.values()
}

/// Points computed per release of the GIL; between two such chunks Python
/// signal handlers run, so Ctrl-C interrupts a long calculation.
const POINTS_PER_CHUNK: usize = 1024;

/// A scene ready for calculation: geometry, materials, sky, sun, ground,
/// settings and camera, from a scene file or a dict.
#[pyclass(module = "skyband", name = "Scene", frozen)]
pub struct PyScene {
    loaded: LoadedScene,
    from_dict: bool,
    /// The interreflection under the scene's daylight, solved on first use
    /// (when the settings ask for it).
    radiosity: OnceLock<Option<Arc<Radiosity>>>,
    /// What the surfaces see for annual runs (the sky grid and, with
    /// interreflection, the form factors), computed on first use and kept
    /// for every later `Scene.annual` call (a cluster worker computes it
    /// once for all its chunks of points).
    surface_views: OnceLock<Arc<skyband::annual::SurfaceViews>>,
}

impl PyScene {
    fn new(loaded: LoadedScene, from_dict: bool) -> Self {
        PyScene {
            loaded,
            from_dict,
            radiosity: OnceLock::new(),
            surface_views: OnceLock::new(),
        }
    }

    /// The scene as read.
    pub fn loaded(&self) -> &LoadedScene {
        &self.loaded
    }

    /// The solved interreflection (call with the GIL released: the first
    /// call solves it).
    pub fn radiosity(&self) -> Option<Arc<Radiosity>> {
        self.radiosity
            .get_or_init(|| self.loaded.solve_interreflection(&|_, _| {}).map(Arc::new))
            .clone()
    }

    /// Illuminance at `points` under the scene's daylight, or a message
    /// naming the first point whose result is not finite.
    fn illuminance_many(
        &self,
        points: &[(glam::DVec3, glam::DVec3)],
        first_index: usize,
    ) -> Result<Vec<Illuminance>, String> {
        let radiosity = self.radiosity();
        let engine_points = self.loaded.frame.points(points);
        let results = self
            .loaded
            .evaluator(radiosity.as_deref())
            .illuminance_many(&engine_points, &|_| {});
        for (k, e) in results.iter().enumerate() {
            if let Some((column, _)) = e.non_finite_column() {
                return Err(format!(
                    "the result `{column}` at point {} {} is not finite; the inputs are out \
                     of the range the engine computes in",
                    first_index + k,
                    points[k].0
                ));
            }
        }
        Ok(results)
    }
}

/// A pool of `threads` workers, or None for rayon's global pool (all
/// cores); 0 raises `InputError`.
pub fn thread_pool(py: Python<'_>, threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
    match threads {
        None => Ok(None),
        Some(0) => Err(input_error(py, "threads must be at least 1")),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map(Some)
            .map_err(|e| input_error(py, format!("cannot start {t} threads: {e}"))),
    }
}

/// Reads the scene file at `path` (TOML, docs/scene-reference.md). Raises
/// `SceneError` (with `file`, `line` and `key`) for anything wrong in it,
/// `SceneNotFoundError` / `SceneReadError` when it (or an OBJ file it names)
/// cannot be read.
#[pyfunction]
pub fn load_scene(py: Python<'_>, path: PathBuf) -> PyResult<PyScene> {
    let loaded = py
        .detach(|| skyband_scene::load_scene(&path))
        .map_err(|e| scene_file_error(py, &e, false))?;
    Ok(PyScene::new(loaded, false))
}

/// The TOML text that `Scene.from_dict(d)` reads (save it to run the same
/// scene with the command line).
#[pyfunction]
pub fn scene_to_toml(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<String> {
    dict_to_toml(py, d)
}

/// `points` (N, 3) and `normals` (N, 3) or (3,) as (point, unit normal)
/// pairs; `InputError` for bad shapes, non-finite values or zero normals.
fn point_pairs(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    normals: &Bound<'_, PyAny>,
) -> PyResult<Vec<(glam::DVec3, glam::DVec3)>> {
    let p = read_vectors(py, points, "points")?;
    if p.shape.len() != 1 {
        return Err(input_error(
            py,
            format!(
                "points must have shape (N, 3), got {} axes",
                p.shape.len() + 1
            ),
        ));
    }
    check_finite(py, &p, "points")?;
    let n = normalised(py, read_vectors(py, normals, "normals")?, "normals")?;
    let count = p.data.len();
    let pairs: Vec<_> = match n.shape.as_slice() {
        [] => p.data.iter().map(|x| (*x, n.data[0])).collect(),
        [m] if *m == count => p.data.iter().copied().zip(n.data).collect(),
        _ => {
            return Err(input_error(
                py,
                format!(
                    "normals must have shape ({count}, 3) like points, or (3,), got {:?}",
                    n.shape.iter().chain([&3]).collect::<Vec<_>>()
                ),
            ))
        }
    };
    Ok(pairs)
}

#[pymethods]
impl PyScene {
    /// A scene from a dict of the scene-file schema (what `tomllib.load`
    /// gives for a scene file; keys whose value is None are left out).
    /// Relative paths (OBJ files) are taken from `base_dir`, by default the
    /// current directory. Errors are those of a file named `<dict>`, without
    /// line numbers.
    #[staticmethod]
    #[pyo3(signature = (d, base_dir = None))]
    fn from_dict(
        py: Python<'_>,
        d: &Bound<'_, PyAny>,
        base_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        let text = dict_to_toml(py, d)?;
        let base_dir = base_dir.unwrap_or_else(|| PathBuf::from("."));
        let loaded = py
            .detach(|| skyband_scene::parse_scene_str(&text, Path::new(DICT_FILE), &base_dir))
            .map_err(|e| scene_file_error(py, &e, true))?;
        Ok(Self::new(loaded, true))
    }

    /// Illuminance at points on surfaces: `points` and `normals` of shape
    /// (N, 3) (or `normals` of shape (3,), one normal for every point), in
    /// metres, world frame (x east, y north, z up). Normals need not be unit
    /// length (they are normalised, as the CLI does); zero or non-finite
    /// values raise `InputError`.
    ///
    /// Returns a dict of float64 arrays of shape (N,), keyed as the CLI's CSV
    /// columns: `sky_lux` (all light but direct sun: sky, ground and
    /// interreflected), `ground_lux` (its part from the ground), `sun_lux`,
    /// `total_lux` (lux) and `daylight_factor` (percent). The GIL is released
    /// while computing; `threads` sets the number of worker threads (default:
    /// all cores). Results are the same bits at any thread count.
    #[pyo3(signature = (points, normals, *, threads = None))]
    fn illuminance<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        normals: &Bound<'py, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let pairs = point_pairs(py, points, normals)?;
        let count = pairs.len();
        let pool = thread_pool(py, threads)?;
        let mut out: [Vec<f64>; 6] = std::array::from_fn(|_| Vec::with_capacity(count));
        for (c, chunk) in pairs.chunks(POINTS_PER_CHUNK).enumerate() {
            let results = py
                .detach(|| {
                    let run = || self.illuminance_many(chunk, c * POINTS_PER_CHUNK);
                    match &pool {
                        Some(pool) => pool.install(run),
                        None => run(),
                    }
                })
                .map_err(|m| input_error(py, m))?;
            for e in &results {
                for (column, x) in out.iter_mut().zip(columns(e)) {
                    column.push(x);
                }
            }
            py.check_signals()?;
        }
        let dict = PyDict::new(py);
        for (name, values) in OUTPUT_COLUMNS.iter().zip(out) {
            dict.set_item(*name, to_array(py, &[count], values)?)?;
        }
        Ok(dict)
    }

    /// The view of the scene's `[camera]`: a float32 array of shape
    /// (height, width, 3), RGB in cd/m², rows from the top, the pixels that
    /// `skyband render` computes for the same scene and options, bit for
    /// bit. `width` and `height` override the camera's size (the horizontal
    /// field of view stays), `samples` (anti-aliasing, 1..=16), `tolerance`
    /// and `exposure` the `[render]` table; `exact` evaluates the kernel at
    /// every sample (slow, for checking). With `output` (a `.png`, `.hdr` or
    /// `.exr` path) the image is also written as `skyband render -o` writes
    /// it (PNG tone-mapped with `exposure`, default `[render] exposure`,
    /// else automatic on the surface pixels; with daylight-factor colour
    /// belts, contour lines and a legend when `belts` is true or
    /// `belt_thresholds` (percent) is given, else as `[render] belts` says).
    /// The GIL is released while
    /// rendering; `threads` sets the worker threads (default: all cores),
    /// and the pixels are the same bits at any count. Raises `SceneError`
    /// when the scene has no camera, `InputError` for bad options and
    /// `OutputError` when the file cannot be written.
    #[pyo3(signature = (*, width = None, height = None, samples = None, tolerance = None, exact = false, threads = None, output = None, exposure = None, belts = None, belt_thresholds = None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        width: Option<i64>,
        height: Option<i64>,
        samples: Option<i64>,
        tolerance: Option<f64>,
        exact: bool,
        threads: Option<usize>,
        output: Option<PathBuf>,
        exposure: Option<&Bound<'py, PyAny>>,
        belts: Option<bool>,
        belt_thresholds: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyArray3<f32>>> {
        let args = RenderArgs {
            belts,
            belt_thresholds,
            width,
            height,
            samples,
            tolerance,
            exact,
            threads,
            output,
            exposure,
        };
        render(py, self, args)
    }

    /// A year of daylight at points from the EPW weather file `weather`
    /// (as `skyband annual`): `points` and `normals` as for
    /// `illuminance()`. Returns a dict with `total_lux` and `direct_sun_lux`,
    /// float32 arrays of shape (N, 8760) (0 at night, NaN where the weather
    /// file has no value), `diffuse_horizontal_lux` (8760,) of the sky, and
    /// `site` (latitude, longitude, elevation). The scene's site is its
    /// `[site]`, else the weather file's location. The GIL is released.
    #[pyo3(signature = (weather, points, normals, *, threads = None))]
    fn annual<'py>(
        &self,
        py: Python<'py>,
        weather: PathBuf,
        points: &Bound<'py, PyAny>,
        normals: &Bound<'py, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let pairs = point_pairs(py, points, normals)?;
        let w = py
            .detach(|| skyband_weather::Weather::read(&weather))
            .map_err(|e| input_error(py, e.to_string()))?;
        let loaded = &self.loaded;
        let site = loaded.site.as_ref().map(|s| s.site).unwrap_or_else(|| {
            let l = w.location();
            skyband::sun::position::Site {
                latitude_deg: l.latitude_deg,
                longitude_deg: l.longitude_deg,
                elevation_m: l.elevation_m,
            }
        });
        let options = loaded
            .site
            .as_ref()
            .map_or_else(Default::default, |s| s.options);
        let pool = thread_pool(py, threads)?;
        let (hourly, year) = py
            .detach(|| {
                let run = || -> Result<_, String> {
                    let year = skyband_scene::annual::annual_daylight(&w, &site, &options)
                        .map_err(|e| e.to_string())?;
                    let surfaces = self.surface_views.get_or_init(|| {
                        Arc::new(skyband::annual::SurfaceViews::compute(
                            &loaded.scene,
                            &loaded.settings,
                            &|_, _| {},
                        ))
                    });
                    let c = skyband::annual::Coefficients::for_sensors(
                        surfaces,
                        &loaded.scene,
                        &loaded.frame.points(&pairs),
                        &loaded.settings,
                        &|_, _| {},
                    );
                    let mut h = c.hourly(&loaded.scene, &year.hours, &|_| {});
                    let nh = h.hours;
                    for (k, valid) in year.valid.iter().enumerate() {
                        if !valid {
                            for p in 0..pairs.len() {
                                h.total_lux[p * nh + k] = f32::NAN;
                                h.direct_sun_lux[p * nh + k] = f32::NAN;
                            }
                        }
                    }
                    Ok((h, year))
                };
                match &pool {
                    Some(pool) => pool.install(run),
                    None => run(),
                }
            })
            .map_err(|e| input_error(py, e))?;
        let n = pairs.len();
        let d = PyDict::new(py);
        let m = |v: Vec<f32>| {
            numpy::ndarray::Array2::from_shape_vec((n, hourly.hours), v)
                .map(|a| a.into_pyarray(py))
                .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
        };
        d.set_item("total_lux", m(hourly.total_lux.clone())?)?;
        d.set_item("direct_sun_lux", m(hourly.direct_sun_lux.clone())?)?;
        d.set_item(
            "diffuse_horizontal_lux",
            year.diffuse_horizontal_lux.clone().into_pyarray(py),
        )?;
        let s = PyDict::new(py);
        s.set_item("latitude", site.latitude_deg)?;
        s.set_item("longitude", site.longitude_deg)?;
        s.set_item("elevation", site.elevation_m)?;
        d.set_item("site", s)?;
        Ok(d)
    }

    /// The glare of a view: `view` names a `[[view]]` of the scene, or
    /// `position` and `direction` (and `up`, default +Z) give one. The view
    /// is rendered as a `size` × `size` 180° fisheye (as `skyband glare`,
    /// the same numbers) and evaluated: a dict with `dgp` (daylight glare
    /// probability), `class` ("imperceptible" … "intolerable"), `ev_lux`
    /// (vertical eye illuminance), `sources` (luminance, solid_angle,
    /// direction, position_index of each) and `image` ((size, size, 3)
    /// float32, cd/m²). With `output` (.hdr, .exr, .png) the fisheye is
    /// also written (an .hdr for evalglare). The GIL is released.
    #[pyo3(signature = (view = None, *, position = None, direction = None, up = None, size = 800, threads = None, output = None))]
    #[allow(clippy::too_many_arguments)]
    fn glare<'py>(
        &self,
        py: Python<'py>,
        view: Option<String>,
        position: Option<[f64; 3]>,
        direction: Option<[f64; 3]>,
        up: Option<[f64; 3]>,
        size: i64,
        threads: Option<usize>,
        output: Option<PathBuf>,
    ) -> PyResult<Bound<'py, PyDict>> {
        crate::glare::glare(
            py,
            self,
            crate::glare::GlareArgs {
                view,
                position,
                direction,
                up,
                size,
                threads,
                output,
            },
        )
    }

    /// The names of the scene's `[[view]]` tables, in file order.
    #[getter]
    fn view_names(&self) -> Vec<String> {
        self.loaded.views.iter().map(|v| v.name.clone()).collect()
    }

    /// The names of the scene's `[[grid]]` tables, in file order.
    #[getter]
    fn grid_names(&self) -> Vec<String> {
        self.loaded.grids.iter().map(|g| g.name.clone()).collect()
    }

    /// Computes the `[[grid]]` named `name` (as `skyband grid` does): a dict
    /// with `points` and `normals` ((N, 3) arrays), the illuminance columns
    /// of `illuminance()` ((N,) arrays), `shape` ((columns, rows) for a
    /// rectangle grid, else None) and `summary` (mean, median, min, max,
    /// uniformity and `share_at_or_above` for `thresholds`, percent).
    #[pyo3(signature = (name, *, thresholds = vec![1.0, 2.0, 5.0]))]
    fn grid<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        thresholds: Vec<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let Some(grid) = self.loaded.grids.iter().find(|g| g.name == name) else {
            let known: Vec<&str> = self.loaded.grids.iter().map(|g| g.name.as_str()).collect();
            return Err(input_error(
                py,
                format!(
                    "no grid named {name:?} (the scene has: {})",
                    known.join(", ")
                ),
            ));
        };
        let points = grid.points();
        let results = py
            .detach(|| self.illuminance_many(&points, 0))
            .map_err(|m| input_error(py, m))?;
        let count = points.len();
        let dict = PyDict::new(py);
        let flat = |f: &dyn Fn(&(glam::DVec3, glam::DVec3)) -> glam::DVec3| -> Vec<f64> {
            points.iter().flat_map(|p| f(p).to_array()).collect()
        };
        dict.set_item("points", to_array(py, &[count, 3], flat(&|p| p.0))?)?;
        dict.set_item("normals", to_array(py, &[count, 3], flat(&|p| p.1))?)?;
        let mut out: [Vec<f64>; 6] = std::array::from_fn(|_| Vec::with_capacity(count));
        for e in &results {
            for (column, x) in out.iter_mut().zip(columns(e)) {
                column.push(x);
            }
        }
        let df = out[5].clone();
        for (col, values) in OUTPUT_COLUMNS.iter().zip(out) {
            dict.set_item(*col, to_array(py, &[count], values)?)?;
        }
        dict.set_item("shape", grid.shape())?;
        let s = skyband::analysis::GridSummary::of(&df, &thresholds)
            .ok_or_else(|| input_error(py, "the grid gave no finite values"))?;
        let summary = PyDict::new(py);
        for (k, v) in [
            ("mean", s.mean),
            ("median", s.median),
            ("min", s.min),
            ("max", s.max),
            ("uniformity", s.uniformity),
        ] {
            summary.set_item(k, v)?;
        }
        let shares = PyDict::new(py);
        for (t, f) in &s.shares {
            shares.set_item(*t, *f)?;
        }
        summary.set_item("share_at_or_above", shares)?;
        dict.set_item("summary", summary)?;
        Ok(dict)
    }

    /// The same scene (geometry, materials, settings, camera, grids shared)
    /// under another sky: `sky` a `skyband.sky` object with a level, and
    /// `direct_normal_illuminance` (lux) a direct sun at the sky's sun
    /// position (default: none). The interreflection, if the settings ask
    /// for it, is solved anew for the new daylight on first use.
    #[pyo3(signature = (sky, *, direct_normal_illuminance = None))]
    fn with_sky(
        &self,
        py: Python<'_>,
        sky: &Bound<'_, PySky>,
        direct_normal_illuminance: Option<f64>,
    ) -> PyResult<Self> {
        let sky = sky.get().engine_sky(py)?.clone();
        let sun = match direct_normal_illuminance {
            None => None,
            Some(e) if e.is_finite() && e >= 0.0 => {
                let Some(position) = sky.sun() else {
                    return Err(input_error(
                        py,
                        "direct_normal_illuminance needs a sky with a sun position",
                    ));
                };
                Some(Sun {
                    position,
                    direct_normal_illuminance_lux: e,
                })
            }
            Some(e) => {
                return Err(input_error(
                    py,
                    format!("direct_normal_illuminance must be finite and >= 0 lux, got {e}"),
                ))
            }
        };
        let mut loaded = self.loaded.clone();
        loaded.sky_description = format!(
            "{} sky, zenith luminance {} cd/m², unobstructed horizontal illuminance {:.0} lux (set from Python)",
            sky.model().name(),
            sky.zenith_luminance_cd_m2(),
            sky.horizontal_illuminance_lux()
        );
        loaded.daylight = Daylight::new(sky, sun);
        Ok(Self::new(loaded, self.from_dict))
    }

    /// The sky (a `skyband.sky` object).
    #[getter]
    fn sky(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        wrap_sky(py, self.loaded.daylight.sky())
    }

    /// The position of the sun of the `[sun]` table (or of the sky), if any.
    #[getter]
    fn sun(&self) -> Option<PySunPosition> {
        self.loaded
            .daylight
            .sun()
            .map(|s| s.position)
            .or_else(|| self.loaded.daylight.sky().sun())
            .map(|inner| PySunPosition { inner })
    }

    /// Direct normal illuminance of the sun, lux; None without direct sun.
    #[getter]
    fn direct_normal_illuminance(&self) -> Option<f64> {
        self.loaded
            .daylight
            .sun()
            .map(|s| s.direct_normal_illuminance_lux)
    }

    /// Reflectance of the infinite ground plane.
    #[getter]
    fn ground_reflectance(&self) -> f64 {
        self.loaded.scene.ground_reflectance()
    }

    /// Unobstructed horizontal illuminance from the sky alone, lux (the
    /// denominator of the daylight factor).
    #[getter]
    fn horizontal_illuminance(&self) -> f64 {
        self.loaded.daylight.sky_horizontal_illuminance_lux()
    }

    /// Unobstructed horizontal illuminance from sky and sun, lux (what
    /// lights the ground).
    #[getter]
    fn global_horizontal_illuminance(&self) -> f64 {
        self.loaded.daylight.global_horizontal_illuminance_lux()
    }

    /// One line about the sky, as the CLI prints it.
    #[getter]
    fn sky_description(&self) -> String {
        self.loaded.sky_description.clone()
    }

    /// Warnings from loading (degenerate triangles, empty OBJ files, ...).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        if self.from_dict {
            self.loaded
                .warnings
                .iter()
                .map(|w| strip_dict_lines(w))
                .collect()
        } else {
            self.loaded.warnings.clone()
        }
    }

    /// The scene file as given, or `<dict>`.
    #[getter]
    fn source(&self) -> String {
        path_string(&self.loaded.source)
    }

    /// Every file the scene was read from: the scene file (none for a
    /// dict), then the mesh and points files it names, as resolved paths.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.loaded.inputs.iter().map(|p| path_string(p)).collect()
    }

    /// Number of triangles in the scene (openings and degenerate ones removed).
    #[getter]
    fn triangle_count(&self) -> usize {
        self.loaded.scene.triangles().len()
    }

    /// The scene's triangles (openings and degenerate ones removed) as a
    /// float64 array of shape (T, 3, 3): triangle, vertex, x/y/z in metres,
    /// in the file's coordinates.
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let t = self.loaded.scene.triangles();
        let frame = &self.loaded.frame;
        let xyz: Vec<f64> = t
            .iter()
            .flat_map(|t| {
                t.vertices
                    .iter()
                    .flat_map(|&v| frame.point_to_file(v).to_array())
            })
            .collect();
        to_array(py, &[t.len(), 3, 3], xyz)
    }

    /// Names of the materials, in the order of their ids.
    #[getter]
    fn material_names(&self) -> Vec<String> {
        self.loaded
            .scene
            .materials()
            .iter()
            .map(|m| m.name.clone())
            .collect()
    }

    /// True when the scene computes light reflected between surfaces.
    #[getter]
    fn interreflection(&self) -> bool {
        self.loaded.settings.interreflection
    }

    /// The `[camera]` table as a dict (`position`, `look_at`, `up`, `fov`,
    /// `width`, `height`, `projection`), or None.
    #[getter]
    fn camera<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(c) = &self.loaded.camera else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("position", c.position.to_vec())?;
        d.set_item("look_at", c.look_at.to_vec())?;
        d.set_item("up", c.up.to_vec())?;
        d.set_item("fov", c.fov_deg)?;
        d.set_item("width", c.width)?;
        d.set_item("height", c.height)?;
        d.set_item("projection", c.projection.name())?;
        Ok(Some(d))
    }

    fn __repr__(&self) -> String {
        format!(
            "<skyband.Scene {}: {} triangles, {}>",
            self.source(),
            self.triangle_count(),
            self.loaded.sky_description
        )
    }
}
