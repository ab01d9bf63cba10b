//! Plane queries: which part of a box or a triangle a sample plane can
//! reach. At a calculation point with frame (X, Y, N) the sample planes
//! contain the axis X and are tilted by δ ∈ [0, π] from +Y towards N
//! (docs/method.md, "Frame and parametrisation"); in the frame's
//! coordinates a point (x, y, n) lies on the plane of tilt atan2(n, y), and
//! on that plane at the angle α = atan2(b, x), b = y cos δ + n sin δ.
//!
//! The ranges are conservative (they never leave out a plane or a direction
//! the geometry reaches) and free of trigonometry: they are given in
//! monotone pseudo angles ([`pseudo_angle`] for the tilt, [`pseudo_alpha`]
//! along a plane). The BVH walk that uses them is
//! [`super::Bvh::walk_front_to_back`]; the band kernel decides from them
//! which planes descend into a node (the paper's "existing range of each
//! object", made hierarchical).

use glam::DVec3;

/// Triangles whose vertices all lie within this distance of the receiving
/// plane (or behind it) cannot be seen from it (metres).
pub const COPLANAR_EPS_M: f64 = 1e-9;

/// [`pseudo_alpha`] along +X (α = 0) and along −X (α = π).
pub const PSEUDO_ALPHA_MIN: f64 = 0.0;
pub const PSEUDO_ALPHA_MAX: f64 = 2.0;

/// Monotone stand-in for α = atan2(b, a) ∈ [0, π] with b ≥ 0, free of
/// trigonometry: 0 along +X, 1 along V, 2 along −X.
#[inline]
pub fn pseudo_alpha(a: f64, b: f64) -> f64 {
    let d = a.abs() + b;
    if d <= 0.0 {
        0.0
    } else {
        1.0 - a / d
    }
}

/// Monotone stand-in for the tilt angle φ = atan2(n, y) ∈ [0, π] of a point
/// with n ≥ 0 (no trigonometry): 0 at +Y, 1 at +N, 2 at −Y.
#[inline]
pub fn pseudo_angle(y: f64, n: f64) -> f64 {
    let d = y.abs() + n;
    if d <= 0.0 {
        1.0
    } else {
        1.0 - y / d
    }
}

/// The whole tilt range [0, π] in pseudo tilt.
pub const FULL_RANGE: (f64, f64) = (0.0, 2.0);

