//! The ground as it is lit (docs/method.md, "The ground as it is lit").
//!
//! Near the scene the ground plane z = 0 is a field of the interreflection
//! like any surface: its exitance is bilinear on the cells of a tensor
//! grid, split where surfaces stand close, with nodes at their corners,
//! each lit by the sky and sun with the scene's shadows and by the light
//! the scene reflects onto it. Beyond the grid, where the scene no longer
//! matters, the ground is the uniform infinite plane (ρ_g E_h / π).
//!
//! The grid covers each neighbourhood's footprint widened by [`GroundField::reach`]
//! on every side: the distance beyond which the scene blocks less than
//! [`FAR_OBSTRUCTION`] of a ground point's sky (a wall of width W and height
//! H at distance d ≫ W, H has the configuration factor W H² / (2π d³) from
//! a horizontal point), and at least the shadow the scene casts with the
//! sun [`SHADOW_SUN_ALTITUDE_DEG`] above the horizon. Lines are
//! [`NEAR_SPACING_OF_PATCH`] of a patch apart over the footprint and grow
//! geometrically, by [`SPACING_GROWTH`] of their distance from it, outside:
//! the field varies on the scale of that distance there.
//!
//! Those lines follow the tallest wall; what stands on the ground is often
//! smaller (fins, garden walls, columns), and the light on the ground
//! changes on its scale. A cell is split in four, up to
//! [`MAX_GROUND_REFINEMENT`] times, where the caller's test says a surface
//! stands on it or comes close above it (the surfaces' proximity test).
//! Where a split cell meets an unsplit one, the midpoint of the shared edge
//! is an unknown of its own: the split side uses it, the unsplit side
//! interpolates between the edge's ends, so the field may step there by the
//! unsplit cell's interpolation error, and every cell has four corners.
//!
//! Nodes lying on a surface at the ground's level (a floor at z = 0, a
//! ground mesh of the user's own) are not unknowns; the bilinear weights
//! are spread over the other corners of a cell. A cell that a wall standing
//! on the ground cuts (a courtyard's, a building's) would mix the light of
//! both sides: in such a cell a point takes only the corners it sees along
//! the ground, by [`CUT_SUBCELLS`]² sub-cells whose centres were tested
//! against each corner with a ray just above the ground.

use crate::math;
use std::collections::HashMap;

use glam::DVec3;
use rayon::prelude::*;

use super::neighbourhoods::Neighbourhood;
use crate::Scene;

/// How the ground below the horizon is lit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GroundModel {
    /// Near the scene, shadowed by it and lit by the light it reflects;
    /// uniform far away. Used with interreflection.
    #[default]
    Lit,
    /// The uniform infinite plane everywhere: CIE 171's assumption for the
    /// externally reflected component and Radiance's ground glow.
    Uniform,
}

/// Fraction of a far ground point's sky that the scene may block.
pub const FAR_OBSTRUCTION: f64 = 1e-3;
/// The grid reaches at least the shadow of the sun at this altitude.
pub const SHADOW_SUN_ALTITUDE_DEG: f64 = 10.0;
/// Line spacing over the footprint, as a fraction of the patch size (the
/// element nodes of the surfaces are a patch size apart; bilinear nodes
/// need twice as many for the same error as quadratics) ...
pub const NEAR_SPACING_OF_PATCH: f64 = 0.5;
/// ... and at most this fraction of the scene's height: in front of a wall
/// of height H the lit fraction of the sky, (1 + cos ε)/2 with
/// tan ε = H / x, has |f''| ≤ 0.43 / H², so bilinear nodes 0.2 H apart
/// miss it by at most 0.054 · 0.2² ≈ 0.2 % of the sky's light.
pub const NEAR_SPACING_OF_HEIGHT: f64 = 0.2;
/// Outside the footprint a line is this fraction of its distance from the
/// footprint beyond the previous one.
pub const SPACING_GROWTH: f64 = 0.4;
/// Grid lines stand this fraction of the near spacing outside and inside
/// the footprint's box, so that nodes never lie in the plane of a wall
/// there and a wall on the box's edge has nodes on both sides.
const FOOTPRINT_MARGIN: f64 = 1e-3;
/// Scenes reaching below z = −this fraction of their size cut the ground
/// plane: the ground stays uniform for them.
const BELOW_GROUND_FRACTION: f64 = 1e-6;
/// A surface within this fraction of the scene's size of a node's height
/// covers the node.
const COVER_FRACTION: f64 = 1e-6;
/// Most grid lines along an axis (a guard against degenerate extents).
const MAX_LINES: usize = 4096;
/// Where neighbourhoods' grid lines meet, a line closer than this fraction
/// of its own spacing to a finer one is dropped ([`merged_lines`]).
const MERGE_FRACTION: f64 = 0.5;
/// Sub-cells per side of a cell cut by a surface standing on the ground.
pub const CUT_SUBCELLS: usize = 8;
/// Most times a base cell is split in four: from the base spacing (a
/// fifth of the tallest wall's height) down to the fins of a façade.
pub const MAX_GROUND_REFINEMENT: u32 = 4;

