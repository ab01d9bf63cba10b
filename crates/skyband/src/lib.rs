//! # skyband — the band-source daylighting engine
//!
//! This crate computes how daylight falls on a triangle scene. It is the method
//! of Nishita & Nakamae, "Continuous tone representation of three-dimensional
//! objects illuminated by sky light" (SIGGRAPH 1986), generalised to arbitrary
//! triangle meshes and made exact where the paper approximates:
//!
//! * the sky is a dome of infinite radius; at a calculation point the dome is
//!   swept by *sample planes* that contain a horizontal axis of the receiving
//!   surface ([`bands`]);
//! * every triangle in front of the surface that a sample plane cuts leaves a
//!   segment in it; the nearest segment along each direction is what the point
//!   sees there (2-D hidden-line elimination), found through a BVH whose nodes
//!   are culled by the range of plane tilts they cover
//!   ([`geometry::plane_query`]);
//! * the visible intervals are integrated against the sky luminance
//!   ([`sky`]), the ground below the horizon (a uniform infinite plane), or the
//!   surface seen; the bands are refined where the scene changes between
//!   neighbouring sample planes, so the result converges without user tuning;
//! * direct sun is a parallel source with shadow rays ([`sun`]), the sun's
//!   position from a site and time by NREL's SPA ([`sun::position`]);
//! * images: camera, primary rays, anti-aliasing, interpolation of the
//!   diffuse illuminance under an error test, tone mapping ([`render`]).
//!
//! The data flow: a [`Scene`] (geometry, materials, BVH, ground
//! reflectance) is built once; a [`Daylight`] (sky and sun) is an input of
//! each evaluation; the interreflection for a daylight is an explicit step
//! ([`radiosity::Radiosity::solve`]); an [`Evaluator`] binds the three with
//! the band settings and answers queries. See docs/architecture.md.
//!
//! The engine knows nothing of files, terminals or Python: scene files live in
//! `skyband-scene`, the command line in `skyband-cli`.
//!
//! Conventions (docs/conventions.md): right-handed world, Z up, X east, Y north, metres;
//! azimuth in degrees clockwise from north; luminance in cd/m², illuminance in
//! lux.
//!
//! ```
//! use skyband::{Daylight, Evaluator, Scene, sky::{Sky, SkyModel, Normalisation}};
//! use glam::DVec3;
//! // Open ground under a CIE overcast sky of zenith luminance 1000 cd/m².
//! let scene = Scene::builder().build().unwrap();
//! let sky = Sky::new(SkyModel::cie_overcast(), Normalisation::ZenithLuminance(1000.0), None).unwrap();
//! let daylight = Daylight::new(sky, None);
//! let e = Evaluator::new(&scene, &daylight).illuminance(DVec3::ZERO, DVec3::Z);
//! // Unobstructed horizontal illuminance is 7π/9 · Lz (docs/formulas.md §1).
//! assert!((e.sky_lux / (7.0 * std::f64::consts::PI / 9.0 * 1000.0) - 1.0).abs() < 1e-6);
//! ```

// The elementary functions through `math` (clippy.toml).
#![deny(clippy::disallowed_methods)]

pub mod analysis;
pub mod annual;
pub mod bands;
pub mod daylight;
pub mod evaluator;
pub mod geometry;
pub mod math;
pub mod radiosity;
pub mod render;
pub mod scene;
mod sets;
pub mod settings;
pub mod sky;
pub mod sun;

pub use daylight::Daylight;
pub use evaluator::Evaluator;
pub use radiosity::GroundModel;
pub use scene::{Illuminance, Scene, SceneBuilder, SceneError};
pub use settings::Settings;
