//! glTF 2.0 (`.gltf` JSON with embedded or external buffers, `.glb`
//! binary), read with the `gltf` crate. From the default scene (or the
//! first, when none is marked), every node's mesh is placed by the product
//! of the node transforms down to it (computed in f64); only triangle
//! primitives are read (points, lines, strips and fans are refused). Then
//! the glTF frame (Y up) becomes skyband's (Z up) by the rotation of +90°
//! about X, (x, y, z) → (x, −z, y): both frames are right-handed, so faces
//! keep their winding. Units are metres in both.
//!
//! A primitive's material is named by the glTF material's `name`
//! (`material_N` for an unnamed material N), so that a scene
//! `[materials.NAME]` can override it (to mark glazing or openings). Its
//! `baseColorFactor` (red, green, blue; linear, as the glTF specification
//! stores it) is taken as the diffuse reflectance directly, read from the
//! JSON text at full precision (the crate holds it as f32). Textures, a
//! metallic factor, an alpha below 1 and a transmission extension are not
//! modelled: each gives a note when the material is used. See
//! `docs/imports.md`.

use std::path::Path;

use base64::Engine as _;
use glam::{DMat4, DQuat, DVec3};
use gltf::mesh::Mode;
use gltf::scene::Transform;
use skyband::geometry::Material;

use super::{FileMaterial, ImportProblem, Imported, Place};

/// The glTF specification's default `baseColorFactor`.
const DEFAULT_BASE_COLOR: [f64; 4] = [1.0, 1.0, 1.0, 1.0];

/// glTF's Y-up frame to skyband's Z-up frame: (x, y, z) → (x, −z, y).
fn to_z_up(p: DVec3) -> DVec3 {
    DVec3::new(p.x, -p.z, p.y)
}

/// Reads a `.gltf` or `.glb` file (`path` for external buffers).
pub(crate) fn read(bytes: &[u8], path: &Path) -> Result<Imported, ImportProblem> {
    let problem = |m: String| ImportProblem::at(Place::File, m);
    let gltf = gltf::Gltf::from_slice(bytes)
        .map_err(|e| problem(format!("not a valid glTF 2.0 file: {e}")))?;
    let json_text: Vec<u8> = if bytes.starts_with(b"glTF") {
        let glb = gltf::Glb::from_slice(bytes)
            .map_err(|e| problem(format!("not a valid GLB file: {e}")))?;
        glb.json.into_owned()
    } else {
        bytes.to_vec()
    };
    let json: serde_json::Value =
        serde_json::from_slice(&json_text).map_err(|e| problem(format!("malformed JSON: {e}")))?;
    let buffers = load_buffers(&gltf, path)?;
    let mut out = Imported::default();
    let names = materials(&gltf, &json, &mut out)?;
    let scene = gltf
        .default_scene()
        .or_else(|| gltf.scenes().next())
        .ok_or_else(|| problem("the file has no scene (nothing to place)".to_owned()))?;
    for node in scene.nodes() {
        walk(
            &node,
            DMat4::IDENTITY,
            &buffers,
            &names,
            &mut Vec::new(),
            &mut out,
        )?;
    }
    Ok(out)
}

/// Every buffer's bytes: the GLB binary chunk, a base64 `data:` URI, or a
/// file next to the glTF file.
fn load_buffers(gltf: &gltf::Gltf, path: &Path) -> Result<Vec<Vec<u8>>, ImportProblem> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    for buffer in gltf.buffers() {
        let at = format!("buffers[{}]", buffer.index());
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().ok_or_else(|| {
                ImportProblem::path(&at, "refers to the GLB binary chunk, which the file lacks")
            })?,
            gltf::buffer::Source::Uri(uri) => {
                buffer_uri(dir, uri).map_err(|m| ImportProblem::path(&at, m))?
            }
        };
        if data.len() < buffer.length() {
            return Err(ImportProblem::path(
                &at,
                format!("holds {} bytes, {} declared", data.len(), buffer.length()),
            ));
        }
        out.push(data);
    }
    Ok(out)
}

fn buffer_uri(dir: &Path, uri: &str) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, payload) = rest
            .split_once(";base64,")
            .ok_or_else(|| "a data URI that is not base64".to_owned())?;
        return base64::engine::general_purpose::STANDARD
            .decode(payload)
            .map_err(|e| format!("bad base64 data: {e}"));
    }
    if uri.contains("://") {
        return Err(format!("buffer {uri:?} is not a local file"));
    }
    let file = dir.join(percent_decode(uri));
    std::fs::read(&file).map_err(|e| format!("cannot read buffer file {}: {e}", file.display()))
}

