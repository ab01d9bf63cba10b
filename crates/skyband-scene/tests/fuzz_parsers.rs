//! Fuzzing the readers of skyband's input files (harness: `tests/fuzz/`,
//! how to run it longer: `docs/reliability.md`).
//!
//! * the scene TOML loader, seeded with every example scene and the bad
//!   scenes of the tests;
//! * the OBJ reader, seeded with the example meshes and bad OBJ files;
//! * the points CSV reader, seeded with the example points and bad rows;
//! * the EPW weather reader, seeded with the synthetic example year and
//!   bad headers and rows.
//!
//! Invariants: no panic; an error names the file, and its line is a line of
//! the input; what loads is finite geometry within the limits.

mod fuzz;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use fuzz::{check_line, example_seeds, fuzz, literal_seeds, Seed};
use skyband_scene::points_file::parse_points;
use skyband_scene::{parse_scene_str_with, Limits, LoadOptions, SceneFileError};

/// Cases per target in CI (about 0.3, 2 and 0.1 ms each).
const SCENE_CASES: u32 = 30_000;
const OBJ_CASES: u32 = 5_000;
const POINTS_CASES: u32 = 60_000;
/// EPW cases (a whole year is parsed per case, about 5 ms).
const EPW_CASES: u32 = 400;

/// Limits that keep every case fast (a mutation may ask for 10¹⁸ points).
fn small_limits() -> Limits {
    Limits {
        input_bytes: 4 << 20,
        triangles: 200_000,
        points: 100_000,
        pixels: 4_000_000,
        patches: 5_000,
    }
}

/// Example scenes with interreflection off: its solve takes seconds per
/// case and has tests of its own; the fuzzer is after the reader.
fn without_interreflection(text: &str) -> String {
    text.replace("interreflection = true", "interreflection = false")
}

/// Bad scenes of the kind the tests use (each a seed to mutate further).
const BAD_SCENES: &[&str] = &[
    "",
    "[sky]\nmodel = \"cie-foggy\"\n",
    "[sky]\nmodel = \"cie-overcast\"\nzenith_luminance = -1\n",
    "[sky]\nmodel = \"cie-clear\"\n",
    "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100\n[[grid]]\nname = \"g\"\norigin = [0, 0]\nsize = [1e9, 1e9]\nheight = 0\nspacing = 1e-9\n",
    "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100\n[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, 0]\nwidth = 65535\nheight = 65535\n",
    "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100\n[materials.w]\nreflectance = 0.5\n[[polygon]]\nvertices = [[0, 0, 0], [1, 0, 0], [1, 1, 1e-3], [0, 1, 0]]\nmaterial = \"w\"\n",
    "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100\n[materials.w]\nreflectance = 0.5\n[[box]]\nmin = [0, 0, 0]\nmax = [0, 1, 1]\nmaterial = \"w\"\n",
    "[sky]\nmodel = \"blend\"\n[sun]\naltitude = 30\nazimuth = 180\n",
    "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100\n[site]\nlatitude = 91\nlongitude = 0\n",
    "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100\n[[mesh]]\nfile = \"room.obj\"\n",
    "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100\n[[grid]]\nname = \"p\"\npoints = \"p.csv\"\n",
    "[sky]\nmodel = 'uniform'\nzenith_luminance = 1e309\n[render]\nsamples = 0\nexposure = \"dark\"\n",
];

/// The examples' meshes and points in a folder laid out as the examples
/// refer to them (`office.obj`, `../fig9/office.obj`, ...); the scene base.
fn example_files() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let base = dir.path().join("base");
    std::fs::create_dir_all(&base).unwrap();
    std::fs::create_dir_all(dir.path().join("fig9")).unwrap();
    let ex = fuzz::repo().join("examples");
    for (from, to) in [
        ("room/room.obj", "base/room.obj"),
        ("fig8/building.obj", "base/building.obj"),
        ("fig9/office.obj", "base/office.obj"),
        ("fig9/office.obj", "fig9/office.obj"),
        ("room/points.csv", "base/p.csv"),
    ] {
        std::fs::copy(ex.join(from), dir.path().join(to)).unwrap();
    }
    (dir, base)
}

/// Scene cases that loaded (the rest were refused with an error).
static SCENES_LOADED: AtomicUsize = AtomicUsize::new(0);
static OBJS_LOADED: AtomicUsize = AtomicUsize::new(0);
static POINTS_LOADED: AtomicUsize = AtomicUsize::new(0);

