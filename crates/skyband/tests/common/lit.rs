//! A scene with the daylight and settings a scene file would give it: the
//! tests' shorthand for the engine's four steps (build the [`Scene`], make
//! the [`Daylight`], solve the interreflection when asked, evaluate with an
//! [`Evaluator`]).

use std::ops::{Deref, DerefMut};

use glam::DVec3;
use skyband::bands::{BandSettings, DiffuseParts};
use skyband::geometry::Triangle;
use skyband::radiosity::Radiosity;
use skyband::sky::Sky;
use skyband::sun::Sun;
use skyband::{Daylight, Evaluator, Illuminance, Scene, SceneBuilder, SceneError, Settings};

/// Collects geometry (through `Deref` to [`SceneBuilder`]), sun and settings.
pub struct LitBuilder {
    builder: SceneBuilder,
    sky: Sky,
    sun: Option<Sun>,
    settings: Settings,
}

/// A builder for a scene under `sky`, with the sky and ground components
/// alone (the tests of interreflection ask for it with [`LitBuilder::settings`]).
pub fn lit(sky: Sky) -> LitBuilder {
    LitBuilder {
        builder: Scene::builder(),
        sky,
        sun: None,
        settings: Settings {
            interreflection: false,
            ..Settings::default()
        },
    }
}

impl Deref for LitBuilder {
    type Target = SceneBuilder;
    fn deref(&self) -> &SceneBuilder {
        &self.builder
    }
}

impl DerefMut for LitBuilder {
    fn deref_mut(&mut self) -> &mut SceneBuilder {
        &mut self.builder
    }
}

impl LitBuilder {
    pub fn sun(&mut self, sun: Option<Sun>) -> &mut Self {
        self.sun = sun;
        self
    }

    pub fn settings(&mut self, settings: Settings) -> &mut Self {
        self.settings = settings;
        self
    }

    /// Builds the scene and, when the settings ask for it, solves the
    /// interreflection for the daylight.
    pub fn build(&self) -> Result<Lit, SceneError> {
        self.settings.validate()?;
        let scene = self.builder.build()?;
        let daylight = Daylight::new(self.sky.clone(), self.sun);
        let radiosity = self
            .settings
            .solve_interreflection(&scene, &daylight, &|_, _| {});
        Ok(Lit {
            scene,
            daylight,
            settings: self.settings,
            radiosity,
        })
    }
}

/// A built scene with its daylight, settings and interreflection.
pub struct Lit {
    pub scene: Scene,
    pub daylight: Daylight,
    pub settings: Settings,
    pub radiosity: Option<Radiosity>,
}

impl Lit {
    /// The evaluator with the settings' band settings.
    pub fn evaluator(&self) -> Evaluator<'_> {
        Evaluator::new(&self.scene, &self.daylight)
            .with_bands(self.settings.bands)
            .with_interreflection(self.radiosity.as_ref())
    }

    pub fn illuminance(&self, p: DVec3, n: DVec3) -> Illuminance {
        self.evaluator().illuminance(p, n)
    }

    pub fn illuminance_many(
        &self,
        points: &[(DVec3, DVec3)],
        progress: &(dyn Fn(usize) + Sync),
    ) -> Vec<Illuminance> {
        self.evaluator().illuminance_many(points, progress)
    }

    /// The diffuse parts with explicit band settings.
    pub fn diffuse_with(&self, p: DVec3, n: DVec3, bands: BandSettings) -> DiffuseParts {
        self.evaluator().with_bands(bands).diffuse(p, n)
    }

    pub fn sky(&self) -> &Sky {
        self.daylight.sky()
    }
    pub fn settings(&self) -> &Settings {
        &self.settings
    }
    pub fn radiosity(&self) -> Option<&Radiosity> {
        self.radiosity.as_ref()
    }
    pub fn triangles(&self) -> &[Triangle] {
        self.scene.triangles()
    }
}
