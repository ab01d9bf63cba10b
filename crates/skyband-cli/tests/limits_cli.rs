//! Bounded resources: sizes a scene asks for are refused before they are
//! allocated, with the size, the limit and the variable that raises it;
//! input files are read within a size limit; `--threads` is capped. Each
//! case must fail fast (seconds, not the minutes or the abort it took).

use std::fs;
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// Far more than any of these refusals takes, far less than the work refused.
const FAST: Duration = Duration::from_secs(30);

fn skyband_env(args: &[&str], env: &[(&str, &str)]) -> (Output, Duration) {
    let start = Instant::now();
    let mut c = Command::new(env!("CARGO_BIN_EXE_skyband"));
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    let o = c.output().expect("run skyband");
    (o, start.elapsed())
}

fn skyband(args: &[&str]) -> (Output, Duration) {
    skyband_env(args, &[])
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const SKY: &str = "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n";

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// Fails fast with exit 1, naming `what` and the variable.
fn assert_refused(r: &(Output, Duration), what: &[&str]) {
    let (o, t) = r;
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(*t < FAST, "took {t:?}: {e}");
    for w in what {
        assert!(e.contains(w), "no {w:?} in: {e}");
    }
}

#[test]
fn a_huge_camera_is_refused_at_load_not_aborted() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "cam.toml",
        &format!("{SKY}[camera]\nposition = [0.0, -5.0, 1.0]\nlook_at = [0.0, 0.0, 1.0]\nwidth = 65535\nheight = 65535\n"),
    );
    let out = dir.path().join("v.png");
    let r = skyband(&["render", &scene, "-o", out.to_str().unwrap()]);
    assert_refused(
        &r,
        &[
            "cam.toml:7: camera.width",
            "4294836225 pixels",
            "limit of 33177600",
            "SKYBAND_MAX_PIXELS",
        ],
    );
    assert!(!out.exists());
    // So are command-line sizes.
    let small = write(
        dir.path(),
        "small.toml",
        &format!("{SKY}[camera]\nposition = [0.0, -5.0, 1.0]\nlook_at = [0.0, 0.0, 1.0]\nwidth = 4\nheight = 3\n"),
    );
    let r = skyband(&[
        "render",
        &small,
        "-o",
        out.to_str().unwrap(),
        "--width",
        "65535",
        "--height",
        "65535",
    ]);
    assert_refused(&r, &["--width × --height", "SKYBAND_MAX_PIXELS"]);
    let r = skyband(&[
        "sky",
        &small,
        "-o",
        out.to_str().unwrap(),
        "--size",
        "16384",
    ]);
    assert_refused(&r, &["--size", "268435456 pixels", "SKYBAND_MAX_PIXELS"]);
    // Raising the limit lets a size through that the default refuses.
    let r = skyband_env(
        &[
            "render",
            &small,
            "-o",
            out.to_str().unwrap(),
            "--width",
            "9000",
            "--height",
            "4000",
        ],
        &[("SKYBAND_MAX_PIXELS", "1000")],
    );
    assert_refused(&r, &["limit of 1000"]);
    let r = skyband_env(
        &["sky", &small, "-o", out.to_str().unwrap(), "--size", "40"],
        &[("SKYBAND_MAX_PIXELS", "1_600")],
    );
    assert!(r.0.status.success(), "{}", stderr(&r.0));
}

