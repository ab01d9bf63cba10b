//! The one colour scale for daylight factors: the same bands and colours in
//! grid maps, in the colour belts over images, and in the Python plots.
//!
//! Colours are the viridis scale (van der Walt & Smith, matplotlib, CC0),
//! sampled evenly, dark for little daylight and bright for much; it is
//! perceptually uniform and readable in greyscale and by colour-blind eyes.

/// Default daylight-factor band edges, percent (the paper's figure 10 shows
/// belts; these are common design thresholds: 0.5 %, 1 % dim, 2 % and 5 %
/// (BS 8206-2 "gloomy" / "well daylit", docs/formulas.md §8), 3 %, 10 %).
pub const DEFAULT_DF_THRESHOLDS: [f64; 6] = [0.5, 1.0, 2.0, 3.0, 5.0, 10.0];

/// Viridis at 0, 1/8, …, 1 (sRGB), from matplotlib's `_cm_listed.py`.
const VIRIDIS_9: [[u8; 3]; 9] = [
    [0x44, 0x01, 0x54],
    [0x47, 0x2d, 0x7b],
    [0x3b, 0x52, 0x8b],
    [0x2c, 0x72, 0x8e],
    [0x21, 0x91, 0x8c],
    [0x28, 0xae, 0x80],
    [0x5e, 0xc9, 0x62],
    [0xad, 0xdc, 0x30],
    [0xfd, 0xe7, 0x25],
];

/// Bands of a value scale, each with a colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Palette {
    /// Increasing band edges; there are `thresholds.len() + 1` bands.
    pub thresholds: Vec<f64>,
}

impl Default for Palette {
    fn default() -> Self {
        Self {
            thresholds: DEFAULT_DF_THRESHOLDS.to_vec(),
        }
    }
}

impl Palette {
    /// A palette with the given increasing thresholds (at least one).
    pub fn new(thresholds: Vec<f64>) -> Result<Self, String> {
        if thresholds.is_empty() {
            return Err("at least one threshold is needed".into());
        }
        if thresholds.iter().any(|t| !t.is_finite()) || thresholds.windows(2).any(|w| w[1] <= w[0])
        {
            return Err(format!(
                "thresholds must be finite and increasing: {thresholds:?}"
            ));
        }
        Ok(Self { thresholds })
    }

    pub fn band_count(&self) -> usize {
        self.thresholds.len() + 1
    }

    /// The band of `value`: 0 below the first threshold, k at or above the k-th.
    pub fn band(&self, value: f64) -> usize {
        self.thresholds.partition_point(|&t| t <= value)
    }

    /// sRGB colour of band `k`, spread evenly over the viridis scale.
    pub fn colour(&self, k: usize) -> [u8; 3] {
        let n = self.band_count();
        let t = if n == 1 {
            0.0
        } else {
            k.min(n - 1) as f64 / (n - 1) as f64
        };
        let x = t * (VIRIDIS_9.len() - 1) as f64;
        let i = (x.floor() as usize).min(VIRIDIS_9.len() - 2);
        let f = x - i as f64;
        let (a, b) = (VIRIDIS_9[i], VIRIDIS_9[i + 1]);
        [0, 1, 2].map(|c| (a[c] as f64 + (b[c] as f64 - a[c] as f64) * f).round() as u8)
    }

    /// Legend label of band `k`, e.g. `"< 0.5"`, `"2 – 3"`, `"≥ 10"`.
    pub fn label(&self, k: usize) -> String {
        let f = |x: f64| format!("{x}");
        if k == 0 {
            format!("<{}", f(self.thresholds[0]))
        } else if k >= self.thresholds.len() {
            format!(">={}", f(*self.thresholds.last().unwrap()))
        } else {
            format!("{}-{}", f(self.thresholds[k - 1]), f(self.thresholds[k]))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_and_labels() {
        let p = Palette::default();
        assert_eq!(p.band_count(), 7);
        assert_eq!(p.band(0.2), 0);
        assert_eq!(p.band(0.5), 1);
        assert_eq!(p.band(4.9), 4);
        assert_eq!(p.band(50.0), 6);
        assert_eq!(p.label(0), "<0.5");
        assert_eq!(p.label(3), "2-3");
        assert_eq!(p.label(6), ">=10");
        assert_eq!(p.colour(0), VIRIDIS_9[0]);
        assert_eq!(p.colour(6), VIRIDIS_9[8]);
        assert!(Palette::new(vec![1.0, 1.0]).is_err());
    }
}
