//! The camera and render settings of an image of a loaded scene: the
//! caller's overrides (command-line options, Python keywords), else the
//! scene's `[camera]` and `[render]` tables, else the defaults of
//! `skyband::render`. `skyband render` and `Scene.render()` in Python both
//! come through here, so that they render the same image. The `[render]`
//! options are declared once, as [`RenderSpec`]: the scene file's table and
//! the caller's overrides have the same fields.
//!
//! ```toml
//! [camera]
//! position = [20.0, -30.0, 8.0]
//! look_at = [0.0, 0.0, 2.0]
//! fov = 50.0
//! width = 480          # an override of the width keeps fov (horizontal) and
//! height = 320         # the pixels square
//! [render]
//! samples = 4
//! exposure = "auto"
//! tolerance = 0.01
//! belts = true         # daylight-factor colour belts over PNG images
//! belt_thresholds = [0.5, 1.0, 2.0, 3.0, 5.0, 10.0]
//! ```

use std::path::PathBuf;

use crate::{LoadedScene, RenderSpec};
use glam::DVec3;
use skyband::analysis::{Palette, DEFAULT_DF_THRESHOLDS};
use skyband::render::{Camera, CameraError, Exposure, Projection, RenderSettings};

/// Largest image width or height, pixels (as the scene file allows).
pub const MAX_IMAGE_SIZE: u32 = 65_535;

/// What the caller sets instead of the scene's tables (`None`: the scene's
/// value, else the default).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderOptions {
    /// Image width, pixels (default: the `[camera]` width).
    pub width: Option<u32>,
    /// Image height, pixels (default: the `[camera]` height).
    pub height: Option<u32>,
    /// The band kernel at every sample instead of interpolation (slow).
    pub exact: bool,
    /// Overrides of the `[render]` table (samples, exposure, interpolation
    /// tolerance, belts and their thresholds).
    pub render: RenderSpec,
}

/// A camera, settings and PNG exposure, ready for `skyband::render::render`.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderView {
    pub camera: Camera,
    pub settings: RenderSettings,
    pub exposure: Exposure,
    /// The palette of the daylight-factor belts, when PNG images get them.
    pub belts: Option<Palette>,
}

/// Why a scene's view cannot be rendered.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ViewError {
    #[error(
        "{}: no [camera] table: an image needs one (position, look_at, fov, width, height)",
        scene.display()
    )]
    NoCamera { scene: PathBuf },
    /// An override of the width or height (`what`) below 1.
    #[error("{what} must be at least 1")]
    TooSmall { what: &'static str },
    /// An override of the width or height (`what`) above [`MAX_IMAGE_SIZE`].
    #[error("{what} must be at most {MAX_IMAGE_SIZE}")]
    TooLarge { what: &'static str },
    #[error("belt thresholds: {message}")]
    BeltThresholds { message: String },
    #[error("{}: camera", scene.display())]
    Camera {
        scene: PathBuf,
        #[source]
        source: CameraError,
    },
}

/// The camera (the scene's `[camera]` at the size asked for), render
/// settings and exposure of an image of `loaded`.
pub fn render_view(loaded: &LoadedScene, options: &RenderOptions) -> Result<RenderView, ViewError> {
    let spec = loaded.camera.ok_or_else(|| ViewError::NoCamera {
        scene: loaded.source.clone(),
    })?;
    let size = |v: Option<u32>, default: u32, what: &'static str| match v {
        Some(0) => Err(ViewError::TooSmall { what }),
        Some(v) if v > MAX_IMAGE_SIZE => Err(ViewError::TooLarge { what }),
        Some(v) => Ok(v),
        None => Ok(default),
    };
    let camera = Camera::new(
        DVec3::from_array(spec.position),
        DVec3::from_array(spec.look_at),
        DVec3::from_array(spec.up),
        spec.fov_deg,
        size(options.width, spec.width, "width")?,
        size(options.height, spec.height, "height")?,
        match spec.projection {
            crate::Projection::Perspective => Projection::Perspective,
            crate::Projection::Fisheye => Projection::Fisheye,
        },
    )
    .map_err(|source| ViewError::Camera {
        scene: loaded.source.clone(),
        source,
    })?;
    let mut settings = RenderSettings::default();
    let (given, file) = (&options.render, &loaded.render);
    if let Some(s) = given.samples.or(file.samples) {
        settings.samples = s;
    }
    if let Some(t) = given.tolerance.or(file.tolerance) {
        settings.interpolation_tolerance = t;
    }
    settings.exact = options.exact;
    let exposure = given.exposure.or(file.exposure).unwrap_or_default();
    let belts = match given.belts.or(file.belts).unwrap_or(false) {
        false => None,
        true => {
            let edges = given
                .belt_thresholds
                .clone()
                .or_else(|| loaded.render.belt_thresholds.clone())
                .unwrap_or_else(|| DEFAULT_DF_THRESHOLDS.to_vec());
            Some(Palette::new(edges).map_err(|message| ViewError::BeltThresholds { message })?)
        }
    };
    Ok(RenderView {
        camera,
        settings,
        exposure,
        belts,
    })
}