#[test]
fn grids_that_would_have_billions_of_points_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let grid = |size: &str, spacing: &str| {
        format!("{SKY}[[grid]]\nname = \"g\"\norigin = [0.0, 0.0]\nsize = {size}\nheight = 0.0\nspacing = {spacing}\nmargin = 0.0\n")
    };
    let out = dir.path().join("g.csv");
    for (size, spacing, points) in [
        ("[1.0, 1.0]", "1e-9", "1000000000000000000 points"),
        ("[1.0, 1.0]", "1e-5", "10000000000 points"),
        ("[1e9, 1e9]", "0.5", "4000000000000000000 points"),
    ] {
        let scene = write(dir.path(), "g.toml", &grid(size, spacing));
        let r = skyband(&["grid", &scene, "-o", out.to_str().unwrap()]);
        assert_refused(
            &r,
            &[
                "g.toml:4: grid[0]",
                points,
                "limit of 10000000",
                "SKYBAND_MAX_POINTS",
            ],
        );
        assert!(!out.exists());
    }
    // The limit counts the points of all grids.
    let two = format!(
        "{}[[grid]]\nname = \"h\"\norigin = [0.0, 0.0]\nsize = [3.0, 2.0]\nheight = 0.0\nspacing = 1.0\nmargin = 0.0\n",
        grid("[2.0, 2.0]", "1.0")
    );
    let scene = write(dir.path(), "two.toml", &two);
    let r = skyband_env(
        &["grid", &scene, "-o", out.to_str().unwrap()],
        &[("SKYBAND_MAX_POINTS", "9")],
    );
    assert_refused(
        &r,
        &["grid[1]", "with grid \"h\"", "10 points", "limit of 9"],
    );
    let r = skyband_env(
        &["grid", &scene, "-o", out.to_str().unwrap()],
        &[("SKYBAND_MAX_POINTS", "10")],
    );
    assert!(r.0.status.success(), "{}", stderr(&r.0));
}

#[test]
fn dev_zero_as_scene_mesh_or_points_fails_fast() {
    let dir = tempfile::tempdir().unwrap();
    let pts = write(dir.path(), "p.csv", "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n");
    let scene = write(dir.path(), "s.toml", SKY);
    let out = dir.path().join("o.csv");
    let out = out.to_str().unwrap();
    let r = skyband(&["points", "/dev/zero", "--points", &pts, "-o", out]);
    assert_refused(
        &r,
        &[
            "/dev/zero: cannot read scene file",
            "limit of 268435456",
            "SKYBAND_MAX_INPUT_BYTES",
        ],
    );
    let r = skyband(&["points", &scene, "--points", "/dev/zero", "-o", out]);
    assert_refused(
        &r,
        &[
            "/dev/zero: cannot read points file",
            "SKYBAND_MAX_INPUT_BYTES",
        ],
    );
    // A mesh file is chosen by its extension: /dev/zero behind an .obj name.
    let zero = dir.path().join("zero.obj");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let mesh = write(
        dir.path(),
        "m.toml",
        &format!("{SKY}[materials.m]\nreflectance = 0.5\n[[mesh]]\nfile = \"zero.obj\"\nmaterial = \"m\"\n"),
    );
    let r = skyband(&["points", &mesh, "--points", &pts, "-o", out]);
    assert_refused(
        &r,
        &[
            "m.toml:7: mesh[0].file",
            "cannot read OBJ file",
            "zero.obj",
            "SKYBAND_MAX_INPUT_BYTES",
        ],
    );
    // A regular file over the limit is refused by its size, before reading.
    let r = skyband_env(
        &["points", &scene, "--points", &pts, "-o", out],
        &[("SKYBAND_MAX_INPUT_BYTES", "10")],
    );
    assert_refused(&r, &["the file has", "bytes, above the limit of 10"]);
    assert!(!Path::new(out).exists());
}

