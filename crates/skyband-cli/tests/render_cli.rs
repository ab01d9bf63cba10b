//! `skyband render`, `skyband sky` and `skyband sun` end to end: the files
//! read back with the image crates' own readers to the closed-form values,
//! Radiance headers, errors that name file, line and key and leave nothing
//! behind, the same pixels at any thread count, and the SPA test vector.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn skyband(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skyband"))
        .args(args)
        .output()
        .expect("run skyband")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Open ground (ρ = 0.5) under a uniform sky of 1000 cd/m², seen from
/// above: every pixel is ρ·L = 500 cd/m² (E = πL, L = ρE/π).
const PLAIN: &str = r#"
[sky]
model = "uniform"
zenith_luminance = 1000.0

[ground]
reflectance = 0.5

[camera]
position = [0.0, 0.0, 10.0]
look_at = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 60.0
width = 16
height = 12
"#;

const BOX: &str = r#"
[sky]
model = "cie-overcast"
zenith_luminance = 4000.0

[sun]
altitude = 35.0
azimuth = 150.0
direct_normal_illuminance = 60000.0

[materials.wall]
reflectance = [0.6, 0.5, 0.4]

[[box]]
min = [-1.0, -1.0, 0.0]
max = [1.0, 1.0, 2.0]
material = "wall"

[camera]
position = [5.0, -7.0, 4.0]
look_at = [0.0, 0.0, 0.8]
fov = 50.0
width = 40
height = 28

[render]
samples = 3
"#;

