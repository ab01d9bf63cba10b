//! Scene files that load: the schema, OBJ import with and without an MTL
//! library, transforms, inline geometry, warnings.

mod common;

use common::*;
use skyband::geometry::MaterialKind;
use skyband_scene::{parse_scene_str, CameraSpec, Projection};

#[test]
fn open_ground_scene_is_valid() {
    let loaded = load_ok(SKY, &[]);
    assert!(loaded.scene.triangles().is_empty());
    assert!(loaded.camera.is_none());
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    assert_eq!(loaded.scene.ground_reflectance(), 0.2);
    assert!((loaded.daylight.sky().zenith_luminance_cd_m2() - 1000.0).abs() < 1e-9);
    assert!(
        loaded.sky_description.contains("uniform"),
        "{}",
        loaded.sky_description
    );
    assert_eq!(loaded.source.file_name().unwrap(), "room.toml");
    // The engine scene works: unobstructed horizontal illuminance is πLz.
    let e = loaded
        .evaluator(None)
        .illuminance(glam::DVec3::ZERO, glam::DVec3::Z);
    assert!(
        (e.sky_lux - std::f64::consts::PI * 1000.0).abs() < 1e-6,
        "{e:?}"
    );
}

#[test]
fn a_closed_box_gets_no_sky_light() {
    let text = format!(
        "{SKY}[materials.wall]\nreflectance = 0.5\n\
         [[box]]\nmin = [-1, -1, -1]\nmax = [1, 1, 2]\nmaterial = \"wall\"\n"
    );
    let loaded = load_ok(&text, &[]);
    let e = loaded
        .evaluator(None)
        .illuminance(glam::DVec3::ZERO, glam::DVec3::Z);
    assert!(e.sky_lux.abs() < 1e-9, "{e:?}");
}

#[test]
fn the_defaults_are_interreflection_and_the_lit_ground() {
    let loaded = load_ok(SKY, &[]);
    assert!(loaded.settings.interreflection);
    assert_eq!(loaded.settings.ground, skyband::GroundModel::Lit);
    let text = format!("{SKY}[ground]\nmodel = \"uniform\"\n[settings]\ninterreflection = false\n");
    let loaded = load_ok(&text, &[]);
    assert!(!loaded.settings.interreflection);
    assert_eq!(loaded.settings.ground, skyband::GroundModel::Uniform);
}

#[test]
fn a_scene_below_the_ground_plane_is_warned_of() {
    let text = format!(
        "{SKY}[materials.wall]\nreflectance = 0.5\n\
         [[box]]\nmin = [0, 0, -1]\nmax = [2, 2, 3]\nmaterial = \"wall\"\n"
    );
    let loaded = load_ok(&text, &[]);
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert_mentions(
        &loaded.warnings[0],
        &["room.toml", "below the ground plane", "z = -1"],
    );
    // Standing on the ground, or with the uniform ground, nothing to say.
    let on = text.replace("[0, 0, -1]", "[0, 0, 0]");
    assert!(load_ok(&on, &[]).warnings.is_empty());
    let uniform = format!("{text}[ground]\nmodel = \"uniform\"\n");
    assert!(load_ok(&uniform, &[]).warnings.is_empty());
}

