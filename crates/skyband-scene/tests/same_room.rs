//! One room written four ways: TOML + OBJ, a Radiance scene file, glTF
//! (JSON with an embedded buffer, and binary GLB) and a Honeybee model.
//! Each writer below follows its format's specification, not skyband's
//! readers. Loading any of them must give the same engine scene (the same
//! triangles in the same order, the same materials) and the same
//! illuminance bits at every point, which is what `skyband points` prints
//! (in shortest round-trip form, so equal bits are equal bytes). The
//! coordinates and colours are exact in f32, glTF's storage type.

mod common;

use base64::Engine as _;
use common::Files;
use glam::DVec3;
use skyband_scene::{load_scene, LoadedScene};

/// A quad (counter-clockwise seen from inside the room) and its material.
type Quad = ([[f64; 3]; 4], &'static str);

/// A 4 × 3 × 2.5 m room; the south wall (y = 0) in four pieces around a
/// 2 × 1 m window, which comes last.
fn room() -> Vec<Quad> {
    vec![
        (
            [[0., 0., 0.], [4., 0., 0.], [4., 3., 0.], [0., 3., 0.]],
            "floor",
        ),
        (
            [[0., 0., 2.5], [0., 3., 2.5], [4., 3., 2.5], [4., 0., 2.5]],
            "ceiling",
        ),
        (
            [[0., 3., 0.], [4., 3., 0.], [4., 3., 2.5], [0., 3., 2.5]],
            "wall",
        ),
        (
            [[0., 0., 0.], [0., 3., 0.], [0., 3., 2.5], [0., 0., 2.5]],
            "wall",
        ),
        (
            [[4., 0., 0.], [4., 0., 2.5], [4., 3., 2.5], [4., 3., 0.]],
            "wall",
        ),
        (
            [[0., 0., 0.], [0., 0., 1.], [4., 0., 1.], [4., 0., 0.]],
            "wall",
        ),
        (
            [[0., 0., 2.], [0., 0., 2.5], [4., 0., 2.5], [4., 0., 2.]],
            "wall",
        ),
        (
            [[0., 0., 1.], [0., 0., 2.], [1., 0., 2.], [1., 0., 1.]],
            "wall",
        ),
        (
            [[3., 0., 1.], [3., 0., 2.], [4., 0., 2.], [4., 0., 1.]],
            "wall",
        ),
        (
            [[1., 0., 1.], [1., 0., 2.], [3., 0., 2.], [3., 0., 1.]],
            "window",
        ),
    ]
}

const REFLECTANCE: [(&str, f64); 3] = [("ceiling", 0.75), ("floor", 0.25), ("wall", 0.5)];
const WINDOW_TRANSMITTANCE: f64 = 0.6;
/// Sensors: position and direction.
const SENSORS: [([f64; 3], [f64; 3]); 3] = [
    ([2.0, 1.0, 0.75], [0.0, 0.0, 1.0]),
    ([1.0, 2.0, 0.75], [0.0, 0.0, 1.0]),
    ([2.0, 1.5, 1.25], [0.0, -1.0, 0.0]),
];

fn header(mesh: &str, window_in_scene: bool) -> String {
    let mut s = format!(
        "[sky]\nmodel = \"cie-overcast\"\nzenith_luminance = 8000.0\n[ground]\nreflectance = 0.2\n\
         [settings]\ninterreflection = true\n[[mesh]]\nfile = \"{mesh}\"\n"
    );
    if window_in_scene {
        s.push_str(&format!(
            "[materials.window]\nkind = \"glass\"\ntransmittance = {WINDOW_TRANSMITTANCE}\n"
        ));
    }
    s
}

fn grid_table() -> String {
    "[[grid]]\nname = \"desk\"\npoints = \"desk.csv\"\n".to_owned()
}

fn desk_csv() -> String {
    let mut s = String::from("x,y,z,nx,ny,nz\n");
    for (p, d) in SENSORS {
        s.push_str(&format!(
            "{},{},{},{},{},{}\n",
            p[0], p[1], p[2], d[0], d[1], d[2]
        ));
    }
    s
}

fn toml_obj() -> Files {
    let mut scene = header("room.obj", true);
    for (name, rho) in REFLECTANCE {
        scene.push_str(&format!("[materials.{name}]\nreflectance = {rho}\n"));
    }
    scene.push_str(&grid_table());
    let mut obj = String::from("# the room\n");
    for (k, (q, m)) in room().iter().enumerate() {
        for v in q {
            obj.push_str(&format!("v {} {} {}\n", v[0], v[1], v[2]));
        }
        let i = 4 * k + 1;
        obj.push_str(&format!(
            "usemtl {m}\nf {} {} {} {}\n",
            i,
            i + 1,
            i + 2,
            i + 3
        ));
    }
    Files::new(&[
        ("room.toml", &scene),
        ("room.obj", &obj),
        ("desk.csv", &desk_csv()),
    ])
}

/// As genbox and xform write them: one argument group to a line, vertices
/// indented, the window as Radiance glass (overridden by the scene).
fn radiance() -> Files {
    let mut scene = header("room.rad", true);
    scene.push_str(&grid_table());
    let mut rad = String::from("# xform -n room room.rad\n\n");
    for (name, rho) in REFLECTANCE {
        rad.push_str(&format!(
            "void plastic {name}\n0\n0\n5 {rho} {rho} {rho} 0 0\n\n"
        ));
    }
    rad.push_str("void glass window\n0\n0\n3 0.653 0.653 0.653\n\n");
    for (k, (q, m)) in room().iter().enumerate() {
        rad.push_str(&format!("{m} polygon room.{k}\n0\n0\n12"));
        for v in q {
            rad.push_str(&format!("\t{}\t{}\t{}\n", v[0], v[1], v[2]));
        }
        rad.push('\n');
    }
    Files::new(&[
        ("room.toml", &scene),
        ("room.rad", &rad),
        ("desk.csv", &desk_csv()),
    ])
}

/// glTF 2.0: Y up, so skyband's (x, y, z) is stored as (x, z, −y); the
/// positions sit 1 m off in x and 0.5 m low, and a parent node (0, 0.5, 0)
/// with a child node (1, 0, 0) puts them back.
fn gltf_json_and_buffer() -> (serde_json::Value, Vec<u8>) {
    let quads = room();
    let mut buffer = Vec::new();
    let mut accessors = Vec::new();
    let mut views = Vec::new();
    let mut primitives = Vec::new();
    let names: Vec<&str> = vec!["ceiling", "floor", "wall", "window"];
    for (k, (q, m)) in quads.iter().enumerate() {
        let start = buffer.len();
        let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
        for v in q {
            let g = [v[0] - 1.0, v[2] - 0.5, -v[1]].map(|c| c as f32);
            for c in 0..3 {
                lo[c] = lo[c].min(g[c]);
                hi[c] = hi[c].max(g[c]);
            }
            for c in g {
                buffer.extend_from_slice(&c.to_le_bytes());
            }
        }
        views.push(serde_json::json!({"buffer": 0, "byteOffset": start, "byteLength": 48}));
        accessors.push(
            serde_json::json!({"bufferView": 2 * k, "componentType": 5126, "count": 4,
            "type": "VEC3", "min": lo, "max": hi}),
        );
        let istart = buffer.len();
        for i in [0u16, 1, 2, 0, 2, 3] {
            buffer.extend_from_slice(&i.to_le_bytes());
        }
        buffer.extend_from_slice(&[0, 0, 0, 0]); // keep 4-byte alignment
        views.push(serde_json::json!({"buffer": 0, "byteOffset": istart, "byteLength": 12}));
        accessors.push(
            serde_json::json!({"bufferView": 2 * k + 1, "componentType": 5123,
            "count": 6, "type": "SCALAR"}),
        );
        let material = names.iter().position(|n| n == m).unwrap();
        primitives.push(serde_json::json!({"attributes": {"POSITION": 2 * k},
            "indices": 2 * k + 1, "material": material, "mode": 4}));
    }
    let colour = |name: &str| -> f64 {
        REFLECTANCE
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(0.9, |(_, r)| *r)
    };
    let materials: Vec<serde_json::Value> = names
        .iter()
        .map(|n| {
            serde_json::json!({"name": n, "pbrMetallicRoughness":
            {"baseColorFactor": [colour(n), colour(n), colour(n), 1.0], "metallicFactor": 0.0}})
        })
        .collect();
    let json = serde_json::json!({
        "asset": {"version": "2.0", "generator": "skyband test"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"translation": [0.0, 0.5, 0.0], "children": [1]},
                  {"translation": [1.0, 0.0, 0.0], "mesh": 0}],
        "meshes": [{"name": "room", "primitives": primitives}],
        "materials": materials,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": buffer.len()}],
    });
    (json, buffer)
}

