//! `skyband points`: illuminance at points from a CSV file.
//!
//! ```text
//! x,y,z,nx,ny,nz,label
//! 2.0,2.0,0.85,0,0,1,desk
//! ```
//! gives the same columns followed by `sky_lux,ground_lux,sun_lux,total_lux,
//! daylight_factor` (docs/conventions.md, "Result columns"). Numbers are written in Rust's shortest
//! round-trip form, so equal results print equal text.

use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use glam::DVec3;

use crate::output::write_atomic;
use crate::progress;

/// Input columns that locate a point, in order.
pub const INPUT_COLUMNS: [&str; 6] = ["x", "y", "z", "nx", "ny", "nz"];
/// Columns the command appends.
pub const OUTPUT_COLUMNS: [&str; 6] = skyband::Illuminance::COLUMNS;

/// The output values of one point, in the order of [`OUTPUT_COLUMNS`].
pub fn result_values(e: &skyband::Illuminance) -> [f64; 6] {
    e.values()
}

/// Points read from a CSV file, with the rows kept for pass-through.
pub struct PointsFile {
    pub headers: Vec<String>,
    pub rows: Vec<Vec<String>>,
    pub points: Vec<(DVec3, DVec3)>,
}

pub fn read_points(path: &Path) -> Result<PointsFile> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read points file {}", path.display()))?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers: Vec<String> = reader
        .headers()
        .with_context(|| format!("{}: cannot read the header row", path.display()))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut index = [0usize; 6];
    for (k, name) in INPUT_COLUMNS.iter().enumerate() {
        index[k] = headers.iter().position(|h| h == name).ok_or_else(|| {
            anyhow!(
                "{}:1: missing column `{name}` (need x,y,z,nx,ny,nz)",
                path.display()
            )
        })?;
    }
    for name in OUTPUT_COLUMNS {
        if headers.iter().any(|h| h == name) {
            bail!(
                "{}:1: column `{name}` would be overwritten by the output; rename it",
                path.display()
            );
        }
    }
    let mut rows = Vec::new();
    let mut points = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            anyhow!("{}:{line}: malformed CSV row: {e}", path.display())
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let mut v = [0.0f64; 6];
        for (k, &i) in index.iter().enumerate() {
            let cell = record.get(i).unwrap_or("");
            let x: f64 = cell.parse().map_err(|_| {
                anyhow!(
                    "{}:{line}: column `{}`: `{cell}` is not a number",
                    path.display(),
                    INPUT_COLUMNS[k]
                )
            })?;
            if !x.is_finite() {
                bail!(
                    "{}:{line}: column `{}`: `{cell}` is not finite",
                    path.display(),
                    INPUT_COLUMNS[k]
                );
            }
            v[k] = x;
        }
        let n = DVec3::new(v[3], v[4], v[5]);
        if n.length() == 0.0 {
            bail!("{}:{line}: the normal (nx, ny, nz) is zero", path.display());
        }
        points.push((DVec3::new(v[0], v[1], v[2]), n.normalize()));
        rows.push(record.iter().map(str::to_string).collect());
    }
    if points.is_empty() {
        bail!(
            "{}: no points (the file has a header but no rows)",
            path.display()
        );
    }
    Ok(PointsFile {
        headers,
        rows,
        points,
    })
}

/// Formats the result table (input columns, then the output columns).
pub fn format_results(file: &PointsFile, results: &[skyband::Illuminance]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = file.headers.clone();
    header.extend(OUTPUT_COLUMNS.iter().map(|s| s.to_string()));
    w.write_record(&header)?;
    for (row, e) in file.rows.iter().zip(results) {
        let mut rec = row.clone();
        for x in result_values(e) {
            rec.push(format!("{x}"));
        }
        w.write_record(&rec)?;
    }
    w.into_inner()
        .map_err(|e| anyhow!("cannot format output: {e}"))
}

pub fn run(scene_path: &Path, points_path: &Path, output: &Path, quiet: bool) -> Result<()> {
    let loaded = skyband_scene::load_scene(scene_path).map_err(|e| anyhow!("{e}"))?;
    if !quiet {
        for w in &loaded.warnings {
            eprintln!("warning: {w}");
        }
    }
    let file = read_points(points_path)?;
    let radiosity = progress::solve_interreflection(&loaded, quiet);
    let evaluator = loaded.evaluator(radiosity.as_ref());
    let bar = progress::bar(file.points.len() as u64, "points", quiet);
    let results = evaluator.illuminance_many(&file.points, &|n| bar.inc(n as u64));
    bar.finish_and_clear();
    let bytes = format_results(&file, &results)?;
    write_atomic(output, &bytes)?;
    if !quiet {
        eprintln!("wrote {} points to {}", results.len(), output.display());
    }
    Ok(())
}
