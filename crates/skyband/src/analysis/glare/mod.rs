//! Daylight glare from a 180° fisheye view: the vertical illuminance at the
//! eye, the glare sources and the daylight glare probability DGP
//! (Wienold and Christoffersen 2006), as evalglare computes them from the
//! same image by default (docs/glare.md).
//!
//! * [`pixels`]: directions and solid angles of the fisheye's pixels;
//! * [`sources`]: source pixels above a threshold, grouped by angle, the
//!   sun's disc apart;
//! * [`position_index`](mod@position_index): Guth's and Iwata's position indices;
//! * [`evaluate`]: Ev, the sources and DGP; [`class`]: its comfort class.

pub mod class;
pub mod pixels;
pub mod position_index;
pub mod sources;

use crate::math;
use glam::DVec3;

pub use class::GlareClass;
pub use pixels::{GlareImageError, GLARE_FOV_DEG};
pub use position_index::{position_index, ViewFrame};

use crate::render::camera::Camera;

/// Pixels brighter than this are glare-source pixels, cd/m² (evalglare's
/// default fixed threshold).
pub const DEFAULT_THRESHOLD_CD_M2: f64 = 2000.0;
/// Source pixels at most this angle apart belong to one source, radians
/// (evalglare's default search radius, 0.2, compared with twice the angle
/// between two pixels' directions).
pub const DEFAULT_MERGE_ANGLE_RAD: f64 = 0.1;
/// Pixels at or above this luminance (the sun's disc) form sources of
/// their own, cd/m² (evalglare's default peak extraction).
pub const DEFAULT_PEAK_CD_M2: f64 = 50_000.0;

/// DGP = c₁ Ev + c₂ log₁₀(1 + Σ Lₛ² ωₛ / (Ev^a Pₛ²)) + c₃ (Wienold and
/// Christoffersen 2006, eq. 6): Ev in lux, Lₛ in cd/m², ωₛ in sr. The
/// paper prints c₂ = 9.18·10⁻² and c₃ = 0.16; evalglare computes with
/// 0.092 and 0.159 (its source, and measured on evalglare 3.06), and so
/// does skyband, so that both give the same number (docs/glare.md).
pub const DGP_C1: f64 = 5.87e-5;
pub const DGP_C2: f64 = 0.092;
pub const DGP_C3: f64 = 0.159;
/// The exponent of Ev under the sum.
pub const DGP_EV_EXPONENT: f64 = 1.87;

/// How glare sources are found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlareSettings {
    pub threshold_cd_m2: f64,
    pub merge_angle_rad: f64,
    pub peak_cd_m2: f64,
}

impl Default for GlareSettings {
    fn default() -> Self {
        Self {
            threshold_cd_m2: DEFAULT_THRESHOLD_CD_M2,
            merge_angle_rad: DEFAULT_MERGE_ANGLE_RAD,
            peak_cd_m2: DEFAULT_PEAK_CD_M2,
        }
    }
}

/// A glare source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlareSource {
    /// Mean luminance over its solid angle, cd/m².
    pub luminance_cd_m2: f64,
    pub solid_angle_sr: f64,
    /// Unit direction of the centre of its light in the image (the
    /// luminance × solid-angle weighted mean pixel position).
    pub direction: DVec3,
    pub position_index: f64,
}

/// The glare of a view.
#[derive(Clone, Debug, PartialEq)]
pub struct Glare {
    /// Daylight glare probability, 0..1.
    pub dgp: f64,
    /// Illuminance at the eye on the plane facing the view, lux.
    pub vertical_illuminance_lux: f64,
    pub sources: Vec<GlareSource>,
}

impl GlareSource {
    /// Its term of the DGP sum, Lₛ² ωₛ / Pₛ².
    pub fn dgp_term(&self) -> f64 {
        self.luminance_cd_m2.powi(2) * self.solid_angle_sr / self.position_index.powi(2)
    }
}

/// DGP from the vertical illuminance and the sources (capped at 1).
pub fn dgp(vertical_illuminance_lux: f64, sources: &[GlareSource]) -> f64 {
    let ev = vertical_illuminance_lux;
    let sum: f64 = sources.iter().map(GlareSource::dgp_term).sum();
    let contrast = if ev > 0.0 {
        DGP_C2 * math::log10(1.0 + sum / math::powf(ev, DGP_EV_EXPONENT))
    } else {
        0.0
    };
    (DGP_C1 * ev + contrast + DGP_C3).min(1.0)
}