#[test]
fn triangles_and_patches_are_counted_before_they_are_built() {
    let dir = tempfile::tempdir().unwrap();
    let pts = write(dir.path(), "p.csv", "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n");
    let out = dir.path().join("o.csv");
    let out = out.to_str().unwrap();
    // An OBJ face of 1000 vertices is 998 triangles.
    let mut obj = String::new();
    for i in 0..1000 {
        let a = i as f64 * std::f64::consts::TAU / 1000.0;
        obj.push_str(&format!("v {} {} 3\n", a.cos(), a.sin()));
    }
    obj.push('f');
    for i in 1..=1000 {
        obj.push_str(&format!(" {i}"));
    }
    obj.push('\n');
    write(dir.path(), "disc.obj", &obj);
    let scene = write(
        dir.path(),
        "m.toml",
        // Without interreflection: the count is what is tested, not the
        // solve of 998 slivers meeting at one vertex (minutes).
        &format!("{SKY}[materials.m]\nreflectance = 0.5\n[[mesh]]\nfile = \"disc.obj\"\nmaterial = \"m\"\n[settings]\ninterreflection = false\n"),
    );
    let r = skyband_env(
        &["points", &scene, "--points", &pts, "-o", out],
        &[("SKYBAND_MAX_TRIANGLES", "500")],
    );
    assert_refused(
        &r,
        &[
            "mesh[0].file",
            "998 triangles",
            "limit of 500",
            "SKYBAND_MAX_TRIANGLES",
        ],
    );
    let r = skyband_env(
        &["points", &scene, "--points", &pts, "-o", out],
        &[("SKYBAND_MAX_TRIANGLES", "998")],
    );
    assert!(r.0.status.success(), "{}", stderr(&r.0));
    // Boxes are 12 triangles each.
    let boxes = format!(
        "{SKY}[materials.m]\nreflectance = 0.5\n[[box]]\nmin = [0.0, 0.0, 1.0]\nmax = [1.0, 1.0, 2.0]\nmaterial = \"m\"\n[[box]]\nmin = [2.0, 0.0, 1.0]\nmax = [3.0, 1.0, 2.0]\nmaterial = \"m\"\n"
    );
    let scene = write(dir.path(), "b.toml", &boxes);
    let r = skyband_env(
        &["points", &scene, "--points", &pts, "-o", out],
        &[("SKYBAND_MAX_TRIANGLES", "20")],
    );
    assert_refused(&r, &["b.toml:6: box[0]", "24 triangles", "limit of 20"]);
    // A patch size far below the scene's size: 64² base cells (the most per
    // element side) on each of the floor's two triangles.
    let tiny_patches = format!(
        "{SKY}[materials.m]\nreflectance = 0.5\n[[polygon]]\nvertices = [[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0]]\nmaterial = \"m\"\n\
         [settings]\ninterreflection = true\npatch_size = 1e-4\n"
    );
    let scene = write(dir.path(), "p.toml", &tiny_patches);
    let r = skyband_env(
        &["points", &scene, "--points", &pts, "-o", out],
        &[("SKYBAND_MAX_PATCHES", "1000")],
    );
    assert_refused(
        &r,
        &[
            "p.toml:11: settings.patch_size",
            "8192 interreflection base cells",
            "limit of 1000",
            "SKYBAND_MAX_PATCHES",
        ],
    );
}

#[test]
fn too_many_threads_fail_at_once_and_bad_limits_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let pts = write(dir.path(), "p.csv", "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n");
    let scene = write(dir.path(), "s.toml", SKY);
    let out = dir.path().join("o.csv");
    let out = out.to_str().unwrap();
    let (o, t) = skyband(&[
        "--threads",
        "100000",
        "points",
        &scene,
        "--points",
        &pts,
        "-o",
        out,
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--threads must be 1..=1024, got 100000"),
        "{}",
        stderr(&o)
    );
    assert!(t < Duration::from_secs(2), "took {t:?}");
    let (o, _) = skyband(&[
        "--threads",
        "1024",
        "points",
        &scene,
        "--points",
        &pts,
        "-o",
        out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (o, _) = skyband_env(
        &["points", &scene, "--points", &pts, "-o", out],
        &[("SKYBAND_MAX_POINTS", "lots")],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("SKYBAND_MAX_POINTS=\"lots\" is not a whole number"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_failed_run_leaves_the_previous_output_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let pts = write(
        dir.path(),
        "p.csv",
        "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n0,1,0,0,0,1\n",
    );
    let scene = write(dir.path(), "s.toml", SKY);
    let out = dir.path().join("o.csv");
    fs::write(&out, "previous\n").unwrap();
    let r = skyband_env(
        &[
            "points",
            &scene,
            "--points",
            &pts,
            "-o",
            out.to_str().unwrap(),
        ],
        &[("SKYBAND_MAX_POINTS", "1")],
    );
    assert_refused(&r, &["p.csv:3", "more than 1 points", "SKYBAND_MAX_POINTS"]);
    assert_eq!(fs::read(&out).unwrap(), b"previous\n");
}
