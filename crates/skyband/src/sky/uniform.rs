//! The uniform sky: the same luminance in every direction of the dome
//! (gensky `-u`; ISO 15469 type 5 is the same distribution).
//!
//! ```toml
//! [sky]
//! model = "uniform"
//! zenith_luminance = 5000.0   # cd/m²; this is the luminance everywhere
//! ```
//!
//! L/Lz = 1, so the unobstructed horizontal illuminance is exactly
//! Eh = π L (docs/formulas.md §1.2, §1.3 \[SEED eq 3\]; docs/method.md, "Bands") and a band of weight d
//! gives d·(π/2)·L; these closed forms are what
//! [`ClosedForm::Uniform`](super::ClosedForm::Uniform) stands for.

use std::f64::consts::PI;

/// Eh / L of the uniform sky: π (docs/formulas.md §1.2).
pub const HORIZONTAL_FACTOR: f64 = PI;

/// L/Lz of the uniform sky: 1 in every direction.
#[inline]
pub fn relative_luminance() -> f64 {
    1.0
}
