//! From the TOML text to a [`LoadedScene`]: parse, deserialise, check every
//! value against its range, read OBJ files, and build the engine scene.

mod sizes;

use std::collections::{BTreeMap, HashMap};
use std::ops::Range;
use std::path::{Path, PathBuf};

use glam::DVec3;
use serde::Deserialize;
use skyband::analysis::{Grid, GridLayout};
use skyband::bands::BandSettings;
use skyband::geometry::{Aabb, Material, MaterialId, MaterialKind, Triangle};
use skyband::scene::DEFAULT_GROUND_REFLECTANCE;
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::{Sun, SunPosition};
use skyband::{Scene, SceneError, Settings};
use toml::de::{DeTable, Deserializer};
use toml::Spanned;

use crate::error::SceneFileError;
use crate::limits::LoadGuard;
use crate::locate::{key_path_at, key_segment, line_col, line_of};
use crate::obj::{read_obj, ObjData};
use crate::schema::{
    BoxTable, CameraTable, GridTable, MaterialTable, MeshTable, PolygonTable, SceneFile,
    SettingsTable, SkyModelKeys, SkyTable, SunTable, Vec3,
};
use crate::schema::{NumberOrWord, RenderTable, SiteTable};
use crate::site::{atmosphere, site_sun, to_utc, CivilDateTime, SiteSpec, SiteTime};
use crate::LoadOptions;
use crate::RenderSpec;
use crate::{CameraSpec, LoadedScene, Projection};
use skyband::render::Exposure;
use skyband::sun::position::{clear_sky_direct_normal_illuminance_lux, Site, SpaOptions};

/// `[sun] direct_normal_illuminance = "clear-sky"`: gensky's clear-sky sun
/// (see `skyband::sun::position::clear_sky_direct_normal_illuminance_lux`).
const CLEAR_SKY_SUN: &str = "clear-sky";
/// Anti-aliasing samples per axis (`[render] samples`).
const RENDER_SAMPLES: std::ops::RangeInclusive<i64> = 1..=16;

pub(crate) const SKY_MODELS: &str = "uniform, cie-overcast, cie-clear, cie-general, blend";
const MATERIAL_KINDS: &str = "opaque, glass, opening";
const PROJECTIONS: &str = "perspective, fisheye";

/// CIE general sky types: ISO 15469:2004 / CIE S 011 types 1–15, and 16 for
/// the CIE traditional overcast sky (Moon & Spencer 1942).
const SKY_TYPES: std::ops::RangeInclusive<i64> = 1..=16;
/// Limits of the expert band settings (far beyond any useful value; they keep
/// a typo from asking for days of computation).
const BANDS: std::ops::RangeInclusive<i64> = 1..=65_536;
/// Default spacing of a rectangle grid, metres.
const DEFAULT_GRID_SPACING_M: f64 = 0.5;
/// Default margin of a rectangle grid from its edges (walls), metres (the
/// 0.5 m band EN 17037 leaves out of the reference plane).
const DEFAULT_GRID_MARGIN_M: f64 = 0.5;
const REFINEMENT_DEPTH: std::ops::RangeInclusive<i64> = 0..=20;
/// Image sizes, pixels.
const IMAGE_SIZE: std::ops::RangeInclusive<i64> = 1..=65_535;
const DEFAULT_WIDTH: u32 = 640;
const DEFAULT_HEIGHT: u32 = 400;
const DEFAULT_PERSPECTIVE_FOV_DEG: f64 = 50.0;
const DEFAULT_FISHEYE_FOV_DEG: f64 = 180.0;
/// Relative tolerance of the planarity and convexity checks of `[[polygon]]`.
const POLYGON_TOLERANCE: f64 = 1e-6;

pub(crate) fn parse(
    text: &str,
    file: &Path,
    base_dir: &Path,
    options: &LoadOptions,
) -> Result<LoadedScene, SceneFileError> {
    // A byte-order mark is on line 1 and shifts no line number.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let root = DeTable::parse(text).map_err(|e| syntax_error(text, file, &e))?;
    if root.get_ref().is_empty() {
        return Err(SceneFileError::Empty {
            path: file.to_path_buf(),
        });
    }
    let scene_file = SceneFile::deserialize(Deserializer::from(root.clone())).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        SceneFileError::Invalid {
            file: file.to_path_buf(),
            line: line_of(text, offset),
            key: key_path_at(root.get_ref(), offset).unwrap_or_else(|| "(top level)".to_owned()),
            message: schema_message(e.message()),
        }
    })?;
    let mut ctx = Ctx {
        text,
        file,
        base_dir,
        warnings: Vec::new(),
        guard: LoadGuard::new(options.limits),
        options: *options,
    };
    ctx.scene(&scene_file)
}

fn syntax_error(text: &str, file: &Path, e: &toml::de::Error) -> SceneFileError {
    let offset = e.span().map_or(0, |s| s.start);
    let (line, column) = line_col(text, offset);
    // Parse again with recovery to name the key where the parser stopped.
    let (partial, _) = DeTable::parse_recoverable(text);
    SceneFileError::Syntax {
        file: file.to_path_buf(),
        line,
        column,
        key: key_path_at(partial.get_ref(), offset),
        message: e.message().to_owned(),
    }
}

/// serde says "field"; a scene file has keys.
fn schema_message(message: &str) -> String {
    if let Some(rest) = message.strip_prefix("unknown field") {
        format!("unknown key{rest}")
    } else if let Some(rest) = message.strip_prefix("missing field") {
        format!("missing key{rest}")
    } else {
        message.to_owned()
    }
}

/// Where a run of the builder's triangles came from.
struct Origin {
    key: String,
    line: usize,
    /// Label for the degenerate-triangle warning.
    label: String,
    triangles: Range<usize>,
    degenerate: usize,
}

struct Ctx<'a> {
    text: &'a str,
    file: &'a Path,
    base_dir: &'a Path,
    warnings: Vec<String>,
    /// Files read and sizes asked for, against the limits (`crate::limits`).
    guard: LoadGuard,
    options: LoadOptions,
}

type Result<T, E = SceneFileError> = std::result::Result<T, E>;

