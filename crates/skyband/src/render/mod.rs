//! Continuous-tone images (the paper's Figs. 7–10): a camera, primary rays
//! through the BVH, shading by the band kernel, deterministic anti-aliasing,
//! and tone mapping. The result is a floating-point RGB buffer in cd/m²
//! ([`film::Image`]); file formats are the command line's business.
//!
//! Per image sample ([`trace`]):
//! * a surface (a triangle, or the ground: an infinite plane at z = 0 with
//!   the scene's ground reflectance) shows `ρ/π · (E_diffuse + E_sun)`, with
//!   the normal turned towards the camera; `E_sun` is exact per sample (a
//!   shadow ray), `E_diffuse` is `Evaluator::illuminance(p, n).sky_lux` (sky,
//!   ground and whatever else the engine adds there, such as
//!   interreflection), exact at chosen nodes and interpolated elsewhere
//!   under an error test ([`interpolate`]);
//! * the sky shows its luminance, and the sun's disc (0.533°) its luminance
//!   `E_n / Ω_sun` when there is direct sun;
//! * glass passes what lies behind, scaled by its transmittance, plus its
//!   reflectance times the open sky (or ground) in the mirror direction.
//!
//! Anti-aliasing: every pixel is first sampled at its centre; a pixel whose
//! centre sees another surface key, or another sun/shadow state, than one
//! of its eight neighbours is sampled again on an `n × n` stratified grid
//! jittered by a hash of the pixel (deterministic), and shows the mean of
//! those samples; on a shadow's edge `n` is [`SUN_EDGE_SAMPLE_FACTOR`]
//! times as large. Smooth regions keep the centre sample, which for a field
//! that is locally linear is the pixel's mean.
//!
//! ```toml
//! [render]
//! samples = 4          # n: n × n samples in pixels at edges (2n × 2n on shadows' edges)
//! exposure = "auto"    # PNG only: k in 1/(cd/m²), or "auto"
//! tolerance = 0.01     # expert: relative error allowed in the interpolation test
//! ```

pub mod camera;
pub mod film;
pub mod interpolate;
pub mod sky_view;
pub mod tonemap;
pub mod trace;

use glam::DVec3;
use rayon::prelude::*;

use crate::Evaluator;
pub use camera::{Camera, CameraError, Projection};
pub use film::Image;
use interpolate::{Diffuse, SubsampleRun, FLOOR_FRACTION};
pub use tonemap::Exposure;
use trace::{Sample, SurfaceKeys, Tracer, KEY_NONE};

/// Default anti-aliasing samples per axis at edges (4 × 4 = 16 grey levels
/// along an edge).
pub const DEFAULT_SAMPLES: u32 = 4;
/// A pixel on a shadow's edge (its centre in the sun and a neighbour's on
/// the same surface not, or the reverse) takes this many times the samples
/// per axis. The luminance steps there by the sun's share, often 3 to 5
/// times the shade's; n × n stratified samples place a straight edge with
/// an error of up to 1/(2 n^1.5) of that step (n strata cut, each off by
/// at most a Bernoulli's spread, 1/2, over n² samples), 6 % at n = 4.
/// Such samples are cheap (a primary ray, a shadow ray and the
/// interpolated diffuse light), and the fig. 8 image with its sun has a
/// sixth of its surface pixels on shadows' edges (docs/benchmarks.md).
pub const SUN_EDGE_SAMPLE_FACTOR: u32 = 2;
/// Most samples per axis.
pub const MAX_SAMPLES: u32 = 16;
/// Default relative tolerance of the interpolation test; with it the
/// rendered luminance stays within 1 % RMS of exact evaluation (see the
/// tests; docs/benchmarks.md, "Images").
pub const DEFAULT_INTERPOLATION_TOLERANCE: f64 = 0.01;

/// Render settings; the defaults need no tuning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Anti-aliasing samples per axis in edge pixels (1 = centre only).
    pub samples: u32,
    /// Relative tolerance of the interpolation's error test.
    pub interpolation_tolerance: f64,
    /// Evaluate the kernel at every sample instead of interpolating (slow;
    /// the reference the interpolation is tested against).
    pub exact: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            samples: DEFAULT_SAMPLES,
            interpolation_tolerance: DEFAULT_INTERPOLATION_TOLERANCE,
            exact: false,
        }
    }
}

/// Why an image cannot be rendered.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RenderError {
    #[error("samples must be 1..={MAX_SAMPLES}, got {0}")]
    Samples(u32),
    #[error("tolerance must be positive and finite, got {0}")]
    Tolerance(f64),
}

/// What the renderer did (for reports and benchmarks).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderStats {
    pub pixels: usize,
    /// Pixels sampled `n × n` (edges, shadow boundaries).
    pub antialiased_pixels: usize,
    /// Primary rays.
    pub samples: usize,
    /// Exact kernel evaluations.
    pub evaluations: usize,
    /// Of these, at samples no interpolation node could reach.
    pub orphan_evaluations: usize,
}

