//! Writing output files atomically: into a new temporary file in the
//! target's folder (`.NAME.PID.N.tmp`, created exclusively), renamed into
//! place only when complete. A failed write removes the temporary file and
//! leaves an existing target as it was. Before anything is written the
//! target is checked ([`crate::target::check_output`]): only a new path or
//! a writable regular file is replaced; a symbolic link is followed to the
//! file it points to, which is replaced while the link stays. A replaced
//! file keeps its permissions. Errors name the path given, never the
//! temporary file.
//!
//! ```no_run
//! # use std::path::Path;
//! skyband_image::write_atomic(Path::new("out/result.csv"), b"x,y\n1,2\n")?;
//! # Ok::<(), skyband_image::ImageError>(())
//! ```

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use skyband::analysis::belts::draw_belts;
use skyband::analysis::Palette;
use skyband::render::{tonemap, Exposure, Image, Rendered};

use crate::encode::{exr_bytes, hdr_bytes, png_bytes, Format};
use crate::provenance::Provenance;
use crate::target::{check_output, folder_of};
use crate::ImageError;

/// Writes `bytes` to `path` via a temporary sibling file and a rename,
/// after [`check_output`] (with no inputs: the caller checks those up front).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ImageError> {
    let target = check_output(path, &[])?;
    let keep_permissions = fs::metadata(&target).ok().map(|m| m.permissions());
    let (temp, mut f) = create_temp(&target).map_err(|source| ImageError::Create {
        path: path.to_path_buf(),
        source,
    })?;
    let result = (|| -> Result<(), ImageError> {
        let write_error = |source| ImageError::Write {
            path: path.to_path_buf(),
            source,
        };
        f.write_all(bytes).map_err(write_error)?;
        f.sync_all().map_err(write_error)?;
        if let Some(p) = keep_permissions {
            fs::set_permissions(&temp, p).map_err(write_error)?;
        }
        // Checked again just before the rename: the path may have changed
        // while the result was computed.
        check_output(path, &[])?;
        fs::rename(&temp, &target).map_err(|source| ImageError::Rename {
            path: path.to_path_buf(),
            source,
        })
    })();
    if result.is_err() {
        let _ = fs::remove_file(&temp);
    }
    result
}

/// Characters of the target's name kept in the temporary file's name (file
/// names are at most 255 bytes on common file systems).
const TEMP_NAME_CHARS: usize = 64;

