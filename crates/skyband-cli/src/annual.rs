//! `skyband annual`: climate-based annual daylight at points or on the
//! scene's grids, from an EPW weather file (docs/annual.md).
//!
//! ```text
//! skyband annual SCENE.toml --weather W.epw [--points PTS.csv] -o OUT.csv [--hourly OUT.npy]
//! ```
//! OUT.csv: the points (input columns, or grid, x..nz) and per point
//! `da_300`, `cda_300`, `udi_below_100`, `udi_100_3000`, `udi_above_3000`
//! (percent of occupied hours), `ase_hours` (occupied hours of direct sun
//! alone above 1000 lx), `sun_hours`, `mean_lux`. OUT.json beside it: sDA,
//! ASE, mean UDI, EN 17037 daylight provision, the hours, the weather file
//! and the site. OUT.npy: float32 (points, 8760), total illuminance in lux.
//! On the scene's grids, top-view maps beside the CSV (unless `--no-maps`):
//! `OUT.<grid>.da_300.png`, `OUT.<grid>.ase_hours.png` and
//! `OUT.<grid>.udi_100_3000.png`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, Context, Result};
use clap::Args;
use glam::DVec3;
use serde_json::json;
use skyband::analysis::annual::{
    annual_sunlight_exposure, continuous_daylight_autonomy, daylight_autonomy, daylight_hours,
    daylight_provision, direct_sun_hours, mean_illuminance, spatial_daylight_autonomy,
    sunlit_hours, useful_daylight_illuminance, Hourly, OccupiedHours, ASE_HOURS_LIMIT,
    ASE_THRESHOLD_LUX, DA_THRESHOLD_LUX, SDA_TIME_FRACTION_PERCENT, UDI_LOWER_LUX, UDI_UPPER_LUX,
};
use skyband::annual::Coefficients;
use skyband::sun::position::{Site, SpaOptions};
use skyband_scene::{Limits, LoadedScene};
use skyband_weather::Weather;

use crate::output::{
    check_file, require_extension, safe_name, sibling, write_png_rgb8, Destination,
};
use crate::{npy, points, progress};
use skyband::analysis::map::grid_map;
use skyband::analysis::palette::Palette;
use skyband_image::write_atomic;

/// Columns the command writes per point, after the point's own.
pub const METRIC_COLUMNS: [&str; 8] = [
    "da_300",
    "cda_300",
    "udi_below_100",
    "udi_100_3000",
    "udi_above_3000",
    "ase_hours",
    "sun_hours",
    "mean_lux",
];

#[derive(Args, Debug)]
pub struct AnnualArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Weather file (EnergyPlus EPW, 8760 hourly rows).
    #[arg(long)]
    pub weather: PathBuf,
    /// Points file (CSV with x,y,z,nx,ny,nz); default: the scene's [[grid]]s.
    #[arg(long)]
    pub points: Option<PathBuf>,
    /// Output CSV file (.csv; the summary goes beside it as .json).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Hourly total illuminance, float32 (points, 8760), NumPy .npy.
    #[arg(long)]
    pub hourly: Option<PathBuf>,
    /// Do not write the maps of the grids (OUT.<grid>.<metric>.png).
    #[arg(long)]
    pub no_maps: bool,
}

/// A map drawn per grid: the metric's column, its legend title and band
/// edges.
struct MapKind {
    column: &'static str,
    title: &'static str,
    bands: &'static [f64],
}

/// The maps of a grid. DA300's 50 % edge is the sDA criterion (a point
/// counts towards sDA300/50% at or above it), ASE's 250 h edge the ASE
/// limit (a point counts towards ASE1000/250h above it), UDI in fifths.
static MAPS: [MapKind; 3] = [
    MapKind {
        column: "da_300",
        title: "DA300 (%)",
        bands: &[10.0, 25.0, 50.0, 75.0, 90.0],
    },
    MapKind {
        column: "ase_hours",
        title: "ASE (H)",
        bands: &[50.0, 100.0, 250.0, 500.0, 1000.0],
    },
    MapKind {
        column: "udi_100_3000",
        title: "UDI (%)",
        bands: &[20.0, 40.0, 60.0, 80.0],
    },
];

