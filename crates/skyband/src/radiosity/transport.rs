//! Interreflection without a sky: the form factors between node sides and
//! what each node side sees of the open sky and the ground, computed once;
//! then, for a sensor, its *response*: the weight of each node side's
//! direct illuminance in the light the sensor receives by reflection
//! (docs/annual.md, "Interreflection").
//!
//! The solve of one daylight is `M = ρ ∘ (E₀ + F M / π)` and a sensor reads
//! `E_ir = r · M / π` (its own gather row `r`). Both are linear in `E₀`, so
//! `E_ir = z · E₀` with `z = ρ ∘ u` and `u = r/π + (ρ F / π)ᵀ u`: one
//! transposed solve per sensor, after which every hour's `E₀` (sky and
//! ground through each node side's [`SkyView`], the sun by a shadow ray per
//! node side) gives the interreflected light in one product. The
//! single-instant solve clamps exitance at zero where its quadratic
//! elements undershoot next to a sharp sun patch; this linear form does
//! not, a difference far below the tolerance of the coefficients.

use glam::DVec3;

use super::{
    GroundModel, Progress, Radiosity, Row, RowWork, CELL_SUN_SUBSAMPLES, SOLVER_MAX_SWEEPS,
};
use crate::bands::{BandSettings, SkyView, SurfaceSample};
use crate::{Daylight, Evaluator, Scene};

/// The transposed solve stops when no entry changes by more than this
/// fraction of the largest (the response enters the illuminance linearly,
/// so this is its relative error).
pub const RESPONSE_TOLERANCE: f64 = 1e-9;

/// Form factors and open views of every node side of a scene.
#[derive(Clone, Debug)]
pub struct Transport {
    base: Radiosity,
    rows: Vec<Row>,
    /// The rows transposed: for node side j, the (i, F_ij) with j in row i.
    columns: Vec<Row>,
    /// Per node side, what it sees of a uniform ground beyond the lit one
    /// (lux per cd/m²); its sky is the per-row hook's
    /// ([`Self::build`]).
    ground_factors: Vec<f64>,
    /// Per node side, the element cells it sees ([`Self::cell_view`]).
    cell_views: Vec<CellWeights>,
    /// Every cell's sub-cell centres, by leaf.
    sub_points: Vec<Vec<DVec3>>,
    rho: Vec<f64>,
}

/// One element cell side a viewer (a node side or a sensor) sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellView {
    /// 2·leaf + side.
    pub cell: u32,
    /// Σ weight · shape weights of the viewer's samples in the cell: the
    /// viewer's gather of any field interpolated there is
    /// `Σ_j shape[j] · value(point j)`, exactly.
    pub shape: [f32; 9],
    /// Its samples' weights by sub-cell (the cell's regular split into
    /// equal parts):
    /// `subs[first..first + count]` of the [`CellWeights`]. A cell beside
    /// the sampled ones that the hourly product adds (seen whole, no
    /// sample in it) has zero moments and no sub-cells.
    pub first: u32,
    pub count: u32,
}

/// The element cell sides a viewer sees, sorted, and their sub-cells'
/// weights (sub-cell, weight).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CellWeights {
    pub cells: Vec<CellView>,
    pub subs: Vec<(u8, f32)>,
}

/// At most this many points a side of a surface sample's patch
/// (`bands/patch.rs`) share its weight among a cell's sub-cells.
pub const SURFACE_MAX_SPREAD: usize = 4;

