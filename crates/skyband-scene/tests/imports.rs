//! The geometry-file formats one by one: what each reads, the conversion
//! rules (checked against closed forms and the formats' published
//! definitions), and a test with its message for every construct that is
//! refused or warned about.

mod common;

use common::{assert_mentions, line_of, load, load_err, load_ok, SKY};
use skyband::geometry::MaterialKind;
use skyband_scene::LoadedScene;

fn mesh(file: &str) -> String {
    format!("{SKY}[[mesh]]\nfile = \"{file}\"\n")
}

fn area(loaded: &LoadedScene) -> f64 {
    loaded
        .scene
        .triangles()
        .iter()
        .map(|t| {
            let [a, b, c] = t.vertices;
            0.5 * (b - a).cross(c - a).length()
        })
        .sum()
}

fn material<'s>(loaded: &'s LoadedScene, name: &str) -> &'s skyband::geometry::Material {
    loaded
        .scene
        .materials()
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no material {name}"))
}

// ----- Radiance ------------------------------------------------------------

/// What `genbox grey_paint box 2 3 1.5` writes (its polygon names and
/// vertex order), with a material and the comment lines such a file has.
const GENBOX: &str = "# genbox grey_paint box 2 3 1.5
#
void plastic grey_paint
0
0
5 0.6 0.5 0.4 0.02 0.05

grey_paint polygon box.1540
0
0
12
		    0		    0		    0
		    0		    3		    0
		    2		    3		    0
		    2		    0		    0

grey_paint polygon box.4620
0
0
12
		    0		    0		  1.5
		    2		    0		  1.5
		    2		    3		  1.5
		    0		    3		  1.5

grey_paint polygon box.2310
0
0
12
		    0		    0		    0
		    2		    0		    0
		    2		    0		  1.5
		    0		    0		  1.5

grey_paint polygon box.3267
0
0
12
		    0		    3		    0
		    0		    3		  1.5
		    2		    3		  1.5
		    2		    3		    0

grey_paint polygon box.5137
0
0
12
		    2		    0		    0
		    2		    3		    0
		    2		    3		  1.5
		    2		    0		  1.5

grey_paint polygon box.6457
0
0
12
		    0		    0		    0
		    0		    0		  1.5
		    0		    3		  1.5
		    0		    3		    0
";

#[test]
fn genbox_output_loads_with_radiances_reflectance() {
    let loaded = load_ok(&mesh("box.rad"), &[("box.rad", GENBOX)]);
    assert_eq!(loaded.scene.triangles().len(), 12);
    // The surface of a 2 x 3 x 1.5 box.
    let expected = 2.0 * (2.0 * 3.0 + 3.0 * 1.5 + 1.5 * 2.0);
    assert!((area(&loaded) - expected).abs() < 1e-12);
    // Radiance's diffuse reflectance of plastic: (1 - spec) x colour, as
    // grey with the weights of its reference manual (0.265, 0.670, 0.065).
    let grey = 0.265 * 0.6 + 0.670 * 0.5 + 0.065 * 0.4;
    let m = material(&loaded, "grey_paint");
    assert!(matches!(m.kind, MaterialKind::Opaque));
    let rho = m.reflectance_rgb[0];
    assert!((rho - 0.98 * grey).abs() < 1e-3 * grey, "{rho}");
    assert_eq!(m.reflectance_rgb, [rho; 3]);
    // The specular part is dropped, and said so.
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert_mentions(
        &loaded.warnings[0],
        &["box.rad:3", "specular part (0.02) ignored"],
    );
}

#[test]
fn scene_materials_override_the_files() {
    let text = format!(
        "{}[materials.grey_paint]\nreflectance = 0.3\n",
        mesh("box.rad")
    );
    let loaded = load_ok(&text, &[("box.rad", GENBOX)]);
    assert_eq!(material(&loaded, "grey_paint").reflectance_rgb, [0.3; 3]);
    // The file's material is not used: no note about its specular part.
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
}

