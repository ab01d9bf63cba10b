//! The camera: where each pixel looks, and where a world point appears.
//!
//! Image coordinates are continuous, in pixels, with (0, 0) the top-left
//! corner of the image and (width, height) the bottom-right one; pixel
//! (i, j) covers [i, i+1) × [j, j+1) and its centre is (i + ½, j + ½).
//!
//! * Perspective (pinhole): `fov` is the horizontal field of view; pixels
//!   are square, so the vertical one is `2 atan(tan(fov/2) · height/width)`.
//!   The ray through image point (x, y) is
//!   `forward + sx · tan(fov/2) · right + sy · tan(fov/2) · up` with
//!   `sx = 2x/width − 1`, `sy = (height − 2y)/width`, not normalised: its
//!   forward component is 1, so the ray parameter of a hit is its depth
//!   along the view axis.
//! * Angular (equidistant) fisheye: the angle from the view axis grows
//!   linearly with the distance from the image centre, reaching `fov/2` at
//!   the left and right edges (Radiance's `-vta`); the rays are unit vectors
//!   and image points beyond `fov/2` from the axis (or beyond 180°) see nothing.
//!
//! ```toml
//! [camera]
//! position = [20.0, -30.0, 8.0]
//! look_at = [0.0, 0.0, 2.0]
//! up = [0.0, 0.0, 1.0]
//! fov = 50.0            # horizontal, degrees
//! width = 640
//! height = 400
//! projection = "perspective"   # or "fisheye"
//! ```

use crate::math;
use glam::DVec3;

/// `up` counts as parallel to the view when |forward × up| is below this
/// fraction of |up|.
const PARALLEL_UP_EPS: f64 = 1e-9;
/// Slack on the fisheye's edge angle (radians), for rounding.
const FISHEYE_EDGE_EPS_RAD: f64 = 1e-12;

/// How the camera maps directions to the image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Projection {
    /// Pinhole perspective; fov in (0°, 180°).
    #[default]
    Perspective,
    /// Angular (equidistant) fisheye; fov in (0°, 360°].
    Fisheye,
}

/// Why a camera cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CameraError {
    #[error("camera position or look_at is not finite")]
    NotFinite,
    #[error("look_at is the camera position: no view direction")]
    NoDirection,
    #[error("up is zero or parallel to the view direction")]
    BadUp,
    #[error(
        "field of view {fov_deg}° is out of range for a {projection} camera (expected {range})"
    )]
    Fov {
        fov_deg: f64,
        projection: &'static str,
        range: &'static str,
    },
    #[error("image size {width} × {height} must be at least 1 × 1")]
    Size { width: u32, height: u32 },
}

/// A camera with its image size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub position: DVec3,
    /// Unit view direction.
    pub forward: DVec3,
    /// Unit image-right direction.
    pub right: DVec3,
    /// Unit image-up direction (perpendicular to `forward`).
    pub up: DVec3,
    /// Horizontal field of view, degrees.
    pub fov_deg: f64,
    pub width: u32,
    pub height: u32,
    pub projection: Projection,
}

impl Camera {
    /// A camera at `position` looking at `look_at`, with `up` giving the
    /// image's up direction (it need not be perpendicular to the view).
    pub fn new(
        position: DVec3,
        look_at: DVec3,
        up: DVec3,
        fov_deg: f64,
        width: u32,
        height: u32,
        projection: Projection,
    ) -> Result<Camera, CameraError> {
        if !(position.is_finite() && look_at.is_finite() && up.is_finite()) {
            return Err(CameraError::NotFinite);
        }
        let d = look_at - position;
        if d.length_squared() == 0.0 {
            return Err(CameraError::NoDirection);
        }
        let forward = d.normalize();
        let r = forward.cross(up);
        if up.length_squared() == 0.0 || r.length() <= PARALLEL_UP_EPS * up.length() {
            return Err(CameraError::BadUp);
        }
        let right = r.normalize();
        let up = right.cross(forward);
        let fov_ok = match projection {
            Projection::Perspective => fov_deg > 0.0 && fov_deg < 180.0,
            Projection::Fisheye => fov_deg > 0.0 && fov_deg <= 360.0,
        };
        if !fov_ok {
            return Err(CameraError::Fov {
                fov_deg,
                projection: match projection {
                    Projection::Perspective => "perspective",
                    Projection::Fisheye => "fisheye",
                },
                range: match projection {
                    Projection::Perspective => "(0, 180)",
                    Projection::Fisheye => "(0, 360]",
                },
            });
        }
        if width == 0 || height == 0 {
            return Err(CameraError::Size { width, height });
        }
        Ok(Camera {
            position,
            forward,
            right,
            up,
            fov_deg,
            width,
            height,
            projection,
        })
    }

    /// Vertical field of view, degrees (same pixel pitch as horizontally).
    pub fn vertical_fov_deg(&self) -> f64 {
        let aspect = self.height as f64 / self.width as f64;
        match self.projection {
            Projection::Perspective => {
                2.0 * math::atan(math::tan(self.fov_deg.to_radians() / 2.0) * aspect).to_degrees()
            }
            Projection::Fisheye => self.fov_deg * aspect,
        }
    }