/// The lowest z of `scene` when it reaches below the ground plane (by more
/// than a millionth of its size): such a scene cuts the plane, and its
/// ground stays uniform.
pub fn reaches_below_ground(scene: &Scene) -> Option<f64> {
    let (lo, hi) = bounds(scene)?;
    (lo.z < -BELOW_GROUND_FRACTION * (hi - lo).length()).then_some(lo.z)
}

/// The bounding box of a scene's triangles.
fn bounds(scene: &Scene) -> Option<(DVec3, DVec3)> {
    let tris = scene.triangles();
    if tris.is_empty() {
        return None;
    }
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for v in tris.iter().flat_map(|t| t.vertices) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    Some((lo, hi))
}

/// The grid of ground nodes near a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundField {
    /// Base grid lines (m), increasing.
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// The cells: the base cells first (index i + j · (xs.len() − 1)), then
    /// the children of split ones, four at a time.
    cells: Vec<Cell>,
    /// Per point (cell corner): its position on the ground (m).
    points: Vec<[f64; 2]>,
    /// Per point: its unknown, or `None` when a surface lies on it or it
    /// is not modelled.
    unknown: Vec<Option<u32>>,
    /// Per point: out of every neighbourhood's span. A cell with such a
    /// corner is the uniform plane ([`Self::cell_weights`] gives `None`).
    far: Vec<bool>,
    /// Per unknown: its point.
    nodes: Vec<u32>,
    /// Per base point (i + j · xs.len()): whether it lies within some
    /// neighbourhood's reach (elsewhere the ground is the uniform plane).
    modelled: Vec<bool>,
    /// Leaves cut by a surface at ground level: per cell, the index of its
    /// masks in `cut_masks`, or [`NOT_CUT`].
    cut: Vec<u32>,
    /// Per cut cell and sub-cell, which corners the sub-cell's centre sees
    /// (bit k for corner k of [`Self::cell_weights`]).
    cut_masks: Vec<CutMasks>,
}

/// A cell of the ground's quadtree.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Cell {
    /// Corner points: (x₀, y₀), (x₁, y₀), (x₀, y₁), (x₁, y₁).
    corners: [u32; 4],
    /// Extent on the lattice of the finest cells: x₀, x₁, y₀, y₁.
    lattice: [u32; 4],
    /// The first of its four children (in the corners' order), or
    /// [`NO_CHILD`] for a leaf.
    child: u32,
}

/// [`Cell::child`] of a leaf.
const NO_CHILD: u32 = u32::MAX;

/// [`GroundField::cut`] of a cell no surface cuts.
const NOT_CUT: u32 = u32::MAX;

/// Lattice steps per base cell side: a base cell split
/// [`MAX_GROUND_REFINEMENT`] times has leaves one step across.
const LATTICE: u32 = 1 << MAX_GROUND_REFINEMENT;

