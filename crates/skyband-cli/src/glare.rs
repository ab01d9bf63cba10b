//! `skyband glare SCENE`: the daylight glare probability (DGP) and the
//! vertical eye illuminance of views, each from a 180° fisheye rendered
//! from the eye (docs/glare.md).
//!
//! ```text
//! skyband glare scene.toml                          # every [[view]] of the scene
//! skyband glare scene.toml --view desk -o glare.csv
//! skyband glare scene.toml --position 2,1.5,1.2 --direction 0,-1,0 --images out/
//! ```
//! Output CSV (standard output unless `-o`): view, x, y, z, dx, dy, dz,
//! dgp, class, ev_lux, sources. `--images DIR` writes each view's fisheye
//! as DIR/<view>.hdr (Radiance RGBE with its `-vta` view: evalglare reads it).

use std::io::Write;
use std::path::PathBuf;

use anyhow::{anyhow, bail, Result};
use clap::Args;
use glam::DVec3;
use skyband::analysis::glare::{
    glare_of_view, GlareClass, GlareSettings, GlareView, GlareViewError, DEFAULT_GLARE_SIZE_PX,
};
use skyband::render::{Exposure, Stage};
use skyband_image::{write_rendered, Provenance};
use skyband_scene::{sun_description, Limits};

use crate::output::{check_file, safe_name, Destination};
use crate::render::{check_pixels, command_line, spinner};

/// Columns of the output.
pub const COLUMNS: [&str; 11] = [
    "view", "x", "y", "z", "dx", "dy", "dz", "dgp", "class", "ev_lux", "sources",
];

#[derive(Args, Debug)]
pub struct GlareArgs {
    /// Scene file (TOML); its [[view]] tables are the views by default.
    pub scene: PathBuf,
    /// Only these [[view]]s (repeatable).
    #[arg(long = "view")]
    pub views: Vec<String>,
    /// An eye position x,y,z (metres) instead of the scene's views.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub position: Option<Vec<f64>>,
    /// The line of sight dx,dy,dz for --position.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub direction: Option<Vec<f64>>,
    /// The head's up direction for --position (default 0,0,1).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub up: Option<Vec<f64>>,
    /// Fisheye size, pixels per side.
    #[arg(long, default_value_t = DEFAULT_GLARE_SIZE_PX)]
    pub size: u32,
    /// Output CSV (.csv), or `-` (the default) for standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Write each view's fisheye as DIR/<view>.hdr.
    #[arg(long)]
    pub images: Option<PathBuf>,
    /// Write the glare sources of every view to this CSV (view, luminance,
    /// solid angle, direction, position index).
    #[arg(long)]
    pub sources: Option<PathBuf>,
}

/// Columns of `--sources`.
pub const SOURCE_COLUMNS: [&str; 8] = [
    "view",
    "luminance_cd_m2",
    "solid_angle_sr",
    "dx",
    "dy",
    "dz",
    "position_index",
    "dgp_term",
];

/// The views to evaluate, named.
fn views(a: &GlareArgs, loaded: &skyband_scene::LoadedScene) -> Result<Vec<(String, GlareView)>> {
    for (option, v) in [
        ("--position", &a.position),
        ("--direction", &a.direction),
        ("--up", &a.up),
    ] {
        if let Some(v) = v {
            if v.len() != 3 {
                bail!("{option} takes three numbers x,y,z, got {}", v.len());
            }
        }
    }
    let v3 = |v: &Vec<f64>| DVec3::new(v[0], v[1], v[2]);
    match (&a.position, &a.direction) {
        (Some(p), Some(d)) => {
            if !a.views.is_empty() {
                bail!("--view and --position are alternatives: give one");
            }
            // The file's up by default (+Z unless `[orientation]` says otherwise).
            let up = a.up.as_ref().map_or(loaded.frame.orientation().up, v3);
            let view = GlareView::new(v3(p), v3(d), up).map_err(|e| {
                let option = match e {
                    GlareViewError::Position => "--position",
                    GlareViewError::Direction => "--direction",
                    GlareViewError::Up => "--up",
                };
                anyhow!("{option}: {e}")
            })?;
            Ok(vec![("view".into(), view)])
        }
        (Some(_), None) | (None, Some(_)) => bail!("--position and --direction go together"),
        (None, None) => {
            if loaded.views.is_empty() {
                bail!(
                    "{}: no [[view]] tables: give --position and --direction, or add a [[view]]",
                    loaded.source.display()
                );
            }
            for name in &a.views {
                if !loaded.views.iter().any(|v| &v.name == name) {
                    let known: Vec<&str> = loaded.views.iter().map(|v| v.name.as_str()).collect();
                    bail!(
                        "--view {:?}: no such [[view]] (the scene has: {})",
                        skyband_scene::echo::shorten(name),
                        known.join(", ")
                    );
                }
            }
            Ok(loaded
                .views
                .iter()
                .filter(|v| a.views.is_empty() || a.views.contains(&v.name))
                .map(|v| (v.name.clone(), v.view))
                .collect())
        }
    }
}

