//! `skyband grid`: daylight on the sensor grids a scene defines.
//!
//! Writes `OUT.csv` (a `grid` column, then the columns of `skyband points`),
//! `OUT.json` beside it (per grid: mean, median, min, max, uniformity and the
//! share of points at or above chosen daylight factors) and, per grid, a
//! top-view colour map `OUT.<grid>.png` with its legend. With `-o -` the CSV
//! goes to standard output and the summary and maps are not written.
//!
//! ```toml
//! [[grid]]
//! name = "work-plane"
//! origin = [0.0, 0.0]
//! size = [4.0, 4.0]
//! height = 0.85
//! spacing = 0.5
//! margin = 0.5
//! ```

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Result};
use serde_json::json;
use skyband::analysis::map::{grid_map, DF_TITLE};
use skyband::analysis::{GridSummary, Palette};

use crate::output::{check_file, safe_name, sibling, write_png_rgb8, Destination};
use crate::points::{result_values, OUTPUT_COLUMNS};
use crate::progress;

pub struct GridArgs<'a> {
    pub scene: &'a Path,
    pub output: &'a Path,
    pub names: &'a [String],
    pub shares: &'a [f64],
    pub bands: &'a [f64],
    pub maps: bool,
    pub limits: &'a skyband_scene::Limits,
    pub quiet: bool,
}

