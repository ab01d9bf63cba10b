//! The one way to evaluate daylight at points: an [`Evaluator`] binds a
//! scene, the daylight of one instant, the interreflection solved for that
//! daylight (if any) and the band settings, and answers illuminance queries.
//!
//! Band settings come in presets ([`BandSettings::default`] for exact
//! results, [`BandSettings::for_images`], [`BandSettings::for_form_factors`]),
//! derived from whatever base the user's `[settings]` give. Scratch memory is
//! per thread and owned by the kernel: an evaluator is `Sync` and can be
//! shared by every worker of a parallel loop.
//!
//! ```
//! use skyband::{Daylight, Evaluator, Scene, sky::{Sky, SkyModel, Normalisation}};
//! use glam::DVec3;
//! let scene = Scene::builder().build().unwrap();
//! let sky = Sky::new(SkyModel::cie_overcast(), Normalisation::ZenithLuminance(1000.0), None).unwrap();
//! let daylight = Daylight::new(sky, None);
//! let e = Evaluator::new(&scene, &daylight).illuminance(DVec3::ZERO, DVec3::Z);
//! // Unobstructed horizontal illuminance is 7π/9 · Lz (docs/formulas.md §1).
//! assert!((e.sky_lux / (7.0 * std::f64::consts::PI / 9.0 * 1000.0) - 1.0).abs() < 1e-6);
//! ```

use glam::DVec3;

use crate::bands::{self, BandSettings, DiffuseParts, SkyView, SurfaceLuminance, SurfaceSample};
use crate::radiosity::Radiosity;
use crate::{Daylight, Illuminance, Scene};

/// A scene under one daylight, ready for queries.
#[derive(Clone, Copy)]
pub struct Evaluator<'a> {
    scene: &'a Scene,
    daylight: &'a Daylight,
    surfaces: Option<&'a dyn SurfaceLuminance>,
    bands: BandSettings,
    /// Whether recording runs list the open ground seen as samples.
    ground_samples: bool,
}

impl std::fmt::Debug for Evaluator<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Evaluator")
            .field("daylight", self.daylight)
            .field("interreflection", &self.surfaces.is_some())
            .field("bands", &self.bands)
            .finish_non_exhaustive()
    }
}

impl<'a> Evaluator<'a> {
    /// Sky, ground and sun on `scene`, exact band settings, no interreflection.
    pub fn new(scene: &'a Scene, daylight: &'a Daylight) -> Self {
        Evaluator {
            scene,
            daylight,
            surfaces: None,
            bands: BandSettings::default(),
            ground_samples: false,
        }
    }

    /// The same with these band settings.
    pub fn with_bands(self, bands: BandSettings) -> Self {
        Evaluator { bands, ..self }
    }

    /// The same with the light reflected by the scene's surfaces, as solved
    /// for this daylight ([`Radiosity::solve`]); `None` for none.
    pub fn with_interreflection(self, radiosity: Option<&'a Radiosity>) -> Self {
        self.with_surfaces(radiosity.map(|r| r as &dyn SurfaceLuminance))
    }

    /// The same, with recording runs ([`Self::surface_samples`],
    /// [`Self::record`]) listing the open ground they see as samples
    /// ([`bands::GROUND_SAMPLE`]) for a lit ground.
    pub fn with_ground_samples(self, ground_samples: bool) -> Self {
        Evaluator {
            ground_samples,
            ..self
        }
    }

    /// The same with any surface luminance (tests light rooms this way).
    pub fn with_surfaces(self, surfaces: Option<&'a dyn SurfaceLuminance>) -> Self {
        Evaluator { surfaces, ..self }
    }

