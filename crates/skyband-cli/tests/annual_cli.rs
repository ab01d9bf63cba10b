//! `skyband annual` end to end: the contract's outputs (CSV columns, JSON
//! keys, the .npy matrix), their consistency with the direct sun and with
//! each other, and bad input.

use std::fs;
use std::path::Path;

mod common;
use common::{repo, skyband};

/// The example room (no interreflection, to keep the test short) and a
/// synthetic weather year.
fn setup(dir: &Path) -> (String, String, String) {
    let obj = repo().join("examples/room/room.obj");
    let scene = dir.join("room.toml");
    fs::write(
        &scene,
        format!(
            "[sky]\nmodel = \"cie-overcast\"\nzenith_luminance = 8000.0\n\
             [materials.floor]\nreflectance = 0.3\n[materials.ceiling]\nreflectance = 0.8\n\
             [materials.wall]\nreflectance = 0.6\n[materials.window]\nkind = \"opening\"\n\
             [[mesh]]\nfile = {:?}\n",
            obj.display().to_string()
        ),
    )
    .unwrap();
    let points = dir.join("pts.csv");
    fs::write(
        &points,
        "x,y,z,nx,ny,nz,label\n2,0.5,0.76,0,0,1,near\n2,3.5,0.76,0,0,1,far\n2,2,3,0,0,-1,ceiling\n",
    )
    .unwrap();
    let epw = dir.join("w.epw");
    fs::write(&epw, skyband_weather::example_epw()).unwrap();
    let s = |p: &Path| p.display().to_string();
    (s(&scene), s(&points), s(&epw))
}

#[test]
fn annual_writes_the_contracts_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, points, epw) = setup(dir.path());
    let out = dir.path().join("a.csv").display().to_string();
    let npy = dir.path().join("a.npy").display().to_string();
    let o = skyband(&[
        "annual",
        &scene,
        "--weather",
        &epw,
        "--points",
        &points,
        "-o",
        &out,
        "--hourly",
        &npy,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = fs::read_to_string(&out).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in [
        "x",
        "y",
        "z",
        "nx",
        "ny",
        "nz",
        "label",
        "da_300",
        "udi_100_3000",
        "ase_hours",
        "mean_lux",
    ] {
        assert!(header.contains(&c), "column {c} in {header:?}");
    }
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let value = |r: usize, name: &str| rows[r][col(name)].parse::<f64>().unwrap();
    // The point near the south window gets more light and more sun than
    // the one at the back; the ceiling sees no direct sun at all.
    assert!(value(0, "mean_lux") > value(1, "mean_lux"));
    assert!(value(0, "ase_hours") >= value(1, "ase_hours"));
    assert_eq!(value(2, "sun_hours"), 0.0);
    for r in 0..3 {
        let udi = value(r, "udi_below_100") + value(r, "udi_100_3000") + value(r, "udi_above_3000");
        assert!((udi - 100.0).abs() < 1e-9, "UDI bins sum to 100 %: {udi}");
        assert!(value(r, "ase_hours") <= value(r, "sun_hours"));
    }
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("a.json")).unwrap()).unwrap();
    for k in [
        "sda_300_50_percent",
        "ase_1000_250_percent",
        "udi_100_3000_mean_percent",
        "occupied_hours",
        "weather",
        "site",
    ] {
        assert!(json.get(k).is_some(), "{k} in {json}");
    }
    assert_eq!(json["occupied_hours"], 3650);
    // sDA is the share of points with DA ≥ 50 %.
    let sda = 100.0 * (0..3).filter(|&r| value(r, "da_300") >= 50.0).count() as f64 / 3.0;
    assert!((json["sda_300_50_percent"].as_f64().unwrap() - sda).abs() < 1e-9);
    // The hourly matrix: float32, (points, 8760), zero at night.
    let bytes = fs::read(&npy).unwrap();
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
    assert!(
        header.contains("'<f4'") && header.contains("(3, 8760)"),
        "{header}"
    );
    let data: Vec<f32> = bytes[10 + header_len..]
        .chunks(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(data.len(), 3 * 8760);
    // Hour 1 (00:00–01:00 on 1 January) is night everywhere.
    assert!((0..3).all(|p| data[p * 8760] == 0.0));
    // The mean over the occupied hours of the matrix is the CSV's mean_lux.
    let occupied = |h: usize| (9..=18).contains(&(h % 24 + 1));
    let mean: f64 = (0..8760)
        .filter(|&h| occupied(h))
        .map(|h| data[h] as f64)
        .sum::<f64>()
        / 3650.0;
    assert!(
        (mean / value(0, "mean_lux") - 1.0).abs() < 1e-6,
        "{mean} vs {}",
        value(0, "mean_lux")
    );
}

