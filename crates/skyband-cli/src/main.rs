//! `skyband`: the command line of the skyband daylighting engine.
//!
//! ```text
//! skyband points SCENE.toml --points PTS.csv -o OUT.csv   # illuminance at given points
//! ```
//!
//! The binary only reads files, shows progress and writes results; all
//! computation is in the `skyband` engine crate, all scene parsing in
//! `skyband-scene`. Outputs are written to a temporary file beside the target
//! and renamed into place, so a failed run never leaves half a file.

mod output;
mod points;
mod progress;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "skyband",
    version,
    about = "Band-source daylighting: illuminance, daylight factors and images under CIE skies"
)]
struct Cli {
    /// Worker threads (default: all cores). Results are identical at any count.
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
        /// Output CSV file.
        #[arg(short, long)]
        output: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0 {
            eprintln!("error: --threads must be at least 1");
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
        } => points::run(scene, points, output, cli.quiet),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
