//! EN 17037:2018 (+A1:2021) daylight provision through vertical and
//! inclined openings, by the hourly (illuminance) method.
//!
//! * **Daylight hours**: the half of the year's hours, 4380, with the
//!   highest diffuse horizontal illuminance outside ([`daylight_hours`]).
//!   Ties at the cut are broken by the earlier hour; missing (NaN) hours are
//!   never daylight hours.
//! * A level is **met** when, in at least 50 % of the daylight hours, the
//!   target illuminance E_T is reached (E ≥ E_T) over at least 50 % of the
//!   reference plane, **and**, in at least 50 % of the daylight hours, the
//!   minimum target illuminance E_TM is reached over at least 95 % of it.
//!   Plane fractions are fractions of the points (an equal-area grid); points
//!   missing at an hour are left out of that hour, an hour with no valid
//!   point is left out.
//! * **Levels** (E_T / E_TM): minimum 300 / 100 lx, medium 500 / 300 lx,
//!   high 750 / 500 lx; the level reached is the highest one met.

use super::{percent, AnnualError, Hourly, OccupiedHours};

/// Daylight hours of a year: half of 8760 (EN 17037).
pub const DAYLIGHT_HOURS: usize = 4380;
/// Plane fraction for the target illuminance E_T (EN 17037).
pub const TARGET_PLANE_FRACTION: f64 = 0.5;
/// Plane fraction for the minimum target illuminance E_TM (EN 17037).
pub const MINIMUM_PLANE_FRACTION: f64 = 0.95;
/// Fraction of the daylight hours both must hold for (EN 17037).
pub const TIME_FRACTION: f64 = 0.5;

/// The recommendation levels of EN 17037 for vertical and inclined openings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ProvisionLevel {
    Minimum,
    Medium,
    High,
}

impl ProvisionLevel {
    /// All levels, lowest first.
    pub const ALL: [ProvisionLevel; 3] = [Self::Minimum, Self::Medium, Self::High];

    /// (E_T, E_TM) in lux (EN 17037, vertical and inclined openings).
    pub fn targets_lux(self) -> (f64, f64) {
        match self {
            Self::Minimum => (300.0, 100.0),
            Self::Medium => (500.0, 300.0),
            Self::High => (750.0, 500.0),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Minimum => "minimum",
            Self::Medium => "medium",
            Self::High => "high",
        }
    }
}

/// One level's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelResult {
    pub level: ProvisionLevel,
    /// Percent of the daylight hours with E ≥ E_T over ≥ 50 % of the plane.
    pub target_hours_percent: f64,
    /// Percent of the daylight hours with E ≥ E_TM over ≥ 95 % of the plane.
    pub minimum_hours_percent: f64,
    pub met: bool,
}

/// The daylight provision of a reference plane.
#[derive(Clone, Debug, PartialEq)]
pub struct Provision {
    /// Daylight hours with at least one valid point.
    pub hours: usize,
    /// Minimum, medium, high.
    pub levels: [LevelResult; 3],
    /// The highest level met, if any.
    pub level: Option<ProvisionLevel>,
}

/// The `count` hours (4380 for EN 17037) with the highest diffuse
/// horizontal illuminance, as a mask; fewer if fewer are valid.
pub fn daylight_hours(diffuse_horizontal_lux: &[f64], count: usize) -> OccupiedHours {
    let mut order: Vec<usize> = (0..diffuse_horizontal_lux.len())
        .filter(|&h| !diffuse_horizontal_lux[h].is_nan())
        .collect();
    // Highest first, the earlier hour first among equals (stable sort).
    order.sort_by(|&a, &b| diffuse_horizontal_lux[b].total_cmp(&diffuse_horizontal_lux[a]));
    let mut mask = vec![false; diffuse_horizontal_lux.len()];
    for &h in order.iter().take(count) {
        mask[h] = true;
    }
    OccupiedHours::from_mask(mask)
}