/// `%20` and the like in a relative URI.
fn percent_decode(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let (Some(h), Some(l)) = (hex(bytes[i + 1]), hex(bytes[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The file's materials (into `out.materials`) and the name of each.
fn materials(
    gltf: &gltf::Gltf,
    json: &serde_json::Value,
    out: &mut Imported,
) -> Result<Vec<String>, ImportProblem> {
    let mut names = Vec::new();
    for m in gltf.materials() {
        let i = m.index().unwrap_or(0);
        let at = format!("materials[{i}]");
        let name = m
            .name()
            .map_or_else(|| format!("material_{i}"), str::to_owned);
        let entry = &json["materials"][i];
        let pbr = &entry["pbrMetallicRoughness"];
        let factor = match pbr.get("baseColorFactor") {
            None => DEFAULT_BASE_COLOR,
            Some(v) => {
                let c: Vec<f64> = v
                    .as_array()
                    .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect())
                    .unwrap_or_default();
                if c.len() != 4 || c.iter().any(|x| !(0.0..=1.0).contains(x)) {
                    return Err(ImportProblem::path(
                        format!("{at}.pbrMetallicRoughness.baseColorFactor"),
                        "must be 4 numbers in [0, 1]",
                    ));
                }
                [c[0], c[1], c[2], c[3]]
            }
        };
        let mut material = Material::opaque(name.clone(), 0.0);
        material.reflectance_rgb = [factor[0], factor[1], factor[2]];
        let notes = material_notes(&name, &at, entry, factor[3]);
        if let Some(other) = out.materials.iter().find(|f| f.material.name == name) {
            if other.material != material {
                return Err(ImportProblem::path(
                    &at,
                    format!(
                        "material name {name:?} is also used by {} with another colour",
                        other.origin
                    ),
                ));
            }
        } else {
            out.materials.push(FileMaterial {
                material,
                origin: at,
                notes,
            });
        }
        names.push(name);
    }
    Ok(names)
}

/// What a glTF material has that skyband does not model.
fn material_notes(
    name: &str,
    at: &str,
    entry: &serde_json::Value,
    alpha: f64,
) -> Vec<(Place, String)> {
    let pbr = &entry["pbrMetallicRoughness"];
    let mut notes = Vec::new();
    let mut note = |m: String| notes.push((Place::Path(at.to_owned()), format!("({name}) {m}")));
    if pbr.get("baseColorTexture").is_some() {
        note("baseColorTexture ignored; baseColorFactor is the reflectance".to_owned());
    }
    if let Some(m) = pbr["metallicFactor"].as_f64().filter(|m| *m > 0.0) {
        note(format!(
            "metallicFactor {m} ignored (its specular part); baseColorFactor is the diffuse reflectance"
        ));
    }
    let transmission =
        entry["extensions"]["KHR_materials_transmission"]["transmissionFactor"].as_f64();
    if alpha < 1.0 || transmission.is_some_and(|t| t > 0.0) {
        note(format!(
            "possibly glazing (alpha {alpha}{}), read as opaque: define [materials.{name:?}] kind = \"glass\" with its transmittance if it is",
            transmission.map_or(String::new(), |t| format!(", transmission {t}"))
        ));
    }
    notes
}

/// A node's local transform, in f64.
fn local_matrix(node: &gltf::Node) -> DMat4 {
    match node.transform() {
        Transform::Matrix { matrix } => {
            DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from)))
        }
        Transform::Decomposed {
            translation,
            rotation,
            scale,
        } => DMat4::from_scale_rotation_translation(
            DVec3::from_array(scale.map(f64::from)),
            DQuat::from_array(rotation.map(f64::from)),
            DVec3::from_array(translation.map(f64::from)),
        ),
    }
}

fn walk(
    node: &gltf::Node,
    parent: DMat4,
    buffers: &[Vec<u8>],
    names: &[String],
    path: &mut Vec<usize>,
    out: &mut Imported,
) -> Result<(), ImportProblem> {
    if path.contains(&node.index()) {
        return Err(ImportProblem::path(
            format!("nodes[{}]", node.index()),
            "the node hierarchy has a cycle",
        ));
    }
    let world = parent * local_matrix(node);
    if let Some(mesh) = node.mesh() {
        add_mesh(&mesh, world, buffers, names, out)?;
    }
    path.push(node.index());
    for child in node.children() {
        walk(&child, world, buffers, names, path, out)?;
    }
    path.pop();
    Ok(())
}

fn add_mesh(
    mesh: &gltf::Mesh,
    world: DMat4,
    buffers: &[Vec<u8>],
    names: &[String],
    out: &mut Imported,
) -> Result<(), ImportProblem> {
    for primitive in mesh.primitives() {
        let at = format!("meshes[{}].primitives[{}]", mesh.index(), primitive.index());
        if primitive.mode() != Mode::Triangles {
            return Err(ImportProblem::path(
                &at,
                format!(
                    "mode {:?}: only triangle primitives are read (export triangles)",
                    primitive.mode()
                ),
            ));
        }
        let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
        let positions: Vec<DVec3> = reader
            .read_positions()
            .ok_or_else(|| ImportProblem::path(&at, "has no POSITION attribute"))?
            .map(|p| to_z_up(world.transform_point3(DVec3::from_array(p.map(f64::from)))))
            .collect();
        let indices: Vec<u32> = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None => (0..positions.len() as u32).collect(),
        };
        if !indices.len().is_multiple_of(3) {
            return Err(ImportProblem::path(
                &at,
                format!("{} indices: not a whole number of triangles", indices.len()),
            ));
        }
        let mut triangles = Vec::with_capacity(indices.len() / 3);
        for t in indices.chunks_exact(3) {
            let v = |i: u32| {
                positions.get(i as usize).copied().ok_or_else(|| {
                    ImportProblem::path(
                        &at,
                        format!("index {i} is out of range ({} vertices)", positions.len()),
                    )
                })
            };
            let tri = [v(t[0])?, v(t[1])?, v(t[2])?];
            if !tri.iter().all(|p| p.is_finite()) {
                return Err(ImportProblem::path(&at, "a vertex is not finite"));
            }
            triangles.push(tri);
        }
        let name = primitive.material().index().map(|i| names[i].clone());
        out.face_count += triangles.len();
        out.note_use(name.as_deref(), Place::Path(at));
        out.push(name, triangles);
    }
    Ok(())
}
