//! The whole scene file: every table checked in turn, the materials and the
//! geometry handed to the engine's scene builder, errors of the engine
//! traced back to the table that caused them.

use std::collections::{BTreeMap, HashMap};
use std::ops::Range;

use glam::DVec3;
use skyband::analysis::Grid;
use skyband::geometry::{Material, MaterialId, MaterialKind, Triangle};
use skyband::{Daylight, Scene, SceneBuilder, SceneError, Settings};

use super::materials::Materials;
use super::mesh::MeshFile;
use super::{Ctx, Result};
use crate::error::SceneFileError;
use crate::locate::key_segment;
use crate::model_frame::ModelFrame;
use crate::perez::{day_of_year, scene_sky_and_sun, At, PEREZ};
use crate::schema::SceneFile;
use crate::LoadedScene;

/// Where a run of the builder's triangles came from.
struct Origin {
    key: String,
    line: usize,
    /// Label for the degenerate-triangle warning.
    label: String,
    triangles: Range<usize>,
    degenerate: usize,
}

/// A sensor grid from a mesh file, with the index of its `[[mesh]]`.
type MeshGrid = (usize, Grid);

/// The scene builder, taking the geometry tables' triangles in order and
/// recording where each run came from.
struct Geometry {
    kinds: Vec<MaterialKind>,
    origins: Vec<Origin>,
    /// The triangles, added to the builder once the local origin is known.
    pending: Vec<([DVec3; 3], MaterialId)>,
    /// Patch cells the triangles ask for at the given patch size (limits).
    patch_cells: f64,
    patch_size_m: Option<f64>,
}

impl Geometry {
    fn add(
        &mut self,
        key: String,
        line: usize,
        label: String,
        triangles: Vec<([DVec3; 3], MaterialId)>,
    ) {
        let start = self.pending.len();
        let mut degenerate = 0;
        for (t, m) in triangles {
            let is_opening = matches!(self.kinds[m as usize], MaterialKind::Opening);
            if !is_opening && Triangle::new(t[0], t[1], t[2], m).is_degenerate() {
                degenerate += 1;
            }
            if let (false, Some(h)) = (is_opening, self.patch_size_m) {
                self.patch_cells += crate::limits::triangle_cells(&t, h);
            }
            self.pending.push((t, m));
        }
        self.origins.push(Origin {
            key,
            line,
            label,
            triangles: start..self.pending.len(),
            degenerate,
        });
    }
}

