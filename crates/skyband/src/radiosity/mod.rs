//! Interreflection between surfaces (docs/method.md, "Interreflection").
//!
//! Surfaces are cut into elements ([`patches`]) on which the exitance is a
//! continuous piecewise quadratic, with one value per node and side
//! (surfaces are two-sided). The form factors come from the same band
//! kernel: at a node, [`crate::Evaluator::surface_samples`] lists the surface
//! points seen with their quadrature weights, which are spread over the
//! nodes whose shape functions are non-zero there. The system
//! `M = ρ (E₀ + F M / π)` — E₀ the direct illuminance from sky, ground and
//! sun — is solved by Gauss–Seidel until the largest change is below
//! [`SOLVER_TOLERANCE`] of the largest exitance (not a fixed number of
//! bounces). A final gather at any point then reads the exitance of the
//! surface seen, at the position seen, from the same quadratics, so images
//! show no patch facets.
//!
//! Element sizes follow the geometry rather than one size for everything:
//! a rectangle gets a grid of cells matched to its sides (a window strip is
//! one cell high), small pieces (a desk leg's faces) are one value each, and
//! a cell is split in four, up to [`MAX_REFINEMENT`] times, while the
//! outline of another surface passes in front of it closer than
//! [`PROXIMITY_FRACTION`] of its size — where a wall meets the floor or the
//! ceiling (once), and where a cabinet standing a few centimetres from a
//! wall or a shelf's edge cuts the light off ([`proximity`]). The insides of
//! closed shells (a cabinet, a desk leg) get no daylight and are not
//! computed ([`closed`]).
//!
//! The solve is an explicit step for one daylight ([`Radiosity::solve`],
//! or [`crate::Settings::solve_interreflection`]), with progress; the
//! result is passed to [`crate::Evaluator::with_interreflection`].
//!
//! Results are the same bits at any thread count: every kernel run and its
//! row are computed on their own, collected in order, and the solve is
//! sequential.
//!
//! ```toml
//! [settings]
//! interreflection = true
//! patch_size = 0.5        # metres, optional (default: scene diagonal / 10)
//! ```

pub mod closed;
pub mod ground;
pub mod patches;
pub mod proximity;
pub mod transport;

use glam::DVec3;
use rayon::prelude::*;

use crate::bands::{BandSettings, SkyView, SurfaceLuminance, SurfaceSample, GROUND_SAMPLE};
use crate::geometry::MaterialKind;
use crate::{Daylight, Evaluator, Scene};
pub use ground::{GroundField, GroundModel};
use patches::{Elements, Node, Sizing, CONSTANT_BIT};

/// Gauss–Seidel stops when no exitance changes by more than this fraction
/// of the largest exitance.
pub const SOLVER_TOLERANCE: f64 = 1e-9;
/// Safety limit on solver sweeps (reached only with reflectances near 1).
pub const SOLVER_MAX_SWEEPS: usize = 10_000;
/// Default patch size (the node spacing of the base cells) as a fraction of
/// the scene's bounding-box diagonal: 0.78 m in the 6 × 4 × 3 m furnished
/// office, where it keeps the work-plane daylight factors within 1 % of the
/// converged values (`tests/interreflection.rs`).
pub const DEFAULT_PATCH_FRACTION_OF_DIAGONAL: f64 = 0.1;
/// Most base cells along a side of an element.
const MAX_DIVISIONS: u32 = 64;
/// Most times a base cell is split in four.
pub const MAX_REFINEMENT: u32 = 2;
/// Splits where another surface merely touches a cell (a wall meeting the
/// floor: the light changes there, but smoothly).
const TOUCH_REFINEMENT: u32 = 1;
/// A cell is split while the outline of another surface comes closer in
/// front of it than this fraction of its size.
pub const PROXIMITY_FRACTION: f64 = 0.3;
/// Surfaces narrower than this fraction of a cell's size do not split it
/// (what is narrower casts a shadow no cell could follow). At 0.5 the fins
/// of a façade (0.4 m against 2.6 m cells) did not split the wall behind
/// them, whose reflected light came out up to 30 % low (7 % of the
/// illuminance) against a converged solution; at 0.1 within 1.6 %
/// (`tests/interreflection.rs`), and the fig. 8 building's image against a
/// path tracer improves from 9.5 % to 6.8 % RMS (docs/benchmarks.md,
/// "Images against a path tracer").
const PROXIMITY_MIN_WIDTH: f64 = 0.1;
/// Pieces smaller than this fraction of the squared patch size are one
/// constant element.
const CONSTANT_AREA_FRACTION: f64 = 0.125;

