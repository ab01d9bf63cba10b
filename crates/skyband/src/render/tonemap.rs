//! Tone mapping: from luminance (cd/m²) to 8-bit sRGB for display.
//!
//! The mapping is linear with a clip, so that ratios of luminance stay
//! ratios of displayed intensity (penumbrae and gradients look as they are):
//!
//! 1. display value `d = k · L` per channel, with the exposure `k` in
//!    1/(cd/m²): `d = 1` is display white, brighter values clip;
//! 2. the sRGB transfer function (IEC 61966-2-1): `12.92 d` for
//!    `d ≤ 0.0031308`, else `1.055 d^(1/2.4) − 0.055`;
//! 3. rounded to 8 bits.
//!
//! The automatic exposure makes the 99th percentile of the luminance of
//! the pixels that show surfaces (buildings and ground, not the sky)
//! display at 80 % of white, `k = 0.8 / L₉₉`, so that the brightest faces
//! keep their differences; with no surface pixels (a sky view) it takes all
//! pixels with a positive luminance.
//!
//! ```toml
//! [render]
//! exposure = "auto"        # or a number k in 1/(cd/m²): 0.0002 makes 5000 cd/m² white
//! ```

use super::film::{luminance, Image};
use crate::math;

/// Percentile of surface luminance that the automatic exposure places at
/// [`AUTO_PERCENTILE_DISPLAY`].
pub const AUTO_WHITE_PERCENTILE: f64 = 0.99;
/// Display value (linear, 1 = white) of that percentile: headroom for the
/// brightest faces.
pub const AUTO_PERCENTILE_DISPLAY: f64 = 0.8;
/// sRGB transfer function constants (IEC 61966-2-1:1999).
const SRGB_LINEAR_LIMIT: f64 = 0.003_130_8;
const SRGB_LINEAR_SLOPE: f64 = 12.92;
const SRGB_GAMMA: f64 = 2.4;
const SRGB_A: f64 = 0.055;

/// How the exposure is chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Exposure {
    /// `k = 0.8 / L₉₉` of the surface pixels.
    #[default]
    Auto,
    /// A given `k`, 1/(cd/m²).
    Fixed(f64),
}

/// The word that asks for [`Exposure::Auto`].
pub const AUTO_EXPOSURE_WORD: &str = "auto";
/// What an exposure may be, for messages.
pub const EXPOSURE_EXPECTED: &str = "\"auto\" or a factor k > 0 in 1/(cd/m²)";

impl Exposure {
    /// A fixed exposure `k`, which must be positive and finite.
    pub fn fixed(k: f64) -> Option<Exposure> {
        (k > 0.0 && k.is_finite()).then_some(Exposure::Fixed(k))
    }

    /// `"auto"` or a number k > 0 (surrounding white space ignored): the
    /// one rule of the command line, the scene file and Python.
    pub fn parse(text: &str) -> Option<Exposure> {
        let text = text.trim();
        if text == AUTO_EXPOSURE_WORD {
            return Some(Exposure::Auto);
        }
        text.parse::<f64>().ok().and_then(Exposure::fixed)
    }
}

/// The exposure `k` (1/(cd/m²)) for `image`; `surface` says which pixels
/// show surfaces (fraction of their samples, as from the renderer), or
/// `None` to use all pixels.
pub fn exposure_factor(image: &Image, surface: Option<&[f32]>, exposure: Exposure) -> f64 {
    if let Exposure::Fixed(k) = exposure {
        return k;
    }
    let pick = |only_surface: bool| -> Vec<f64> {
        image
            .pixels
            .iter()
            .enumerate()
            .filter(|(i, _)| !only_surface || surface.is_some_and(|s| s[*i] >= 0.5))
            .map(|(_, p)| luminance(*p))
            .filter(|l| *l > 0.0 && l.is_finite())
            .collect()
    };
    let mut values = pick(surface.is_some());
    if values.is_empty() {
        values = pick(false);
    }
    if values.is_empty() {
        return 1.0;
    }
    values.sort_by(|a, b| a.total_cmp(b));
    let i = ((values.len() - 1) as f64 * AUTO_WHITE_PERCENTILE).round() as usize;
    AUTO_PERCENTILE_DISPLAY / values[i]
}

/// The sRGB encoding of a linear display value in [0, 1].
#[inline]
pub fn srgb_encode(d: f64) -> f64 {
    let d = d.clamp(0.0, 1.0);
    if d <= SRGB_LINEAR_LIMIT {
        SRGB_LINEAR_SLOPE * d
    } else {
        (1.0 + SRGB_A) * math::powf(d, 1.0 / SRGB_GAMMA) - SRGB_A
    }
}

/// Tone-maps `image` with exposure `k` to 8-bit sRGB, row-major RGB.
pub fn to_srgb8(image: &Image, k: f64) -> Vec<u8> {
    let mut out = Vec::with_capacity(image.pixels.len() * 3);
    for p in &image.pixels {
        for c in p {
            let v = srgb_encode(k * *c as f64);
            out.push((v * 255.0).round() as u8);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_end_points_and_mid_grey() {
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-12);
        // 18 % grey encodes to about 46 % (118/255).
        assert!((srgb_encode(0.18) * 255.0 - 117.9).abs() < 0.5);
        // Continuous at the junction to the standard's rounding (3e-5).
        let a = SRGB_LINEAR_LIMIT;
        assert!((srgb_encode(a) - srgb_encode(a + 1e-12)).abs() < 1e-4);
    }

    #[test]
    fn auto_exposure_puts_the_99th_percentile_at_80_percent() {
        let mut img = Image::new(100, 1);
        for (i, p) in img.pixels.iter_mut().enumerate() {
            *p = [(i + 1) as f32; 3];
        }
        let k = exposure_factor(&img, None, Exposure::Auto);
        assert!((k - 0.8 / 99.0).abs() < 1e-12);
        let rgb = to_srgb8(&img, k);
        // 0.8 linear is sRGB 0.906, 231/255; the top percent is brighter.
        assert_eq!(rgb[98 * 3], 231);
        assert_eq!(
            rgb[99 * 3],
            (srgb_encode(0.8 * 100.0 / 99.0) * 255.0).round() as u8
        );
    }
}