fn gltf() -> Files {
    let (mut json, buffer) = gltf_json_and_buffer();
    json["buffers"][0]["uri"] = serde_json::Value::String(format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&buffer)
    ));
    let mut scene = header("room.gltf", true);
    scene.push_str(&grid_table());
    Files::new(&[
        ("room.toml", &scene),
        ("room.gltf", &json.to_string()),
        ("desk.csv", &desk_csv()),
    ])
}

/// GLB: 12-byte header, a JSON chunk padded with spaces, a BIN chunk.
fn glb() -> Files {
    let (json, mut buffer) = gltf_json_and_buffer();
    let mut text = json.to_string().into_bytes();
    while text.len() % 4 != 0 {
        text.push(b' ');
    }
    while buffer.len() % 4 != 0 {
        buffer.push(0);
    }
    let total = 12 + 8 + text.len() + 8 + buffer.len();
    let mut bytes = Vec::new();
    bytes.extend_from_slice(b"glTF");
    bytes.extend_from_slice(&2u32.to_le_bytes());
    bytes.extend_from_slice(&(total as u32).to_le_bytes());
    bytes.extend_from_slice(&(text.len() as u32).to_le_bytes());
    bytes.extend_from_slice(b"JSON");
    bytes.extend_from_slice(&text);
    bytes.extend_from_slice(&(buffer.len() as u32).to_le_bytes());
    bytes.extend_from_slice(b"BIN\0");
    bytes.extend_from_slice(&buffer);
    let mut scene = header("room.glb", true);
    scene.push_str(&grid_table());
    let files = Files::new(&[("room.toml", &scene), ("desk.csv", &desk_csv())]);
    std::fs::write(files.path("room.glb"), bytes).unwrap();
    files
}

