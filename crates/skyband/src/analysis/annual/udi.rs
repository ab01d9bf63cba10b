//! Useful daylight illuminance (Nabil & Mardaljevic 2005, Lighting Research
//! & Technology 37(1), 41–59): the percent of counted hours in which a
//! point's illuminance falls in each of three bins,
//!
//! * fell short: E < 100 lx;
//! * useful:    100 lx ≤ E ≤ 3000 lx;
//! * exceeded:  E > 3000 lx,
//!
//! so the three add up to 100 %. The original upper limit was 2000 lx; 3000
//! lx is the revised limit of later work by Mardaljevic and co-authors
//! (docs/annual.md, "UDI"). Missing (NaN) values are left out per point.

use super::{percent, threshold, AnnualError, Hourly, OccupiedHours};

/// Lower limit of the useful bin, lux (Nabil & Mardaljevic 2005).
pub const UDI_LOWER_LUX: f64 = 100.0;
/// Upper limit of the useful bin, lux (revised from 2000 lx).
pub const UDI_UPPER_LUX: f64 = 3000.0;

/// The three bins of one point, percent of its valid counted hours (NaN if
/// none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UdiPercent {
    pub below: f64,
    pub useful: f64,
    pub above: f64,
}

/// UDI bins per point for the limits `lower_lux` ≤ `upper_lux`.
pub fn useful_daylight_illuminance<T: Copy + Into<f64>>(
    e: &Hourly<'_, T>,
    counted: &OccupiedHours,
    lower_lux: f64,
    upper_lux: f64,
) -> Result<Vec<UdiPercent>, AnnualError> {
    e.check_mask(counted)?;
    let lo = threshold("UDI lower limit (lux)", lower_lux)?;
    let hi = threshold("UDI upper limit (lux)", upper_lux)?;
    if hi < lo {
        return Err(AnnualError::Parameter {
            what: "UDI upper limit (lux)",
            value: hi,
            expected: "≥ the lower limit",
        });
    }
    Ok((0..e.points())
        .map(|p| {
            let (mut below, mut above) = (0usize, 0usize);
            let n = e.for_valid(p, counted, |v| {
                below += usize::from(v < lo);
                above += usize::from(v > hi);
            });
            UdiPercent {
                below: percent(below as f64, n),
                useful: percent((n - below - above) as f64, n),
                above: percent(above as f64, n),
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_by_hand_with_values_at_the_limits() {
        // 8 counted hours: 99.99, 100 (useful), 3000 (useful), 3000.01, 0,
        // 1500, NaN (missing), 5000.
        let v = [
            99.99f64,
            100.0,
            3000.0,
            3000.01,
            0.0,
            1500.0,
            f64::NAN,
            5000.0,
        ];
        let e = Hourly::new(&v, 1, 8).unwrap();
        let u =
            useful_daylight_illuminance(&e, &OccupiedHours::all(8), UDI_LOWER_LUX, UDI_UPPER_LUX)
                .unwrap()[0];
        // 7 valid: below 2, useful 3, above 2.
        assert!((u.below - 200.0 / 7.0).abs() < 1e-12);
        assert!((u.useful - 300.0 / 7.0).abs() < 1e-12);
        assert!((u.above - 200.0 / 7.0).abs() < 1e-12);
        assert!((u.below + u.useful + u.above - 100.0).abs() < 1e-12);
        assert!(useful_daylight_illuminance(&e, &OccupiedHours::all(8), 300.0, 200.0).is_err());
    }
}