#[test]
fn full_scene_with_obj_mtllib_and_usemtl() {
    let scene = r#"
[sky]
model = "cie-overcast"
horizontal_illuminance = 10000

[sun]
altitude = 40.0
azimuth = 180.0
direct_normal_illuminance = 80000.0

[ground]
reflectance = 0.3

[materials.wall]
reflectance = 0.5

[materials.floor]
reflectance = [0.2, 0.3, 0.4]

[materials.pane]
kind = "glass"
transmittance = 0.8

[materials.hole]
kind = "opening"

[[mesh]]
file = "models/room.obj"
material = "wall"

[settings]
interreflection = false
bands = 16
refinement_depth = 3

[camera]
position = [20.0, -30.0, 8.0]
look_at = [0.0, 0.0, 2.0]
up = [0.0, 0.0, 1.0]
fov = 50.0
width = 320
height = 200
projection = "perspective"
"#;
    let mtl = "newmtl floor\nKd 0.9 0.9 0.9\nnewmtl pane\nKd 0 0 0\nd 0.2\n";
    // Faces without usemtl (wall), then floor, pane and hole faces.
    let obj = "mtllib room.mtl\n\
               v 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\n\
               v 0 0 3\nv 4 0 3\nv 4 3 3\nv 0 3 3\n\
               f 1 2 6 5\n\
               usemtl floor\nf 1 2 3 4\n\
               usemtl pane\nf 2 3 7\n\
               usemtl hole\nf 2 7 6\n";
    let loaded = load_ok(scene, &[("models/room.obj", obj), ("models/room.mtl", mtl)]);
    let s = &loaded.scene;
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    // The opening triangle is not stored.
    assert_eq!(s.triangles().len(), 5);
    let name_of = |t: &skyband::geometry::Triangle| s.materials()[t.material as usize].name.clone();
    let mut names: Vec<String> = s.triangles().iter().map(name_of).collect();
    names.sort();
    assert_eq!(names, ["floor", "floor", "pane", "wall", "wall"]);
    // Material properties come from the TOML, not from the MTL.
    let floor = s.materials().iter().find(|m| m.name == "floor").unwrap();
    assert_eq!(floor.reflectance_rgb, [0.2, 0.3, 0.4]);
    let pane = s.materials().iter().find(|m| m.name == "pane").unwrap();
    assert_eq!(
        pane.kind,
        MaterialKind::Glass {
            normal_transmittance: 0.8
        }
    );
    let hole = s.materials().iter().find(|m| m.name == "hole").unwrap();
    assert_eq!(hole.kind, MaterialKind::Opening);

    assert_eq!(s.ground_reflectance(), 0.3);
    let sun = loaded.daylight.sun().unwrap();
    assert_eq!(sun.position.altitude_deg, 40.0);
    assert_eq!(sun.direct_normal_illuminance_lux, 80000.0);
    assert!((loaded.daylight.sky().horizontal_illuminance_lux() - 10000.0).abs() < 1e-6);
    assert_eq!(loaded.settings.bands.base_bands, 16);
    assert_eq!(loaded.settings.bands.max_depth, 3);
    assert!(!loaded.settings.interreflection);
    assert_eq!(
        loaded.camera,
        Some(CameraSpec {
            position: [20.0, -30.0, 8.0],
            look_at: [0.0, 0.0, 2.0],
            up: [0.0, 0.0, 1.0],
            fov_deg: 50.0,
            width: 320,
            height: 200,
            projection: Projection::Perspective,
        })
    );
}

#[test]
fn usemtl_without_mtllib_assigns_materials() {
    let scene = format!(
        "{SKY}[materials.red]\nreflectance = [0.8, 0.1, 0.1]\n[materials.blue]\nreflectance = [0.1, 0.1, 0.8]\n\
         [[mesh]]\nfile = \"two.obj\"\n"
    );
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n\
               usemtl red\nf 1 2 3\nusemtl blue\nf 1 3 4\nf 1 2 5\nusemtl red\nf 2 3 5\n";
    let loaded = load_ok(&scene, &[("two.obj", obj)]);
    let s = &loaded.scene;
    assert_eq!(s.triangles().len(), 4);
    let count = |name: &str| {
        s.triangles()
            .iter()
            .filter(|t| s.materials()[t.material as usize].name == name)
            .count()
    };
    assert_eq!(count("red"), 2);
    assert_eq!(count("blue"), 2);
    // The blue triangles are exactly the faces after `usemtl blue`.
    let blue: Vec<_> = s
        .triangles()
        .iter()
        .filter(|t| s.materials()[t.material as usize].name == "blue")
        .collect();
    assert!(blue
        .iter()
        .any(|t| t.vertices.iter().any(|v| v.y == 1.0 && v.x == 0.0)));
    assert!(blue.iter().any(|t| t.vertices.iter().any(|v| v.z == 1.0)));
}

#[test]
fn mtllib_that_does_not_exist_is_ignored() {
    let scene = format!("{SKY}[materials.wall]\nreflectance = 0.5\n[[mesh]]\nfile = \"a.obj\"\n");
    let obj = format!("mtllib nowhere.mtl\n{}", unit_square_obj(Some("wall")));
    let loaded = load_ok(&scene, &[("a.obj", &obj)]);
    assert_eq!(loaded.scene.triangles().len(), 2);
}

