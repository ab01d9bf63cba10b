//! `skyband grid` end to end: CSV, JSON summary and colour map, and errors.

use std::fs;
use std::path::Path;
use std::process::Command;

fn skyband(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_skyband"))
        .args(args)
        .output()
        .expect("run skyband")
}

const SCENE: &str = r#"
[sky]
model = "cie-overcast"
zenith_luminance = 5000.0

[materials.wall]
reflectance = 0.5

[[polygon]]                       # a wall north of the grid
vertices = [[-5, 3, 0], [5, 3, 0], [5, 3, 4], [-5, 3, 4]]
material = "wall"

[[grid]]
name = "yard"
origin = [-2.0, -2.0]
size = [4.0, 4.0]
height = 0.0
spacing = 1.0
margin = 0.0
"#;

#[test]
fn grid_writes_csv_summary_and_map() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    fs::write(&scene, SCENE).unwrap();
    let out = dir.path().join("g.csv");
    let o = skyband(&[
        "grid",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--thresholds",
        "80,95",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "grid");
    let df_col = header.iter().position(|h| *h == "daylight_factor").unwrap();
    let dfs: Vec<f64> = lines
        .map(|l| l.split(',').nth(df_col).unwrap().parse().unwrap())
        .collect();
    assert_eq!(dfs.len(), 16);
    // Every point is open to the south half of the sky and more: DF in (50, 100].
    assert!(
        dfs.iter().all(|&d| d > 50.0 && d <= 100.0 + 1e-9),
        "{dfs:?}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("g.json")).unwrap()).unwrap();
    let g = &summary["grids"][0]["daylight_factor_percent"];
    let mean = dfs.iter().sum::<f64>() / 16.0;
    assert!((g["mean"].as_f64().unwrap() - mean).abs() < 1e-9);
    let min = dfs.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!((g["uniformity_min_over_mean"].as_f64().unwrap() - min / mean).abs() < 1e-12);
    let share = dfs.iter().filter(|&&d| d >= 80.0).count() as f64 / 16.0;
    assert_eq!(g["share_at_or_above"]["80"].as_f64().unwrap(), share);
    let png = dir.path().join("g.yard.png");
    let img = image::open(&png).unwrap();
    assert!(img.width() > 100 && img.height() > 100);
}

#[test]
fn grid_errors_name_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            SCENE.replace("margin = 0.0", "margin = 3.0"),
            vec!["grid[0]", "no points"],
        ),
        (
            SCENE.replace("spacing = 1.0", "spacing = -1.0"),
            vec!["grid[0].spacing"],
        ),
        (SCENE.replace("height = 0.0\n", ""), vec!["grid[0].height"]),
        (
            SCENE.replace("name = \"yard\"", "name = \"yard\"\nwidth = 3"),
            vec!["width"],
        ),
        (
            SCENE[..SCENE.find("origin").unwrap()].to_string() + "points = \"missing.csv\"\n",
            vec!["grid[0].points", "missing.csv"],
        ),
    ];
    for (text, needles) in cases {
        let scene = dir.path().join("bad.toml");
        fs::write(&scene, &text).unwrap();
        let out = dir.path().join("o.csv");
        let o = skyband(&["grid", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success());
        assert!(err.contains("bad.toml:"), "{err}");
        for n in needles {
            assert!(err.contains(n), "lacks {n}: {err}");
        }
        assert!(!Path::new(&out).exists());
    }
    // An unknown grid name on the command line.
    let scene = dir.path().join("s.toml");
    fs::write(&scene, SCENE).unwrap();
    let o = skyband(&[
        "grid",
        scene.to_str().unwrap(),
        "-o",
        dir.path().join("x.csv").to_str().unwrap(),
        "--grid",
        "nope",
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("yard"));
}

/// The same yard written Y up (north along −Z): the same daylight factors,
/// and the same map, drawn in plan.
#[test]
fn a_y_up_file_gives_the_same_grid_and_map() {
    let dir = tempfile::tempdir().unwrap();
    let y_up = SCENE
        .replace(
            "vertices = [[-5, 3, 0], [5, 3, 0], [5, 3, 4], [-5, 3, 4]]",
            "vertices = [[-5, 0, -3], [5, 0, -3], [5, 4, -3], [-5, 4, -3]]",
        )
        .replace(
            "[materials.wall]",
            "[orientation]\nup = [0, 1, 0]\nnorth = [0, 0, -1]\n\n[materials.wall]",
        );
    let mut results = Vec::new();
    for (name, text) in [("upright", SCENE.to_string()), ("y_up", y_up)] {
        let scene = dir.path().join(format!("{name}.toml"));
        fs::write(&scene, text).unwrap();
        let out = dir.path().join(format!("{name}.csv"));
        let o = skyband(&["grid", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let csv = fs::read_to_string(&out).unwrap();
        let df_col = csv
            .lines()
            .next()
            .unwrap()
            .split(',')
            .position(|h| h == "daylight_factor");
        let dfs: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(df_col.unwrap()).unwrap().parse().unwrap())
            .collect();
        let map = image::open(dir.path().join(format!("{name}.yard.png"))).unwrap();
        results.push((dfs, map.to_rgb8().into_raw()));
    }
    assert_eq!(results[0].0, results[1].0, "daylight factors");
    assert!(results[0].1 == results[1].1, "the maps differ");
}