/// A viewer's surface samples gathered per element cell side: their shape
/// moments and their weights per sub-cell (the parts of the cell's regular
/// split, located by `Radiosity::cell_coordinates`). A sample's weight is shared among
/// the sub-cells its patch covers in its own cell, by points about a
/// sub-cell apart (at most [`SURFACE_MAX_SPREAD`] a side): a viewer that
/// crosses a cell with a few sample planes sees it in strips a plane's
/// width wide, not in lines.
fn cell_weights(rad: &Radiosity, samples: &[SurfaceSample]) -> CellWeights {
    let mut shapes: Vec<(u32, f64, [f64; 9])> = Vec::new();
    let mut subs: Vec<(u32, u8, f64)> = Vec::new();
    for s in samples {
        let Some((cell, shape)) = rad.sample_cell(s) else {
            continue;
        };
        shapes.push((cell, s.weight, shape));
        spread_over_sub_cells(rad, cell, s, &mut |sub, w| subs.push((cell, sub, w)));
    }
    shapes.sort_unstable_by_key(|e| e.0);
    subs.sort_unstable_by_key(|e| (e.0, e.1));
    let mut out = CellWeights::default();
    let (mut i, mut k) = (0, 0);
    while i < shapes.len() {
        let cell = shapes[i].0;
        let mut shape = [0.0f64; 9];
        while i < shapes.len() && shapes[i].0 == cell {
            let (_, w, phi) = shapes[i];
            for (a, p) in shape.iter_mut().zip(phi) {
                *a += w * p;
            }
            i += 1;
        }
        let first = out.subs.len() as u32;
        while k < subs.len() && subs[k].0 == cell {
            let (sub, mut total) = (subs[k].1, 0.0);
            while k < subs.len() && (subs[k].0, subs[k].1) == (cell, sub) {
                total += subs[k].2;
                k += 1;
            }
            out.subs.push((sub, total as f32));
        }
        out.cells.push(CellView {
            cell,
            shape: shape.map(|x| x as f32),
            first,
            count: out.subs.len() as u32 - first,
        });
    }
    out
}

/// Calls `sub(index, weight)` for the sub-cells of cell side `cell` that
/// sample `s`'s patch covers, its weight shared among points about a
/// sub-cell apart; the points outside the cell give their share to the
/// others (the sample's point is inside).
fn spread_over_sub_cells(
    rad: &Radiosity,
    cell: u32,
    s: &SurfaceSample,
    sub: &mut dyn FnMut(u8, f64),
) {
    let frame = rad.cell_coordinates(cell / 2);
    let sub_size_m = (frame.area_m2() / (CELL_SUN_SUBSAMPLES * CELL_SUN_SUBSAMPLES) as f64).sqrt();
    let count =
        |side: DVec3| ((side.length() / sub_size_m).ceil() as usize).clamp(1, SURFACE_MAX_SPREAD);
    let (ku, kv) = (count(s.spread[0]), count(s.spread[1]));
    if ku * kv == 1 {
        sub(frame.sub_cell_of(s.point), s.weight);
        return;
    }
    let at = |i: usize, k: usize| (i as f64 + 0.5) / k as f64 - 0.5;
    // Each sub-cell once, with its count of points.
    let mut inside: Vec<(u8, u32)> = Vec::with_capacity(ku * kv);
    for i in 0..ku * kv {
        let q =
            s.point + s.spread_centre + at(i % ku, ku) * s.spread[0] + at(i / ku, kv) * s.spread[1];
        if let Some(k) = frame.sub_cell_holding(q) {
            match inside.iter_mut().find(|e| e.0 == k) {
                Some(e) => e.1 += 1,
                None => inside.push((k, 1)),
            }
        }
    }
    let points: u32 = inside.iter().map(|e| e.1).sum();
    if points == 0 {
        sub(frame.sub_cell_of(s.point), s.weight);
        return;
    }
    for (k, n) in inside {
        sub(k, s.weight * n as f64 / points as f64);
    }
}