/// Range of pseudo tilt covered by a node's box (corners in the point's
/// frame), or `None` when it lies wholly behind the surface. Conservative.
pub fn box_tilt_range(corners: &[DVec3; 8]) -> Option<(f64, f64)> {
    let (mut ymin, mut ymax, mut nmin, mut nmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut pts = [(0.0, 0.0); 8];
    for (k, c) in corners.iter().enumerate() {
        let (y, n) = (c.y, c.z);
        pts[k] = (y, n);
        ymin = ymin.min(y);
        ymax = ymax.max(y);
        nmin = nmin.min(n);
        nmax = nmax.max(n);
    }
    if nmax <= COPLANAR_EPS_M {
        return None;
    }
    if ymin <= 0.0 && ymax >= 0.0 && nmin <= 0.0 {
        return Some(FULL_RANGE);
    }
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for &(y, n) in &pts {
        if n >= 0.0 {
            let p = pseudo_angle(y, n);
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    if nmin < 0.0 {
        if ymin > 0.0 {
            lo = 0.0;
        } else {
            hi = 2.0;
        }
    }
    Some((lo, hi))
}

/// Range of pseudo angle α on the sample plane of tilt (cos δ, sin δ) that
/// a node's box (corners in the point's frame) can occupy in front of the
/// surface (b > 0), or `None` when it has no part there. `x_range` is the
/// corners' range along the tilt axis X (the same on every plane).
///
/// Conservative: the box's section lies inside the projection of its
/// corners; where that projection crosses b = 0 wholly on one side of P it
/// reaches α = 0 (or π) there and nowhere else, and where it crosses b = 0
/// on both sides it may cover every direction.
pub fn box_alpha_range(
    corners: &[DVec3; 8],
    (x_min, x_max): (f64, f64),
    cos_d: f64,
    sin_d: f64,
) -> Option<(f64, f64)> {
    let straddles = x_min <= 0.0 && x_max >= 0.0;
    let (mut alo, mut ahi) = (f64::MAX, f64::MIN);
    let mut behind = false;
    for c in corners {
        let b = c.y * cos_d + c.z * sin_d;
        if b <= 0.0 {
            if straddles {
                return Some((PSEUDO_ALPHA_MIN, PSEUDO_ALPHA_MAX));
            }
            behind = true;
            continue;
        }
        let p = pseudo_alpha(c.x, b);
        alo = alo.min(p);
        ahi = ahi.max(p);
    }
    if ahi < alo {
        return None; // wholly behind
    }
    if behind {
        if x_min > 0.0 {
            alo = PSEUDO_ALPHA_MIN;
        } else {
            ahi = PSEUDO_ALPHA_MAX;
        }
    }
    Some((alo, ahi))
}

/// Range of pseudo tilt covered by a triangle (local coordinates), or `None`
/// when it cannot be seen from the surface.
pub fn triangle_tilt_range(v: &[DVec3; 3]) -> Option<(f64, f64)> {
    let nmax = v[0].z.max(v[1].z).max(v[2].z);
    if nmax <= COPLANAR_EPS_M {
        return None;
    }
    // Does the (y, n) projection contain the origin (the X axis through P)?
    let cross = |a: DVec3, b: DVec3| a.y * b.z - a.z * b.y;
    let (c0, c1, c2) = (cross(v[0], v[1]), cross(v[1], v[2]), cross(v[2], v[0]));
    if (c0 >= 0.0 && c1 >= 0.0 && c2 >= 0.0) || (c0 <= 0.0 && c1 <= 0.0 && c2 <= 0.0) {
        return Some(FULL_RANGE);
    }
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    let mut take = |y: f64, n: f64| {
        let p = pseudo_angle(y, n);
        lo = lo.min(p);
        hi = hi.max(p);
    };
    for i in 0..3 {
        let (a, b) = (v[i], v[(i + 1) % 3]);
        if a.z >= 0.0 {
            take(a.y, a.z);
        }
        if (a.z < 0.0) != (b.z < 0.0) {
            let t = a.z / (a.z - b.z);
            take(a.y + (b.y - a.y) * t, 0.0);
        }
    }
    Some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Aabb;
    use crate::math;
    use proptest::prelude::*;

    proptest! {
        /// Every point of a box's section by a sample plane that lies in
        /// front of the surface (b > 0) has its pseudo angle inside the
        /// range `box_alpha_range` gives, and there is no such point when
        /// it gives none. The points are sampled on a grid over the box and
        /// projected onto the plane, a superset of the section.
        #[test]
        fn box_alpha_range_bounds_the_section(
            lo in prop::array::uniform3(-5.0f64..5.0),
            size in prop::array::uniform3(0.01f64..4.0),
            delta in 0.0f64..std::f64::consts::PI,
        ) {
            let lo = DVec3::from_array(lo);
            let hi = lo + DVec3::from_array(size);
            let corners = Aabb { min: lo, max: hi }.corners();
            let (cos_d, sin_d) = (math::cos(delta), math::sin(delta));
            let x_range = (lo.x, hi.x);
            let range = box_alpha_range(&corners, x_range, cos_d, sin_d);
            const STEPS: usize = 12;
            for i in 0..=STEPS {
                for j in 0..=STEPS {
                    for k in 0..=STEPS {
                        let t = DVec3::new(i as f64, j as f64, k as f64) / STEPS as f64;
                        let p = lo + (hi - lo) * t;
                        let b = p.y * cos_d + p.z * sin_d;
                        if b <= 0.0 {
                            continue;
                        }
                        let alpha = pseudo_alpha(p.x, b);
                        let (alo, ahi) = range.expect("a point in front, so a range");
                        prop_assert!(
                            alo - 1e-12 <= alpha && alpha <= ahi + 1e-12,
                            "{alpha} outside [{alo}, {ahi}] at {p}"
                        );
                    }
                }
            }
        }
    }

    /// A box beside P on the +X side, reaching behind the sample plane,
    /// extends to α = 0 and no further than its front corners allow.
    #[test]
    fn a_box_beside_the_point_reaches_alpha_zero_only() {
        let corners = Aabb {
            min: DVec3::new(2.0, -1.0, 0.0),
            max: DVec3::new(3.0, 1.0, 1.0),
        }
        .corners();
        // δ = 0: b = y, so the corners with y = −1 are behind.
        let (alo, ahi) = box_alpha_range(&corners, (2.0, 3.0), 1.0, 0.0).expect("in front");
        assert_eq!(alo, PSEUDO_ALPHA_MIN);
        assert!((ahi - pseudo_alpha(2.0, 1.0)).abs() < 1e-15, "{ahi}");
        // Straddling P along X: every direction.
        let wide = corners.map(|c| c - DVec3::new(2.5, 0.0, 0.0));
        assert_eq!(
            box_alpha_range(&wide, (-0.5, 0.5), 1.0, 0.0),
            Some((PSEUDO_ALPHA_MIN, PSEUDO_ALPHA_MAX))
        );
        // Wholly behind: nothing.
        let below = corners.map(|c| c - DVec3::new(0.0, 2.0, 0.0));
        assert_eq!(box_alpha_range(&below, (2.0, 3.0), 1.0, 0.0), None);
    }
}
