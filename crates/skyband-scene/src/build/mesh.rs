//! `[[mesh]]`: a geometry file (OBJ, Radiance, glTF or HBJSON, by its
//! extension: see `crate::import`), placed by `scale`, `rotate_z` and
//! `translate`, its material names looked up in the scene's materials
//! (which include the file's own where the scene defines no material of
//! that name).
//!
//! A mesh is read in two steps: [`Ctx::read_mesh`] checks the table and
//! reads the file, before the scene's material table is made (it needs
//! every file's materials); [`Ctx::place_mesh`] then resolves the names and
//! places the triangles.

use std::path::PathBuf;

use glam::DVec3;
use skyband::analysis::{Grid, GridLayout};
use skyband::geometry::MaterialId;
use toml::Spanned;

use super::materials::Materials;
use super::{Ctx, Result};
use crate::error::SceneFileError;
use crate::import::{ImportProblem, Imported, MeshFormat, EXTENSIONS};
use crate::schema::MeshTable;

/// A mesh's triangles with their material ids.
pub(super) type Triangles = Vec<([DVec3; 3], MaterialId)>;

/// Where a `[[mesh]]` puts its file's geometry: scale, then rotate about Z,
/// then translate.
struct Placement {
    scale: f64,
    sin: f64,
    cos: f64,
    translate: DVec3,
}

impl Placement {
    fn apply(&self, p: DVec3) -> DVec3 {
        let p = p * self.scale;
        self.rotate(p) + self.translate
    }

    fn rotate(&self, p: DVec3) -> DVec3 {
        DVec3::new(
            p.x * self.cos - p.y * self.sin,
            p.x * self.sin + p.y * self.cos,
            p.z,
        )
    }
}

/// A `[[mesh]]` whose file has been read.
pub(super) struct MeshFile<'m> {
    mesh: &'m Spanned<MeshTable>,
    key: String,
    file_key: String,
    file_line: usize,
    pub(super) path: PathBuf,
    pub(super) format: MeshFormat,
    placement: Placement,
    pub(super) imported: Imported,
}

impl MeshFile<'_> {
    /// The span of the `file` key, for warnings.
    pub(super) fn file_span(&self) -> std::ops::Range<usize> {
        self.mesh.get_ref().file.span()
    }

    pub(super) fn file_key(&self) -> &str {
        &self.file_key
    }
}