impl Ctx<'_> {
    pub(super) fn scene(&mut self, f: &SceneFile) -> Result<LoadedScene> {
        let Some(sky_table) = &f.sky else {
            return Err(SceneFileError::Invalid {
                file: self.file.to_path_buf(),
                line: 1,
                key: "sky".to_owned(),
                message: "missing [sky] table (every scene needs a sky, e.g. [sky] model = \"cie-overcast\")"
                    .to_owned(),
            });
        };
        let site = f.site.as_ref().map(|s| self.site(s)).transpose()?;
        let sun = self.sun(f.sun.as_ref(), site.as_ref())?;
        let (sky, sky_description, sun) = if sky_table.get_ref().model.get_ref() == PEREZ {
            let at = At {
                text: self.text,
                file: self.file,
            };
            let site_day = site
                .as_ref()
                .filter(|s| s.sun.is_some())
                .and_then(|s| s.time.as_ref())
                .map(|t| day_of_year(&t.utc));
            let sun_span = f
                .sun
                .as_ref()
                .and_then(|s| s.get_ref().direct_normal_illuminance.as_ref())
                .map(|e| e.span());
            scene_sky_and_sun(&at, sky_table, sun, site_day, sun_span, &mut self.warnings)?
        } else {
            let (sky, description) = self.sky(sky_table, sun.map(|(pos, _)| pos))?;
            (sky, description, sun)
        };
        let ground_reflectance = self.ground_reflectance(f.ground.as_ref())?;
        let mut settings = match &f.settings {
            Some(s) => self.settings(s.get_ref())?,
            None => Settings::default(),
        };
        settings.ground = self.ground_model(f.ground.as_ref())?;
        let orientation = self.orientation(f.orientation.as_ref())?;
        let camera = f
            .camera
            .as_ref()
            .map(|c| self.camera(c, orientation.up))
            .transpose()?;
        let render = f
            .render
            .as_ref()
            .map(|r| self.render_table(r))
            .transpose()?
            .unwrap_or_default();
        let mut grids = self.grids(&f.grid, &orientation)?;
        let annual = self.annual_table(f.annual.as_ref())?;
        let views = self.views(&f.view, orientation.up)?;

        let daylight = Daylight::new(sky, sun.and_then(|(_, sun)| sun));
        let mut builder = Scene::builder();
        builder.ground_reflectance(ground_reflectance);
        self.check_primitive_sizes(f)?;
        let (geometry, file_grids) = self.geometry(f, &mut builder, settings.patch_size_m)?;
        self.check_patches(geometry.patch_cells, f)?;
        // Turned into the sky's frame first, so that the local origin moves
        // the engine's x and y only (heights stay: the ground is z = 0).
        let turn = ModelFrame::new(orientation, DVec3::ZERO);
        let mut turned = geometry.pending;
        if !orientation.is_default() {
            for (t, _) in &mut turned {
                *t = t.map(|v| turn.point(v));
            }
        }
        let origin_m = if self.options.local_frame {
            crate::local_frame::local_origin(turned.iter().map(|(t, _)| t))
        } else {
            DVec3::ZERO
        };
        let frame = ModelFrame::new(orientation, origin_m);
        for (t, m) in turned {
            builder.triangle(t.map(|v| v - origin_m), m);
        }
        let origins = geometry.origins;
        let scene = settings
            .validate()
            .and_then(|()| builder.build())
            .map_err(|e| self.engine_error(e, &origins, f))?;
        self.warn_degenerate(&scene, &origins);
        if settings.interreflection && settings.ground == skyband::GroundModel::Lit {
            if let Some(z) = skyband::radiosity::ground::reaches_below_ground(&scene) {
                let (plane, depth) = if orientation.is_default() {
                    ("the ground plane z = 0", format!("to z = {z} m"))
                } else {
                    (
                        "the ground plane (height 0 along [orientation] up)",
                        format!("to a height of {z} m"),
                    )
                };
                self.warnings.push(format!(
                    "{}: the scene reaches below {plane} ({depth}), \
                     so its ground is the uniform plane, not lit as it is; \
                     model the ground at height 0 (docs/conventions.md)",
                    self.file.display()
                ));
            }
        }
        self.add_file_grids(&mut grids, file_grids, f)?;

        Ok(LoadedScene {
            scene: std::sync::Arc::new(scene),
            daylight,
            settings,
            camera,
            site,
            render,
            grids,
            annual,
            views,
            warnings: std::mem::take(&mut self.warnings),
            inputs: self.guard.take_inputs(),
            frame,
            source: self.file.to_path_buf(),
            base_dir: self.base_dir.to_path_buf(),
            sky_description,
        })
    }

    /// The materials, then the triangles of every `[[mesh]]`, `[[polygon]]`
    /// and `[[box]]`, in that order, into `builder`; the sensor grids the
    /// mesh files define.
    fn geometry(
        &mut self,
        f: &SceneFile,
        builder: &mut SceneBuilder,
        patch_size_m: Option<f64>,
    ) -> Result<(Geometry, Vec<MeshGrid>)> {
        let scene_materials = self.materials(&f.materials)?;
        let mut files = Vec::with_capacity(f.mesh.len());
        for (i, mesh) in f.mesh.iter().enumerate() {
            files.push(self.read_mesh(mesh, &format!("mesh[{i}]"))?);
        }
        let table = self.material_table(scene_materials, &files)?;
        let mut ids = HashMap::new();
        let mut kinds = Vec::new();
        for material in table.into_values() {
            ids.insert(material.name.clone(), builder.material(material.clone()));
            kinds.push(material.kind);
        }
        let materials = Materials { ids, kinds };
        let mut geometry = Geometry {
            kinds: materials.kinds.clone(),
            origins: Vec::new(),
            pending: Vec::new(),
            patch_cells: 0.0,
            patch_size_m,
        };
        let mut grids = Vec::new();
        for (i, (mesh, file)) in f.mesh.iter().zip(&files).enumerate() {
            let key = format!("mesh[{i}]");
            let line = self.line(&mesh.span());
            if let Some((label, triangles, mesh_grids)) = self.place_mesh(file, &materials)? {
                geometry.add(key, line, label, triangles);
                grids.extend(mesh_grids.into_iter().map(|g| (i, g)));
            }
        }
        for (i, polygon) in f.polygon.iter().enumerate() {
            let key = format!("polygon[{i}]");
            let line = self.line(&polygon.span());
            let triangles = self.polygon(polygon.get_ref(), &key, &materials)?;
            geometry.add(key.clone(), line, key, triangles);
        }
        for (i, b) in f.boxes.iter().enumerate() {
            let key = format!("box[{i}]");
            let line = self.line(&b.span());
            let triangles = self.cuboid(b.get_ref(), &key, &materials)?;
            geometry.add(key.clone(), line, key, triangles);
        }
        Ok((geometry, grids))
    }

    /// The scene's materials by name: those of `[materials.*]`, and those
    /// the mesh files define and use where the scene has none of that name
    /// (with the notes of their conversion as warnings). Two files may
    /// define a name alike, not differently.
    fn material_table(
        &mut self,
        scene: Vec<Material>,
        files: &[MeshFile<'_>],
    ) -> Result<BTreeMap<String, Material>> {
        let mut table: BTreeMap<String, Material> =
            scene.into_iter().map(|m| (m.name.clone(), m)).collect();
        let mut from_file: HashMap<String, String> = HashMap::new();
        for file in files {
            for (name, _) in &file.imported.used_materials {
                let in_scene = table.contains_key(name) && !from_file.contains_key(name);
                let Some(def) = file
                    .imported
                    .materials
                    .iter()
                    .find(|m| &m.material.name == name)
                else {
                    continue;
                };
                if in_scene {
                    continue;
                }
                let here = format!("{} ({})", file.path.display(), def.origin);
                if let Some(first) = from_file.get(name) {
                    if table[name] != def.material {
                        return Err(self.invalid(
                            &file.file_span(),
                            file.file_key(),
                            format!(
                                "material {name:?} is defined differently in {first} and in {here}: \
                                 define [materials.{}] in the scene to choose",
                                key_segment(name)
                            ),
                        ));
                    }
                    continue;
                }
                for (place, note) in &def.notes {
                    let w = format!("{}: {note}", place.in_file(&file.path));
                    self.warn(&file.file_span(), file.file_key(), w);
                }
                table.insert(name.clone(), def.material.clone());
                from_file.insert(name.clone(), here);
            }
        }
        Ok(table)
    }

    /// `dropped N degenerate triangles`, naming the tables they came from
    /// when the count adds up.
    fn warn_degenerate(&mut self, scene: &Scene, origins: &[Origin]) {
        let dropped = scene.dropped_degenerate();
        if dropped > 0 {
            let plural = if dropped == 1 { "" } else { "s" };
            let mut w = format!("dropped {dropped} degenerate triangle{plural} (zero area)");
            if origins.iter().map(|o| o.degenerate).sum::<usize>() == dropped {
                let parts: Vec<String> = origins
                    .iter()
                    .filter(|o| o.degenerate > 0)
                    .map(|o| format!("{} in {} at line {}", o.degenerate, o.label, o.line))
                    .collect();
                w.push_str(&format!(": {}", parts.join(", ")));
            }
            self.warnings.push(format!("{}: {w}", self.file.display()));
        }
    }

    /// The mesh files' sensor grids (with the index of their `[[mesh]]`)
    /// after the `[[grid]]` tables; names stay unique.
    fn add_file_grids(
        &self,
        grids: &mut Vec<Grid>,
        more: Vec<MeshGrid>,
        f: &SceneFile,
    ) -> Result<()> {
        for (i, g) in more {
            if grids.iter().any(|o| o.name == g.name) {
                return Err(self.invalid(
                    &f.mesh[i].get_ref().file.span(),
                    &format!("mesh[{i}].file"),
                    format!(
                        "the file's sensor grid \"{}\" has the name of another grid",
                        g.name
                    ),
                ));
            }
            grids.push(g);
        }
        Ok(())
    }

    fn engine_error(&self, e: SceneError, origins: &[Origin], f: &SceneFile) -> SceneFileError {
        let (line, key) = match &e {
            SceneError::NonFiniteTriangle { index } | SceneError::UnknownMaterial { index, .. } => {
                match origins.iter().find(|o| o.triangles.contains(index)) {
                    Some(o) => (Some(o.line), Some(o.key.clone())),
                    None => (None, None),
                }
            }
            SceneError::GroundReflectance(_) => match &f.ground {
                Some(g) => (
                    Some(self.line(&g.span())),
                    Some("ground.reflectance".to_owned()),
                ),
                None => (None, Some("ground.reflectance".to_owned())),
            },
            _ => (None, None),
        };
        SceneFileError::Engine {
            file: self.file.to_path_buf(),
            line,
            key,
            source: e,
        }
    }
}
