//! # skyband-scene — scene files for skyband
//!
//! Reads a scene file (TOML, with geometry inline or in geometry files:
//! Wavefront OBJ with its MTL libraries, Radiance scene files, glTF 2.0 and
//! Honeybee HBJSON models, see `docs/imports.md`)
//! and returns a ready [`skyband::Scene`] plus what the command line needs:
//! the camera, warnings, and a one-line description of the sky. The engine
//! itself knows nothing of files; this crate is the only place that does.
//!
//! ```toml
//! [sky]
//! model = "cie-overcast"            # uniform | cie-overcast | cie-clear | cie-general | blend
//! zenith_luminance = 8000.0         # cd/m² (or horizontal_illuminance in lux)
//!
//! [sun]                             # optional
//! altitude = 40.0                   # degrees above the horizon
//! azimuth = 180.0                   # degrees clockwise from north
//! direct_normal_illuminance = 80000.0   # lux; omit for no direct sun
//!
//! [ground]
//! reflectance = 0.2
//!
//! [materials.wall]
//! reflectance = 0.5                 # or [r, g, b]
//! [materials.pane]
//! kind = "glass"                    # opaque (default) | glass | opening
//! transmittance = 0.8
//!
//! [[mesh]]
//! file = "room.obj"                 # or .rad, .gltf, .glb, .hbjson; relative to this file
//!                                   # material names refer to [materials.*], else to the file's own
//! material = "wall"                 # for faces without usemtl
//! rotate_z = 90.0                   # degrees counter-clockwise (scale, then rotate, then translate)
//! translate = [10.0, 0.0, 0.0]
//!
//! [[box]]
//! min = [-1.0, -1.0, 0.0]
//! max = [1.0, 1.0, 3.0]
//! material = "wall"
//!
//! [settings]
//! interreflection = false
//!
//! [camera]
//! position = [20.0, -30.0, 8.0]
//! look_at = [0.0, 0.0, 2.0]
//! fov = 50.0                        # horizontal, degrees
//! width = 640
//! height = 400
//! ```
//!
//! Every key is described in `docs/scene-reference.md`. Unknown keys are
//! errors, in every table; so are values out of range. Every
//! [`SceneFileError`] names the file, the line and the key path, like
//! `room.toml:12: sky.model: unknown sky model "cie-foggy" (expected one of:
//! uniform, cie-overcast, cie-clear, cie-general, blend, perez)`; errors inside an
//! OBJ file also name that file and its line.
//!
//! What is *not* an error, but a warning in [`LoadedScene::warnings`]:
//! degenerate (zero-area) triangles, which the engine drops
//! (`dropped 3 degenerate triangles`); a `[[mesh]]` whose file has no
//! faces (nothing is added); OBJ points and lines (skipped); what the
//! conversion of a file's material leaves out (see `docs/imports.md`); a
//! sun with direct illuminance below the horizon. A scene with no geometry at all is
//! valid: open ground under the sky.
//!
//! ```no_run
//! let loaded = skyband_scene::load_scene(std::path::Path::new("room.toml"))?;
//! for w in &loaded.warnings {
//!     eprintln!("warning: {w}");
//! }
//! // Interreflection, when the file's settings ask for it, is an explicit step.
//! let radiosity = loaded.solve_interreflection(&|_, _| {});
//! let e = loaded
//!     .evaluator(radiosity.as_ref())
//!     .illuminance(glam::DVec3::new(0.0, 0.0, 0.8), glam::DVec3::Z);
//! println!("{}: {:.0} lux", loaded.sky_description, e.total_lux);
//! # Ok::<(), skyband_scene::SceneFileError>(())
//! ```

pub mod annual;
mod build;
pub mod echo;
mod error;
mod import;
pub mod limits;
pub mod local_frame;
mod locate;
pub mod model_frame;
mod perez;
pub mod points_file;
mod schema;
pub mod site;
pub mod view;

use std::path::{Path, PathBuf};

pub use error::SceneFileError;
pub use limits::Limits;
pub use view::{
    render_view, sun_description, RenderOptions, RenderView, ViewError, MAX_IMAGE_SIZE,
};