#[test]
fn annual_refuses_bad_input_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, points, epw) = setup(dir.path());
    let out = dir.path().join("b.csv").display().to_string();
    // A truncated weather file.
    let short = dir.path().join("short.epw");
    let text = skyband_weather::example_epw();
    fs::write(&short, &text[..text.len() / 2]).unwrap();
    let o = skyband(&[
        "annual",
        &scene,
        "--weather",
        &short.display().to_string(),
        "--points",
        &points,
        "-o",
        &out,
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("short.epw"));
    assert!(!Path::new(&out).exists());
    // An output that is an input of the run.
    let o = skyband(&[
        "annual",
        &scene,
        "--weather",
        &epw,
        "--points",
        &points,
        "-o",
        &points,
    ]);
    assert!(!o.status.success());
    // Not a .npy name for the hourly matrix.
    let o = skyband(&[
        "annual",
        &scene,
        "--weather",
        &epw,
        "--points",
        &points,
        "-o",
        &out,
        "--hourly",
        &dir.path().join("h.txt").display().to_string(),
    ]);
    assert!(!o.status.success());
    assert!(!Path::new(&out).exists());
}

#[test]
fn annual_occupied_hours_come_from_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, points, epw) = setup(dir.path());
    let text = fs::read_to_string(&scene).unwrap();
    let custom = dir.path().join("custom.toml");
    fs::write(
        &custom,
        format!("{text}[annual]\noccupied_hours = [9, 17]\n"),
    )
    .unwrap();
    let out = dir.path().join("c.csv").display().to_string();
    let o = skyband(&[
        "annual",
        &custom.display().to_string(),
        "--weather",
        &epw,
        "--points",
        &points,
        "-o",
        &out,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("c.json")).unwrap()).unwrap();
    assert_eq!(json["occupied_hours"], 365 * 8);
    // A window that ends before it starts: file, line and key.
    let bad = dir.path().join("bad.toml");
    fs::write(&bad, format!("{text}[annual]\noccupied_hours = [18, 8]\n")).unwrap();
    let o = skyband(&[
        "annual",
        &bad.display().to_string(),
        "--weather",
        &epw,
        "--points",
        &points,
        "-o",
        &out,
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    let line = text.lines().count() + 2;
    assert!(
        err.contains(&format!("bad.toml:{line}")) && err.contains("annual.occupied_hours"),
        "{err}"
    );
}

/// On the scene's grids, `skyband annual` draws a map per metric beside the
/// CSV, each cell in the colour of its value's band; `--no-maps` and a
/// points file draw none.
#[test]
fn annual_maps_of_a_grid_show_each_points_band() {
    use skyband::analysis::palette::Palette;
    let dir = tempfile::tempdir().unwrap();
    let (scene, points, epw) = setup(dir.path());
    let text = fs::read_to_string(&scene).unwrap();
    let gridded = dir.path().join("gridded.toml");
    fs::write(
        &gridded,
        format!(
            "{text}[[grid]]\nname = \"desk\"\norigin = [0.0, 0.0]\nsize = [4.0, 4.0]\n\
             height = 0.76\nspacing = 1.0\nmargin = 0.5\n"
        ),
    )
    .unwrap();
    let out = dir.path().join("g.csv");
    let o = skyband(&[
        "annual",
        &gridded.display().to_string(),
        "--weather",
        &epw,
        "-o",
        &out.display().to_string(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = fs::read_to_string(&out).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    // The legend's band edges of each map (the command's presentation).
    for (column, bands) in [
        ("da_300", vec![10.0, 25.0, 50.0, 75.0, 90.0]),
        ("ase_hours", vec![50.0, 100.0, 250.0, 500.0, 1000.0]),
        ("udi_100_3000", vec![20.0, 40.0, 60.0, 80.0]),
    ] {
        let c = header.iter().position(|h| *h == column).unwrap();
        let values: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(c).unwrap().parse().unwrap())
            .collect();
        assert_eq!(
            values.len(),
            9,
            "3 × 3 cells of 1 m in the 3 m within the margins"
        );
        let img = image::open(dir.path().join(format!("g.desk.{column}.png")))
            .unwrap()
            .to_rgb8();
        let palette = Palette::new(bands).unwrap();
        let count = |rgb: [u8; 3]| img.pixels().filter(|p| p.0 == rgb).count();
        for v in &values {
            // A cell is 160 px square (3 × 3 points over 480 px), far more
            // than its legend swatch (24 × 18 px).
            let colour = palette.colour(palette.band(*v));
            assert!(
                count(colour) > 10_000,
                "{column} = {v}: colour {colour:?} missing"
            );
        }
    }
    let quiet = dir.path().join("n.csv");
    for extra in [vec!["--no-maps"], vec!["--points", points.as_str()]] {
        let mut args = vec![
            "annual",
            gridded.to_str().unwrap(),
            "--weather",
            &epw,
            "-o",
            quiet.to_str().unwrap(),
            "--quiet",
        ];
        args.extend(extra);
        let o = skyband(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(!dir.path().join("n.desk.da_300.png").exists());
    }
}
