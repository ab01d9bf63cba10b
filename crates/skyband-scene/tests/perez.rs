//! `[sky] model = "perez"` in scene files: the sky and sun it gives, the
//! day of the year from `[site]`, and errors naming the file, line and key.

use std::path::Path;

use skyband::sky::{Perez, PerezInput, SkyModel};
use skyband::sun::SunPosition;
use skyband_scene::{parse_scene_str, LoadedScene, SceneFileError};

fn load(text: &str) -> Result<LoadedScene, SceneFileError> {
    parse_scene_str(text, Path::new("t.toml"), Path::new("."))
}

fn assert_at(text: &str, line: usize, key: &str, words: &str) {
    let e = load(text).expect_err("should fail");
    assert_eq!(e.line(), Some(line), "{e}");
    assert_eq!(e.key(), Some(key), "{e}");
    assert!(e.to_string().contains(words), "{e}");
    assert!(
        e.to_string().starts_with(&format!("t.toml:{line}: {key}:")),
        "{e}"
    );
}

const SUN: &str = "[sun]\naltitude = 35.0\nazimuth = 160.0\n";

#[test]
fn irradiance_keys_give_the_engine_s_perez_sky_and_sun() {
    let text = format!(
        "[sky]\nmodel = \"perez\"\ndirect_normal_irradiance = 500.0\n\
         diffuse_horizontal_irradiance = 150.0\ndew_point = 8.0\nday_of_year = 120\n{SUN}"
    );
    let loaded = load(&text).unwrap();
    let want = Perez::new(
        SunPosition::new(35.0, 160.0),
        120,
        PerezInput::Irradiance {
            direct_normal_w_m2: 500.0,
            diffuse_horizontal_w_m2: 150.0,
        },
        Some(8.0),
    )
    .unwrap();
    let sky = loaded.daylight.sky();
    assert_eq!(sky.model(), &SkyModel::Perez(want.clone()));
    assert_eq!(
        sky.horizontal_illuminance_lux(),
        want.diffuse_horizontal_illuminance_lux()
    );
    let sun = loaded.daylight.sun().unwrap();
    assert_eq!(
        sun.direct_normal_illuminance_lux,
        want.direct_normal_illuminance_lux()
    );
    assert_eq!(sun.position, SunPosition::new(35.0, 160.0));
    assert!(
        loaded.sky_description.contains("Perez sky from irradiance"),
        "{}",
        loaded.sky_description
    );
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
}

#[test]
fn illuminance_keys_and_an_explicit_sun_that_wins_with_a_warning() {
    let text = format!(
        "[sky]\nmodel = \"perez\"\ndirect_normal_illuminance = 60000.0\n\
         diffuse_horizontal_illuminance = 15000.0\nday_of_year = 200\n{SUN}direct_normal_illuminance = 0.0\n"
    );
    let loaded = load(&text).unwrap();
    assert_eq!(loaded.daylight.sky().horizontal_illuminance_lux(), 15000.0);
    assert_eq!(
        loaded.daylight.sun().unwrap().direct_normal_illuminance_lux,
        0.0
    );
    assert_eq!(loaded.warnings.len(), 1);
    assert!(
        loaded.warnings[0].starts_with("t.toml:9: sun.direct_normal_illuminance:")
            && loaded.warnings[0].contains("60000 lux"),
        "{:?}",
        loaded.warnings
    );
}

#[test]
fn the_day_comes_from_the_site_date() {
    let text = "[site]\nlatitude = 48.2\nlongitude = 16.4\ndate_time = 2023-06-21T12:00:00+02:00\n\
                [sky]\nmodel = \"perez\"\ndirect_normal_irradiance = 700.0\ndiffuse_horizontal_irradiance = 110.0\n";
    let loaded = load(text).unwrap();
    let SkyModel::Perez(p) = loaded.daylight.sky().model() else {
        panic!("not a Perez sky");
    };
    assert_eq!(p.conditions().day_of_year, 172);
    assert_eq!(
        Some(p.given_sun()),
        loaded.site.as_ref().unwrap().sun.map(|s| s.position())
    );
    // day_of_year beside a site date is an error.
    let both = format!("{text}day_of_year = 100\n");
    assert_at(&both, 9, "sky.day_of_year", "follows from [site]");
}

#[test]
fn bad_perez_keys_name_line_and_key() {
    let head = "[sky]\nmodel = \"perez\"\n";
    // Missing day with [sun] angles (the error is on the [sky] table, line 1).
    assert_at(
        &format!(
            "{head}direct_normal_irradiance = 1.0\ndiffuse_horizontal_irradiance = 1.0\n{SUN}"
        ),
        1,
        "sky.day_of_year",
        "needs the day of the year",
    );
    let day = "day_of_year = 10\n";
    assert_at(
        &format!("{head}day_of_year = 367\n{SUN}"),
        3,
        "sky.day_of_year",
        "1..=366",
    );
    assert_at(
        &format!("{head}{day}diffuse_horizontal_irradiance = 100.0\n{SUN}"),
        1,
        "sky.direct_normal_irradiance",
        "missing",
    );
    assert_at(
        &format!("{head}{day}direct_normal_irradiance = -5.0\ndiffuse_horizontal_irradiance = 100.0\n{SUN}"),
        4,
        "sky.direct_normal_irradiance",
        "out of range",
    );
    assert_at(
        &format!(
            "{head}{day}direct_normal_irradiance = 5.0\ndiffuse_horizontal_irradiance = 0.0\n{SUN}"
        ),
        5,
        "sky.diffuse_horizontal_irradiance",
        "> 0",
    );
    assert_at(
        &format!("{head}{day}direct_normal_irradiance = 5.0\ndiffuse_horizontal_irradiance = 9.0\ndew_point = 120.0\n{SUN}"),
        6,
        "sky.dew_point",
        "[-70, 70]",
    );
    assert_at(
        &format!("{head}{day}direct_normal_irradiance = 5.0\ndiffuse_horizontal_illuminance = 9.0\n{SUN}"),
        5,
        "sky",
        "not both",
    );
    assert_at(
        &format!("{head}{day}direct_normal_irradiance = 5.0\ndiffuse_horizontal_irradiance = 9.0\nzenith_luminance = 3.0\n{SUN}"),
        6,
        "sky.zenith_luminance",
        "does not apply",
    );
    // Beyond the extraterrestrial value: the engine's error, at the [sky] table.
    assert_at(
        &format!("{head}{day}direct_normal_irradiance = 1500.0\ndiffuse_horizontal_irradiance = 9.0\n{SUN}"),
        1,
        "sky",
        "direct normal irradiance",
    );
    // No sun at all.
    assert_at(
        &format!(
            "{head}{day}direct_normal_irradiance = 5.0\ndiffuse_horizontal_irradiance = 9.0\n"
        ),
        2,
        "sky.model",
        "needs the sun's position",
    );
    // Perez keys on another model, and perez inside a blend.
    assert_at(
        "[sky]\nmodel = \"uniform\"\nzenith_luminance = 1.0\ndew_point = 3.0\n",
        4,
        "sky.dew_point",
        "applies only to model = \"perez\"",
    );
    assert_at(
        &format!("[sky]\nmodel = \"blend\"\nweight = 0.5\nzenith_luminance = 1.0\n[sky.first]\nmodel = \"uniform\"\n[sky.second]\nmodel = \"perez\"\n{SUN}"),
        8,
        "sky.second.model",
        "whole sky",
    );
}