#[test]
fn concave_radiance_polygon_is_ear_clipped() {
    // An L of area 3 whose reflex corner is the fourth vertex: a fan from
    // the first vertex would cover the missing square.
    let rad = "void plastic p 0 0 5 .5 .5 .5 0 0\n\
               p polygon ell 0 0 18  0 0 0  2 0 0  2 1 0  1 1 0  1 2 0  0 2 0\n";
    let loaded = load_ok(&mesh("l.rad"), &[("l.rad", rad)]);
    assert_eq!(loaded.scene.triangles().len(), 4);
    assert!((area(&loaded) - 3.0).abs() < 1e-12);
    for t in loaded.scene.triangles() {
        let c = (t.vertices[0] + t.vertices[1] + t.vertices[2]) / 3.0;
        assert!(!(c.x > 1.0 && c.y > 1.0), "triangle in the notch: {t:?}");
    }
}

#[test]
fn radiance_glass_transmissivity_becomes_transmittance() {
    // Radiance's reference manual: tn = (sqrt(.8402528435 + .0072522239 Tn^2)
    // - .9166530661) / .0036261119 / Tn. Tn = 0.6 and its tn:
    let tt: f64 = 0.6;
    let tn = ((0.8402528435 + 0.0072522239 * tt * tt).sqrt() - 0.9166530661) / 0.0036261119 / tt;
    let rad = format!(
        "void glass pane\n0\n0\n3 {tn} {tn} {tn}\n\
         void alias pane2 pane\ninherit alias pane3 pane2\n\
         pane3 polygon w 0 0 9 0 0 0 1 0 0 0 1 0\n"
    );
    let loaded = load_ok(&mesh("g.rad"), &[("g.rad", &rad)]);
    let m = material(&loaded, "pane3");
    let MaterialKind::Glass {
        normal_transmittance,
    } = m.kind
    else {
        panic!("{m:?}")
    };
    // The manual's constants have 10 digits: about 1e-8 is left.
    assert!(
        (normal_transmittance - 0.6).abs() < 1e-7,
        "{normal_transmittance}"
    );
    // Only the used alias enters the scene.
    assert_eq!(loaded.scene.materials().len(), 1);
}

#[test]
fn radiance_trans_metal_patterns_and_unused_materials_are_warnings() {
    let rad = "void trans veil 0 0 7 .8 .8 .8 0 0 .5 0\n\
               void metal steel 0 0 5 .6 .6 .6 .9 0\n\
               void mirror silver 0 0 3 .9 .9 .9\n\
               void colorpict wood_pat 7 red green blue wood.hdr . frac(Lu) frac(Lv) 0 0\n\
               wood_pat plastic wood 0 0 5 .4 .3 .2 0 0\n\
               veil polygon a 0 0 9 0 0 0 1 0 0 0 1 0\n\
               steel polygon b 0 0 9 0 0 1 1 0 1 0 1 1\n\
               wood polygon c 0 0 9 0 0 2 1 0 2 0 1 2\n";
    let loaded = load_ok(&mesh("w.rad"), &[("w.rad", rad)]);
    let w = loaded.warnings.join("\n");
    assert_mentions(
        &w,
        &[
            "trans veil: treated as opaque: its transmitted part (0.500",
            "metal steel: specular part (0.9) ignored",
            "w.rad:3: mirror silver: material type not supported; it is not used",
            "pattern wood_pat ignored",
        ],
    );
    // trans: (1 - trans - spec) x colour = (1 - 0.5) x 0.8.
    assert!((material(&loaded, "veil").reflectance_rgb[0] - 0.4).abs() < 1e-12);
    assert!((material(&loaded, "steel").reflectance_rgb[0] - 0.06).abs() < 1e-12);
}

/// Loads a Radiance file that must fail; its message and the error's line.
fn rad_err(rad: &str) -> (String, Option<usize>) {
    let (e, msg) = load_err(&mesh("bad.rad"), &[("bad.rad", rad)]);
    assert_eq!(e.key(), Some("mesh[0].file"), "{msg}");
    (msg, e.obj_line())
}

