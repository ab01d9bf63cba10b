//! Outputs never destroy anything: devices, FIFOs, directories, read-only
//! files and the run's own inputs are refused before any work, symbolic
//! links are followed, extensions are checked, `-o -` writes CSV to standard
//! output, and messages name the path given (docs/reliability.md).

use std::fs;
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn skyband(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skyband"))
        .args(args)
        .output()
        .expect("run skyband")
}

/// A temporary folder whose name has no `.tmp` (the temporary output files
/// end in `.tmp`, which messages must not name).
fn tempdir() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("sb-out").tempdir().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A small scene (a wall north of a yard, a 2 × 2 grid, a tiny camera) and a
/// points file, in `dir`.
fn setup(dir: &Path) -> (PathBuf, PathBuf) {
    let scene = dir.join("scene.toml");
    fs::write(
        &scene,
        r#"
[sky]
model = "cie-overcast"
zenith_luminance = 5000.0
[materials.wall]
reflectance = 0.5
[[polygon]]
vertices = [[-5, 3, 0], [5, 3, 0], [5, 3, 4], [-5, 3, 4]]
material = "wall"
[[grid]]
name = "yard"
origin = [-1.0, -1.0]
size = [2.0, 2.0]
height = 0.0
spacing = 1.0
margin = 0.0
[camera]
position = [0.0, -10.0, 2.0]
look_at = [0.0, 0.0, 2.0]
width = 8
height = 6
"#,
    )
    .unwrap();
    let points = dir.join("p.csv");
    fs::write(&points, "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n1,0,0,0,0,1\n").unwrap();
    (scene, points)
}

fn points_to(scene: &Path, points: &Path, out: &str) -> Output {
    skyband(&["points", s(scene), "--points", s(points), "-o", out])
}

/// The refusal is an error naming the path given, before any output.
fn assert_refused(o: &Output, given: &str, why: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains(&format!("refusing to write {given}")), "{e}");
    assert!(e.contains(why), "{e}");
    assert!(!e.contains(".tmp"), "names a temporary file: {e}");
}

/// No temporary file is left in `dir`.
fn assert_no_temp(dir: &Path) {
    for entry in fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "left {name}");
    }
}

#[test]
fn a_fifo_and_a_device_node_are_refused_and_kept() {
    let dir = tempdir();
    let (scene, points) = setup(dir.path());
    let fifo = dir.path().join("fifo.csv");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    // Opening a FIFO for writing would block: the check must not open it.
    let o = points_to(&scene, &points, s(&fifo));
    assert_refused(&o, s(&fifo), "it is a FIFO");
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());

    // A character device made here (as /dev/full is: 1, 7), never a system path.
    let device = dir.path().join("full.csv");
    let made = Command::new("mknod")
        .arg(&device)
        .args(["c", "1", "7"])
        .status()
        .is_ok_and(|s| s.success());
    if made {
        let o = points_to(&scene, &points, s(&device));
        assert_refused(&o, s(&device), "it is a device");
        let t = fs::symlink_metadata(&device).unwrap().file_type();
        assert!(t.is_char_device(), "the device node was replaced");
        // Through a symbolic link too.
        let link = dir.path().join("link-to-full.csv");
        std::os::unix::fs::symlink(&device, &link).unwrap();
        let o = points_to(&scene, &points, s(&link));
        assert_refused(&o, s(&link), "it is a device");
        assert!(fs::symlink_metadata(&device)
            .unwrap()
            .file_type()
            .is_char_device());
    } else {
        eprintln!("mknod not permitted here: the device case ran on the FIFO only");
    }
    assert_no_temp(dir.path());
}