impl GroundField {
    /// The lit ground of `scene` about its neighbourhoods `hoods` (each
    /// with its own patch size), or `None` when the uniform plane is exact
    /// or the only choice: no geometry above the ground, a black ground, or
    /// a scene that reaches below it. A cell is split in four, up to
    /// [`MAX_GROUND_REFINEMENT`] times, where `surface_near` says so of its
    /// corners (a surface stands close to it).
    pub fn new(
        scene: &Scene,
        hoods: &[Neighbourhood],
        surface_near: &(dyn Fn([DVec3; 4]) -> bool + Sync),
    ) -> Option<GroundField> {
        let (lo, hi) = bounds(scene)?;
        let size = (hi - lo).length();
        if scene.ground_reflectance() == 0.0
            || reaches_below_ground(scene).is_some()
            || hi.z <= BELOW_GROUND_FRACTION * size
        {
            return None;
        }
        // A neighbourhood with no lines (one lying flat on the ground, or so
        // low that its lines would be too many) keeps the uniform plane.
        let spans: Vec<[Vec<f64>; 2]> = hoods
            .iter()
            .filter_map(|h| {
                let reach_m = Self::reach(h.hi_m.x - h.lo_m.x, h.hi_m.y - h.lo_m.y, h.hi_m.z);
                let near =
                    (NEAR_SPACING_OF_PATCH * h.patch_size_m).min(NEAR_SPACING_OF_HEIGHT * h.hi_m.z);
                Some([
                    grid_lines(h.lo_m.x, h.hi_m.x, near, reach_m)?,
                    grid_lines(h.lo_m.y, h.hi_m.y, near, reach_m)?,
                ])
            })
            .collect();
        if spans.is_empty() {
            return None;
        }
        let xs = merged_lines(spans.iter().map(|s| &s[0]))?;
        let ys = merged_lines(spans.iter().map(|s| &s[1]))?;
        let mut modelled = vec![false; xs.len() * ys.len()];
        for [sx, sy] in &spans {
            let range = |lines: &[f64], span: &[f64]| {
                lines.partition_point(|&l| l < span[0])
                    ..lines.partition_point(|&l| l <= span[span.len() - 1])
            };
            for j in range(&ys, sy) {
                for i in range(&xs, sx) {
                    modelled[i + j * xs.len()] = true;
                }
            }
        }
        let mut field = GroundField {
            xs,
            ys,
            cells: Vec::new(),
            points: Vec::new(),
            unknown: Vec::new(),
            far: Vec::new(),
            nodes: Vec::new(),
            modelled,
            cut: Vec::new(),
            cut_masks: Vec::new(),
        };
        let cover = COVER_FRACTION * size;
        let mut lattice = Lattice::default();
        field.base_cells(scene, cover, &mut lattice);
        field.refine(scene, cover, &mut lattice, surface_near);
        let (cut, cut_masks) = cut_cells(scene, &field, cover);
        field.cut = cut;
        field.cut_masks = cut_masks;
        Some(field)
    }

    /// Whether lattice position `at` is modelled: a base point within a
    /// neighbourhood's span, or a point of a split cell (only cells whose
    /// corners are all modelled are split).
    fn is_modelled(&self, [x, y]: [u32; 2]) -> bool {
        if x % LATTICE != 0 || y % LATTICE != 0 {
            return true;
        }
        let (i, j) = ((x / LATTICE) as usize, (y / LATTICE) as usize);
        self.modelled[i + j * self.xs.len()]
    }

