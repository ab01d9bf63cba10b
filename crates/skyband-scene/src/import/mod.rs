//! Geometry files a `[[mesh]]` can name, one module per format, chosen by
//! the file's extension ([`MeshFormat`]). Each reader turns its file into
//! the same [`Imported`] form: triangles grouped by material name, the
//! materials the file defines, sensor grids where the format has them, and
//! warnings. The scene builder then resolves the names (a scene
//! `[materials.NAME]` overrides a file's material of the same name) and
//! places the geometry. See `docs/imports.md`.

pub(crate) mod gltf;
pub(crate) mod hbjson;
pub(crate) mod mtl;
pub(crate) mod obj;
pub(crate) mod radiance;
pub(crate) mod triangulate;

use std::path::Path;

use glam::DVec3;
use skyband::analysis::Grid;
use skyband::geometry::Material;

/// The formats a `[[mesh]] file` can be in: a closed set, told by the
/// file's extension (case-insensitive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MeshFormat {
    /// Wavefront OBJ (`.obj`), with its `mtllib` files.
    Obj,
    /// Radiance scene description (`.rad`).
    Radiance,
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`).
    Gltf,
    /// Honeybee model JSON (`.hbjson`).
    Hbjson,
}

/// The extensions of every format, for messages.
pub(crate) const EXTENSIONS: &str = ".obj, .rad, .gltf, .glb, .hbjson";

impl MeshFormat {
    /// The format of `path` by its extension; `None` for any other.
    pub(crate) fn of(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "obj" => Some(Self::Obj),
            "rad" => Some(Self::Radiance),
            "gltf" | "glb" => Some(Self::Gltf),
            "hbjson" => Some(Self::Hbjson),
            _ => None,
        }
    }

    /// The format's name in messages (`cannot read OBJ file ...`).
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::Obj => "OBJ",
            Self::Radiance => "Radiance",
            Self::Gltf => "glTF",
            Self::Hbjson => "HBJSON",
        }
    }

    /// Reads the file's bytes (`path` is the file, for files it refers to).
    pub(crate) fn read(self, bytes: &[u8], path: &Path) -> Result<Imported, ImportProblem> {
        match self {
            Self::Obj => obj::read(bytes, path),
            Self::Radiance => radiance::read(bytes),
            Self::Gltf => gltf::read(bytes, path),
            Self::Hbjson => hbjson::read(bytes),
        }
    }
}

/// What a geometry file holds, in skyband's frame (Z up) and in metres.
#[derive(Debug, Default)]
pub(crate) struct Imported {
    /// Triangles by the material name in force (`None`: the file names
    /// none; the `[[mesh]]`'s `material` applies), in file order.
    pub groups: Vec<(Option<String>, Vec<[DVec3; 3]>)>,
    /// Each material name that applies to at least one triangle, with the
    /// place (line) of its first use, in file order.
    pub used_materials: Vec<(String, Place)>,
    /// The place of the first face that names no material.
    pub first_face_without_material: Option<Place>,
    /// The materials the file defines, in file order.
    pub materials: Vec<FileMaterial>,
    /// Material libraries named by the file that could not be read, with
    /// why (told when a material is then missing).
    pub unread_libraries: Vec<String>,
    /// Faces with at least three vertices.
    pub face_count: usize,
    /// Elements skipped because they have fewer than three vertices.
    pub skipped_elements: usize,
    /// Sensor grids the file defines (positions in metres, unit normals).
    pub grids: Vec<Grid>,
    /// Things the user should know, each with its place in the file.
    pub warnings: Vec<(Place, String)>,
}

impl Imported {
    /// Adds triangles under `name`, merging with the last group of the same name.
    pub(crate) fn push(&mut self, name: Option<String>, triangles: Vec<[DVec3; 3]>) {
        match self.groups.last_mut() {
            Some((last, tris)) if *last == name => tris.extend(triangles),
            _ => self.groups.push((name, triangles)),
        }
    }

    /// Records a face's material for the checks of `used_materials` and
    /// `first_face_without_material`.
    pub(crate) fn note_use(&mut self, name: Option<&str>, place: Place) {
        match name {
            Some(name) => {
                if !self.used_materials.iter().any(|(n, _)| n == name) {
                    self.used_materials.push((name.to_owned(), place));
                }
            }
            None => {
                self.first_face_without_material.get_or_insert(place);
            }
        }
    }
}

/// A material defined in a geometry file.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FileMaterial {
    pub material: Material,
    /// Where it is defined, for messages (`room.mtl:4`, `line 12`,
    /// `materials[2]`).
    pub origin: String,
    /// What the conversion left out, with its place, told when the
    /// material is used and the scene file does not define it.
    pub notes: Vec<(Place, String)>,
}

/// Where in a geometry file something is: a 1-based line (text formats) or
/// a path in a JSON document (`meshes[0].primitives[1]`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Place {
    Line(usize),
    Path(String),
    /// The whole file.
    File,
}

impl Place {
    /// The line, for [`crate::SceneFileError`]'s `obj_line`.
    pub(crate) fn line(&self) -> Option<usize> {
        match self {
            Self::Line(l) => Some(*l),
            _ => None,
        }
    }

    /// `FILE:LINE`, `FILE: at PATH` or `FILE`.
    pub(crate) fn in_file(&self, file: &Path) -> String {
        match self {
            Self::Line(l) => format!("{}:{l}", file.display()),
            Self::Path(p) => format!("{}: at {p}", file.display()),
            Self::File => file.display().to_string(),
        }
    }

    /// `at meshes[0]: ` for JSON paths, nothing otherwise (lines go in the
    /// `FILE:LINE:` prefix).
    pub(crate) fn prefix(&self) -> String {
        match self {
            Self::Path(p) => format!("at {p}: "),
            _ => String::new(),
        }
    }
}

/// A problem in a geometry file.
#[derive(Debug, PartialEq)]
pub(crate) struct ImportProblem {
    pub place: Place,
    pub message: String,
}

impl ImportProblem {
    pub(crate) fn at(place: Place, message: impl Into<String>) -> Self {
        Self {
            place,
            message: message.into(),
        }
    }

    pub(crate) fn line(line: usize, message: impl Into<String>) -> Self {
        Self::at(Place::Line(line), message)
    }

    pub(crate) fn path(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self::at(Place::Path(path.into()), message)
    }
}