/// The invariants of a scene load of `input`.
fn check_scene(input: &[u8], base: &Path) -> Result<(), String> {
    let text = String::from_utf8_lossy(input);
    let options = LoadOptions {
        limits: small_limits(),
        local_frame: true,
    };
    match parse_scene_str_with(&text, Path::new("fuzz.toml"), base, &options) {
        Ok(loaded) => {
            SCENES_LOADED.fetch_add(1, Ordering::Relaxed);
            if !loaded.scene.triangles().iter().all(|t| t.is_finite()) {
                return Err("a loaded triangle is not finite".into());
            }
            let points: usize = loaded.grids.iter().map(|g| g.points().len()).sum();
            if points as u64 > small_limits().points {
                return Err(format!("{points} grid points passed the limit"));
            }
            if let Some(c) = loaded.camera {
                if c.width as u64 * c.height as u64 > small_limits().pixels {
                    return Err("a camera passed the pixel limit".into());
                }
            }
            Ok(())
        }
        Err(e) => check_scene_error(&e, text.as_bytes()),
    }
}

fn check_scene_error(e: &SceneFileError, input: &[u8]) -> Result<(), String> {
    let msg = e.to_string();
    if e.file() != Path::new("fuzz.toml") || !msg.contains("fuzz.toml") {
        return Err(format!("the error does not name the scene file: {msg}"));
    }
    if let Some(line) = e.line() {
        check_line(line, input, &msg)?;
    }
    Ok(())
}

#[test]
fn fuzz_scene_toml() {
    let (_dir, base) = example_files();
    let mut seeds: Vec<Seed> = example_seeds("toml", without_interreflection)
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    seeds.extend(literal_seeds("bad scene", BAD_SCENES));
    fuzz("scene TOML", SCENE_CASES, &seeds, |input| {
        check_scene(input, &base)
    });
    eprintln!(
        "scene TOML: {} cases loaded",
        SCENES_LOADED.load(Ordering::Relaxed)
    );
}

/// Bad OBJ files of the kind the tests use.
const BAD_OBJS: &[&str] = &[
    "",
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
    "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n",
    "v 1e309 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "v 0 0 0 0\nv 1 0 0 1\nv 0 1 0 1\nf 1 2 3\n",
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl\nf -1 -2 -3\n",
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl ghost\nf 1/1/1 2/2/2 3/3/3\nl 1 2\np 3\n",
    "mtllib x.mtl\no a\ng b\ns 1\nv 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\nvt 0 0\nvn 0 0 1\n",
];

#[test]
fn fuzz_obj() {
    let dir = tempfile::tempdir().unwrap();
    let mut seeds: Vec<Seed> = example_seeds("obj", |t| t.to_owned())
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    seeds.extend(literal_seeds("bad OBJ", BAD_OBJS));
    // Every usemtl name of the seeds is a material of the scene.
    let mut names: Vec<String> = seeds
        .iter()
        .flat_map(|s| {
            String::from_utf8_lossy(&s.bytes)
                .lines()
                .filter_map(|l| {
                    l.trim()
                        .strip_prefix("usemtl ")
                        .map(|n| n.trim().to_owned())
                })
                .collect::<Vec<_>>()
        })
        .collect();
    names.sort();
    names.dedup();
    let mut scene = String::from("[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n[materials.dflt]\nreflectance = 0.5\n");
    for n in names.iter().filter(|n| {
        !n.is_empty()
            && n.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    }) {
        scene.push_str(&format!("[materials.{n}]\nreflectance = 0.4\n"));
    }
    scene.push_str("[[mesh]]\nfile = \"m.obj\"\nmaterial = \"dflt\"\n");
    let obj = dir.path().join("m.obj");
    let options = LoadOptions {
        limits: small_limits(),
        local_frame: false,
    };
    fuzz("OBJ", OBJ_CASES, &seeds, |input| {
        std::fs::write(&obj, input).map_err(|e| e.to_string())?;
        match parse_scene_str_with(&scene, Path::new("fuzz.toml"), dir.path(), &options) {
            Ok(loaded) => {
                OBJS_LOADED.fetch_add(1, Ordering::Relaxed);
                if loaded.scene.triangles().iter().all(|t| t.is_finite()) {
                    Ok(())
                } else {
                    Err("a loaded triangle is not finite".into())
                }
            }
            Err(e) => {
                let msg = e.to_string();
                if !msg.contains("m.obj") || !msg.contains("fuzz.toml") {
                    return Err(format!("the error names neither file: {msg}"));
                }
                if let Some(line) = e.obj_line() {
                    check_line(line, input, &msg)?;
                }
                Ok(())
            }
        }
    });
    eprintln!("OBJ: {} cases loaded", OBJS_LOADED.load(Ordering::Relaxed));
}