#[test]
fn radiance_constructs_skyband_refuses_name_their_line() {
    let ok = "void plastic p 0 0 5 .5 .5 .5 0 0\n";
    let cases: Vec<(String, &str, &[&str])> = vec![
        (format!("{ok}!genbox p box 1 1 1\n"), "!genbox", &["never runs commands", "genbox p box 1 1 1 > part.rad"]),
        (format!("{ok}\n!xform -t 1 0 0 box.rad\n"), "!xform", &["`!xform -t 1 0 0 box.rad` refused"]),
        (format!("{ok}p mesh m 1 room.rtm 0 0\n"), "p mesh", &["compiled mesh (.rtm)"]),
        (format!("{ok}void instance i 1 room.oct 0 0\n"), "void instance", &["octree (.oct)"]),
        (format!("{ok}p sphere ball 0 0 4 0 0 0 1\n"), "p sphere", &["sphere ball: only polygon surfaces are read"]),
        (format!("{ok}p cone c 0 0 8 0 0 0 0 0 1 1 0\n"), "p cone", &["cone c"]),
        // gensky output, from its first line.
        (
            format!("{ok}# gensky 6 21 12\nvoid brightfunc skyfunc\n2 skybright skybright.cal\n0\n7 1 1.2 3.4 0.2 0.3 0.9 0.1\n\
                     skyfunc glow sky_glow\n0\n0\n4 .9 .9 1.15 0\nsky_glow source sky\n0\n0\n4 0 0 1 180\n"),
            "void brightfunc",
            &["brightfunc skyfunc", "[sky] and [sun]"],
        ),
        (format!("{ok}void light solar 0 0 3 6e6 6e6 6e6\nsolar source sun 0 0 4 0 -1 1 0.5\n"), "void light", &["light solar"]),
        (format!("{ok}void glow lamp 0 0 4 1 1 1 0\n"), "void glow", &["glow lamp"]),
        (format!("{ok}void mirror m 0 0 3 .9 .9 .9\nm polygon f 0 0 9 0 0 0 1 0 0 0 1 0\n"), "m polygon", &["of type mirror", "supported: plastic, metal, trans, glass"]),
        (format!("{ok}q polygon f 0 0 9 0 0 0 1 0 0 0 1 0\n"), "q polygon", &["modifier \"q\" is not defined"]),
        (format!("{ok}void polygon f 0 0 9 0 0 0 1 0 0 0 1 0\n"), "void polygon", &["modifier void gives it no material"]),
        (format!("{ok}p polygon f 0 0 6 0 0 0 1 0 0\n"), "p polygon", &["0 0 3N with N >= 3"]),
        (format!("{ok}p polygon f 0 0 9 0 0 0 1 0 0 0 1\n"), "p polygon", &["the file ends inside its real arguments"]),
        (format!("{ok}p blob f 0 0 0\n"), "p blob", &["unknown primitive type \"blob\""]),
        (format!("{ok}void plastic q 0 0 4 .5 .5 .5 0\n"), "void plastic q", &["needs the arguments 0 0 5"]),
        (format!("{ok}void plastic q 0 0 5 .5 .5 .5 1.5 0\n"), "void plastic q", &["specularity 1.5 is outside [0, 1]"]),
        (format!("{ok}void glass g 0 0 3 0 0 0\n"), "void glass", &["transmits nothing"]),
        (format!("{ok}void alias a nothing\n"), "void alias", &["alias a: \"nothing\" is not defined"]),
    ];
    for (rad, at, parts) in cases {
        let (msg, line) = rad_err(&rad);
        assert_eq!(line, Some(line_of(&rad, at)), "{msg}");
        assert_mentions(&msg, &[&format!("bad.rad:{}:", line_of(&rad, at))]);
        assert_mentions(&msg, parts);
    }
}

// ----- OBJ with MTL --------------------------------------------------------

const SQUARE_OBJ: &str = "mtllib room.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
                          usemtl paint\nf 1 2 3\nusemtl frosted\nf 1 3 4\n";

