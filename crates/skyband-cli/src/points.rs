//! `skyband points`: illuminance at points from a CSV file.
//!
//! ```text
//! x,y,z,nx,ny,nz,label
//! 2.0,2.0,0.85,0,0,1,desk
//! ```
//! gives the same columns followed by `sky_lux,ground_lux,…,daylight_factor`
//! (docs/conventions.md, "Result columns"), to `OUT.csv` or, with `-o -`,
//! to standard output. Numbers are written in Rust's shortest round-trip
//! form, so equal results print equal text. The file is read by
//! `skyband_scene::points_file`.

use std::path::Path;

use anyhow::{anyhow, bail, Result};
use skyband_scene::points_file::{read_points_file, PointsFile};
use skyband_scene::Limits;

use crate::output::Destination;
use crate::progress;

/// Columns the command appends.
pub const OUTPUT_COLUMNS: [&str; 6] = skyband::Illuminance::COLUMNS;

/// The output values of one point, in the order of [`OUTPUT_COLUMNS`];
/// an error naming `what` (the point) when one is not finite.
pub fn result_values(e: &skyband::Illuminance, what: impl Fn() -> String) -> Result<[f64; 6]> {
    if let Some((column, value)) = e.non_finite_column() {
        bail!(
            "{}: the result `{column}` is not finite ({value}); the inputs are out of the \
             range the engine computes in (a sky level or coordinates far too large?)",
            what()
        );
    }
    Ok(e.values())
}

/// Reads the points file, refusing input columns the output would repeat.
pub fn read_points(path: &Path, limits: &Limits) -> Result<PointsFile> {
    let file = read_points_file(path, limits)?;
    for name in OUTPUT_COLUMNS {
        if file.headers.iter().any(|h| h == name) {
            bail!(
                "{}:1: column `{name}` would be overwritten by the output; rename it",
                path.display()
            );
        }
    }
    Ok(file)
}

/// Formats the result table (input columns, then the output columns).
pub fn format_results(
    path: &Path,
    file: &PointsFile,
    results: &[skyband::Illuminance],
) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = file.headers.clone();
    header.extend(OUTPUT_COLUMNS.iter().map(|s| s.to_string()));
    w.write_record(&header)?;
    for (k, (row, e)) in file.rows.iter().zip(results).enumerate() {
        let mut rec = row.clone();
        let what = || format!("{}: point {} of the file", path.display(), k + 1);
        for x in result_values(e, what)? {
            rec.push(format!("{x}"));
        }
        w.write_record(&rec)?;
    }
    w.into_inner()
        .map_err(|e| anyhow!("cannot format output: {e}"))
}

pub fn run(
    scene_path: &Path,
    points_path: &Path,
    output: &Path,
    limits: &Limits,
    quiet: bool,
) -> Result<()> {
    let dest = Destination::csv(output)?;
    let given = [scene_path.to_path_buf(), points_path.to_path_buf()];
    dest.check(&given)?;
    let file = read_points(points_path, limits)?;
    let loaded = crate::load(scene_path, limits)?;
    crate::print_warnings(&loaded.warnings, quiet);
    let mut inputs = loaded.inputs.clone();
    inputs.extend(given);
    dest.check(&inputs)?;
    let radiosity = progress::solve_interreflection(&loaded, quiet);
    let evaluator = loaded.evaluator(radiosity.as_ref());
    let bar = progress::bar(file.points.len() as u64, "points", quiet);
    let local = loaded.frame.points(&file.points);
    let results = evaluator.illuminance_many(&local, &|n| bar.inc(n as u64));
    bar.finish_and_clear();
    let bytes = format_results(points_path, &file, &results)?;
    dest.write(&bytes)?;
    if !quiet {
        eprintln!("wrote {} points to {}", results.len(), dest.describe());
    }
    Ok(())
}
