//! Which hours of the year count: the occupied-hours window.
//!
//! An annual run has 8760 hours of a 365-day year (a leap-year weather
//! file's 29 February is dropped), hour index `i` = day `i / 24`, EPW hour
//! `h = i % 24 + 1`, and EPW hour h is the interval [h − 1, h) of local
//! standard time. A window [start, end) in whole hours of local standard
//! time occupies the EPW hours whose interval lies inside it:
//! start < h ≤ end. The default 08:00–18:00 every day (IES LM-83-12 §2.2.1,
//! 8 am to 6 pm; LM-83 speaks of the local clock time, we keep standard time
//! all year as the weather file does) is EPW hours 9 to 18: 10 hours a day,
//! 3650 a year.

use super::AnnualError;

/// Hours of a 365-day year.
pub const HOURS_PER_YEAR: usize = 8760;
/// Hours per day.
pub const HOURS_PER_DAY: usize = 24;
/// LM-83-12 analysis period: from 08:00 …
pub const DEFAULT_START_HOUR: u32 = 8;
/// … to 18:00, local standard time.
pub const DEFAULT_END_HOUR: u32 = 18;

/// A mask of counted hours.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OccupiedHours {
    mask: Vec<bool>,
}

impl OccupiedHours {
    /// Any mask (e.g. the daylight hours of EN 17037, or all hours).
    pub fn from_mask(mask: Vec<bool>) -> Self {
        OccupiedHours { mask }
    }

    /// Every hour of `hours`.
    pub fn all(hours: usize) -> Self {
        OccupiedHours {
            mask: vec![true; hours],
        }
    }

    /// The window [start_hour, end_hour) local standard time, every day of
    /// the 8760-hour year: EPW hours h with start < h ≤ end. Errors: not
    /// 0 ≤ start < end ≤ 24.
    pub fn window(start_hour: u32, end_hour: u32) -> Result<Self, AnnualError> {
        if !(start_hour < end_hour && end_hour <= HOURS_PER_DAY as u32) {
            return Err(AnnualError::Parameter {
                what: "occupied hours [start, end)",
                value: f64::from(start_hour) + f64::from(end_hour) / 100.0,
                expected: "0 ≤ start < end ≤ 24 (written start.end)",
            });
        }
        let mask = (0..HOURS_PER_YEAR)
            .map(|i| {
                let epw_hour = (i % HOURS_PER_DAY) as u32 + 1;
                start_hour < epw_hour && epw_hour <= end_hour
            })
            .collect();
        Ok(OccupiedHours { mask })
    }

    /// 08:00–18:00 every day: 3650 hours.
    pub fn lm83_default() -> Self {
        Self::window(DEFAULT_START_HOUR, DEFAULT_END_HOUR).expect("valid default window")
    }

    pub fn mask(&self) -> &[bool] {
        &self.mask
    }

    /// Hours in the mask (counted or not).
    pub fn len(&self) -> usize {
        self.mask.len()
    }

    pub fn is_empty(&self) -> bool {
        self.mask.is_empty()
    }

    /// Counted hours.
    pub fn count(&self) -> usize {
        self.mask.iter().filter(|&&m| m).count()
    }

    /// Hours counted in both.
    pub fn and(&self, other: &OccupiedHours) -> OccupiedHours {
        OccupiedHours {
            mask: self
                .mask
                .iter()
                .zip(&other.mask)
                .map(|(a, b)| *a && *b)
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_window_is_3650_hours_epw_hours_9_to_18() {
        let occ = OccupiedHours::lm83_default();
        assert_eq!(occ.len(), 8760);
        assert_eq!(occ.count(), 3650);
        // Day 0: indices 8..=17 are EPW hours 9..=18 (08:00–09:00 … 17:00–18:00).
        let day0: Vec<usize> = (0..24).filter(|&i| occ.mask()[i]).collect();
        assert_eq!(day0, (8..18).collect::<Vec<_>>());
        // The last day likewise.
        assert!(occ.mask()[8760 - 24 + 8] && occ.mask()[8760 - 24 + 17]);
        assert!(!occ.mask()[8760 - 24 + 7] && !occ.mask()[8760 - 24 + 18]);
    }

    #[test]
    fn other_windows() {
        assert_eq!(OccupiedHours::window(0, 24).unwrap().count(), 8760);
        assert_eq!(OccupiedHours::window(23, 24).unwrap().count(), 365);
        let w = OccupiedHours::window(9, 17).unwrap();
        assert_eq!(w.count(), 8 * 365);
        assert!(w.mask()[9] && !w.mask()[8] && w.mask()[16] && !w.mask()[17]);
        for (s, e) in [(8, 8), (18, 8), (0, 25)] {
            assert!(OccupiedHours::window(s, e).is_err(), "{s} {e}");
        }
        let both = OccupiedHours::lm83_default().and(&w);
        assert_eq!(both.count(), 8 * 365);
    }
}
