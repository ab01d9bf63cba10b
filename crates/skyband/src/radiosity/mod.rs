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
//! computed ([`crate::geometry::closed`]), nor are the parts of faces inside or against
//! other solids (a fin's back against its wall, a fin's side where a slab
//! runs through it: [`buried`]).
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
//! patch_size = 0.5        # metres, optional (default: a tenth of the
//!                         # diagonal of each surface's neighbourhood)
//! ```

mod adjacency;
pub mod buried;
pub(crate) mod cell_kernel;
pub mod ground;
pub(crate) mod ground_sun;
pub mod junctions;
mod line_index;
pub mod neighbourhoods;
pub mod patches;
mod piece_field;
pub mod proximity;
pub mod regions;
mod shadow_lines;
mod sub_cells;
pub mod transport;

use glam::DVec3;
use rayon::prelude::*;

use crate::bands::{
    BandSettings, PieceLuminance, SkyView, SunEdge, SurfaceLuminance, SurfaceSample, GROUND_SAMPLE,
};
use crate::{Daylight, Evaluator, Scene};
use adjacency::LeafNeighbours;
pub use ground::{GroundField, GroundModel};
use ground_sun::{CellSun, GroundSun};
use neighbourhoods::Neighbourhoods;
use patches::{Elements, Node, Sizing, CONSTANT_BIT};
use piece_field::{MixedSun, PieceField};
use shadow_lines::{surface_ray, CellShadow, ShadowLines, SunCell};