fn write_scene(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn hdr_exr_and_png_hold_the_luminance() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "plain.toml", PLAIN);
    let hdr = dir.path().join("p.hdr");
    let exr = dir.path().join("p.exr");
    let png = dir.path().join("p.png");
    for (out, extra) in [(&hdr, None), (&exr, None), (&png, Some("0.001"))] {
        let mut args = vec!["render", &scene, "-o", out.to_str().unwrap(), "-q"];
        if let Some(k) = extra {
            args.extend(["--exposure", k]);
        }
        let o = skyband(&args);
        assert!(o.status.success(), "{}", stderr(&o));
    }

    // Radiance: W/sr/m² at 179 lm/W, read by the image crate's decoder.
    let bytes = fs::read(&hdr).unwrap();
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(2000)]).into_owned();
    assert!(text.starts_with("#?RADIANCE\n"));
    for needle in [
        "FORMAT=32-bit_rle_rgbe",
        "EXPOSURE=1.000000e+00",
        "VIEW= -vtv -vp 0 0 10",
        "SOFTWARE= skyband",
        "render",
        "SKYBAND_SKY= uniform sky",
        "-Y 12 +X 16",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    let dec = image::codecs::hdr::HdrDecoder::new(std::io::BufReader::new(&bytes[..])).unwrap();
    let img = image::DynamicImage::from_decoder(dec)
        .unwrap()
        .into_rgb32f();
    assert_eq!(img.dimensions(), (16, 12));
    for p in img.pixels() {
        for c in p.0 {
            // RGBE keeps 8 bits of mantissa.
            assert!((c as f64 * 179.0 / 500.0 - 1.0).abs() < 1.0 / 128.0, "{c}");
        }
    }

    // OpenEXR: cd/m², read by the exr crate.
    use exr::prelude::*;
    let back = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .rgb_channels(
            |res, _| vec![[0.0f32; 3]; res.width() * res.height()],
            |buf: &mut Vec<[f32; 3]>, pos, (r, g, b): (f32, f32, f32)| {
                buf[pos.y() * 16 + pos.x()] = [r, g, b];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_file(&exr)
        .unwrap();
    assert_eq!(back.layer_data.attributes.white_luminance, Some(1.0));
    for p in &back.layer_data.channel_data.pixels {
        for c in p {
            assert!((*c as f64 / 500.0 - 1.0).abs() < 1e-5, "{c}");
        }
    }

    // PNG: k = 1/1000, so 500 cd/m² displays at 0.5 linear, sRGB 188/255.
    let png = image::open(&png).unwrap().into_rgb8();
    assert_eq!(png.dimensions(), (16, 12));
    for p in png.pixels() {
        assert_eq!(p.0, [188, 188, 188]);
    }
}

#[test]
fn same_pixels_at_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "box.toml", BOX);
    let read = |threads: &str| {
        let out = dir.path().join(format!("b{threads}.png"));
        let o = skyband(&[
            "render",
            &scene,
            "-o",
            out.to_str().unwrap(),
            "--threads",
            threads,
            "-q",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        fs::read(out).unwrap()
    };
    assert_eq!(read("1"), read("2"));
}

#[test]
fn errors_name_the_file_and_leave_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let no_camera = write_scene(
        dir.path(),
        "nocam.toml",
        "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n",
    );
    let out = dir.path().join("x.png");
    let o = skyband(&["render", &no_camera, "-o", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("nocam.toml") && stderr(&o).contains("[camera]"));

    let bad_key = write_scene(
        dir.path(),
        "bad.toml",
        &format!("{PLAIN}\n[render]\nsampels = 3\n"),
    );
    let o = skyband(&["render", &bad_key, "-o", out.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("bad.toml:") && e.contains("sampels"), "{e}");

    let bad_value = write_scene(
        dir.path(),
        "badv.toml",
        &format!("{PLAIN}\n[render]\nsamples = 99\n"),
    );
    let o = skyband(&["render", &bad_value, "-o", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("render.samples"), "{e}");

    let plain = write_scene(dir.path(), "plain.toml", PLAIN);
    let o = skyband(&[
        "render",
        &plain,
        "-o",
        dir.path().join("x.jpg").to_str().unwrap(),
    ]);
    assert!(!o.status.success() && stderr(&o).contains("unknown image format"));

    // Nothing was written, not even a temporary file.
    let left: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".toml"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn sun_prints_the_spa_test_vector() {
    // NREL SPA worked example (docs/formulas.md §5.2).
    let o = skyband(&[
        "sun",
        "--latitude",
        "39.742476",
        "--longitude",
        "-105.1786",
        "--elevation",
        "1830.14",
        "--time",
        "2003-10-17T12:30:30-07:00",
        "--pressure",
        "820",
        "--temperature",
        "11",
        "--delta-t",
        "67",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("zenith: 50.11162"), "{text}");
    assert!(text.contains("azimuth: 194.34024"), "{text}");

    let o = skyband(&["sun", "--latitude", "10", "--longitude", "0"]);
    assert!(!o.status.success());
}

#[test]
fn site_and_time_drive_sky_and_sun() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(
        dir.path(),
        "site.toml",
        r#"
[site]
latitude = 39.742476
longitude = -105.1786
elevation = 1830.14
date_time = 2003-10-17T12:30:30-07:00
pressure = 820.0
temperature = 11.0
delta_t = 67.0

[sky]
model = "cie-clear"

[sun]
direct_normal_illuminance = "clear-sky"
"#,
    );
    let o = skyband(&["sun", &scene]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("azimuth: 194.34024"));

    // The sky picture marks the sun where SPA puts it.
    let png = dir.path().join("sky.png");
    let o = skyband(&[
        "sky",
        &scene,
        "-o",
        png.to_str().unwrap(),
        "--size",
        "201",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&png).unwrap().into_rgb8();
    // Altitude 39.888°, azimuth 194.34°: radius (90 − alt)/90 · 100.5 px
    // from the centre, towards the bottom (south), a little to the left
    // of it... east is left, so west of south is to the right.
    let r = (90.0 - 39.888378f64) / 90.0 * 100.5;
    let az = 194.340241f64.to_radians();
    let (cx, cy) = (100.5 - r * az.sin(), 100.5 - r * az.cos());
    let p = img.get_pixel(cx as u32, cy as u32).0;
    assert_eq!(p, [255, 32, 32], "sun dot at ({cx:.1}, {cy:.1})");
}

/// Reads a PNG as 8-bit RGB: (width, height, pixels).
fn read_rgb8(path: &Path) -> (u32, u32, Vec<u8>) {
    let img = image::open(path).unwrap().into_rgb8();
    (img.width(), img.height(), img.into_raw())
}

#[test]
fn belts_tint_by_the_daylight_factor_band_and_add_a_legend() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "plain.toml", PLAIN);
    let plain = dir.path().join("plain.png");
    let belted = dir.path().join("belts.png");
    let fixed = ["--exposure", "0.001"];
    let o = skyband(
        &[
            &["render", &scene, "-o", plain.to_str().unwrap()],
            &fixed[..],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = skyband(
        &[
            &["render", &scene, "-o", belted.to_str().unwrap(), "--belts"],
            &fixed[..],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (w0, h0, p0) = read_rgb8(&plain);
    let (w1, h1, p1) = read_rgb8(&belted);
    // A legend panel to the right, at least as tall as the legend.
    assert!(w1 > w0 + 60 && h1 >= h0, "{w1} × {h1}");
    // Open ground under a uniform sky: E = πL on a horizontal surface, the
    // daylight factor is 100 %, the top band (≥ 10 %) of the default palette,
    // at every pixel, tinted over the shading, with no contour anywhere.
    let palette = skyband::analysis::Palette::default();
    let top = palette.colour(palette.band(100.0));
    let a = skyband::analysis::belts::BELT_OPACITY;
    for y in 0..h0 {
        for x in 0..w0 {
            let i0 = ((y * w0 + x) * 3) as usize;
            let i1 = ((y * w1 + x) * 3) as usize;
            for c in 0..3 {
                let want = ((1.0 - a) * p0[i0 + c] as f64 + a * top[c] as f64).round() as u8;
                assert_eq!(p1[i1 + c], want, "pixel ({x}, {y}) channel {c}");
            }
        }
    }
    // The legend shows every band's swatch.
    for k in 0..palette.band_count() {
        let c = palette.colour(k);
        assert!(
            p1.chunks(3).any(|p| p == c),
            "no swatch of band {k} ({c:?})"
        );
    }
}

#[test]
fn belts_refuse_luminance_files_and_bad_thresholds() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "plain.toml", PLAIN);
    let hdr = dir.path().join("x.hdr");
    let o = skyband(&["render", &scene, "-o", hdr.to_str().unwrap(), "--belts"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("PNG images only"), "{}", stderr(&o));
    assert!(!hdr.exists());
    let png = dir.path().join("x.png");
    let o = skyband(&[
        "render",
        &scene,
        "-o",
        png.to_str().unwrap(),
        "--bands",
        "2,1",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--bands"), "{}", stderr(&o));
    assert!(!png.exists());
    // In the scene file: the error names the file, line and key.
    let bad = write_scene(
        dir.path(),
        "bad.toml",
        &format!("{PLAIN}\n[render]\nbelts = true\nbelt_thresholds = [1.0, 1.0]\n"),
    );
    let o = skyband(&["render", &bad, "-o", png.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("bad.toml:") && e.contains("render.belt_thresholds"),
        "{e}"
    );
    assert!(!png.exists());
}
