//! Per-sensor daylight coefficients, independent of the sky.
//!
//! At each sensor the band kernel runs once, refined as for a reference sky
//! (the CIE overcast sky: what it sees, and where visibility changes, do not
//! depend on the sky), and records the directions of open sky it sees with
//! their weights and its view factor of the ground ([`crate::bands::SkyView`]).
//! The sky directions are spread over the nodes of a [`SkyGrid`]. With
//! interreflection, each node side of the scene's elements does the same,
//! and the sensor's response to the node sides' direct light
//! ([`Transport::response`]) folds their views into the sensor's
//! coefficients; the sun reflected by surfaces stays as a weight per node
//! side, applied to each hour's exact direct sun on that node side.

use glam::DVec3;
use rayon::prelude::*;

use std::sync::Arc;

use super::ground_sun::{self, GroundSun, GroundView};
use super::sky_grid::SkyGrid;
use super::surface_sun::SurfaceSun;
use crate::bands::{SkyView, SurfaceSample};
use crate::radiosity::transport::{RowRecord, Transport};
use crate::radiosity::Row;
use crate::sky::{Normalisation, Sky, SkyModel};
use crate::{Daylight, Evaluator, Scene, Settings};

/// Sensors whose interreflection responses share one pass over the form
/// factors (enough to read the matrix once for many, few enough that a
/// block's iterates stay in cache).
const RESPONSE_BLOCK: usize = 32;

/// Zenith luminance of the reference sky that steers the refinement, cd/m²
/// (any positive value: refinement is relative to the sky's level).
const REFERENCE_ZENITH_LUMINANCE_CD_M2: f64 = 1000.0;

/// The reference daylight of the sky-independent runs: the CIE overcast
/// sky, no sun.
pub fn reference_daylight() -> Daylight {
    let sky = Sky::new(
        SkyModel::cie_overcast(),
        Normalisation::ZenithLuminance(REFERENCE_ZENITH_LUMINANCE_CD_M2),
        None,
    )
    .expect("a valid overcast sky");
    Daylight::new(sky, None)
}

/// The sun reflected by the scene's surfaces: the node sides and, per
/// sensor, the weight of each one's direct illuminance.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReflectedSun {
    /// Point and outward normal of each node side that can be lit.
    pub sides: Vec<(DVec3, DVec3)>,
    /// Sensor-major: `weights[p · sides.len() + i]`.
    pub weights: Vec<f32>,
}

/// What each sensor sees, ready for any sky.
#[derive(Clone, Debug)]
pub struct Coefficients {
    grid: SkyGrid,
    points: Vec<(DVec3, DVec3)>,
    /// Per sensor, its grid nodes with a non-zero coefficient (lux per
    /// cd/m² of the node), in node order: sensor p's are
    /// `sky_nodes[sky_start[p]..sky_start[p + 1]]` (a sensor sees the sky
    /// through its openings only, so most are zero and the hourly product
    /// skips them; the sum is the same bits as over every node).
    sky_start: Vec<usize>,
    sky_nodes: Vec<u32>,
    sky_weights: Vec<f32>,
    /// Per sensor, lux per cd/m² of the (uniform) ground.
    ground: Vec<f64>,
    reflected_sun: ReflectedSun,
    /// The exact sun on the lit ground each sensor sees, where a shadow's
    /// edge crosses a ground cell.
    ground_sun: GroundSun,
    /// The exact sun on the surfaces' cells that a shadow's edge crosses,
    /// and the transport it needs (with interreflection).
    surface_sun: Option<(Arc<Interreflection>, SurfaceSun)>,
}

/// The interreflection of [`SurfaceViews`]: the transport and the lit node
/// sides' views.
#[derive(Debug)]
pub(crate) struct Interreflection {
    pub(crate) transport: Transport,
    pub(crate) nodes: NodeViews,
    /// The exact sun on the lit ground each lit node side sees (by its
    /// position among them), where a shadow's edge crosses a ground cell.
    pub(crate) ground_sun: GroundSun,
}

