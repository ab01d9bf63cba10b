//! Daylight-factor colour belts over a continuous-tone image, as the
//! paper's figure 10 draws them: every pixel that shows a surface is tinted
//! by the colour of its daylight-factor band (semi-transparent, so the
//! shading stays readable), the edges between bands are drawn as contour
//! lines, and a legend with the units is set beside the picture. The palette
//! is the one of the grid maps ([`super::palette`]), so a colour means the
//! same band everywhere.
//!
//! ```toml
//! [render]
//! belts = true                                  # PNG output gets the belts
//! belt_thresholds = [0.5, 1.0, 2.0, 3.0, 5.0, 10.0]   # percent (the default)
//! ```

use super::map::{draw_legend, legend_height, legend_width, RgbImage, DF_TITLE};
use super::palette::Palette;

/// Weight of the band colour in a belt pixel (the rest is the shaded
/// image): enough to read the band at a glance, little enough to keep the
/// shading's form (the paper's figure 10 shows both).
pub const BELT_OPACITY: f64 = 0.45;
/// Colour of the contour lines between bands.
pub const CONTOUR_COLOUR: [u8; 3] = [20, 20, 20];
/// Background of the legend panel beside the image.
const PANEL_BACKGROUND: [u8; 3] = [255, 255, 255];
/// Space around the legend in its panel, pixels.
const PANEL_MARGIN_PX: u32 = 8;

/// The shaded image (`shaded`, sRGB, `width · height · 3` bytes) with the
/// belts of `daylight_factor_percent` (one value per pixel, NaN where the
/// pixel shows no surface) and, to its right, a panel with the legend.
pub fn draw_belts(
    shaded: &[u8],
    width: u32,
    height: u32,
    daylight_factor_percent: &[f32],
    palette: &Palette,
) -> RgbImage {
    let (w, h) = (width as usize, height as usize);
    assert_eq!(shaded.len(), w * h * 3, "image size");
    assert_eq!(
        daylight_factor_percent.len(),
        w * h,
        "daylight factors size"
    );
    let band = |i: usize| {
        let v = daylight_factor_percent[i];
        v.is_finite().then(|| palette.band(v as f64))
    };
    let bands: Vec<Option<usize>> = (0..w * h).map(band).collect();
    let legend_w = legend_width(palette, DF_TITLE);
    let legend_h = legend_height(palette);
    let out_w = width + legend_w + 2 * PANEL_MARGIN_PX;
    let out_h = height.max(legend_h + 2 * PANEL_MARGIN_PX);
    let mut out = RgbImage::new(out_w, out_h, PANEL_BACKGROUND);
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let src = [shaded[3 * i], shaded[3 * i + 1], shaded[3 * i + 2]];
            let c = match bands[i] {
                None => src,
                Some(k) => {
                    // A contour where the band differs from the right or lower
                    // neighbour (one pixel wide, on the lower band's side).
                    let differs = |j: usize| bands[j].is_some_and(|b| b != k);
                    let edge = (x + 1 < w && differs(i + 1) && bands[i + 1] > Some(k))
                        || (y + 1 < h && differs(i + w) && bands[i + w] > Some(k))
                        || (x > 0 && differs(i - 1) && bands[i - 1] > Some(k))
                        || (y > 0 && differs(i - w) && bands[i - w] > Some(k));
                    if edge {
                        CONTOUR_COLOUR
                    } else {
                        blend(src, palette.colour(k), BELT_OPACITY)
                    }
                }
            };
            out.set(x as u32, y as u32, c);
        }
    }
    draw_legend(
        &mut out,
        width + PANEL_MARGIN_PX,
        PANEL_MARGIN_PX,
        palette,
        PANEL_BACKGROUND,
        DF_TITLE,
    );
    out
}

/// `(1 − a) · under + a · over`, per channel in sRGB values.
fn blend(under: [u8; 3], over: [u8; 3], a: f64) -> [u8; 3] {
    let mix = |u: u8, o: u8| ((1.0 - a) * u as f64 + a * o as f64).round() as u8;
    [
        mix(under[0], over[0]),
        mix(under[1], over[1]),
        mix(under[2], over[2]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 40 × 10 grey image whose daylight factor rises from 0 to 4 % left
    /// to right, the top row showing no surface.
    fn ramp() -> (Vec<u8>, Vec<f32>) {
        let (w, h) = (40usize, 10usize);
        let shaded = vec![128u8; w * h * 3];
        let df = (0..w * h)
            .map(|i| {
                if i < w {
                    f32::NAN
                } else {
                    4.0 * (i % w) as f32 / w as f32
                }
            })
            .collect();
        (shaded, df)
    }

    fn at(img: &RgbImage, x: u32, y: u32) -> [u8; 3] {
        let i = ((y * img.width + x) * 3) as usize;
        [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
    }

    #[test]
    fn pixels_take_their_band_colour_over_the_shading() {
        let (shaded, df) = ramp();
        let p = Palette::default();
        let img = draw_belts(&shaded, 40, 10, &df, &p);
        assert!(img.width > 40 && img.height >= 10);
        // x = 5: DF 0.5 % (band 1, 0.5–1); x = 25: 2.5 % (band 3, 2–3).
        for (x, k) in [(5u32, 1usize), (25, 3)] {
            let want = blend([128; 3], p.colour(k), BELT_OPACITY);
            assert_eq!(at(&img, x + 1, 5), want, "x = {x}");
        }
        // No surface: the shading untouched.
        assert_eq!(at(&img, 10, 0), [128; 3]);
    }

    #[test]
    fn contours_mark_every_band_edge_once() {
        let (shaded, df) = ramp();
        let p = Palette::default();
        let img = draw_belts(&shaded, 40, 10, &df, &p);
        // Along a row, the band edges of a 0–4 % ramp are 0.5, 1, 2 and 3 %:
        // four contour pixels, each just below an edge.
        let row: Vec<u32> = (0..40)
            .filter(|&x| at(&img, x, 5) == CONTOUR_COLOUR)
            .collect();
        assert_eq!(row, vec![4, 9, 19, 29]);
        for &x in &row {
            let here = p.band(df[5 * 40 + x as usize] as f64);
            let next = p.band(df[5 * 40 + x as usize + 1] as f64);
            assert_eq!(next, here + 1, "edge at x = {x}");
        }
    }
}
