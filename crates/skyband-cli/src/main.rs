//! `skyband`: the command line of the skyband daylighting engine.
//!
//! ```text
//! skyband points SCENE.toml --points PTS.csv -o OUT.csv   # illuminance at given points
//! skyband render SCENE.toml -o OUT.(png|hdr|exr)          # an image of the [camera] view
//! skyband sky SCENE.toml -o sky.(png|hdr|exr)             # the sky's luminance, fisheye
//! skyband sun SCENE.toml | --latitude … --time …          # solar altitude and azimuth (SPA)
//! skyband annual SCENE.toml --weather W.epw -o OUT.csv    # sDA, ASE, UDI, EN 17037 over a year
//! ```
//!
//! The binary only reads files, shows progress and writes results; all
//! computation is in the `skyband` engine crate, all scene parsing in
//! `skyband-scene`. Outputs are written to a temporary file beside the target
//! and renamed into place, so a failed run never leaves half a file; they
//! go only to new paths or writable regular files that are not inputs of
//! the run (`-o -`: CSV to standard output), and sizes are checked against
//! the limits of `skyband_scene::limits` before any work
//! (`docs/reliability.md`).

mod annual;
mod glare;
mod grid;
mod npy;
mod output;
mod points;
mod progress;
mod render;
mod sky_cmd;
mod sun_cmd;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use skyband_scene::echo::shorten_words;
use skyband_scene::Limits;

/// Most worker threads `--threads` takes (far more than any machine's
/// cores; a typo such as 100000 is refused before any thread starts).
const MAX_THREADS: usize = 1024;

#[derive(Parser, Debug)]
#[command(
    name = "skyband",
    version,
    about = "Band-source daylighting: illuminance, daylight factors and images under CIE skies"
)]
struct Cli {
    /// Worker threads, 1..=1024 (default: all cores). Results are identical at any count.
    #[arg(long, global = true)]
    threads: Option<usize>,
    /// No progress bar or warnings on standard error.
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Illuminance and daylight factor at points read from a CSV file.
    ///
    /// Input columns x,y,z,nx,ny,nz (metres; the normal need not be unit);
    /// other columns are passed through. Output adds sky_lux (all light but
    /// direct sun), ground_lux (its part from the ground), sun_lux,
    /// total_lux and daylight_factor (percent).
    Points {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Points file (CSV with a header row).
        #[arg(long)]
        points: PathBuf,
        /// Output CSV file (.csv), or `-` for standard output.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Illuminance and daylight factor on the scene's [[grid]] tables, with a
    /// JSON summary (OUT.json) and a top-view colour map per grid (OUT.<grid>.png).
    Grid {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output CSV file (.csv; the summary and maps go beside it), or `-`
        /// for the CSV alone on standard output.
        #[arg(short, long)]
        output: PathBuf,
        /// Only these grids (repeatable; default all).
        #[arg(long = "grid")]
        grids: Vec<String>,
        /// Daylight factors (%) whose share of each grid is reported.
        #[arg(long, value_delimiter = ',', default_values_t = [1.0, 2.0, 5.0])]
        thresholds: Vec<f64>,
        /// Band edges (%) of the colour maps.
        #[arg(long, value_delimiter = ',', default_values_t = [0.5, 1.0, 2.0, 3.0, 5.0, 10.0])]
        bands: Vec<f64>,
        /// Do not write the colour maps.
        #[arg(long)]
        no_maps: bool,
    },
    /// An image of the scene's [camera] view: PNG (tone-mapped sRGB), HDR
    /// (Radiance RGBE, W/sr/m² at 179 lm/W) or EXR (float RGB, cd/m²).
    Render(render::RenderArgs),
    /// A fisheye picture of the sky's luminance (zenith at the centre, north
    /// up, east left), with the sun marked on the PNG.
    Sky(sky_cmd::SkyArgs),
    /// The sun's altitude and azimuth for a site and time (NREL SPA).
    Sun(sun_cmd::SunArgs),
    /// Climate-based annual daylight (sDA, ASE, UDI, EN 17037) from an EPW
    /// weather file, at points or on the scene's grids.
    Annual(annual::AnnualArgs),
    /// Daylight glare probability (DGP) and vertical eye illuminance of
    /// views (the scene's [[view]]s or --position/--direction), each from a
    /// 180° fisheye rendered from the eye.
    Glare(glare::GlareArgs),
}

/// Loads a scene within `limits`, about a local origin when it lies far
/// from the file's origin (`skyband_scene::local_frame`): callers map query
/// points, normals and cameras through `loaded.frame`.
pub fn load(path: &std::path::Path, limits: &Limits) -> anyhow::Result<skyband_scene::LoadedScene> {
    let options = skyband_scene::LoadOptions {
        limits: *limits,
        local_frame: true,
    };
    skyband_scene::load_scene_with(path, &options).map_err(|e| anyhow::anyhow!("{e}"))
}

/// Prints the warnings of a scene load (each word cut to a sane length).
pub fn print_warnings(warnings: &[String], quiet: bool) {
    if !quiet {
        for w in warnings {
            eprintln!("warning: {}", shorten_words(w));
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let limits = match Limits::from_env() {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {}", shorten_words(&e.to_string()));
            return ExitCode::from(2);
        }
    };
    if let Some(n) = cli.threads {
        if n == 0 || n > MAX_THREADS {
            eprintln!("error: --threads must be 1..={MAX_THREADS}, got {n}");
            return ExitCode::from(2);
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("error: cannot start {n} threads: {e}");
            return ExitCode::FAILURE;
        }
    }
    let result = match &cli.command {
        Command::Points {
            scene,
            points,
            output,
        } => points::run(scene, points, output, &limits, cli.quiet),
        Command::Grid {
            scene,
            output,
            grids,
            thresholds,
            bands,
            no_maps,
        } => grid::run(grid::GridArgs {
            scene,
            output,
            names: grids,
            shares: thresholds,
            bands,
            maps: !no_maps,
            limits: &limits,
            quiet: cli.quiet,
        }),
        Command::Render(args) => render::run(args, &limits, cli.quiet),
        Command::Sky(args) => sky_cmd::run(args, &limits, cli.quiet),
        Command::Sun(args) => sun_cmd::run(args, cli.quiet),
        Command::Annual(args) => annual::run(args, &limits, cli.quiet),
        Command::Glare(args) => glare::run(args, &limits, cli.quiet),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", shorten_words(&format!("{e:#}")));
            ExitCode::FAILURE
        }
    }
}