/// Gauss–Seidel stops when no exitance changes by more than this fraction
/// of the largest exitance.
pub const SOLVER_TOLERANCE: f64 = 1e-9;
/// Sub-cells per side of an element cell that a shadow's edge crosses, in
/// an annual hour (225 a cell; at most 255, a sub-cell's index is a byte):
/// when they were sampled at their centres, on the CIE 171 room's 1.3 m
/// cells 4 left the hourly sun patches 20 % from the single-instant runs,
/// 12 and 15 about 11 %; their means along lines
/// (`radiosity/sub_cells.rs`) leave far less.
pub const CELL_SUN_SUBSAMPLES: usize = 15;
/// Safety limit on solver sweeps (reached only with reflectances near 1).
pub const SOLVER_MAX_SWEEPS: usize = 10_000;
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
/// The ground's cells are split while a surface standing on them or
/// close above them is narrower than their size over this fraction: they
/// end a quarter of a fin's width across. At 0.5 the finned façade's
/// ground light on its wall 0.3 m up was 1.2 % high next to a fin, at 0.25
/// within 0.25 % (`tests/ground.rs`); walls as wide as they are high, whose
/// ground the base grid follows, split nothing (docs/validation.md, "What
/// the walls' lowest metre was missing").
const GROUND_CELL_PER_WIDTH: f64 = 0.25;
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
    /// The direct sun on the lit ground, per unknown and per cell, where
    /// the solve has a sun.
    ground_sun: Option<GroundSun>,
    /// ρ × the direct sun (lux) per grid point side (2·point + side), where
    /// the solve has a sun: where a cell's points disagree about the sun (a
    /// shadow's edge crosses it), the final gather takes the exact sun
    /// instead of its interpolation.
    point_sun: Vec<f64>,
    /// The sun's direction and direct normal illuminance (lux).
    sun_normal: Option<(DVec3, f64)>,
    /// What stands between the sun and each cell side whose points
    /// disagree about the sun, cast onto the cell: where runs over it are
    /// split.
    shadow_lines: ShadowLines,
    /// Luminous reflectance per scene triangle.
    triangle_rho: Vec<f64>,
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
    /// The final gather takes the exact sun where a shadow's edge crosses
    /// a cell (the daylight's own direct light only).
    exact_sun: bool,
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
    /// Solves the interreflection of `scene` under `daylight` (direct light
    /// from its sky, ground and sun), with elements of `patch_size_m` (by
    /// default each surface's neighbourhood's, [`neighbourhoods`]) and
    /// the form-factor preset of `bands` ([`BandSettings::for_form_factors`]).
    /// `progress(finished, total)` reports kernel runs (one per node side)
    /// from worker threads.
    pub fn solve(
        scene: &Scene,
        daylight: &Daylight,
        patch_size_m: Option<f64>,
        bands: BandSettings,
        ground: GroundModel,
        progress: Progress<'_>,
    ) -> Radiosity {
        let lit = Lighting {
            daylight,
            direct: &|_, _, parts_lux| parts_lux,
            closed_shells_dark: true,
            ground,
            exact_sun: true,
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
        patch_size_m: Option<f64>,
        bands: BandSettings,
        direct: &(dyn Fn(DVec3, DVec3, f64) -> f64 + Sync),
    ) -> Radiosity {
        let lit = Lighting {
            daylight,
            direct,
            closed_shells_dark: false,
            ground: GroundModel::Uniform,
            exact_sun: false,
        };
        Self::solve_lit(scene, patch_size_m, bands, &lit, &|_, _| {})
    }

    fn solve_lit(
        scene: &Scene,
        patch_size_m: Option<f64>,
        bands: BandSettings,
        lit: &Lighting<'_>,
        progress: Progress<'_>,
    ) -> Radiosity {
        let mut rad = Self::elements_of(scene, patch_size_m, lit.closed_shells_dark, lit.ground);
        let sun_patches = lit.exact_sun
            && lit
                .daylight
                .sun()
                .is_some_and(|s| s.horizontal_illuminance_lux() > 0.0);
        let evaluator =
            Evaluator::new(scene, lit.daylight).with_bands(bands.for_form_factors(sun_patches));
        if lit.exact_sun {
            rad.light_surface_sun(scene, &evaluator);
        }
        rad.light_ground_sun(scene, &evaluator);
        let rows: Vec<(f64, Row)> = rad.map_rows(progress, |rad, r, w| {
            rad.row(&evaluator, r, lit.direct, w, None)
        });
        rad.kernel_runs = rows
            .iter()
            .filter(|r| r.0 != 0.0 || !r.1.is_empty())
            .count();
        rad.direct = rows.iter().map(|r| r.0).collect();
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

    /// The elements of `scene` (cells sized by `patch_size_m`, or by each
    /// surface's neighbourhood, refined where other surfaces come close)
    /// and, for a lit ground, its grid, with nothing solved yet.
    fn elements_of(
        scene: &Scene,
        patch_size_m: Option<f64>,
        closed_shells_dark: bool,
        ground: GroundModel,
    ) -> Radiosity {
        let tris = scene.triangles();
        let opaque = scene.opaque();
        let shells = scene.shells();
        let inside: Vec<Option<bool>> = if closed_shells_dark {
            shells
                .iter()
                .map(|s| s.map(|s| s.front_is_inside))
                .collect()
        } else {
            vec![None; tris.len()]
        };
        let hoods = Neighbourhoods::new(scene, patch_size_m);
        let sizing = |t: usize| Sizing {
            patch_size_m: hoods.patch_size_m(t),
            max_level: MAX_REFINEMENT,
            constant_area_fraction: CONSTANT_AREA_FRACTION,
            max_cells: MAX_DIVISIONS,
        };
        let solids = buried::Solids::new(scene, shells);
        let mut elements = Elements::new(tris, opaque, &inside, &sizing, Some(&solids));
        buried::unbury_constants(&mut elements, &solids);
        Self::refine(scene, &mut elements);
        elements.finish();
        let ground = match ground {
            GroundModel::Lit => GroundField::new(scene, hoods.list(), &|corners| {
                Self::ground_cell_near(scene, &elements, corners)
            }),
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
        let nodes = (0..ground.len())
            .map(|k| rho_g * evaluator.direct_sun_lux(ground.point(k), DVec3::Z))
            .collect();
        let sun = (sun.position.direction(), sun.horizontal_illuminance_lux());
        self.ground_sun = Some(GroundSun::new(scene, ground, sun, nodes));
    }

    /// ρ × the direct sun at every grid point side of the elements, for the
    /// final gather's exact sun where a shadow's edge crosses a cell.
    fn light_surface_sun(&mut self, scene: &Scene, evaluator: &Evaluator<'_>) {
        let Some(sun) = evaluator.daylight().sun() else {
            return;
        };
        let rho = self.reflectances(scene);
        let node_sun: Vec<f64> = (0..2 * self.elements.nodes.len())
            .map(|r| {
                if self.is_inside(r) {
                    return 0.0;
                }
                let (c, n) = self.node_side(r);
                rho[r] * evaluator.direct_sun_lux(c, n)
            })
            .collect();
        self.point_sun = self.elements.point_values(&node_sun);
        let dir = sun.position.direction();
        self.sun_normal = Some((dir, sun.direct_normal_illuminance_lux));
        self.shadow_lines = ShadowLines::new(scene, dir, &self.sun_cells(dir));
        let materials = scene.materials();
        self.triangle_rho = scene
            .triangles()
            .iter()
            .map(|t| materials[t.material as usize].reflectance_luminous())
            .collect();
    }

    /// The direct sun (lux) on triangle `tri` at `point` of cell side
    /// `cell_side`, on the side facing `-towards_viewer`: from what is cast
    /// onto the cell, or by a shadow ray.
    fn exact_surface_sun(
        &self,
        scene: &Scene,
        tri: u32,
        point: DVec3,
        towards_viewer: DVec3,
        cell_side: u32,
    ) -> f64 {
        let Some((dir, dni)) = self.sun_normal else {
            return 0.0;
        };
        let n = self.side_normal(tri, towards_viewer);
        let e = dni * n.dot(dir).max(0.0);
        if e <= 0.0 {
            return 0.0;
        }
        let ray = surface_ray(scene, n, dir);
        let v = self
            .shadow_lines
            .sun_at(cell_side, point, n, &ray)
            .unwrap_or_else(|| ray(point));
        e * v
    }

    /// The direct sun (lux) on the side of triangle `tri` facing
    /// `-towards_viewer` where nothing shades it.
    fn surface_sun_lux(&self, tri: u32, towards_viewer: DVec3) -> f64 {
        let Some((dir, dni)) = self.sun_normal else {
            return 0.0;
        };
        dni * self.side_normal(tri, towards_viewer).dot(dir).max(0.0)
    }

    /// The unit normal of the side of triangle `tri` that faces the viewer
    /// (against the viewing direction `towards_viewer`).
    fn side_normal(&self, tri: u32, towards_viewer: DVec3) -> DVec3 {
        let cross = self.crosses[tri as usize];
        if towards_viewer.dot(cross) > 0.0 {
            -cross
        } else {
            cross
        }
        .normalize()
    }

    /// The interpolated exitance (lm/m²) of triangle `tri` at `point` on
    /// side `side`, and, where a shadow's edge crosses the cell, the
    /// interpolated ρ × sun and the cell side.
    fn interpolated(&self, tri: u32, point: DVec3, side: u32) -> (f64, Option<(f64, u32)>) {
        let Some((leaf, w)) = self.elements.shape_at(tri as usize, point) else {
            return (0.0, None);
        };
        let field = |values: &[f64]| {
            let mut v = 0.0;
            self.elements.for_each_point(leaf, &w, |q, wq| {
                v += wq * values[(2 * q + side) as usize];
            });
            v
        };
        // Before the solve (the rows' sun excess) there is no exitance yet.
        let m = if self.point_exitance.is_empty() {
            0.0
        } else {
            field(&self.point_exitance)
        };
        let cell_side = 2 * leaf + side;
        let mixed = !self.point_sun.is_empty()
            && leaf & CONSTANT_BIT == 0
            && self.shadow_lines.has(cell_side);
        (m, mixed.then(|| (field(&self.point_sun), cell_side)))
    }

    /// The field of leaf `leaf` of triangle `tri` on the side facing
    /// `-towards_viewer` ([`PieceField`]), where it stands for
    /// [`SurfaceLuminance::luminance_cd_m2`] over a piece of a run in the
    /// leaf: after the solve, and in a cell a shadow's edge crosses only
    /// where the piece's sun is known.
    fn piece_field(
        &self,
        tri: u32,
        leaf: u32,
        towards_viewer: DVec3,
        sun_transmittance: Option<f64>,
    ) -> Option<PieceField> {
        if self.point_exitance.is_empty() {
            return None;
        }
        let map = self.elements.leaf_map(tri as usize, leaf)?;
        let side = self.side_seen(tri, towards_viewer);
        let values = |of: &[f64]| {
            let mut v = [0.0; 9];
            for (slot, &q) in v.iter_mut().zip(self.elements.leaf_points(leaf)) {
                *slot = of[(2 * q + side) as usize];
            }
            v
        };
        let cell_side = 2 * leaf + side;
        let sun = if !self.point_sun.is_empty() && self.shadow_lines.has(cell_side) {
            let exact = sun_transmittance? * self.surface_sun_lux(tri, towards_viewer);
            Some(MixedSun {
                sun_lm_m2: values(&self.point_sun),
                exact_sun_lm_m2: self.triangle_rho[tri as usize] * exact,
            })
        } else {
            None
        };
        Some(PieceField {
            map,
            exitance_lm_m2: values(&self.point_exitance),
            sun,
        })
    }

    /// The element cell side (2·leaf + side) a surface sample falls in,
    /// and its shape weights there (as [`Elements::shape_at`]); `None` on
    /// the ground and on constant elements.
    pub(crate) fn sample_cell(&self, s: &SurfaceSample) -> Option<(u32, [f64; 9])> {
        if s.triangle == GROUND_SAMPLE {
            return None;
        }
        let (leaf, w) = self.elements.shape_at(s.triangle as usize, s.point)?;
        (leaf & CONSTANT_BIT == 0).then(|| (2 * leaf + self.side_seen(s.triangle, s.direction), w))
    }

    /// Whether the points of cell side `cell_side` disagree about the sun
    /// in `point_sun` (ρ × sun per grid point side): a shadow's edge
    /// crosses the cell.
    pub(crate) fn cell_sun_mixed(&self, point_sun: &[f64], cell_side: u32) -> bool {
        let (leaf, side) = (cell_side / 2, cell_side % 2);
        let pts = self.elements.leaf_points(leaf);
        let value = |q: &u32| point_sun[(2 * q + side) as usize];
        pts.iter().any(|q| value(q) > 0.0) && pts.iter().any(|q| value(q) <= 0.0)
    }

    /// The leaf cells that share a grid point with each leaf.
    pub(crate) fn leaf_neighbours(&self) -> LeafNeighbours {
        LeafNeighbours::new(&self.elements)
    }

    /// The leaf cell sides the sun (unit direction `sun`) faces, outside
    /// closed shells, in ascending order, with their geometry and whether
    /// their points disagree about the sun.
    fn sun_cells(&self, sun: DVec3) -> Vec<SunCell> {
        let mut out = Vec::new();
        for leaf in self.elements.leaves() {
            let (triangles, normal, outside) = self.elements.cell_geometry(leaf);
            for side in 0..2u32 {
                let normal = if side == 0 { normal } else { -normal };
                if !outside[side as usize] || normal.dot(sun) <= 0.0 {
                    continue;
                }
                let cell_side = 2 * leaf + side;
                out.push(SunCell {
                    cell_side,
                    triangles: triangles.clone(),
                    normal,
                    points_disagree: self.cell_sun_mixed(&self.point_sun, cell_side),
                });
            }
        }
        out.sort_by_key(|c| c.cell_side);
        out
    }

    /// Leaf cell `leaf`'s corner o and sides u, v (p = o + x·u + y·v, x, y
    /// in [0, 1], x + y ≤ 1 for a triangle), and whether it is a
    /// parallelogram: the frame of its regular split into sub-cells.
    pub(crate) fn cell_frame(&self, leaf: u32) -> (DVec3, DVec3, DVec3, bool) {
        let pts = self.elements.leaf_points(leaf);
        let at = |k: usize| self.elements.points[pts[k] as usize].point;
        let quad = pts.len() == 9;
        let far = if quad { at(3) } else { at(2) };
        (at(0), at(1) - at(0), far - at(0), quad)
    }

    /// The [`CELL_SUN_SUBSAMPLES`]² points that stand for equal parts of a
    /// cell (the centres of a regular split of it), in a fixed order.
    pub(crate) fn cell_sub_points(&self, cell_side: u32) -> Vec<DVec3> {
        let (o, u, v, quad) = self.cell_frame(cell_side / 2);
        let n = CELL_SUN_SUBSAMPLES;
        let mut out = Vec::with_capacity(n * n);
        if quad {
            for i in 0..n * n {
                let (a, b) = ((i % n) as f64 + 0.5, (i / n) as f64 + 0.5);
                out.push(o + u * (a / n as f64) + v * (b / n as f64));
            }
        } else {
            for a in 0..n {
                for b in 0..n - a {
                    let up = (a as f64 + 1.0 / 3.0, b as f64 + 1.0 / 3.0);
                    out.push(o + u * (up.0 / n as f64) + v * (up.1 / n as f64));
                    if a + b + 1 < n {
                        let down = (a as f64 + 2.0 / 3.0, b as f64 + 2.0 / 3.0);
                        out.push(o + u * (down.0 / n as f64) + v * (down.1 / n as f64));
                    }
                }
            }
        }
        out
    }

    /// The coordinates along leaf cell `leaf`'s sides, for locating points
    /// in its regular split (the parts in [`Self::cell_sub_points`]'
    /// order).
    pub(crate) fn cell_coordinates(&self, leaf: u32) -> CellCoordinates {
        let (o, u, v, quad) = self.cell_frame(leaf);
        let (d11, d12, d22) = (u.dot(u), u.dot(v), v.dot(v));
        CellCoordinates {
            o,
            u,
            v,
            quad,
            gram: (d11, d12, d22),
            inv: 1.0 / (d11 * d22 - d12 * d12),
        }
    }

    /// ρ × the exact mean sun (lux) over each sub-cell (in the order of
    /// [`Self::cell_sub_points`]) for the sun along `direction` with direct
    /// normal illuminance `dni_lux`, where a shadow's edge crosses cell side
    /// `cell_side`: where its points disagree in `point_sun` or what is
    /// cast onto it varies over it ([`CellShadow::of`]); `None` where the
    /// sun is the same all over the cell.
    pub(crate) fn cell_sub_suns(
        &self,
        scene: &Scene,
        (direction, dni_lux): (DVec3, f64),
        cell_side: u32,
        rho: f64,
        point_sun: &[f64],
    ) -> Option<Vec<f64>> {
        let (leaf, side) = (cell_side / 2, cell_side % 2);
        let (triangles, normal, _) = self.elements.cell_geometry(leaf);
        let normal = if side == 0 { normal } else { -normal };
        let e = rho * dni_lux * normal.dot(direction).max(0.0);
        if e <= 0.0 {
            return None;
        }
        let cell = SunCell {
            cell_side,
            triangles,
            normal,
            points_disagree: self.cell_sun_mixed(point_sun, cell_side),
        };
        let shadow = CellShadow::of(scene, direction, &cell)?;
        let ray = surface_ray(scene, normal, direction);
        let frame = self.cell_frame(leaf);
        let means = sub_cells::mean_sun(frame, CELL_SUN_SUBSAMPLES, &mut |from, to, piece| {
            shadow.pieces(from, to, normal, &ray, &mut |start, tau, _| {
                piece(start, tau)
            });
        });
        Some(means.into_iter().map(|t| e * t).collect())
    }

    /// The cell's own quadratic (its shape functions) nearest, in least
    /// squares, to `values` at `points` (the cell side's
    /// [`Self::cell_sub_points`], equal parts of it): its values at the
    /// cell's points, in [`Elements::leaf_points`] order. The fit keeps the
    /// field's integral over the cell, and a viewer's gather of it is exact
    /// from the viewer's shape moments.
    pub(crate) fn cell_fit(&self, cell_side: u32, points: &[DVec3], values: &[f64]) -> [f64; 9] {
        let leaf = cell_side / 2;
        let n = self.elements.leaf_points(leaf).len();
        let tri = self.elements.cell_triangle(leaf) as usize;
        let mut a = [[0.0; 9]; 9];
        let mut b = [0.0; 9];
        for (&q, &f) in points.iter().zip(values) {
            let Some((l, w)) = self.elements.shape_at(tri, q) else {
                continue;
            };
            if l != leaf {
                continue;
            }
            for i in 0..n {
                b[i] += w[i] * f;
                for j in 0..n {
                    a[i][j] += w[i] * w[j];
                }
            }
        }
        solve_small(&mut a, &mut b, n);
        b
    }

    /// The scene triangle of cell side `cell_side`'s domain.
    pub(crate) fn cell_triangle(&self, cell_side: u32) -> u32 {
        self.elements.cell_triangle(cell_side / 2)
    }

    /// [`Self::cell_sub_points`] of every cell (indexed by leaf).
    pub(crate) fn all_cell_sub_points(&self) -> Vec<Vec<DVec3>> {
        (0..self.elements.cell_count() as u32)
            .map(|leaf| {
                if self.elements.cells[leaf as usize].children == patches::NO_CHILD {
                    self.cell_sub_points(2 * leaf)
                } else {
                    Vec::new()
                }
            })
            .collect()
    }

    /// The field `point_sun` (per grid point side) at the points of cell
    /// side `cell_side`, in [`Elements::leaf_points`] order (zero beyond a
    /// triangle's six).
    pub(crate) fn cell_point_values(&self, point_sun: &[f64], cell_side: u32) -> [f64; 9] {
        let (leaf, side) = (cell_side / 2, cell_side % 2);
        let mut out = [0.0; 9];
        for (o, &q) in out.iter_mut().zip(self.elements.leaf_points(leaf)) {
            *o = point_sun[(2 * q + side) as usize];
        }
        out
    }

    /// Per grid point side, the field of the node-side `values` (index
    /// 2·node + side; the ground's ignored).
    pub(crate) fn point_values_of(&self, values: &[f64]) -> Vec<f64> {
        self.elements.point_values(values)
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
                            &elements.outline,
                            &elements.widths_m,
                            own,
                            part,
                            normal,
                            lit,
                            PROXIMITY_FRACTION * size,
                            (PROXIMITY_MIN_WIDTH * size, f64::INFINITY),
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

    /// Whether a ground cell (its corners as [`GroundField`] orders them)
    /// has a surface standing on it or the outline of one close above it
    /// (the surfaces' test, [`proximity::neighbours_within`]) that is
    /// narrower than [`GROUND_CELL_PER_WIDTH`] cells: the ground's light
    /// changes there on the scale of that surface (the shadows of a
    /// façade's fins on the ground in front of it). The base grid already
    /// follows a wall as wide as it is high (docs/method.md, "The ground as
    /// it is lit").
    fn ground_cell_near(scene: &Scene, elements: &Elements, [a, b, c, d]: [DVec3; 4]) -> bool {
        let size = (d - a).length();
        [[a, b, d], [a, d, c]].iter().any(|&part| {
            let (touching, near) = proximity::neighbours_within(
                scene,
                &elements.outline,
                &elements.widths_m,
                &[],
                part,
                DVec3::Z,
                [true, false],
                PROXIMITY_FRACTION * size,
                (PROXIMITY_MIN_WIDTH * size, size / GROUND_CELL_PER_WIDTH),
            );
            touching || near
        })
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
            None => evaluator.surface_samples_split(c, n, &mut samples, self),
        };
        let (row, near_ground) = self.gather(&samples, w);
        // The ground near the scene is unknowns of the row: only the far
        // ground stays uniform light.
        if let Some(view) = open {
            view.ground_factor -= near_ground;
        }
        let kernel = parts.sky_lux + parts.ground_lux
            - evaluator.ground_luminance_cd_m2() * near_ground
            + evaluator.direct_sun_lux(c, n)
            + self.sun_excess_lux(evaluator.scene(), &samples);
        let e0 = direct(c, n, kernel);
        w.samples = samples;
        (e0, row)
    }

    /// What the sun reflected by the surfaces the `samples` see gives beyond
    /// its interpolation, where a shadow's edge crosses their cells (lux;
    /// zero before [`Self::light_surface_sun`]): the first reflection of a
    /// sun patch is then exact at the node, however coarse its elements.
    fn sun_excess_lux(&self, scene: &Scene, samples: &[SurfaceSample]) -> f64 {
        if self.point_sun.is_empty() {
            return 0.0;
        }
        let mut excess = self.ground_sun_excess(scene, samples);
        for s in samples.iter().filter(|s| s.triangle != GROUND_SAMPLE) {
            let side = self.side_seen(s.triangle, s.direction);
            if let (_, Some((sun, cell_side))) = self.interpolated(s.triangle, s.point, side) {
                let exact = self.triangle_rho[s.triangle as usize]
                    * self.exact_surface_sun(scene, s.triangle, s.point, s.direction, cell_side);
                excess += s.weight * (exact - sun);
            }
        }
        excess / std::f64::consts::PI
    }

    /// [`Self::sun_excess_lux`] of the samples on the lit ground (times π):
    /// in cells a shadow's edge crosses, the exact ρ_g E_sun at each sample
    /// beyond its bilinear interpolation.
    fn ground_sun_excess(&self, scene: &Scene, samples: &[SurfaceSample]) -> f64 {
        let (Some(ground), Some(sun)) = (&self.ground, &self.ground_sun) else {
            return 0.0;
        };
        let rho_g = scene.ground_reflectance();
        samples
            .iter()
            .filter(|s| s.triangle == GROUND_SAMPLE)
            .filter_map(|s| {
                let (cell, weights) = ground.cell_weights(s.point.x, s.point.y)?;
                (sun.cell(cell) == CellSun::Mixed).then(|| {
                    s.weight
                        * (rho_g * sun.exact_lux(scene, cell, s.point) - sun.interpolated(&weights))
                })
            })
            .sum()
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

impl SurfaceLuminance for Radiosity {
    fn luminance_cd_m2(
        &self,
        scene: &Scene,
        triangle: u32,
        point: DVec3,
        towards_viewer: DVec3,
        sun_transmittance: Option<f64>,
    ) -> f64 {
        let side = self.side_seen(triangle, towards_viewer);
        let m = match self.interpolated(triangle, point, side) {
            (m, None) => m,
            // A shadow's edge crosses the cell: the diffuse part
            // interpolated, the sun exact.
            (m, Some((sun, cell_side))) => {
                let exact = match sun_transmittance {
                    Some(t) => t * self.surface_sun_lux(triangle, towards_viewer),
                    None => {
                        self.exact_surface_sun(scene, triangle, point, towards_viewer, cell_side)
                    }
                };
                (m - sun).max(0.0) + self.triangle_rho[triangle as usize] * exact
            }
        };
        // Quadratics may undershoot a little next to a sharp change.
        m.max(0.0) / std::f64::consts::PI
    }

    /// Over a piece in one leaf cell, the field of that cell's points set
    /// up once (`radiosity/piece_field.rs`); elsewhere, and at points the
    /// field does not hold, [`Self::luminance_cd_m2`] at each point.
    fn with_piece_luminance(
        &self,
        scene: &Scene,
        triangle: u32,
        towards_viewer: DVec3,
        sun_transmittance: Option<f64>,
        cell: Option<u32>,
        f: &mut dyn FnMut(&PieceLuminance<'_>),
    ) {
        let per_point = |point: DVec3, towards: DVec3| {
            self.luminance_cd_m2(scene, triangle, point, towards, sun_transmittance)
        };
        match cell
            .and_then(|leaf| self.piece_field(triangle, leaf, towards_viewer, sun_transmittance))
        {
            Some(field) => f(&|point, towards| {
                field
                    .luminance_cd_m2(point)
                    .unwrap_or_else(|| per_point(point, towards))
            }),
            None => f(&per_point),
        }
    }

    /// In a cell a shadow's edge crosses, the pieces between the segment's
    /// crossings with the outlines of what the sun casts onto the cell
    /// (`radiosity/shadow_lines.rs`), each piece's sun from the casts.
    fn surface_sun_pieces(
        &self,
        scene: &Scene,
        triangle: u32,
        from: DVec3,
        to: DVec3,
        towards_viewer: DVec3,
        cell: Option<u32>,
        piece: &mut dyn FnMut(f64, f64, Option<SunEdge>),
    ) {
        let Some((dir, _)) = self.sun_normal else {
            return;
        };
        let Some(leaf) = cell.or_else(|| {
            self.elements
                .shape_at(triangle as usize, 0.5 * (from + to))
                .map(|(leaf, _)| leaf)
        }) else {
            return;
        };
        if leaf & CONSTANT_BIT != 0 {
            return;
        }
        let side = self.side_seen(triangle, towards_viewer);
        let n = self.side_normal(triangle, towards_viewer);
        let ray = surface_ray(scene, n, dir);
        let cell_side = 2 * leaf + side;
        self.shadow_lines
            .pieces(cell_side, from, to, n, &ray, &mut |l, sun, edge| {
                let edge = (edge != shadow_lines::NO_EDGE).then_some(SunEdge { cell_side, edge });
                piece(l, sun, edge)
            });
    }

    fn sun_edge_corners(&self, cell_side: u32, corner: &mut dyn FnMut(DVec3)) {
        self.shadow_lines.corners(cell_side, corner);
    }

    fn has_surface_sun(&self) -> bool {
        !self.point_sun.is_empty() && self.sun_normal.is_some()
    }

    fn cell_pieces(&self, triangle: u32, from: DVec3, to: DVec3, piece: &mut dyn FnMut(f64, u32)) {
        self.elements
            .cell_pieces(triangle as usize, from, to, piece);
    }

    /// Bilinear in the ground's nodes, but in a cell a shadow's edge
    /// crosses the direct sun is the exact one, from what the sun casts
    /// onto the cell (`radiosity/ground_sun.rs`).
    fn ground_luminance_cd_m2(&self, scene: &Scene, point: DVec3) -> Option<f64> {
        let (cell, weights) = self.ground.as_ref()?.cell_weights(point.x, point.y)?;
        let base = 2 * self.elements.nodes.len();
        let m: f64 = weights
            .iter()
            .map(|&(k, w)| w * self.exitance[base + 2 * k as usize])
            .sum();
        let m = match &self.ground_sun {
            Some(sun) if sun.cell(cell) == CellSun::Mixed => {
                m - sun.interpolated(&weights)
                    + scene.ground_reflectance() * sun.exact_lux(scene, cell, point)
            }
            _ => m,
        };
        Some(m.max(0.0) / std::f64::consts::PI)
    }

    fn ground_sun_visible(&self, scene: &Scene, point: DVec3) -> Option<bool> {
        // Without sun nothing to split: decided before any lookup (the
        // kernel asks at every probe of every ground run).
        let sun = self.ground_sun.as_ref()?;
        let (cell, _) = self.ground.as_ref()?.cell_weights(point.x, point.y)?;
        match sun.cell(cell) {
            CellSun::Lit => Some(true),
            CellSun::Shaded => Some(false),
            CellSun::Mixed => Some(sun.exact_lux(scene, cell, point) > 0.0),
        }
    }

    fn lights_ground(&self) -> bool {
        self.ground.is_some()
    }
}

/// Solves the n × n system `a x = b` (n ≤ 9, symmetric positive definite
/// here) by Gaussian elimination with partial pivoting; `b` becomes x.
fn solve_small(a: &mut [[f64; 9]; 9], b: &mut [f64; 9], n: usize) {
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap_or(k);
        a.swap(k, p);
        b.swap(k, p);
        if a[k][k] == 0.0 {
            continue;
        }
        let (pivot, pivot_b) = (a[k], b[k]);
        for (row, bi) in a[k + 1..n].iter_mut().zip(&mut b[k + 1..n]) {
            let f = row[k] / pivot[k];
            for (x, p) in row[k..n].iter_mut().zip(&pivot[k..n]) {
                *x -= f * p;
            }
            *bi -= f * pivot_b;
        }
    }
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * b[j]).sum();
        b[k] = if a[k][k] == 0.0 {
            0.0
        } else {
            (b[k] - s) / a[k][k]
        };
    }
}

/// A cell's frame (corner `o`, sides `u`, `v`; a parallelogram when
/// `quad`, else the triangle x + y ≤ 1) ready to locate points in it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CellCoordinates {
    o: DVec3,
    u: DVec3,
    v: DVec3,
    quad: bool,
    /// u·u, u·v, v·v and the inverse of the Gram determinant.
    gram: (f64, f64, f64),
    inv: f64,
}

impl CellCoordinates {
    /// The cell's area (m²).
    pub(crate) fn area_m2(&self) -> f64 {
        self.u.cross(self.v).length() * if self.quad { 1.0 } else { 0.5 }
    }

    /// The coordinates (x, y) of `point` (in the cell's plane) along the
    /// cell's sides.
    fn at(&self, point: DVec3) -> (f64, f64) {
        let (d11, d12, d22) = self.gram;
        let (pu, pv) = ((point - self.o).dot(self.u), (point - self.o).dot(self.v));
        (
            (pu * d22 - pv * d12) * self.inv,
            (pv * d11 - pu * d12) * self.inv,
        )
    }

    /// The part of the cell's regular split that holds `point` (a point of
    /// the cell; one just outside counts in the nearest part).
    pub(crate) fn sub_cell_of(&self, point: DVec3) -> u8 {
        let (x, y) = self.at(point);
        sub_cell_index(x.max(0.0), y.max(0.0), self.quad)
    }

    /// [`Self::sub_cell_of`] for a point in the cell's plane, `None` where
    /// it lies outside the cell.
    pub(crate) fn sub_cell_holding(&self, point: DVec3) -> Option<u8> {
        let (x, y) = self.at(point);
        let inside = x >= 0.0
            && y >= 0.0
            && if self.quad {
                x <= 1.0 && y <= 1.0
            } else {
                x + y <= 1.0
            };
        inside.then(|| sub_cell_index(x, y, self.quad))
    }
}

/// The index of the part of a cell's regular split (of
/// [`CELL_SUN_SUBSAMPLES`] a side) at coordinates (x, y) ≥ 0 along its
/// sides, in [`Radiosity::cell_sub_points`]' order.
fn sub_cell_index(x: f64, y: f64, quad: bool) -> u8 {
    let n = CELL_SUN_SUBSAMPLES;
    let (x, y) = (x * n as f64, y * n as f64);
    let index = if quad {
        let (i, j) = ((x as usize).min(n - 1), (y as usize).min(n - 1));
        i + n * j
    } else {
        // Rows a of the split: up-triangles (a, b) for b < n − a, each
        // but the last followed by its down-triangle.
        let a = (x as usize).min(n - 1);
        let b = (y as usize).min(n - 1 - a);
        let down = x - a as f64 + (y - b as f64) > 1.0 && a + b + 1 < n;
        let row_start = a * (2 * n - a);
        row_start + 2 * b + usize::from(down)
    };
    index as u8
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Material;

    /// Over any leaf of a lit floor that a slab above shades in part, the
    /// field set up once per piece gives the luminance of the per-point
    /// path, in cells a shadow's edge crosses as elsewhere.
    #[test]
    fn a_piece_field_gives_the_per_point_luminance() {
        use crate::sky::{Normalisation, Sky, SkyModel};
        use crate::sun::{Sun, SunPosition};
        let mut b = Scene::builder();
        let m = b.material(Material::opaque("grey", 0.5));
        let v = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        b.triangle([v(0., 0., 0.), v(3., 0., 0.), v(3., 2., 0.)], m)
            .triangle([v(0., 0., 0.), v(3., 2., 0.), v(0., 2., 0.)], m)
            .triangle([v(0.5, 0.4, 1.), v(1.7, 0.4, 1.), v(1.7, 1.3, 1.)], m)
            .triangle([v(0.5, 0.4, 1.), v(1.7, 1.3, 1.), v(0.5, 1.3, 1.)], m);
        let scene = b.build().unwrap();
        let position = SunPosition::new(50.0, 200.0);
        let sky = Sky::new(
            SkyModel::cie_clear(position),
            Normalisation::ZenithLuminance(5000.0),
            None,
        )
        .unwrap();
        let sun = Sun {
            position,
            direct_normal_illuminance_lux: 60_000.0,
        };
        let daylight = Daylight::new(sky, Some(sun));
        let rad = Radiosity::solve(
            &scene,
            &daylight,
            Some(0.5),
            BandSettings::default().for_form_factors(true),
            GroundModel::Uniform,
            &|_, _| {},
        );
        let towards = -DVec3::Z;
        let (mut mixed, mut plain) = (0, 0);
        for a in 0..60 {
            for c in 0..40 {
                let p = v((a as f64 + 0.37) / 20.0, (c as f64 + 0.61) / 20.0, 0.0);
                let tri = if p.y < p.x * 2.0 / 3.0 { 0 } else { 1 };
                let (leaf, _) = rad.elements.shape_at(tri, p).expect("a lit floor");
                for tau in [0.0, 1.0] {
                    let field = rad
                        .piece_field(tri as u32, leaf, towards, Some(tau))
                        .expect("a field after the solve");
                    let got = field.luminance_cd_m2(p).expect("the point is in its leaf");
                    let want = rad.luminance_cd_m2(&scene, tri as u32, p, towards, Some(tau));
                    assert!(
                        (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                        "{p}: {got} {want}"
                    );
                    if field.sun.is_some() {
                        mixed += 1;
                    } else {
                        plain += 1;
                    }
                }
            }
        }
        assert!(mixed > 0 && plain > 0, "{mixed} {plain}");
    }

    /// Every sub-cell centre of every cell — of a rectangle's cells
    /// (parallelograms) and of a lone triangle's (triangles) — lies in its
    /// own sub-cell, and points nudged a little off it in any direction
    /// still do.
    #[test]
    fn a_sub_cells_centre_is_found_in_its_own_sub_cell() {
        let mut b = Scene::builder();
        let m = b.material(Material::opaque("grey", 0.5));
        let (p, q, r, s) = (
            DVec3::ZERO,
            DVec3::new(3.0, 0.0, 0.0),
            DVec3::new(3.0, 2.0, 0.0),
            DVec3::new(0.0, 2.0, 0.0),
        );
        b.triangle([p, q, r], m).triangle([p, r, s], m);
        b.triangle(
            [
                DVec3::new(0.0, 0.0, 1.0),
                DVec3::new(2.0, 0.3, 1.0),
                DVec3::new(0.7, 1.9, 1.0),
            ],
            m,
        );
        let scene = b.build().unwrap();
        let rad = Radiosity::elements_of(&scene, Some(0.5), false, GroundModel::Uniform);
        let (mut quads, mut triangles) = (0, 0);
        for leaf in rad.elements.leaves() {
            let centres = rad.cell_sub_points(2 * leaf);
            if rad.elements.leaf_points(leaf).len() == 9 {
                quads += 1;
            } else {
                triangles += 1;
            }
            // Well inside a sub-cell: a twentieth of the centres' spacing.
            let nudge = 0.05 * centres[0].distance(centres[1]);
            for (k, &c) in centres.iter().enumerate() {
                for d in [DVec3::ZERO, DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y] {
                    assert_eq!(
                        rad.cell_coordinates(leaf).sub_cell_of(c + nudge * d) as usize,
                        k,
                        "leaf {leaf}"
                    );
                }
            }
        }
        assert!(quads > 0 && triangles > 0, "{quads} {triangles}");
    }
}
