//! The file formats: Radiance HDR (RGBE), OpenEXR and PNG, chosen by the
//! output file's extension ([`Format::of`]), and their encoders (bytes in
//! memory; [`crate::write_image`] writes them atomically).
//!
//! How luminance maps to the files (the engine's buffer holds RGB in cd/m²,
//! see `skyband::render::film`):
//!
//! * `.hdr` / `.pic` — Radiance's own convention: each channel is radiance
//!   in W/sr/m² with the luminous efficacy of white light, 179 lm/W
//!   (Radiance `color.h`, `WHTEFFICACY`), i.e. the value in cd/m² divided by
//!   179, so that `pvalue`, `pcond`, `falsecolor` and `evalglare` read the
//!   luminance back as 179 · (0.265 R + 0.670 G + 0.065 B) — exact for grey
//!   surfaces under the (white) sky. The header has `EXPOSURE=1` (the pixels
//!   are not scaled), a `VIEW=` line for the camera (`-vtv` perspective,
//!   `-vta` angular fisheye) that evalglare needs, the command line,
//!   `SOFTWARE=` and the sky and sun. Scanlines are flat (uncompressed) RGBE.
//! * `.exr` — 32-bit float R, G, B in cd/m², with the standard
//!   `whiteLuminance` attribute set to 1 (one unit = 1 cd/m²) and the same
//!   provenance in `comments` and `software`.
//! * `.png` — 8-bit sRGB through the tone map of `skyband::render::tonemap`
//!   (linear with a clip at the exposure's white, then the sRGB curve).
//!
//! ```toml
//! [render]
//! exposure = "auto"      # PNG only; HDR and EXR hold absolute values
//! ```

use std::io::Cursor;
use std::path::Path;

use skyband::render::Image;

use crate::provenance::{line, Provenance};
use crate::ImageError;

/// Luminous efficacy of Radiance's white light, lm/W (`color.h` WHTEFFICACY).
pub const WHITE_EFFICACY_LM_PER_W: f64 = 179.0;

/// An image file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Png,
    Hdr,
    Exr,
}

impl Format {
    /// The format named by `path`'s extension (`.png`; `.hdr` or `.pic`;
    /// `.exr`; any case).
    pub fn of(path: &Path) -> Result<Format, ImageError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("hdr") | Some("pic") => Ok(Format::Hdr),
            Some("exr") => Ok(Format::Exr),
            _ => Err(ImageError::UnknownFormat {
                path: path.to_path_buf(),
            }),
        }
    }

    /// The format's name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Format::Png => "PNG",
            Format::Hdr => "Radiance HDR",
            Format::Exr => "OpenEXR",
        }
    }
}

/// An encoder's failure (the format and the encoder's message).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{} encoder: {message}", format.name())]
pub struct EncodeError {
    pub format: Format,
    pub message: String,
}

/// Radiance's float-to-RGBE conversion (`color.c` setcolr): a shared
/// exponent from the largest channel, 8-bit mantissas.
pub fn rgbe(rgb: [f64; 3]) -> [u8; 4] {
    let v = rgb[0].max(rgb[1]).max(rgb[2]);
    if v.is_nan() || v <= 1e-32 || !v.is_finite() {
        return [0, 0, 0, 0];
    }
    // frexp: v = m · 2^e with m in [0.5, 1).
    let e = v.log2().floor() as i32 + 1;
    let mut m = v / 2f64.powi(e);
    let mut e = e;
    if m >= 1.0 {
        m /= 2.0;
        e += 1;
    } else if m < 0.5 {
        m *= 2.0;
        e -= 1;
    }
    if e + 128 > 255 {
        return [255, 255, 255, 255];
    }
    if e + 128 < 0 {
        return [0, 0, 0, 0];
    }
    let scale = m * 256.0 / v;
    let c = |x: f64| (x.max(0.0) * scale).min(255.0) as u8;
    [c(rgb[0]), c(rgb[1]), c(rgb[2]), (e + 128) as u8]
}

/// The image as a Radiance picture (W/sr/m², 179 lm/W).
pub fn hdr_bytes(image: &Image, prov: &Provenance) -> Vec<u8> {
    let mut head = String::from("#?RADIANCE\n");
    if !prov.command_line.is_empty() {
        head.push_str(&line(&prov.command_line));
        head.push('\n');
    }
    head.push_str(&format!(
        "SOFTWARE= skyband {}\n",
        env!("CARGO_PKG_VERSION")
    ));
    if let Some(v) = &prov.view {
        head.push_str(&format!("VIEW= {}\n", line(v)));
    }
    head.push_str("EXPOSURE=1.000000e+00\n");
    head.push_str(&format!("SKYBAND_SKY= {}\n", line(&prov.sky)));
    head.push_str(&format!("SKYBAND_SUN= {}\n", line(&prov.sun)));
    head.push_str("SKYBAND_UNITS= W/sr/m2 at 179 lm/W (cd/m2 = 179 * value)\n");
    head.push_str("FORMAT=32-bit_rle_rgbe\n\n");
    head.push_str(&format!("-Y {} +X {}\n", image.height, image.width));
    let mut out = head.into_bytes();
    out.reserve(image.pixels.len() * 4);
    for p in &image.pixels {
        out.extend_from_slice(&rgbe([
            p[0] as f64 / WHITE_EFFICACY_LM_PER_W,
            p[1] as f64 / WHITE_EFFICACY_LM_PER_W,
            p[2] as f64 / WHITE_EFFICACY_LM_PER_W,
        ]));
    }
    out
}

