//! A scene ready for calculation: geometry with its BVH, materials and the
//! ground's reflectance. The sky and sun are not part of it: they are an
//! input of each evaluation ([`crate::Daylight`], [`crate::Evaluator`]).
//!
//! ```
//! use skyband::{Daylight, Evaluator, Scene, geometry::Material, sky::{Sky, SkyModel, Normalisation}};
//! use glam::DVec3;
//! let mut b = Scene::builder();
//! let wall = b.material(Material::opaque("wall", 0.5));
//! // A tall wall north of the origin blocks the northern half of the sky.
//! b.triangle([DVec3::new(-1e3, 1.0, 0.0), DVec3::new(1e3, 1.0, 0.0), DVec3::new(1e3, 1.0, 1e4)], wall);
//! b.triangle([DVec3::new(-1e3, 1.0, 0.0), DVec3::new(1e3, 1.0, 1e4), DVec3::new(-1e3, 1.0, 1e4)], wall);
//! let scene = b.build().unwrap();
//! let sky = Sky::new(SkyModel::uniform(), Normalisation::ZenithLuminance(1000.0), None).unwrap();
//! let daylight = Daylight::new(sky, None);
//! let e = Evaluator::new(&scene, &daylight).illuminance(DVec3::ZERO, DVec3::Z);
//! assert!((e.sky_lux / (std::f64::consts::PI * 1000.0) - 0.5).abs() < 2e-3);
//! ```

use glam::DVec3;

use crate::geometry::closed::{self, Shell};
use crate::geometry::{BackFaces, Bvh, Material, MaterialId, MaterialKind, Triangle, TriangleMesh};

/// Default ground reflectance when a scene gives none (Radiance's gensky default).
pub const DEFAULT_GROUND_REFLECTANCE: f64 = 0.2;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SceneError {
    #[error("triangle {index} has a non-finite coordinate")]
    NonFiniteTriangle { index: usize },
    #[error(
        "triangle {index} refers to material {material}, but there are only {count} materials"
    )]
    UnknownMaterial {
        index: usize,
        material: MaterialId,
        count: usize,
    },
    #[error("ground reflectance {0} is outside [0, 1]")]
    GroundReflectance(f64),
    #[error("{0}")]
    Invalid(String),
}

/// Collects materials and triangles, then builds the BVH.
#[derive(Clone, Debug)]
pub struct SceneBuilder {
    ground_reflectance: f64,
    materials: Vec<Material>,
    triangles: Vec<Triangle>,
}

impl SceneBuilder {
    /// Adds a material and returns its id.
    pub fn material(&mut self, material: Material) -> MaterialId {
        self.materials.push(material);
        (self.materials.len() - 1) as MaterialId
    }

    /// Adds one triangle (any winding).
    pub fn triangle(&mut self, vertices: [DVec3; 3], material: MaterialId) -> &mut Self {
        self.triangles.push(Triangle::new(
            vertices[0],
            vertices[1],
            vertices[2],
            material,
        ));
        self
    }

    pub fn ground_reflectance(&mut self, reflectance: f64) -> &mut Self {
        self.ground_reflectance = reflectance;
        self
    }

    /// Validates, drops degenerate and opening triangles, and builds the BVH.
    pub fn build(&self) -> Result<Scene, SceneError> {
        if !(0.0..=1.0).contains(&self.ground_reflectance) {
            return Err(SceneError::GroundReflectance(self.ground_reflectance));
        }
        let mut kept = Vec::with_capacity(self.triangles.len());
        let mut degenerate = 0;
        for (index, t) in self.triangles.iter().enumerate() {
            if !t.is_finite() {
                return Err(SceneError::NonFiniteTriangle { index });
            }
            let Some(m) = self.materials.get(t.material as usize) else {
                return Err(SceneError::UnknownMaterial {
                    index,
                    material: t.material,
                    count: self.materials.len(),
                });
            };
            if matches!(m.kind, MaterialKind::Opening) {
                continue;
            }
            if t.is_degenerate() {
                degenerate += 1;
                continue;
            }
            kept.push(*t);
        }
        let mesh = TriangleMesh { triangles: kept };
        let bvh = Bvh::build(&mesh.triangles);
        let free_edges = crate::geometry::edges::free_edge_masks(&mesh.triangles, &self.materials);
        let opaque: Vec<bool> = mesh
            .triangles
            .iter()
            .map(|t| {
                matches!(
                    self.materials[t.material as usize].kind,
                    MaterialKind::Opaque
                )
            })
            .collect();
        let shells = closed::shells(&mesh.triangles, &opaque);
        let back_faces = BackFaces::new(&mesh.triangles, &shells);
        Ok(Scene {
            opaque,
            shells,
            back_faces,
            ground_reflectance: self.ground_reflectance,
            materials: self.materials.clone(),
            mesh,
            bvh,
            free_edges,
            dropped_degenerate: degenerate,
        })
    }
}

