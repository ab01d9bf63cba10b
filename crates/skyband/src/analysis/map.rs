//! Pictures of daylight factors: a top view of a grid coloured by band, with
//! a legend, drawn into an sRGB raster (the CLI encodes it as PNG). The
//! legend and its text (a built-in 5 × 7 pixel font, so no font files are
//! needed) are shared with the colour belts over rendered images.

use glam::DVec3;

use super::palette::Palette;

/// An 8-bit sRGB image, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct RgbImage {
    pub width: u32,
    pub height: u32,
    /// `width · height · 3` bytes.
    pub pixels: Vec<u8>,
}

impl RgbImage {
    pub fn new(width: u32, height: u32, fill: [u8; 3]) -> Self {
        let mut pixels = Vec::with_capacity((width * height * 3) as usize);
        for _ in 0..width * height {
            pixels.extend_from_slice(&fill);
        }
        Self {
            width,
            height,
            pixels,
        }
    }

    pub fn set(&mut self, x: u32, y: u32, c: [u8; 3]) {
        if x < self.width && y < self.height {
            let i = ((y * self.width + x) * 3) as usize;
            self.pixels[i..i + 3].copy_from_slice(&c);
        }
    }

    pub fn fill_rect(&mut self, x0: u32, y0: u32, w: u32, h: u32, c: [u8; 3]) {
        for y in y0..(y0 + h).min(self.height) {
            for x in x0..(x0 + w).min(self.width) {
                self.set(x, y, c);
            }
        }
    }
}

/// Text scale of the legend (each font pixel is this many image pixels).
const TEXT_SCALE: u32 = 2;
const GLYPH_W: u32 = 5;
const GLYPH_H: u32 = 7;