/// One line about the sun of a loaded scene (and its site and time).
pub fn sun_description(loaded: &LoadedScene) -> String {
    let daylight = &loaded.daylight;
    let mut parts = Vec::new();
    if let Some(site) = &loaded.site {
        let s = site.site;
        parts.push(format!(
            "site {:.4}° {}, {:.4}° {}",
            s.latitude_deg.abs(),
            if s.latitude_deg >= 0.0 { "N" } else { "S" },
            s.longitude_deg.abs(),
            if s.longitude_deg >= 0.0 { "E" } else { "W" },
        ));
        if let Some(t) = &site.time {
            parts.push(format!("{} ({})", t.local, t.utc));
        }
    }
    match (daylight.sun(), daylight.sky().sun()) {
        (Some(sun), _) => parts.push(format!(
            "sun altitude {:.3}°, azimuth {:.3}°, direct normal illuminance {:.0} lux",
            sun.position.altitude_deg, sun.position.azimuth_deg, sun.direct_normal_illuminance_lux
        )),
        (None, Some(p)) => parts.push(format!(
            "sun altitude {:.3}°, azimuth {:.3}°, no direct sun",
            p.altitude_deg, p.azimuth_deg
        )),
        (None, None) => parts.push("no sun".to_owned()),
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn scene(text: &str) -> LoadedScene {
        crate::parse_scene_str(text, Path::new("v.toml"), Path::new(".")).unwrap()
    }

    const SKY: &str = "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n";
    const CAMERA: &str = "[camera]\nposition = [0.0, -10.0, 2.0]\nlook_at = [0.0, 0.0, 2.0]\nfov = 60.0\nwidth = 64\nheight = 48\n";

    #[test]
    fn options_override_the_scene_which_overrides_the_defaults() {
        let plain = scene(&format!("{SKY}{CAMERA}"));
        let v = render_view(&plain, &RenderOptions::default()).unwrap();
        assert_eq!((v.camera.width, v.camera.height), (64, 48));
        assert_eq!(v.camera.fov_deg, 60.0);
        assert_eq!(v.settings, RenderSettings::default());
        assert_eq!(v.exposure, Exposure::Auto);

        let tuned = scene(&format!(
            "{SKY}{CAMERA}[render]\nsamples = 2\ntolerance = 0.05\nexposure = 0.001\n"
        ));
        let v = render_view(&tuned, &RenderOptions::default()).unwrap();
        assert_eq!(
            (v.settings.samples, v.settings.interpolation_tolerance),
            (2, 0.05)
        );
        assert_eq!(v.exposure, Exposure::Fixed(0.001));
        let o = RenderOptions {
            width: Some(10),
            height: Some(7),
            exact: true,
            render: RenderSpec {
                samples: Some(5),
                tolerance: Some(0.2),
                exposure: Some(Exposure::Auto),
                ..RenderSpec::default()
            },
        };
        let v = render_view(&tuned, &o).unwrap();
        assert_eq!((v.camera.width, v.camera.height), (10, 7));
        assert_eq!(
            v.settings,
            RenderSettings {
                samples: 5,
                interpolation_tolerance: 0.2,
                exact: true
            }
        );
        assert_eq!(v.exposure, Exposure::Auto);
    }

    #[test]
    fn errors_name_the_scene_or_the_option() {
        let e = render_view(&scene(SKY), &RenderOptions::default()).unwrap_err();
        assert!(matches!(e, ViewError::NoCamera { .. }));
        assert!(
            e.to_string().starts_with("v.toml: no [camera] table"),
            "{e}"
        );
        let with_camera = scene(&format!("{SKY}{CAMERA}"));
        let o = RenderOptions {
            width: Some(0),
            ..RenderOptions::default()
        };
        let e = render_view(&with_camera, &o).unwrap_err();
        assert_eq!(e.to_string(), "width must be at least 1");
        let o = RenderOptions {
            height: Some(MAX_IMAGE_SIZE + 1),
            ..RenderOptions::default()
        };
        let e = render_view(&with_camera, &o).unwrap_err();
        assert_eq!(e.to_string(), "height must be at most 65535");
    }

    #[test]
    fn sun_description_of_a_scene_without_sun() {
        assert_eq!(sun_description(&scene(SKY)), "no sun");
    }
}
