//! Scenes far from the origin (a site in UTM coordinates, 10⁶ m and more)
//! are built about a local origin: the centre of their bounding box rounded
//! to a whole [`ORIGIN_STEP_M`] on each horizontal axis. Heights are never
//! moved: the ground is the plane z = 0 (docs/conventions.md), and the lit
//! ground near the scene is built there. A scene within half a step of the
//! origin is not moved. The kernel's geometry is then the same numbers
//! it would be near the origin (subtracting a whole multiple of 1000 m from
//! a coordinate within 500 m of it is exact in floating point, Sterbenz's
//! lemma), so its adaptive decisions, and the results, are too. Without it,
//! the interreflected part of a room 10⁶ m out differs by ~1e-6 relative
//! (`crates/skyband-cli/tests/numerical_robustness.rs`; `docs/reliability.md`).
//!
//! Opt-in ([`crate::LoadOptions::local_frame`]): the caller maps every
//! query point and the camera through [`crate::LoadedScene::frame`]
//! ([`crate::model_frame`]), as `skyband points`, `grid` and `render` do.

use glam::DVec3;

/// The grid the local origin is rounded to, metres.
pub const ORIGIN_STEP_M: f64 = 1000.0;

/// The local origin of triangles: the centre of their bounding box rounded
/// to whole [`ORIGIN_STEP_M`] in x and y, and z = 0 (zero for no triangles).
pub fn local_origin<'a>(triangles: impl Iterator<Item = &'a [DVec3; 3]>) -> DVec3 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for t in triangles {
        for v in t {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    let centre = 0.5 * (lo + hi);
    if !centre.is_finite() {
        return DVec3::ZERO;
    }
    let origin = (centre / ORIGIN_STEP_M).round() * ORIGIN_STEP_M;
    DVec3::new(origin.x, origin.y, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_origin_is_the_rounded_centre_and_subtracting_it_is_exact() {
        let t = [
            DVec3::new(5e5 + 0.1, 5e6 + 3.7, 0.0),
            DVec3::new(5e5 + 4.0, 5e6 + 0.2, 3.0),
            DVec3::new(5e5 + 2.0, 5e6 + 1.0, 1.0),
        ];
        let o = local_origin([t].iter());
        assert_eq!(o, DVec3::new(5e5, 5e6, 0.0));
        for v in t {
            let local = v - o;
            assert_eq!(local + o, v, "the subtraction lost bits");
        }
        let high = [
            DVec3::Z * 1e6,
            DVec3::Z * 1e6 + DVec3::X,
            DVec3::Z * 1e6 + DVec3::Y,
        ];
        assert_eq!(local_origin([high].iter()), DVec3::ZERO, "heights stay");
        let near = [DVec3::ZERO, DVec3::X * 400.0, DVec3::Y];
        assert_eq!(local_origin([near].iter()), DVec3::ZERO);
        assert_eq!(local_origin(std::iter::empty()), DVec3::ZERO);
    }
}