impl Transport {
    /// The elements of `scene` with patches of `patch_size_m`, their form
    /// factors and ground factors; the bands are refined as for
    /// `reference` (the weights themselves do not depend on its sky), with
    /// the form-factor preset of `bands`, as single-instant solves; the
    /// ground near the scene is lit as `ground` says. Per node side, what
    /// `per_row` makes of its recorded samples and open view (both empty
    /// inside closed shells) while they are at hand: neither is kept (a
    /// room's node sides see some thousand samples of the lit ground and
    /// of the sky each).
    pub fn build<T: Send>(
        scene: &Scene,
        reference: &Daylight,
        patch_size_m: Option<f64>,
        bands: BandSettings,
        ground: GroundModel,
        progress: Progress<'_>,
        per_row: &(dyn Fn(&RowRecord<'_>) -> T + Sync),
    ) -> (Transport, Vec<T>) {
        let base = Radiosity::elements_of(scene, patch_size_m, true, ground);
        // The reference sky has no sun: the hours' sun patches are the
        // hourly product's (`annual/surface_sun.rs`).
        let evaluator = Evaluator::new(scene, reference).with_bands(bands.for_form_factors(false));
        let no_direct = |_: DVec3, _: DVec3, _: f64| 0.0;
        let subs = base.all_cell_sub_points();
        let rows: Vec<(Row, f64, CellWeights, T)> = base.map_rows(progress, |rad, r, w| {
            let mut view = SkyView::default();
            let (_, row) = rad.row(&evaluator, r, &no_direct, w, Some(&mut view));
            let ground = GroundLookup { rad };
            // A side inside a closed shell records nothing (the samples
            // left are another row's).
            let inside = rad.is_inside(r);
            let record = RowRecord {
                ground,
                samples: if inside { &[] } else { &w.samples },
                view: &view,
            };
            let made = per_row(&record);
            let cells = match inside {
                true => CellWeights::default(),
                false => cell_weights(rad, &w.samples),
            };
            (row, view.ground_factor, cells, made)
        });
        let mut ground_factors = Vec::with_capacity(rows.len());
        let mut cell_views = Vec::with_capacity(rows.len());
        let mut made = Vec::with_capacity(rows.len());
        let rows: Vec<Row> = rows
            .into_iter()
            .map(|(row, ground_factor, cells, m)| {
                ground_factors.push(ground_factor);
                cell_views.push(cells);
                made.push(m);
                row
            })
            .collect();
        let mut columns = vec![Row::new(); rows.len()];
        for (i, row) in rows.iter().enumerate() {
            for &(j, w) in row {
                columns[j as usize].push((i as u32, w));
            }
        }
        let rho = base.reflectances(scene);
        let transport = Transport {
            base,
            rows,
            columns,
            ground_factors,
            cell_views,
            sub_points: subs,
            rho,
        };
        (transport, made)
    }

    /// The lit ground's grid ([`GroundLookup`]).
    pub fn ground_lookup(&self) -> GroundLookup<'_> {
        GroundLookup { rad: &self.base }
    }

    /// A sensor's surface samples gathered per element cell side, as a
    /// node side's [`Self::cell_view`].
    pub fn sensor_cells(&self, samples: &[SurfaceSample]) -> CellWeights {
        cell_weights(&self.base, samples)
    }

    /// The element cells node side `i` sees (surface cells, not the
    /// ground): its samples' shape moments and sub-cell weights in each.
    pub fn cell_view(&self, i: usize) -> &CellWeights {
        &self.cell_views[i]
    }

    /// Luminous reflectance of node side `i`.
    pub fn reflectance(&self, i: usize) -> f64 {
        self.rho[i]
    }

    /// The field of node-side `values` (2·node + side) at every grid point
    /// side.
    pub fn point_values(&self, values: &[f64]) -> Vec<f64> {
        self.base.point_values_of(values)
    }

    /// The sub-cell centres of cell side `cell_side` (computed once, at
    /// [`Self::build`]).
    pub fn cell_sub_points(&self, cell_side: u32) -> &[DVec3] {
        &self.sub_points[(cell_side / 2) as usize]
    }

    /// The elements of the transport (cell queries of the hourly product).
    pub fn radiosity(&self) -> &Radiosity {
        &self.base
    }

    /// Number of node sides (the unknowns).
    pub fn unknowns(&self) -> usize {
        self.rows.len()
    }

    /// Point and outward normal of node side `i`.
    pub fn node_side(&self, i: usize) -> (DVec3, DVec3) {
        self.base.node_side(i)
    }

    /// What node side `i` sees of a uniform ground beyond the lit one (lux
    /// per cd/m²; zero inside closed shells).
    pub fn ground_factor(&self, i: usize) -> f64 {
        self.ground_factors[i]
    }

    /// Whether node side `i` is never lit (inside a closed shell, the
    /// ground's underside).
    pub fn is_inside(&self, i: usize) -> bool {
        self.base.is_inside(i)
    }

    /// Whether the ground near the scene is unknowns (a lit ground): then
    /// sensors must record the ground they see ([`crate::Evaluator::with_ground_samples`]).
    pub fn lights_ground(&self) -> bool {
        self.base.ground.is_some()
    }

    /// The gather row of a sensor's surface samples (`E_ir = Σ w M_j / π`),
    /// and the weight of its ground samples that fell on the lit ground
    /// (to be taken off its uniform ground factor).
    pub fn gather(&self, samples: &[SurfaceSample]) -> (Row, f64) {
        let e = &self.base.elements;
        let mut w = RowWork::new(e.cells.len(), e.points.len(), self.unknowns());
        self.base.gather(samples, &mut w)
    }

    /// The response `z` of a sensor with gather row `r`: its interreflected
    /// illuminance is `Σ_i z_i E₀_i` for any direct illuminance `E₀` of the
    /// node sides. Gauss–Seidel on `u = r/π + (ρ F / π)ᵀ u`, `z = ρ ∘ u`.
    pub fn response(&self, r: &Row) -> Vec<f64> {
        self.response_many(std::slice::from_ref(r))
            .pop()
            .expect("one response per row")
    }

    /// [`Self::response`] of several sensors at once: one pass over the
    /// form factors per sweep serves every sensor of the block (the
    /// matrix is read once per sweep, not once per sensor and sweep). Each
    /// sensor takes the same Gauss–Seidel steps in the same order as on its
    /// own and stops at its own convergence, so its response is the same
    /// bits whatever the block.
    pub fn response_many(&self, rows: &[Row]) -> Vec<Vec<f64>> {
        let inv_pi = 1.0 / std::f64::consts::PI;
        let (n, m) = (self.unknowns(), rows.len());
        // Node side major: u[j · m + s] for sensor s.
        let mut source = vec![0.0; n * m];
        for (s, r) in rows.iter().enumerate() {
            for &(j, w) in r {
                source[j as usize * m + s] += w * inv_pi;
            }
        }
        let mut u = source.clone();
        // Every sensor's sum is taken, contiguous over the block (a loop the
        // compiler vectorises); only the sensors still converging are
        // updated.
        let mut active = vec![true; m];
        let mut remaining = m;
        let (mut change, mut largest) = (vec![0.0f64; m], vec![0.0f64; m]);
        let mut gathered = vec![0.0f64; m];
        for _ in 0..SOLVER_MAX_SWEEPS {
            if remaining == 0 {
                break;
            }
            change.fill(0.0);
            largest.fill(0.0);
            for j in 0..n {
                gathered.fill(0.0);
                for &(i, f) in &self.columns[j] {
                    let rf = self.rho[i as usize] * f;
                    let ui = &u[i as usize * m..(i as usize + 1) * m];
                    for (g, &x) in gathered.iter_mut().zip(ui) {
                        *g += rf * x;
                    }
                }
                for s in (0..m).filter(|&s| active[s]) {
                    let k = j * m + s;
                    let new = source[k] + gathered[s] * inv_pi;
                    change[s] = change[s].max((new - u[k]).abs());
                    largest[s] = largest[s].max(new.abs());
                    u[k] = new;
                }
            }
            for s in 0..m {
                let converging = change[s] > RESPONSE_TOLERANCE * largest[s];
                if active[s] && !converging {
                    active[s] = false;
                    remaining -= 1;
                }
            }
        }
        (0..m)
            .map(|s| (0..n).map(|j| u[j * m + s] * self.rho[j]).collect())
            .collect()
    }
}

/// What one node side's form-factor run recorded, for
/// [`Transport::build`]'s per-row hook.
pub struct RowRecord<'a> {
    /// The lit ground's grid.
    pub ground: GroundLookup<'a>,
    /// The surface and ground points it sees.
    pub samples: &'a [SurfaceSample],
    /// What it sees of the open sky and the ground.
    pub view: &'a SkyView,
}

