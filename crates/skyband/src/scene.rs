//! A scene ready for calculation: geometry with its BVH, materials, sky, sun,
//! ground and settings; and the per-point illuminance query.
//!
//! ```
//! use skyband::{Scene, geometry::Material, sky::{Sky, SkyModel, Normalisation}};
//! use glam::DVec3;
//! let sky = Sky::new(SkyModel::uniform(), Normalisation::ZenithLuminance(1000.0), None).unwrap();
//! let mut b = Scene::builder(sky);
//! let wall = b.material(Material::opaque("wall", 0.5));
//! // A tall wall north of the origin blocks the northern half of the sky.
//! b.triangle([DVec3::new(-1e3, 1.0, 0.0), DVec3::new(1e3, 1.0, 0.0), DVec3::new(1e3, 1.0, 1e4)], wall);
//! b.triangle([DVec3::new(-1e3, 1.0, 0.0), DVec3::new(1e3, 1.0, 1e4), DVec3::new(-1e3, 1.0, 1e4)], wall);
//! let scene = b.build().unwrap();
//! let e = scene.illuminance(DVec3::ZERO, DVec3::Z);
//! assert!((e.sky_lux / (std::f64::consts::PI * 1000.0) - 0.5).abs() < 2e-3);
//! ```

use glam::DVec3;

use crate::bands::{self, BandSettings};
use crate::geometry::{Bvh, Material, MaterialId, MaterialKind, Triangle, TriangleMesh};
use crate::radiosity::Radiosity;
use crate::sky::Sky;
use crate::sun::Sun;

/// Default ground reflectance when a scene gives none (Radiance's gensky default).
pub const DEFAULT_GROUND_REFLECTANCE: f64 = 0.2;

/// Engine settings. The defaults meet the accuracy targets; nobody has to tune them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Settings {
    pub bands: BandSettings,
    /// Light reflected between surfaces (radiosity, [`crate::radiosity`]).
    pub interreflection: bool,
    /// Patch size for interreflection, metres (default: a tenth of the
    /// scene's bounding-box diagonal).
    pub patch_size_m: Option<f64>,
}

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
    sky: Sky,
    sun: Option<Sun>,
    ground_reflectance: f64,
    materials: Vec<Material>,
    triangles: Vec<Triangle>,
    settings: Settings,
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

    pub fn sun(&mut self, sun: Option<Sun>) -> &mut Self {
        self.sun = sun;
        self
    }

    pub fn ground_reflectance(&mut self, reflectance: f64) -> &mut Self {
        self.ground_reflectance = reflectance;
        self
    }

    pub fn settings(&mut self, settings: Settings) -> &mut Self {
        self.settings = settings;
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
        if let Some(size) = self.settings.patch_size_m {
            if !(size.is_finite() && size > 0.0) {
                return Err(SceneError::Invalid(format!(
                    "patch size {size} must be a positive length"
                )));
            }
        }
        let mesh = TriangleMesh { triangles: kept };
        let bvh = Bvh::build(&mesh.triangles);
        let mut scene = Scene {
            sky: self.sky.clone(),
            sun: self.sun,
            ground_reflectance: self.ground_reflectance,
            materials: self.materials.clone(),
            mesh,
            bvh,
            settings: self.settings,
            dropped_degenerate: degenerate,
            radiosity: None,
        };
        if self.settings.interreflection {
            let size = self
                .settings
                .patch_size_m
                .unwrap_or_else(|| Radiosity::default_patch_size(&scene));
            scene.radiosity = Some(std::sync::Arc::new(Radiosity::solve(&scene, size)));
        }
        Ok(scene)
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
    /// 100 · sky_lux / E_h,sky (design §3), percent.
    pub daylight_factor: f64,
}

impl Illuminance {
    /// Names of the result columns, in order: the CSV columns of `skyband
    /// points` / `skyband grid` and the keys of the Python results (design §5).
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
}