impl Ctx<'_> {
    fn line(&self, span: &Range<usize>) -> usize {
        line_of(self.text, span.start)
    }

    fn invalid(
        &self,
        span: &Range<usize>,
        key: &str,
        message: impl Into<String>,
    ) -> SceneFileError {
        SceneFileError::Invalid {
            file: self.file.to_path_buf(),
            line: self.line(span),
            key: key.to_owned(),
            message: message.into(),
        }
    }

    fn warn(&mut self, span: &Range<usize>, key: &str, message: impl std::fmt::Display) {
        let w = format!(
            "{}:{}: {key}: {message}",
            self.file.display(),
            self.line(span)
        );
        self.warnings.push(w);
    }

    /// A number that must be finite and pass `ok`; `expected` says the range.
    fn number(
        &self,
        value: &Spanned<f64>,
        key: &str,
        ok: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<f64> {
        let v = *value.get_ref();
        if v.is_finite() && ok(v) {
            Ok(v)
        } else if v.is_finite() {
            Err(self.invalid(
                &value.span(),
                key,
                format!("{v} is out of range (expected {expected})"),
            ))
        } else {
            Err(self.invalid(
                &value.span(),
                key,
                format!("{v} is not a finite number (expected {expected})"),
            ))
        }
    }

    fn integer(
        &self,
        value: &Spanned<i64>,
        key: &str,
        range: std::ops::RangeInclusive<i64>,
    ) -> Result<i64> {
        let v = *value.get_ref();
        if range.contains(&v) {
            Ok(v)
        } else {
            Err(self.invalid(
                &value.span(),
                key,
                format!(
                    "{v} is out of range (expected {}..={})",
                    range.start(),
                    range.end()
                ),
            ))
        }
    }

    fn point(&self, value: &Spanned<Vec3>, key: &str) -> Result<DVec3> {
        let p = DVec3::from_array(*value.get_ref());
        if p.is_finite() {
            Ok(p)
        } else {
            Err(self.invalid(
                &value.span(),
                key,
                format!("non-finite coordinate in {:?}", value.get_ref()),
            ))
        }
    }

    fn scene(&mut self, f: &SceneFile) -> Result<LoadedScene> {
        let Some(sky_table) = &f.sky else {
            return Err(SceneFileError::Invalid {
                file: self.file.to_path_buf(),
                line: 1,
                key: "sky".to_owned(),
                message: "missing [sky] table (every scene needs a sky, e.g. [sky] model = \"cie-overcast\")"
                    .to_owned(),
            });
        };
        let site = f.site.as_ref().map(|s| self.site(s)).transpose()?;
        let sun = self.sun(f.sun.as_ref(), site.as_ref())?;
        let (sky, sky_description) = self.sky(sky_table, sun.map(|(pos, _)| pos))?;
        let ground_reflectance = match f
            .ground
            .as_ref()
            .and_then(|g| g.get_ref().reflectance.as_ref())
        {
            Some(r) => self.number(
                r,
                "ground.reflectance",
                |r| (0.0..=1.0).contains(&r),
                "a reflectance in [0, 1]",
            )?,
            None => DEFAULT_GROUND_REFLECTANCE,
        };
        let settings = match &f.settings {
            Some(s) => self.settings(s.get_ref())?,
            None => Settings::default(),
        };
        let camera = f.camera.as_ref().map(|c| self.camera(c)).transpose()?;
        let render = f
            .render
            .as_ref()
            .map(|r| self.render_table(r))
            .transpose()?
            .unwrap_or_default();
        let grids = self.grids(&f.grid)?;

        let mut builder = Scene::builder(sky);
        builder
            .sun(sun.and_then(|(_, sun)| sun))
            .ground_reflectance(ground_reflectance)
            .settings(settings);
        let materials = self.materials(&f.materials)?;
        let mut ids = HashMap::new();
        let mut kinds = Vec::new();
        for material in materials {
            ids.insert(material.name.clone(), builder.material(material.clone()));
            kinds.push(material.kind);
        }
        let materials = Materials { ids, kinds };

        self.check_primitive_sizes(f)?;
        let patch_size_m = settings.patch_size_m;
        let mut patch_cells = 0.0;
        let mut origins = Vec::new();
        let mut pending = Vec::new();
        let mut count = 0;
        let mut add = |origins: &mut Vec<Origin>,
                       key: String,
                       line: usize,
                       label: String,
                       triangles: Vec<([DVec3; 3], MaterialId)>| {
            let start = count;
            let mut degenerate = 0;
            for (t, m) in triangles {
                let is_opening = matches!(materials.kinds[m as usize], MaterialKind::Opening);
                if !is_opening && Triangle::new(t[0], t[1], t[2], m).is_degenerate() {
                    degenerate += 1;
                }
                if let (false, Some(h)) = (is_opening, patch_size_m) {
                    patch_cells += crate::limits::triangle_cells(&t, h);
                }
                pending.push((t, m));
                count += 1;
            }
            origins.push(Origin {
                key,
                line,
                label,
                triangles: start..count,
                degenerate,
            });
        };

        for (i, mesh) in f.mesh.iter().enumerate() {
            let key = format!("mesh[{i}]");
            let line = self.line(&mesh.span());
            if let Some((label, triangles)) = self.mesh(mesh, &key, &materials)? {
                add(&mut origins, key, line, label, triangles);
            }
        }
        for (i, polygon) in f.polygon.iter().enumerate() {
            let key = format!("polygon[{i}]");
            let line = self.line(&polygon.span());
            let triangles = self.polygon(polygon.get_ref(), &key, &materials)?;
            add(&mut origins, key.clone(), line, key, triangles);
        }
        for (i, b) in f.boxes.iter().enumerate() {
            let key = format!("box[{i}]");
            let line = self.line(&b.span());
            let triangles = self.cuboid(b.get_ref(), &key, &materials)?;
            add(&mut origins, key.clone(), line, key, triangles);
        }

        self.check_patches(patch_cells, f)?;
        let origin_m = if self.options.local_frame {
            crate::local_frame::local_origin(pending.iter().map(|(t, _)| t))
        } else {
            DVec3::ZERO
        };
        for (t, m) in pending {
            builder.triangle(t.map(|v| v - origin_m), m);
        }
        let scene = builder
            .build()
            .map_err(|e| self.engine_error(e, &origins, f))?;

        let dropped = scene.dropped_degenerate();
        if dropped > 0 {
            let plural = if dropped == 1 { "" } else { "s" };
            let mut w = format!("dropped {dropped} degenerate triangle{plural} (zero area)");
            if origins.iter().map(|o| o.degenerate).sum::<usize>() == dropped {
                let parts: Vec<String> = origins
                    .iter()
                    .filter(|o| o.degenerate > 0)
                    .map(|o| format!("{} in {} at line {}", o.degenerate, o.label, o.line))
                    .collect();
                w.push_str(&format!(": {}", parts.join(", ")));
            }
            self.warnings.push(format!("{}: {w}", self.file.display()));
        }

        Ok(LoadedScene {
            scene,
            camera,
            site,
            render,
            grids,
            warnings: std::mem::take(&mut self.warnings),
            inputs: self.guard.take_inputs(),
            origin_m,
            source: self.file.to_path_buf(),
            base_dir: self.base_dir.to_path_buf(),
            sky_description,
        })
    }

    fn engine_error(&self, e: SceneError, origins: &[Origin], f: &SceneFile) -> SceneFileError {
        let (line, key) = match &e {
            SceneError::NonFiniteTriangle { index } | SceneError::UnknownMaterial { index, .. } => {
                match origins.iter().find(|o| o.triangles.contains(index)) {
                    Some(o) => (Some(o.line), Some(o.key.clone())),
                    None => (None, None),
                }
            }
            SceneError::GroundReflectance(_) => match &f.ground {
                Some(g) => (
                    Some(self.line(&g.span())),
                    Some("ground.reflectance".to_owned()),
                ),
                None => (None, Some("ground.reflectance".to_owned())),
            },
            _ => (None, None),
        };
        SceneFileError::Engine {
            file: self.file.to_path_buf(),
            line,
            key,
            source: e,
        }
    }

    // ----- sun and sky -------------------------------------------------------

    fn sun(
        &mut self,
        table: Option<&Spanned<SunTable>>,
        site: Option<&SiteSpec>,
    ) -> Result<Option<(SunPosition, Option<Sun>)>> {
        let from_site = site.and_then(|s| s.sun).map(|a| a.position());
        let Some(table) = table else {
            return Ok(from_site.map(|p| (p, None)));
        };
        let t = table.get_ref();
        let position = match from_site {
            Some(p) => {
                for (v, k) in [(&t.altitude, "sun.altitude"), (&t.azimuth, "sun.azimuth")] {
                    if let Some(v) = v {
                        return Err(self.invalid(
                            &v.span(),
                            k,
                            "the sun's position follows from [site] date_time: remove altitude and azimuth",
                        ));
                    }
                }
                p
            }
            None => {
                fn need<'v>(
                    ctx: &Ctx<'_>,
                    table: &Spanned<SunTable>,
                    v: &'v Option<Spanned<f64>>,
                    k: &str,
                ) -> Result<&'v Spanned<f64>> {
                    v.as_ref().ok_or_else(|| {
                        ctx.invalid(
                            &table.span(),
                            k,
                            "missing: give the sun's altitude and azimuth, or [site] with date_time",
                        )
                    })
                }
                let altitude = self.number(
                    need(self, table, &t.altitude, "sun.altitude")?,
                    "sun.altitude",
                    |a| (-90.0..=90.0).contains(&a),
                    "degrees in [-90, 90]",
                )?;
                let azimuth = self.number(
                    need(self, table, &t.azimuth, "sun.azimuth")?,
                    "sun.azimuth",
                    |_| true,
                    "degrees clockwise from north",
                )?;
                SunPosition::new(altitude, azimuth)
            }
        };
        let altitude = position.altitude_deg;
        let sun = match &t.direct_normal_illuminance {
            Some(e) => {
                let key = "sun.direct_normal_illuminance";
                let lux = match e.get_ref() {
                    NumberOrWord::Number(v) => {
                        let v = Spanned::new(e.span(), *v);
                        self.number(&v, key, |e| e >= 0.0, "lux ≥ 0, or \"clear-sky\"")?
                    }
                    NumberOrWord::Word(w) if w == CLEAR_SKY_SUN => {
                        clear_sky_direct_normal_illuminance_lux(altitude)
                    }
                    NumberOrWord::Word(w) => {
                        return Err(self.invalid(
                            &e.span(),
                            key,
                            format!(
                            "unknown direct-sun model {w:?} (expected lux, or \"{CLEAR_SKY_SUN}\")"
                        ),
                        ))
                    }
                };
                let span = t.altitude.as_ref().map_or(e.span(), |a| a.span());
                if altitude <= 0.0 && lux > 0.0 {
                    self.warn(
                        &span,
                        "sun.altitude",
                        format!("the sun is at or below the horizon (altitude {altitude}°): no direct sun"),
                    );
                }
                Some(Sun {
                    position,
                    direct_normal_illuminance_lux: lux,
                })
            }
            None => None,
        };
        Ok(Some((position, sun)))
    }

    fn site(&self, table: &Spanned<SiteTable>) -> Result<SiteSpec> {
        let t = table.get_ref();
        let opt = |v: &Option<Spanned<f64>>,
                   key: &str,
                   ok: fn(f64) -> bool,
                   expected: &str|
         -> Result<Option<f64>> {
            v.as_ref()
                .map(|v| self.number(v, key, ok, expected))
                .transpose()
        };
        let latitude = self.number(
            &t.latitude,
            "site.latitude",
            |v| (-90.0..=90.0).contains(&v),
            "degrees in [-90, 90], north positive",
        )?;
        let longitude = self.number(
            &t.longitude,
            "site.longitude",
            |v| (-180.0..=180.0).contains(&v),
            "degrees in [-180, 180], east positive",
        )?;
        let elevation = opt(
            &t.elevation,
            "site.elevation",
            |v| (-1000.0..=10_000.0).contains(&v),
            "metres above sea level, -1000..=10000",
        )?;
        let pressure = opt(
            &t.pressure,
            "site.pressure",
            |v| v > 0.0 && v <= 2000.0,
            "hPa in (0, 2000]",
        )?;
        let temperature = opt(
            &t.temperature,
            "site.temperature",
            |v| v > -273.15 && v <= 100.0,
            "°C in (-273.15, 100]",
        )?;
        let delta_t = opt(&t.delta_t, "site.delta_t", |_| true, "seconds")?;
        let utc_offset = opt(
            &t.utc_offset,
            "site.utc_offset",
            |v| v.abs() <= 25.0,
            "hours in [-25, 25]",
        )?;
        let timezone = t.timezone.as_ref();
        let time = match &t.date_time {
            None => {
                if let Some(z) = timezone {
                    return Err(self.invalid(
                        &z.span(),
                        "site.timezone",
                        "a time zone needs date_time",
                    ));
                }
                if let Some(o) = &t.utc_offset {
                    return Err(self.invalid(
                        &o.span(),
                        "site.utc_offset",
                        "a UTC offset needs date_time",
                    ));
                }
                None
            }
            Some(dt) => {
                let at = |key: &str, span: &Range<usize>, m: String| self.invalid(span, key, m);
                let civil = CivilDateTime::from_toml(&dt.get_ref().0)
                    .map_err(|m| at("site.date_time", &dt.span(), m))?;
                let (utc, local) =
                    to_utc(&civil, timezone.map(|z| z.get_ref().as_str()), utc_offset).map_err(
                        |m| match (timezone, m.starts_with("unknown time zone")) {
                            (Some(z), true) => at("site.timezone", &z.span(), m),
                            _ => at("site.date_time", &dt.span(), m),
                        },
                    )?;
                Some(SiteTime { local, utc })
            }
        };
        let span = t.date_time.as_ref().map_or(table.span(), |d| d.span());
        site_sun(
            Site {
                latitude_deg: latitude,
                longitude_deg: longitude,
                elevation_m: elevation.unwrap_or(0.0),
            },
            time,
            SpaOptions {
                delta_t_s: delta_t,
                atmosphere: Some(atmosphere(pressure, temperature)),
            },
        )
        .map_err(|e| self.invalid(&span, "site.date_time", e.to_string()))
    }

    fn render_table(&self, table: &Spanned<RenderTable>) -> Result<RenderSpec> {
        let t = table.get_ref();
        let samples = t
            .samples
            .as_ref()
            .map(|s| self.integer(s, "render.samples", RENDER_SAMPLES))
            .transpose()?
            .map(|s| s as u32);
        let tolerance = t
            .tolerance
            .as_ref()
            .map(|v| {
                self.number(
                    v,
                    "render.tolerance",
                    |x| x > 0.0 && x <= 1.0,
                    "a relative tolerance in (0, 1]",
                )
            })
            .transpose()?;
        let exposure = match &t.exposure {
            None => None,
            Some(e) => Some(match e.get_ref() {
                NumberOrWord::Word(w) if w == "auto" => Exposure::Auto,
                NumberOrWord::Number(k) => {
                    let k = Spanned::new(e.span(), *k);
                    Exposure::Fixed(self.number(
                        &k,
                        "render.exposure",
                        |k| k > 0.0,
                        "a factor k > 0 in 1/(cd/m²), or \"auto\"",
                    )?)
                }
                NumberOrWord::Word(w) => {
                    return Err(self.invalid(
                        &e.span(),
                        "render.exposure",
                        format!("unknown exposure {w:?} (expected a number k > 0 in 1/(cd/m²), or \"auto\")"),
                    ))
                }
            }),
        };
        let belt_thresholds = match &t.belt_thresholds {
            None => None,
            Some(v) => {
                let edges = v.get_ref().clone();
                skyband::analysis::Palette::new(edges.clone())
                    .map_err(|e| self.invalid(&v.span(), "render.belt_thresholds", e))?;
                Some(edges)
            }
        };
        Ok(RenderSpec {
            samples,
            exposure,
            tolerance,
            belts: t.belts,
            belt_thresholds,
        })
    }

    fn sky(&self, table: &Spanned<SkyTable>, sun: Option<SunPosition>) -> Result<(Sky, String)> {
        let t = table.get_ref();
        let (model, model_description) =
            self.sky_model("sky", &table.span(), t.model_keys(), sun)?;
        let (normalisation, how) = match (&t.zenith_luminance, &t.horizontal_illuminance) {
            (Some(_), Some(h)) => {
                return Err(self.invalid(
                    &h.span(),
                    "sky.horizontal_illuminance",
                    "give zenith_luminance or horizontal_illuminance, not both",
                ))
            }
            (Some(z), None) => (
                Normalisation::ZenithLuminance(self.number(
                    z,
                    "sky.zenith_luminance",
                    |z| z > 0.0,
                    "cd/m² > 0",
                )?),
                "zenith luminance given",
            ),
            (None, Some(h)) => (
                Normalisation::HorizontalIlluminance(self.number(
                    h,
                    "sky.horizontal_illuminance",
                    |h| h > 0.0,
                    "lux > 0",
                )?),
                "horizontal illuminance given",
            ),
            (None, None) => {
                if sun.is_none() {
                    return Err(self.invalid(
                        &table.span(),
                        "sky",
                        "the sky has no level: give zenith_luminance (cd/m²) or horizontal_illuminance (lux), \
                         or a [sun] table so that the level follows from the solar altitude",
                    ));
                }
                (Normalisation::SolarAltitude, "from the solar altitude")
            }
        };
        let sky = Sky::new(model, normalisation, sun).map_err(|source| SceneFileError::Sky {
            file: self.file.to_path_buf(),
            line: self.line(&table.span()),
            key: "sky".to_owned(),
            source,
        })?;
        let description = format!(
            "{model_description} sky, zenith luminance {:.0} cd/m² ({how}), unobstructed horizontal illuminance {:.0} lux",
            sky.zenith_luminance_cd_m2(),
            sky.horizontal_illuminance_lux()
        );
        Ok((sky, description))
    }

    /// The relative sky model of `[sky]` or of a blend component at `key`.
    fn sky_model(
        &self,
        key: &str,
        table_span: &Range<usize>,
        t: SkyModelKeys<'_>,
        sun: Option<SunPosition>,
    ) -> Result<(SkyModel, String)> {
        let name = t.model.get_ref().as_str();
        let model_key = format!("{key}.model");
        let needs_sun = |what: &str| -> Result<SunPosition> {
            sun.ok_or_else(|| {
                self.invalid(
                    &t.model.span(),
                    &model_key,
                    format!("sky model {what} needs the sun's position: add a [sun] table with altitude and azimuth"),
                )
            })
        };
        let engine = |span: &Range<usize>, k: &str| {
            let line = self.line(span);
            let k = k.to_owned();
            move |source| SceneFileError::Sky {
                file: self.file.to_path_buf(),
                line,
                key: k,
                source,
            }
        };
        // Keys that belong to other models.
        let only =
            |present: bool, span: Option<Range<usize>>, k: &str, model: &str| -> Result<()> {
                match (present, span) {
                    (true, Some(span)) => Err(self.invalid(
                        &span,
                        &format!("{key}.{k}"),
                        format!(
                            "`{k}` applies only to model = \"{model}\" (this sky is \"{name}\")"
                        ),
                    )),
                    _ => Ok(()),
                }
            };
        let is_general = name == "cie-general";
        let is_blend = name == "blend";
        only(
            !is_general,
            t.sky_type.map(|v| v.span()),
            "type",
            "cie-general",
        )?;
        only(!is_blend, t.weight.map(|v| v.span()), "weight", "blend")?;
        only(!is_blend, t.first.map(|v| v.span()), "first", "blend")?;
        only(!is_blend, t.second.map(|v| v.span()), "second", "blend")?;

        match name {
            "uniform" => Ok((SkyModel::uniform(), "uniform".to_owned())),
            "cie-overcast" => Ok((SkyModel::cie_overcast(), "CIE overcast".to_owned())),
            "cie-clear" => {
                let position = needs_sun("\"cie-clear\"")?;
                Ok((SkyModel::cie_clear(position), "CIE clear".to_owned()))
            }
            "cie-general" => {
                let type_key = format!("{key}.type");
                let Some(sky_type) = t.sky_type else {
                    return Err(self.invalid(
                        table_span,
                        &type_key,
                        "missing: model = \"cie-general\" needs a type, 1..=16 (ISO 15469 types 1-15, 16 = CIE traditional overcast)",
                    ));
                };
                let v = *sky_type.get_ref();
                if !SKY_TYPES.contains(&v) {
                    return Err(self.invalid(
                        &sky_type.span(),
                        &type_key,
                        format!("invalid sky type {v} (expected 1..=16: ISO 15469 types 1-15, 16 = CIE traditional overcast)"),
                    ));
                }
                let position = needs_sun("\"cie-general\"")?;
                let model = SkyModel::cie_general(v as u8, position)
                    .map_err(engine(&sky_type.span(), &type_key))?;
                Ok((model, format!("CIE general type {v}")))
            }
            "blend" => {
                let missing = |k: &str, what: &str| {
                    self.invalid(
                        table_span,
                        &format!("{key}.{k}"),
                        format!("missing: model = \"blend\" needs {what}"),
                    )
                };
                let first = t
                    .first
                    .ok_or_else(|| missing("first", "a [sky.first] table"))?;
                let second = t
                    .second
                    .ok_or_else(|| missing("second", "a [sky.second] table"))?;
                let weight = t
                    .weight
                    .ok_or_else(|| missing("weight", "the weight of [sky.second], in [0, 1]"))?;
                let w = self.number(
                    weight,
                    &format!("{key}.weight"),
                    |w| (0.0..=1.0).contains(&w),
                    "a weight in [0, 1]",
                )?;
                let (a, a_desc) = self.sky_model(
                    &format!("{key}.first"),
                    &first.span(),
                    first.get_ref().model_keys(),
                    sun,
                )?;
                let (b, b_desc) = self.sky_model(
                    &format!("{key}.second"),
                    &second.span(),
                    second.get_ref().model_keys(),
                    sun,
                )?;
                let model = SkyModel::blend(a, b, w).map_err(engine(table_span, key))?;
                Ok((
                    model,
                    format!(
                        "blend of {:.0}% {a_desc} and {:.0}% {b_desc}",
                        100.0 * (1.0 - w),
                        100.0 * w
                    ),
                ))
            }
            other => Err(self.invalid(
                &t.model.span(),
                &model_key,
                format!("unknown sky model {other:?} (expected one of: {SKY_MODELS})"),
            )),
        }
    }

    // ----- materials, settings, camera ----------------------------------------

    fn materials(
        &self,
        tables: &BTreeMap<String, Spanned<MaterialTable>>,
    ) -> Result<Vec<Material>> {
        let mut out = Vec::with_capacity(tables.len());
        for (name, table) in tables {
            out.push(self.material(name, table)?);
        }
        Ok(out)
    }

    fn material(&self, name: &str, table: &Spanned<MaterialTable>) -> Result<Material> {
        let key = format!("materials.{}", key_segment(name));
        let t = table.get_ref();
        let kind = match &t.kind {
            None => "opaque",
            Some(k) => match k.get_ref().as_str() {
                kind @ ("opaque" | "glass" | "opening") => kind,
                other => {
                    return Err(self.invalid(
                        &k.span(),
                        &format!("{key}.kind"),
                        format!(
                            "unknown material kind {other:?} (expected one of: {MATERIAL_KINDS})"
                        ),
                    ))
                }
            },
        };
        let reflectance = match &t.reflectance {
            None => None,
            Some(r) => {
                let rgb = r.get_ref().rgb();
                if let Some(bad) = rgb
                    .iter()
                    .find(|c| !(c.is_finite() && (0.0..=1.0).contains(*c)))
                {
                    return Err(self.invalid(
                        &r.span(),
                        &format!("{key}.reflectance"),
                        format!("reflectance {bad} is outside [0, 1]"),
                    ));
                }
                Some(rgb)
            }
        };
        let no = |span: Option<Range<usize>>, k: &str, why: &str| -> Result<()> {
            match span {
                Some(span) => Err(self.invalid(&span, &format!("{key}.{k}"), why.to_owned())),
                None => Ok(()),
            }
        };
        let material = match kind {
            "glass" => {
                let Some(tau) = &t.transmittance else {
                    return Err(self.invalid(
                        &table.span(),
                        &format!("{key}.transmittance"),
                        "missing: kind = \"glass\" needs a normal-incidence transmittance in (0, 1]",
                    ));
                };
                let tau = self.number(
                    tau,
                    &format!("{key}.transmittance"),
                    |t| t > 0.0 && t <= 1.0,
                    "a transmittance in (0, 1]",
                )?;
                let mut m = Material::glass(name, tau);
                if let Some(rgb) = reflectance {
                    m.reflectance_rgb = rgb;
                }
                m
            }
            "opening" => {
                no(
                    t.reflectance.as_ref().map(|r| r.span()),
                    "reflectance",
                    "an opening is a hole: it has no reflectance",
                )?;
                no(
                    t.transmittance.as_ref().map(|r| r.span()),
                    "transmittance",
                    "an opening is a hole: it has no transmittance",
                )?;
                Material::opening(name)
            }
            _ => {
                no(
                    t.transmittance.as_ref().map(|r| r.span()),
                    "transmittance",
                    "only glass has a transmittance (add kind = \"glass\")",
                )?;
                let Some(rgb) = reflectance else {
                    return Err(self.invalid(
                        &table.span(),
                        &format!("{key}.reflectance"),
                        "missing: an opaque material needs a reflectance in [0, 1] (or [r, g, b])",
                    ));
                };
                let mut m = Material::opaque(name, 0.0);
                m.reflectance_rgb = rgb;
                m
            }
        };
        Ok(material)
    }

    fn settings(&self, t: &SettingsTable) -> Result<Settings> {
        let mut settings = Settings::default();
        if let Some(on) = t.interreflection {
            settings.interreflection = on;
        }
        let mut bands = BandSettings::default();
        if let Some(n) = &t.bands {
            bands.base_bands = self.integer(n, "settings.bands", BANDS)? as u32;
        }
        if let Some(d) = &t.refinement_depth {
            bands.max_depth =
                self.integer(d, "settings.refinement_depth", REFINEMENT_DEPTH)? as u32;
        }
        if let Some(p) = &t.patch_size {
            settings.patch_size_m = Some(self.number(
                p,
                "settings.patch_size",
                |x| x > 0.0,
                "a length in metres > 0",
            )?);
        }
        settings.bands = bands;
        Ok(settings)
    }

    fn grids(&self, tables: &[Spanned<GridTable>]) -> Result<Vec<Grid>> {
        let mut grids: Vec<Grid> = Vec::new();
        for (i, table) in tables.iter().enumerate() {
            let key = format!("grid[{i}]");
            let t = table.get_ref();
            let name = t.name.get_ref().trim().to_string();
            if name.is_empty() {
                return Err(self.invalid(
                    &t.name.span(),
                    &format!("{key}.name"),
                    "a grid needs a non-empty name",
                ));
            }
            if grids.iter().any(|g| g.name == name) {
                return Err(self.invalid(
                    &t.name.span(),
                    &format!("{key}.name"),
                    format!("a grid named \"{name}\" is defined twice"),
                ));
            }
            let layout = if let Some(file) = &t.points {
                for (present, k) in [
                    (t.origin.is_some(), "origin"),
                    (t.size.is_some(), "size"),
                    (t.height.is_some(), "height"),
                    (t.spacing.is_some(), "spacing"),
                    (t.margin.is_some(), "margin"),
                ] {
                    if present {
                        return Err(self.invalid(
                            &table.span(),
                            &format!("{key}.{k}"),
                            "a grid is either a points file or a rectangle, not both",
                        ));
                    }
                }
                GridLayout::Points(self.grid_points(file, &format!("{key}.points"))?)
            } else {
                let need = |v: &Option<Spanned<[f64; 2]>>, k: &str| {
                    v.as_ref().map(|x| (*x.get_ref(), x.span())).ok_or_else(|| {
                        self.invalid(&table.span(), &format!("{key}.{k}"), "missing: a rectangle grid needs origin, size and height (or points = \"file.csv\")")
                    })
                };
                let (origin, ospan) = need(&t.origin, "origin")?;
                let (size, sspan) = need(&t.size, "size")?;
                if !origin.iter().all(|v| v.is_finite()) {
                    return Err(self.invalid(
                        &ospan,
                        &format!("{key}.origin"),
                        "coordinates must be finite",
                    ));
                }
                if !size.iter().all(|v| v.is_finite() && *v > 0.0) {
                    return Err(self.invalid(
                        &sspan,
                        &format!("{key}.size"),
                        "sizes must be positive lengths in metres",
                    ));
                }
                let height = match &t.height {
                    Some(h) => {
                        self.number(h, &format!("{key}.height"), |_| true, "a height in metres")?
                    }
                    None => {
                        return Err(self.invalid(
                            &table.span(),
                            &format!("{key}.height"),
                            "missing: the height of the grid plane, metres",
                        ))
                    }
                };
                let spacing = match &t.spacing {
                    Some(v) => self.number(
                        v,
                        &format!("{key}.spacing"),
                        |x| x > 0.0,
                        "a spacing in metres > 0",
                    )?,
                    None => DEFAULT_GRID_SPACING_M,
                };
                let margin = match &t.margin {
                    Some(v) => self.number(
                        v,
                        &format!("{key}.margin"),
                        |x| x >= 0.0,
                        "a margin in metres ≥ 0",
                    )?,
                    None => DEFAULT_GRID_MARGIN_M,
                };
                GridLayout::Rectangle {
                    origin,
                    size,
                    height_m: height,
                    spacing_m: spacing,
                    margin_m: margin,
                }
            };
            let grid = Grid { name, layout };
            self.check_grid_size(table, &key, &grid)?;
            if grid.points().is_empty() {
                return Err(self.invalid(
                    &table.span(),
                    &key,
                    format!(
                        "grid \"{}\" has no points (the rectangle is smaller than its margins)",
                        grid.name
                    ),
                ));
            }
            grids.push(grid);
        }
        Ok(grids)
    }

    /// Reads a grid's points file (CSV with x,y,z,nx,ny,nz; relative to the scene).
    fn grid_points(&self, file: &Spanned<String>, key: &str) -> Result<Vec<(DVec3, DVec3)>> {
        let path = self.base_dir.join(file.get_ref());
        let text = self.guard.read_text(&path).map_err(|e| {
            self.invalid(
                &file.span(),
                key,
                format!("cannot read points file {}: {e}", path.display()),
            )
        })?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let bad = |line: usize, msg: String| {
            self.invalid(
                &file.span(),
                key,
                format!("{}:{}: {msg}", path.display(), line + 1),
            )
        };
        let Some((hl, header)) = lines.next() else {
            return Err(bad(0, "empty points file".into()));
        };
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut idx = [0usize; 6];
        for (k, name) in ["x", "y", "z", "nx", "ny", "nz"].iter().enumerate() {
            idx[k] = cols
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| bad(hl, format!("missing column `{name}` (need x,y,z,nx,ny,nz)")))?;
        }
        let mut pts = Vec::new();
        for (ln, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let mut v = [0.0; 6];
            for (k, &i) in idx.iter().enumerate() {
                let cell = cells.get(i).copied().unwrap_or("");
                v[k] = cell
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad(ln, format!("`{cell}` is not a finite number")))?;
            }
            let n = DVec3::new(v[3], v[4], v[5]);
            if n.length() == 0.0 {
                return Err(bad(ln, "the normal (nx, ny, nz) is zero".into()));
            }
            pts.push((DVec3::new(v[0], v[1], v[2]), n.normalize()));
        }
        Ok(pts)
    }

    fn camera(&self, table: &Spanned<CameraTable>) -> Result<CameraSpec> {
        let t = table.get_ref();
        let position = self.point(&t.position, "camera.position")?;
        let look_at = self.point(&t.look_at, "camera.look_at")?;
        let up = match &t.up {
            Some(up) => self.point(up, "camera.up")?,
            None => DVec3::Z,
        };
        let direction = look_at - position;
        if direction.length_squared() == 0.0 {
            return Err(self.invalid(
                &t.look_at.span(),
                "camera.look_at",
                "look_at is the camera position: no view direction",
            ));
        }
        if up.length_squared() == 0.0
            || direction.cross(up).length() <= 1e-9 * direction.length() * up.length()
        {
            let (span, what) = match &t.up {
                Some(up) => (up.span(), "up"),
                None => (table.span(), "the default up [0, 0, 1]"),
            };
            return Err(self.invalid(
                &span,
                "camera.up",
                format!("{what} is zero or parallel to the view direction (look_at - position)"),
            ));
        }
        let projection = match &t.projection {
            None => Projection::Perspective,
            Some(p) => match p.get_ref().as_str() {
                "perspective" => Projection::Perspective,
                "fisheye" => Projection::Fisheye,
                other => {
                    return Err(self.invalid(
                        &p.span(),
                        "camera.projection",
                        format!("unknown projection {other:?} (expected one of: {PROJECTIONS})"),
                    ))
                }
            },
        };
        let fov_deg = match (&t.fov, projection) {
            (Some(fov), Projection::Perspective) => self.number(
                fov,
                "camera.fov",
                |f| f > 0.0 && f < 180.0,
                "degrees in (0, 180) for a perspective camera",
            )?,
            (Some(fov), Projection::Fisheye) => self.number(
                fov,
                "camera.fov",
                |f| f > 0.0 && f <= 360.0,
                "degrees in (0, 360] for a fisheye camera",
            )?,
            (None, Projection::Perspective) => DEFAULT_PERSPECTIVE_FOV_DEG,
            (None, Projection::Fisheye) => DEFAULT_FISHEYE_FOV_DEG,
        };
        let size = |v: &Option<Spanned<i64>>, key: &str, default: u32| -> Result<u32> {
            match v {
                Some(v) => Ok(self.integer(v, key, IMAGE_SIZE)? as u32),
                None => Ok(default),
            }
        };
        let width = size(&t.width, "camera.width", DEFAULT_WIDTH)?;
        let height = size(&t.height, "camera.height", DEFAULT_HEIGHT)?;
        self.check_pixels(table, width, height)?;
        Ok(CameraSpec {
            position: position.to_array(),
            look_at: look_at.to_array(),
            up: up.to_array(),
            fov_deg,
            width,
            height,
            projection,
        })
    }

    // ----- geometry -------------------------------------------------------------

    fn material_id(
        &self,
        materials: &Materials,
        name: &Spanned<String>,
        key: &str,
    ) -> Result<MaterialId> {
        materials
            .ids
            .get(name.get_ref())
            .copied()
            .ok_or_else(|| self.invalid(&name.span(), key, materials.unknown(name.get_ref(), "")))
    }

    /// The triangles of a `[[mesh]]`, or `None` when its OBJ file has no faces.
    #[allow(clippy::type_complexity)]
    fn mesh(
        &mut self,
        mesh: &Spanned<MeshTable>,
        key: &str,
        materials: &Materials,
    ) -> Result<Option<(String, Vec<([DVec3; 3], MaterialId)>)>> {
        let t = mesh.get_ref();
        let file_key = format!("{key}.file");
        let file_line = self.line(&t.file.span());
        if t.file.get_ref().trim().is_empty() {
            return Err(self.invalid(&t.file.span(), &file_key, "empty file name"));
        }
        let default = t
            .material
            .as_ref()
            .map(|m| self.material_id(materials, m, &format!("{key}.material")))
            .transpose()?;
        let scale = match &t.scale {
            Some(s) => self.number(s, &format!("{key}.scale"), |s| s > 0.0, "a factor > 0")?,
            None => 1.0,
        };
        let rotate_z = match &t.rotate_z {
            Some(r) => self.number(r, &format!("{key}.rotate_z"), |_| true, "degrees")?,
            None => 0.0,
        };
        let translate = match &t.translate {
            Some(v) => self.point(v, &format!("{key}.translate"))?,
            None => DVec3::ZERO,
        };

        let path: PathBuf = self.base_dir.join(t.file.get_ref());
        let obj_error = |obj_line: Option<usize>, key: &str, line: usize, message: String| {
            SceneFileError::Obj {
                file: self.file.to_path_buf(),
                line,
                key: key.to_owned(),
                obj: path.clone(),
                obj_line,
                message,
            }
        };
        let bytes = self
            .guard
            .read(&path)
            .map_err(|source| SceneFileError::ObjRead {
                file: self.file.to_path_buf(),
                line: file_line,
                key: file_key.clone(),
                obj: path.clone(),
                source,
            })?;
        // OBJ files are ASCII in practice; stray Latin-1 in comments or names
        // should not stop the load.
        let text = String::from_utf8_lossy(&bytes);
        let what = format!("{file_key} ({})", path.display());
        self.guard
            .add_triangles(crate::limits::obj_triangles(&text), &what)
            .map_err(|m| self.invalid(&t.file.span(), &file_key, m))?;
        let data: ObjData =
            read_obj(&text).map_err(|p| obj_error(p.line, &file_key, file_line, p.message))?;

        for (name, usemtl_line) in &data.used_materials {
            if !materials.ids.contains_key(name) {
                return Err(obj_error(
                    Some(*usemtl_line),
                    &file_key,
                    file_line,
                    materials.unknown(name, " in usemtl"),
                ));
            }
        }
        if let (Some(face_line), None) = (data.first_face_without_material, default) {
            return Err(obj_error(
                Some(face_line),
                &format!("{key}.material"),
                self.line(&mesh.span()),
                format!("a face has no usemtl, and {key} has no `material` for such faces: add material = \"NAME\""),
            ));
        }
        let obj_name = t.file.get_ref().clone();
        if data.skipped_elements > 0 {
            self.warn(
                &t.file.span(),
                &file_key,
                format!(
                    "{}: skipped {} point/line elements (fewer than 3 vertices)",
                    path.display(),
                    data.skipped_elements
                ),
            );
        }
        if data.face_count == 0 {
            self.warn(
                &t.file.span(),
                &file_key,
                format!("{} has no faces; nothing added", path.display()),
            );
            return Ok(None);
        }

        let (sin, cos) = rotate_z.to_radians().sin_cos();
        let transform = |p: DVec3| {
            let p = p * scale;
            DVec3::new(p.x * cos - p.y * sin, p.x * sin + p.y * cos, p.z) + translate
        };
        let mut triangles = Vec::new();
        for (name, group) in &data.groups {
            let id = match name {
                Some(name) => materials.ids[name],
                None => {
                    default.expect("checked above: faces without usemtl have a default material")
                }
            };
            for tri in group {
                let tri = tri.map(transform);
                if !tri.iter().all(|v| v.is_finite()) {
                    return Err(self.invalid(
                        &mesh.span(),
                        key,
                        "a vertex is not finite after scale, rotate_z and translate",
                    ));
                }
                triangles.push((tri, id));
            }
        }
        Ok(Some((format!("{key} ({obj_name})"), triangles)))
    }

    fn polygon(
        &self,
        t: &PolygonTable,
        key: &str,
        materials: &Materials,
    ) -> Result<Vec<([DVec3; 3], MaterialId)>> {
        let id = self.material_id(materials, &t.material, &format!("{key}.material"))?;
        let vertices_key = format!("{key}.vertices");
        let list = t.vertices.get_ref();
        if list.len() < 3 {
            return Err(self.invalid(
                &t.vertices.span(),
                &vertices_key,
                format!("a polygon needs at least 3 vertices, got {}", list.len()),
            ));
        }
        let mut vertices = Vec::with_capacity(list.len());
        for (j, v) in list.iter().enumerate() {
            vertices.push(self.point(v, &format!("{vertices_key}[{j}]"))?);
        }
        // Newell's normal; its length is twice the polygon's area.
        let n = (0..vertices.len()).fold(DVec3::ZERO, |n, j| {
            let (a, b) = (vertices[j], vertices[(j + 1) % vertices.len()]);
            n + DVec3::new(
                (a.y - b.y) * (a.z + b.z),
                (a.z - b.z) * (a.x + b.x),
                (a.x - b.x) * (a.y + b.y),
            )
        });
        let (lo, hi) = vertices
            .iter()
            .fold((vertices[0], vertices[0]), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let size = (hi - lo).length();
        if n.length() > 0.0 && size > 0.0 {
            let normal = n.normalize();
            let tolerance = POLYGON_TOLERANCE * size;
            // The plane of vertex 0, vertex 1 and the first vertex not in line
            // with them: a vertex off it is named as the culprit.
            let e1 = vertices[1] - vertices[0];
            let plane_normal = vertices[2..]
                .iter()
                .map(|&v| e1.cross(v - vertices[0]))
                .find(|c| c.length() > tolerance * size)
                .map_or(normal, |c| c.normalize());
            for (j, &v) in vertices.iter().enumerate() {
                let off = (v - vertices[0]).dot(plane_normal);
                if off.abs() > tolerance {
                    return Err(self.invalid(
                        &list[j].span(),
                        &format!("{vertices_key}[{j}]"),
                        format!("the polygon is not planar: vertex {j} is {:.3e} m off the plane of the vertices before it", off.abs()),
                    ));
                }
            }
            let count = vertices.len();
            for j in 0..count {
                let (a, b, c) = (
                    vertices[j],
                    vertices[(j + 1) % count],
                    vertices[(j + 2) % count],
                );
                if (b - a).cross(c - b).dot(normal) < -POLYGON_TOLERANCE * size * size {
                    let k = (j + 1) % count;
                    return Err(self.invalid(
                        &list[k].span(),
                        &format!("{vertices_key}[{k}]"),
                        format!(
                            "the polygon is not convex at vertex {k} (it is fan-triangulated; split it into convex polygons or use an OBJ mesh)"
                        ),
                    ));
                }
            }
        }
        Ok((1..vertices.len() - 1)
            .map(|j| ([vertices[0], vertices[j], vertices[j + 1]], id))
            .collect())
    }

    fn cuboid(
        &self,
        t: &BoxTable,
        key: &str,
        materials: &Materials,
    ) -> Result<Vec<([DVec3; 3], MaterialId)>> {
        let id = self.material_id(materials, &t.material, &format!("{key}.material"))?;
        let lo = self.point(&t.min, &format!("{key}.min"))?;
        let hi = self.point(&t.max, &format!("{key}.max"))?;
        if !(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z) {
            return Err(self.invalid(
                &t.max.span(),
                &format!("{key}.max"),
                format!(
                    "max {:?} must exceed min {:?} on every axis",
                    t.max.get_ref(),
                    t.min.get_ref()
                ),
            ));
        }
        Ok(Aabb { min: lo, max: hi }
            .triangles()
            .into_iter()
            .map(|t| (t, id))
            .collect())
    }
}

/// The scene's materials by name.
struct Materials {
    ids: HashMap<String, MaterialId>,
    kinds: Vec<MaterialKind>,
}

impl Materials {
    /// "unknown material "x" (defined: a, b)".
    fn unknown(&self, name: &str, context: &str) -> String {
        let mut defined: Vec<&str> = self.ids.keys().map(String::as_str).collect();
        defined.sort_unstable();
        if defined.is_empty() {
            format!("unknown material {name:?}{context} (the scene defines no [materials.*])")
        } else {
            format!(
                "unknown material {name:?}{context} (define [materials.{}]; defined: {})",
                key_segment(name),
                defined.join(", ")
            )
        }
    }
}