impl Ctx<'_> {
    /// Checks a `[[mesh]]` table and reads its file.
    pub(super) fn read_mesh<'m>(
        &self,
        mesh: &'m Spanned<MeshTable>,
        key: &str,
    ) -> Result<MeshFile<'m>> {
        let t = mesh.get_ref();
        let file_key = format!("{key}.file");
        let name = t.file.get_ref();
        if name.trim().is_empty() {
            return Err(self.invalid(&t.file.span(), &file_key, "empty file name"));
        }
        let path = self.base_dir.join(name);
        let Some(format) = MeshFormat::of(&path) else {
            return Err(self.invalid(
                &t.file.span(),
                &file_key,
                format!("unknown kind of geometry file {name:?} (expected one of: {EXTENSIONS})"),
            ));
        };
        let placement = self.placement(t, key)?;
        let file_line = self.line(&t.file.span());
        let bytes = self
            .guard
            .read(&path)
            .map_err(|source| SceneFileError::ObjRead {
                file: self.file.to_path_buf(),
                line: file_line,
                key: file_key.clone(),
                obj: path.clone(),
                format: format.name(),
                source,
            })?;
        if matches!(format, MeshFormat::Obj) {
            // Bound the parse itself: an OBJ's face lines tell its size.
            let what = format!("{file_key} ({})", path.display());
            self.guard
                .add_triangles(
                    crate::limits::obj_triangles(&String::from_utf8_lossy(&bytes)),
                    &what,
                )
                .map_err(|m| self.invalid(&t.file.span(), &file_key, m))?;
        }
        let imported = format.read(&bytes, &path).map_err(|p| {
            self.obj_error(
                &path,
                p.place.line(),
                &file_key,
                file_line,
                problem_text(&p),
            )
        })?;
        if !matches!(format, MeshFormat::Obj) {
            let triangles: usize = imported.groups.iter().map(|(_, g)| g.len()).sum();
            let what = format!("{file_key} ({})", path.display());
            self.guard
                .add_triangles(triangles as f64, &what)
                .map_err(|m| self.invalid(&t.file.span(), &file_key, m))?;
        }
        Ok(MeshFile {
            mesh,
            key: key.to_owned(),
            file_key,
            file_line,
            path,
            format,
            placement,
            imported,
        })
    }

    /// The triangles of a read `[[mesh]]` with their material ids, and its
    /// sensor grids, placed; `None` when its file has no faces.
    pub(super) fn place_mesh(
        &mut self,
        m: &MeshFile<'_>,
        materials: &Materials,
    ) -> Result<Option<(String, Triangles, Vec<Grid>)>> {
        let t = m.mesh.get_ref();
        let default = t
            .material
            .as_ref()
            .map(|name| self.material_id(materials, name, &format!("{}.material", m.key)))
            .transpose()?;
        self.check_mesh_materials(m, materials, default)?;
        self.warn_mesh_contents(m);
        let grids = m
            .imported
            .grids
            .iter()
            .map(|g| place_grid(g, &m.placement))
            .collect();
        if m.imported.face_count == 0 {
            self.warn(
                &m.file_span(),
                &m.file_key,
                format!("{} has no faces; nothing added", m.path.display()),
            );
            return Ok(None);
        }
        let triangles = self.place_triangles(m, materials, default)?;
        let name = t.file.get_ref().clone();
        Ok(Some((format!("{} ({name})", m.key), triangles, grids)))
    }

    /// `scale`, `rotate_z`, `translate`, checked.
    fn placement(&self, t: &MeshTable, key: &str) -> Result<Placement> {
        let scale = match &t.scale {
            Some(s) => self.number(s, &format!("{key}.scale"), |s| s > 0.0, "a factor > 0")?,
            None => 1.0,
        };
        let rotate_z = match &t.rotate_z {
            Some(r) => self.number(r, &format!("{key}.rotate_z"), |_| true, "degrees")?,
            None => 0.0,
        };
        let translate = match &t.translate {
            Some(v) => self.point(v, &format!("{key}.translate"))?,
            None => DVec3::ZERO,
        };
        let (sin, cos) = rotate_z.to_radians().sin_cos();
        Ok(Placement {
            scale,
            sin,
            cos,
            translate,
        })
    }

    /// An error inside the mesh's file, at its line `obj_line`; `key` and
    /// `line` locate the scene-file entry it is about.
    fn obj_error(
        &self,
        path: &std::path::Path,
        obj_line: Option<usize>,
        key: &str,
        line: usize,
        message: String,
    ) -> SceneFileError {
        SceneFileError::Obj {
            file: self.file.to_path_buf(),
            line,
            key: key.to_owned(),
            obj: path.to_path_buf(),
            obj_line,
            message,
        }
    }

    /// Every material name the file uses is a scene material (defined in
    /// the scene or taken from the file), and faces without one have the
    /// mesh's default material.
    fn check_mesh_materials(
        &self,
        m: &MeshFile<'_>,
        materials: &Materials,
        default: Option<MaterialId>,
    ) -> Result<()> {
        let context = match m.format {
            MeshFormat::Obj => " in usemtl",
            _ => " in the file",
        };
        for (name, place) in &m.imported.used_materials {
            if !materials.ids.contains_key(name) {
                let mut message = format!("{}{}", place.prefix(), materials.unknown(name, context));
                for why in &m.imported.unread_libraries {
                    message.push_str(&format!("; unread material library at {why}"));
                }
                return Err(self.obj_error(
                    &m.path,
                    place.line(),
                    &m.file_key,
                    m.file_line,
                    message,
                ));
            }
        }
        if let (Some(place), None) = (&m.imported.first_face_without_material, default) {
            let key = &m.key;
            let what = match m.format {
                MeshFormat::Obj => "a face has no usemtl",
                _ => "a face has no material",
            };
            return Err(self.obj_error(
                &m.path,
                place.line(),
                &format!("{key}.material"),
                self.line(&m.mesh.span()),
                format!(
                    "{}{what}, and {key} has no `material` for such faces: add material = \"NAME\"",
                    place.prefix()
                ),
            ));
        }
        Ok(())
    }

    /// Passes on the reader's warnings and warns of skipped elements.
    fn warn_mesh_contents(&mut self, m: &MeshFile<'_>) {
        let span = m.file_span();
        for (place, w) in &m.imported.warnings {
            let at = place.in_file(&m.path);
            self.warn(&span, &m.file_key, format!("{at}: {w}"));
        }
        if m.imported.skipped_elements > 0 {
            self.warn(
                &span,
                &m.file_key,
                format!(
                    "{}: skipped {} point/line elements (fewer than 3 vertices)",
                    m.path.display(),
                    m.imported.skipped_elements
                ),
            );
        }
    }

    /// The file's triangles, placed, with their material ids.
    fn place_triangles(
        &self,
        m: &MeshFile<'_>,
        materials: &Materials,
        default: Option<MaterialId>,
    ) -> Result<Triangles> {
        let mut triangles = Vec::new();
        for (name, group) in &m.imported.groups {
            let id = match name {
                Some(name) => materials.ids[name],
                None => default
                    .expect("checked above: faces without a material have a default material"),
            };
            for tri in group {
                let tri = tri.map(|p| m.placement.apply(p));
                if !tri.iter().all(|v| v.is_finite()) {
                    return Err(self.invalid(
                        &m.mesh.span(),
                        &m.key,
                        "a vertex is not finite after scale, rotate_z and translate",
                    ));
                }
                triangles.push((tri, id));
            }
        }
        Ok(triangles)
    }
}

/// A grid from the file, placed like its geometry (normals only rotated).
fn place_grid(g: &Grid, placement: &Placement) -> Grid {
    let points = g
        .points()
        .into_iter()
        .map(|(p, n)| (placement.apply(p), placement.rotate(n)))
        .collect();
    Grid {
        name: g.name.clone(),
        layout: GridLayout::Points(points),
    }
}

/// `at meshes[0]: message` or `message`.
fn problem_text(p: &ImportProblem) -> String {
    format!("{}{}", p.place.prefix(), p.message)
}