    /// The base grid's points and cells.
    fn base_cells(&mut self, scene: &Scene, cover: f64, lattice: &mut Lattice) {
        let (nx, ny) = (self.xs.len() as u32, self.ys.len() as u32);
        for j in 0..ny {
            for i in 0..nx {
                self.point_at(scene, cover, lattice, [i * LATTICE, j * LATTICE]);
            }
        }
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let at = |a: u32, b: u32| a + b * nx;
                self.cells.push(Cell {
                    corners: [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)],
                    lattice: [i, i + 1, j, j + 1].map(|v| v * LATTICE),
                    child: NO_CHILD,
                });
            }
        }
    }

    /// Splits cells, level by level and in cell order, where `surface_near`
    /// says so, not every corner is covered and none is far.
    fn refine(
        &mut self,
        scene: &Scene,
        cover: f64,
        lattice: &mut Lattice,
        surface_near: &(dyn Fn([DVec3; 4]) -> bool + Sync),
    ) {
        let mut candidates: Vec<u32> = (0..self.cells.len() as u32).collect();
        while !candidates.is_empty() {
            let chosen: Vec<bool> = candidates
                .par_iter()
                .map(|&c| {
                    let cell = &self.cells[c as usize];
                    cell.lattice[1] - cell.lattice[0] > 1
                        && cell
                            .corners
                            .iter()
                            .any(|&p| self.unknown[p as usize].is_some())
                        && !cell.corners.iter().any(|&p| self.far[p as usize])
                        && surface_near(cell.corners.map(|p| self.position(p)))
                })
                .collect();
            let mut next = Vec::new();
            for (&c, chosen) in candidates.iter().zip(chosen) {
                if chosen {
                    let first = self.split(scene, cover, lattice, c);
                    next.extend(first..first + 4);
                }
            }
            candidates = next;
        }
    }

    /// Splits cell `c` in four; the index of the first child.
    fn split(&mut self, scene: &Scene, cover: f64, lattice: &mut Lattice, cell: u32) -> u32 {
        let [x0, x1, y0, y1] = self.cells[cell as usize].lattice;
        let (xm, ym) = ((x0 + x1) / 2, (y0 + y1) / 2);
        let first = self.cells.len() as u32;
        for [xa, xb, ya, yb] in [
            [x0, xm, y0, ym],
            [xm, x1, y0, ym],
            [x0, xm, ym, y1],
            [xm, x1, ym, y1],
        ] {
            let corners = [[xa, ya], [xb, ya], [xa, yb], [xb, yb]]
                .map(|at| self.point_at(scene, cover, lattice, at));
            self.cells.push(Cell {
                corners,
                lattice: [xa, xb, ya, yb],
                child: NO_CHILD,
            });
        }
        self.cells[cell as usize].child = first;
        first
    }

    /// The point at lattice position `at`, made (with its unknown, unless a
    /// surface lies on it) if it is new.
    fn point_at(&mut self, scene: &Scene, cover: f64, lattice: &mut Lattice, at: [u32; 2]) -> u32 {
        if let Some(&p) = lattice.get(&at) {
            return p;
        }
        let p = self.points.len() as u32;
        let xy = [
            lattice_position(&self.xs, at[0]),
            lattice_position(&self.ys, at[1]),
        ];
        self.points.push(xy);
        let below = DVec3::new(xy[0], xy[1], -cover);
        let covered = || {
            scene
                .bvh()
                .closest_hit(scene.triangles(), below, DVec3::Z, 2.0 * cover)
                .is_some()
        };
        let far = !self.is_modelled(at);
        self.far.push(far);
        // Out of every neighbourhood's span, or under a surface: no unknown.
        if far || covered() {
            self.unknown.push(None);
        } else {
            self.unknown.push(Some(self.nodes.len() as u32));
            self.nodes.push(p);
        }
        lattice.insert(at, p);
        p
    }

    /// The position of point `p` on the ground.
    fn position(&self, p: u32) -> DVec3 {
        let [x, y] = self.points[p as usize];
        DVec3::new(x, y, 0.0)
    }

    /// How far beyond a footprint of `width_m` × `depth_m` and a height of
    /// `height_m` the ground is modelled (see the module docs).
    pub fn reach(width_m: f64, depth_m: f64, height_m: f64) -> f64 {
        let w = width_m.max(depth_m).max(height_m);
        let obstruction =
            math::cbrt(w * height_m * height_m / (2.0 * std::f64::consts::PI * FAR_OBSTRUCTION));
        let shadow = height_m / math::tan(SHADOW_SUN_ALTITUDE_DEG.to_radians());
        obstruction.max(shadow)
    }

    /// Number of ground unknowns.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Number of leaf cells.
    pub fn leaf_count(&self) -> usize {
        self.cells.iter().filter(|c| c.child == NO_CHILD).count()
    }

    /// The point of ground unknown `k` (on z = 0).
    pub fn point(&self, k: usize) -> DVec3 {
        self.position(self.nodes[k])
    }

    /// Bilinear weights of the ground unknowns at ground point (x, y),
    /// spread over the cell's corners that are unknowns; `None` outside
    /// the grid or where no corner is one.
    pub fn weights(&self, x: f64, y: f64) -> Option<[(u32, f64); 4]> {
        self.cell_weights(x, y).map(|(_, w)| w)
    }

    /// Number of cells, leaves and split ones ([`Self::cell_weights`]
    /// numbers them).
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }

    /// Whether cell `cell` is a leaf (not split).
    pub fn is_leaf(&self, cell: u32) -> bool {
        self.cells[cell as usize].child == NO_CHILD
    }

    /// The unknowns at the corners of cell `cell` (`None` where a surface
    /// lies on the corner).
    pub fn corner_unknowns(&self, cell: u32) -> [Option<u32>; 4] {
        self.cells[cell as usize]
            .corners
            .map(|p| self.unknown[p as usize])
    }

    /// The extent (x₀, x₁, y₀, y₁) of leaf cell `cell` (as
    /// [`Self::cell_weights`] numbers them).
    pub fn cell_bounds(&self, cell: u32) -> (f64, f64, f64, f64) {
        let c = &self.cells[cell as usize];
        let [x0, y0] = self.points[c.corners[0] as usize];
        let [x1, y1] = self.points[c.corners[3] as usize];
        (x0, x1, y0, y1)
    }

    /// The leaf cell holding (x, y) and the fractions across it.
    fn leaf(&self, x: f64, y: f64) -> Option<(u32, f64, f64)> {
        let (i, mut fx) = locate(&self.xs, x)?;
        let (j, mut fy) = locate(&self.ys, y)?;
        let mut cell = (i + j * (self.xs.len() - 1)) as u32;
        loop {
            let child = self.cells[cell as usize].child;
            if child == NO_CHILD {
                return Some((cell, fx, fy));
            }
            let (right, up) = (fx >= 0.5, fy >= 0.5);
            fx = 2.0 * fx - f64::from(u8::from(right));
            fy = 2.0 * fy - f64::from(u8::from(up));
            cell = child + u32::from(right) + 2 * u32::from(up);
        }
    }

    /// [`Self::weights`] with the index of the leaf cell holding (x, y).
    pub fn cell_weights(&self, x: f64, y: f64) -> Option<(u32, [(u32, f64); 4])> {
        let (cell, fx, fy) = self.leaf(x, y)?;
        let c = &self.cells[cell as usize];
        if c.corners.iter().any(|&p| self.far[p as usize]) {
            return None;
        }
        let shape = [
            (1.0 - fx) * (1.0 - fy),
            fx * (1.0 - fy),
            (1.0 - fx) * fy,
            fx * fy,
        ];
        let seen = match self.cut[cell as usize] {
            NOT_CUT => 0b1111,
            k => {
                let n = CUT_SUBCELLS;
                let sub = |f: f64| ((f * n as f64) as usize).min(n - 1);
                match self.cut_masks[k as usize][sub(fx) + n * sub(fy)] {
                    0 => 0b1111,
                    mask => mask,
                }
            }
        };
        let mut out = [(0u32, 0.0); 4];
        let mut total = 0.0;
        for (k, slot) in out.iter_mut().enumerate() {
            if let (Some(u), true) = (self.unknown[c.corners[k] as usize], seen & (1 << k) != 0) {
                *slot = (u, shape[k]);
                total += shape[k];
            }
        }
        if total <= 0.0 {
            return None;
        }
        for slot in &mut out {
            slot.1 /= total;
        }
        Some((cell, out))
    }

    /// The leaf cells, in order.
    fn leaves(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.cells.len() as u32).filter(|&c| self.cells[c as usize].child == NO_CHILD)
    }
}

