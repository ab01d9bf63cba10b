//! `[camera]`: position, direction, field of view, image size, projection.

use glam::DVec3;
use toml::Spanned;

use super::{Ctx, Result};
use crate::schema::CameraTable;
use crate::{CameraSpec, Projection};

const PROJECTIONS: &str = "perspective, fisheye";
/// Image sizes, pixels.
const IMAGE_SIZE: std::ops::RangeInclusive<i64> = 1..=65_535;
const DEFAULT_WIDTH: u32 = 640;
const DEFAULT_HEIGHT: u32 = 400;
const DEFAULT_PERSPECTIVE_FOV_DEG: f64 = 50.0;
const DEFAULT_FISHEYE_FOV_DEG: f64 = 180.0;

impl Ctx<'_> {
    /// The `[camera]`; its `up` defaults to the file's (`default_up`).
    pub(super) fn camera(
        &self,
        table: &Spanned<CameraTable>,
        default_up: DVec3,
    ) -> Result<CameraSpec> {
        let t = table.get_ref();
        let position = self.point(&t.position, "camera.position")?;
        let look_at = self.point(&t.look_at, "camera.look_at")?;
        let up = match &t.up {
            Some(up) => self.point(up, "camera.up")?,
            None => default_up,
        };
        let direction = look_at - position;
        if direction.length_squared() == 0.0 {
            return Err(self.invalid(
                &t.look_at.span(),
                "camera.look_at",
                "look_at is the camera position: no view direction",
            ));
        }
        if up.length_squared() == 0.0
            || direction.cross(up).length() <= 1e-9 * direction.length() * up.length()
        {
            let (span, what) = match &t.up {
                Some(up) => (up.span(), "up"),
                None => (table.span(), "the default up (the file's up)"),
            };
            return Err(self.invalid(
                &span,
                "camera.up",
                format!("{what} is zero or parallel to the view direction (look_at - position)"),
            ));
        }
        let projection = match &t.projection {
            None => Projection::Perspective,
            Some(p) => match p.get_ref().as_str() {
                "perspective" => Projection::Perspective,
                "fisheye" => Projection::Fisheye,
                other => {
                    return Err(self.invalid(
                        &p.span(),
                        "camera.projection",
                        format!("unknown projection {other:?} (expected one of: {PROJECTIONS})"),
                    ))
                }
            },
        };
        let fov_deg = match (&t.fov, projection) {
            (Some(fov), Projection::Perspective) => self.number(
                fov,
                "camera.fov",
                |f| f > 0.0 && f < 180.0,
                "degrees in (0, 180) for a perspective camera",
            )?,
            (Some(fov), Projection::Fisheye) => self.number(
                fov,
                "camera.fov",
                |f| f > 0.0 && f <= 360.0,
                "degrees in (0, 360] for a fisheye camera",
            )?,
            (None, Projection::Perspective) => DEFAULT_PERSPECTIVE_FOV_DEG,
            (None, Projection::Fisheye) => DEFAULT_FISHEYE_FOV_DEG,
        };
        let size = |v: &Option<Spanned<i64>>, key: &str, default: u32| -> Result<u32> {
            match v {
                Some(v) => Ok(self.integer(v, key, IMAGE_SIZE)? as u32),
                None => Ok(default),
            }
        };
        let width = size(&t.width, "camera.width", DEFAULT_WIDTH)?;
        let height = size(&t.height, "camera.height", DEFAULT_HEIGHT)?;
        self.check_pixels(table, width, height)?;
        Ok(CameraSpec {
            position: position.to_array(),
            look_at: look_at.to_array(),
            up: up.to_array(),
            fov_deg,
            width,
            height,
            projection,
        })
    }
}
