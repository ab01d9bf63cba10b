//! Daylight autonomy and its relatives.
//!
//! * **DA** (Reinhart & Walkenhorst 2001; IES LM-83-12 §2.1): per point, the
//!   percent of counted hours with E ≥ the threshold (300 lx by default):
//!   DA = 100 · #{h : E_h ≥ E_t} / #{h}. "At least" the threshold: an hour
//!   exactly at 300 lx counts.
//! * **cDA**, continuous daylight autonomy (Rogers 2006): hours below the
//!   threshold earn partial credit, cDA = 100 · mean_h min(E_h / E_t, 1).
//! * **sDA300/50%** (IES LM-83-12 §2.1.1): the percent of analysis points
//!   whose DA300 is at least 50 %: sDA = 100 · #{p : DA_p ≥ 50} / #{p}
//!   ("meet or exceed" both thresholds, IES definition of sDA).
//! * **Mean illuminance**: per point, the mean of E over the counted hours.
//!
//! Missing (NaN) values are left out per point (module [`super`]).

use super::{percent, threshold, AnnualError, Hourly, OccupiedHours};

/// LM-83-12 illuminance threshold of DA and sDA, lux (§2.2.2).
pub const DA_THRESHOLD_LUX: f64 = 300.0;
/// LM-83-12 temporal threshold of sDA, percent of the analysis hours
/// (§2.2.3).
pub const SDA_TIME_FRACTION_PERCENT: f64 = 50.0;

/// DA per point, percent of the valid counted hours (NaN if none).
pub fn daylight_autonomy<T: Copy + Into<f64>>(
    e: &Hourly<'_, T>,
    counted: &OccupiedHours,
    threshold_lux: f64,
) -> Result<Vec<f64>, AnnualError> {
    e.check_mask(counted)?;
    let t = threshold("daylight autonomy threshold (lux)", threshold_lux)?;
    Ok((0..e.points())
        .map(|p| {
            let mut above = 0usize;
            let n = e.for_valid(p, counted, |v| above += usize::from(v >= t));
            percent(above as f64, n)
        })
        .collect())
}

/// cDA per point, percent (NaN if no valid hour). A threshold of 0 gives
/// 100 for every point with valid hours.
pub fn continuous_daylight_autonomy<T: Copy + Into<f64>>(
    e: &Hourly<'_, T>,
    counted: &OccupiedHours,
    threshold_lux: f64,
) -> Result<Vec<f64>, AnnualError> {
    e.check_mask(counted)?;
    let t = threshold(
        "continuous daylight autonomy threshold (lux)",
        threshold_lux,
    )?;
    Ok((0..e.points())
        .map(|p| {
            let mut credit = 0.0;
            let n = e.for_valid(p, counted, |v| {
                credit += if v >= t { 1.0 } else { (v / t).max(0.0) };
            });
            percent(credit, n)
        })
        .collect())
}

/// sDA: the percent of points (with a defined DA) whose DA is at least
/// `time_fraction_percent` (50 for sDA300/50%). NaN if no point has one.
pub fn spatial_daylight_autonomy(
    da_percent: &[f64],
    time_fraction_percent: f64,
) -> Result<f64, AnnualError> {
    let f = threshold("sDA time fraction (percent)", time_fraction_percent)?;
    let valid: Vec<f64> = da_percent.iter().copied().filter(|v| !v.is_nan()).collect();
    let passing = valid.iter().filter(|&&v| v >= f).count();
    Ok(percent(passing as f64, valid.len()))
}