/// EN 17037 daylight provision of the points of `e` (one reference plane)
/// over the `daylight` hours.
pub fn daylight_provision<T: Copy + Into<f64>>(
    e: &Hourly<'_, T>,
    daylight: &OccupiedHours,
) -> Result<Provision, AnnualError> {
    e.check_mask(daylight)?;
    let mut hours = 0usize;
    let mut target = [0usize; 3];
    let mut minimum = [0usize; 3];
    for h in (0..e.hours()).filter(|&h| daylight.mask()[h]) {
        let values: Vec<f64> = (0..e.points())
            .map(|p| e.at(p, h))
            .filter(|v| !v.is_nan())
            .collect();
        if values.is_empty() {
            continue;
        }
        hours += 1;
        let n = values.len() as f64;
        let share = |lux: f64| values.iter().filter(|&&v| v >= lux).count() as f64 / n;
        for (i, level) in ProvisionLevel::ALL.iter().enumerate() {
            let (et, etm) = level.targets_lux();
            target[i] += usize::from(share(et) >= TARGET_PLANE_FRACTION);
            minimum[i] += usize::from(share(etm) >= MINIMUM_PLANE_FRACTION);
        }
    }
    let levels: [LevelResult; 3] = std::array::from_fn(|i| {
        let t = percent(target[i] as f64, hours);
        let m = percent(minimum[i] as f64, hours);
        let need = 100.0 * TIME_FRACTION;
        LevelResult {
            level: ProvisionLevel::ALL[i],
            target_hours_percent: t,
            minimum_hours_percent: m,
            met: hours > 0 && t >= need && m >= need,
        }
    });
    let level = levels.iter().rev().find(|l| l.met).map(|l| l.level);
    Ok(Provision {
        hours,
        levels,
        level,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn daylight_hours_are_the_brightest_half_with_ties_to_the_earlier_hour() {
        let d = [5.0, 10.0, f64::NAN, 10.0, 0.0, 7.0];
        let m = daylight_hours(&d, 3);
        assert_eq!(m.mask(), &[false, true, false, true, false, true]);
        // A tie at the cut: the earlier of the two 10s.
        let m = daylight_hours(&d, 1);
        assert_eq!(m.mask(), &[false, true, false, false, false, false]);
        // Fewer valid than asked.
        assert_eq!(daylight_hours(&[f64::NAN, 1.0], 4380).count(), 1);
        // A year: 4380 of 8760.
        let year: Vec<f64> = (0..8760).map(|h| ((h * 7919) % 8760) as f64).collect();
        let m = daylight_hours(&year, DAYLIGHT_HOURS);
        assert_eq!(m.count(), 4380);
        assert!(m
            .mask()
            .iter()
            .zip(&year)
            .all(|(&s, &v)| s == (v >= 4380.0)));
    }

    /// 20 points, 4 daylight hours; values chosen per hour.
    fn plane(hours: &[[f64; 20]]) -> Vec<f64> {
        let mut v = vec![0.0; 20 * hours.len()];
        for (h, row) in hours.iter().enumerate() {
            for p in 0..20 {
                v[p * hours.len() + h] = row[p];
            }
        }
        v
    }

    #[test]
    fn levels_by_hand_at_the_thresholds() {
        // Hour A: 10 points at 750 (exactly), 9 at 500, 1 at 499 → for
        //   high: E_T share 50 % ok; E_TM share 19/20 = 95 % ok.
        // Hour B: the same.
        // Hour C: 9 at 750, 11 at 500 → high E_T 45 % fails; E_TM 100 %.
        // Hour D: all at 99 → nothing.
        let mut a = [500.0; 20];
        a[..10].fill(750.0);
        a[19] = 499.0;
        let mut c = [500.0; 20];
        c[..9].fill(750.0);
        let d = [99.0; 20];
        let v = plane(&[a, a, c, d]);
        let e = Hourly::new(&v, 20, 4).unwrap();
        let p = daylight_provision(&e, &OccupiedHours::all(4)).unwrap();
        assert_eq!(p.hours, 4);
        let [min, med, high] = p.levels;
        // High: E_T in A, B (2 of 4 = 50 %, enough); E_TM in A, B, C (75 %).
        assert_eq!(
            (high.target_hours_percent, high.minimum_hours_percent),
            (50.0, 75.0)
        );
        assert!(high.met);
        assert_eq!(
            (med.target_hours_percent, med.minimum_hours_percent),
            (75.0, 75.0)
        );
        assert_eq!(
            (min.target_hours_percent, min.minimum_hours_percent),
            (75.0, 75.0)
        );
        assert_eq!(p.level, Some(ProvisionLevel::High));
        // One more dark hour: high's E_T now holds in 2 of 5 < 50 %.
        let v = plane(&[a, a, c, d, d]);
        let e = Hourly::new(&v, 20, 5).unwrap();
        let p = daylight_provision(&e, &OccupiedHours::all(5)).unwrap();
        assert!(!p.levels[2].met);
        assert_eq!(p.levels[1].target_hours_percent, 60.0);
        assert_eq!(p.level, Some(ProvisionLevel::Medium));
    }

    #[test]
    fn missing_points_and_dark_planes() {
        // One point missing at every hour: fractions over 19 points.
        let mut a = [300.0; 20];
        a[0] = f64::NAN;
        let v = plane(&[a, a]);
        let e = Hourly::new(&v, 20, 2).unwrap();
        let p = daylight_provision(&e, &OccupiedHours::all(2)).unwrap();
        assert_eq!(p.level, Some(ProvisionLevel::Minimum));
        // A plane that never sees daylight.
        let v = plane(&[[0.0; 20], [0.0; 20]]);
        let e = Hourly::new(&v, 20, 2).unwrap();
        let p = daylight_provision(&e, &OccupiedHours::all(2)).unwrap();
        assert_eq!(p.level, None);
        assert_eq!(p.levels[0].target_hours_percent, 0.0);
        // All missing: no hours, no level.
        let v = plane(&[[f64::NAN; 20]]);
        let e = Hourly::new(&v, 20, 1).unwrap();
        let p = daylight_provision(&e, &OccupiedHours::all(1)).unwrap();
        assert_eq!((p.hours, p.level), (0, None));
    }
}