/// A scene ready for calculation.
#[derive(Clone, Debug)]
pub struct Scene {
    sky: Sky,
    sun: Option<Sun>,
    ground_reflectance: f64,
    materials: Vec<Material>,
    mesh: TriangleMesh,
    bvh: Bvh,
    settings: Settings,
    dropped_degenerate: usize,
    radiosity: Option<std::sync::Arc<Radiosity>>,
}

impl Scene {
    pub fn builder(sky: Sky) -> SceneBuilder {
        SceneBuilder {
            sky,
            sun: None,
            ground_reflectance: DEFAULT_GROUND_REFLECTANCE,
            materials: Vec::new(),
            triangles: Vec::new(),
            settings: Settings::default(),
        }
    }

    pub fn sky(&self) -> &Sky {
        &self.sky
    }
    pub fn sun(&self) -> Option<&Sun> {
        self.sun.as_ref()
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
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }
    pub fn settings(&self) -> &Settings {
        &self.settings
    }
    /// The solved interreflection, when `settings.interreflection` is on.
    pub fn radiosity(&self) -> Option<&Radiosity> {
        self.radiosity.as_deref()
    }

    /// How many degenerate (zero-area) triangles `build` dropped.
    pub fn dropped_degenerate(&self) -> usize {
        self.dropped_degenerate
    }

    /// Global horizontal illuminance of the open site (sky plus sun), lux:
    /// what lights the infinite ground plane.
    pub fn global_horizontal_illuminance_lux(&self) -> f64 {
        self.sky.horizontal_illuminance_lux()
            + self.sun.map_or(0.0, |s| s.horizontal_illuminance_lux())
    }

    /// Luminance of the infinite uniform ground, ρ_g · E_gh / π (cd/m²).
    pub fn ground_luminance_cd_m2(&self) -> f64 {
        self.ground_reflectance * self.global_horizontal_illuminance_lux() / std::f64::consts::PI
    }

    /// Illuminance at point `p` on a surface of unit normal `normal`.
    pub fn illuminance(&self, p: DVec3, normal: DVec3) -> Illuminance {
        let diffuse = bands::diffuse_illuminance(self, p, normal);
        let sun_lux = self.direct_sun_lux(p, normal);
        let sky_lux = diffuse.sky_lux + diffuse.ground_lux + diffuse.surface_lux;
        Illuminance {
            sky_lux,
            ground_lux: diffuse.ground_lux,
            interreflected_lux: diffuse.surface_lux,
            sun_lux,
            total_lux: sky_lux + sun_lux,
            daylight_factor: 100.0 * sky_lux / self.sky.horizontal_illuminance_lux(),
        }
    }

    /// Illuminance at many points (in parallel on the current rayon pool).
    ///
    /// Each point is computed independently, so the result is the same bits
    /// at any thread count. `progress` is called with the number of points
    /// finished since its last call.
    pub fn illuminance_many(
        &self,
        points: &[(DVec3, DVec3)],
        progress: &(dyn Fn(usize) + Sync),
    ) -> Vec<Illuminance> {
        use rayon::prelude::*;
        /// Points per parallel work item (amortises scheduling and progress calls).
        const CHUNK_POINTS: usize = 64;
        let mut out = vec![Illuminance::default(); points.len()];
        out.par_chunks_mut(CHUNK_POINTS)
            .zip(points.par_chunks(CHUNK_POINTS))
            .for_each(|(o, p)| {
                for (slot, (pos, n)) in o.iter_mut().zip(p) {
                    *slot = self.illuminance(*pos, *n);
                }
                progress(p.len());
            });
        out
    }

    /// Direct sun at `p`, with a shadow ray through the BVH.
    pub fn direct_sun_lux(&self, p: DVec3, normal: DVec3) -> f64 {
        let Some(sun) = self.sun else { return 0.0 };
        let e = sun.unshadowed_illuminance_lux(normal);
        if e <= 0.0 {
            return 0.0;
        }
        let dir = sun.position.direction();
        let origin = p + normal * crate::bands::SURFACE_OFFSET_M;
        e * self.bvh.transmittance(
            &self.mesh.triangles,
            &self.materials,
            origin,
            dir,
            f64::INFINITY,
        )
    }
}
