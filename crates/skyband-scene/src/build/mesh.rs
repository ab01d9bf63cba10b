//! `[[mesh]]`: a geometry file (Wavefront OBJ), placed by `scale`,
//! `rotate_z` and `translate`, its `usemtl` names looked up in the scene's
//! materials.

use std::path::{Path, PathBuf};

use glam::DVec3;
use skyband::geometry::MaterialId;
use toml::Spanned;

use super::materials::Materials;
use super::{Ctx, Result};
use crate::error::SceneFileError;
use crate::obj::{read_obj, ObjData};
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
        DVec3::new(
            p.x * self.cos - p.y * self.sin,
            p.x * self.sin + p.y * self.cos,
            p.z,
        ) + self.translate
    }
}

/// The `[[mesh]]` entry being read, for messages.
struct MeshAt<'m> {
    mesh: &'m Spanned<MeshTable>,
    key: &'m str,
    file_key: String,
    file_line: usize,
    path: PathBuf,
}

impl Ctx<'_> {
    /// The triangles of a `[[mesh]]`, or `None` when its OBJ file has no faces.
    pub(super) fn mesh(
        &mut self,
        mesh: &Spanned<MeshTable>,
        key: &str,
        materials: &Materials,
    ) -> Result<Option<(String, Triangles)>> {
        let t = mesh.get_ref();
        let file_key = format!("{key}.file");
        if t.file.get_ref().trim().is_empty() {
            return Err(self.invalid(&t.file.span(), &file_key, "empty file name"));
        }
        let default = t
            .material
            .as_ref()
            .map(|m| self.material_id(materials, m, &format!("{key}.material")))
            .transpose()?;
        let placement = self.placement(t, key)?;
        let at = MeshAt {
            mesh,
            key,
            file_line: self.line(&t.file.span()),
            file_key,
            path: self.base_dir.join(t.file.get_ref()),
        };
        let data = self.read_obj_file(&at)?;
        self.check_obj_materials(&at, &data, materials, default)?;
        if !self.warn_obj_contents(&at, &data) {
            return Ok(None);
        }
        let triangles = self.place_triangles(&at, &data, materials, default, &placement)?;
        let obj_name = t.file.get_ref().clone();
        Ok(Some((format!("{key} ({obj_name})"), triangles)))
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
        path: &Path,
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

    fn read_obj_file(&self, at: &MeshAt<'_>) -> Result<ObjData> {
        let bytes = std::fs::read(&at.path).map_err(|source| SceneFileError::ObjRead {
            file: self.file.to_path_buf(),
            line: at.file_line,
            key: at.file_key.clone(),
            obj: at.path.clone(),
            source,
        })?;
        // OBJ files are ASCII in practice; stray Latin-1 in comments or names
        // should not stop the load.
        let text = String::from_utf8_lossy(&bytes);
        read_obj(&text)
            .map_err(|p| self.obj_error(&at.path, p.line, &at.file_key, at.file_line, p.message))
    }

    /// Every `usemtl` name is a scene material, and faces without one have
    /// the mesh's default material.
    fn check_obj_materials(
        &self,
        at: &MeshAt<'_>,
        data: &ObjData,
        materials: &Materials,
        default: Option<MaterialId>,
    ) -> Result<()> {
        for (name, usemtl_line) in &data.used_materials {
            if !materials.ids.contains_key(name) {
                return Err(self.obj_error(
                    &at.path,
                    Some(*usemtl_line),
                    &at.file_key,
                    at.file_line,
                    materials.unknown(name, " in usemtl"),
                ));
            }
        }
        if let (Some(face_line), None) = (data.first_face_without_material, default) {
            let key = at.key;
            return Err(self.obj_error(
                &at.path,
                Some(face_line),
                &format!("{key}.material"),
                self.line(&at.mesh.span()),
                format!("a face has no usemtl, and {key} has no `material` for such faces: add material = \"NAME\""),
            ));
        }
        Ok(())
    }

    /// Warns of skipped elements and of a file with no faces; `false` when
    /// there are no faces.
    fn warn_obj_contents(&mut self, at: &MeshAt<'_>, data: &ObjData) -> bool {
        let span = at.mesh.get_ref().file.span();
        if data.skipped_elements > 0 {
            self.warn(
                &span,
                &at.file_key,
                format!(
                    "{}: skipped {} point/line elements (fewer than 3 vertices)",
                    at.path.display(),
                    data.skipped_elements
                ),
            );
        }
        if data.face_count == 0 {
            self.warn(
                &span,
                &at.file_key,
                format!("{} has no faces; nothing added", at.path.display()),
            );
            return false;
        }
        true
    }

    /// The file's triangles, placed, with their material ids.
    fn place_triangles(
        &self,
        at: &MeshAt<'_>,
        data: &ObjData,
        materials: &Materials,
        default: Option<MaterialId>,
        placement: &Placement,
    ) -> Result<Triangles> {
        let mut triangles = Vec::new();
        for (name, group) in &data.groups {
            let id = match name {
                Some(name) => materials.ids[name],
                None => {
                    default.expect("checked above: faces without usemtl have a default material")
                }
            };
            for tri in group {
                let tri = tri.map(|p| placement.apply(p));
                if !tri.iter().all(|v| v.is_finite()) {
                    return Err(self.invalid(
                        &at.mesh.span(),
                        at.key,
                        "a vertex is not finite after scale, rotate_z and translate",
                    ));
                }
                triangles.push((tri, id));
            }
        }
        Ok(triangles)
    }
}