/// The points made so far, by lattice position (the ground's points
/// shared between cells are found here while the cells are split).
type Lattice = HashMap<[u32; 2], u32>;

/// The coordinate of lattice position `at` along the base `lines`: exactly
/// a base line's where it is on one, so that neighbouring cells share it.
fn lattice_position(lines: &[f64], at: u32) -> f64 {
    let (i, step) = ((at / LATTICE) as usize, at % LATTICE);
    if step == 0 {
        return lines[i];
    }
    lines[i] + (lines[i + 1] - lines[i]) * f64::from(step) / f64::from(LATTICE)
}

/// Per sub-cell of a cut cell, the corners its centre sees.
type CutMasks = [u8; CUT_SUBCELLS * CUT_SUBCELLS];

/// The leaves a surface crosses at ground level ([`GroundField::cut`]),
/// with what each sub-cell's centre sees of the cell's corners (rays
/// `cover` above the ground).
fn cut_cells(scene: &Scene, field: &GroundField, cover: f64) -> (Vec<u32>, Vec<CutMasks>) {
    let tris = scene.triangles();
    let bvh = scene.bvh();
    let mut index = vec![NOT_CUT; field.cells.len()];
    let mut masks = Vec::new();
    let z = cover;
    for cell in field.leaves() {
        let (x0, x1, y0, y1) = field.cell_bounds(cell);
        let lo = DVec3::new(x0, y0, 0.0);
        let hi = DVec3::new(x1, y1, 2.0 * z);
        let mut crossed = false;
        bvh.for_each_overlapping(lo, hi, |leaf| {
            crossed = leaf.iter().any(|&t| {
                let b = crate::geometry::bvh::Aabb::of_triangle(&tris[t as usize]);
                b.max.cmpge(lo).all() && b.min.cmple(hi).all() && b.max.z > z
            });
            crossed
        });
        if !crossed {
            continue;
        }
        let corners = [
            DVec3::new(x0, y0, z),
            DVec3::new(x1, y0, z),
            DVec3::new(x0, y1, z),
            DVec3::new(x1, y1, z),
        ];
        let n = CUT_SUBCELLS;
        let subs: CutMasks = std::array::from_fn(|s| {
            let fx = ((s % n) as f64 + 0.5) / n as f64;
            let fy = ((s / n) as f64 + 0.5) / n as f64;
            let p = DVec3::new(x0 + fx * (x1 - x0), y0 + fy * (y1 - y0), z);
            corners.iter().enumerate().fold(0u8, |mask, (k, &c)| {
                let d = c - p;
                let len = d.length();
                let blocked = len > 0.0 && bvh.closest_hit(tris, p, d / len, len).is_some();
                if blocked {
                    mask
                } else {
                    mask | (1 << k)
                }
            })
        });
        index[cell as usize] = masks.len() as u32;
        masks.push(subs);
    }
    (index, masks)
}