/// The points of a run: their labels (leading CSV columns) and geometry.
struct Sensors {
    headers: Vec<String>,
    rows: Vec<Vec<String>>,
    points: Vec<(DVec3, DVec3)>,
    /// Per grid (none for a points file): its name and its points' range.
    grids: Vec<(String, std::ops::Range<usize>)>,
}

pub fn run(args: &AnnualArgs, limits: &Limits, quiet: bool) -> Result<()> {
    let started = Instant::now();
    let dest = match Destination::csv(&args.output)? {
        Destination::File(p) => p,
        Destination::Stdout => {
            return Err(anyhow!(
                "-o -: annual results are written to a file (OUT.csv and OUT.json)"
            ))
        }
    };
    let json_path = dest.with_extension("json");
    if let Some(h) = &args.hourly {
        require_extension(h, &["npy"], "a NumPy file name (OUT.npy)")?;
    }
    let loaded = crate::load(&args.scene, limits)?;
    crate::print_warnings(&loaded.warnings, quiet);
    let weather = Weather::read(&args.weather).map_err(|e| anyhow!("{e}"))?;
    let sensors = sensors(&loaded, args.points.as_deref(), limits)?;
    let mut inputs = loaded.inputs.clone();
    inputs.extend([args.scene.clone(), args.weather.clone()]);
    inputs.extend(args.points.clone());
    let maps = if args.no_maps {
        Vec::new()
    } else {
        map_files(&dest, &sensors)?
    };
    for out in [Some(&dest), Some(&json_path), args.hourly.as_ref()]
        .into_iter()
        .flatten()
        .chain(maps.iter().map(|(p, _, _)| p))
    {
        check_file(out, &inputs)?;
    }
    let site = site_of(&loaded, &weather);
    let options = loaded
        .site
        .as_ref()
        .map_or_else(SpaOptions::default, |s| s.options);
    let year = skyband_scene::annual::annual_daylight(&weather, &site, &options)?;

    let local = loaded.frame.points(&sensors.points);
    let bar = progress::bar(
        local.len() as u64,
        "annual coefficients: kernel runs",
        quiet,
    );
    let coefficients =
        Coefficients::compute(&loaded.scene, &local, &loaded.settings, &|_, total| {
            bar.set_length(total as u64);
            bar.inc(1);
        });
    bar.finish_and_clear();
    let bar = progress::bar(year.hours.len() as u64, "hours", quiet);
    let mut hourly = coefficients.hourly(&loaded.scene, &year.hours, &|k| bar.inc(k as u64));
    bar.finish_and_clear();
    let nh = hourly.hours;
    for (h, valid) in year.valid.iter().enumerate() {
        if !valid {
            for p in 0..local.len() {
                hourly.total_lux[p * nh + h] = f32::NAN;
                hourly.direct_sun_lux[p * nh + h] = f32::NAN;
            }
        }
    }
    let (start, end) = loaded.annual.occupied_hours;
    let occupied = OccupiedHours::window(start, end).map_err(|e| anyhow!("{e}"))?;
    let metrics = Metrics::of(
        &occupied,
        &hourly.total_lux,
        &hourly.direct_sun_lux,
        local.len(),
        nh,
        &year.diffuse_horizontal_lux,
    )?;
    write_atomic(&dest, &csv(&sensors, &metrics)?)?;
    let summary = json!({
        "sda_300_50_percent": metrics.sda,
        "ase_1000_250_percent": metrics.ase,
        "udi_100_3000_mean_percent": metrics.udi_mean,
        "occupied_hours": metrics.occupied_hours,
        "occupied_window": [start, end],
        "points": local.len(),
        "hours": nh,
        "en17037": metrics.en17037,
        "weather": args.weather.display().to_string(),
        "site": {
            "latitude": site.latitude_deg,
            "longitude": site.longitude_deg,
            "elevation": site.elevation_m,
            "from": if loaded.site.is_some() { "scene [site]" } else { "weather file header" },
        },
        "sky": "Perez all-weather sky and direct sun of each hour (docs/annual.md)",
        "interreflection": loaded.settings.interreflection,
    });
    write_atomic(
        &json_path,
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    if let Some(h) = &args.hourly {
        write_atomic(h, &npy::f32_matrix(local.len(), nh, &hourly.total_lux))?;
    }
    for (path, kind, range) in &maps {
        let column = METRIC_COLUMNS.iter().position(|c| *c == kind.column);
        let column = column.expect("a map of a written column");
        let values: Vec<f64> = metrics.per_point[range.clone()]
            .iter()
            .map(|m| m[column])
            .collect();
        let palette = Palette::new(kind.bands.to_vec()).map_err(|e| anyhow!("{e}"))?;
        // Drawn in plan (east, north), whatever the file's frame.
        let plan: Vec<_> = sensors.points[range.clone()]
            .iter()
            .map(|&(p, n)| (loaded.frame.turned(p), loaded.frame.direction(n)))
            .collect();
        let img = grid_map(&plan, &values, &palette, kind.title);
        write_png_rgb8(path, img.width, img.height, &img.pixels)?;
    }
    if !quiet {
        eprintln!(
            "wrote {} and {} ({} points × {} hours, sDA300/50% {:.1} %, ASE1000/250h {:.1} %, {:.1} s)",
            dest.display(),
            json_path.display(),
            local.len(),
            nh,
            metrics.sda,
            metrics.ase,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// The maps of every grid beside `dest` (`OUT.<grid>.<column>.png`),
/// refusing two grids whose names give one file.
fn map_files(
    dest: &Path,
    sensors: &Sensors,
) -> Result<Vec<(PathBuf, &'static MapKind, std::ops::Range<usize>)>> {
    let mut out: Vec<(PathBuf, &'static MapKind, std::ops::Range<usize>)> = Vec::new();
    for (name, range) in &sensors.grids {
        for kind in &MAPS {
            let path = sibling(dest, &format!(".{}.{}.png", safe_name(name), kind.column));
            if out.iter().any(|(p, _, _)| p == &path) {
                return Err(anyhow!(
                    "two grids would both be drawn to {} (names are made file-safe with `_`); rename one, or give --no-maps",
                    path.display()
                ));
            }
            out.push((path, kind, range.clone()));
        }
    }
    Ok(out)
}

/// The site: the scene's `[site]`, else the weather file's location.
fn site_of(loaded: &LoadedScene, weather: &Weather) -> Site {
    match &loaded.site {
        Some(s) => s.site,
        None => {
            let l = weather.location();
            Site {
                latitude_deg: l.latitude_deg,
                longitude_deg: l.longitude_deg,
                elevation_m: l.elevation_m,
            }
        }
    }
}

/// The points of `--points`, or of every grid of the scene.
fn sensors(loaded: &LoadedScene, points_file: Option<&Path>, limits: &Limits) -> Result<Sensors> {
    if let Some(path) = points_file {
        let f = points::read_points(path, limits)?;
        return Ok(Sensors {
            headers: f.headers,
            rows: f.rows,
            points: f.points,
            grids: Vec::new(),
        });
    }
    if loaded.grids.is_empty() {
        return Err(anyhow!(
            "{}: no [[grid]] tables and no --points file: nothing to compute",
            loaded.source.display()
        ));
    }
    let mut s = Sensors {
        headers: ["grid", "x", "y", "z", "nx", "ny", "nz"]
            .map(String::from)
            .to_vec(),
        rows: Vec::new(),
        points: Vec::new(),
        grids: Vec::new(),
    };
    for g in &loaded.grids {
        let start = s.points.len();
        for (p, n) in g.points() {
            let mut row = vec![g.name.clone()];
            row.extend(
                [p.x, p.y, p.z, n.x, n.y, n.z]
                    .iter()
                    .map(|v| format!("{v}")),
            );
            s.rows.push(row);
            s.points.push((p, n));
        }
        s.grids.push((g.name.clone(), start..s.points.len()));
    }
    Ok(s)
}

/// The metrics of a run.
struct Metrics {
    per_point: Vec<[f64; 8]>,
    sda: f64,
    ase: f64,
    udi_mean: f64,
    occupied_hours: usize,
    en17037: serde_json::Value,
}

impl Metrics {
    fn of(
        occ: &OccupiedHours,
        total: &[f32],
        direct: &[f32],
        points: usize,
        hours: usize,
        diffuse: &[f64],
    ) -> Result<Metrics> {
        let e = Hourly::new(total, points, hours).map_err(|e| anyhow!("{e}"))?;
        let d = Hourly::new(direct, points, hours).map_err(|e| anyhow!("{e}"))?;
        let err = |e: skyband::analysis::annual::AnnualError| anyhow!("{e}");
        let da = daylight_autonomy(&e, occ, DA_THRESHOLD_LUX).map_err(err)?;
        let cda = continuous_daylight_autonomy(&e, occ, DA_THRESHOLD_LUX).map_err(err)?;
        let udi =
            useful_daylight_illuminance(&e, occ, UDI_LOWER_LUX, UDI_UPPER_LUX).map_err(err)?;
        let sunlit = sunlit_hours(&d, occ, ASE_THRESHOLD_LUX).map_err(err)?;
        let sun = direct_sun_hours(&d, occ).map_err(err)?;
        let mean = mean_illuminance(&e, occ).map_err(err)?;
        let per_point = (0..points)
            .map(|p| {
                [
                    da[p],
                    cda[p],
                    udi[p].below,
                    udi[p].useful,
                    udi[p].above,
                    sunlit[p] as f64,
                    sun[p] as f64,
                    mean[p],
                ]
            })
            .collect();
        let valid_udi: Vec<f64> = udi
            .iter()
            .map(|u| u.useful)
            .filter(|v| !v.is_nan())
            .collect();
        let udi_mean = valid_udi.iter().sum::<f64>() / valid_udi.len().max(1) as f64;
        let mask = daylight_hours(diffuse, skyband::analysis::annual::en17037::DAYLIGHT_HOURS);
        let provision = daylight_provision(&e, &mask).map_err(err)?;
        let en17037 = json!({
            "level": provision.level.map(|l| l.name()),
            "daylight_hours": provision.hours,
            "levels": provision.levels.iter().map(|l| json!({
                "level": l.level.name(),
                "target_hours_percent": l.target_hours_percent,
                "minimum_hours_percent": l.minimum_hours_percent,
                "met": l.met,
            })).collect::<Vec<_>>(),
        });
        Ok(Metrics {
            per_point,
            sda: spatial_daylight_autonomy(&da, SDA_TIME_FRACTION_PERCENT).map_err(err)?,
            ase: annual_sunlight_exposure(&sunlit, ASE_HOURS_LIMIT),
            udi_mean,
            occupied_hours: occ.count(),
            en17037,
        })
    }
}

/// The result table: the points' columns, then [`METRIC_COLUMNS`].
fn csv(s: &Sensors, m: &Metrics) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = s.headers.clone();
    header.extend(METRIC_COLUMNS.iter().map(|c| c.to_string()));
    w.write_record(&header)?;
    for (row, values) in s.rows.iter().zip(&m.per_point) {
        let mut rec = row.clone();
        rec.extend(values.iter().map(|v| format!("{v}")));
        w.write_record(&rec)?;
    }
    w.into_inner().context("cannot format the output")
}