/// The image as OpenEXR, RGB 32-bit float in cd/m².
pub fn exr_bytes(image: &Image, prov: &Provenance) -> Result<Vec<u8>, EncodeError> {
    use exr::prelude::*;
    let (w, h) = (image.width as usize, image.height as usize);
    let mut attributes = LayerAttributes::named("");
    attributes.white_luminance = Some(1.0);
    attributes.software_name = Some(Text::from(
        format!("skyband {}", env!("CARGO_PKG_VERSION")).as_str(),
    ));
    let mut comments = format!("cd/m2; sky: {}; sun: {}", prov.sky, prov.sun);
    if let Some(v) = &prov.view {
        comments.push_str(&format!("; view: {v}"));
    }
    if !prov.command_line.is_empty() {
        comments.push_str(&format!("; command: {}", prov.command_line));
    }
    // EXR text attributes are Latin-1: keep to ASCII.
    let ascii: String = comments
        .chars()
        .map(|c| if c.is_ascii() { c } else { '?' })
        .collect();
    attributes.comments = Some(Text::from(ascii.as_str()));
    let pixels = &image.pixels;
    let layer = Layer::new(
        (w, h),
        attributes,
        Encoding::FAST_LOSSLESS,
        SpecificChannels::rgb(|pos: Vec2<usize>| {
            let p = pixels[pos.y() * w + pos.x()];
            (p[0], p[1], p[2])
        }),
    );
    let img = exr::image::Image::from_layer(layer);
    let mut cursor = Cursor::new(Vec::new());
    img.write()
        .non_parallel()
        .to_buffered(&mut cursor)
        .map_err(|e| EncodeError {
            format: Format::Exr,
            message: e.to_string(),
        })?;
    Ok(cursor.into_inner())
}

/// 8-bit RGB as PNG.
pub fn png_bytes(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, EncodeError> {
    use image::ImageEncoder;
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| EncodeError {
            format: Format::Png,
            message: e.to_string(),
        })?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test_image() -> Image {
        let mut img = Image::new(7, 3);
        for (i, p) in img.pixels.iter_mut().enumerate() {
            let v = 0.37 * (i as f32 + 1.0).powi(3);
            *p = [v, v * 0.5, v * 2.0];
        }
        img.pixels[4] = [0.0; 3];
        img
    }

    #[test]
    fn hdr_reads_back_with_the_image_crate() {
        let img = test_image();
        let bytes = hdr_bytes(&img, &Provenance::default());
        let dec = image::codecs::hdr::HdrDecoder::new(std::io::BufReader::new(&bytes[..])).unwrap();
        let meta = dec.metadata();
        assert_eq!((meta.width, meta.height), (7, 3));
        let back = image::DynamicImage::from_decoder(dec)
            .unwrap()
            .into_rgb32f();
        for (i, p) in back.pixels().enumerate() {
            for c in 0..3 {
                let want = img.pixels[i][c] as f64;
                let got = p.0[c] as f64 * WHITE_EFFICACY_LM_PER_W;
                // RGBE keeps 8 bits of mantissa of the largest channel.
                let max = img.pixels[i].iter().fold(0.0f32, |a, b| a.max(*b)) as f64;
                assert!(
                    (got - want).abs() <= max / 128.0 + 1e-30,
                    "{i} {c}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn rgbe_matches_radiance_for_powers_of_two() {
        // 1.0 = 0.5 · 2^1: mantissa 128, exponent 129.
        assert_eq!(rgbe([1.0, 0.5, 0.0]), [128, 64, 0, 129]);
        assert_eq!(rgbe([0.0; 3]), [0, 0, 0, 0]);
    }

    #[test]
    fn exr_reads_back_exactly() {
        let img = test_image();
        let bytes = exr_bytes(&img, &Provenance::default()).unwrap();
        use exr::prelude::*;
        let back = exr::prelude::read()
            .no_deep_data()
            .largest_resolution_level()
            .rgb_channels(
                |res, _| vec![[0.0f32; 3]; res.width() * res.height()],
                |buf: &mut Vec<[f32; 3]>, pos, (r, g, b): (f32, f32, f32)| {
                    buf[pos.y() * 7 + pos.x()] = [r, g, b];
                },
            )
            .first_valid_layer()
            .all_attributes()
            .from_buffered(std::io::Cursor::new(bytes))
            .unwrap();
        assert_eq!(back.layer_data.channel_data.pixels, img.pixels);
        assert_eq!(back.layer_data.attributes.white_luminance, Some(1.0));
    }

    #[test]
    fn format_follows_the_extension() {
        assert_eq!(Format::of(Path::new("a/b.PNG")).unwrap(), Format::Png);
        assert_eq!(Format::of(Path::new("x.hdr")).unwrap(), Format::Hdr);
        assert_eq!(Format::of(Path::new("x.exr")).unwrap(), Format::Exr);
        assert!(Format::of(Path::new("x.jpg")).is_err());
        assert!(Format::of(Path::new("x")).is_err());
    }
}
