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
use skyband_scene::LoadedScene;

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
    /// The provenance of an image of `loaded` made by `command_line`: the
    /// scene's sky description, [`sun_description`], and the view of
    /// `camera` if there is one.
    pub fn of_scene(
        loaded: &LoadedScene,
        command_line: impl Into<String>,
        camera: Option<&Camera>,
    ) -> Provenance {
        Provenance {
            command_line: command_line.into(),
            sky: loaded.sky_description.clone(),
            sun: sun_description(loaded),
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

/// One line about the sun of a loaded scene (and its site and time).
pub fn sun_description(loaded: &LoadedScene) -> String {
    let scene = &loaded.scene;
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
    match (scene.sun(), scene.sky().sun()) {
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

    #[test]
    fn sun_description_of_a_scene_without_sun() {
        let loaded = skyband_scene::parse_scene_str(
            "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n",
            std::path::Path::new("s.toml"),
            std::path::Path::new("."),
        )
        .unwrap();
        assert_eq!(sun_description(&loaded), "no sun");
        let p = Provenance::of_scene(&loaded, "cmd", None);
        assert_eq!(p.command_line, "cmd");
        assert!(p.sky.starts_with("uniform sky"), "{}", p.sky);
        assert!(p.view.is_none());
    }
}