/// A Honeybee model: the room's faces with their radiance modifiers, the
/// window an orphaned aperture whose energy construction is a simple
/// glazing system of visible transmittance 0.6, the sensors a sensor grid.
fn hbjson() -> Files {
    let quads = room();
    let face3d = |q: &[[f64; 3]; 4]| serde_json::json!({"type": "Face3D", "boundary": q});
    let faces: Vec<serde_json::Value> = quads
        .iter()
        .filter(|(_, m)| *m != "window")
        .enumerate()
        .map(|(k, (q, m))| {
            let face_type = match *m {
                "floor" => "Floor",
                "ceiling" => "RoofCeiling",
                _ => "Wall",
            };
            serde_json::json!({"type": "Face", "identifier": format!("face_{k}"),
                "face_type": face_type, "geometry": face3d(q),
                "boundary_condition": {"type": "Outdoors"},
                "properties": {"type": "FaceProperties",
                    "radiance": {"type": "FaceRadiancePropertiesAbridged", "modifier": m}}})
        })
        .collect();
    let window = &quads.last().unwrap().0;
    let modifiers: Vec<serde_json::Value> = REFLECTANCE
        .iter()
        .map(|(n, r)| {
            serde_json::json!({"type": "Plastic", "identifier": n,
            "r_reflectance": r, "g_reflectance": r, "b_reflectance": r,
            "specularity": 0.0, "roughness": 0.0})
        })
        .collect();
    let sensors: Vec<serde_json::Value> = SENSORS
        .iter()
        .map(|(p, d)| serde_json::json!({"type": "Sensor", "pos": p, "dir": d}))
        .collect();
    let model = serde_json::json!({
        "type": "Model", "identifier": "room_model", "units": "Meters", "version": "1.50.0",
        "rooms": [{"type": "Room", "identifier": "room", "faces": faces,
            "properties": {"type": "RoomPropertiesAbridged"}}],
        "orphaned_apertures": [{"type": "Aperture", "identifier": "window_1",
            "geometry": face3d(window), "boundary_condition": {"type": "Outdoors"},
            "properties": {"type": "AperturePropertiesAbridged",
                "energy": {"type": "ApertureEnergyPropertiesAbridged", "construction": "window"}}}],
        "properties": {"type": "ModelProperties",
            "radiance": {"type": "ModelRadianceProperties", "modifiers": modifiers,
                "sensor_grids": [{"type": "SensorGrid", "identifier": "desk", "sensors": sensors}]},
            "energy": {"type": "ModelEnergyProperties",
                "constructions": [{"type": "WindowConstructionAbridged", "identifier": "window",
                    "materials": ["glazing"]}],
                "materials": [{"type": "EnergyWindowMaterialSimpleGlazSys", "identifier": "glazing",
                    "u_factor": 1.8, "shgc": 0.4, "vt": WINDOW_TRANSMITTANCE}]}}
    });
    let scene = header("room.hbjson", false);
    Files::new(&[("room.toml", &scene), ("room.hbjson", &model.to_string())])
}