/// A rendered image with what is needed to display it.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// RGB in cd/m².
    pub image: Image,
    /// Per pixel, the fraction of its samples that hit a surface (the
    /// automatic exposure looks at surfaces, not at the sky).
    pub surface_fraction: Vec<f32>,
    /// Per pixel, the daylight factor (percent) of the surface seen: the
    /// diffuse illuminance on it (sky, ground and interreflection, no direct
    /// sun) over the unobstructed horizontal sky illuminance, averaged over
    /// the pixel's surface samples; NaN where it shows no surface. The
    /// colour belts ([`crate::analysis::belts`]) are drawn from it.
    pub daylight_factor_percent: Vec<f32>,
    pub stats: RenderStats,
}

/// Progress: the stage and a count within it (samples traced, or kernel
/// evaluations finished). Called from worker threads.
pub type Progress<'a> = &'a (dyn Fn(Stage, usize) + Sync);

/// Stages of a render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Primary rays; the count is in pixels.
    Trace,
    /// Kernel evaluations.
    Illuminance,
}

/// Renders the view of `camera` as `evaluator` sees the scene (its
/// daylight and interreflection; the kernel runs with the image preset of
/// its band settings, [`crate::bands::BandSettings::for_images`]).
pub fn render(
    evaluator: &Evaluator<'_>,
    camera: &Camera,
    settings: &RenderSettings,
    progress: Progress<'_>,
) -> Result<Rendered, RenderError> {
    if settings.samples == 0 || settings.samples > MAX_SAMPLES {
        return Err(RenderError::Samples(settings.samples));
    }
    let tolerance = settings.interpolation_tolerance;
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(RenderError::Tolerance(tolerance));
    }
    let scene = evaluator.scene();
    let keys = SurfaceKeys::new(scene);
    let tracer = Tracer::new(evaluator, &keys);
    let trace_at = |x: f64, y: f64| -> Sample {
        match camera.ray(x, y) {
            Some(d) => tracer.trace(camera.position, d),
            None => nothing(),
        }
    };
    let centers = trace_centers(camera, &trace_at, progress);
    let edge = edge_pixels(camera, &centers, settings.samples);
    let (subsamples, runs) = trace_subsamples(camera, &edge, &trace_at);

    let eh_sky = evaluator.daylight().sky_horizontal_illuminance_lux();
    let diffuse = Diffuse {
        camera,
        keys: &keys,
        centers: &centers,
        subsamples: &subsamples,
        runs: &runs,
        tolerance,
        floor_lux: FLOOR_FRACTION * eh_sky,
    };
    let pixels = evaluator.with_bands(evaluator.bands().for_images());
    let eval = |p: DVec3, nrm: DVec3| {
        let d = pixels.diffuse(p, nrm);
        d.sky_lux + d.ground_lux + d.surface_lux
    };
    let report = |k: usize| progress(Stage::Illuminance, k);
    let (e_center, e_sub, istats) = if settings.exact {
        diffuse.exact(&eval, &report)
    } else {
        diffuse.interpolated(&eval, &report)
    };
    let film = Film {
        width: camera.width,
        height: camera.height,
        df_per_lux: 100.0 / eh_sky,
    };
    let (image, surface_fraction, daylight_factor_percent) =
        film.develop(&centers, &e_center, &subsamples, &runs, &e_sub);
    Ok(Rendered {
        image,
        surface_fraction,
        daylight_factor_percent,
        stats: RenderStats {
            pixels: centers.len(),
            antialiased_pixels: edge.len(),
            samples: centers.len() + subsamples.len(),
            evaluations: istats.evaluations,
            orphan_evaluations: istats.orphans,
        },
    })
}

/// Pixels per parallel work item of the tracing passes.
const ROW_CHUNK: usize = 256;

/// A sample at an image position (pixels).
type PlacedSample = ((f64, f64), Sample);

/// The sample at every pixel's centre.
fn trace_centers(
    camera: &Camera,
    trace_at: &(dyn Fn(f64, f64) -> Sample + Sync),
    progress: Progress<'_>,
) -> Vec<Sample> {
    let w = camera.width;
    let n_pix = w as usize * camera.height as usize;
    (0..n_pix)
        .into_par_iter()
        .with_min_len(ROW_CHUNK)
        .map(|i| {
            let s = trace_at((i as u32 % w) as f64 + 0.5, (i as u32 / w) as f64 + 0.5);
            if i % ROW_CHUNK == 0 {
                progress(Stage::Trace, ROW_CHUNK.min(n_pix - i));
            }
            s
        })
        .collect()
}

