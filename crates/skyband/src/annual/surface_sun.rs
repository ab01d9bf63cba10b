//! The sun on the scene's surfaces where a shadow's edge crosses an element
//! cell, in the hourly product (docs/annual.md, "Sun patches on surfaces").
//!
//! The elements carry the direct sun at their nodes, and a sun patch whose
//! edge crosses a cell is smeared over it by the interpolation: its light,
//! reflected once, is wrong by what the smearing adds or takes away. A
//! single-instant solve takes the exact sun at every surface point it
//! gathers in such a cell. The hourly product cannot trace every sample of
//! every hour, so in an hour where a shadow's edge crosses a cell (its
//! points disagree about the sun, or what is cast onto it varies over it:
//! `radiosity/shadow_lines.rs`), the cell's exact sun is taken at its
//! [`crate::radiosity::CELL_SUN_SUBSAMPLES`]² sub-cell centres (shared by
//! every viewer) in place of the interpolated sun, which a viewer's
//! samples' shape moments give exactly. Where the points disagree, each
//! viewer (a node side or a sensor) weights the sub-cells by its samples'
//! weights in each; where they agree (a shadow or a patch of sun wholly
//! inside the cell) the cell's quadratic fitted to the sub-cells' sun is
//! gathered instead, by the shape moments. A node side's excess is part of
//! its direct light, so the sensors' responses carry it further.

use std::collections::BTreeMap;

use super::sun_ray::SunRay;
use crate::bands::SurfaceSample;
use crate::radiosity::transport::{CellView, Transport};
use crate::Scene;

/// The viewers of one cell: (viewer, its view of the cell) with the
/// sub-cell weights in a shared list.
type Views = Vec<(u32, CellView)>;

/// The cells some node side or sensor sees, and who sees them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SurfaceSun {
    /// (2·leaf + side, reflectance) per cell side, in order.
    cells: Vec<(u32, f64)>,
    /// Cell k's lit node sides (by position among the lit sides) are
    /// `nodes[node_start[k]..node_start[k + 1]]`, its sensors likewise;
    /// each view's sub-cell weights index `subs`.
    node_start: Vec<usize>,
    nodes: Views,
    sensor_start: Vec<usize>,
    sensors: Views,
    subs: Vec<(u8, f32)>,
}

impl SurfaceSun {
    /// From the cells each lit node side sees (`lit`: the lit node sides in
    /// order) and each sensor's surface samples.
    pub fn new<'s>(
        t: &Transport,
        scene: &Scene,
        lit: &[usize],
        sensors: impl Iterator<Item = &'s [SurfaceSample]>,
    ) -> SurfaceSun {
        let mut out = SurfaceSun {
            node_start: vec![0],
            sensor_start: vec![0],
            ..Default::default()
        };
        // Per cell: (node views, sensor views), sub-cell weights moved into
        // the shared list as they come.
        let mut table: BTreeMap<u32, (Views, Views)> = BTreeMap::new();
        let mut take = |out: &mut SurfaceSun,
                        viewer: u32,
                        w: &crate::radiosity::transport::CellWeights,
                        node: bool| {
            for v in &w.cells {
                let first = out.subs.len() as u32;
                out.subs
                    .extend_from_slice(&w.subs[v.first as usize..(v.first + v.count) as usize]);
                let view = CellView { first, ..*v };
                let e = table.entry(v.cell).or_default();
                if node {
                    e.0.push((viewer, view));
                } else {
                    e.1.push((viewer, view));
                }
            }
        };
        for (pos, &i) in lit.iter().enumerate() {
            take(&mut out, pos as u32, t.cell_view(i), true);
        }
        for (p, samples) in sensors.enumerate() {
            take(&mut out, p as u32, &t.sensor_cells(samples), false);
        }
        let rad = t.radiosity();
        let (tris, materials) = (scene.triangles(), scene.materials());
        for (cell, (nodes, sensors)) in table {
            let triangle = rad.cell_triangle(cell);
            let rho = materials[tris[triangle as usize].material as usize].reflectance_luminous();
            out.cells.push((cell, rho));
            out.nodes.extend(nodes);
            out.node_start.push(out.nodes.len());
            out.sensors.extend(sensors);
            out.sensor_start.push(out.sensors.len());
        }
        out
    }

    /// For an hour with `sun`, where the lit node sides (`lit`) have the
    /// direct sun `side_sun` (lux, in their order): adds to `node_excess`
    /// (lit order) and `sensor_excess` (per sensor) the illuminance (lux)
    /// that the exact sun on the cells a shadow's edge crosses gives beyond
    /// its interpolation.
    #[allow(clippy::too_many_arguments)]
    pub fn add_excess(
        &self,
        t: &Transport,
        scene: &Scene,
        sun: &SunRay,
        lit: &[usize],
        side_sun: &[f64],
        node_excess: &mut [f64],
        sensor_excess: &mut [f64],
    ) {
        if self.cells.is_empty() {
            return;
        }
        let rad = t.radiosity();
        let mut values = vec![0.0; t.unknowns()];
        for (&i, &e) in lit.iter().zip(side_sun) {
            values[i] = t.reflectance(i) * e;
        }
        let point_sun = t.point_values(&values);
        let ray = (sun.direction(), sun.direct_normal_lux());
        let inv_pi = 1.0 / std::f64::consts::PI;
        for (k, &(cell, rho)) in self.cells.iter().enumerate() {
            let Some(exact) =
                rad.cell_sub_suns(scene, ray, cell, t.cell_sub_points(cell), rho, &point_sun)
            else {
                continue;
            };
            // A shadow or a patch of sun wholly inside the cell (its points
            // agree): the cell's quadratic fitted to the sub-cells' sun,
            // which keeps its flux; the viewers' few samples in the cell
            // would each stand for a long piece of a step.
            let fit = (!rad.cell_sun_mixed(&point_sun, cell))
                .then(|| rad.cell_fit(cell, t.cell_sub_points(cell), &exact));
            let excess = |view: &CellView| {
                let sun: f64 = match &fit {
                    Some(c) => view.shape.iter().zip(c).map(|(&s, &c)| s as f64 * c).sum(),
                    None => self.subs[view.first as usize..(view.first + view.count) as usize]
                        .iter()
                        .map(|&(s, w)| w as f64 * exact[s as usize])
                        .sum(),
                };
                (sun - rad.cell_value(&point_sun, cell, &view.shape)) * inv_pi
            };
            for (pos, view) in &self.nodes[self.node_start[k]..self.node_start[k + 1]] {
                node_excess[*pos as usize] += excess(view);
            }
            for (p, view) in &self.sensors[self.sensor_start[k]..self.sensor_start[k + 1]] {
                sensor_excess[*p as usize] += excess(view);
            }
        }
    }
}
