//! Numerical robustness of `skyband points`: daylight depends on the
//! geometry, not on where it stands or on the unit it is drawn in. The
//! example room (interreflection on) moved to UTM-like coordinates (10⁶ m),
//! scaled by powers of two down to a model and up to a hall, and given a
//! glazing quad in the plane of a wall must give the same results to 1e-6
//! relative (results are printed to 16 digits, and the kernel's adaptive
//! quadrature stops at 1e-5 of the illuminance scale, so any larger change
//! is the geometry being read differently). Scalings that round the
//! coordinates are a different scene in the last bit and are held to a
//! tenth of the kernel's tolerance (docs/reliability.md).

use std::fs;
use std::path::Path;
use std::process::Command;

/// Relative agreement required.
const RELATIVE: f64 = 1e-6;
/// Absolute floor of the comparison, lux (a value that is 0 in one run may
/// be 1e-12 in the other).
const FLOOR_LUX: f64 = 1e-9;

fn repo() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The example room's scene with its mesh placed by `mesh_keys`.
fn room_scene(dir: &Path, name: &str, mesh_keys: &str, extra: &str) -> String {
    let obj = repo().join("examples/room/room.obj");
    let text = format!(
        "[sky]\nmodel = \"cie-overcast\"\nzenith_luminance = 8000.0\n[ground]\nreflectance = 0.2\n\
         [materials.floor]\nreflectance = 0.3\n[materials.ceiling]\nreflectance = 0.8\n\
         [materials.wall]\nreflectance = 0.6\n[materials.window]\nkind = \"opening\"\n\
         [materials.pane]\nkind = \"glass\"\ntransmittance = 0.8\n\
         [settings]\ninterreflection = true\n\
         [[mesh]]\nfile = {:?}\n{mesh_keys}\n{extra}",
        obj.display().to_string()
    );
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// Points on the floor, a desk plane and the walls of the 4 × 4 × 3 m room.
const POINTS: [([f64; 3], [f64; 3]); 8] = [
    ([2.0, 0.25, 0.0], [0.0, 0.0, 1.0]),
    ([2.0, 1.0, 0.85], [0.0, 0.0, 1.0]),
    ([1.0, 2.5, 0.85], [0.0, 0.0, 1.0]),
    ([3.5, 3.5, 0.85], [0.0, 0.0, 1.0]),
    ([2.0, 3.99, 1.5], [0.0, -1.0, 0.0]),
    ([0.01, 2.0, 1.5], [1.0, 0.0, 0.0]),
    ([2.0, 2.0, 2.99], [0.0, 0.0, -1.0]),
    ([3.0, 0.01, 0.5], [0.0, 1.0, 0.0]),
];

/// The results of the room as drawn, at the origin.
fn room_at_origin(dir: &Path) -> Vec<Vec<f64>> {
    run(
        dir,
        &room_scene(dir, "origin.toml", "", ""),
        "origin",
        |p| p,
    )
}

/// Runs `skyband points` on `scene` at the points mapped by `place`.
fn run(dir: &Path, scene: &str, tag: &str, place: impl Fn([f64; 3]) -> [f64; 3]) -> Vec<Vec<f64>> {
    run_rows(dir, scene, tag, |p, n| (place(p), n))
        .into_iter()
        .map(|r| r[6..].to_vec())
        .collect()
}

/// Runs `skyband points` on `scene` at the points and normals mapped by
/// `place`; the output rows whole (the points as given, then the results).
fn run_rows(
    dir: &Path,
    scene: &str,
    tag: &str,
    place: impl Fn([f64; 3], [f64; 3]) -> ([f64; 3], [f64; 3]),
) -> Vec<Vec<f64>> {
    let mut csv = String::from("x,y,z,nx,ny,nz\n");
    for (p, n) in POINTS {
        let (q, m) = place(p, n);
        csv.push_str(&format!(
            "{},{},{},{},{},{}\n",
            q[0], q[1], q[2], m[0], m[1], m[2]
        ));
    }
    let pts = dir.join(format!("{tag}.csv"));
    fs::write(&pts, csv).unwrap();
    let out = dir.join(format!("{tag}-out.csv"));
    let o = Command::new(env!("CARGO_BIN_EXE_skyband"))
        .args([
            "points",
            scene,
            "--points",
            pts.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    fs::read_to_string(&out)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// Every result column agrees to `relative`; returns the largest
/// relative difference.
fn assert_same(a: &[Vec<f64>], b: &[Vec<f64>], what: &str, relative: f64) -> f64 {
    let mut worst: f64 = 0.0;
    let mut bad = Vec::new();
    for (i, (ra, rb)) in a.iter().zip(b).enumerate() {
        for (j, (&x, &y)) in ra.iter().zip(rb).enumerate() {
            let d = (x - y).abs();
            let scale = x.abs().max(y.abs());
            if d > relative * scale + FLOOR_LUX {
                bad.push(format!(
                    "point {i} column {j}: {x} vs {y} (relative {:.2e})",
                    d / scale
                ));
            }
            if scale > 0.0 {
                worst = worst.max(d / scale);
            }
        }
    }
    eprintln!("{what}: largest relative difference {worst:.2e}");
    assert!(bad.is_empty(), "{what}:\n{}", bad.join("\n"));
    worst
}

#[test]
fn a_room_a_million_metres_from_the_origin_gives_the_same_results() {
    let dir = tempfile::tempdir().unwrap();
    let near = room_at_origin(dir.path());
    assert!(near[0][5] > 1.0, "the floor by the window sees the sky");
    // UTM-like: 500 km east, 5 000 km north; and 1e6 m west and north.
    // (Not up: the ground is z = 0, so a room moved up is a room in the
    // air, which sees other ground.)
    for (tag, t) in [("utm", [5e5, 5e6, 0.0]), ("far", [-1e6, 1e6, 0.0])] {
        let keys = format!("translate = [{}, {}, {}]", t[0], t[1], t[2]);
        let scene = room_scene(dir.path(), &format!("{tag}.toml"), &keys, "");
        let far = run(dir.path(), &scene, tag, |p| {
            [p[0] + t[0], p[1] + t[1], p[2] + t[2]]
        });
        assert_same(&near, &far, tag, RELATIVE);
    }
}

#[test]
fn a_model_and_a_hall_of_the_same_shape_give_the_same_daylight_factors() {
    let dir = tempfile::tempdir().unwrap();
    let near = room_at_origin(dir.path());
    // Powers of two, so that the scaled coordinates are exact: the same
    // shape, not a rounded copy of it. Illuminances do not depend on the
    // size (only angles matter).
    for (tag, k) in [("model", 0.0078125), ("hall", 1024.0)] {
        let scaled = run_scaled(dir.path(), tag, k);
        assert_same(&near, &scaled, tag, RELATIVE);
    }
}

/// The unobstructed horizontal illuminance of the test sky (CIE overcast,
/// zenith 8000 cd/m²: 7π/9 × 8000 lux), the scale the kernel's refinement
/// tolerance is a fraction of.
const SKY_LUX: f64 = 7.0 * std::f64::consts::PI / 9.0 * 8000.0;
/// A rounded copy agrees to this fraction of [`SKY_LUX`] (1e-4 percentage
/// points of daylight factor): a tenth of the kernel's refinement tolerance
/// (`skyband::bands::REFINE_TOLERANCE`, 1e-5 of the scale). A change of the
/// geometry at the rounding level may flip a bisection decision of the
/// adaptive quadrature, which moves a result by less than the tolerance;
/// no smaller bound holds for an adaptive method.
const ROUNDED_OF_SKY: f64 = 1e-6;

#[test]
fn a_rounded_copy_differs_by_far_less_than_the_kernels_tolerance() {
    // Scale factors that are not powers of two round every coordinate: the
    // room drawn in millimetres or in inches, a 400 km "room", and the room
    // stretched by 1e-12 (one part in 10¹², a few units in the last place).
    let dir = tempfile::tempdir().unwrap();
    let near = room_at_origin(dir.path());
    for (tag, k) in [
        ("millimetres", 1000.0),
        ("inches", 0.0254),
        ("huge", 1e5),
        ("stretched", 1.0 + 1e-12),
    ] {
        let scaled = run_scaled(dir.path(), tag, k);
        let mut worst: f64 = 0.0;
        for (ra, rb) in near.iter().zip(&scaled) {
            for (j, (&x, &y)) in ra.iter().zip(rb).enumerate() {
                // Column 5 is the daylight factor, per cent of SKY_LUX.
                let to_lux = if j == 5 { SKY_LUX / 100.0 } else { 1.0 };
                worst = worst.max((x - y).abs() * to_lux / SKY_LUX);
            }
        }
        eprintln!("{tag}: largest difference {worst:.2e} of the sky's illuminance");
        assert!(worst <= ROUNDED_OF_SKY, "{tag}: {worst:.2e}");
    }
}

/// The room scaled by `k` about the origin, at the points scaled alike.
fn run_scaled(dir: &Path, tag: &str, k: f64) -> Vec<Vec<f64>> {
    let keys = format!("scale = {k}");
    let scene = room_scene(dir, &format!("{tag}.toml"), &keys, "");
    run(dir, &scene, tag, |p| [p[0] * k, p[1] * k, p[2] * k])
}

/// Two walls of a corner, with a glazing quad at `offset_m` in front of
/// (positive: inside) the south wall, or none. The kernel alone (no
/// interreflection): these tests are of how it reads the geometry.
fn corner_scene(dir: &Path, tag: &str, glass_offset_m: Option<f64>) -> String {
    let mut text = String::from(
        "[sky]\nmodel = \"cie-overcast\"\nzenith_luminance = 8000.0\n\
         [settings]\ninterreflection = false\n\
         [materials.wall]\nreflectance = 0.6\n\
         [materials.pane]\nkind = \"glass\"\ntransmittance = 0.8\n\
         [[polygon]]\nvertices = [[0, 0, 0], [4, 0, 0], [4, 0, 3], [0, 0, 3]]\nmaterial = \"wall\"\n\
         [[polygon]]\nvertices = [[0, 4, 0], [0, 0, 0], [0, 0, 3], [0, 4, 3]]\nmaterial = \"wall\"\n",
    );
    if let Some(y) = glass_offset_m {
        text.push_str(&format!(
            "[[polygon]]\nvertices = [[1, {y}, 1], [3, {y}, 1], [3, {y}, 2], [1, {y}, 2]]\nmaterial = \"pane\"\n"
        ));
    }
    let p = dir.join(format!("{tag}.toml"));
    fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn glazing_in_the_plane_of_an_opaque_wall_does_not_flicker() {
    // Coincident surfaces (z-fighting): a pane drawn over a wall without a
    // hole. The wall is opaque whichever is met first, so the pane in the
    // wall's plane, or a hair (1e-7 m) or a millimetre either side of it,
    // must give exactly what the wall alone gives.
    let dir = tempfile::tempdir().unwrap();
    let wall = run(
        dir.path(),
        &corner_scene(dir.path(), "wall", None),
        "wall",
        |p| p,
    );
    for (i, offset) in [0.0, 1e-7, -1e-7, 1e-3, -1e-3].into_iter().enumerate() {
        let tag = format!("pane{i}");
        let with_pane = run(
            dir.path(),
            &corner_scene(dir.path(), &tag, Some(offset)),
            &tag,
            |p| p,
        );
        assert_eq!(with_pane, wall, "pane at {offset} m");
    }
}

/// The example room without interreflection, its window glazed by a pane
/// at `y_m` spanning `margin_m` beyond the opening on every side.
fn glazed_room(dir: &Path, tag: &str, y_m: f64, margin_m: f64) -> String {
    let (x0, x1, z0, z1) = (
        1.0 - margin_m,
        3.0 + margin_m,
        1.0 - margin_m,
        2.0 + margin_m,
    );
    let pane = format!(
        "[[polygon]]\nvertices = [[{x0}, {y_m}, {z0}], [{x1}, {y_m}, {z0}], [{x1}, {y_m}, {z1}], [{x0}, {y_m}, {z1}]]\nmaterial = \"pane\"\n"
    );
    let path = room_scene(dir, &format!("{tag}.toml"), "", &pane);
    let text = fs::read_to_string(&path)
        .unwrap()
        .replace("interreflection = true", "interreflection = false");
    fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_pane_set_off_its_opening_lets_light_through_the_gap_only() {
    // A pane in the opening's plane filters every ray through the opening.
    // One 1 cm outside that overlaps the opening by 1 m on every side still
    // meets every such ray, once and at the same angle, so it must give the
    // same results; one of the opening's own size leaves a 1 cm gap at its
    // rim, through which rays at grazing angles pass unfiltered, so every
    // point that sees the window gets more.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let flush = run(d, &glazed_room(d, "flush", 0.0, 0.0), "flush", |p| p);
    let covering = run(
        d,
        &glazed_room(d, "covering", -0.01, 1.0),
        "covering",
        |p| p,
    );
    assert_same(&flush, &covering, "covering pane 1 cm out", RELATIVE);
    let exact = run(d, &glazed_room(d, "gap", -0.01, 0.0), "gap", |p| p);
    for (i, (f, g)) in flush.iter().zip(&exact).enumerate() {
        // Column 0 is sky_lux; the point on the window wall sees no sky.
        if f[0] > 0.0 {
            assert!(g[0] > f[0], "point {i}: {} not above {}", g[0], f[0]);
        }
    }
}

#[test]
fn needle_and_sliver_triangles_change_nothing_they_cannot_block() {
    // Near-degenerate triangles (kept by the engine: their area is above
    // its zero-area cut, 1e-12 of the squared edge) of 1e-9 m² block a
    // share of the sky far below 1e-6; results must not jump.
    let dir = tempfile::tempdir().unwrap();
    let plain = run(
        dir.path(),
        &corner_scene(dir.path(), "plain", None),
        "plain",
        |p| p,
    );
    let path = corner_scene(dir.path(), "slivers", None);
    let mut text = fs::read_to_string(&path).unwrap();
    for (a, b, c) in [
        // A 2 m needle 1e-9 m wide over the desk, one along the wall's top
        // edge, one standing in the air.
        ("[1, 1, 2]", "[3, 1, 2]", "[2, 1.000000001, 2]"),
        ("[0, 0, 3]", "[4, 0, 3]", "[2, 0.000000001, 3]"),
        ("[2, 2, 1]", "[2, 2, 2.5]", "[2.000000001, 2, 1.8]"),
    ] {
        text.push_str(&format!(
            "[[polygon]]\nvertices = [{a}, {b}, {c}]\nmaterial = \"wall\"\n"
        ));
    }
    fs::write(&path, text).unwrap();
    let slivers = run(dir.path(), &path, "slivers", |p| p);
    assert_same(&plain, &slivers, "slivers", RELATIVE);
}

/// Inputs that would overflow are refused with the file, line and key, and
/// nothing is written; a normal of any finite magnitude is a direction
/// like any other (a normal of 1e155 has a square that overflows).
#[test]
fn overflowing_inputs_are_errors_and_huge_normals_are_directions() {
    let dir = tempfile::tempdir().unwrap();
    let scene = room_scene(dir.path(), "room.toml", "", "");
    let big = fs::read_to_string(&scene)
        .unwrap()
        .replace("zenith_luminance = 8000.0", "zenith_luminance = 1e308");
    let big_path = dir.path().join("big.toml");
    fs::write(&big_path, big).unwrap();
    let points = dir.path().join("p.csv");
    fs::write(
        &points,
        "x,y,z,nx,ny,nz\n2,1,0.85,0,0,1e155\n2,1,0.85,0,0,1\n",
    )
    .unwrap();
    let out = dir.path().join("out.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_skyband"))
        .args(["points", big_path.to_str().unwrap(), "--points"])
        .arg(&points)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains("big.toml:3") && err.contains("zenith_luminance"),
        "{err}"
    );
    assert!(!out.exists());
    let o = Command::new(env!("CARGO_BIN_EXE_skyband"))
        .args(["points", &scene, "--points"])
        .arg(&points)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = fs::read_to_string(&out).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows[0][6..], rows[1][6..], "{text}");
    assert!(rows[0][6].parse::<f64>().unwrap().is_finite());
}

/// A Y-up frame (Blender's OBJ export) with north along −Z: (x, y, z) → (x, z, −y) of
/// skyband's, which turns no coordinate's bits.
fn y_up(p: [f64; 3]) -> [f64; 3] {
    [p[0], p[2], -p[1]]
}

#[test]
fn a_y_up_copy_of_the_room_far_out_gives_the_same_results() {
    let dir = tempfile::tempdir().unwrap();
    let near = room_at_origin(dir.path());
    let obj = fs::read_to_string(repo().join("examples/room/room.obj")).unwrap();
    let turned: String = obj
        .lines()
        .map(|l| match l.strip_prefix("v ") {
            Some(v) => {
                let c: Vec<f64> = v.split_whitespace().map(|x| x.parse().unwrap()).collect();
                let q = y_up([c[0], c[1], c[2]]);
                format!("v {} {} {}\n", q[0], q[1], q[2])
            }
            None => format!("{l}\n"),
        })
        .collect();
    let obj_path = dir.path().join("room_y_up.obj");
    fs::write(&obj_path, turned).unwrap();
    // 500 km east and 5 000 km north, in the file's frame.
    let shift = [5e5, 0.0, -5e6];
    let text = fs::read_to_string(room_scene(dir.path(), "tmp.toml", "", ""))
        .unwrap()
        .replace(
            &format!(
                "{:?}",
                repo().join("examples/room/room.obj").display().to_string()
            ),
            &format!("{:?}", obj_path.display().to_string()),
        );
    let text = format!(
        "{text}translate = [{}, {}, {}]\n[orientation]\nup = [0, 1, 0]\nnorth = [0, 0, -1]\n",
        shift[0], shift[1], shift[2]
    );
    let scene = dir.path().join("y_up.toml");
    fs::write(&scene, text).unwrap();
    // The points file's normals are turned as well as its points.
    let rows = run_rows(dir.path(), scene.to_str().unwrap(), "y_up", |p, n| {
        let q = y_up(p);
        ([q[0] + shift[0], q[1] + shift[1], q[2] + shift[2]], y_up(n))
    });
    // The points are written back as given, in the file's frame.
    assert_eq!(rows[0][..3], [2.0 + shift[0], 0.0, -0.25 + shift[2]]);
    let values: Vec<Vec<f64>> = rows.iter().map(|r| r[6..].to_vec()).collect();
    assert_same(&near, &values, "y up, far out", RELATIVE);
}
