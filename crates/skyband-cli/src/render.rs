//! `skyband render SCENE.toml -o OUT.(png|hdr|exr)`: an image of the scene's
//! `[camera]` view.
//!
//! ```text
//! skyband render examples/fig8/b_overcast.toml -o fig8b.png
//! skyband render scene.toml -o view.hdr --samples 6 --width 960 --height 640
//! ```
//!
//! Settings come from the command line, else the scene's `[render]` table,
//! else the defaults of `skyband::render` (`skyband_image::render_view`,
//! shared with the Python package). The image formats and how luminance
//! maps to them are described in `skyband_image::encode`.
//!
//! ```toml
//! [camera]
//! position = [20.0, -30.0, 8.0]
//! look_at = [0.0, 0.0, 2.0]
//! fov = 50.0
//! width = 480
//! height = 320
//! [render]
//! samples = 4
//! ```

use std::path::PathBuf;
use std::time::Instant;

use crate::progress;
use anyhow::{anyhow, Result};
use clap::Args;
use skyband::render::{self, Exposure, Stage};
use skyband_image::{write_rendered, Format, Provenance};
use skyband_scene::Limits;
use skyband_scene::{render_view, sun_description, RenderOptions, RenderSpec, ViewError};

use crate::output::{check_file, refuse_stdout};

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Scene file (TOML) with a [camera] table.
    pub scene: PathBuf,
    /// Output image: .png (tone-mapped sRGB), .hdr (Radiance RGBE, W/sr/m²
    /// at 179 lm/W) or .exr (float RGB, cd/m²).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Anti-aliasing samples per axis at edges, twice as many on shadows' edges (1..=16; default 4 or [render] samples).
    #[arg(long)]
    pub samples: Option<u32>,
    /// PNG exposure: "auto" or a factor k in 1/(cd/m²) (k·L = 1 is white).
    #[arg(long)]
    pub exposure: Option<String>,
    /// Image width in pixels (default: the [camera] width).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (default: the [camera] height).
    #[arg(long)]
    pub height: Option<u32>,
    /// Relative tolerance of the interpolation's error test (expert; default 0.01).
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Run the band kernel at every sample instead of interpolating (slow;
    /// for checking).
    #[arg(long)]
    pub exact: bool,
    /// Draw daylight-factor colour belts over the image, with contour lines
    /// and a legend (PNG only; default [render] belts).
    #[arg(long)]
    pub belts: bool,
    /// Band edges of the belts, percent (default [render] belt_thresholds,
    /// else 0.5,1,2,3,5,10).
    #[arg(long, value_delimiter = ',')]
    pub bands: Option<Vec<f64>>,
}

/// A counter on standard error (only on a terminal, not when quiet).
pub fn spinner(what: &str, quiet: bool) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {msg} {pos} ({per_sec}, {elapsed})")
            .expect("valid progress template"),
    );
    bar.set_message(what.to_string());
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}

/// Parses `--exposure`.
pub fn parse_exposure(text: &str) -> Result<Exposure> {
    Exposure::parse(text).ok_or_else(|| {
        anyhow!(
            "--exposure: {text:?} is neither {}",
            skyband::render::tonemap::EXPOSURE_EXPECTED.replacen(" or ", " nor ", 1)
        )
    })
}

/// The command line as typed (arguments with spaces quoted).
pub fn command_line() -> String {
    std::env::args()
        .map(|a| {
            if a.contains(char::is_whitespace) || a.is_empty() {
                format!("'{a}'")
            } else {
                a
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

pub fn run(args: &RenderArgs, limits: &Limits, quiet: bool) -> Result<()> {
    // Check the output before any work.
    refuse_stdout(&args.output, "an image")?;
    let format = Format::of(&args.output)?;
    check_file(&args.output, std::slice::from_ref(&args.scene))?;
    if (args.belts || args.bands.is_some()) && format != Format::Png {
        return Err(anyhow!(
            "{}: colour belts are drawn on PNG images only (HDR and EXR hold luminance)",
            args.output.display()
        ));
    }
    let loaded = crate::load(&args.scene, limits)?;
    crate::print_warnings(&loaded.warnings, quiet);
    check_file(&args.output, &loaded.inputs)?;
    let options = RenderOptions {
        width: args.width,
        height: args.height,
        exact: args.exact,
        render: RenderSpec {
            samples: args.samples,
            tolerance: args.tolerance,
            exposure: args.exposure.as_deref().map(parse_exposure).transpose()?,
            belts: (args.belts || args.bands.is_some()).then_some(true),
            belt_thresholds: args.bands.clone(),
        },
    };
    let view = render_view(&loaded, &options).map_err(|e| match e {
        // Overrides of the size are the command line's options.
        ViewError::TooSmall { .. } | ViewError::TooLarge { .. } => anyhow!("--{e}"),
        ViewError::BeltThresholds { message } if args.bands.is_some() => {
            anyhow!("--bands: {message}")
        }
        e => anyhow!(e),
    })?;
    let camera = view.camera;
    check_pixels(limits, camera.width, camera.height, "--width × --height")?;

    let started = Instant::now();
    let radiosity = progress::solve_interreflection(&loaded, quiet);
    let evaluator = loaded.evaluator(radiosity.as_ref());
    let spinner = spinner("rendering: kernel evaluations", quiet);
    // The scene may be turned and moved into the sky's frame; the camera follows it.
    let local_camera = loaded.frame.camera(&camera);
    let rendered = render::render(&evaluator, &local_camera, &view.settings, &|stage, n| {
        if stage == Stage::Illuminance {
            spinner.inc(n as u64);
        }
    })
    .map_err(|e| anyhow!("{e}"))?;
    spinner.finish_and_clear();

    let prov = Provenance::new(
        command_line(),
        loaded.sky_description.clone(),
        sun_description(&loaded),
        Some(&camera),
    );
    write_rendered(
        &args.output,
        &rendered,
        view.exposure,
        view.belts.as_ref(),
        &prov,
    )?;
    if !quiet {
        let s = rendered.stats;
        eprintln!(
            "wrote {} ({} × {}, {} anti-aliased pixels, {} kernel evaluations of which {} at \
             sub-pixel features, {:.1} s)",
            args.output.display(),
            camera.width,
            camera.height,
            s.antialiased_pixels,
            s.evaluations,
            s.orphan_evaluations,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// Refuses an image of more pixels than the limit (`what`: the options
/// that set the size).
pub fn check_pixels(limits: &Limits, width: u32, height: u32, what: &str) -> Result<()> {
    limits
        .check_pixels(width, height, what)
        .map_err(|m| anyhow!(m))
}
