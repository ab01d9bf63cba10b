//! `skyband points` end to end, as a user runs it.

use std::fs;
use std::path::Path;

mod common;
use common::{repo, skyband};

fn example_scene() -> String {
    repo()
        .join("examples/room/scene.toml")
        .display()
        .to_string()
}

/// The example room without interreflection (so the floor under the window
/// receives exactly the sky component).
fn bare_room(dir: &Path) -> String {
    let obj = repo().join("examples/room/room.obj");
    let text = format!(
        "[sky]\nmodel = \"cie-overcast\"\nzenith_luminance = 8000.0\n[ground]\nreflectance = 0.2\n\
         [materials.floor]\nreflectance = 0.3\n[materials.ceiling]\nreflectance = 0.8\n\
         [materials.wall]\nreflectance = 0.6\n[materials.window]\nkind = \"opening\"\n\
         [settings]\ninterreflection = false\n\
         [[mesh]]\nfile = {:?}\n",
        obj.display().to_string()
    );
    write(dir, "bare.toml", &text)
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// Reads a CSV into (header, rows).
fn read_csv(path: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    (
        header,
        lines
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect(),
    )
}

#[test]
fn points_gives_the_contract_columns_and_the_sky_component() {
    let dir = tempfile::tempdir().unwrap();
    // 5.11 point N: floor, 0.25 m from the 2 × 1 m window (sill 1 m) of the
    // example room. Overcast sky component 5.037 % (docs/formulas.md §6).
    let pts = write(
        dir.path(),
        "p.csv",
        "id,x,y,z,nx,ny,nz,note\n7,2,0.25,0,0,0,2,floor N\n8,2,3.99,1.5,0,-1,0,wall\n",
    );
    let out = dir.path().join("out.csv").display().to_string();
    let o = skyband(&[
        "points",
        &bare_room(dir.path()),
        "--points",
        &pts,
        "-o",
        &out,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = read_csv(&out);
    for col in [
        "id",
        "x",
        "y",
        "z",
        "nx",
        "ny",
        "nz",
        "note",
        "sky_lux",
        "sun_lux",
        "total_lux",
        "daylight_factor",
    ] {
        assert!(
            header.iter().any(|h| h == col),
            "missing {col} in {header:?}"
        );
    }
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(rows[0][col("id")], "7");
    assert_eq!(rows[0][col("note")], "floor N");
    let df: f64 = rows[0][col("daylight_factor")].parse().unwrap();
    assert!((df - 5.037).abs() < 0.01 * 5.037, "DF {df}");
    let sky: f64 = rows[0][col("sky_lux")].parse().unwrap();
    let total: f64 = rows[0][col("total_lux")].parse().unwrap();
    assert_eq!(sky, total, "no direct sun in this scene");
    // 7π/9 · 8000 cd/m² is the unobstructed horizontal illuminance.
    let eh = 7.0 * std::f64::consts::PI / 9.0 * 8000.0;
    assert!((sky / eh * 100.0 - df).abs() < 1e-9);
    // The wall point faces the window and sees the ground through it.
    let ground: f64 = rows[1][col("ground_lux")].parse().unwrap();
    assert!(ground > 0.0);
}

#[test]
fn output_is_identical_at_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("x,y,z,nx,ny,nz\n");
    for k in 0..400 {
        let f = k as f64;
        csv += &format!(
            "{},{},{},0,0,1\n",
            0.1 + (f * 0.37) % 3.8,
            0.1 + (f * 0.61) % 3.8,
            (k % 3) as f64 * 0.4
        );
    }
    let pts = write(dir.path(), "p.csv", &csv);
    let mut outputs = Vec::new();
    for threads in ["1", "2", "3"] {
        let out = dir
            .path()
            .join(format!("out{threads}.csv"))
            .display()
            .to_string();
        let o = skyband(&[
            "--threads",
            threads,
            "points",
            &example_scene(),
            "--points",
            &pts,
            "-o",
            &out,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outputs.push(fs::read(&out).unwrap());
    }
    assert!(outputs.windows(2).all(|w| w[0] == w[1]));
}

/// Bad input: a message naming the file (and line), a non-zero exit, no
/// output written, and an existing output file left untouched.
#[test]
fn bad_input_fails_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let good = write(dir.path(), "good.csv", "x,y,z,nx,ny,nz\n2,2,0,0,0,1\n");
    let bad_scene = write(
        dir.path(),
        "bad.toml",
        "[sky]\nmodel = \"cie-overcast\"\nzenith_luminance = 1000.0\ncolour = 3\n",
    );
    let cases: Vec<(String, String, Vec<&str>)> = vec![
        (
            example_scene(),
            write(dir.path(), "a.csv", "x,y,z,nx,ny\n1,1,1,0,0\n"),
            vec!["a.csv:1", "nz"],
        ),
        (
            example_scene(),
            write(
                dir.path(),
                "b.csv",
                "x,y,z,nx,ny,nz\n1,1,1,0,0,1\n1,abc,1,0,0,1\n",
            ),
            vec!["b.csv:3", "`y`", "abc"],
        ),
        (
            example_scene(),
            write(dir.path(), "c.csv", "x,y,z,nx,ny,nz\n1,1,1,0,0,0\n"),
            vec!["c.csv:2", "normal"],
        ),
        (
            example_scene(),
            write(dir.path(), "d.csv", "x,y,z,nx,ny,nz\n"),
            vec!["d.csv", "no points"],
        ),
        (
            example_scene(),
            write(dir.path(), "e.csv", "x,y,z,nx,ny,nz\n1,NaN,1,0,0,1\n"),
            vec!["e.csv:2", "finite"],
        ),
        (
            example_scene(),
            dir.path().join("missing.csv").display().to_string(),
            vec!["missing.csv"],
        ),
        (
            dir.path().join("nope.toml").display().to_string(),
            good.clone(),
            vec!["nope.toml"],
        ),
        (
            bad_scene.clone(),
            good.clone(),
            vec!["bad.toml:4", "colour"],
        ),
    ];
    let out = dir.path().join("out.csv");
    fs::write(&out, "precious").unwrap();
    for (scene, pts, needles) in cases {
        let o = skyband(&[
            "points",
            &scene,
            "--points",
            &pts,
            "-o",
            &out.display().to_string(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "should fail: {scene} {pts}");
        for n in needles {
            assert!(err.contains(n), "message lacks {n:?}: {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(fs::read_to_string(&out).unwrap(), "precious");
    }
    // No temporary files left behind.
    let leftovers: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}