#[test]
fn mtl_kd_is_the_reflectance_where_the_scene_has_none() {
    let mtl = "# Blender MTL\nnewmtl paint\nNs 250\nKa 1 1 1\nKd 0.8 0.7 0.6\nd 1.0\nillum 2\n\n\
               newmtl frosted\nKd 0.9 0.9 0.9\nd 0.3\n";
    let text = format!("{}[materials.paint]\nreflectance = 0.4\n", mesh("room.obj"));
    let loaded = load_ok(&text, &[("room.obj", SQUARE_OBJ), ("room.mtl", mtl)]);
    // The scene's paint wins; frosted comes from its Kd.
    assert_eq!(material(&loaded, "paint").reflectance_rgb, [0.4; 3]);
    assert_eq!(material(&loaded, "frosted").reflectance_rgb, [0.9; 3]);
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert_mentions(
        &loaded.warnings[0],
        &[
            "room.mtl:9",
            "frosted is partly transparent (d gives opacity 0.3)",
            "possibly glazing",
            "kind = \"glass\"",
        ],
    );
    // Tr is the complement of d.
    let mtl = "newmtl paint\nKd 0.5 0.5 0.5\nnewmtl frosted\nKd 1 1 1\nTr 0.25\n";
    let loaded = load_ok(
        &mesh("room.obj"),
        &[("room.obj", SQUARE_OBJ), ("room.mtl", mtl)],
    );
    assert_mentions(&loaded.warnings.join("\n"), &["Tr gives opacity 0.75"]);
}

#[test]
fn missing_mtl_names_the_library_when_a_material_is_missing() {
    let (e, msg) = load_err(&mesh("room.obj"), &[("room.obj", SQUARE_OBJ)]);
    assert_eq!(e.obj_line(), Some(6), "{msg}");
    assert_mentions(
        &msg,
        &[
            "unknown material \"paint\" in usemtl",
            "unread material library at line 1: mtllib",
            "room.mtl",
        ],
    );
    let mtl = "newmtl paint\nKd 0.5 2 0.5\n";
    let (_, msg) = load_err(
        &mesh("room.obj"),
        &[("room.obj", SQUARE_OBJ), ("room.mtl", mtl)],
    );
    assert_mentions(&msg, &["unknown material \"paint\""]);
}

#[test]
fn bad_mtl_values_are_warnings() {
    let mtl = "newmtl paint\nKd 0.5 2 0.5\nnewmtl frosted\nKd 1 1 1\nd x\n";
    let text = format!("{}[materials.paint]\nreflectance = 0.4\n", mesh("room.obj"));
    let loaded = load_ok(&text, &[("room.obj", SQUARE_OBJ), ("room.mtl", mtl)]);
    let w = loaded.warnings.join("\n");
    assert_mentions(
        &w,
        &[
            "room.mtl:2: Kd of paint: `0.5 2 0.5` is not a colour in [0, 1]",
            "room.mtl:5: d of frosted",
        ],
    );
}

// ----- glTF ----------------------------------------------------------------

/// A glTF file with one triangle (0, 0, 0), (1, 0, 0), (0, 1, 0) in glTF
/// coordinates, the primitive given as `primitive` JSON text.
fn gltf(primitive: &str, extra: &str) -> String {
    use base64::Engine as _;
    let mut buf = Vec::new();
    for c in [0f32, 0., 0., 1., 0., 0., 0., 1., 0.] {
        buf.extend_from_slice(&c.to_le_bytes());
    }
    let data = base64::engine::general_purpose::STANDARD.encode(&buf);
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}],
            "nodes": [{{"mesh": 0, "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476]}}],
            "meshes": [{{"primitives": [{primitive}]}}],
            "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                            "min": [0, 0, 0], "max": [1, 1, 0]}}],
            "bufferViews": [{{"buffer": 0, "byteLength": 36}}],
            "buffers": [{{"byteLength": 36, "uri": "data:application/octet-stream;base64,{data}"}}]
            {extra}}}"#
    )
}

