//! Statistics of a grid's daylight factors.

/// Default daylight factors (percent) whose share of the grid is reported.
pub const DEFAULT_SHARE_THRESHOLDS: [f64; 3] = [1.0, 2.0, 5.0];

/// Summary of a grid's values.
#[derive(Clone, Debug, PartialEq)]
pub struct GridSummary {
    pub count: usize,
    pub mean: f64,
    pub median: f64,
    pub min: f64,
    pub max: f64,
    /// min / mean (0 when the mean is 0).
    pub uniformity: f64,
    /// (threshold, share of points with value ≥ threshold).
    pub shares: Vec<(f64, f64)>,
}

impl GridSummary {
    /// Summarises `values`; `None` for an empty set or a non-finite value.
    pub fn of(values: &[f64], thresholds: &[f64]) -> Option<GridSummary> {
        if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        let mean = sorted.iter().sum::<f64>() / n as f64;
        let (min, max) = (sorted[0], sorted[n - 1]);
        let shares = thresholds
            .iter()
            .map(|&t| {
                (
                    t,
                    values.iter().filter(|&&v| v >= t).count() as f64 / n as f64,
                )
            })
            .collect();
        Some(GridSummary {
            count: n,
            mean,
            median,
            min,
            max,
            uniformity: if mean > 0.0 { min / mean } else { 0.0 },
            shares,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_of_known_values() {
        let s = GridSummary::of(&[4.0, 1.0, 3.0, 2.0], &[2.0, 5.0]).unwrap();
        assert_eq!(
            (s.count, s.mean, s.median, s.min, s.max),
            (4, 2.5, 2.5, 1.0, 4.0)
        );
        assert_eq!(s.uniformity, 0.4);
        assert_eq!(s.shares, vec![(2.0, 0.75), (5.0, 0.0)]);
        assert!(GridSummary::of(&[], &[1.0]).is_none());
    }
}
