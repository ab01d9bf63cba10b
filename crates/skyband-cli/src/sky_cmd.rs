//! `skyband sky SCENE.toml -o sky.(png|hdr|exr)`: a fisheye picture of the
//! scene's sky luminance distribution (zenith at the centre, horizon on the
//! circle, north up, east left: the dome seen from below), with the sun
//! marked by a red ring on the PNG. Only the sky is drawn, no geometry and
//! no sun disc; the HDR and EXR files hold the luminance (see
//! `skyband_image::encode`), with the sun's position in their headers.
//!
//! ```text
//! skyband sky examples/fig7/d_clear.toml -o clear-sky.png --size 600
//! ```
//!
//! ```toml
//! [sky]
//! model = "cie-clear"
//! [sun]
//! altitude = 40.0
//! azimuth = 225.0
//! ```

use std::path::PathBuf;

use anyhow::{anyhow, Result};
use clap::Args;
use skyband::render::sky_view::{mark_sun, sky_view};

use skyband_image::{write_image, Format, Provenance};

use skyband_scene::Limits;

use crate::output::{check_file, refuse_stdout};
use crate::render::{check_pixels, command_line, parse_exposure};

/// Largest `--size`, pixels.
const MAX_SIZE: u32 = 16_384;

/// Default picture size, pixels.
const DEFAULT_SIZE: u32 = 512;
/// Radius of the sun marker as a fraction of the picture size (at least
/// [`MIN_MARK_RADIUS_PX`]).
const MARK_RADIUS_FRACTION: f64 = 1.0 / 50.0;
const MIN_MARK_RADIUS_PX: f64 = 5.0;

#[derive(Args, Debug)]
pub struct SkyArgs {
    /// Scene file (TOML); only its sky and sun are used.
    pub scene: PathBuf,
    /// Output image (.png, .hdr or .exr).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Width and height of the picture, pixels.
    #[arg(long, default_value_t = DEFAULT_SIZE)]
    pub size: u32,
    /// PNG exposure: "auto" (the 99th percentile of the sky at 80 % of white) or a
    /// factor k in 1/(cd/m²).
    #[arg(long)]
    pub exposure: Option<String>,
}

pub fn run(args: &SkyArgs, limits: &Limits, quiet: bool) -> Result<()> {
    refuse_stdout(&args.output, "an image")?;
    Format::of(&args.output)?;
    if args.size == 0 || args.size > MAX_SIZE {
        return Err(anyhow!("--size must be 1..={MAX_SIZE}, got {}", args.size));
    }
    check_pixels(limits, args.size, args.size, "--size")?;
    check_file(&args.output, std::slice::from_ref(&args.scene))?;
    let loaded = crate::load(&args.scene, limits)?;
    crate::print_warnings(&loaded.warnings, quiet);
    check_file(&args.output, &loaded.inputs)?;
    let exposure = match &args.exposure {
        Some(e) => parse_exposure(e)?,
        None => loaded.render.exposure.unwrap_or_default(),
    };
    let view = sky_view(&loaded.daylight, args.size);
    let prov = Provenance::new(
        command_line(),
        loaded.sky_description.clone(),
        skyband_scene::sun_description(&loaded),
        Some(&loaded.frame.camera_to_file(&view.camera)),
    );
    let (w, h) = (view.image.width, view.image.height);
    let radius = (args.size as f64 * MARK_RADIUS_FRACTION).max(MIN_MARK_RADIUS_PX);
    write_image(&args.output, &view.image, None, exposure, &prov, |rgb| {
        if let Some(at) = view.sun_at {
            mark_sun(rgb, w, h, at, radius);
        }
    })?;
    if !quiet {
        eprintln!(
            "wrote {} ({} × {}; {})",
            args.output.display(),
            w,
            h,
            match view.sun_at {
                Some(_) => "sun marked",
                None => "no sun above the horizon",
            }
        );
    }
    Ok(())
}
