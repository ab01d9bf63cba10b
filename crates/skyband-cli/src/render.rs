//! `skyband render SCENE.toml -o OUT.(png|hdr|exr)`: an image of the scene's
//! `[camera]` view.
//!
//! ```text
//! skyband render examples/fig8/b_overcast.toml -o fig8b.png
//! skyband render scene.toml -o view.hdr --samples 6 --width 960 --height 640
//! ```
//!
//! Settings come from the command line, else the scene's `[render]` table,
//! else the defaults of `skyband::render`. The image formats and how
//! luminance maps to them are described in [`crate::image_out`].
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

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, Context, Result};
use clap::Args;
use glam::DVec3;
use skyband::render::{self, tonemap, Camera, Exposure, Projection, RenderSettings, Stage};
use skyband_scene::LoadedScene;

use crate::image_out::{self, Format, Provenance};
use crate::output::write_atomic;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Scene file (TOML) with a [camera] table.
    pub scene: PathBuf,
    /// Output image: .png (tone-mapped sRGB), .hdr (Radiance RGBE, W/sr/m²
    /// at 179 lm/W) or .exr (float RGB, cd/m²).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Anti-aliasing samples per axis at edges (1..=16; default 4 or [render] samples).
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
    if text.trim() == "auto" {
        return Ok(Exposure::Auto);
    }
    match text.trim().parse::<f64>() {
        Ok(k) if k > 0.0 && k.is_finite() => Ok(Exposure::Fixed(k)),
        _ => Err(anyhow!(
            "--exposure: {text:?} is neither \"auto\" nor a factor k > 0 in 1/(cd/m²)"
        )),
    }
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

/// One line about the sun of a loaded scene (and its site and time).
pub fn sun_description(loaded: &LoadedScene) -> String {
    let scene = &loaded.scene;
    let mut parts = Vec::new();
    if let Some(site) = &loaded.site {
        let s = site.site;
        parts.push(format!(
            "site {:.4}° {}, {:.4}° {}",
            s.latitude_deg.abs(),
            if s.latitude_deg >= 0.0 { "N" } else { "S" },
            s.longitude_deg.abs(),
            if s.longitude_deg >= 0.0 { "E" } else { "W" },
        ));
        if let Some(t) = &site.time {
            parts.push(format!("{} ({})", t.local, t.utc));
        }
    }
    match (scene.sun(), scene.sky().sun()) {
        (Some(sun), _) => parts.push(format!(
            "sun altitude {:.3}°, azimuth {:.3}°, direct normal illuminance {:.0} lux",
            sun.position.altitude_deg, sun.position.azimuth_deg, sun.direct_normal_illuminance_lux
        )),
        (None, Some(p)) => parts.push(format!(
            "sun altitude {:.3}°, azimuth {:.3}°, no direct sun",
            p.altitude_deg, p.azimuth_deg
        )),
        (None, None) => parts.push("no sun".to_owned()),
    }
    parts.join("; ")
}

/// Writes `image` to `path` in the format its extension names.
pub fn write_image(
    path: &Path,
    image: &render::Image,
    surface: Option<&[f32]>,
    exposure: Exposure,
    prov: &Provenance,
    overlay: impl FnOnce(&mut [u8]),
) -> Result<()> {
    let bytes = match Format::of(path)? {
        Format::Hdr => image_out::hdr_bytes(image, prov),
        Format::Exr => image_out::exr_bytes(image, prov)?,
        Format::Png => {
            let k = tonemap::exposure_factor(image, surface, exposure);
            let mut rgb = tonemap::to_srgb8(image, k);
            overlay(&mut rgb);
            image_out::png_bytes(&rgb, image.width, image.height)?
        }
    };
    write_atomic(path, &bytes)
}

pub fn run(args: &RenderArgs, quiet: bool) -> Result<()> {
    // Check the output name before any work.
    Format::of(&args.output)?;
    let loaded = skyband_scene::load_scene(&args.scene).map_err(|e| anyhow!("{e}"))?;
    if !quiet {
        for w in &loaded.warnings {
            eprintln!("warning: {w}");
        }
    }
    let spec = loaded.camera.ok_or_else(|| {
        anyhow!(
            "{}: no [camera] table: `skyband render` needs one (position, look_at, fov, width, height)",
            args.scene.display()
        )
    })?;
    let size = |v: Option<u32>, default: u32, what: &str| -> Result<u32> {
        match v {
            Some(0) => Err(anyhow!("--{what} must be at least 1")),
            Some(v) if v > 65_535 => Err(anyhow!("--{what} must be at most 65535")),
            Some(v) => Ok(v),
            None => Ok(default),
        }
    };
    let camera = Camera::new(
        DVec3::from_array(spec.position),
        DVec3::from_array(spec.look_at),
        DVec3::from_array(spec.up),
        spec.fov_deg,
        size(args.width, spec.width, "width")?,
        size(args.height, spec.height, "height")?,
        match spec.projection {
            skyband_scene::Projection::Perspective => Projection::Perspective,
            skyband_scene::Projection::Fisheye => Projection::Fisheye,
        },
    )
    .with_context(|| format!("{}: camera", args.scene.display()))?;
    let mut settings = RenderSettings::default();
    if let Some(s) = args.samples.or(loaded.render.samples) {
        settings.samples = s;
    }
    if let Some(t) = args.tolerance.or(loaded.render.tolerance) {
        settings.tolerance = t;
    }
    settings.exact = args.exact;
    let exposure = match &args.exposure {
        Some(e) => parse_exposure(e)?,
        None => loaded.render.exposure.unwrap_or_default(),
    };

    let spinner = spinner("rendering: kernel evaluations", quiet);
    let started = Instant::now();
    let rendered = render::render(&loaded.scene, &camera, &settings, &|stage, n| {
        if stage == Stage::Illuminance {
            spinner.inc(n as u64);
        }
    })
    .map_err(|e| anyhow!("{e}"))?;
    spinner.finish_and_clear();

    let prov = Provenance {
        command_line: command_line(),
        sky: loaded.sky_description.clone(),
        sun: sun_description(&loaded),
        view: Some(image_out::radiance_view(&camera)),
    };
    write_image(
        &args.output,
        &rendered.image,
        Some(&rendered.surface_fraction),
        exposure,
        &prov,
        |_| {},
    )?;
    if !quiet {
        let s = rendered.stats;
        eprintln!(
            "wrote {} ({} × {}, {} anti-aliased pixels, {} kernel evaluations, {:.1} s)",
            args.output.display(),
            camera.width,
            camera.height,
            s.antialiased_pixels,
            s.evaluations,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