/// Bad points files.
const BAD_POINTS: &[&str] = &[
    "",
    "x,y,z,nx,ny\n0,0,0,0,0\n",
    "x,y,z,nx,ny,nz\n",
    "x,y,z,nx,ny,nz\n0,0,0,0,0,0\n",
    "x,y,z,nx,ny,nz\n1e309,0,0,0,0,1\n",
    "x,y,z,nx,ny,nz\n0,0,0,1e-200,0,0\n",
    "x,y,z,nx,ny,nz,label\n0,0,0,0,0,1,\"a,b\"\n1,1,1,0,0,1\n0,0\n",
    "# comment\nx , y , z , nx , ny , nz\n 1 , 2 , 3 , 0 , 0 , 1 \n",
    "\u{feff}x,y,z,nx,ny,nz,sky_lux\n0,0,0,0,0,1,3\n",
];

#[test]
fn fuzz_points_csv() {
    let mut seeds: Vec<Seed> = example_seeds("csv", |t| t.to_owned())
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    seeds.extend(literal_seeds("bad points", BAD_POINTS));
    let limits = small_limits();
    fuzz(
        "points CSV",
        POINTS_CASES,
        &seeds,
        |input| match parse_points(input, Path::new("p.csv"), &limits) {
            Ok(file) => {
                POINTS_LOADED.fetch_add(1, Ordering::Relaxed);
                if file.points.len() != file.rows.len() {
                    return Err("points and rows differ in number".into());
                }
                for (p, n) in &file.points {
                    if !p.is_finite() || (n.length() - 1.0).abs() > 1e-12 {
                        return Err(format!("point {p} normal {n}: not finite or not unit"));
                    }
                }
                Ok(())
            }
            Err(e) => {
                let msg = e.to_string();
                if !msg.starts_with("p.csv") {
                    return Err(format!("the error does not name the file: {msg}"));
                }
                if let Some(line) = e.line {
                    check_line(line, input, &msg)?;
                }
                Ok(())
            }
        },
    );
    eprintln!(
        "points CSV: {} cases loaded",
        POINTS_LOADED.load(Ordering::Relaxed)
    );
}

// ----- regression tests: what the fuzzers found ---------------------------

/// Found by `fuzz_scene_toml` (long run, 600 000 cases): a rectangle grid
/// with no rows (its height is used up by the margins) but 10¹⁸ columns
/// passed the points limit (0 points) and then aborted allocating the
/// 10¹⁸ column centres (8 EB). The estimate now counts the cells of each
/// side too.
#[test]
fn a_grid_with_no_rows_but_endless_columns_is_refused() {
    let text = "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n[[grid]]\nname = \"g\"\n\
                origin = [0.0, 0.0]\nsize = [1.0, 0.5]\nheight = 0.0\nspacing = 1e-18\nmargin = 0.25\n";
    let options = LoadOptions {
        limits: small_limits(),
        local_frame: false,
    };
    let e =
        parse_scene_str_with(text, Path::new("fuzz.toml"), Path::new("."), &options).unwrap_err();
    let msg = e.to_string();
    assert_eq!(e.line(), Some(4), "{msg}");
    assert!(
        msg.contains("grid[0]") && msg.contains("SKYBAND_MAX_POINTS"),
        "{msg}"
    );
    assert!(
        msg.contains(", 499999999999999936 points, above the limit of 100000"),
        "{msg}"
    );
}

/// Bad weather files of the kind the EPW tests use.
const BAD_EPW: &[&str] = &[
    "",
    "LOCATION,x\n",
    "LOCATION,Here,,,,,91.0,0,0,0\nDESIGN CONDITIONS,0\n",
    "LOCATION,Here,,,,,40.0,-105.0,-7.0,1600.0\nDESIGN CONDITIONS,0\nTYPICAL/EXTREME PERIODS,0\n\
     GROUND TEMPERATURES,0\nHOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0\nCOMMENTS 1,\nCOMMENTS 2,\n\
     DATA PERIODS,1,1,Data,Friday, 1/ 1,12/31\n1999,1,1,1,60,x,1,2,3\n",
];

#[test]
fn fuzz_epw() {
    let mut seeds = vec![Seed {
        name: "example year".into(),
        bytes: skyband_weather::example_epw().into_bytes(),
    }];
    seeds.extend(literal_seeds("bad EPW", BAD_EPW));
    fuzz("EPW", EPW_CASES, &seeds, |input| {
        let text = String::from_utf8_lossy(input);
        match skyband_weather::Weather::parse(&text, "w.epw") {
            Ok(_) => Ok(()),
            Err(e) => {
                let msg = e.to_string();
                if !msg.starts_with("w.epw") {
                    return Err(format!("the error does not name the file: {msg}"));
                }
                if let skyband_weather::EpwError::Invalid { line, .. } = e {
                    check_line(line, input, &msg)?;
                }
                Ok(())
            }
        }
    });
}
