//! The band frame at a calculation point (docs/method.md, "Frame and parametrisation").
//!
//! X is a horizontal unit axis in the surface plane, `X = normalise(Z × N)`
//! (any horizontal axis when the surface is horizontal), `Y = N × X`. The
//! sample plane of tilt δ ∈ [0, π] contains P and X and is spanned by X and
//! `V(δ) = cos δ · Y + sin δ · N`; its sample line is
//! `ω(α, δ) = cos α · X + sin α · V(δ)`, α ∈ [0, π].

use crate::math;
use glam::DVec3;

/// Below this horizontal length of `Z × N` the surface counts as horizontal.
const HORIZONTAL_EPS: f64 = 1e-12;

/// Orthonormal frame (X, Y, N) at a point P.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub origin: DVec3,
    pub x: DVec3,
    pub y: DVec3,
    pub n: DVec3,
}

impl Frame {
    /// The frame at `origin` for the unit surface normal `normal`.
    pub fn at(origin: DVec3, normal: DVec3) -> Frame {
        let n = normal.normalize();
        let zx = DVec3::Z.cross(n);
        let x = if zx.length() > HORIZONTAL_EPS {
            zx.normalize()
        } else {
            DVec3::X
        };
        let y = n.cross(x);
        Frame { origin, x, y, n }
    }

    /// Coordinates of the world point `p` in the frame: (·X, ·Y, ·N) of p − P.
    #[inline]
    pub fn local(&self, p: DVec3) -> DVec3 {
        let d = p - self.origin;
        DVec3::new(d.dot(self.x), d.dot(self.y), d.dot(self.n))
    }

    /// The in-plane direction V(δ).
    #[inline]
    pub fn v(&self, delta: f64) -> DVec3 {
        let (s, c) = math::sin_cos(delta);
        self.y * c + self.n * s
    }

    /// The directions of the sample line of tilt δ, with its V computed
    /// once for the many α a quadrature asks for.
    #[inline]
    pub fn line(&self, delta: f64) -> LineDirections {
        LineDirections {
            x: self.x,
            v: self.v(delta),
        }
    }

    /// Tilt δ_h ∈ [0, π] of the sample plane that contains the horizon:
    /// planes with δ < δ_h look at the sky, beyond it at the ground. For a
    /// surface tilted β from horizontal, δ_h = π − β (docs/formulas.md §0).
    pub fn horizon_delta(&self) -> f64 {
        let beta = math::acos(self.n.z.clamp(-1.0, 1.0));
        std::f64::consts::PI - beta
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn frame_is_orthonormal_and_x_horizontal() {
        for n in [
            DVec3::Z,
            -DVec3::Z,
            DVec3::new(0.3, -0.5, 0.8).normalize(),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, -0.2, -0.9).normalize(),
        ] {
            let f = Frame::at(DVec3::ZERO, n);
            assert!(f.x.z.abs() < 1e-15);
            assert!((f.x.length() - 1.0).abs() < 1e-12 && (f.y.length() - 1.0).abs() < 1e-12);
            assert!(f.x.dot(f.y).abs() < 1e-12 && f.x.dot(f.n).abs() < 1e-12);
            // cos(ω, N) = sin α sin δ.
            let (a, d) = (1.1, 0.7);
            assert!((f.line(d).at(a).0.dot(f.n) - math::sin(a) * math::sin(d)).abs() < 1e-12);
            // The sample line at δ_h is horizontal.
            let dh = f.horizon_delta();
            assert!(f.v(dh).z.abs() < 1e-12, "{n:?}");
            if dh > 1e-3 {
                assert!(f.v(dh - 1e-3).z > 0.0);
            }
            if dh < PI - 1e-3 {
                assert!(f.v(dh + 1e-3).z < 0.0);
            }
        }
    }
}

/// The directions ω(α) = X cos α + V sin α of one sample line.
#[derive(Clone, Copy, Debug)]
pub struct LineDirections {
    x: DVec3,
    v: DVec3,
}

impl LineDirections {
    /// ω(α), with (sin α, cos α): one `sin_cos` for a quadrature node's
    /// direction, its depth along a segment and its sin²α weight.
    #[inline]
    pub fn at(&self, alpha: f64) -> (DVec3, [f64; 2]) {
        let (sa, ca) = math::sin_cos(alpha);
        (self.with([sa, ca]), [sa, ca])
    }

    /// ω at the α whose (sin α, cos α) are given.
    #[inline]
    pub fn with(&self, [sa, ca]: [f64; 2]) -> DVec3 {
        self.x * ca + self.v * sa
    }

    /// The tilt α of direction `d` in this plane (the inverse of
    /// [`Self::at`] for a direction in it).
    #[inline]
    pub fn alpha_of(&self, d: DVec3) -> f64 {
        math::atan2(d.dot(self.v), d.dot(self.x))
    }
}