#[test]
fn a_directory_is_refused() {
    let dir = tempdir();
    let (scene, points) = setup(dir.path());
    let sub = dir.path().join("d.csv");
    fs::create_dir(&sub).unwrap();
    assert_refused(
        &points_to(&scene, &points, s(&sub)),
        s(&sub),
        "it is a directory",
    );
    let o = skyband(&["render", s(&scene), "-o", s(&dir.path().join("d.png"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = dir.path().join("img.png");
    fs::create_dir(&img).unwrap();
    let o = skyband(&["render", s(&scene), "-o", s(&img)]);
    assert_refused(&o, s(&img), "it is a directory");
    assert!(img.is_dir());
}

#[test]
fn an_input_is_never_an_output_whatever_its_name() {
    let dir = tempdir();
    let (scene, points) = setup(dir.path());
    let scene_text = fs::read(&scene).unwrap();
    let points_text = fs::read(&points).unwrap();

    // The points file, by its name and by another name for the same file.
    assert_refused(
        &points_to(&scene, &points, s(&points)),
        s(&points),
        "input of this run",
    );
    let sub = dir.path().join("sub");
    fs::create_dir(&sub).unwrap();
    let roundabout = sub.join("../p.csv");
    let o = points_to(&scene, &points, s(&roundabout));
    assert_refused(&o, s(&roundabout), "input of this run");
    let hard = dir.path().join("hard.csv");
    fs::hard_link(&points, &hard).unwrap();
    assert_refused(
        &points_to(&scene, &points, s(&hard)),
        s(&hard),
        "input of this run",
    );
    let soft = dir.path().join("soft.csv");
    std::os::unix::fs::symlink(&points, &soft).unwrap();
    assert_refused(
        &points_to(&scene, &points, s(&soft)),
        s(&soft),
        "input of this run",
    );

    // The scene file, named .csv through a link (the extension is checked first).
    let scene_link = dir.path().join("scene-link.csv");
    std::os::unix::fs::symlink(&scene, &scene_link).unwrap();
    let o = points_to(&scene, &points, s(&scene_link));
    assert_refused(&o, s(&scene_link), "input of this run");
    let o = skyband(&["grid", s(&scene), "-o", s(&scene_link)]);
    assert_refused(&o, s(&scene_link), "input of this run");

    // A mesh file, named .csv through a link.
    let mesh = dir.path().join("geometry.obj");
    fs::write(&mesh, "v 0 5 0\nv 1 5 0\nv 0 5 1\nf 1 2 3\n").unwrap();
    let with_mesh = dir.path().join("mesh.toml");
    fs::write(
        &with_mesh,
        "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n[materials.m]\nreflectance = 0.5\n\
         [[mesh]]\nfile = \"geometry.obj\"\nmaterial = \"m\"\n",
    )
    .unwrap();
    let mesh_text = fs::read(&mesh).unwrap();
    let mesh_link = dir.path().join("geometry.csv");
    std::os::unix::fs::symlink(&mesh, &mesh_link).unwrap();
    let o = points_to(&with_mesh, &points, s(&mesh_link));
    assert_refused(&o, s(&mesh_link), "input of this run");

    // A grid's points file, as the grid command's output.
    let grid_points = dir.path().join("gp.csv");
    fs::write(&grid_points, "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n").unwrap();
    let grid_scene = dir.path().join("gp.toml");
    fs::write(
        &grid_scene,
        "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n[[grid]]\nname = \"g\"\npoints = \"gp.csv\"\n",
    )
    .unwrap();
    let o = skyband(&["grid", s(&grid_scene), "-o", s(&grid_points)]);
    assert_refused(&o, s(&grid_points), "input of this run");

    assert_eq!(fs::read(&scene).unwrap(), scene_text);
    assert_eq!(fs::read(&points).unwrap(), points_text);
    assert_eq!(fs::read(&mesh).unwrap(), mesh_text);
    assert!(fs::symlink_metadata(&soft)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_no_temp(dir.path());
}

#[test]
fn a_read_only_file_stays_read_only_and_unchanged() {
    let dir = tempdir();
    let (scene, points) = setup(dir.path());
    let out = dir.path().join("locked.csv");
    fs::write(&out, "old\n").unwrap();
    fs::set_permissions(&out, fs::Permissions::from_mode(0o444)).unwrap();
    // Refused even as root, who could write it.
    let o = points_to(&scene, &points, s(&out));
    assert_refused(&o, s(&out), "read-only");
    assert_eq!(fs::read(&out).unwrap(), b"old\n");
    assert_eq!(
        fs::metadata(&out).unwrap().permissions().mode() & 0o777,
        0o444
    );
    // The grid's summary beside a writable CSV is checked as well, before any work.
    let csv = dir.path().join("g.csv");
    let json = dir.path().join("g.json");
    fs::write(&json, "{}").unwrap();
    fs::set_permissions(&json, fs::Permissions::from_mode(0o400)).unwrap();
    let o = skyband(&["grid", s(&scene), "-o", s(&csv)]);
    assert_refused(&o, s(&json), "read-only");
    assert!(
        !csv.exists(),
        "the CSV was written although the summary is refused"
    );
}

#[test]
fn a_symbolic_link_is_followed_to_its_file_and_stays_a_link() {
    let dir = tempdir();
    let (scene, points) = setup(dir.path());
    let real_dir = dir.path().join("results");
    fs::create_dir(&real_dir).unwrap();
    let real = real_dir.join("real.csv");
    fs::write(&real, "old\n").unwrap();
    fs::set_permissions(&real, fs::Permissions::from_mode(0o640)).unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let o = points_to(&scene, &points, s(&link));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    let text = fs::read_to_string(&real).unwrap();
    assert!(text.starts_with("x,y,z,nx,ny,nz,sky_lux"), "{text}");
    // The replaced file keeps its permissions.
    assert_eq!(
        fs::metadata(&real).unwrap().permissions().mode() & 0o777,
        0o640
    );
    assert_no_temp(dir.path());
    assert_no_temp(&real_dir);

    // A link to nothing is refused (nothing is created at its target).
    let dangling = dir.path().join("dangling.csv");
    std::os::unix::fs::symlink(dir.path().join("nowhere.csv"), &dangling).unwrap();
    let o = points_to(&scene, &points, s(&dangling));
    assert_refused(
        &o,
        s(&dangling),
        "symbolic link to a file that does not exist",
    );
    assert!(!dir.path().join("nowhere.csv").exists());
}

#[test]
fn every_output_extension_is_checked_before_any_work() {
    let dir = tempdir();
    let (scene, points) = setup(dir.path());
    for bad in ["out.jpg", "out.json", "out", "out.png"] {
        let out = dir.path().join(bad);
        let o = points_to(&scene, &points, s(&out));
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert!(
            e.contains(&format!("{}: expected a CSV file name", out.display())),
            "{e}"
        );
        assert!(!out.exists());
    }
    // The grid's CSV name: `-o x.json` would have had the summary overwrite the CSV.
    let json = dir.path().join("x.json");
    let o = skyband(&["grid", s(&scene), "-o", s(&json)]);
    assert!(
        stderr(&o).contains("expected a CSV file name"),
        "{}",
        stderr(&o)
    );
    assert!(!json.exists());
    // Upper case is a CSV too; the summary and map go beside it under their own names.
    let upper = dir.path().join("G.CSV");
    let o = skyband(&["grid", s(&scene), "-o", s(&upper)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("G.json").is_file());
    assert!(dir.path().join("G.yard.png").is_file());
    // Images: png, hdr, exr.
    let o = skyband(&["render", s(&scene), "-o", s(&dir.path().join("v.tiff"))]);
    assert!(
        stderr(&o).contains("unknown image format"),
        "{}",
        stderr(&o)
    );
    let o = skyband(&["sky", s(&scene), "-o", "-"]);
    assert!(
        stderr(&o).contains("written to a file only"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn dash_writes_the_csv_to_standard_output() {
    let dir = tempdir();
    let (scene, points) = setup(dir.path());
    let file = dir.path().join("f.csv");
    let o = points_to(&scene, &points, s(&file));
    assert!(o.status.success(), "{}", stderr(&o));
    let o = points_to(&scene, &points, "-");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, fs::read(&file).unwrap());
    assert!(!dir.path().join("-").exists());

    let gfile = dir.path().join("g.csv");
    let o = skyband(&["grid", s(&scene), "-o", s(&gfile), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
    let o = skyband(&["grid", s(&scene), "-o", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, fs::read(&gfile).unwrap());
    assert!(
        stderr(&o).contains("summary and colour maps are not written"),
        "{}",
        stderr(&o)
    );
    let after: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(before.len(), after.len(), "-o - wrote a file");
}

#[test]
fn colliding_map_names_and_long_names_are_refused_before_work() {
    let dir = tempdir();
    let scene = dir.path().join("two.toml");
    let grid = |name: &str| {
        format!("[[grid]]\nname = {name:?}\norigin = [0.0, 0.0]\nsize = [1.0, 1.0]\nheight = 0.0\nmargin = 0.0\n")
    };
    fs::write(
        &scene,
        format!(
            "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n{}{}",
            grid("a b"),
            grid("a_b")
        ),
    )
    .unwrap();
    let out = dir.path().join("o.csv");
    let o = skyband(&["grid", s(&scene), "-o", s(&out)]);
    let e = stderr(&o);
    assert!(e.contains("would both be drawn to"), "{e}");
    assert!(!out.exists());
    let o = skyband(&["grid", s(&scene), "-o", s(&out), "--no-maps"]);
    assert!(o.status.success(), "{}", stderr(&o));

    // A grid name too long for a file name fails before the calculation.
    let long = dir.path().join("long.toml");
    fs::write(
        &long,
        format!(
            "[sky]\nmodel = \"uniform\"\nzenith_luminance = 100.0\n{}",
            grid(&"n".repeat(300))
        ),
    )
    .unwrap();
    let out = dir.path().join("l.csv");
    let o = skyband(&["grid", s(&long), "-o", s(&out)]);
    let e = stderr(&o);
    assert!(e.contains("the file name is"), "{e}");
    assert!(e.len() < 1000, "{} bytes", e.len());
    assert!(!out.exists());
}

#[test]
fn user_strings_in_messages_are_cut_to_a_sane_length() {
    let dir = tempdir();
    let (_, points) = setup(dir.path());
    let key = "k".repeat(1 << 20);
    let scene = dir.path().join("big-key.toml");
    fs::write(&scene, format!("[sky]\nmodel = \"uniform\"\n{key} = 1\n")).unwrap();
    let o = points_to(&scene, &points, s(&dir.path().join("o.csv")));
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(e.len() < 2000, "a 1 MB key made a {} byte message", e.len());
    assert!(e.contains("big-key.toml:3"), "{e}");
    assert!(e.contains('…'), "{e}");
    // A long cell of a points file.
    let cell = "9".repeat(100_000) + "x";
    let pts = dir.path().join("cell.csv");
    fs::write(&pts, format!("x,y,z,nx,ny,nz\n{cell},0,0,0,0,1\n")).unwrap();
    let (scene, _) = setup(dir.path());
    let o = points_to(&scene, &pts, s(&dir.path().join("o.csv")));
    let e = stderr(&o);
    assert!(e.contains("cell.csv:2"), "{e}");
    assert!(e.len() < 1000, "{} bytes", e.len());
}
