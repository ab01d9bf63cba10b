//! The calculation settings of a study: band layout and refinement, and
//! whether (and how finely) light reflected between surfaces is solved.
//! The defaults meet the accuracy targets; nobody has to tune them.

use crate::bands::BandSettings;
use crate::radiosity::{self, GroundModel, Radiosity};
use crate::{Daylight, Scene};

/// Settings of a calculation, as a scene file's `[settings]` and
/// `[ground]` tables give them. The default is the physically complete
/// answer: interreflection on, the ground lit as it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The sample-plane bands of the kernel (exact results by default).
    pub bands: BandSettings,
    /// Light reflected between surfaces (radiosity, [`crate::radiosity`]);
    /// off, the sky and ground components alone (the ground uniform).
    pub interreflection: bool,
    /// Patch size for interreflection, metres (default: a tenth of the
    /// diagonal of each surface's neighbourhood, [`crate::radiosity::neighbourhoods`]).
    pub patch_size_m: Option<f64>,
    /// How the ground is lit when interreflection is on.
    pub ground: GroundModel,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            bands: BandSettings::default(),
            interreflection: true,
            patch_size_m: None,
            ground: GroundModel::Lit,
        }
    }
}

impl Settings {
    /// Checks the values a builder cannot type-check: a given patch size
    /// must be a positive length.
    pub fn validate(&self) -> Result<(), crate::SceneError> {
        if let Some(size) = self.patch_size_m {
            if !(size.is_finite() && size > 0.0) {
                return Err(crate::SceneError::Invalid(format!(
                    "patch size {size} must be a positive length"
                )));
            }
        }
        Ok(())
    }

    /// The interreflection of `scene` under `daylight` when these settings
    /// ask for it (`None` otherwise): the explicit, sky-aware solve step.
    pub fn solve_interreflection(
        &self,
        scene: &Scene,
        daylight: &Daylight,
        progress: radiosity::Progress<'_>,
    ) -> Option<Radiosity> {
        self.interreflection.then(|| {
            Radiosity::solve(
                scene,
                daylight,
                self.patch_size_m,
                self.bands,
                self.ground,
                progress,
            )
        })
    }
}
