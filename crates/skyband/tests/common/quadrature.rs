//! Gauss–Legendre rules of the tests' own references (written here, not
//! the engine's).

use std::f64::consts::PI;

/// Gauss–Legendre nodes and weights on [-1, 1] (Newton iteration on P_n).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            // p1 = P_n(z), p0 = P_{n-1}(z)
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

/// ∫ du / (a² + u²)² from u₀ to u₁, closed form (a² = `a2` > 0): the
/// integral across a strip of h² / r⁴ for a point at height h above a
/// plane, a² being h² plus the squared offset along the strip.
pub fn inverse_square_squared(a2: f64, u0: f64, u1: f64) -> f64 {
    let a = a2.sqrt();
    let f = |u: f64| u / (2.0 * a2 * (a2 + u * u)) + (u / a).atan() / (2.0 * a2 * a);
    f(u1) - f(u0)
}