#[test]
fn gltf_node_transform_and_y_up_rule() {
    let g = gltf(
        r#"{"attributes": {"POSITION": 0}, "material": 1}"#,
        r#", "materials": [{"name": "unused"}, {"pbrMetallicRoughness": {"baseColorFactor": [0.3, 0.4, 0.5, 1]}}]"#,
    );
    let loaded = load_ok(&mesh("t.gltf"), &[("t.gltf", &g)]);
    let t = &loaded.scene.triangles()[0];
    // The node turns +90 degrees about glTF's Z: (1, 0, 0) -> (0, 1, 0),
    // (0, 1, 0) -> (-1, 0, 0); then (x, y, z) -> (x, -z, y) puts glTF's Y
    // up: (0, 1, 0) -> (0, 0, 1), (-1, 0, 0) -> (-1, 0, 0).
    let expected = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]];
    for (v, e) in t.vertices.iter().zip(expected) {
        assert!(
            (v.to_array().iter().zip(e)).all(|(a, b)| (a - b).abs() < 1e-7),
            "{v} vs {e:?}"
        );
    }
    // The unnamed material is material_1; its factor is the reflectance,
    // read at the JSON text's precision.
    assert_eq!(
        material(&loaded, "material_1").reflectance_rgb,
        [0.3, 0.4, 0.5]
    );
    assert_eq!(loaded.scene.materials().len(), 1);
}

#[test]
fn gltf_refusals_and_notes() {
    let g = gltf(r#"{"attributes": {"POSITION": 0}, "mode": 1}"#, "");
    let (_, msg) = load_err(&mesh("t.gltf"), &[("t.gltf", &g)]);
    assert_mentions(
        &msg,
        &["t.gltf: at meshes[0].primitives[0]: mode Lines: only triangle primitives are read"],
    );
    let g = gltf(r#"{"attributes": {"POSITION": 0}}"#, "");
    let (e, msg) = load_err(&mesh("t.gltf"), &[("t.gltf", &g)]);
    assert_eq!(e.key(), Some("mesh[0].material"), "{msg}");
    assert_mentions(&msg, &["a face has no material", "add material = \"NAME\""]);
    let (_, msg) = load_err(&mesh("t.gltf"), &[("t.gltf", "{\"asset\": {}}")]);
    assert_mentions(&msg, &["t.gltf: not a valid glTF 2.0 file"]);
    let g = gltf(
        r#"{"attributes": {"POSITION": 0}, "material": 0}"#,
        r#", "materials": [{"name": "pane", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.9, 1, 0.3], "metallicFactor": 0.5}}]"#,
    );
    let loaded = load_ok(&mesh("t.gltf"), &[("t.gltf", &g)]);
    assert_mentions(
        &loaded.warnings.join("\n"),
        &[
            "t.gltf: at materials[0]: (pane) metallicFactor 0.5 ignored",
            "possibly glazing (alpha 0.3)",
        ],
    );
    // Marked as glazing in the scene: no notes.
    let text = format!(
        "{}[materials.pane]\nkind = \"glass\"\ntransmittance = 0.7\n",
        mesh("t.gltf")
    );
    let loaded = load_ok(&text, &[("t.gltf", &g)]);
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
}

// ----- HBJSON --------------------------------------------------------------

/// A Honeybee model, in `units`, of one 4 x 3 wall (in x-z at y = 0) with a
/// 2 x 1 aperture, a floor, an outdoor shade and a sensor grid.
fn hb_model(units: &str, per_metre: f64) -> String {
    let s = |v: f64| v * per_metre;
    let p = |x: f64, y: f64, z: f64| format!("[{}, {}, {}]", s(x), s(y), s(z));
    format!(
        r#"{{"type": "Model", "identifier": "m", "units": "{units}",
  "rooms": [{{"type": "Room", "identifier": "r", "properties": {{"radiance": {{"modifier_set": "my_set"}}}},
    "faces": [
      {{"type": "Face", "identifier": "wall", "face_type": "Wall",
        "geometry": {{"type": "Face3D", "boundary": [{a}, {b}, {c}, {d}]}},
        "boundary_condition": {{"type": "Outdoors"}},
        "apertures": [{{"type": "Aperture", "identifier": "win",
          "geometry": {{"type": "Face3D", "boundary": [{w1}, {w2}, {w3}, {w4}]}},
          "boundary_condition": {{"type": "Outdoors"}}}}]}},
      {{"type": "Face", "identifier": "floor", "face_type": "Floor",
        "geometry": {{"type": "Face3D", "boundary": [{a}, {f1}, {f2}, {b}]}},
        "boundary_condition": {{"type": "Ground"}}}}],
    "outdoor_shades": [{{"type": "Shade", "identifier": "sh",
        "geometry": {{"type": "Face3D", "boundary": [{s1}, {s2}, {s3}, {s4}]}}}}]}}],
  "properties": {{"radiance": {{"sensor_grids": [{{"type": "SensorGrid", "identifier": "g",
    "sensors": [{{"pos": {g1}, "dir": [0, 0, 2]}}]}}]}}}}}}"#,
        a = p(0., 0., 0.),
        b = p(4., 0., 0.),
        c = p(4., 0., 3.),
        d = p(0., 0., 3.),
        w1 = p(1., 0., 1.),
        w2 = p(3., 0., 1.),
        w3 = p(3., 0., 2.),
        w4 = p(1., 0., 2.),
        f1 = p(0., 5., 0.),
        f2 = p(4., 5., 0.),
        s1 = p(1., 0., 2.5),
        s2 = p(3., 0., 2.5),
        s3 = p(3., -1., 2.5),
        s4 = p(1., -1., 2.5),
        g1 = p(2., 2., 0.75),
    )
}

