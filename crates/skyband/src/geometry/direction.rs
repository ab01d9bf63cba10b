//! Unit directions from user vectors of any magnitude.

use glam::DVec3;

/// The unit vector along `v`, or `None` when `v` is zero or not finite.
///
/// `v` is first divided by its largest component, so vectors whose squared
/// length overflows (a normal of 1e155) or underflows (1e-170) normalise
/// like any other instead of turning into NaN or zero.
pub fn unit_direction(v: DVec3) -> Option<DVec3> {
    if !v.is_finite() {
        return None;
    }
    let scale = v.abs().max_element();
    if scale == 0.0 {
        return None;
    }
    (v / scale).try_normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_tiny_and_degenerate_vectors() {
        for s in [1.0, 1e155, 1e300, 1e-170, 1e-310] {
            let u = unit_direction(DVec3::new(3.0, 0.0, 4.0) * s).unwrap();
            assert!((u - DVec3::new(0.6, 0.0, 0.8)).length() < 1e-15, "{s}: {u}");
        }
        assert_eq!(unit_direction(DVec3::ZERO), None);
        assert_eq!(unit_direction(DVec3::new(f64::INFINITY, 0.0, 0.0)), None);
        assert_eq!(unit_direction(DVec3::new(f64::NAN, 1.0, 0.0)), None);
    }
}
