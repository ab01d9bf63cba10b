//! Integrals along a sample line and across bands.
//!
//! Along the line of plane δ the illuminance density is
//! `∫ L(ω(α, δ)) sin²α dα` (docs/method.md, "Frame and parametrisation"). For the uniform and CIE overcast skies
//! it has a closed form (docs/formulas.md §1.3); other
//! skies are integrated by Gauss–Legendre over pieces no longer than
//! [`MAX_GL_PIECE_RAD`], split where the line passes closest to the sun so the
//! circumsolar peak sits on a piece boundary.
//!
//! Across planes, `E = ∫₀^π G(δ) sin δ dδ`; each band is integrated by fitting
//! G with the quadratic through its two edge planes and its middle plane and
//! integrating that against sin δ exactly ([`band_weights`]). An unobstructed
//! uniform sky is therefore exact for any number of bands.

use crate::math;
use glam::DVec3;

use crate::bands::frame::Frame;
use crate::sky::{ClosedForm, Sky};

/// Longest α piece integrated by one Gauss–Legendre rule (radians).
pub const MAX_GL_PIECE_RAD: f64 = std::f64::consts::FRAC_PI_4;
/// Gauss–Legendre order per piece along the sample line.
pub const GL_ORDER_ALPHA: usize = 8;

/// F(α) = ∫₀^α sin²t dt = (α − sin α cos α)/2 (paper eq. 3).
#[inline]
pub fn sin2_integral(alpha: f64) -> f64 {
    let (s, c) = math::sin_cos(alpha);
    0.5 * (alpha - s * c)
}

/// H(α) = ∫₀^α sin³t dt = 2/3 − cos α + cos³α/3.
#[inline]
pub fn sin3_integral(alpha: f64) -> f64 {
    let c = math::cos(alpha);
    2.0 / 3.0 - c + c * c * c / 3.0
}

/// Precomputed Gauss–Legendre rule on [−1, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct GaussRule {
    pub nodes: Vec<f64>,
    pub weights: Vec<f64>,
}

impl GaussRule {
    pub fn new(order: usize) -> Self {
        let (nodes, weights) = crate::sky::quadrature::gauss_legendre(order);
        Self { nodes, weights }
    }

    /// ∫_a^b f.
    #[inline]
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let h = 0.5 * (b - a);
        let m = 0.5 * (a + b);
        let mut sum = 0.0;
        for (x, w) in self.nodes.iter().zip(&self.weights) {
            sum += w * f(m + h * x);
        }
        sum * h
    }
}

/// Integrates the sky along one sample line.
#[derive(Clone, Debug)]
pub struct LineIntegrator<'a> {
    sky: &'a Sky,
    rule: &'a GaussRule,
    /// Sun direction, when the sky's distribution depends on it.
    sun: Option<DVec3>,
}

impl<'a> LineIntegrator<'a> {
    pub fn new(sky: &'a Sky, rule: &'a GaussRule) -> Self {
        let sun = sky.model().sun().map(|s| s.direction());
        Self { sky, rule, sun }
    }

    /// `∫_{α0}^{α1} f(α) dα` by Gauss–Legendre over pieces no longer than
    /// [`MAX_GL_PIECE_RAD`].
    pub fn pieces(&self, alpha0: f64, alpha1: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let n = ((alpha1 - alpha0) / MAX_GL_PIECE_RAD).ceil().max(1.0) as usize;
        let step = (alpha1 - alpha0) / n as f64;
        (0..n)
            .map(|k| {
                let a = alpha0 + step * k as f64;
                self.rule.integrate(a, a + step, &mut f)
            })
            .sum()
    }

    /// The nodes and weights of [`Self::pieces`]: calls `f(α, w)` for each node.
    pub fn for_nodes(&self, alpha0: f64, alpha1: f64, mut f: impl FnMut(f64, f64)) {
        let n = ((alpha1 - alpha0) / MAX_GL_PIECE_RAD).ceil().max(1.0) as usize;
        let step = (alpha1 - alpha0) / n as f64;
        for k in 0..n {
            let a = alpha0 + step * k as f64;
            let (h, m) = (0.5 * step, a + 0.5 * step);
            for (x, w) in self.rule.nodes.iter().zip(&self.rule.weights) {
                f(m + h * x, w * h);
            }
        }
    }

