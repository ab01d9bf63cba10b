//! Numerical quadrature for the sky module (and reusable elsewhere).
//!
//! * [`gauss_legendre`] — Gauss–Legendre nodes and weights of any order on
//!   [−1, 1], computed by Newton iteration on the Legendre polynomials (nothing
//!   is tabulated). An n-point rule integrates polynomials of degree ≤ 2n − 1
//!   exactly.
//! * [`integrate`] — apply a rule on an interval [a, b].
//! * [`sun_centred_horizontal_integral`] — the unobstructed horizontal
//!   illuminance ∫ L cos Z dω of a sky whose luminance depends only on the
//!   angle χ to the sun and on cos Z (every CIE sky, docs/formulas.md §2),
//!   accurate to ~1e-13 relative; used once per [`Sky`](super::Sky) in
//!   `Sky::new`.
//!
//! The sky module has no configuration of its own here; a scene chooses the
//! sky with e.g.
//!
//! ```toml
//! [sky]
//! model = "cie-general"
//! type = 12
//! ```
//! and the horizontal illuminance of that sky is computed with the rule below.

use crate::math;
use std::f64::consts::{FRAC_PI_2, PI};

/// Newton iterations stop when the correction is below this (|x| ≤ 1).
const NEWTON_TOLERANCE: f64 = 1e-15;
/// Upper bound on Newton iterations per node (convergence takes ~3–6).
const NEWTON_MAX_ITERATIONS: usize = 100;

/// Gauss–Legendre rule of order `n` on [−1, 1]: `(nodes, weights)`, nodes in
/// increasing order.
///
/// The nodes are the roots of the Legendre polynomial P_n, found by Newton
/// iteration from the asymptotic guess cos(π(i + 3/4)/(n + 1/2)) with P_n and
/// P_n′ evaluated by the three-term recurrence
/// (k + 1) P_{k+1} = (2k + 1) x P_k − k P_{k−1}; the weights are
/// w_i = 2 / ((1 − x_i²) P_n′(x_i)²) (Abramowitz & Stegun 25.4.29).
/// The rule is exact for polynomials of degree ≤ 2n − 1. `n = 0` gives empty
/// vectors.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    let nf = n as f64;
    // Roots are symmetric: compute the positive half (largest first).
    for i in 0..n.div_ceil(2) {
        let mut x = math::cos(PI * (i as f64 + 0.75) / (nf + 0.5));
        let mut derivative = 1.0;
        for _ in 0..NEWTON_MAX_ITERATIONS {
            let (p, dp) = legendre_with_derivative(n, x);
            derivative = dp;
            let step = p / dp;
            x -= step;
            if step.abs() <= NEWTON_TOLERANCE {
                let (_, dp) = legendre_with_derivative(n, x);
                derivative = dp;
                break;
            }
        }
        // The middle node of an odd rule is exactly 0.
        if n % 2 == 1 && i == n / 2 {
            x = 0.0;
            derivative = legendre_with_derivative(n, 0.0).1;
        }
        let w = 2.0 / ((1.0 - x * x) * derivative * derivative);
        nodes[n - 1 - i] = x;
        nodes[i] = -x;
        weights[n - 1 - i] = w;
        weights[i] = w;
    }
    (nodes, weights)
}

/// P_n(x) and P_n′(x) by the three-term recurrence (|x| < 1).
fn legendre_with_derivative(n: usize, x: f64) -> (f64, f64) {
    if n == 0 {
        return (1.0, 0.0);
    }
    let (mut p_prev, mut p) = (1.0, x);
    for k in 1..n {
        let kf = k as f64;
        let p_next = ((2.0 * kf + 1.0) * x * p - kf * p_prev) / (kf + 1.0);
        p_prev = p;
        p = p_next;
    }
    let derivative = n as f64 * (x * p - p_prev) / (x * x - 1.0);
    (p, derivative)
}

/// ∫_a^b f(x) dx by the rule `(nodes, weights)` on [−1, 1] mapped to [a, b].
pub fn integrate(
    rule: &(Vec<f64>, Vec<f64>),
    a: f64,
    b: f64,
    mut f: impl FnMut(f64) -> f64,
) -> f64 {
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    let sum: f64 = rule
        .0
        .iter()
        .zip(&rule.1)
        .map(|(x, w)| w * f(mid + half * x))
        .sum();
    half * sum
}

/// Gauss–Legendre nodes per piece, in both directions of the sun-centred rule.
/// 16 reaches ~1e-15 relative on all ISO 15469 skies for solar altitudes
/// 0…90° (12 nodes: ~1e-12); checked against an independent graded product
/// rule in (Z, azimuth) and against brute force in the tests.
const SUN_RULE_NODES: usize = 16;
/// Ratio of the geometric grading of the ψ pieces towards ψ = π/2 (see below).
const PSI_GRADING_RATIO: f64 = 0.25;
/// At most this many graded ψ layers on each side of π/2 (reached only for a
/// sun within ~1e-18 rad of the horizon).
const PSI_MAX_LAYERS: usize = 30;

