//! Where an image came from, for the file headers: the command line (or
//! whatever made it), one line about the sky, one about the sun (with the
//! site and time of a `[site]` table), and the camera as a Radiance view
//! line (`VIEW=`, which `evalglare` needs).
//!
//! ```text
//! SKYBAND_SKY= cie-overcast sky, zenith luminance 8000 cd/m² (given), ...
//! SKYBAND_SUN= sun altitude 40.000°, azimuth 180.000°, direct normal illuminance 80000 lux
//! VIEW= -vtv -vp 3.6 3.6 1.6 -vd ... -vh 75 -vv ...
//! ```

use skyband::render::{Camera, Projection};

/// Where an image came from, for the file headers.
#[derive(Clone, Debug, Default)]
pub struct Provenance {
    /// The command line that made it.
    pub command_line: String,
    /// One line about the sky.
    pub sky: String,
    /// One line about the sun.
    pub sun: String,
    /// The camera, as a Radiance view line.
    pub view: Option<String>,
}

impl Provenance {
    /// The provenance of an image made by `command_line` of a scene whose
    /// sky and sun are described by `sky` and `sun` (one line each), seen
    /// by `camera` if there is one.
    pub fn new(
        command_line: impl Into<String>,
        sky: impl Into<String>,
        sun: impl Into<String>,
        camera: Option<&Camera>,
    ) -> Provenance {
        Provenance {
            command_line: command_line.into(),
            sky: sky.into(),
            sun: sun.into(),
            view: camera.map(radiance_view),
        }
    }
}

/// The camera as Radiance view options (`-vtv …` or `-vta …`).
pub fn radiance_view(camera: &Camera) -> String {
    let t = match camera.projection {
        Projection::Perspective => "-vtv",
        Projection::Fisheye => "-vta",
    };
    let (p, d, u) = (camera.position, camera.forward, camera.up);
    format!(
        "{t} -vp {} {} {} -vd {} {} {} -vu {} {} {} -vh {} -vv {}",
        p.x,
        p.y,
        p.z,
        d.x,
        d.y,
        d.z,
        u.x,
        u.y,
        u.z,
        camera.fov_deg,
        camera.vertical_fov_deg()
    )
}

/// One header line: no newlines inside.
pub(crate) fn line(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn radiance_view_names_projection_position_and_fields() {
        let cam = Camera::new(
            DVec3::new(0.0, 0.0, 10.0),
            DVec3::ZERO,
            DVec3::Y,
            90.0,
            200,
            100,
            Projection::Perspective,
        )
        .unwrap();
        let v = radiance_view(&cam);
        assert!(v.starts_with("-vtv -vp 0 0 10 -vd 0 0 -1 -vu "), "{v}");
        assert!(v.contains(" -vh 90 -vv "), "{v}");
        // Vertical field: 2 atan(tan 45° · 100/200).
        let vv: f64 = v.rsplit(' ').next().unwrap().parse().unwrap();
        assert!((vv - 2.0 * 0.5f64.atan().to_degrees()).abs() < 1e-12);
    }
}
