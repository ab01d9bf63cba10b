//! The elementary functions the engine uses, from the `libm` crate (a
//! pure-Rust port of musl's, within one unit in the last place), not from
//! the platform's C library (docs/architecture.md, "Elementary functions").
//!
//! Two reasons. Speed: the kernel takes a sine and a cosine at every
//! quadrature node, and glibc's `sincos` saves, sets and restores the
//! floating-point rounding mode on every call, which was more than half of
//! its cost (11 % of a radiosity solve's time; `libm::sincos` takes about
//! 60 % of glibc's time per call). Reproducibility: these results are the
//! same bits on every platform and C library, where `f64::sin` is whatever
//! the platform provides.
//!
//! Square roots stay `f64::sqrt` (IEEE 754 rounds them exactly everywhere).
//! The engine's code calls these, not the `f64` methods (the crate denies
//! `clippy::disallowed_methods` for them, `clippy.toml`).

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// sin x.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// tan x.
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// asin x, in [−π/2, π/2].
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// acos x, in [0, π].
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// atan x, in (−π/2, π/2).
#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// The angle of (x, y) from the x axis, in [−π, π] (`y.atan2(x)`).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// eˣ.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// ln x.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// log₁₀ x.
#[inline]
pub fn log10(x: f64) -> f64 {
    libm::log10(x)
}

/// xʸ.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// √(x² + y²) without overflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// ∛x.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the platform's functions (an independent implementation):
    /// within a few units in the last place over the engine's ranges.
    #[test]
    fn agrees_with_the_platform() {
        #[allow(clippy::disallowed_methods)]
        fn close(a: f64, b: f64) -> bool {
            (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
        }
        #[allow(clippy::disallowed_methods)]
        for i in 0..10_000 {
            let x = -7.0 + 14.0 * (i as f64 * 0.618_033_988_749_894_9).fract();
            let (s, c) = sin_cos(x);
            assert!(close(s, x.sin()) && close(c, x.cos()), "{x}");
            assert!(close(sin(x), x.sin()) && close(cos(x), x.cos()));
            assert!(close(atan2(x, 0.3), x.atan2(0.3)));
            assert!(close(exp(x), x.exp()));
            assert!(close(atan(x), x.atan()));
            let u = x / 7.0;
            assert!(close(asin(u), u.asin()) && close(acos(u), u.acos()));
            let y = x.abs() + 0.1;
            assert!(close(ln(y), y.ln()) && close(log10(y), y.log10()));
            assert!(close(powf(y, 1.7), y.powf(1.7)) && close(cbrt(x), x.cbrt()));
            assert!(close(hypot(x, 2.0), x.hypot(2.0)));
            if x.abs() < 1.5 {
                assert!(close(tan(x), x.tan()));
            }
        }
    }
}