/// Grid lines over [lo, hi] at most `near` apart, then outwards on both
/// sides with spacing growing with the distance, to `reach` beyond.
fn grid_lines(lo: f64, hi: f64, near: f64, reach: f64) -> Option<Vec<f64>> {
    if !(near > 0.0 && near.is_finite() && reach.is_finite()) {
        return None;
    }
    let margin = FOOTPRINT_MARGIN * near;
    let (a, b) = (lo - margin, hi + margin);
    let inner = ((b - a) / near).ceil().max(1.0) as usize;
    let mut outer = vec![0.0];
    while *outer.last()? < reach && outer.len() < MAX_LINES {
        let d = *outer.last()?;
        outer.push(d + near.max(SPACING_GROWTH * d));
    }
    if inner + 2 * outer.len() > MAX_LINES {
        return None;
    }
    let mut lines: Vec<f64> = outer.iter().rev().map(|d| a - d).collect();
    // Lines a hair inside the box's edges too: walls there (a courtyard's)
    // get nodes on both sides.
    if hi - lo > 4.0 * margin {
        lines.push(lo + margin);
        lines.extend((1..inner).map(|k| a + (b - a) * k as f64 / inner as f64));
        lines.push(hi - margin);
    }
    lines.extend(outer.iter().map(|d| b + d));
    lines.sort_by(f64::total_cmp);
    lines.dedup();
    Some(lines)
}

/// The union of the neighbourhoods' line sets: finest first, a line is
/// kept unless a kept one lies closer than [`MERGE_FRACTION`] of its own
/// spacing (the gap to its nearer neighbour in its set), so that where one
/// neighbourhood's fine lines lie, another's coarse ones add no slivers. A
/// single set comes back as it is.
fn merged_lines<'a>(sets: impl Iterator<Item = &'a Vec<f64>>) -> Option<Vec<f64>> {
    let mut all: Vec<(f64, f64)> = Vec::new();
    for lines in sets {
        all.extend(lines.iter().enumerate().map(|(k, &x)| {
            let gap = |j: Option<usize>| {
                j.and_then(|j| lines.get(j))
                    .map_or(f64::INFINITY, |&y| (y - x).abs())
            };
            (gap(k.checked_sub(1)).min(gap(Some(k + 1))), x)
        }));
    }
    all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut kept: Vec<f64> = Vec::new();
    for (spacing, x) in all {
        let at = kept.partition_point(|&y| y < x);
        let close = |j: usize| {
            kept.get(j)
                .is_some_and(|&y| (y - x).abs() < MERGE_FRACTION * spacing)
        };
        if !(close(at) || at > 0 && close(at - 1)) {
            kept.insert(at, x);
        }
    }
    (kept.len() <= MAX_LINES).then_some(kept)
}

