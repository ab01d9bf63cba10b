//! Annual, climate-based daylight metrics as pure functions of hourly
//! illuminance (docs/annual.md, "Metrics").
//!
//! Inputs are hourly illuminance matrices, points × hours, point-major
//! ([`Hourly`]: `values[point * hours + hour]`, f32 or f64, lux), an hour
//! mask ([`OccupiedHours`]) and thresholds. Every metric is defined in its
//! file with its source:
//!
//! * [`autonomy`] — daylight autonomy DA, continuous DA, spatial DA
//!   (sDA300/50%), mean illuminance (IES LM-83-12; Reinhart & Walkenhorst
//!   2001; Rogers 2006);
//! * [`udi`] — useful daylight illuminance bins (Nabil & Mardaljevic 2005);
//! * [`sunlight`] — annual sunlight exposure ASE1000,250 and direct sun
//!   hours (IES LM-83-12);
//! * [`en17037`] — EN 17037:2018 daylight provision by the hourly method;
//! * [`occupancy`] — the occupied-hours window of a 365-day, 8760-hour year.
//!
//! Missing values: a NaN in an illuminance matrix is a missing hour for
//! that point. It is left out of that point's counts (numerator and
//! denominator); a point with no valid occupied hour has NaN percentages and
//! is left out of the spatial metrics (sDA, ASE, EN 17037 plane fractions).
//! Infinite values are errors.

pub mod autonomy;
pub mod en17037;
pub mod occupancy;
pub mod sunlight;
pub mod udi;

pub use autonomy::{
    continuous_daylight_autonomy, daylight_autonomy, mean_illuminance, spatial_daylight_autonomy,
    DA_THRESHOLD_LUX, SDA_TIME_FRACTION_PERCENT,
};
pub use en17037::{daylight_hours, daylight_provision, Provision, ProvisionLevel};
pub use occupancy::OccupiedHours;
pub use sunlight::{
    annual_sunlight_exposure, direct_sun_hours, sunlit_hours, ASE_HOURS_LIMIT, ASE_THRESHOLD_LUX,
};
pub use udi::{useful_daylight_illuminance, UdiPercent, UDI_LOWER_LUX, UDI_UPPER_LUX};

/// Errors of the annual metrics (wrong shapes or thresholds; never data).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnnualError {
    #[error("{len} hourly values do not make {points} points × {hours} hours")]
    Shape {
        len: usize,
        points: usize,
        hours: usize,
    },
    #[error("the hour mask has {mask} hours but the illuminance has {hours}")]
    MaskLength { mask: usize, hours: usize },
    #[error("{what} = {value} is out of range (expected {expected})")]
    Parameter {
        what: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("the illuminance of point {point} at hour {hour} is {value}: not finite (use NaN for a missing value)")]
    Infinite {
        point: usize,
        hour: usize,
        value: f64,
    },
}

/// A points × hours illuminance matrix in lux, point-major, borrowed.
#[derive(Clone, Copy, Debug)]
pub struct Hourly<'a, T> {
    values: &'a [T],
    points: usize,
    hours: usize,
}

impl<'a, T: Copy + Into<f64>> Hourly<'a, T> {
    /// `values[point * hours + hour]`; NaN = missing. Errors: a length
    /// other than points × hours, an infinite value.
    pub fn new(values: &'a [T], points: usize, hours: usize) -> Result<Self, AnnualError> {
        if points.checked_mul(hours) != Some(values.len()) {
            return Err(AnnualError::Shape {
                len: values.len(),
                points,
                hours,
            });
        }
        if let Some(i) = values.iter().position(|v| (*v).into().is_infinite()) {
            return Err(AnnualError::Infinite {
                point: i / hours,
                hour: i % hours,
                value: values[i].into(),
            });
        }
        Ok(Hourly {
            values,
            points,
            hours,
        })
    }

    pub fn points(&self) -> usize {
        self.points
    }

    pub fn hours(&self) -> usize {
        self.hours
    }

    /// The hours of one point.
    pub fn point(&self, p: usize) -> &'a [T] {
        &self.values[p * self.hours..(p + 1) * self.hours]
    }

    /// The value at (point, hour) in lux, NaN if missing.
    #[inline]
    pub fn at(&self, p: usize, h: usize) -> f64 {
        self.values[p * self.hours + h].into()
    }

    /// Checks that `mask` covers the same hours.
    pub(crate) fn check_mask(&self, mask: &OccupiedHours) -> Result<(), AnnualError> {
        if mask.len() == self.hours {
            Ok(())
        } else {
            Err(AnnualError::MaskLength {
                mask: mask.len(),
                hours: self.hours,
            })
        }
    }

    /// For one point: `f` over the valid (non-NaN) values of the masked
    /// hours; returns the number of such hours.
    pub(crate) fn for_valid(
        &self,
        p: usize,
        mask: &OccupiedHours,
        mut f: impl FnMut(f64),
    ) -> usize {
        let mut n = 0;
        for (v, &m) in self.point(p).iter().zip(mask.mask()) {
            let v: f64 = (*v).into();
            if m && !v.is_nan() {
                n += 1;
                f(v);
            }
        }
        n
    }
}

/// A threshold that must be finite and ≥ 0.
pub(crate) fn threshold(what: &'static str, value: f64) -> Result<f64, AnnualError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(AnnualError::Parameter {
            what,
            value,
            expected: "a finite value ≥ 0",
        })
    }
}

/// 100 · count / total, NaN for total = 0.
pub(crate) fn percent(count: f64, total: usize) -> f64 {
    if total == 0 {
        f64::NAN
    } else {
        100.0 * count / total as f64
    }
}