/// A scene file, read, checked and turned into an engine scene.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// The engine scene: geometry with its BVH, materials and the ground's
    /// reflectance (shared: an annual run evaluates it under many skies).
    pub scene: std::sync::Arc<skyband::Scene>,
    /// The `[sky]` and `[sun]` (or `[site]`) tables: the daylight of the
    /// file's instant.
    pub daylight: skyband::Daylight,
    /// The `[settings]` table (interreflection is solved by the caller,
    /// [`skyband::Settings::solve_interreflection`], not on load).
    pub settings: skyband::Settings,
    /// The `[camera]` table, if the file has one.
    pub camera: Option<CameraSpec>,
    /// The `[site]` table: place, time and the sun they give, if the file has one.
    pub site: Option<site::SiteSpec>,
    /// The `[render]` table (all `None` when absent).
    pub render: RenderSpec,
    /// The `[annual]` table.
    pub annual: AnnualSpec,
    /// The `[[grid]]` tables, in file order, then the sensor grids of the
    /// `[[mesh]]` files (HBJSON), in mesh order.
    pub grids: Vec<skyband::analysis::Grid>,
    /// The `[[view]]` tables (eye positions for `skyband glare`), in file
    /// order, in the file's coordinates.
    pub views: Vec<ViewSpec>,
    /// Things worth telling the user that do not stop the calculation, each
    /// starting with `FILE:LINE: KEY:` where there is one.
    pub warnings: Vec<String>,
    /// Every file the load read: the scene file (when read by
    /// [`load_scene`]), then its OBJ and points files, as resolved paths.
    /// Outputs must not be written over any of them.
    pub inputs: Vec<PathBuf>,
    /// How the file's coordinates map to the engine scene's: turned by the
    /// file's `[orientation]` and moved to a local origin when
    /// [`LoadOptions::local_frame`] asks (see [`model_frame`]). Query points,
    /// normals, cameras and views go through it; `grids`, `camera` and
    /// `views` stay in the file's coordinates.
    pub frame: model_frame::ModelFrame,
    /// The scene file, as given (used in messages).
    pub source: PathBuf,
    /// The folder that relative paths in the file are taken from.
    pub base_dir: PathBuf,
    /// One line about the sky, e.g. `cie-overcast sky, zenith luminance 8000
    /// cd/m² (given), unobstructed horizontal illuminance 19548 lux`.
    pub sky_description: String,
}

/// An eye position and line of sight, from a `[[view]]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewSpec {
    pub name: String,
    /// The view's position and directions (unit vectors, `up` not
    /// parallel to `direction`).
    pub view: skyband::analysis::glare::GlareView,
}

/// A camera, from the `[camera]` table. Units: metres and degrees; world
/// frame Z up, X east, Y north.
impl LoadedScene {
    /// The interreflection under the file's daylight, when its settings ask
    /// for it: the explicit solve step (`progress(finished, total)`).
    pub fn solve_interreflection(
        &self,
        progress: skyband::radiosity::Progress<'_>,
    ) -> Option<skyband::radiosity::Radiosity> {
        self.settings
            .solve_interreflection(&self.scene, &self.daylight, progress)
    }

    /// An evaluator of the file's scene under its daylight with its band
    /// settings and, when given, the interreflection solved for it.
    pub fn evaluator<'a>(
        &'a self,
        radiosity: Option<&'a skyband::radiosity::Radiosity>,
    ) -> skyband::Evaluator<'a> {
        skyband::Evaluator::new(&self.scene, &self.daylight)
            .with_bands(self.settings.bands)
            .with_interreflection(radiosity)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSpec {
    pub position: [f64; 3],
    pub look_at: [f64; 3],
    /// Up direction (not necessarily perpendicular to the view direction; not
    /// parallel to it). Default `[0, 0, 1]`.
    pub up: [f64; 3],
    /// Horizontal field of view in degrees. Default 50 (perspective) or 180
    /// (fisheye).
    pub fov_deg: f64,
    /// Image size in pixels. Defaults 640 × 400.
    pub width: u32,
    pub height: u32,
    pub projection: Projection,
}

