//! The CIE traditional overcast sky (Moon & Spencer 1942, CIE 1955; gensky
//! `-c`; "type 16" of CIE 171:2006 and colour-science):
//!
//!   L(Z) = Lz (1 + 2 cos Z) / 3,
//!
//! brightest at the zenith, one third of it at the horizon, independent of
//! the sun (docs/formulas.md §1.1 \[SEED eq 5, EPLUS-DF, COLOUR\]).
//!
//! ```toml
//! [sky]
//! model = "cie-overcast"          # or model = "cie-general", type = 16
//! zenith_luminance = 8000.0       # cd/m²
//! ```
//!
//! Its band integrals have closed forms
//! ([`ClosedForm::Overcast`](super::ClosedForm::Overcast)); the whole dome
//! gives Eh = 7π/9 · Lz (docs/formulas.md §1.2). It is *not* ISO 15469 type 1, whose
//! gradation is 1 + 4 exp(−0.7 / cos Z) (Eh/Lz = 2.4495 vs 2.4435).

use std::f64::consts::PI;

/// Weight of the constant term, 1 in (1 + 2 cos Z)/3 (docs/formulas.md §1.1).
pub const CONSTANT_WEIGHT: f64 = 1.0;
/// Weight of the cos Z term, 2 in (1 + 2 cos Z)/3 (docs/formulas.md §1.1).
pub const COS_Z_WEIGHT: f64 = 2.0;
/// Sum of the weights: the zenith value, 3 (docs/formulas.md §1.1).
pub const ZENITH_SUM: f64 = CONSTANT_WEIGHT + COS_Z_WEIGHT;
/// Eh / Lz = 7π/9 = 2.443461 (docs/formulas.md §1.2).
pub const HORIZONTAL_FACTOR: f64 = 7.0 * PI / 9.0;

/// L/Lz = (1 + 2 cos Z)/3 for `cos_z` = the direction's z component; below
/// the horizon the horizon value 1/3 (the model is defined for cos Z ≥ 0).
#[inline]
pub fn relative_luminance(cos_z: f64) -> f64 {
    (CONSTANT_WEIGHT + COS_Z_WEIGHT * cos_z.max(0.0)) / ZENITH_SUM
}