/// Illuminance at one calculation point, split into its parts (lux).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Illuminance {
    /// All light but direct sun: sky, ground and (with interreflection) surfaces.
    pub sky_lux: f64,
    /// The part of `sky_lux` that comes from the ground below the horizon.
    pub ground_lux: f64,
    /// The part of `sky_lux` reflected by the scene's surfaces (interreflection).
    pub interreflected_lux: f64,
    /// Direct sun, after shadowing.
    pub sun_lux: f64,
    /// `sky_lux + sun_lux`.
    pub total_lux: f64,
    /// 100 · sky_lux / E_h,sky (docs/conventions.md, "Daylight factor"), percent.
    pub daylight_factor: f64,
}

impl Illuminance {
    /// Names of the result columns, in order: the CSV columns of `skyband
    /// points` / `skyband grid` and the keys of the Python results (docs/conventions.md, "Result columns").
    pub const COLUMNS: [&'static str; 6] = [
        "sky_lux",
        "ground_lux",
        "interreflected_lux",
        "sun_lux",
        "total_lux",
        "daylight_factor",
    ];

    /// The values in the order of [`Self::COLUMNS`].
    pub fn values(&self) -> [f64; 6] {
        [
            self.sky_lux,
            self.ground_lux,
            self.interreflected_lux,
            self.sun_lux,
            self.total_lux,
            self.daylight_factor,
        ]
    }

    /// The first column whose value is infinite or NaN, with that value, if
    /// any. The engine
    /// computes in f64 and the inputs it accepts keep every result finite
    /// (docs/reliability.md, "Non-finite results"); callers refuse to write
    /// a result that is not, rather than print NaN.
    pub fn non_finite_column(&self) -> Option<(&'static str, f64)> {
        Self::COLUMNS
            .into_iter()
            .zip(self.values())
            .find(|(_, v)| !v.is_finite())
    }
}

/// A scene ready for calculation: triangles, materials, BVH and the ground's
/// reflectance. Immutable and `Send + Sync`; share it behind an `Arc`.
#[derive(Clone, Debug)]
pub struct Scene {
    ground_reflectance: f64,
    materials: Vec<Material>,
    mesh: TriangleMesh,
    bvh: Bvh,
    /// Per triangle, which of its edges are free
    /// ([`crate::geometry::edges::free_edge_masks`]).
    free_edges: Vec<u8>,
    /// Per triangle, whether its material is opaque.
    opaque: Vec<bool>,
    /// Per triangle, its closed opaque shell, if any
    /// ([`crate::geometry::closed::shells`]).
    shells: Vec<Option<Shell>>,
    /// The shells' back faces, for the band kernel to skip.
    back_faces: BackFaces,
    dropped_degenerate: usize,
}

impl Scene {
    pub fn builder() -> SceneBuilder {
        SceneBuilder {
            ground_reflectance: DEFAULT_GROUND_REFLECTANCE,
            materials: Vec::new(),
            triangles: Vec::new(),
        }
    }

    pub fn ground_reflectance(&self) -> f64 {
        self.ground_reflectance
    }
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }
    pub fn triangles(&self) -> &[Triangle] {
        &self.mesh.triangles
    }
    /// Per triangle, a mask of its free edges (bit e for edge e), in the
    /// order of [`Self::triangles`].
    pub fn free_edges(&self) -> &[u8] {
        &self.free_edges
    }
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }
    /// Per triangle, whether its material is opaque (not glass).
    pub fn opaque(&self) -> &[bool] {
        &self.opaque
    }
    /// Per triangle, the closed opaque shell it belongs to, if any.
    pub fn shells(&self) -> &[Option<Shell>] {
        &self.shells
    }
    /// The back faces of the closed shells ([`BackFaces`]).
    pub fn back_faces(&self) -> &BackFaces {
        &self.back_faces
    }

    /// How many degenerate (zero-area) triangles `build` dropped.
    pub fn dropped_degenerate(&self) -> usize {
        self.dropped_degenerate
    }

    /// Transmittance along the ray from `origin` in the unit direction `dir`
    /// to infinity: 0 behind an opaque surface, the product of the glazings'
    /// angular transmittances otherwise.
    pub fn transmittance_to_infinity(&self, origin: DVec3, dir: DVec3) -> f64 {
        self.transmittance_to(origin, dir, f64::INFINITY)
    }

    /// Transmittance along the ray from `origin` in the unit direction `dir`
    /// over the distance `t_max_m`, as [`Self::transmittance_to_infinity`].
    pub fn transmittance_to(&self, origin: DVec3, dir: DVec3, t_max_m: f64) -> f64 {
        self.bvh
            .transmittance(&self.mesh.triangles, &self.materials, origin, dir, t_max_m)
    }
}
