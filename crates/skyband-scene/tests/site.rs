//! `[site]`, `[render]` and the new forms of `[sun]`: the sun from a site
//! and time (the NREL SPA test vector), the same sun for sky and direct
//! light, and errors that name the file, line and key.

use std::path::Path;

use skyband::render::Exposure;
use skyband_scene::{parse_scene_str, SceneFileError};

fn load(text: &str) -> Result<skyband_scene::LoadedScene, SceneFileError> {
    parse_scene_str(text, Path::new("t.toml"), Path::new("."))
}

fn err(text: &str) -> SceneFileError {
    load(text).expect_err("should fail")
}

const NREL_SITE: &str = r#"
[site]
latitude = 39.742476
longitude = -105.1786
elevation = 1830.14
date_time = 2003-10-17T12:30:30-07:00
pressure = 820.0
temperature = 11.0
delta_t = 67.0
"#;

#[test]
fn site_time_gives_the_spa_sun_for_sky_and_direct_light() {
    let text = format!(
        "{NREL_SITE}\n[sky]\nmodel = \"cie-clear\"\n\n[sun]\ndirect_normal_illuminance = 70000.0\n"
    );
    let loaded = load(&text).unwrap();
    let site = loaded.site.as_ref().unwrap();
    let a = site.sun.unwrap();
    assert!((a.zenith_deg - 50.111622).abs() < 5e-6);
    assert!((a.azimuth_deg - 194.340241).abs() < 5e-6);
    let sun = loaded.daylight.sun().unwrap();
    assert_eq!(sun.position, a.position());
    assert_eq!(loaded.daylight.sky().sun(), Some(a.position()));
    assert_eq!(sun.direct_normal_illuminance_lux, 70000.0);
}

#[test]
fn string_date_time_time_zone_and_clear_sky_sun() {
    let loaded = load(
        r#"
[site]
latitude = 39.742476
longitude = -105.1786
date_time = "2003-10-17T11:30:30"
timezone = "America/Denver"        # MDT, UTC-6, in October 2003

[sky]
model = "cie-overcast"
zenith_luminance = 1000.0

[sun]
direct_normal_illuminance = "clear-sky"
"#,
    )
    .unwrap();
    let t = loaded.site.as_ref().unwrap().time.as_ref().unwrap();
    assert_eq!((t.utc.hour, t.utc.minute), (17, 30));
    let sun = loaded.daylight.sun().unwrap();
    let expected =
        skyband::sun::position::clear_sky_direct_normal_illuminance_lux(sun.position.altitude_deg);
    assert_eq!(sun.direct_normal_illuminance_lux, expected);
    assert!(expected > 70_000.0 && expected < 90_000.0);
}

#[test]
fn render_table_is_read() {
    let loaded = load(
        "[sky]\nmodel = \"uniform\"\nzenith_luminance = 1.0\n[render]\nsamples = 6\nexposure = 0.002\ntolerance = 0.02\n",
    )
    .unwrap();
    assert_eq!(loaded.render.samples, Some(6));
    assert_eq!(loaded.render.exposure, Some(Exposure::Fixed(0.002)));
    assert_eq!(loaded.render.tolerance, Some(0.02));
    let auto =
        load("[sky]\nmodel = \"uniform\"\nzenith_luminance = 1.0\n[render]\nexposure = \"auto\"\n")
            .unwrap();
    assert_eq!(auto.render.exposure, Some(Exposure::Auto));
}

fn assert_at(e: &SceneFileError, line: usize, key: &str, words: &str) {
    assert_eq!(e.line(), Some(line), "{e}");
    assert_eq!(e.key(), Some(key), "{e}");
    assert!(e.to_string().contains(words), "{e}");
    assert!(
        e.to_string().starts_with(&format!("t.toml:{line}: {key}:")),
        "{e}"
    );
}

#[test]
fn bad_site_render_and_sun_keys_are_errors_with_line_and_key() {
    let sky = "[sky]\nmodel = \"uniform\"\nzenith_luminance = 1.0\n";
    assert_at(
        &err(&format!("{sky}[site]\nlatitude = 95.0\nlongitude = 0.0\n")),
        5,
        "site.latitude",
        "out of range",
    );
    assert_at(
        &err(&format!(
            "{sky}[site]\nlatitude = 5.0\nlongitude = 0.0\ndate_time = 2024-06-21T12:00:00\n"
        )),
        7,
        "site.date_time",
        "time zone",
    );
    assert_at(
        &err(&format!(
            "{sky}[site]\nlatitude = 5.0\nlongitude = 0.0\ndate_time = 2024-06-21T12:00:00\ntimezone = \"Mars/Base\"\n"
        )),
        8,
        "site.timezone",
        "unknown time zone",
    );
    assert_at(
        &err(&format!(
            "{sky}[site]\nlatitude = 5.0\nlongitude = 0.0\ndate_time = 2024-06-21T12:00:00Z\n[sun]\naltitude = 30.0\nazimuth = 180.0\n"
        )),
        9,
        "sun.altitude",
        "follows from [site]",
    );
    assert_at(
        &err(&format!("{sky}[sun]\nazimuth = 180.0\n")),
        4,
        "sun.altitude",
        "missing",
    );
    assert_at(
        &err(&format!(
            "{sky}[sun]\naltitude = 30.0\nazimuth = 180.0\ndirect_normal_illuminance = \"bright\"\n"
        )),
        7,
        "sun.direct_normal_illuminance",
        "clear-sky",
    );
    assert_at(
        &err(&format!("{sky}[render]\nsamples = 0\n")),
        5,
        "render.samples",
        "out of range",
    );
    assert_at(
        &err(&format!("{sky}[render]\nexposure = \"dim\"\n")),
        5,
        "render.exposure",
        "auto",
    );
    let e = err(&format!(
        "{sky}[site]\nlatitude = 1.0\nlongitude = 2.0\ncity = \"x\"\n"
    ));
    assert!(e.to_string().contains("unknown key"), "{e}");
}