    /// `∫_{α0}^{α1} L_sky(ω(α, δ)) sin²α dα` (cd/m² · rad), for a plane that
    /// looks at the sky (V(δ)·Z ≥ 0). X is horizontal, so sin(altitude of ω) =
    /// sin α · (V·Z).
    pub fn sky(&self, frame: &Frame, delta: f64, alpha0: f64, alpha1: f64) -> f64 {
        let lz = self.sky.zenith_luminance_cd_m2();
        match self.sky.model().closed_form() {
            Some(ClosedForm::Uniform) => lz * (sin2_integral(alpha1) - sin2_integral(alpha0)),
            Some(ClosedForm::Overcast) => {
                // L = Lz (1 + 2 sin h)/3 with sin h = sin α (V·Z) (docs/formulas.md §1.3).
                let vz = frame.v(delta).z.max(0.0);
                lz / 3.0
                    * ((sin2_integral(alpha1) - sin2_integral(alpha0))
                        + 2.0 * vz * (sin3_integral(alpha1) - sin3_integral(alpha0)))
            }
            None => self.sky_quadrature(frame, delta, alpha0, alpha1),
        }
    }

    fn sky_quadrature(&self, frame: &Frame, delta: f64, alpha0: f64, alpha1: f64) -> f64 {
        let v = frame.v(delta);
        let x = frame.x;
        let mut bounds = [alpha0, alpha1, alpha1];
        let mut count = 2;
        if let Some(s) = self.sun {
            // α of the line's closest approach to the sun.
            let a = math::atan2(s.dot(v), s.dot(x));
            if a > alpha0 && a < alpha1 {
                bounds = [alpha0, a, alpha1];
                count = 3;
            }
        }
        let mut total = 0.0;
        for w in bounds[..count].windows(2) {
            let (lo, hi) = (w[0], w[1]);
            let pieces = ((hi - lo) / MAX_GL_PIECE_RAD).ceil().max(1.0) as usize;
            let step = (hi - lo) / pieces as f64;
            for k in 0..pieces {
                let (a, b) = (lo + step * k as f64, lo + step * (k + 1) as f64);
                total += self.rule.integrate(a, b, |alpha| {
                    let (sa, ca) = math::sin_cos(alpha);
                    self.sky.luminance_cd_m2(x * ca + v * sa) * sa * sa
                });
            }
        }
        total
    }
}

/// Below this half-width (radians) the band weights use the series of
/// ∫ t² cos t, whose closed form cancels badly.
const SERIES_HALF_WIDTH_RAD: f64 = 1e-2;

/// Weights (w_a, w_m, w_b) such that `w_a G(a) + w_m G(m) + w_b G(b)` is the
/// exact integral over [a, b] of `q(δ) sin δ`, where q is the quadratic
/// through (a, G(a)), (m, G(m)), (b, G(b)) and m = (a + b)/2.
pub fn band_weights(a: f64, b: f64) -> [f64; 3] {
    let h = 0.5 * (b - a);
    let m = 0.5 * (a + b);
    let (sm, cm) = math::sin_cos(m);
    let (sh, ch) = math::sin_cos(h);
    // Moments of t = δ − m against sin(m + t) over [−h, h].
    let m0 = 2.0 * sm * sh;
    let m1 = 2.0 * cm * (sh - h * ch);
    // ∫ t² cos t = 2h² sin h + 4h cos h − 4 sin h; for small h use the series
    // (2h³/3 − h⁵/5 + h⁷/84) to avoid cancellation.
    let t2c = if h < SERIES_HALF_WIDTH_RAD {
        let h2 = h * h;
        h * h2 * (2.0 / 3.0 - h2 / 5.0 + h2 * h2 / 84.0)
    } else {
        2.0 * h * h * sh + 4.0 * h * ch - 4.0 * sh
    };
    let m2 = sm * t2c;
    // q(t) = G_m + t (G_b − G_a)/(2h) + t² (G_a − 2 G_m + G_b)/(2h²).
    let c1 = m1 / (2.0 * h);
    let c2 = m2 / (2.0 * h * h);
    [-c1 + c2, m0 - 2.0 * c2, c1 + c2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_weights_integrate_quadratics_against_sine() {
        // Reference: a 64-point Gauss–Legendre rule, independent of the moments.
        let rule = GaussRule::new(64);
        for &(a, b) in &[
            (0.0, 0.1),
            (0.3, 1.2),
            (1.0, 1.0001),
            (2.0, std::f64::consts::PI),
        ] {
            let w = band_weights(a, b);
            let m = 0.5 * (a + b);
            for q in [|_: f64| 1.0, |t: f64| t, |t: f64| t * t - 0.5] {
                let exact = rule.integrate(a, b, |d| q(d) * math::sin(d));
                let approx = w[0] * q(a) + w[1] * q(m) + w[2] * q(b);
                assert!(
                    (exact - approx).abs() < 1e-13 * (1.0 + exact.abs()),
                    "{a} {b}: {exact} {approx}"
                );
            }
        }
    }

    #[test]
    fn line_integrals_match_closed_forms() {
        // The band-source integral of the uniform sky (paper eq. 3).
        assert!((sin2_integral(std::f64::consts::PI) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((sin3_integral(std::f64::consts::PI) - 4.0 / 3.0).abs() < 1e-15);
    }
}