pub fn run(a: GridArgs) -> Result<()> {
    let palette = Palette::new(a.bands.to_vec()).map_err(|e| anyhow!("--bands: {e}"))?;
    if a.shares.iter().any(|t| !t.is_finite()) {
        bail!("--thresholds must be finite numbers");
    }
    let dest = Destination::csv(a.output)?;
    dest.check(&[a.scene.to_path_buf()])?;
    let loaded = crate::load(a.scene, a.limits)?;
    crate::print_warnings(&loaded.warnings, a.quiet);
    if loaded.grids.is_empty() {
        bail!("{}: the scene defines no [[grid]]", a.scene.display());
    }
    for n in a.names {
        if !loaded.grids.iter().any(|g| &g.name == n) {
            let known: Vec<&str> = loaded.grids.iter().map(|g| g.name.as_str()).collect();
            bail!(
                "{}: no grid named \"{n}\" (the scene has: {})",
                a.scene.display(),
                known.join(", ")
            );
        }
    }
    let grids: Vec<_> = loaded
        .grids
        .iter()
        .filter(|g| a.names.is_empty() || a.names.contains(&g.name))
        .collect();
    let files = side_files(&dest, &grids, a.maps, a.quiet)?;
    dest.check(&loaded.inputs)?;
    for f in files.json.iter().chain(&files.maps) {
        check_file(f, &loaded.inputs)?;
    }
    let radiosity = progress::solve_interreflection(&loaded, a.quiet);
    let evaluator = loaded.evaluator(radiosity.as_ref());
    let total: usize = grids.iter().map(|g| g.points().len()).sum();
    let bar = progress::bar(total as u64, "grid points", a.quiet);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["grid".to_string()];
    header.extend(
        ["x", "y", "z", "nx", "ny", "nz"]
            .iter()
            .map(|s| s.to_string()),
    );
    header.extend(OUTPUT_COLUMNS.iter().map(|s| s.to_string()));
    w.write_record(&header)?;
    let mut summaries = Vec::new();
    let mut maps = Vec::new();
    for g in &grids {
        let points = g.points();
        let local = loaded.frame.points(&points);
        let results = evaluator.illuminance_many(&local, &|n| bar.inc(n as u64));
        for (k, ((p, n), e)) in points.iter().zip(&results).enumerate() {
            let mut rec = vec![g.name.clone()];
            rec.extend(
                [p.x, p.y, p.z, n.x, n.y, n.z]
                    .iter()
                    .map(|v| format!("{v}")),
            );
            let what = || format!("grid \"{}\", point {} at {p}", g.name, k + 1);
            rec.extend(result_values(e, what)?.iter().map(|v| format!("{v}")));
            w.write_record(&rec)?;
        }
        let df: Vec<f64> = results.iter().map(|e| e.daylight_factor).collect();
        let s = GridSummary::of(&df, a.shares)
            .ok_or_else(|| anyhow!("grid \"{}\" gave no finite values", g.name))?;
        let shares: serde_json::Map<String, serde_json::Value> = s
            .shares
            .iter()
            .map(|(t, f)| (format!("{t}"), json!(f)))
            .collect();
        summaries.push(json!({
            "name": g.name,
            "points": s.count,
            "daylight_factor_percent": {
                "mean": s.mean, "median": s.median, "min": s.min, "max": s.max,
                "uniformity_min_over_mean": s.uniformity,
                "share_at_or_above": shares,
            },
        }));
        if let Some(path) = files.maps.get(maps.len()) {
            // Drawn in plan (east, north), whatever the file's frame.
            let plan: Vec<_> = points
                .iter()
                .map(|&(p, n)| (loaded.frame.turned(p), loaded.frame.direction(n)))
                .collect();
            maps.push((path.clone(), grid_map(&plan, &df, &palette, DF_TITLE)));
        }
    }
    bar.finish_and_clear();
    let summary = json!({
        "scene": a.scene.display().to_string(),
        "sky": loaded.sky_description,
        "unobstructed_horizontal_sky_illuminance_lux": loaded.daylight.sky_horizontal_illuminance_lux(),
        "interreflection": loaded.settings.interreflection,
        "grids": summaries,
    });
    let csv_bytes = w
        .into_inner()
        .map_err(|e| anyhow!("cannot format output: {e}"))?;
    dest.write(&csv_bytes)?;
    if let Some(json_path) = &files.json {
        skyband_image::write_atomic(
            json_path,
            serde_json::to_string_pretty(&summary)?.as_bytes(),
        )?;
    }
    for (path, img) in &maps {
        write_png_rgb8(path, img.width, img.height, &img.pixels)?;
    }
    if !a.quiet {
        match &files.json {
            Some(j) => eprintln!(
                "wrote {total} points to {} and the summary to {}",
                dest.describe(),
                j.display()
            ),
            None => eprintln!("wrote {total} points to {}", dest.describe()),
        }
        for (path, _) in &maps {
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// The files written beside the CSV: the summary and one map per grid.
struct SideFiles {
    json: Option<PathBuf>,
    maps: Vec<PathBuf>,
}

/// The summary `OUT.json` and maps `OUT.<grid>.png` of `-o OUT.csv` (none
/// for `-o -`), refusing two grids whose names give one map file.
fn side_files(
    dest: &Destination,
    grids: &[&skyband::analysis::Grid],
    maps: bool,
    quiet: bool,
) -> Result<SideFiles> {
    let Destination::File(output) = dest else {
        if !quiet {
            eprintln!("note: -o -: the CSV goes to standard output; the JSON summary and colour maps are not written (give -o OUT.csv for them)");
        }
        return Ok(SideFiles {
            json: None,
            maps: Vec::new(),
        });
    };
    let mut files = SideFiles {
        json: Some(sibling(output, ".json")),
        maps: Vec::new(),
    };
    if maps {
        for (i, g) in grids.iter().enumerate() {
            let path = sibling(output, &format!(".{}.png", safe_name(&g.name)));
            if let Some(j) = files.maps.iter().position(|p| p == &path) {
                bail!(
                    "grids \"{}\" and \"{}\" would both be drawn to {} (names are made file-safe with `_`); rename one, or give --no-maps",
                    skyband_scene::echo::shorten(&grids[j].name),
                    skyband_scene::echo::shorten(&grids[i].name),
                    path.display()
                );
            }
            files.maps.push(path);
        }
    }
    Ok(files)
}