/// Mean illuminance per point over the valid counted hours, lux (NaN if
/// none).
pub fn mean_illuminance<T: Copy + Into<f64>>(
    e: &Hourly<'_, T>,
    counted: &OccupiedHours,
) -> Result<Vec<f64>, AnnualError> {
    e.check_mask(counted)?;
    Ok((0..e.points())
        .map(|p| {
            let mut sum = 0.0;
            let n = e.for_valid(p, counted, |v| sum += v);
            if n == 0 {
                f64::NAN
            } else {
                sum / n as f64
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 3 points × 8 hours; hours 2..=7 counted (6 hours).
    fn fixture() -> (Vec<f32>, OccupiedHours) {
        #[rustfmt::skip]
        let v = vec![
            // hours 0, 1 are not counted
            999.0, 999.0, 300.0, 299.9, 600.0, 0.0, 150.0, 1000.0, // point 0
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,                // point 1: never lit
            5.0, 5.0, f32::NAN, 450.0, f32::NAN, 300.0, 30.0, 60.0, // point 2: 2 missing
        ];
        let mask = OccupiedHours::from_mask(vec![false, false, true, true, true, true, true, true]);
        (v, mask)
    }

    #[test]
    fn da_by_hand() {
        let (v, m) = fixture();
        let e = Hourly::new(&v, 3, 8).unwrap();
        let da = daylight_autonomy(&e, &m, 300.0).unwrap();
        // Point 0: 300 (exactly, counts), 600, 1000 of 6 hours → 50 %.
        assert_eq!(da[0], 50.0);
        assert_eq!(da[1], 0.0);
        // Point 2: of the 4 valid hours 450 and 300 pass → 50 %.
        assert_eq!(da[2], 50.0);
    }

    #[test]
    fn cda_by_hand() {
        let (v, m) = fixture();
        let e = Hourly::new(&v, 3, 8).unwrap();
        let cda = continuous_daylight_autonomy(&e, &m, 300.0).unwrap();
        // Point 0: 1 + 299.9/300 + 1 + 0 + 0.5 + 1 over 6.
        let want = 100.0 * (3.0 + f64::from(299.9f32) / 300.0 + 0.5) / 6.0;
        assert!((cda[0] - want).abs() < 1e-12, "{}", cda[0]);
        assert_eq!(cda[1], 0.0);
        // Point 2: 1 + 1 + 0.1 + 0.2 over 4.
        assert!((cda[2] - 100.0 * 2.3 / 4.0).abs() < 1e-12);
    }

    #[test]
    fn sda_thresholds_are_inclusive_and_missing_points_are_left_out() {
        assert_eq!(
            spatial_daylight_autonomy(&[50.0, 49.999, 100.0, 0.0], 50.0).unwrap(),
            50.0
        );
        assert_eq!(
            spatial_daylight_autonomy(&[f64::NAN, 60.0, 10.0], 50.0).unwrap(),
            50.0
        );
        assert!(spatial_daylight_autonomy(&[f64::NAN], 50.0)
            .unwrap()
            .is_nan());
        let (v, m) = fixture();
        let e = Hourly::new(&v, 3, 8).unwrap();
        let da = daylight_autonomy(&e, &m, DA_THRESHOLD_LUX).unwrap();
        // Points 0 and 2 have DA = 50 exactly: 2 of 3.
        let sda = spatial_daylight_autonomy(&da, SDA_TIME_FRACTION_PERCENT).unwrap();
        assert!((sda - 200.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn mean_and_point_without_valid_hours() {
        let v = vec![100.0f64, 200.0, f64::NAN, f64::NAN];
        let e = Hourly::new(&v, 2, 2).unwrap();
        let all = OccupiedHours::all(2);
        assert_eq!(mean_illuminance(&e, &all).unwrap()[0], 150.0);
        assert!(mean_illuminance(&e, &all).unwrap()[1].is_nan());
        assert!(daylight_autonomy(&e, &all, 300.0).unwrap()[1].is_nan());
        // Nothing counted: NaN everywhere.
        let none = OccupiedHours::from_mask(vec![false, false]);
        assert!(daylight_autonomy(&e, &none, 300.0).unwrap()[0].is_nan());
    }

    #[test]
    fn shape_mask_and_parameter_errors() {
        let v = vec![1.0f64; 6];
        assert!(matches!(
            Hourly::new(&v, 4, 2),
            Err(AnnualError::Shape { .. })
        ));
        let e = Hourly::new(&v, 2, 3).unwrap();
        assert!(matches!(
            daylight_autonomy(&e, &OccupiedHours::all(4), 300.0),
            Err(AnnualError::MaskLength { mask: 4, hours: 3 })
        ));
        assert!(daylight_autonomy(&e, &OccupiedHours::all(3), f64::NAN).is_err());
        assert!(daylight_autonomy(&e, &OccupiedHours::all(3), -1.0).is_err());
        let bad = vec![1.0, f64::INFINITY];
        assert!(matches!(
            Hourly::new(&bad, 1, 2),
            Err(AnnualError::Infinite {
                point: 0,
                hour: 1,
                ..
            })
        ));
    }
}