impl Coefficients {
    /// The coefficients of `points` (position, unit normal) in `scene`
    /// with `settings` (band settings; interreflection and its patch size).
    /// `progress(finished, total)` counts kernel runs of the form factors
    /// and then of the sensors.
    pub fn compute(
        scene: &Scene,
        points: &[(DVec3, DVec3)],
        settings: &Settings,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Coefficients {
        let surfaces = SurfaceViews::compute(scene, settings, progress);
        Self::for_sensors(&surfaces, scene, points, settings, progress)
    }

    /// The coefficients of `points` given the scene's [`SurfaceViews`]
    /// (computed once for any number of sensor sets). Each sensor's
    /// coefficients depend on that sensor alone, so sets computed apart and
    /// joined are the same bits as one set.
    pub fn for_sensors(
        surfaces: &SurfaceViews,
        scene: &Scene,
        points: &[(DVec3, DVec3)],
        settings: &Settings,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Coefficients {
        let reference = reference_daylight();
        let lit_ground = surfaces
            .interreflection
            .as_ref()
            .is_some_and(|ir| ir.transport.lights_ground());
        let evaluator = Evaluator::new(scene, &reference)
            .with_bands(settings.bands.for_coefficients())
            .with_ground_samples(lit_ground);
        let done = std::sync::atomic::AtomicUsize::new(0);
        let mut seen: Vec<(Vec<SurfaceSample>, SkyView)> = points
            .par_iter()
            .map(|&(p, n)| {
                let mut samples = Vec::new();
                let mut view = SkyView::default();
                evaluator.record(p, n, &mut samples, &mut view);
                let finished = 1 + done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                progress(finished, points.len());
                (samples, view)
            })
            .collect();
        // The interreflection responses, a block of sensors per pass over
        // the form factors (each sensor's the same bits as alone).
        // The ground a sensor sees near the scene is in its gather row (a
        // lit ground's unknowns), so its uniform ground factor keeps only
        // the far ground.
        let rows: Vec<Row> = match &surfaces.interreflection {
            Some(ir) => seen
                .par_iter_mut()
                .map(|(s, view)| {
                    let (row, near_ground) = ir.transport.gather(s);
                    view.ground_factor -= near_ground;
                    row
                })
                .collect(),
            None => Vec::new(),
        };
        let responses: Vec<Option<Vec<f64>>> = match &surfaces.interreflection {
            Some(ir) => rows
                .par_chunks(RESPONSE_BLOCK)
                .map(|block| ir.transport.response_many(block))
                .collect::<Vec<_>>()
                .into_iter()
                .flatten()
                .map(Some)
                .collect(),
            None => vec![None; seen.len()],
        };
        let per_point: Vec<(Vec<f32>, f64, Vec<f32>)> = seen
            .par_iter()
            .zip(responses.par_iter())
            .map(|((_, view), z)| sensor(surfaces, view, z.as_deref()))
            .collect();
        let grid = surfaces.grid.clone();
        let mut sky_start = vec![0];
        let (mut sky_nodes, mut sky_weights) = (Vec::new(), Vec::new());
        let mut ground = Vec::with_capacity(points.len());
        let mut weights = Vec::new();
        for (s, g, z) in per_point {
            for (j, w) in s.into_iter().enumerate() {
                if w != 0.0 {
                    sky_nodes.push(j as u32);
                    sky_weights.push(w);
                }
            }
            sky_start.push(sky_nodes.len());
            ground.push(g);
            weights.extend(z);
        }
        let ground_sun = match &surfaces.interreflection {
            Some(ir) if lit_ground => GroundSun::new(
                &ir.transport,
                &ir.nodes.lit,
                seen.iter().map(|(s, _)| s.as_slice()),
                ground_sun::SENSOR_RESOLUTION,
            ),
            _ => GroundSun::none(points.len()),
        };
        if let Some(ir) = &surfaces.interreflection {
            add_bilinear_deltas(&mut weights, ir, &ground_sun, scene.ground_reflectance());
        }
        let reflected_sun = match &surfaces.interreflection {
            Some(ir) => ReflectedSun {
                sides: ir
                    .nodes
                    .lit
                    .iter()
                    .map(|&i| ir.transport.node_side(i))
                    .collect(),
                weights,
            },
            None => ReflectedSun::default(),
        };
        let surface_sun = surfaces.interreflection.as_ref().map(|ir| {
            let samples = seen.iter().map(|(s, _)| s.as_slice());
            let table = SurfaceSun::new(&ir.transport, scene, &ir.nodes.lit, samples, points);
            (Arc::clone(ir), table)
        });
        Coefficients {
            grid,
            points: points.to_vec(),
            sky_start,
            sky_nodes,
            sky_weights,
            ground,
            reflected_sun,
            ground_sun,
            surface_sun,
        }
    }

    /// The exact sun on the lit ground, per sensor.
    pub fn ground_sun(&self) -> &GroundSun {
        &self.ground_sun
    }

    /// The exact sun on the surfaces' cells a shadow's edge crosses, with
    /// the transport and the lit node sides (`None` without
    /// interreflection).
    pub(crate) fn surface_sun(&self) -> Option<(&Transport, &[usize], &SurfaceSun)> {
        self.surface_sun
            .as_ref()
            .map(|(ir, table)| (&ir.transport, ir.nodes.lit.as_slice(), table))
    }

    /// The exact sun on the lit ground, per lit node side (`None` without
    /// interreflection).
    pub(crate) fn node_ground_sun(&self) -> Option<&GroundSun> {
        self.surface_sun.as_ref().map(|(ir, _)| &ir.ground_sun)
    }

    pub fn grid(&self) -> &SkyGrid {
        &self.grid
    }
    pub fn points(&self) -> &[(DVec3, DVec3)] {
        &self.points
    }
    /// The grid nodes with a non-zero coefficient for sensor `p`, and
    /// those coefficients.
    pub fn sky(&self, p: usize) -> (&[u32], &[f32]) {
        let (a, b) = (self.sky_start[p], self.sky_start[p + 1]);
        (&self.sky_nodes[a..b], &self.sky_weights[a..b])
    }
    /// The ground coefficient of sensor `p`.
    pub fn ground(&self, p: usize) -> f64 {
        self.ground[p]
    }
    pub fn reflected_sun(&self) -> &ReflectedSun {
        &self.reflected_sun
    }
    /// The reflected-sun weights of sensor `p`, one per lit node side.
    pub fn reflected_sun_weights(&self, p: usize) -> &[f32] {
        let n = self.reflected_sun.sides.len();
        &self.reflected_sun.weights[p * n..(p + 1) * n]
    }
}

/// What the scene's surfaces see, independent of the sky and of the
/// sensors: the sky grid and, with interreflection, the form factors
/// between the element nodes and each lit node side's view of the sky and
/// the ground. Computed once per scene and settings; [`Coefficients::for_sensors`]
/// folds it into any set of sensors.
#[derive(Debug)]
pub struct SurfaceViews {
    grid: SkyGrid,
    interreflection: Option<Arc<Interreflection>>,
}

impl SurfaceViews {
    /// The surfaces of `scene` under `settings` (nothing to compute but the
    /// grid without interreflection). `progress(finished, total)` counts
    /// the form factors' kernel runs.
    pub fn compute(
        scene: &Scene,
        settings: &Settings,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> SurfaceViews {
        let grid = SkyGrid::new();
        let interreflection = settings.interreflection.then(|| {
            // Each node side's sky on the grid and view of the lit ground,
            // made while its samples are at hand.
            let per_row = |r: &RowRecord<'_>| {
                let ground = GroundView::of(&r.ground, r.samples, ground_sun::NODE_RESOLUTION);
                (sparse_projection(r.view, &grid), ground)
            };
            let (t, made) = Transport::build(
                scene,
                &reference_daylight(),
                settings.patch_size_m,
                settings.bands.for_coefficients(),
                settings.ground,
                progress,
                &per_row,
            );
            let (skies, ground_views): (Vec<_>, Vec<_>) = made
                .into_iter()
                .enumerate()
                .filter(|(i, _)| !t.is_inside(*i))
                .map(|(_, m)| m)
                .unzip();
            let nodes = NodeViews::new(&t, skies);
            let ground_sun = match t.lights_ground() {
                true => {
                    GroundSun::from_views(&t, &nodes.lit, ground_views, ground_sun::NODE_RESOLUTION)
                }
                false => GroundSun::none(nodes.lit.len()),
            };
            Arc::new(Interreflection {
                transport: t,
                nodes,
                ground_sun,
            })
        });
        SurfaceViews {
            grid,
            interreflection,
        }
    }
}

/// The node sides' views projected onto the grid, for the lit sides.
#[derive(Debug)]
pub(crate) struct NodeViews {
    /// Node sides that can receive daylight (not inside a closed shell).
    pub(crate) lit: Vec<usize>,
    /// Per lit side: its grid coefficients (sparse, sorted by node) and its
    /// ground factor.
    views: Vec<(Vec<(u32, f64)>, f64)>,
}

impl NodeViews {
    /// From each lit node side's sky on the grid ([`sparse_projection`]),
    /// in order.
    fn new(t: &Transport, skies: Vec<Vec<(u32, f64)>>) -> Self {
        let lit: Vec<usize> = (0..t.unknowns()).filter(|&i| !t.is_inside(i)).collect();
        let views = skies
            .into_iter()
            .zip(&lit)
            .map(|(sky, &i)| (sky, t.ground_factor(i)))
            .collect();
        NodeViews { lit, views }
    }
}

/// A view's sky samples spread over the grid nodes, merged by node.
fn sparse_projection(view: &SkyView, grid: &SkyGrid) -> Vec<(u32, f64)> {
    let mut entries: Vec<(u32, f64)> = Vec::with_capacity(4 * view.sky.len());
    for s in &view.sky {
        for (j, w) in grid.weights(s.direction) {
            if w != 0.0 {
                entries.push((j, w * s.weight));
            }
        }
    }
    entries.sort_by_key(|e| e.0);
    let mut merged: Vec<(u32, f64)> = Vec::with_capacity(entries.len());
    for (j, w) in entries {
        match merged.last_mut() {
            Some(last) if last.0 == j => last.1 += w,
            _ => merged.push((j, w)),
        }
    }
    merged
}

/// Adds to each sensor's reflected-sun weights (`weights`, sensor-major
/// over the lit node sides) the ground's [`GroundSun::bilinear_delta`]:
/// its own, and each lit node side's carried by the sensor's response to
/// that side (the weight it already has there), so that the ground's sun
/// reaches every viewer through its samples' patches.
fn add_bilinear_deltas(weights: &mut [f32], ir: &Interreflection, sensors: &GroundSun, rho_g: f64) {
    let n = ir.nodes.lit.len();
    if n == 0 || (sensors.is_empty() && ir.ground_sun.is_empty()) {
        return;
    }
    let scale = rho_g / std::f64::consts::PI;
    weights.par_chunks_mut(n).enumerate().for_each(|(p, w)| {
        let mut add = vec![0.0f64; n];
        for &(g, d) in sensors.bilinear_delta(p) {
            add[g as usize] += scale * d;
        }
        for (pos, &z) in w.iter().enumerate().filter(|e| *e.1 != 0.0) {
            for &(g, d) in ir.ground_sun.bilinear_delta(pos) {
                add[g as usize] += z as f64 * scale * d;
            }
        }
        for (x, a) in w.iter_mut().zip(add) {
            *x = (*x as f64 + a) as f32;
        }
    });
}

/// One sensor's grid coefficients, ground coefficient and reflected-sun
/// weights (one per lit node side), from what its kernel run recorded and,
/// with interreflection, its response `z` to the node sides' direct light.
fn sensor(surfaces: &SurfaceViews, view: &SkyView, z: Option<&[f64]>) -> (Vec<f32>, f64, Vec<f32>) {
    let grid = &surfaces.grid;
    let mut sky = vec![0.0f64; grid.len()];
    for (j, w) in sparse_projection(view, grid) {
        sky[j as usize] += w;
    }
    let mut ground = view.ground_factor;
    let mut weights = Vec::new();
    if let (Some(ir), Some(z)) = (&surfaces.interreflection, z) {
        let nv = &ir.nodes;
        weights.reserve(nv.lit.len());
        for (&i, (coef, g)) in nv.lit.iter().zip(&nv.views) {
            let zi = z[i];
            weights.push(zi as f32);
            if zi == 0.0 {
                continue;
            }
            for &(j, w) in coef {
                sky[j as usize] += zi * w;
            }
            ground += zi * g;
        }
    }
    (sky.into_iter().map(|x| x as f32).collect(), ground, weights)
}