/// The lit ground's grid of a scene's elements: its cells, their corners'
/// node sides and extents (`radiosity/ground.rs`).
#[derive(Clone, Copy)]
pub struct GroundLookup<'a> {
    rad: &'a Radiosity,
}

impl GroundLookup<'_> {
    /// The grid cell of the lit ground at ground point (x, y) and its
    /// corners as (node side, bilinear weight); `None` off the lit ground.
    pub fn ground_cell(&self, x: f64, y: f64) -> Option<(u32, [(usize, f64); 4])> {
        let (cell, w) = self.rad.ground.as_ref()?.cell_weights(x, y)?;
        let base = 2 * self.rad.elements.nodes.len();
        Some((cell, w.map(|(k, b)| (base + 2 * k as usize, b))))
    }

    /// The node sides at the corners of a cell of [`Self::ground_cell`], in
    /// the order of its weights (`None` for a corner that is not an
    /// unknown; all `None` without a lit ground).
    pub fn ground_cell_corners(&self, cell: u32) -> [Option<usize>; 4] {
        let base = 2 * self.rad.elements.nodes.len();
        match self.rad.ground.as_ref() {
            Some(g) => g
                .corner_unknowns(cell)
                .map(|k| k.map(|k| base + 2 * k as usize)),
            None => [None; 4],
        }
    }

    /// The extent (x₀, x₁, y₀, y₁) of a cell of [`Self::ground_cell`].
    pub fn ground_cell_bounds(&self, cell: u32) -> Option<(f64, f64, f64, f64)> {
        Some(self.rad.ground.as_ref()?.cell_bounds(cell))
    }

    /// Whether node side `i` is never lit (inside a closed shell).
    pub fn is_inside(&self, i: usize) -> bool {
        self.rad.is_inside(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Material;

    /// A sample whose patch reaches past its cell's edge: its weight is
    /// shared among the sub-cells of the patch inside the cell, all of it
    /// (none given to the cell beyond), and each of them holds a point of
    /// the patch.
    #[test]
    fn a_samples_weight_is_spread_over_its_patch_inside_its_cell() {
        let mut b = Scene::builder();
        let m = b.material(Material::opaque("grey", 0.5));
        let (p, q, r, s) = (
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(2.0, 2.0, 0.0),
            DVec3::new(0.0, 2.0, 0.0),
        );
        b.triangle([p, q, r], m).triangle([p, r, s], m);
        let scene = b.build().unwrap();
        let rad = Radiosity::elements_of(&scene, Some(1.0), false, GroundModel::Uniform);
        let sample = |point: DVec3| SurfaceSample {
            triangle: 0,
            point,
            direction: -DVec3::Z,
            weight: 0.3,
            spread: [DVec3::new(0.25, 0.0, 0.0), DVec3::new(0.0, 0.2, 0.0)],
            spread_centre: DVec3::new(0.02, 0.0, 0.0),
        };
        // Near the cell's edge at x = 1 and well inside it.
        for point in [DVec3::new(0.95, 0.5, 0.0), DVec3::new(0.5, 0.5, 0.0)] {
            let s = sample(point);
            let (cell, _) = rad.sample_cell(&s).expect("a cell of the floor");
            let centres = rad.cell_sub_points(cell);
            let mut shares = Vec::new();
            spread_over_sub_cells(&rad, cell, &s, &mut |k, w| shares.push((k, w)));
            let total: f64 = shares.iter().map(|e| e.1).sum();
            assert!((total - s.weight).abs() < 1e-12, "{total}");
            assert!(shares.len() > 1, "{shares:?}");
            let centre = s.point + s.spread_centre;
            let half_sub = 0.5 * centres[0].distance(centres[1]);
            for &(k, _) in &shares {
                let c = centres[k as usize];
                assert!(
                    (c.x - centre.x).abs() <= 0.125 + half_sub
                        && (c.y - centre.y).abs() <= 0.1 + half_sub,
                    "{c} outside the patch about {centre}"
                );
            }
        }
    }
}