/// A solved interreflection: exitance (lm/m²) per node side.
#[derive(Clone, Debug, Default)]
pub struct Radiosity {
    elements: Elements,
    /// Exitance per node side: index 2·node + side (0 towards the node's
    /// canonical normal, 1 away from it).
    exitance: Vec<f64>,
    /// Exitance per grid point side (2·point + side), hanging points
    /// included: what the final gather reads ([`Elements::point_values`]).
    point_exitance: Vec<f64>,
    /// Direct illuminance E₀ per node side.
    direct: Vec<f64>,
    /// (b − a) × (c − a) per scene triangle: which side a direction sees.
    crosses: Vec<DVec3>,
    /// The lit ground near the scene: its unknowns follow the elements'
    /// (node side 2·(nodes + k) faces up, 2·(nodes + k) + 1 is never lit).
    ground: Option<GroundField>,
    /// Per ground unknown: the exitance its direct sun gives, ρ_g E_sun
    /// (zero where the sun does not reach it).
    ground_sun: Vec<f64>,
    /// The sun's direction and unshadowed horizontal illuminance (lux),
    /// for the ground's sun where a shadow's edge crosses a cell.
    sun: Option<(DVec3, f64)>,
    /// Gauss–Seidel sweeps the solve took.
    pub sweeps: usize,
    /// Kernel runs made (node sides not inside a closed shell).
    pub kernel_runs: usize,
}

/// One row of the form-factor matrix: (node side, weight) with
/// `E_i = Σ weight · M_j / π`.
pub type Row = Vec<(u32, f64)>;

/// Progress of a solve: `(kernel runs finished, kernel runs in all)`,
/// called from worker threads.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// Where the direct light of a solve comes from.
struct Lighting<'a> {
    daylight: &'a Daylight,
    /// The direct illuminance from the kernel's (see [`Radiosity::solve_with`]).
    direct: &'a (dyn Fn(DVec3, DVec3, f64) -> f64 + Sync),
    /// The light comes from outside, so the insides of closed shells are
    /// dark and need not be computed.
    closed_shells_dark: bool,
    ground: GroundModel,
}

/// Per-thread buffers of the form-factor rows.
pub(crate) struct RowWork {
    samples: Vec<SurfaceSample>,
    /// Shape-weighted sample sums per leaf cell side, and per constant side.
    cell_acc: Vec<[f64; 9]>,
    const_acc: Vec<f64>,
    touched_cells: Vec<u32>,
    touched_consts: Vec<u32>,
    /// Row entries per node side.
    acc: Vec<f64>,
    touched: Vec<u32>,
}

impl RowWork {
    fn new(n_cells: usize, n_points: usize, unknowns: usize) -> Self {
        RowWork {
            samples: Vec::new(),
            cell_acc: vec![[0.0; 9]; 2 * n_cells],
            const_acc: vec![0.0; 2 * n_points],
            touched_cells: Vec::new(),
            touched_consts: Vec::new(),
            acc: vec![0.0; unknowns],
            touched: Vec::new(),
        }
    }
}

