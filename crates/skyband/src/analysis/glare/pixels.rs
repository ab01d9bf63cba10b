//! The pixels of a 180° angular (equidistant) fisheye: each one's direction
//! at its centre and its solid angle, the spherical quadrilateral between
//! the directions of its four corners (docs/glare.md, "The image").

use crate::math;
use glam::DVec3;

use crate::render::camera::{Camera, Projection};

/// Field of view a glare image must have, degrees (the hemisphere in front
/// of the eye, as evalglare requires).
pub const GLARE_FOV_DEG: f64 = 180.0;

/// One pixel of the hemisphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pixel {
    /// Index in the image, row-major from the top.
    pub index: usize,
    /// Unit direction through the pixel's centre.
    pub direction: DVec3,
    /// Solid angle, sr.
    pub solid_angle_sr: f64,
}

/// Why an image cannot be evaluated for glare.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GlareImageError {
    #[error("a glare view is a 180° fisheye (projection \"fisheye\", fov 180), not {projection} {fov_deg}°")]
    NotHemisphere {
        projection: &'static str,
        fov_deg: f64,
    },
    #[error("a glare view is square, not {width} × {height} pixels")]
    NotSquare { width: u32, height: u32 },
    #[error("{got} luminance values for a {width} × {height} image")]
    Size { got: usize, width: u32, height: u32 },
}

/// Checks that `camera` is a square 180° angular fisheye.
pub fn check_camera(camera: &Camera) -> Result<(), GlareImageError> {
    if camera.projection != Projection::Fisheye || camera.fov_deg != GLARE_FOV_DEG {
        return Err(GlareImageError::NotHemisphere {
            projection: match camera.projection {
                Projection::Fisheye => "fisheye",
                Projection::Perspective => "perspective",
            },
            fov_deg: camera.fov_deg,
        });
    }
    if camera.width != camera.height {
        return Err(GlareImageError::NotSquare {
            width: camera.width,
            height: camera.height,
        });
    }
    Ok(())
}

/// Solid angle of the spherical triangle of unit vectors a, b, c (Van
/// Oosterom and Strackee 1983: tan(Ω/2) = |a·(b×c)| / (1 + a·b + b·c + c·a)).
fn triangle_sr(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let num = a.dot(b.cross(c)).abs();
    let den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    2.0 * math::atan2(num, den)
}

/// Every pixel whose centre lies in the hemisphere in front of the eye
/// (within the fisheye's circle).
pub fn hemisphere_pixels(camera: &Camera) -> Vec<Pixel> {
    let (w, h) = (camera.width as usize, camera.height as usize);
    let half = camera.width as f64 / 2.0;
    let mut out = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
            if math::hypot(cx - half, cy - half) > half {
                continue;
            }
            let corner = |dx: f64, dy: f64| camera.fisheye_direction(x as f64 + dx, y as f64 + dy);
            let (a, b, c, e) = (
                corner(0.0, 0.0),
                corner(1.0, 0.0),
                corner(1.0, 1.0),
                corner(0.0, 1.0),
            );
            out.push(Pixel {
                index: y * w + x,
                direction: camera.fisheye_direction(cx, cy),
                solid_angle_sr: triangle_sr(a, b, c) + triangle_sr(a, c, e),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fisheye(n: u32) -> Camera {
        Camera::new(
            DVec3::ZERO,
            DVec3::Y,
            DVec3::Z,
            GLARE_FOV_DEG,
            n,
            n,
            Projection::Fisheye,
        )
        .unwrap()
    }

    #[test]
    fn the_pixels_cover_the_hemisphere_and_its_projected_disc() {
        // Σω → 2π and Σ cos θ ω → π (the unit-luminance illuminance) as
        // the pixels shrink; the rim's half pixels are the error, O(1/n).
        for n in [200u32, 800] {
            let px = hemisphere_pixels(&fisheye(n));
            let cam = fisheye(n);
            let omega: f64 = px.iter().map(|p| p.solid_angle_sr).sum();
            let cosine: f64 = px
                .iter()
                .map(|p| p.solid_angle_sr * p.direction.dot(cam.forward))
                .sum();
            let tol = 4.0 / n as f64;
            assert!(
                (omega / (2.0 * std::f64::consts::PI) - 1.0).abs() < tol,
                "{n}: Σω = {omega}"
            );
            assert!(
                (cosine / std::f64::consts::PI - 1.0).abs() < tol / 10.0,
                "{n}: Σcos ω = {cosine}"
            );
        }
    }

    #[test]
    fn only_square_180_degree_fisheyes_are_glare_views() {
        assert!(check_camera(&fisheye(10)).is_ok());
        let mut c = fisheye(10);
        c.fov_deg = 170.0;
        assert!(check_camera(&c).is_err());
        c.fov_deg = 180.0;
        c.height = 9;
        assert!(check_camera(&c).is_err());
        c.height = 10;
        c.projection = Projection::Perspective;
        assert!(check_camera(&c).is_err());
    }
}