    fn tan_half(&self) -> f64 {
        math::tan(self.fov_deg.to_radians() / 2.0)
    }

    /// Screen coordinates (sx, sy) of image point (x, y): sx ∈ [−1, 1] across
    /// the width, sy scaled by the same half-width, up positive.
    #[inline]
    fn screen(&self, x: f64, y: f64) -> (f64, f64) {
        let hw = self.width as f64 / 2.0;
        ((x - hw) / hw, (self.height as f64 / 2.0 - y) / hw)
    }

    /// The ray direction through image point (x, y), or `None` where a
    /// fisheye sees nothing. Perspective rays have forward component 1;
    /// fisheye rays are unit vectors.
    #[inline]
    pub fn ray(&self, x: f64, y: f64) -> Option<DVec3> {
        let (sx, sy) = self.screen(x, y);
        match self.projection {
            Projection::Perspective => {
                let t = self.tan_half();
                Some(self.forward + self.right * (sx * t) + self.up * (sy * t))
            }
            Projection::Fisheye => {
                let theta = (sx * sx + sy * sy).sqrt() * self.fov_deg.to_radians() / 2.0;
                if theta > self.fov_deg.to_radians() / 2.0 + FISHEYE_EDGE_EPS_RAD
                    || theta > std::f64::consts::PI
                {
                    return None;
                }
                Some(self.fisheye_direction(x, y))
            }
        }
    }

    /// The unit direction of image point (x, y) under the angular fisheye
    /// mapping of this camera's field of view, continued beyond the
    /// fisheye's rim (where [`Self::ray`] sees nothing): the corners of a
    /// rim pixel lie a little outside it.
    #[inline]
    pub fn fisheye_direction(&self, x: f64, y: f64) -> DVec3 {
        let (sx, sy) = self.screen(x, y);
        let r = (sx * sx + sy * sy).sqrt();
        let theta = r * self.fov_deg.to_radians() / 2.0;
        let (st, ct) = math::sin_cos(theta);
        let (c, s) = if r > 0.0 {
            (sx / r, sy / r)
        } else {
            (1.0, 0.0)
        };
        self.forward * ct + (self.right * c + self.up * s) * st
    }

    /// Where the world point `p` appears in the image (continuous
    /// coordinates, possibly outside [0, width] × [0, height]), or `None`
    /// when it is behind a perspective camera or beyond a fisheye's reach.
    pub fn project(&self, p: DVec3) -> Option<(f64, f64)> {
        let v = p - self.position;
        let (z, xr, yu) = (v.dot(self.forward), v.dot(self.right), v.dot(self.up));
        let (sx, sy) = match self.projection {
            Projection::Perspective => {
                if z <= 0.0 {
                    return None;
                }
                let t = self.tan_half();
                (xr / (z * t), yu / (z * t))
            }
            Projection::Fisheye => {
                let lateral = (xr * xr + yu * yu).sqrt();
                let theta = math::atan2(lateral, z);
                if theta > self.fov_deg.to_radians() / 2.0 + FISHEYE_EDGE_EPS_RAD
                    || v.length_squared() == 0.0
                {
                    return None;
                }
                let r = theta / (self.fov_deg.to_radians() / 2.0);
                if lateral == 0.0 {
                    (0.0, 0.0)
                } else {
                    (r * xr / lateral, r * yu / lateral)
                }
            }
        };
        let hw = self.width as f64 / 2.0;
        Some((hw + sx * hw, self.height as f64 / 2.0 - sy * hw))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_and_project_are_inverse() {
        for projection in [Projection::Perspective, Projection::Fisheye] {
            let cam = Camera::new(
                DVec3::new(1.0, -5.0, 2.0),
                DVec3::new(0.5, 0.0, 1.0),
                DVec3::Z,
                70.0,
                64,
                40,
                projection,
            )
            .unwrap();
            for &(x, y) in &[
                (0.5, 0.5),
                (32.0, 20.0),
                (60.3, 11.7),
                (10.0, 39.0),
                (40.0, 30.0),
            ] {
                // A 70° fisheye sees nothing beyond 35° off axis.
                let Some(d) = cam.ray(x, y) else {
                    assert_eq!(projection, Projection::Fisheye);
                    continue;
                };
                let (px, py) = cam.project(cam.position + d * 3.7).unwrap();
                assert!(
                    (px - x).abs() < 1e-9 && (py - y).abs() < 1e-9,
                    "{projection:?}"
                );
            }
        }
    }

    #[test]
    fn bad_cameras_are_errors() {
        let p = DVec3::ZERO;
        let f = |look: DVec3, up: DVec3, fov: f64, w: u32| {
            Camera::new(p, look, up, fov, w, 10, Projection::Perspective)
        };
        assert_eq!(f(p, DVec3::Z, 50.0, 10), Err(CameraError::NoDirection));
        assert_eq!(f(DVec3::Z, DVec3::Z, 50.0, 10), Err(CameraError::BadUp));
        assert!(f(DVec3::X, DVec3::Z, 180.0, 10).is_err());
        assert!(f(DVec3::X, DVec3::Z, 50.0, 0).is_err());
    }
}