pub fn run(a: &GlareArgs, limits: &Limits, quiet: bool) -> Result<()> {
    let dest = match &a.output {
        Some(p) => Destination::csv(p)?,
        None => Destination::Stdout,
    };
    check_pixels(limits, a.size, a.size, "--size")?;
    let loaded = crate::load(&a.scene, limits)?;
    crate::print_warnings(&loaded.warnings, quiet);
    let views = views(a, &loaded)?;
    let images: Vec<PathBuf> = match &a.images {
        Some(dir) => {
            if !dir.is_dir() {
                bail!("--images {}: not a folder", dir.display());
            }
            views
                .iter()
                .map(|(name, _)| dir.join(format!("{}.hdr", safe_name(name))))
                .collect()
        }
        None => Vec::new(),
    };
    let mut inputs = loaded.inputs.clone();
    inputs.push(a.scene.clone());
    if let Destination::File(p) = &dest {
        check_file(p, &inputs)?;
    }
    for p in &images {
        check_file(p, &inputs)?;
    }
    let sources_dest = a
        .sources
        .as_ref()
        .map(|p| Destination::csv(p))
        .transpose()?;
    if let Some(Destination::File(p)) = &sources_dest {
        check_file(p, &inputs)?;
    }
    let mut sw = csv::Writer::from_writer(Vec::new());
    sw.write_record(SOURCE_COLUMNS)?;
    let radiosity = crate::progress::solve_interreflection(&loaded, quiet);
    let evaluator = loaded.evaluator(radiosity.as_ref());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(COLUMNS)?;
    for (k, (name, view)) in views.iter().enumerate() {
        let bar = spinner(&format!("glare {name}: kernel evaluations"), quiet);
        let local = loaded.frame.view(view);
        let (rendered, camera, glare) = glare_of_view(
            &evaluator,
            &local,
            a.size,
            &GlareSettings::default(),
            &|stage, n| {
                if stage == Stage::Illuminance {
                    bar.inc(n as u64);
                }
            },
        )
        .map_err(|e| anyhow!("view {name:?}: {e}"))?;
        bar.finish_and_clear();
        if let Some(path) = images.get(k) {
            let file_camera = loaded.frame.camera_to_file(&camera);
            let prov = Provenance::new(
                command_line(),
                loaded.sky_description.clone(),
                sun_description(&loaded),
                Some(&file_camera),
            );
            write_rendered(path, &rendered, Exposure::Auto, None, &prov)?;
        }
        let (p, d) = (view.position, view.direction);
        let mut rec = vec![name.clone()];
        rec.extend([p.x, p.y, p.z, d.x, d.y, d.z, glare.dgp].map(|v| format!("{v}")));
        rec.push(GlareClass::of(glare.dgp).name().to_string());
        rec.push(format!("{}", glare.vertical_illuminance_lux));
        rec.push(format!("{}", glare.sources.len()));
        w.write_record(&rec)?;
        for s in &glare.sources {
            let direction = loaded.frame.direction_to_file(s.direction);
            let mut rec = vec![name.clone()];
            rec.extend(
                [
                    s.luminance_cd_m2,
                    s.solid_angle_sr,
                    direction.x,
                    direction.y,
                    direction.z,
                    s.position_index,
                    s.dgp_term(),
                ]
                .map(|v| format!("{v}")),
            );
            sw.write_record(&rec)?;
        }
    }
    if let Some(dest) = &sources_dest {
        let bytes = sw
            .into_inner()
            .map_err(|e| anyhow!("cannot format output: {e}"))?;
        match dest {
            Destination::File(p) => skyband_image::write_atomic(p, &bytes)?,
            Destination::Stdout => std::io::stdout().write_all(&bytes)?,
        }
    }
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow!("cannot format output: {e}"))?;
    match &dest {
        Destination::File(p) => {
            skyband_image::write_atomic(p, &bytes)?;
            if !quiet {
                eprintln!("wrote {} ({} views)", p.display(), views.len());
            }
        }
        Destination::Stdout => std::io::stdout().write_all(&bytes)?,
    }
    Ok(())
}