#[test]
fn transforms_scale_then_rotate_then_translate() {
    let scene = format!(
        "{SKY}[materials.wall]\nreflectance = 0.5\n\
         [[mesh]]\nfile = \"sq.obj\"\nmaterial = \"wall\"\nscale = 2.0\nrotate_z = 90.0\ntranslate = [10, 20, 30]\n"
    );
    let obj = "v 1 0 0\nv 1 1 0\nv 0 1 1\nf 1 2 3\n";
    let loaded = load_ok(&scene, &[("sq.obj", obj)]);
    let t = &loaded.scene.triangles()[0];
    // (x, y, z) → scale 2 → rotate +90° about Z: (−y, x, z) → + (10, 20, 30).
    let expected = [[10.0, 22.0, 30.0], [8.0, 22.0, 30.0], [8.0, 20.0, 32.0]];
    for (v, e) in t.vertices.iter().zip(expected) {
        for (a, b) in v.to_array().iter().zip(e) {
            assert!((a - b).abs() < 1e-12, "{:?} vs {e:?}", v);
        }
    }
}

#[test]
fn the_same_obj_can_be_placed_twice() {
    let scene = format!(
        "{SKY}[materials.wall]\nreflectance = 0.5\n\
         [[mesh]]\nfile = \"sq.obj\"\nmaterial = \"wall\"\n\
         [[mesh]]\nfile = \"sq.obj\"\nmaterial = \"wall\"\ntranslate = [5, 0, 0]\n"
    );
    let loaded = load_ok(&scene, &[("sq.obj", &unit_square_obj(None))]);
    let s = &loaded.scene;
    assert_eq!(s.triangles().len(), 4);
    assert!(has_vertex(s, [6.0, 1.0, 0.0]));
    assert!(has_vertex(s, [1.0, 1.0, 0.0]));
}

#[test]
fn inline_polygon_and_box() {
    let scene = format!(
        "{SKY}[materials.wall]\nreflectance = 0.5\n\
         [[polygon]]\nvertices = [[0, 0, 0], [2, 0, 0], [2, 1, 0], [1, 2, 0], [0, 1, 0]]\nmaterial = \"wall\"\n\
         [[box]]\nmin = [-1, -1, 0]\nmax = [1, 1, 3]\nmaterial = \"wall\"\n"
    );
    let loaded = load_ok(&scene, &[]);
    let s = &loaded.scene;
    assert_eq!(s.triangles().len(), 3 + 12);
    let area: f64 = s.triangles().iter().map(|t| t.area_m2()).sum();
    let polygon_area = 2.0 + 0.5 * 2.0 * 1.0; // 2×1 rectangle plus a triangle of base 2, height 1
    let box_area = 2.0 * (2.0 * 2.0 + 2.0 * 3.0 + 2.0 * 3.0);
    assert!((area - polygon_area - box_area).abs() < 1e-9, "{area}");
    assert!(has_vertex(s, [1.0, 2.0, 0.0]));
    assert!(has_vertex(s, [1.0, 1.0, 3.0]));
}

#[test]
fn degenerate_triangles_are_dropped_with_a_warning() {
    let scene = format!(
        "{SKY}[materials.wall]\nreflectance = 0.5\n[[mesh]]\nfile = \"d.obj\"\nmaterial = \"wall\"\n\
         [[polygon]]\nvertices = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]\nmaterial = \"wall\"\n"
    );
    // One good triangle, two with repeated vertices.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 2\nf 3 3 3\n";
    let loaded = load_ok(&scene, &[("d.obj", obj)]);
    assert_eq!(loaded.scene.triangles().len(), 1);
    assert_eq!(loaded.scene.dropped_degenerate(), 3);
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert_mentions(
        &loaded.warnings[0],
        &[
            "dropped 3 degenerate triangles",
            "2 in mesh[0] (d.obj)",
            "1 in polygon[0]",
        ],
    );
}

#[test]
fn obj_without_faces_is_a_warning() {
    let scene = format!("{SKY}[materials.wall]\nreflectance = 0.5\n[[mesh]]\nfile = \"empty.obj\"\nmaterial = \"wall\"\n");
    let loaded = load_ok(
        &scene,
        &[("empty.obj", "# nothing but vertices\nv 0 0 0\nv 1 0 0\n")],
    );
    assert!(loaded.scene.triangles().is_empty());
    assert_eq!(loaded.warnings.len(), 1);
    assert_mentions(
        &loaded.warnings[0],
        &[
            &format!("room.toml:{}", line_of(&scene, "file =")),
            "mesh[0].file",
            "empty.obj",
            "has no faces",
        ],
    );
}