/// Edge pixels and their samples per axis: `n` where a neighbour sees
/// another surface key, `n` × [`SUN_EDGE_SAMPLE_FACTOR`] (at most
/// [`MAX_SAMPLES`]) where one on the same key has another sun state (none
/// when `n` is 1).
fn edge_pixels(camera: &Camera, centers: &[Sample], n: u32) -> Vec<(usize, u32)> {
    if n <= 1 {
        return Vec::new();
    }
    let (w, h) = (camera.width as i64, camera.height as i64);
    let sun_n = (n * SUN_EDGE_SAMPLE_FACTOR).min(MAX_SAMPLES);
    (0..centers.len())
        .into_par_iter()
        .filter_map(|i| {
            let (x, y) = (i as i64 % w, i as i64 / w);
            let me = &centers[i];
            let (mut key_edge, mut sun_edge) = (false, false);
            for (dx, dy) in (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dx, dy))) {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= w || ny >= h {
                    continue;
                }
                let other = &centers[(ny * w + nx) as usize];
                if other.key != me.key {
                    key_edge = true;
                } else if (other.sun_lux > 0.0) != (me.sun_lux > 0.0) {
                    sun_edge = true;
                }
            }
            match (sun_edge, key_edge) {
                (true, _) => Some((i, sun_n)),
                (false, true) => Some((i, n)),
                _ => None,
            }
        })
        .collect()
}

/// The `n × n` jittered samples of every edge pixel (its own `n`), and
/// which of them belong to which pixel.
fn trace_subsamples(
    camera: &Camera,
    edge: &[(usize, u32)],
    trace_at: &(dyn Fn(f64, f64) -> Sample + Sync),
) -> (Vec<PlacedSample>, Vec<SubsampleRun>) {
    let w = camera.width;
    let subsamples: Vec<PlacedSample> = edge
        .par_iter()
        .flat_map_iter(|&(i, n)| {
            let (x, y) = (i as u32 % w, i as u32 / w);
            (0..n * n).map(move |k| {
                let (a, b) = ((k % n) as f64, (k / n) as f64);
                let (jx, jy) = jitter(x, y, k);
                let sx = x as f64 + (a + jx) / n as f64;
                let sy = y as f64 + (b + jy) / n as f64;
                ((sx, sy), trace_at(sx, sy))
            })
        })
        .collect();
    let mut start = 0;
    let runs = edge
        .iter()
        .map(|&(pixel, n)| {
            let end = start + (n * n) as usize;
            let run = SubsampleRun { pixel, start, end };
            start = end;
            run
        })
        .collect();
    (subsamples, runs)
}

/// Turns samples and their diffuse illuminance into pixels.
struct Film {
    width: u32,
    height: u32,
    df_per_lux: f64,
}

impl Film {
    /// The image, each pixel's surface fraction and its daylight factor.
    fn develop(
        &self,
        centers: &[Sample],
        e_center: &[f64],
        subsamples: &[PlacedSample],
        runs: &[SubsampleRun],
        e_sub: &[f64],
    ) -> (Image, Vec<f32>, Vec<f32>) {
        let n_pix = centers.len();
        let mut image = Image::new(self.width, self.height);
        let mut surface_fraction = vec![0.0f32; n_pix];
        let mut daylight_factor_percent = vec![f32::NAN; n_pix];
        for (i, s) in centers.iter().enumerate() {
            let l = s.luminance(e_center[i]);
            image.pixels[i] = [l[0] as f32, l[1] as f32, l[2] as f32];
            if s.is_surface() {
                surface_fraction[i] = 1.0;
                daylight_factor_percent[i] = (e_center[i] * self.df_per_lux) as f32;
            }
        }
        for run in runs {
            let mut acc = [0.0f64; 3];
            let mut surf = 0usize;
            let mut e_surf = 0.0;
            for k in run.start..run.end {
                let s = &subsamples[k].1;
                let l = s.luminance(e_sub[k]);
                for c in 0..3 {
                    acc[c] += l[c];
                }
                if s.is_surface() {
                    surf += 1;
                    e_surf += e_sub[k];
                }
            }
            daylight_factor_percent[run.pixel] = if surf > 0 {
                (e_surf / surf as f64 * self.df_per_lux) as f32
            } else {
                f32::NAN
            };
            let m = (run.end - run.start) as f64;
            image.pixels[run.pixel] = [
                (acc[0] / m) as f32,
                (acc[1] / m) as f32,
                (acc[2] / m) as f32,
            ];
            surface_fraction[run.pixel] = (surf as f64 / m) as f32;
        }
        (image, surface_fraction, daylight_factor_percent)
    }
}

fn nothing() -> Sample {
    Sample {
        key: KEY_NONE,
        point: DVec3::ZERO,
        normal: DVec3::Z,
        reflectance: [0.0; 3],
        through: [1.0; 3],
        emitted: [0.0; 3],
        sun_lux: 0.0,
    }
}

/// Deterministic jitter in [0, 1)² for sample `k` of pixel (x, y)
/// (SplitMix64 finaliser, Steele, Lea & Flood 2014).
fn jitter(x: u32, y: u32, k: u32) -> (f64, f64) {
    let mut z = ((x as u64) << 40) ^ ((y as u64) << 16) ^ k as u64;
    let mut next = || {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut v = z;
        v = (v ^ (v >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        v = (v ^ (v >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        v ^= v >> 31;
        (v >> 11) as f64 / (1u64 << 53) as f64
    };
    (next(), next())
}