/// Evaluates the fisheye image of `camera` (a square 180° angular fisheye)
/// whose pixel luminances (cd/m², row-major from the top) are `luminance`.
pub fn evaluate(
    camera: &Camera,
    luminance: &[f64],
    settings: &GlareSettings,
) -> Result<Glare, GlareImageError> {
    pixels::check_camera(camera)?;
    let n = camera.width as usize * camera.height as usize;
    if luminance.len() != n {
        return Err(GlareImageError::Size {
            got: luminance.len(),
            width: camera.width,
            height: camera.height,
        });
    }
    let px = pixels::hemisphere_pixels(camera);
    let ev: f64 = px
        .iter()
        .map(|p| luminance[p.index] * p.solid_angle_sr * p.direction.dot(camera.forward).max(0.0))
        .sum();
    let view = ViewFrame {
        forward: camera.forward,
        up: camera.up,
    };
    let clusters = sources::find_sources(
        &px,
        luminance,
        settings.threshold_cd_m2,
        settings.peak_cd_m2,
        settings.merge_angle_rad,
    );
    let w = camera.width as usize;
    let sources = clusters
        .iter()
        .map(|c| {
            let (mut omega, mut lw, mut xw, mut yw) = (0.0, 0.0, 0.0, 0.0);
            for &k in &c.members {
                let p = &px[k];
                let light = luminance[p.index] * p.solid_angle_sr;
                omega += p.solid_angle_sr;
                lw += light;
                // The centre of the source's light: evalglare 3.06 places
                // a source there (docs/glare.md, "Glare sources").
                xw += ((p.index % w) as f64 + 0.5) * light;
                yw += ((p.index / w) as f64 + 0.5) * light;
            }
            let direction = camera.fisheye_direction(xw / lw, yw / lw);
            GlareSource {
                luminance_cd_m2: lw / omega,
                solid_angle_sr: omega,
                direction,
                position_index: position_index(&view, direction),
            }
        })
        .collect::<Vec<_>>();
    Ok(Glare {
        dgp: dgp(ev, &sources),
        vertical_illuminance_lux: ev,
        sources,
    })
}

/// Default size of a glare image, pixels per side (evalglare's smallest
/// recommended size).
pub const DEFAULT_GLARE_SIZE_PX: u32 = 800;

/// Where an eye looks from: a position and a line of sight, with the up
/// direction of the head (default +Z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlareView {
    pub position: DVec3,
    pub direction: DVec3,
    pub up: DVec3,
}

/// Why a position, line of sight and up direction make no view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum GlareViewError {
    #[error("the position must be finite")]
    Position,
    #[error("the line of sight must be a non-zero, finite vector")]
    Direction,
    #[error("up must be a non-zero, finite vector not parallel to the line of sight (give `up` for a view straight up or down)")]
    Up,
}

/// `up` within this sine of the line of sight is parallel to it.
const PARALLEL_UP_SINE: f64 = 1e-9;

/// Why a view's glare cannot be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GlareError {
    #[error(transparent)]
    Camera(#[from] crate::render::CameraError),
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    #[error(transparent)]
    Image(#[from] GlareImageError),
}

impl GlareView {
    /// A view at `position` along `direction` (any length), head up `up`
    /// (any length, not parallel to the line of sight).
    pub fn new(position: DVec3, direction: DVec3, up: DVec3) -> Result<GlareView, GlareViewError> {
        if !position.is_finite() {
            return Err(GlareViewError::Position);
        }
        let direction =
            crate::geometry::unit_direction(direction).ok_or(GlareViewError::Direction)?;
        let up = crate::geometry::unit_direction(up)
            .filter(|u| u.cross(direction).length() > PARALLEL_UP_SINE)
            .ok_or(GlareViewError::Up)?;
        Ok(GlareView {
            position,
            direction,
            up,
        })
    }

    /// The square 180° angular fisheye of this view, `size_px` on a side.
    pub fn camera(&self, size_px: u32) -> Result<Camera, crate::render::CameraError> {
        Camera::new(
            self.position,
            self.position + self.direction,
            self.up,
            GLARE_FOV_DEG,
            size_px,
            size_px,
            crate::render::Projection::Fisheye,
        )
    }
}

/// The view rendered as a `size_px` fisheye by `evaluator` (the same
/// renderer and defaults as any image) and its glare evaluated; the image
/// is returned too, to be written or checked.
pub fn glare_of_view(
    evaluator: &crate::Evaluator<'_>,
    view: &GlareView,
    size_px: u32,
    settings: &GlareSettings,
    progress: crate::render::Progress<'_>,
) -> Result<(crate::render::Rendered, Camera, Glare), GlareError> {
    let camera = view.camera(size_px)?;
    let rendered = crate::render::render(
        evaluator,
        &camera,
        &crate::render::RenderSettings::default(),
        progress,
    )?;
    let luminance: Vec<f64> = rendered
        .image
        .pixels
        .iter()
        .map(|&rgb| crate::render::film::luminance(rgb))
        .collect();
    let glare = evaluate(&camera, &luminance, settings)?;
    Ok((rendered, camera, glare))
}