/// 5 × 7 glyphs, one byte per row, bit 4 leftmost (a classic LCD font).
fn glyph(c: char) -> [u8; 7] {
    match c.to_ascii_uppercase() {
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '.' => [0, 0, 0, 0, 0, 0x0C, 0x0C],
        '%' => [0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03],
        '<' => [0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02],
        '>' => [0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08],
        '=' => [0, 0, 0x1F, 0, 0x1F, 0, 0],
        '-' => [0, 0, 0, 0x1F, 0, 0, 0],
        '(' => [0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02],
        ')' => [0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08],
        'A' => [0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11],
        'C' => [0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E],
        'D' => [0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C],
        'E' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F],
        'F' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10],
        'G' => [0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F],
        'H' => [0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'I' => [0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E],
        'L' => [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F],
        'M' => [0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11],
        'N' => [0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11],
        'O' => [0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'R' => [0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11],
        'S' => [0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E],
        'T' => [0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        'U' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'Y' => [0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04],
        _ => [0; 7],
    }
}

/// Draws `text` with its top-left corner at (x, y).
pub fn draw_text(img: &mut RgbImage, x: u32, y: u32, text: &str, c: [u8; 3]) {
    for (k, ch) in text.chars().enumerate() {
        let g = glyph(ch);
        let gx = x + k as u32 * (GLYPH_W + 1) * TEXT_SCALE;
        for (row, bits) in g.iter().enumerate() {
            for col in 0..GLYPH_W {
                if bits & (1 << (GLYPH_W - 1 - col)) != 0 {
                    img.fill_rect(
                        gx + col * TEXT_SCALE,
                        y + row as u32 * TEXT_SCALE,
                        TEXT_SCALE,
                        TEXT_SCALE,
                        c,
                    );
                }
            }
        }
    }
}

/// Width in pixels of the legend drawn by [`draw_legend`].
pub fn legend_width(palette: &Palette, title: &str) -> u32 {
    let longest = (0..palette.band_count())
        .map(|k| palette.label(k).len())
        .max()
        .unwrap_or(1)
        .max(7)
        .max(title.chars().count().saturating_sub(3)) as u32;
    20 + 24 + 8 + longest * (GLYPH_W + 1) * TEXT_SCALE
}

/// Height of one legend row, pixels.
const LEGEND_LINE_PX: u32 = GLYPH_H * TEXT_SCALE + 10;

/// Height in pixels of the legend drawn by [`draw_legend`].
pub fn legend_height(palette: &Palette) -> u32 {
    LEGEND_LINE_PX * (palette.band_count() as u32 + 1) + 10
}

/// Legend title of daylight-factor pictures.
pub const DF_TITLE: &str = "DF (%)";

/// Draws the legend (`title`, e.g. [`DF_TITLE`], then a swatch and a label
/// per band, highest on top) with its top-left corner at (x, y); returns
/// its height.
pub fn draw_legend(
    img: &mut RgbImage,
    x: u32,
    y: u32,
    palette: &Palette,
    background: [u8; 3],
    title: &str,
) -> u32 {
    let line = LEGEND_LINE_PX;
    let height = legend_height(palette);
    img.fill_rect(x, y, legend_width(palette, title), height, background);
    let ink = if background.iter().map(|&c| c as u32).sum::<u32>() > 3 * 128 {
        [0, 0, 0]
    } else {
        [255, 255, 255]
    };
    draw_text(img, x + 10, y + 8, title, ink);
    for (row, k) in (0..palette.band_count()).rev().enumerate() {
        let ty = y + 8 + line * (row as u32 + 1);
        img.fill_rect(
            x + 10,
            ty - 2,
            24,
            GLYPH_H * TEXT_SCALE + 4,
            palette.colour(k),
        );
        draw_text(img, x + 10 + 24 + 8, ty, &palette.label(k), ink);
    }
    height
}

/// Background of the grid map.
const MAP_BACKGROUND: [u8; 3] = [255, 255, 255];
/// Cells of points without a value (NaN: no valid hour of a year).
const NO_VALUE: [u8; 3] = [200, 200, 200];
/// Pixels along the map's longer side (before the legend).
const MAP_SIZE_PX: f64 = 480.0;

/// A top view (x to the right, y up) of grid points coloured by the band of
/// their value (grey for NaN), each point a square cell, with the legend
/// (headed `title`) to the right.
pub fn grid_map(
    points: &[(DVec3, DVec3)],
    values: &[f64],
    palette: &Palette,
    title: &str,
) -> RgbImage {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for (p, _) in points {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let n = points.len().max(1) as f64;
    let extent = (hi - lo).max(DVec3::splat(1e-6));
    // Cell size: the lattice spacing for regular grids (area per point).
    let cell_m = ((extent.x.max(1e-3) * extent.y.max(1e-3)) / n)
        .sqrt()
        .max(1e-3);
    let (w_m, h_m) = (extent.x + cell_m, extent.y + cell_m);
    let scale = MAP_SIZE_PX / w_m.max(h_m);
    let (w, h) = (
        (w_m * scale).ceil() as u32 + 20,
        (h_m * scale).ceil() as u32 + 20,
    );
    let legend = legend_width(palette, title);
    let legend_h = legend_height(palette);
    let mut img = RgbImage::new(w + legend + 10, h.max(legend_h + 20), MAP_BACKGROUND);
    let cell_px = (cell_m * scale).ceil().max(1.0) as u32;
    for ((p, _), &v) in points.iter().zip(values) {
        let x = ((p.x - lo.x) * scale + 10.0).round() as u32;
        // y grows up in the world, down in the image.
        let y = ((hi.y - p.y) * scale + 10.0).round() as u32;
        let c = if v.is_nan() {
            NO_VALUE
        } else {
            palette.colour(palette.band(v))
        };
        img.fill_rect(x, y, cell_px, cell_px, c);
    }
    draw_legend(&mut img, w + 5, 10, palette, MAP_BACKGROUND, title);
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_take_their_band_colour() {
        let pts: Vec<(DVec3, DVec3)> = (0..4)
            .flat_map(|j| (0..4).map(move |i| (DVec3::new(i as f64, j as f64, 0.0), DVec3::Z)))
            .collect();
        let values: Vec<f64> = (0..16).map(|k| k as f64).collect();
        let p = Palette::default();
        let img = grid_map(&pts, &values, &p, DF_TITLE);
        // The point (0, 0) (value 0) is at the bottom-left of the map.
        let at = |x: u32, y: u32| {
            let i = ((y * img.width + x) * 3) as usize;
            [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
        };
        // 4 × 4 points 1 m apart: cells of 0.75 m (area per point), the
        // map 3.75 m wide at 480 px, so 128 px per metre.
        let px = |m: f64| (m * 128.0 + 10.0).round() as u32;
        assert_eq!(at(px(0.0) + 5, px(3.0) + 5), p.colour(p.band(0.0)));
        // The point (3, 3) (value 15, band ≥ 10) is at the top right.
        assert_eq!(at(px(3.0) + 5, px(0.0) + 5), p.colour(p.band(15.0)));
        assert_eq!(at(px(3.0) + 5, px(0.0) + 5), [0xfd, 0xe7, 0x25]);
    }
}