/// Creates a new temporary file beside `target` (never opening an existing
/// one: a link planted under the temporary name is not followed).
fn create_temp(target: &Path) -> std::io::Result<(PathBuf, fs::File)> {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    // A long name is cut so that the temporary name stays a valid one.
    let name: String = target
        .file_name()
        .map(|n| n.to_string_lossy().chars().take(TEMP_NAME_CHARS).collect())
        .unwrap_or_default();
    let dir = folder_of(target);
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let temp = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
        match fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temp)
        {
            Ok(f) => return Ok((temp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Encodes an 8-bit sRGB image (`width × height × 3` bytes, rows from the
/// top) as PNG and writes it atomically.
pub fn write_png_rgb8(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[u8],
) -> Result<(), ImageError> {
    let bytes = png_bytes(pixels, width, height).map_err(|source| ImageError::Encode {
        path: path.to_path_buf(),
        source,
    })?;
    write_atomic(path, &bytes)
}

/// Writes `image` (RGB in cd/m²) to `path` in the format its extension
/// names. `.hdr` and `.exr` hold the luminance with `prov` in their headers;
/// `.png` is tone-mapped with `exposure` (`Auto` looks at the pixels whose
/// `surface_fraction` is at least ½, or at all pixels when it is `None`),
/// and `overlay` may then draw on its 8-bit RGB pixels (not called for
/// HDR and EXR).
pub fn write_image(
    path: &Path,
    image: &Image,
    surface_fraction: Option<&[f32]>,
    exposure: Exposure,
    prov: &Provenance,
    overlay: impl FnOnce(&mut [u8]),
) -> Result<(), ImageError> {
    let encoded = match Format::of(path)? {
        Format::Hdr => Ok(hdr_bytes(image, prov)),
        Format::Exr => exr_bytes(image, prov),
        Format::Png => {
            let k = tonemap::exposure_factor(image, surface_fraction, exposure);
            let mut rgb = tonemap::to_srgb8(image, k);
            overlay(&mut rgb);
            png_bytes(&rgb, image.width, image.height)
        }
    };
    let bytes = encoded.map_err(|source| ImageError::Encode {
        path: path.to_path_buf(),
        source,
    })?;
    write_atomic(path, &bytes)
}

/// Writes a rendered image as [`write_image`] does; a PNG gets the
/// daylight-factor belts of `belts` when it has them
/// (`skyband::analysis::belts`: the tone-mapped image, tinted by band, with
/// contour lines and a legend panel to its right). HDR and EXR files hold
/// luminance only.
pub fn write_rendered(
    path: &Path,
    rendered: &Rendered,
    exposure: Exposure,
    belts: Option<&Palette>,
    prov: &Provenance,
) -> Result<(), ImageError> {
    let image = &rendered.image;
    match (Format::of(path)?, belts) {
        (Format::Png, Some(palette)) => {
            let k = tonemap::exposure_factor(image, Some(&rendered.surface_fraction), exposure);
            let rgb = tonemap::to_srgb8(image, k);
            let belted = draw_belts(
                &rgb,
                image.width,
                image.height,
                &rendered.daylight_factor_percent,
                palette,
            );
            write_png_rgb8(path, belted.width, belted.height, &belted.pixels)
        }
        _ => write_image(
            path,
            image,
            Some(&rendered.surface_fraction),
            exposure,
            prov,
            |_| {},
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(w: u32, h: u32, v: f32) -> Image {
        let mut img = Image::new(w, h);
        img.pixels.fill([v; 3]);
        img
    }

    #[test]
    fn writes_each_format_and_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let img = grey(5, 4, 250.0);
        for name in ["a.hdr", "a.exr", "a.png"] {
            let p = dir.path().join(name);
            write_image(
                &p,
                &img,
                None,
                Exposure::Fixed(0.002),
                &Provenance::default(),
                |_| {},
            )
            .unwrap();
        }
        let png = image::open(dir.path().join("a.png")).unwrap().into_rgb8();
        // k·L = 0.5 linear is sRGB 188.
        assert!(png.pixels().all(|p| p.0 == [188, 188, 188]));
        let mut names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["a.exr", "a.hdr", "a.png"]);
    }

    #[test]
    fn the_overlay_draws_on_the_png_only() {
        let dir = tempfile::tempdir().unwrap();
        let img = grey(2, 1, 0.0);
        let p = dir.path().join("o.png");
        let prov = Provenance::default();
        write_image(&p, &img, None, Exposure::Auto, &prov, |rgb| rgb[0] = 255).unwrap();
        let png = image::open(&p).unwrap().into_rgb8();
        assert_eq!(png.get_pixel(0, 0).0, [255, 0, 0]);
        assert_eq!(png.get_pixel(1, 0).0, [0, 0, 0]);
        let mut called = false;
        write_image(
            &dir.path().join("o.hdr"),
            &img,
            None,
            Exposure::Auto,
            &prov,
            |_| called = true,
        )
        .unwrap();
        assert!(!called);
    }

    #[test]
    fn a_failed_write_leaves_the_target_alone() {
        let dir = tempfile::tempdir().unwrap();
        // A directory where the file should go: refused before writing.
        let target = dir.path().join("x.exr");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("keep"), b"kept").unwrap();
        let e = write_image(
            &target,
            &grey(3, 2, 1.0),
            None,
            Exposure::Auto,
            &Provenance::default(),
            |_| {},
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                ImageError::Refused {
                    reason: crate::Refusal::Directory,
                    ..
                }
            ),
            "{e:?}"
        );
        assert_eq!(e.path(), target);
        assert!(e.io_error().is_none());
        assert_eq!(fs::read(target.join("keep")).unwrap(), b"kept");
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["x.exr"]);

        // An unknown extension fails before anything is written.
        let existing = dir.path().join("x.jpg");
        fs::write(&existing, b"old").unwrap();
        let e = write_image(
            &existing,
            &grey(1, 1, 1.0),
            None,
            Exposure::Auto,
            &Provenance::default(),
            |_| {},
        )
        .unwrap_err();
        assert!(e.to_string().contains("unknown image format"), "{e}");
        assert_eq!(fs::read(&existing).unwrap(), b"old");

        // A missing folder: the system's error, before anything is written.
        let e = write_atomic(&dir.path().join("no/such/dir/x.png"), b"").unwrap_err();
        assert!(matches!(e, ImageError::Create { .. }), "{e:?}");
        assert_eq!(
            e.io_error().unwrap().kind(),
            std::io::ErrorKind::NotFound,
            "{e:?}"
        );
    }
}
