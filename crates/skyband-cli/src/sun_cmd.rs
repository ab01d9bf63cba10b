//! `skyband sun`: the sun's altitude and azimuth for a site and time, by
//! NREL's SPA (see `skyband::sun::position`).
//!
//! ```text
//! skyband sun scene.toml                      # the scene's [site]
//! skyband sun --latitude 39.742476 --longitude -105.1786 --elevation 1830.14 \
//!     --time 2003-10-17T12:30:30-07:00 --pressure 820 --temperature 11 --delta-t 67
//! skyband sun --latitude 51.5 --longitude -0.12 --time 2024-06-21T13:00:00 --timezone Europe/London
//! ```
//!
//! Output, one `key: value` per line:
//!
//! ```text
//! site: 39.742476° N, 105.178600° W, elevation 1830.14 m
//! time: 2003-10-17T12:30:30-07:00[-07:00] (2003-10-17 19:30:30 UTC)
//! altitude: 39.888378°
//! azimuth: 194.340241° (clockwise from north)
//! zenith: 50.111622°
//! ```
//!
//! The altitude is apparent (with refraction for the given or standard
//! atmosphere); ΔT is the given one or the Espenak–Meeus estimate.
//!
//! ```toml
//! [site]
//! latitude = 39.742476
//! longitude = -105.1786
//! date_time = 2003-10-17T12:30:30-07:00
//! ```

use std::path::PathBuf;

use anyhow::{anyhow, bail, Result};
use clap::Args;
use skyband::sun::position::{Site, SpaOptions};
use skyband_scene::site::{atmosphere, site_sun, to_utc, CivilDateTime, SiteSpec, SiteTime};

#[derive(Args, Debug)]
pub struct SunArgs {
    /// Scene file (TOML) whose [site] gives place and time; or use the options.
    pub scene: Option<PathBuf>,
    /// Latitude, degrees north positive.
    #[arg(long, allow_hyphen_values = true)]
    pub latitude: Option<f64>,
    /// Longitude, degrees east positive.
    #[arg(long, allow_hyphen_values = true)]
    pub longitude: Option<f64>,
    /// Elevation above sea level, metres.
    #[arg(long, allow_hyphen_values = true)]
    pub elevation: Option<f64>,
    /// Local date-time, RFC 3339: 2024-06-21T14:00:00+02:00, or without the
    /// offset together with --timezone or --utc-offset.
    #[arg(long)]
    pub time: Option<String>,
    /// IANA time zone of a local --time (e.g. Europe/Paris).
    #[arg(long)]
    pub timezone: Option<String>,
    /// Fixed UTC offset of a local --time, hours.
    #[arg(long, allow_hyphen_values = true)]
    pub utc_offset: Option<f64>,
    /// Air pressure for refraction, hPa (default 1013.25).
    #[arg(long)]
    pub pressure: Option<f64>,
    /// Air temperature for refraction, °C (default 15).
    #[arg(long, allow_hyphen_values = true)]
    pub temperature: Option<f64>,
    /// ΔT = TT − UT1, seconds (default: Espenak–Meeus estimate).
    #[arg(long, allow_hyphen_values = true)]
    pub delta_t: Option<f64>,
}

fn from_options(a: &SunArgs) -> Result<SiteSpec> {
    let (Some(lat), Some(lon), Some(time)) = (a.latitude, a.longitude, a.time.as_deref()) else {
        bail!("give a scene file with [site] date_time, or --latitude, --longitude and --time");
    };
    if !(-90.0..=90.0).contains(&lat) {
        bail!("--latitude {lat} is outside [-90, 90]");
    }
    if !(-180.0..=180.0).contains(&lon) {
        bail!("--longitude {lon} is outside [-180, 180]");
    }
    let civil = CivilDateTime::parse(time).map_err(|e| anyhow!("--time: {e}"))?;
    let (utc, local) =
        to_utc(&civil, a.timezone.as_deref(), a.utc_offset).map_err(|e| anyhow!("--time: {e}"))?;
    if let Some(p) = a.pressure {
        if !(p > 0.0 && p <= 2000.0) {
            bail!("--pressure {p} is outside (0, 2000] hPa");
        }
    }
    site_sun(
        Site {
            latitude_deg: lat,
            longitude_deg: lon,
            elevation_m: a.elevation.unwrap_or(0.0),
        },
        Some(SiteTime { local, utc }),
        SpaOptions {
            delta_t_s: a.delta_t,
            atmosphere: Some(atmosphere(a.pressure, a.temperature)),
        },
    )
    .map_err(|e| anyhow!("{e}"))
}

pub fn run(args: &SunArgs, quiet: bool) -> Result<()> {
    let spec = match &args.scene {
        Some(path) => {
            let given = [
                args.latitude.is_some(),
                args.longitude.is_some(),
                args.time.is_some(),
                args.timezone.is_some(),
                args.utc_offset.is_some(),
                args.elevation.is_some(),
            ];
            if given.iter().any(|g| *g) {
                bail!("give either a scene file or --latitude/--longitude/--time, not both");
            }
            let loaded = skyband_scene::load_scene(path).map_err(|e| anyhow!("{e}"))?;
            if !quiet {
                for w in &loaded.warnings {
                    eprintln!("warning: {w}");
                }
            }
            match loaded.site {
                Some(s) if s.time.is_some() => s,
                Some(_) => bail!("{}: [site] has no date_time", path.display()),
                None => bail!(
                    "{}: no [site] table (latitude, longitude, date_time)",
                    path.display()
                ),
            }
        }
        None => from_options(args)?,
    };
    let angles = spec.sun.expect("a site with a time has a sun");
    let s = spec.site;
    println!(
        "site: {:.6}° {}, {:.6}° {}, elevation {} m",
        s.latitude_deg.abs(),
        if s.latitude_deg >= 0.0 { "N" } else { "S" },
        s.longitude_deg.abs(),
        if s.longitude_deg >= 0.0 { "E" } else { "W" },
        s.elevation_m
    );
    if let Some(t) = &spec.time {
        println!("time: {} ({})", t.local, t.utc);
    }
    println!("altitude: {:.6}°", angles.altitude_deg());
    println!("azimuth: {:.6}° (clockwise from north)", angles.azimuth_deg);
    println!("zenith: {:.6}°", angles.zenith_deg);
    println!("delta_t: {:.3} s", angles.delta_t_s);
    Ok(())
}