#[test]
fn obj_points_and_lines_are_skipped_with_a_warning() {
    let scene = format!("{SKY}[materials.wall]\nreflectance = 0.5\n[[mesh]]\nfile = \"l.obj\"\nmaterial = \"wall\"\n");
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2 3\np 1\n";
    let loaded = load_ok(&scene, &[("l.obj", obj)]);
    assert_eq!(loaded.scene.triangles().len(), 1);
    assert_mentions(
        &loaded.warnings.join("\n"),
        &["skipped 2 point/line elements"],
    );
}

#[test]
fn sky_models_and_normalisations() {
    let sun = "[sun]\naltitude = 30.0\nazimuth = 200.0\n";
    for sky in [
        "[sky]\nmodel = \"uniform\"\nhorizontal_illuminance = 5000\n".to_owned(),
        format!("[sky]\nmodel = \"cie-overcast\"\n{sun}"),
        format!("[sky]\nmodel = \"cie-clear\"\nzenith_luminance = 3000\n{sun}"),
        format!("[sky]\nmodel = \"cie-general\"\ntype = 12\n{sun}"),
        format!(
            "[sky]\nmodel = \"blend\"\nweight = 0.25\nzenith_luminance = 2000\n\
             [sky.first]\nmodel = \"cie-overcast\"\n[sky.second]\nmodel = \"cie-general\"\ntype = 7\n{sun}"
        ),
    ] {
        let loaded = load_ok(&sky, &[]);
        assert!(loaded.daylight.sky().horizontal_illuminance_lux() > 0.0, "{sky}");
        // A sun without direct_normal_illuminance sets the sky only.
        assert!(loaded.daylight.sun().is_none(), "{sky}");
    }
    let loaded = load_ok(
        &format!("[sky]\nmodel = \"cie-general\"\ntype = 12\n{sun}"),
        &[],
    );
    assert_mentions(
        &loaded.sky_description,
        &["type 12", "from the solar altitude"],
    );
}

#[test]
fn camera_defaults_and_fisheye() {
    let loaded = load_ok(
        &format!("{SKY}[camera]\nposition = [0, 0, 1.5]\nlook_at = [0, 10, 1.5]\n"),
        &[],
    );
    let c = loaded.camera.unwrap();
    assert_eq!(
        (c.width, c.height, c.fov_deg, c.up),
        (640, 400, 50.0, [0.0, 0.0, 1.0])
    );
    assert_eq!(c.projection, Projection::Perspective);
    let loaded = load_ok(
        &format!("{SKY}[camera]\nposition = [0, 0, 1]\nlook_at = [0, 0, 2]\nup = [0, 1, 0]\nprojection = \"fisheye\"\n"),
        &[],
    );
    let c = loaded.camera.unwrap();
    assert_eq!((c.projection, c.fov_deg), (Projection::Fisheye, 180.0));
}

#[test]
fn parse_from_a_string_with_a_base_dir() {
    let files = Files::new(&[("sq.obj", &unit_square_obj(Some("wall")))]);
    let text = format!("{SKY}[materials.wall]\nreflectance = 0.5\n[[mesh]]\nfile = \"sq.obj\"\n");
    let loaded = parse_scene_str(&text, std::path::Path::new("<dict>"), scene_dir(&files)).unwrap();
    assert_eq!(loaded.scene.triangles().len(), 2);
    assert_eq!(loaded.source, std::path::Path::new("<dict>"));
    // Errors name the given path.
    let err = parse_scene_str(
        "[sky]\nmodel = 1\n",
        std::path::Path::new("<dict>"),
        scene_dir(&files),
    )
    .unwrap_err();
    assert_mentions(&err.to_string(), &["<dict>:2", "sky.model"]);
}

#[test]
fn inline_tables_work_as_well_as_headers() {
    // What a serialiser of a dict (Python's Scene.from_dict) may write.
    let text = "sky = { model = \"cie-overcast\", zenith_luminance = 5000.0 }\n\
                materials = { wall = { reflectance = 0.5 } }\n\
                box = [{ min = [0, 0, 0], max = [1, 1, 1], material = \"wall\" }]\n";
    let loaded = load_ok(text, &[]);
    assert_eq!(loaded.scene.triangles().len(), 12);
}

#[test]
fn byte_order_mark_and_crlf_in_the_scene_file() {
    let text = format!("\u{feff}{}", SKY.replace('\n', "\r\n"));
    let loaded = load_ok(&text, &[]);
    assert!(loaded.scene.triangles().is_empty());
    let (e, msg) = load_err("\u{feff}[sky]\r\nmodel = \"x\"\r\n", &[]);
    assert_located(&e, &msg, 2, "sky.model");
}