#[test]
fn hbjson_apertures_are_cut_out_and_defaults_are_honeybees() {
    for (units, per_metre) in [
        ("Meters", 1.0),
        ("Millimeters", 1000.0),
        ("Feet", 1.0 / 0.3048),
        ("Inches", 1.0 / 0.0254),
        ("Centimeters", 100.0),
    ] {
        let model = hb_model(units, per_metre);
        let loaded = load_ok(&mesh("m.hbjson"), &[("m.hbjson", &model)]);
        let by = |name: &str| -> f64 {
            let id = loaded
                .scene
                .materials()
                .iter()
                .position(|m| m.name == name)
                .unwrap() as u32;
            loaded
                .scene
                .triangles()
                .iter()
                .filter(|t| t.material == id)
                .map(|t| {
                    0.5 * (t.vertices[1] - t.vertices[0])
                        .cross(t.vertices[2] - t.vertices[0])
                        .length()
                })
                .sum()
        };
        // Wall 12 m² less the 2 m² window; floor 20 m²; shade 2 m².
        let tol = 1e-9;
        assert!(
            (by("generic_wall_0.50") - 10.0).abs() < tol,
            "{units}: {}",
            by("generic_wall_0.50")
        );
        assert!(
            (by("generic_exterior_window_vis_0.64") - 2.0).abs() < tol,
            "{units}"
        );
        assert!((by("generic_floor_0.20") - 20.0).abs() < tol, "{units}");
        assert!(
            (by("generic_exterior_shade_0.35") - 2.0).abs() < tol,
            "{units}"
        );
        assert_eq!(
            material(&loaded, "generic_exterior_window_vis_0.64").kind,
            MaterialKind::Glass {
                normal_transmittance: 0.64
            }
        );
        assert_eq!(
            material(&loaded, "generic_floor_0.20").reflectance_rgb,
            [0.2; 3]
        );
        // The sensor grid, in metres, its direction made unit.
        let g = &loaded.grids[0];
        assert_eq!(g.name, "g");
        let (pos, dir) = g.points()[0];
        assert!(
            (pos - glam::DVec3::new(2.0, 2.0, 0.75)).length() < 1e-9,
            "{units}: {pos}"
        );
        assert_eq!(dir, glam::DVec3::Z);
        assert_mentions(
            &loaded.warnings.join("\n"),
            &["m.hbjson: at rooms[0]: modifier set \"my_set\" not read"],
        );
    }
}