/// The cell of sorted `lines` holding `x` and the fraction across it.
fn locate(lines: &[f64], x: f64) -> Option<(usize, f64)> {
    let (first, last) = (*lines.first()?, *lines.last()?);
    if !(x >= first && x <= last) {
        return None;
    }
    let i = lines.partition_point(|&l| l <= x).clamp(1, lines.len() - 1) - 1;
    let f = (x - lines[i]) / (lines[i + 1] - lines[i]);
    Some((i, f.clamp(0.0, 1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_cover_the_footprint_finely_and_grow_outside() {
        let lines = grid_lines(0.0, 10.0, 0.5, 40.0).unwrap();
        assert!(lines.windows(2).all(|w| w[1] > w[0]));
        assert!(lines[0] <= -40.0 && *lines.last().unwrap() >= 50.0);
        let inside: Vec<_> = lines
            .windows(2)
            .filter(|w| w[0] >= 0.0 && w[1] <= 10.0)
            .collect();
        assert!(inside.iter().all(|w| w[1] - w[0] <= 0.5 + 1e-9));
        // Far from the footprint the spacing grows with the distance.
        let last = &lines[lines.len() - 2..];
        assert!(last[1] - last[0] <= SPACING_GROWTH * (last[0] - 10.0) + 0.5 + 1e-9);
        assert!(lines.len() < 60, "{} lines", lines.len());
    }

    #[test]
    fn the_reach_bounds_the_far_obstruction() {
        // A 10 m wide, 8 m high block: W H² / (2π d³) = 1e-3 at the reach.
        let d = GroundField::reach(10.0, 6.0, 8.0);
        let f = 10.0 * 64.0 / (2.0 * std::f64::consts::PI * d.powi(3));
        assert!(f <= FAR_OBSTRUCTION * (1.0 + 1e-12));
        assert!(d >= 8.0 / math::tan(10f64.to_radians()) - 1e-9);
    }

    /// The neighbourhoods of `scene` with patches of `patch_m`.
    fn hoods(scene: &Scene, patch_m: f64) -> Vec<Neighbourhood> {
        super::super::neighbourhoods::Neighbourhoods::new(scene, Some(patch_m))
            .list()
            .to_vec()
    }

    /// A 4 × 2 × 3 m block standing on the ground.
    fn block() -> Scene {
        let mut b = Scene::builder();
        let m = b.material(crate::geometry::Material::opaque("wall", 0.5));
        for t in crate::geometry::mesh::cuboid(DVec3::ZERO, DVec3::new(4.0, 2.0, 3.0)) {
            b.triangle(t, m);
        }
        b.build().unwrap()
    }

    /// Uniform numbers in [0, 1) from a linear congruential generator
    /// (Knuth's MMIX constants), the same for a seed on every machine.
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Split the cells within 0.5 m of the block's footprint.
    fn near_block([a, _, _, d]: [DVec3; 4]) -> bool {
        let margin = 0.5;
        a.x < 4.0 + margin && d.x > -margin && a.y < 2.0 + margin && d.y > -margin
    }

    #[test]
    fn cells_near_the_block_are_split_and_a_point_finds_its_leaf() {
        let field = GroundField::new(&block(), &hoods(&block(), 2.0), &near_block).unwrap();
        let base = (field.xs.len() - 1) * (field.ys.len() - 1);
        assert!(field.leaf_count() > base, "{} leaves", field.leaf_count());
        let mut next = uniform(12345);
        for _ in 0..2000 {
            let (x, y) = (-8.0 + 20.0 * next(), -8.0 + 18.0 * next());
            let (cell, _, _) = field.leaf(x, y).unwrap();
            let (x0, x1, y0, y1) = field.cell_bounds(cell);
            assert!(
                x >= x0 && x <= x1 && y >= y0 && y <= y1,
                "({x}, {y}) in {x0}..{x1}, {y0}..{y1}"
            );
            // Leaves next to the block are split to the finest level.
            let beside = x > -0.05 && x < 4.05 && y > -0.4 && y < -0.05;
            if beside {
                let c = &field.cells[cell as usize];
                assert_eq!(c.lattice[1] - c.lattice[0], 1, "({x}, {y})");
            }
        }
    }

    #[test]
    fn merged_lines_keep_each_sets_fine_lines_and_add_no_slivers() {
        let a = grid_lines(0.0, 10.0, 0.5, 40.0).unwrap();
        let b = grid_lines(400.0, 401.0, 0.1, 10.0).unwrap();
        assert_eq!(merged_lines([&a].into_iter()).unwrap(), a);
        let m = merged_lines([&a, &b].into_iter()).unwrap();
        let part = |lo: f64, hi: f64, v: &[f64]| -> Vec<f64> {
            v.iter().copied().filter(|&x| x >= lo && x <= hi).collect()
        };
        assert_eq!(part(-1.0, 11.0, &m), part(-1.0, 11.0, &a));
        assert_eq!(part(399.0, 402.0, &m), part(399.0, 402.0, &b));
        // No gap anywhere is below half the finer set's spacing there.
        assert!(
            m.windows(2).all(|w| w[1] - w[0] >= 0.5 * 2e-3 * 0.1),
            "{m:?}"
        );
        let (fa, fb) = (a[0], *b.last().unwrap());
        assert!(m[0] == fa && *m.last().unwrap() == fb);
    }

    #[test]
    fn a_far_block_gets_its_own_ground_and_none_between() {
        let mut b = Scene::builder();
        let m = b.material(crate::geometry::Material::opaque("wall", 0.5));
        for (lo, hi) in [
            (DVec3::ZERO, DVec3::new(4.0, 2.0, 3.0)),
            (DVec3::new(300.0, 300.0, 0.0), DVec3::new(302.0, 302.0, 2.0)),
        ] {
            for t in crate::geometry::mesh::cuboid(lo, hi) {
                b.triangle(t, m);
            }
        }
        let two = b.build().unwrap();
        let both = GroundField::new(&two, &hoods(&two, 2.0), &|_| false).unwrap();
        let one = GroundField::new(&block(), &hoods(&block(), 2.0), &|_| false).unwrap();
        // Beside either block the ground is modelled; where one block's x
        // meets the other's y, and half-way between them, it is not.
        assert!(both.weights(2.0, -1.0).is_some());
        assert!(both.weights(301.0, 303.0).is_some());
        assert!(both.weights(2.0, 301.0).is_none());
        assert!(both.weights(150.0, 150.0).is_none());
        // Next to the first block, its cells are those it has alone.
        let (c1, _) = both.cell_weights(2.0, -1.0).unwrap();
        let (c0, _) = one.cell_weights(2.0, -1.0).unwrap();
        assert_eq!(both.cell_bounds(c1), one.cell_bounds(c0));
        assert!(
            both.len() < 3 * one.len(),
            "{} vs {}",
            both.len(),
            one.len()
        );
    }

    #[test]
    fn a_far_patch_flat_on_the_ground_leaves_the_blocks_ground_lit() {
        let mut b = Scene::builder();
        let m = b.material(crate::geometry::Material::opaque("wall", 0.5));
        for t in crate::geometry::mesh::cuboid(DVec3::ZERO, DVec3::new(4.0, 2.0, 3.0)) {
            b.triangle(t, m);
        }
        let (p, q) = (DVec3::new(300.0, 0.0, 0.0), DVec3::new(310.0, 10.0, 0.0));
        b.triangle([p, DVec3::new(q.x, p.y, 0.0), q], m)
            .triangle([p, q, DVec3::new(p.x, q.y, 0.0)], m);
        let scene = b.build().unwrap();
        let field = GroundField::new(&scene, &hoods(&scene, 2.0), &|_| false).unwrap();
        let one = GroundField::new(&block(), &hoods(&block(), 2.0), &|_| false).unwrap();
        assert_eq!(field.len(), one.len());
        assert!(field.weights(305.0, 5.0).is_none());
    }

    #[test]
    fn the_weights_reproduce_a_linear_field_off_the_block() {
        // Bilinear cells, split or not, are exact for a linear field; the
        // leaves of different sizes meet without gaps or overlaps.
        let field = GroundField::new(&block(), &hoods(&block(), 2.0), &near_block).unwrap();
        let f = |p: DVec3| 3.0 + 0.7 * p.x - 1.3 * p.y;
        let mut next = uniform(777);
        let mut checked = 0;
        for _ in 0..4000 {
            let (x, y) = (-10.0 + 24.0 * next(), -10.0 + 22.0 * next());
            let Some((cell, w)) = field.cell_weights(x, y) else {
                continue;
            };
            if field.cut[cell as usize] != NOT_CUT || w.iter().filter(|e| e.1 > 0.0).count() < 4 {
                continue;
            }
            let got: f64 = w
                .iter()
                .map(|&(k, wk)| wk * f(field.point(k as usize)))
                .sum();
            let want = f(DVec3::new(x, y, 0.0));
            assert!(
                (got - want).abs() < 1e-9 * want.abs().max(1.0),
                "({x}, {y}): {got} against {want}"
            );
            checked += 1;
        }
        assert!(checked > 2000, "{checked} points checked");
    }

    #[test]
    fn locate_finds_the_cell_and_refuses_outside() {
        let lines = [0.0, 1.0, 3.0];
        assert_eq!(locate(&lines, 2.0), Some((1, 0.5)));
        assert_eq!(locate(&lines, 3.0), Some((1, 1.0)));
        assert_eq!(locate(&lines, 0.0), Some((0, 0.0)));
        assert_eq!(locate(&lines, 3.5), None);
        assert_eq!(locate(&lines, f64::NAN), None);
    }
}