/// The `[render]` table: image settings for `skyband render` (each `None`
/// when not given, so that command-line options and defaults apply).
/// `[annual]`: settings of annual runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AnnualSpec {
    /// Occupied hours `[start, end)` of local standard time, every day
    /// (default 08:00 to 18:00, IES LM-83's analysis period: 3650 hours).
    pub occupied_hours: (u32, u32),
}

impl Default for AnnualSpec {
    fn default() -> Self {
        AnnualSpec {
            occupied_hours: (
                skyband::analysis::annual::occupancy::DEFAULT_START_HOUR,
                skyband::analysis::annual::occupancy::DEFAULT_END_HOUR,
            ),
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderSpec {
    /// Anti-aliasing samples per axis at edges, 1..=16.
    pub samples: Option<u32>,
    /// PNG exposure: `"auto"` or a factor in 1/(cd/m²).
    pub exposure: Option<skyband::render::Exposure>,
    /// Relative tolerance of the interpolation's error test (expert).
    pub tolerance: Option<f64>,
    /// Draw daylight-factor colour belts over PNG images.
    pub belts: Option<bool>,
    /// Band edges of the belts, percent, increasing.
    pub belt_thresholds: Option<Vec<f64>>,
}

/// How the camera maps directions to the image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Projection {
    /// Pinhole perspective (`"perspective"`, the default); fov in (0°, 180°).
    #[default]
    Perspective,
    /// Equidistant (angular) fisheye (`"fisheye"`); fov in (0°, 360°].
    Fisheye,
}

impl Projection {
    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Perspective => "perspective",
            Self::Fisheye => "fisheye",
        }
    }
}

/// Reads the scene file at `path`. Relative paths in it (OBJ files) are taken
/// from the file's folder. Sizes are checked against [`Limits::from_env`].
pub fn load_scene(path: &Path) -> Result<LoadedScene, SceneFileError> {
    load_scene_with(path, &LoadOptions::from_env(path)?)
}

/// How a scene is loaded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Sizes refused above these.
    pub limits: Limits,
    /// Build the engine scene about a local origin near its centre
    /// ([`local_frame`]; [`LoadedScene::frame`] says where).
    pub local_frame: bool,
}

impl LoadOptions {
    /// The limits of the environment ([`Limits::from_env`]), world frame.
    pub fn from_env(path: &Path) -> Result<LoadOptions, SceneFileError> {
        Ok(LoadOptions {
            limits: env_limits(path)?,
            local_frame: false,
        })
    }
}

/// [`load_scene`] with the options given.
pub fn load_scene_with(path: &Path, options: &LoadOptions) -> Result<LoadedScene, SceneFileError> {
    let text = options
        .limits
        .read_text(path)
        .map_err(|source| SceneFileError::Read {
            path: path.to_path_buf(),
            source,
        })?;
    let base_dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let mut loaded = parse_scene_str_with(&text, path, base_dir, options)?;
    loaded.inputs.insert(0, path.to_path_buf());
    Ok(loaded)
}

fn env_limits(path: &Path) -> Result<Limits, SceneFileError> {
    Limits::from_env().map_err(|source| SceneFileError::Limits {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads a scene from the text of a scene file. `path_for_messages` names it
/// in errors and warnings (it need not exist); relative paths in it are taken
/// from `base_dir`.
pub fn parse_scene_str(
    text: &str,
    path_for_messages: &Path,
    base_dir: &Path,
) -> Result<LoadedScene, SceneFileError> {
    let options = LoadOptions::from_env(path_for_messages)?;
    parse_scene_str_with(text, path_for_messages, base_dir, &options)
}

/// [`parse_scene_str`] with the options given.
pub fn parse_scene_str_with(
    text: &str,
    path_for_messages: &Path,
    base_dir: &Path,
    options: &LoadOptions,
) -> Result<LoadedScene, SceneFileError> {
    build::parse(text, path_for_messages, base_dir, options)
}