#[test]
fn hbjson_errors_name_the_object() {
    let model = hb_model("Furlongs", 1.0);
    let (_, msg) = load_err(&mesh("m.hbjson"), &[("m.hbjson", &model)]);
    assert_mentions(&msg, &["m.hbjson: at units: unknown units \"Furlongs\""]);
    let model = hb_model("Meters", 1.0).replace(
        "\"identifier\": \"floor\",",
        "\"identifier\": \"floor\", \"properties\": {\"radiance\": {\"modifier\": \"nope\"}},",
    );
    let (_, msg) = load_err(&mesh("m.hbjson"), &[("m.hbjson", &model)]);
    assert_mentions(&msg, &["at rooms[0].faces[1].properties.radiance.modifier: modifier \"nope\" is not in properties.radiance.modifiers"]);
    let (e, msg) = load_err(
        &mesh("m.hbjson"),
        &[("m.hbjson", "{\"type\": \"Model\",\n\"rooms\": [}")],
    );
    assert_eq!(e.obj_line(), Some(2), "{msg}");
    assert_mentions(&msg, &["malformed JSON"]);
}

#[test]
fn unknown_file_kinds_are_errors() {
    let text = mesh("model.stl");
    let (e, msg) = load_err(&text, &[("model.stl", "solid x\n")]);
    assert_eq!(e.key(), Some("mesh[0].file"), "{msg}");
    assert_mentions(
        &msg,
        &[
            "room.toml:5",
            "unknown kind of geometry file \"model.stl\"",
            ".obj, .rad, .gltf, .glb, .hbjson",
        ],
    );
    let (_, msg) = load_err(&mesh("gone.rad"), &[]);
    assert_mentions(&msg, &["cannot read Radiance file", "gone.rad"]);
    let _ = load(&mesh("x.obj"), &[]);
}

#[test]
fn hbjson_grid_names_must_not_clash_with_grid_tables() {
    let text = format!(
        "{}[[grid]]\nname = \"g\"\norigin = [0.0, 0.0]\nsize = [2.0, 2.0]\nheight = 0.8\n",
        mesh("m.hbjson")
    );
    let (e, msg) = load_err(&text, &[("m.hbjson", &hb_model("Meters", 1.0))]);
    assert_eq!(e.key(), Some("mesh[0].file"), "{msg}");
    assert_mentions(
        &msg,
        &[
            "room.toml:5",
            "sensor grid \"g\" has the name of another grid",
        ],
    );
}

#[test]
fn hbjson_modifiers_of_other_types_are_refused() {
    let model = hb_model("Meters", 1.0)
        .replace(
            "\"identifier\": \"floor\",",
            "\"identifier\": \"floor\", \"properties\": {\"radiance\": {\"modifier\": \"veil\"}},",
        )
        .replace(
            "\"properties\": {\"radiance\": {\"sensor_grids\"",
            "\"properties\": {\"radiance\": {\"modifiers\": [{\"type\": \"Trans\", \"identifier\": \"veil\"}], \"sensor_grids\"",
        );
    let (_, msg) = load_err(&mesh("m.hbjson"), &[("m.hbjson", &model)]);
    assert_mentions(
        &msg,
        &[
            "at properties.radiance.modifiers[0]: veil: modifier type \"Trans\" is not read",
            "[materials.veil]",
        ],
    );
}

#[test]
fn gltf_buffers_are_local_only() {
    let g = gltf(r#"{"attributes": {"POSITION": 0}}"#, "").replace(
        "data:application/octet-stream;base64,",
        "https://example.invalid/x.bin#",
    );
    let (_, msg) = load_err(&mesh("t.gltf"), &[("t.gltf", &g)]);
    assert_mentions(
        &msg,
        &[
            "t.gltf: at buffers[0]: buffer \"https://",
            "is not a local file",
        ],
    );
}
