//! A picture of the sky's luminance distribution: an angular fisheye of the
//! whole dome seen from below, zenith at the centre, horizon on the circle,
//! north at the top and east on the **left** (as the sky looks to someone
//! lying on their back with their head to the south… i.e. Radiance's
//! `-vta -vd 0 0 1 -vu 0 1 0`). Only the sky is shown — no scene geometry,
//! no sun disc; [`mark_sun`] draws a ring where the sun is, on the
//! tone-mapped picture.
//!
//! ```toml
//! [sky]
//! model = "cie-clear"    # `skyband sky scene.toml -o sky.png` draws this sky
//! [sun]
//! altitude = 40.0        # and rings the sun here
//! azimuth = 225.0
//! ```

use glam::DVec3;
use rayon::prelude::*;

use super::camera::{Camera, Projection};
use super::film::Image;
use crate::Daylight;

/// Samples per axis in each pixel (the sky is smooth; this is for the rim).
const SKY_SAMPLES: u32 = 2;
/// Colour of the sun marker (sRGB red).
pub const SUN_MARK_RGB: [u8; 3] = [255, 32, 32];

/// The sky picture and where the sun is in it.
#[derive(Clone, Debug)]
pub struct SkyView {
    pub image: Image,
    pub camera: Camera,
    /// Image position of the sun (continuous pixel coordinates), if it is
    /// above the horizon.
    pub sun_at: Option<(f64, f64)>,
}

/// The whole sky of `daylight` on a `size` × `size` fisheye.
pub fn sky_view(daylight: &Daylight, size: u32) -> SkyView {
    let camera = Camera::new(
        DVec3::ZERO,
        DVec3::Z,
        DVec3::Y,
        180.0,
        size.max(1),
        size.max(1),
        Projection::Fisheye,
    )
    .expect("a valid fisheye looking up");
    let w = camera.width;
    let n = SKY_SAMPLES;
    let pixels: Vec<[f32; 3]> = (0..(w * w) as usize)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let mut acc = 0.0;
            for k in 0..n * n {
                let sx = x as f64 + ((k % n) as f64 + 0.5) / n as f64;
                let sy = y as f64 + ((k / n) as f64 + 0.5) / n as f64;
                if let Some(d) = camera.ray(sx, sy) {
                    acc += daylight.sky().luminance_cd_m2(d.normalize());
                }
            }
            let l = (acc / (n * n) as f64) as f32;
            [l, l, l]
        })
        .collect();
    let sun = daylight
        .sky()
        .sun()
        .or_else(|| daylight.sun().map(|s| s.position));
    let sun_at = sun
        .filter(|s| s.altitude_deg > 0.0)
        .and_then(|s| camera.project(s.direction()));
    SkyView {
        image: Image {
            width: w,
            height: w,
            pixels,
        },
        camera,
        sun_at,
    }
}

/// Draws a ring of radius `radius` pixels (2 px wide) with a dot at its
/// centre around image position `at` on an 8-bit RGB buffer.
pub fn mark_sun(rgb: &mut [u8], width: u32, height: u32, at: (f64, f64), radius: f64) {
    for y in 0..height {
        for x in 0..width {
            let d = ((x as f64 + 0.5 - at.0).powi(2) + (y as f64 + 0.5 - at.1).powi(2)).sqrt();
            if (d - radius).abs() <= 1.0 || d <= 1.0 {
                let i = 3 * (y * width + x) as usize;
                rgb[i..i + 3].copy_from_slice(&SUN_MARK_RGB);
            }
        }
    }
}
