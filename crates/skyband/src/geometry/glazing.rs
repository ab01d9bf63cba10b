//! Angular transmittance of clear glazing (docs/formulas.md §10).
//!
//! A pane is two Fresnel interfaces of refractive index n = 1.52 with bulk
//! absorption between them and incoherent inter-reflections; the absorption
//! is set so that the normal-incidence transmittance equals the material's
//! `transmittance`. For τ(0) = 0.88 this gives the table of docs/formulas.md §10:
//! 0.8800 (0°), 0.8755 (30°), 0.8599 (45°), 0.7999 (60°), 0.5774 (75°), 0.2189 (85°).
//!
//! ```toml
//! [materials.pane]
//! kind = "glass"
//! transmittance = 0.88    # at normal incidence
//! ```

use crate::math;

/// Refractive index of soda-lime glass (docs/formulas.md §10, the CIE 171 5.10 model).
pub const GLASS_REFRACTIVE_INDEX: f64 = 1.52;

/// The largest normal transmittance a non-absorbing pane can have,
/// (1 − R₀)/(1 + R₀) with R₀ = ((n − 1)/(n + 1))².
pub fn max_normal_transmittance() -> f64 {
    let r0 = normal_reflectance();
    (1.0 - r0) / (1.0 + r0)
}

fn normal_reflectance() -> f64 {
    let n = GLASS_REFRACTIVE_INDEX;
    ((n - 1.0) / (n + 1.0)).powi(2)
}

/// Transmittance of a pane of two interfaces with reflectance `r` each and
/// single-pass internal transmittance `t`, incoherent multiple reflections.
fn slab(r: f64, t: f64) -> f64 {
    (1.0 - r) * (1.0 - r) * t / (1.0 - r * r * t * t)
}

/// A pane's angular transmittance model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Glazing {
    /// Single-pass internal transmittance at normal incidence.
    internal: f64,
    /// Scale applied when the requested τ(0) exceeds a non-absorbing pane's.
    scale: f64,
}

impl Glazing {
    /// The model whose normal-incidence transmittance is `tau0` (0 < τ₀ ≤ 1).
    pub fn with_normal_transmittance(tau0: f64) -> Self {
        let r = normal_reflectance();
        let max = max_normal_transmittance();
        if tau0 >= max {
            // No absorption; scale the clear-pane curve up to τ₀.
            return Self {
                internal: 1.0,
                scale: tau0 / max,
            };
        }
        // τ₀ r² t² + (1 − r)² t − τ₀ = 0, the positive root.
        let a = tau0 * r * r;
        let b = (1.0 - r) * (1.0 - r);
        let t = (-b + (b * b + 4.0 * a * tau0).sqrt()) / (2.0 * a);
        Self {
            internal: t,
            scale: 1.0,
        }
    }

    /// Transmittance at incidence angle θ given as |cos θ|.
    pub fn transmittance(&self, cos_incidence: f64) -> f64 {
        let n = GLASS_REFRACTIVE_INDEX;
        let ci = cos_incidence.abs().clamp(0.0, 1.0);
        if ci <= 0.0 {
            return 0.0;
        }
        let si = (1.0 - ci * ci).sqrt();
        let st = si / n;
        let ct = (1.0 - st * st).sqrt();
        let rs = ((ci - n * ct) / (ci + n * ct)).powi(2);
        let rp = ((n * ci - ct) / (n * ci + ct)).powi(2);
        // Path length through the pane grows as 1/cos θ_t.
        let t = math::powf(self.internal, 1.0 / ct);
        self.scale * 0.5 * (slab(rs, t) + slab(rp, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/formulas.md §10, clear glass with τ(0°) = 0.88.
    #[test]
    fn matches_the_sheet_table() {
        let g = Glazing::with_normal_transmittance(0.88);
        for (deg, want) in [
            (0.0, 0.8800),
            (15.0, 0.8793),
            (30.0, 0.8755),
            (45.0, 0.8599),
            (60.0, 0.7999),
            (70.0, 0.6839),
            (75.0, 0.5774),
            (80.0, 0.4235),
            (85.0, 0.2189),
        ] {
            let got = g.transmittance(math::cos(f64::to_radians(deg)));
            assert!((got - want).abs() < 6e-5, "{deg}°: {got} vs {want}");
        }
        assert_eq!(g.transmittance(0.0), 0.0);
    }

    #[test]
    fn clear_pane_limit() {
        // The non-absorbing pane: (1 − R₀)/(1 + R₀) = 0.9183 for n = 1.52.
        assert!((max_normal_transmittance() - 0.91832).abs() < 1e-5);
        let g = Glazing::with_normal_transmittance(0.95);
        assert!((g.transmittance(1.0) - 0.95).abs() < 1e-12);
    }
}
