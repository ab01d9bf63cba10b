//! Climate-based annual daylight: what every sensor sees computed once,
//! independent of the sky, then every hour of a year as a cheap product with
//! that hour's sky and sun (docs/annual.md).
//!
//! * [`sky_grid`]: the grid of sky directions between the sensors' sample
//!   directions and the hourly skies;
//! * [`coefficients`]: per sensor, the weight of each grid node's luminance
//!   (the sky seen directly and by interreflection), of the ground's
//!   luminance, and of each node side's direct sun (reflected sun);
//! * [`hourly`]: the product with one hour's sky and sun, with the direct
//!   sun on the sensor by an exact shadow ray at the hour's sun position.
//!
//! The metrics of the hourly results (sDA, ASE, UDI, EN 17037 …) are in
//! [`crate::analysis`].

pub mod coefficients;
pub mod ground_sun;
pub mod hourly;
pub mod sky_grid;
pub mod sun_ray;
pub mod surface_sun;

pub use coefficients::{Coefficients, SurfaceViews};
pub use hourly::{HourLight, HourlyResults};
pub use sky_grid::SkyGrid;