impl Radiosity {
    /// The patch size used when the scene sets none.
    pub fn default_patch_size(scene: &Scene) -> f64 {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for t in scene.triangles() {
            for v in t.vertices {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        ((hi - lo).length() * DEFAULT_PATCH_FRACTION_OF_DIAGONAL).max(1e-3)
    }

    /// Solves the interreflection of `scene` under `daylight` (direct light
    /// from its sky, ground and sun), with elements of `patch_size_m` and
    /// the form-factor preset of `bands` ([`BandSettings::for_form_factors`]).
    /// `progress(finished, total)` reports kernel runs (one per node side)
    /// from worker threads.
    pub fn solve(
        scene: &Scene,
        daylight: &Daylight,
        patch_size_m: f64,
        bands: BandSettings,
        ground: GroundModel,
        progress: Progress<'_>,
    ) -> Radiosity {
        let lit = Lighting {
            daylight,
            direct: &|_, _, parts_lux| parts_lux,
            closed_shells_dark: true,
            ground,
        };
        Self::solve_lit(scene, patch_size_m, bands, &lit, progress)
    }

    /// Solves with the direct illuminance given by `direct(point, normal,
    /// kernel_lux)`, where `kernel_lux` is what the sky, ground and sun of
    /// `daylight` give there (used by tests to light a room by a point
    /// source instead; the insides of closed shells are then computed too;
    /// the ground is uniform).
    pub fn solve_with(
        scene: &Scene,
        daylight: &Daylight,
        patch_size_m: f64,
        bands: BandSettings,
        direct: &(dyn Fn(DVec3, DVec3, f64) -> f64 + Sync),
    ) -> Radiosity {
        let lit = Lighting {
            daylight,
            direct,
            closed_shells_dark: false,
            ground: GroundModel::Uniform,
        };
        Self::solve_lit(scene, patch_size_m, bands, &lit, &|_, _| {})
    }

    fn solve_lit(
        scene: &Scene,
        patch_size_m: f64,
        bands: BandSettings,
        lit: &Lighting<'_>,
        progress: Progress<'_>,
    ) -> Radiosity {
        let mut rad = Self::elements_of(scene, patch_size_m, lit.closed_shells_dark, lit.ground);
        let evaluator = Evaluator::new(scene, lit.daylight).with_bands(bands.for_form_factors());
        let rows: Vec<(f64, Row)> = rad.map_rows(progress, |rad, r, w| {
            rad.row(&evaluator, r, lit.direct, w, None)
        });
        rad.kernel_runs = rows
            .iter()
            .filter(|r| r.0 != 0.0 || !r.1.is_empty())
            .count();
        rad.direct = rows.iter().map(|r| r.0).collect();
        rad.light_ground_sun(scene, &evaluator);
        let unknowns = rows.len();
        let rho = rad.reflectances(scene);
        // Gauss–Seidel on M = ρ (E₀ + Σ F M / π).
        let mut m: Vec<f64> = (0..unknowns).map(|i| rho[i] * rad.direct[i]).collect();
        let inv_pi = 1.0 / std::f64::consts::PI;
        for sweep in 0..SOLVER_MAX_SWEEPS {
            let mut change: f64 = 0.0;
            let mut largest: f64 = 0.0;
            for i in 0..unknowns {
                let gathered: f64 = rows[i].1.iter().map(|&(j, w)| w * m[j as usize]).sum();
                // Exitance is never negative; the quadratics' negative lobes
                // next to a sharp sun patch could otherwise make it so.
                let new = (rho[i] * (rad.direct[i] + gathered * inv_pi)).max(0.0);
                change = change.max((new - m[i]).abs());
                largest = largest.max(new.abs());
                m[i] = new;
            }
            rad.sweeps = sweep + 1;
            if change <= SOLVER_TOLERANCE * largest {
                break;
            }
        }
        rad.point_exitance = rad.elements.point_values(&m);
        rad.exitance = m;
        rad
    }

    /// The elements of `scene` (cells sized by `patch_size_m`, refined where
    /// other surfaces come close) and, for a lit ground, its grid, with
    /// nothing solved yet.
    fn elements_of(
        scene: &Scene,
        patch_size_m: f64,
        closed_shells_dark: bool,
        ground: GroundModel,
    ) -> Radiosity {
        let tris = scene.triangles();
        let materials = scene.materials();
        let opaque: Vec<bool> = tris
            .iter()
            .map(|t| matches!(materials[t.material as usize].kind, MaterialKind::Opaque))
            .collect();
        let inside = if closed_shells_dark {
            closed::inside_sides(tris, &opaque)
        } else {
            vec![None; tris.len()]
        };
        let sizing = Sizing {
            patch_size_m,
            max_level: MAX_REFINEMENT,
            constant_area_fraction: CONSTANT_AREA_FRACTION,
            max_cells: MAX_DIVISIONS,
        };
        let mut elements = Elements::new(tris, &opaque, &inside, sizing);
        Self::refine(scene, &mut elements);
        elements.finish();
        let ground = match ground {
            GroundModel::Lit => GroundField::new(scene, patch_size_m),
            GroundModel::Uniform => None,
        };
        Radiosity {
            elements,
            crosses: tris.iter().map(|t| t.cross()).collect(),
            ground,
            ..Default::default()
        }
    }

    /// Luminous reflectance per node side.
    fn reflectances(&self, scene: &Scene) -> Vec<f64> {
        let (tris, materials) = (scene.triangles(), scene.materials());
        let rho_g = scene.ground_reflectance();
        self.elements
            .nodes
            .iter()
            .flat_map(|node| {
                let t = &tris[node.triangle as usize];
                let rho = materials[t.material as usize].reflectance_luminous();
                [rho, rho]
            })
            .chain((0..self.ground_len()).flat_map(|_| [rho_g, rho_g]))
            .collect()
    }

    /// The direct sun on the ground unknowns (see [`Self::ground_sun`]).
    fn light_ground_sun(&mut self, scene: &Scene, evaluator: &Evaluator<'_>) {
        let Some(ground) = &self.ground else {
            return;
        };
        let Some(sun) = evaluator.daylight().sun() else {
            return;
        };
        let rho_g = scene.ground_reflectance();
        self.sun = Some((sun.position.direction(), sun.horizontal_illuminance_lux()));
        self.ground_sun = (0..ground.len())
            .map(|k| rho_g * evaluator.direct_sun_lux(ground.point(k), DVec3::Z))
            .collect();
    }

    /// Number of ground unknowns (node pairs after the elements').
    fn ground_len(&self) -> usize {
        self.ground.as_ref().map_or(0, GroundField::len)
    }

    /// Number of node sides (the unknowns).
    pub fn unknowns(&self) -> usize {
        2 * (self.elements.nodes.len() + self.ground_len())
    }

    /// The lit ground's grid, when the ground is lit.
    pub fn ground(&self) -> Option<&GroundField> {
        self.ground.as_ref()
    }

    /// Whether node side `r` never receives daylight (inside a closed
    /// shell, or the underside of the ground).
    pub fn is_inside(&self, r: usize) -> bool {
        match self.elements.nodes.get(r / 2) {
            Some(node) => node.inside == Some((r % 2) as u8),
            None => r % 2 == 1,
        }
    }

    /// `f(self, node side, work)` for every node side, in parallel, in order.
    fn map_rows<T: Send>(
        &self,
        progress: Progress<'_>,
        f: impl Fn(&Self, usize, &mut RowWork) -> T + Sync,
    ) -> Vec<T> {
        let unknowns = self.unknowns();
        let (n_cells, n_points) = (self.elements.cells.len(), self.elements.points.len());
        let done = std::sync::atomic::AtomicUsize::new(0);
        (0..unknowns)
            .into_par_iter()
            .map_init(
                || RowWork::new(n_cells, n_points, unknowns),
                |w, r| {
                    let out = f(self, r, w);
                    let finished = 1 + done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    progress(finished, unknowns);
                    out
                },
            )
            .collect()
    }

    /// Splits cells, level by level, while another surface's outline comes
    /// close in front of them (see the module docs). Each cell's test is
    /// independent, and the splits are made in cell order.
    fn refine(scene: &Scene, elements: &mut Elements) {
        let boundary = proximity::boundary_edges(scene.triangles());
        let mut candidates = elements.leaves();
        while !candidates.is_empty() {
            let split: Vec<bool> = candidates
                .par_iter()
                .map(|&cell| {
                    let c = &elements.cells[cell as usize];
                    if c.level >= elements.domains[c.domain as usize].max_level {
                        return false;
                    }
                    let (parts, normal, lit) = elements.cell_geometry(cell);
                    let size = parts
                        .iter()
                        .flat_map(|t| (0..3).map(move |k| (t[(k + 1) % 3] - t[k]).length()))
                        .fold(0.0, f64::max);
                    let own = elements.domain_triangles(c.domain);
                    let (mut touching, mut near) = (false, false);
                    for &part in &parts {
                        let (t, n) = proximity::neighbours_within(
                            scene,
                            &boundary,
                            own,
                            part,
                            normal,
                            lit,
                            PROXIMITY_FRACTION * size,
                            PROXIMITY_MIN_WIDTH * size,
                        );
                        touching |= t;
                        near |= n;
                    }
                    near || (touching && c.level < TOUCH_REFINEMENT)
                })
                .collect();
            let mut next = Vec::new();
            for (&cell, s) in candidates.iter().zip(split) {
                if s {
                    let first = elements.split(cell);
                    next.extend(first..first + 4);
                }
            }
            candidates = next;
        }
    }

    /// Direct light and form-factor row of node side `r`.
    fn row(
        &self,
        evaluator: &Evaluator<'_>,
        r: usize,
        direct: &(dyn Fn(DVec3, DVec3, f64) -> f64 + Sync),
        w: &mut RowWork,
        open: Option<&mut SkyView>,
    ) -> (f64, Row) {
        if self.is_inside(r) {
            return (0.0, Row::new());
        }
        let (c, n) = self.node_side(r);
        let evaluator = evaluator.with_ground_samples(self.ground.is_some());
        let mut samples = std::mem::take(&mut w.samples);
        samples.clear();
        let mut open = open;
        let parts = match open.as_deref_mut() {
            Some(view) => evaluator.record(c, n, &mut samples, view),
            None => evaluator.surface_samples(c, n, &mut samples),
        };
        let (row, near_ground) = self.gather(&samples, w);
        // The ground near the scene is unknowns of the row: only the far
        // ground stays uniform light.
        if let Some(view) = open {
            view.ground_factor -= near_ground;
        }
        let kernel = parts.sky_lux + parts.ground_lux
            - evaluator.ground_luminance_cd_m2() * near_ground
            + evaluator.direct_sun_lux(c, n);
        let e0 = direct(c, n, kernel);
        w.samples = samples;
        (e0, row)
    }

    /// The node point and the normal of side `r` (index 2·node + side).
    fn node_side(&self, r: usize) -> (DVec3, DVec3) {
        let n_elements = self.elements.nodes.len();
        if let Some(ground) = self.ground.as_ref().filter(|_| r / 2 >= n_elements) {
            let up = if r.is_multiple_of(2) {
                DVec3::Z
            } else {
                -DVec3::Z
            };
            return (ground.point(r / 2 - n_elements), up);
        }
        let node = &self.elements.nodes[r / 2];
        let n = if r.is_multiple_of(2) {
            node.normal
        } else {
            -node.normal
        };
        (node.point, n)
    }

    /// The weights over node sides of surface samples: `E = Σ weight · M_j / π`,
    /// and the weight of the ground samples that fell on the lit ground
    /// (which the uniform ground factor then no longer holds).
    fn gather(&self, samples: &[SurfaceSample], w: &mut RowWork) -> (Row, f64) {
        let ground_base = 2 * self.elements.nodes.len();
        let mut near_ground = 0.0;
        // Samples → shape-weighted sums per leaf cell (and constant) side ...
        for s in samples {
            if s.triangle == GROUND_SAMPLE {
                let Some(weights) = self
                    .ground
                    .as_ref()
                    .and_then(|g| g.weights(s.point.x, s.point.y))
                else {
                    continue;
                };
                near_ground += s.weight;
                for (k, wk) in weights {
                    let j = ground_base + 2 * k as usize;
                    if wk == 0.0 {
                        continue;
                    }
                    if w.acc[j] == 0.0 {
                        w.touched.push(j as u32);
                    }
                    w.acc[j] += s.weight * wk;
                }
                continue;
            }
            let Some((leaf, shape)) = self.elements.shape_at(s.triangle as usize, s.point) else {
                continue;
            };
            let side = self.side_seen(s.triangle, s.direction) as usize;
            if leaf & CONSTANT_BIT != 0 {
                let k = 2 * (leaf & !CONSTANT_BIT) as usize + side;
                if w.const_acc[k] == 0.0 {
                    w.touched_consts.push(k as u32);
                }
                w.const_acc[k] += s.weight;
            } else {
                let k = 2 * leaf as usize + side;
                let a = &mut w.cell_acc[k];
                if a.iter().all(|&x| x == 0.0) {
                    w.touched_cells.push(k as u32);
                }
                for (x, y) in a.iter_mut().zip(shape) {
                    *x += s.weight * y;
                }
            }
        }
        // ... → node sides. Everything in order of first touch (the same at
        // any thread count); a sum that came back to exactly 0 may be listed
        // twice, harmlessly.
        let elements = &self.elements;
        let (acc, touched) = (&mut w.acc, &mut w.touched);
        let mut add = |point: u32, side: u32, value: f64| {
            if value == 0.0 {
                return;
            }
            elements.for_each_unknown_of(point, |u, wu| {
                let j = (2 * u + side) as usize;
                if acc[j] == 0.0 {
                    touched.push(j as u32);
                }
                acc[j] += wu * value;
            })
        };
        for &k in &w.touched_consts {
            let v = std::mem::take(&mut w.const_acc[k as usize]);
            add(k / 2, k % 2, v);
        }
        w.touched_consts.clear();
        for &k in &w.touched_cells {
            let a = std::mem::take(&mut w.cell_acc[k as usize]);
            elements.for_each_point(k / 2, &a, |p, v| add(p, k % 2, v));
        }
        w.touched_cells.clear();
        let row: Row = w
            .touched
            .iter()
            .map(|&j| (j, std::mem::take(&mut w.acc[j as usize])))
            .filter(|e| e.1 != 0.0)
            .collect();
        w.touched.clear();
        (row, near_ground)
    }

    /// The side (canonical numbering) of scene triangle `tri` seen along
    /// `direction`.
    #[inline]
    fn side_seen(&self, tri: u32, direction: DVec3) -> u32 {
        ((direction.dot(self.crosses[tri as usize]) > 0.0) != self.elements.flipped[tri as usize])
            as u32
    }

    /// Exitance (lm/m²) per node side (index 2·node + side).
    pub fn exitance(&self) -> &[f64] {
        &self.exitance
    }

    /// Direct illuminance (lux) per node side.
    pub fn direct(&self) -> &[f64] {
        &self.direct
    }

    /// The nodes (unknowns): where each was solved, its canonical normal
    /// (side 0 faces it) and the area it stands for.
    pub fn nodes(&self) -> &[Node] {
        &self.elements.nodes
    }

    pub fn node_count(&self) -> usize {
        self.elements.nodes.len()
    }
}

/// What the corners of a ground cell say about the sun.
enum CellSun {
    /// All corners that count agree: lit or not.
    Agreed(bool),
    /// A shadow's edge crosses the cell.
    Mixed,
}

impl Radiosity {
    /// The sun at the corners (with non-zero `weights`) of a ground cell;
    /// `None` without sun.
    fn cell_sun(&self, weights: &[(u32, f64); 4]) -> Option<CellSun> {
        self.sun?;
        let mut corners = weights
            .iter()
            .filter(|e| e.1 > 0.0)
            .map(|&(k, _)| self.ground_sun[k as usize] > 0.0);
        let first = corners.next()?;
        Some(if corners.all(|lit| lit == first) {
            CellSun::Agreed(first)
        } else {
            CellSun::Mixed
        })
    }

    /// The direct sun (lux) on the ground at `point`, by a shadow ray.
    fn exact_ground_sun(&self, scene: &Scene, point: DVec3) -> f64 {
        let Some((dir, e_h)) = self.sun else {
            return 0.0;
        };
        let origin = point + DVec3::Z * crate::bands::SURFACE_OFFSET_M;
        e_h * scene.transmittance_to_infinity(origin, dir)
    }
}

impl SurfaceLuminance for Radiosity {
    fn luminance_cd_m2(&self, triangle: u32, point: DVec3, towards_viewer: DVec3) -> f64 {
        let side = self.side_seen(triangle, towards_viewer);
        let mut m = 0.0;
        if let Some((leaf, w)) = self.elements.shape_at(triangle as usize, point) {
            self.elements.for_each_point(leaf, &w, |q, wq| {
                m += wq * self.point_exitance[(2 * q + side) as usize]
            });
        }
        // Quadratics may undershoot a little next to a sharp change.
        m.max(0.0) / std::f64::consts::PI
    }

    /// Bilinear in the ground's nodes, but where the sun reaches some
    /// corners of the cell and not others (a shadow's edge crosses it), the
    /// direct sun is the exact one, by a shadow ray from `point`.
    fn ground_luminance_cd_m2(&self, scene: &Scene, point: DVec3) -> Option<f64> {
        let weights = self.ground.as_ref()?.weights(point.x, point.y)?;
        let base = 2 * self.elements.nodes.len();
        let m_at = |k: u32| self.exitance[base + 2 * k as usize];
        let m: f64 = match self.cell_sun(&weights) {
            Some(CellSun::Mixed) => {
                let diffuse: f64 = weights
                    .iter()
                    .map(|&(k, w)| w * (m_at(k) - self.ground_sun[k as usize]))
                    .sum();
                diffuse + scene.ground_reflectance() * self.exact_ground_sun(scene, point)
            }
            _ => weights.iter().map(|&(k, w)| w * m_at(k)).sum(),
        };
        Some(m.max(0.0) / std::f64::consts::PI)
    }

    fn ground_sun_visible(&self, scene: &Scene, point: DVec3) -> Option<bool> {
        // Without sun nothing to split: decided before any lookup (the
        // kernel asks at every probe of every ground run).
        self.sun?;
        let weights = self.ground.as_ref()?.weights(point.x, point.y)?;
        match self.cell_sun(&weights)? {
            CellSun::Agreed(lit) => Some(lit),
            CellSun::Mixed => Some(self.exact_ground_sun(scene, point) > 0.0),
        }
    }

    fn lights_ground(&self) -> bool {
        self.ground.is_some()
    }
}