fn load(files: &Files) -> LoadedScene {
    match load_scene(&files.path("room.toml")) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

fn bits(loaded: &LoadedScene) -> Vec<[u64; 6]> {
    let points: Vec<(DVec3, DVec3)> = SENSORS
        .iter()
        .map(|(p, d)| (DVec3::from_array(*p), DVec3::from_array(*d)))
        .chain([(DVec3::new(2.0, 2.5, 0.0), DVec3::Z)])
        .collect();
    points
        .iter()
        .map(|&(p, n)| {
            loaded
                .evaluator(None)
                .illuminance(p, n)
                .values()
                .map(f64::to_bits)
        })
        .collect()
}

#[test]
fn one_room_in_four_formats_is_one_scene() {
    let reference = load(&toml_obj());
    let tris = reference.scene.triangles();
    assert_eq!(tris.len(), 20);
    let materials = reference.scene.materials();
    assert_eq!(
        materials
            .iter()
            .map(|m| m.name.as_str())
            .collect::<Vec<_>>(),
        ["ceiling", "floor", "wall", "window"]
    );
    let expected_bits = bits(&reference);
    // Daylight reaches the floor through the window: a non-trivial result.
    let floor_lux = f64::from_bits(expected_bits[3][0]);
    assert!(floor_lux > 100.0, "{floor_lux}");

    for (format, files) in [
        ("Radiance", radiance()),
        ("glTF", gltf()),
        ("GLB", glb()),
        ("HBJSON", hbjson()),
    ] {
        let loaded = load(&files);
        assert_eq!(loaded.scene.triangles(), tris, "{format}: triangles");
        assert_eq!(loaded.scene.materials(), materials, "{format}: materials");
        assert_eq!(loaded.grids, reference.grids, "{format}: grids");
        assert_eq!(bits(&loaded), expected_bits, "{format}: illuminance");
        // The Radiance and glTF files leave their overridden or plain
        // materials without notes; nothing else to tell.
        assert!(
            loaded.warnings.is_empty(),
            "{format}: {:?}",
            loaded.warnings
        );
    }
}