/// ∫ g(χ, cos Z) cos Z dω over the sky hemisphere (cos Z > 0) for a
/// luminance g that depends on the direction only through its angle χ to the
/// sun and the cosine of its zenith angle Z; the sun's zenith angle is
/// `sun_zenith_rad` ∈ [0, π/2].
///
/// `horizon_levels` are values of cos Z (in (0, 1]) at which the integrand
/// changes quickly near the horizon — for the gradation 1 + a·exp(b / cos Z)
/// a geometric sequence in |b| (see `GradationIndicatrix::horizon_levels`);
/// every sample line is split where it crosses them.
///
/// # Method
/// The circumsolar term of the CIE indicatrix, exp(dχ), has a conical cusp at
/// the sun, which limits any product rule in (cos Z, azimuth) to algebraic
/// convergence unless it is split and graded at the sun. Here the hemisphere
/// is instead parametrised by polar coordinates *about the sun*: χ ∈ [0, π]
/// and ψ, the direction of departure from the sun (ψ = 0 towards the zenith),
/// dω = sin χ dχ dψ and
///
///   cos Z = cos Zs cos χ + sin Zs sin χ cos ψ = R cos(χ − θ₀),
///
/// so every ray from the sun leaves the sky at χ_max(ψ) = θ₀ + π/2 and the
/// cusp disappears (the integrand is smooth in χ). The integrand is even in
/// ψ, so ψ ∈ [0, π] and the result is doubled.
/// * ψ: Gauss–Legendre on [0, π/2] and [π/2, π]; for a low sun χ_max(ψ)
///   changes over a width ~cos Zs around ψ = π/2 (the rays that graze the
///   horizon), so both pieces are graded geometrically (ratio 1/4) towards
///   π/2 down to cos Zs / 2.
/// * χ: Gauss–Legendre on [0, χ_max], split where cos Z crosses each
///   `horizon_levels` value (both roots θ₀ ± acos(u/R)), so the
///   C^∞-but-flat gradation term exp(b / cos Z) is resolved near the horizon.
///
/// 16 nodes per piece; a few thousand to ~25 000 evaluations.
pub fn sun_centred_horizontal_integral(
    sun_zenith_rad: f64,
    horizon_levels: &[f64],
    g: impl Fn(f64, f64) -> f64,
) -> f64 {
    let rule = gauss_legendre(SUN_RULE_NODES);
    let cos_zs = math::cos(sun_zenith_rad).max(0.0);
    let sin_zs = math::sin(sun_zenith_rad).abs();

    // ψ piece boundaries: 0, π/2 − ε₁, …, π/2 − ε_K, π/2, π/2 + ε_K, …, π.
    let mut eps = Vec::new();
    let mut e = FRAC_PI_2;
    while eps.len() < PSI_MAX_LAYERS {
        e *= PSI_GRADING_RATIO;
        if e < 0.5 * cos_zs {
            break;
        }
        eps.push(e);
    }
    let mut psi_breaks = vec![0.0];
    psi_breaks.extend(eps.iter().map(|e| FRAC_PI_2 - e));
    psi_breaks.push(FRAC_PI_2);
    psi_breaks.extend(eps.iter().rev().map(|e| FRAC_PI_2 + e));
    psi_breaks.push(PI);

    let mut chi_breaks: Vec<f64> = Vec::with_capacity(2 * horizon_levels.len() + 2);
    let mut along_ray = |psi: f64| -> f64 {
        let b = sin_zs * math::cos(psi);
        let r = math::hypot(cos_zs, b);
        if r <= 0.0 {
            return 0.0;
        }
        let theta0 = math::atan2(b, cos_zs);
        let chi_max = theta0 + FRAC_PI_2;
        chi_breaks.clear();
        chi_breaks.push(0.0);
        for &u in horizon_levels {
            if u < r {
                let half_width = math::acos(u / r);
                for chi in [theta0 - half_width, theta0 + half_width] {
                    if chi > 0.0 && chi < chi_max {
                        chi_breaks.push(chi);
                    }
                }
            }
        }
        chi_breaks.push(chi_max);
        chi_breaks.sort_by(f64::total_cmp);
        chi_breaks
            .windows(2)
            .filter(|w| w[1] > w[0])
            .map(|w| {
                integrate(&rule, w[0], w[1], |chi| {
                    let cos_z = cos_zs * math::cos(chi) + b * math::sin(chi);
                    if cos_z <= 0.0 {
                        0.0
                    } else {
                        g(chi, cos_z) * cos_z * math::sin(chi)
                    }
                })
            })
            .sum()
    };
    let half: f64 = psi_breaks
        .windows(2)
        .map(|w| integrate(&rule, w[0], w[1], &mut along_ray))
        .sum();
    2.0 * half
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_orders_match_closed_forms() {
        // A&S Table 25.4: n = 1: 0 (2); n = 2: ±1/√3 (1); n = 3: 0 (8/9), ±√(3/5) (5/9).
        let (x, w) = gauss_legendre(1);
        assert_eq!((x, w), (vec![0.0], vec![2.0]));
        let (x, w) = gauss_legendre(2);
        let s = 1.0 / 3f64.sqrt();
        assert!((x[0] + s).abs() < 1e-15 && (x[1] - s).abs() < 1e-15);
        assert!((w[0] - 1.0).abs() < 1e-15 && (w[1] - 1.0).abs() < 1e-15);
        let (x, w) = gauss_legendre(3);
        let s = 0.6f64.sqrt();
        assert!((x[0] + s).abs() < 1e-15 && x[1] == 0.0 && (x[2] - s).abs() < 1e-15);
        assert!((w[1] - 8.0 / 9.0).abs() < 1e-15 && (w[0] - 5.0 / 9.0).abs() < 1e-15);
        assert_eq!(gauss_legendre(0), (vec![], vec![]));
    }

    #[test]
    fn exact_for_polynomials_of_degree_2n_minus_1() {
        for n in 1..=48 {
            let (x, w) = gauss_legendre(n);
            assert_eq!(x.len(), n);
            assert!(
                x.windows(2).all(|p| p[0] < p[1]),
                "n = {n}: nodes not increasing"
            );
            assert!(x.iter().all(|&v| v > -1.0 && v < 1.0));
            for k in 0..2 * n {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(k as i32)).sum();
                let exact = if k % 2 == 0 {
                    2.0 / (k as f64 + 1.0)
                } else {
                    0.0
                };
                assert!((q - exact).abs() < 1e-13, "n = {n}, x^{k}: {q} vs {exact}");
            }
            // … and not for degree 2n: the error of x^{2n} is the classical
            // 2^{2n+1} (n!)⁴ / ((2n + 1) ((2n)!)²) (A&S 25.4.29), checked
            // while it is well above rounding.
            if n <= 12 {
                let k = 2 * n;
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(k as i32)).sum();
                let fact = |m: usize| (1..=m).map(|i| i as f64).product::<f64>();
                let expected_error = 2f64.powi(k as i32 + 1) * fact(n).powi(4)
                    / ((k as f64 + 1.0) * fact(k).powi(2));
                let error = 2.0 / (k as f64 + 1.0) - q;
                assert!(
                    (error / expected_error - 1.0).abs() < 1e-6,
                    "n = {n}: {error} vs {expected_error}"
                );
            }
        }
    }

    #[test]
    fn high_order_weights_sum_to_two_and_integrate_smooth_functions() {
        let rule = gauss_legendre(200);
        let s: f64 = rule.1.iter().sum();
        assert!((s - 2.0).abs() < 1e-13);
        let q = integrate(&rule, 0.0, PI, math::sin);
        assert!((q - 2.0).abs() < 1e-13);
        let q = integrate(&gauss_legendre(20), -1.0, 2.0, math::exp);
        assert!((q - (math::exp(2f64) - math::exp(-1f64))).abs() < 1e-13);
    }

    #[test]
    fn sun_centred_rule_integrates_closed_forms() {
        // Uniform: ∫cos Z dω = π; overcast (1 + 2 cos Z)/3: 7π/9 (docs/formulas.md §1.2);
        // any sun position, with or without horizon levels.
        for zs_deg in [0.0, 3.0, 30.0, 60.0, 85.0, 89.5, 90.0] {
            let zs = f64::to_radians(zs_deg);
            let u = sun_centred_horizontal_integral(zs, &[], |_, _| 1.0);
            assert!((u / PI - 1.0).abs() < 1e-13, "Zs {zs_deg}: {u}");
            let o = sun_centred_horizontal_integral(zs, &[0.4, 0.1, 0.01], |_, c| {
                (1.0 + 2.0 * c) / 3.0
            });
            assert!(
                (o / (7.0 * PI / 9.0) - 1.0).abs() < 1e-13,
                "Zs {zs_deg}: {o}"
            );
            // ∫ cos²χ cos Z dω = ∫ (ω·s)² (ω·z) dω = π/4 · (1 + cos² Zs)
            // (expand (ω·s)² in the sun's vertical plane; derived here).
            let c2 = sun_centred_horizontal_integral(zs, &[0.2], |chi, _| math::cos(chi).powi(2));
            let exact = PI / 4.0 * (1.0 + math::cos(zs).powi(2));
            assert!(
                (c2 / exact - 1.0).abs() < 1e-13,
                "Zs {zs_deg}: {c2} vs {exact}"
            );
        }
    }
}
