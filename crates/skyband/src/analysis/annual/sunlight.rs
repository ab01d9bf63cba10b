//! Annual sunlight exposure and direct sun hours, from the illuminance of
//! the direct sun alone (no sky, no interreflection, blinds open: IES
//! LM-83-12 §3).
//!
//! **ASE1000,250** (IES LM-83-12; the IES definition of ASE, RP-16-17
//! Addendum 1, quoting LM-83-12: "the percentage of the horizontal work
//! plane that *exceeds* a specified direct sunlight illuminance level *more
//! than* a specified number of hours per year"): both comparisons are
//! strict. A point is over-lit when its direct-sun illuminance is
//! **> 1000 lx** in **more than 250** counted hours; ASE is the percent of
//! points that are. An hour at exactly 1000 lx does not count, a point with
//! exactly 250 such hours is not over-lit (docs/annual.md, "ASE", on why
//! strict).
//!
//! **Direct sun hours**: per point, the counted hours with any direct sun
//! (direct illuminance > 0).

use super::{percent, threshold, AnnualError, Hourly, OccupiedHours};

/// LM-83-12 direct sunlight illuminance level of ASE, lux.
pub const ASE_THRESHOLD_LUX: f64 = 1000.0;
/// LM-83-12 number of hours of ASE.
pub const ASE_HOURS_LIMIT: u32 = 250;

/// Per point: counted hours with direct-sun illuminance > `threshold_lux`
/// (missing hours are not counted).
pub fn sunlit_hours<T: Copy + Into<f64>>(
    direct: &Hourly<'_, T>,
    counted: &OccupiedHours,
    threshold_lux: f64,
) -> Result<Vec<u32>, AnnualError> {
    direct.check_mask(counted)?;
    let t = threshold("ASE threshold (lux)", threshold_lux)?;
    Ok((0..direct.points())
        .map(|p| {
            let mut n = 0u32;
            direct.for_valid(p, counted, |v| n += u32::from(v > t));
            n
        })
        .collect())
}

/// ASE: the percent of points with more than `hours_limit` sunlit hours
/// ([`sunlit_hours`]); NaN for no points.
pub fn annual_sunlight_exposure(sunlit_hours: &[u32], hours_limit: u32) -> f64 {
    let over = sunlit_hours.iter().filter(|&&h| h > hours_limit).count();
    percent(over as f64, sunlit_hours.len())
}

/// Per point: counted hours with any direct sun (direct illuminance > 0).
pub fn direct_sun_hours<T: Copy + Into<f64>>(
    direct: &Hourly<'_, T>,
    counted: &OccupiedHours,
) -> Result<Vec<u32>, AnnualError> {
    sunlit_hours(direct, counted, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strict_thresholds_by_hand() {
        // 4 points × 600 counted hours of direct sun:
        // 0: 251 h at 1000.01 lx → over-lit;
        // 1: 250 h at 5000 lx → exactly 250, not over-lit;
        // 2: 400 h at exactly 1000 lx → none count;
        // 3: never sees the sun.
        let hours = 600;
        let mut v = vec![0.0f32; 4 * hours];
        v[..251].fill(1000.01);
        v[hours..hours + 250].fill(5000.0);
        v[2 * hours..2 * hours + 400].fill(1000.0);
        let e = Hourly::new(&v, 4, hours).unwrap();
        let all = OccupiedHours::all(hours);
        let s = sunlit_hours(&e, &all, ASE_THRESHOLD_LUX).unwrap();
        assert_eq!(s, vec![251, 250, 0, 0]);
        assert_eq!(annual_sunlight_exposure(&s, ASE_HOURS_LIMIT), 25.0);
        assert_eq!(direct_sun_hours(&e, &all).unwrap(), vec![251, 250, 400, 0]);
        // Only the counted hours: the first 100 hours uncounted.
        let mask = OccupiedHours::from_mask((0..hours).map(|h| h >= 100).collect());
        assert_eq!(
            sunlit_hours(&e, &mask, ASE_THRESHOLD_LUX).unwrap(),
            vec![151, 150, 0, 0]
        );
        assert!(annual_sunlight_exposure(&[], 250).is_nan());
    }
}