    pub fn scene(&self) -> &'a Scene {
        self.scene
    }
    pub fn daylight(&self) -> &'a Daylight {
        self.daylight
    }
    pub fn bands(&self) -> BandSettings {
        self.bands
    }
    pub fn has_interreflection(&self) -> bool {
        self.surfaces.is_some()
    }

    /// Luminance of the infinite uniform ground, ρ_g · E_gh / π (cd/m²).
    pub fn ground_luminance_cd_m2(&self) -> f64 {
        self.daylight
            .ground_luminance_cd_m2(self.scene.ground_reflectance())
    }

    /// The diffuse illuminance at `p` on a surface of unit normal `normal`:
    /// sky, ground and (with interreflection) surfaces.
    pub fn diffuse(&self, p: DVec3, normal: DVec3) -> DiffuseParts {
        bands::diffuse(
            self.scene,
            self.daylight,
            self.surfaces,
            self.bands,
            p,
            normal,
        )
    }

    /// The diffuse illuminance from sky and ground at `p`, and the surface
    /// points it sees with their quadrature weights (appended to
    /// `samples`): the form factors of interreflection.
    pub fn surface_samples(
        &self,
        p: DVec3,
        normal: DVec3,
        samples: &mut Vec<SurfaceSample>,
    ) -> DiffuseParts {
        self.samples_cut_at(p, normal, samples, None)
    }

    /// As [`Self::surface_samples`], with the runs cut where the light of
    /// `surfaces` is not smooth (its cell edges and shadows' edges,
    /// [`SurfaceLuminance::cell_pieces`]).
    pub fn surface_samples_split(
        &self,
        p: DVec3,
        normal: DVec3,
        samples: &mut Vec<SurfaceSample>,
        surfaces: &dyn SurfaceLuminance,
    ) -> DiffuseParts {
        self.samples_cut_at(p, normal, samples, Some(surfaces))
    }

    fn samples_cut_at(
        &self,
        p: DVec3,
        normal: DVec3,
        samples: &mut Vec<SurfaceSample>,
        split: Option<&dyn SurfaceLuminance>,
    ) -> DiffuseParts {
        bands::surface_samples(
            self.scene,
            self.daylight,
            self.bands,
            p,
            normal,
            samples,
            self.ground_samples,
            split,
        )
    }

    /// As [`Self::surface_samples`], and what the point sees of the open sky
    /// and the ground (sample directions with weights that do not depend on
    /// the sky, [`SkyView`]), from the same kernel run: the daylight
    /// coefficients of annual runs.
    pub fn record(
        &self,
        p: DVec3,
        normal: DVec3,
        samples: &mut Vec<SurfaceSample>,
        open: &mut SkyView,
    ) -> DiffuseParts {
        bands::record(
            self.scene,
            self.daylight,
            self.bands,
            p,
            normal,
            samples,
            Some(open),
            self.ground_samples,
        )
    }

    /// Direct sun at `p`, with a shadow ray through the BVH.
    pub fn direct_sun_lux(&self, p: DVec3, normal: DVec3) -> f64 {
        let Some(sun) = self.daylight.sun() else {
            return 0.0;
        };
        let e = sun.unshadowed_illuminance_lux(normal);
        if e <= 0.0 {
            return 0.0;
        }
        let origin = p + normal * bands::SURFACE_OFFSET_M;
        e * self
            .scene
            .transmittance_to_infinity(origin, sun.position.direction())
    }

    /// Illuminance at point `p` on a surface of unit normal `normal`.
    pub fn illuminance(&self, p: DVec3, normal: DVec3) -> Illuminance {
        let diffuse = self.diffuse(p, normal);
        let sun_lux = self.direct_sun_lux(p, normal);
        let sky_lux = diffuse.sky_lux + diffuse.ground_lux + diffuse.surface_lux;
        Illuminance {
            sky_lux,
            ground_lux: diffuse.ground_lux,
            interreflected_lux: diffuse.surface_lux,
            sun_lux,
            total_lux: sky_lux + sun_lux,
            daylight_factor: 100.0 * sky_lux / self.daylight.sky_horizontal_illuminance_lux(),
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
        /// Most points per parallel work item (amortises scheduling and
        /// progress calls) ...
        const CHUNK_POINTS: usize = 64;
        /// ... and at least this many work items per thread, so that a
        /// few expensive points (a street in a city) still share the cores.
        const CHUNKS_PER_THREAD: usize = 4;
        let chunk = (points.len() / (CHUNKS_PER_THREAD * rayon::current_num_threads()))
            .clamp(1, CHUNK_POINTS);
        let mut out = vec![Illuminance::default(); points.len()];
        out.par_chunks_mut(chunk)
            .zip(points.par_chunks(chunk))
            .for_each(|(o, p)| {
                for (slot, (pos, n)) in o.iter_mut().zip(p) {
                    *slot = self.illuminance(*pos, *n);
                }
                progress(p.len());
            });
        out
    }
}
