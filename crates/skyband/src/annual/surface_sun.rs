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
//! `radiosity/shadow_lines.rs`), the cell's mean sun over each of its
//! [`crate::radiosity::CELL_SUN_SUBSAMPLES`]² sub-cells (exact along lines
//! through them, `radiosity/sub_cells.rs`; shared by every viewer) takes
//! the place of the interpolated sun, which a viewer's samples' shape
//! moments give exactly. How a viewer (a node side or a sensor) gathers
//! that exact sun (`radiosity/cell_kernel.rs`, decided once per viewer and
//! cell):
//!
//! * seeing the whole cell from afar, through its kernel's exact moments
//!   over the cell's shape functions, applied to the cell's quadratic fitted
//!   to the sub-cells' sun (which keeps its flux);
//! * seeing the whole cell from close by, sub-cell by sub-cell through its
//!   kernel (the nearest sub-cells as exact polygons);
//! * seeing it in part, through its own samples: their weights per sub-cell
//!   (each sample's shared among the sub-cells its patch covers in the
//!   cell, `radiosity/transport.rs`) where the cell's points disagree, their shape moments applied to the
//!   fitted quadratic where they agree (a shadow or a patch of sun wholly
//!   inside the cell, where a few samples would each stand for a long piece
//!   of a step).
//!
//! The samples of one viewer in one cell are few (a cell is crossed by a
//! few of its sample planes): they give a sharp patch's light only roughly,
//! which is why the closed-form kernel is preferred wherever the cell is
//! seen whole, for a wholly lit cell too (its interpolation is exact, the
//! samples' gather of it is not), and why a viewer also looks at the cells
//! beside its sampled ones (`radiosity/adjacency.rs`): a small cell between
//! two of its sample planes has no samples at all. A shaded cell whose
//! points follow a coarser neighbour's edge can carry a little negative
//! sun from that edge's quadratic; every viewer's gather of it is taken
//! back. A node side's excess is part of its direct light, so the sensors'
//! responses carry it further.
//!
//! Not exact yet: where a viewer gathers one cell through its samples (seen
//! in part) and the next through its kernel, the samples that stand for a
//! piece of the next cell are kept as well; and a lit cell's hanging points
//! can overshoot the uniform sun (the coarser edge's quadratic) the way a
//! shaded one's undershoot, which is gathered as it is.

use std::collections::BTreeMap;

use glam::DVec3;
use rayon::prelude::*;

use super::sun_ray::SunRay;
use crate::bands::SurfaceSample;
use crate::radiosity::cell_kernel::CellGather;
use crate::radiosity::transport::{CellView, Transport};
use crate::radiosity::Radiosity;
use crate::Scene;

/// One viewer of a cell: who (lit node side by position, or sensor), its
/// samples' view of the cell (sub-cell weights in a shared list), and how
/// it gathers the cell's exact sun.
#[derive(Clone, Debug, PartialEq)]
struct Viewer {
    id: u32,
    view: CellView,
    gather: CellGather,
}

/// A cell side whose normal points down within this cosine of the nadir
/// never has the sun above the horizon on it (a ceiling).
const NEVER_SUNLIT_COSINE: f64 = 1.0 - 1e-9;

/// The viewers of one cell, before their exact moments.
type Views = Vec<(u32, CellView)>;

/// The cells some node side or sensor sees, and who sees them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SurfaceSun {
    /// (2·leaf + side, reflectance) per cell side, in order.
    cells: Vec<(u32, f64)>,
    /// Cell k's lit node sides (by position among the lit sides) are
    /// `nodes[node_start[k]..node_start[k + 1]]`, its sensors likewise;
    /// a sensor's view's sub-cell weights index `subs`, a node side's
    /// those of its transport cell view
    /// ([`crate::radiosity::transport::Transport::cell_view`]).
    node_start: Vec<usize>,
    nodes: Vec<Viewer>,
    sensor_start: Vec<usize>,
    sensors: Vec<Viewer>,
    subs: Vec<(u8, f32)>,
}

impl SurfaceSun {
    /// From the cells each lit node side sees (`lit`: the lit node sides in
    /// order) and each sensor's surface samples, with the sensors' points
    /// and normals (`points`).
    pub fn new<'s>(
        t: &Transport,
        scene: &Scene,
        lit: &[usize],
        sensors: impl Iterator<Item = &'s [SurfaceSample]>,
        points: &[(DVec3, DVec3)],
    ) -> SurfaceSun {
        let mut out = SurfaceSun {
            node_start: vec![0],
            sensor_start: vec![0],
            ..Default::default()
        };
        // Per cell: (node views, sensor views), sub-cell weights moved into
        // the shared list as they come.
        let mut table: BTreeMap<u32, (Views, Views)> = BTreeMap::new();
        let neighbours = t.radiosity().leaf_neighbours();
        let mut take = |out: &mut SurfaceSun,
                        viewer: u32,
                        w: &crate::radiosity::transport::CellWeights,
                        node: bool| {
            let mut push = |cell: u32, view: CellView| {
                let e = table.entry(cell).or_default();
                if node {
                    e.0.push((viewer, view));
                } else {
                    e.1.push((viewer, view));
                }
            };
            for v in &w.cells {
                // A node side's sub-cell weights stay in the transport's
                // cell view; a sensor's move into the shared list.
                if node {
                    push(v.cell, *v);
                    continue;
                }
                let first = out.subs.len() as u32;
                out.subs
                    .extend_from_slice(&w.subs[v.first as usize..(v.first + v.count) as usize]);
                push(v.cell, CellView { first, ..*v });
            }
            // The cells beside those, which the samples passed over: a
            // small cell between two sample planes (kept only where seen
            // whole).
            let seen = |c: u32| w.cells.binary_search_by_key(&c, |v| v.cell).is_ok();
            let mut missed: Vec<u32> = w
                .cells
                .iter()
                // Cells that share a grid point lie in one plane, so the
                // same side of the neighbour faces the viewer.
                .flat_map(|v| {
                    neighbours
                        .of(v.cell / 2)
                        .map(move |leaf| 2 * leaf + v.cell % 2)
                })
                .filter(|&c| !seen(c))
                .collect();
            missed.sort_unstable();
            missed.dedup();
            for cell in missed {
                let first = out.subs.len() as u32;
                push(
                    cell,
                    CellView {
                        cell,
                        shape: [0.0; 9],
                        first,
                        count: 0,
                    },
                );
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
        let table: Vec<(u32, (Views, Views))> = table.into_iter().collect();
        let cells: Vec<(Vec<Viewer>, Vec<Viewer>)> = table
            .par_iter()
            .map(|(cell, (nodes, sensors))| {
                // A side facing straight down never has the sun: nothing to
                // gather there, ever.
                if rad.cell_side_frame(*cell, 1).0.z <= -NEVER_SUNLIT_COSINE {
                    return (Vec::new(), Vec::new());
                }
                let kernel = rad.cell_kernel(*cell, t.cell_sub_points(*cell));
                let viewers = |views: &Views, at: &dyn Fn(u32) -> (DVec3, DVec3)| {
                    views
                        .iter()
                        .filter_map(|&(id, view)| {
                            let gather = kernel.gather(scene, at(id));
                            // A cell no sample fell in counts only when
                            // seen whole.
                            let sampled = view.count > 0;
                            (sampled || gather != CellGather::Samples).then_some(Viewer {
                                id,
                                view,
                                gather,
                            })
                        })
                        .collect::<Vec<_>>()
                };
                (
                    viewers(nodes, &|id| t.node_side(lit[id as usize])),
                    viewers(sensors, &|id| points[id as usize]),
                )
            })
            .collect();
        for ((cell, _), (nodes, sensors)) in table.iter().zip(cells) {
            // A cell nobody gathers (never sunlit, or only passed-over
            // neighbours, none seen whole) would cost every sunny hour for
            // nothing.
            if nodes.is_empty() && sensors.is_empty() {
                continue;
            }
            let triangle = rad.cell_triangle(*cell);
            let rho = materials[tris[triangle as usize].material as usize].reflectance_luminous();
            out.cells.push((*cell, rho));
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
    /// that the exact sun gives beyond what the transport's gather rows take
    /// of its interpolation: on the cells a shadow's edge crosses, on the
    /// wholly lit cells a viewer sees whole (through its kernel), and on the
    /// shaded cells whose hanging points carry negative sun (none).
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
            let nodes = &self.nodes[self.node_start[k]..self.node_start[k + 1]];
            let sensors = &self.sensors[self.sensor_start[k]..self.sensor_start[k + 1]];
            let subs = t.cell_sub_points(cell);
            let Some(exact) = rad.cell_sub_suns(scene, ray, cell, rho, &point_sun) else {
                // The sun the same all over the cell. Lit, its interpolation
                // is taken as exact (but for hanging points that follow a
                // partly shaded coarser edge), and a viewer that sees it
                // whole gathers it through its kernel's moments instead of
                // its samples'. In
                // shadow, a point that follows a coarser neighbour's edge
                // can still carry a little negative sun from that edge's
                // quadratic: the exact sun there is none.
                let values = rad.cell_point_values(&point_sun, cell);
                let lit_point = values.iter().any(|&x| x > 0.0);
                if !lit_point && !values.iter().any(|&x| x < 0.0) {
                    continue;
                }
                let uniform = |v: &Viewer| {
                    inv_pi
                        * match &v.gather {
                            _ if !lit_point => -dot9(&v.view.shape, &values),
                            CellGather::Moments(m) | CellGather::Near(_, m) => {
                                dot9(m, &values) - dot9(&v.view.shape, &values)
                            }
                            CellGather::Samples => 0.0,
                        }
                };
                for v in nodes {
                    node_excess[v.id as usize] += uniform(v);
                }
                for v in sensors {
                    sensor_excess[v.id as usize] += uniform(v);
                }
                continue;
            };
            let gather = CellSunGather::new(rad, cell, subs, exact, &point_sun);
            for v in nodes {
                let own = &t.cell_view(lit[v.id as usize]).subs;
                node_excess[v.id as usize] += gather.excess(v, own) * inv_pi;
            }
            for v in sensors {
                sensor_excess[v.id as usize] += gather.excess(v, &self.subs) * inv_pi;
            }
        }
    }
}

/// One cell's exact sun in one hour, ready for its viewers.
struct CellSunGather {
    /// ρ × the mean sun on each sub-cell (lux).
    exact: Vec<f64>,
    /// The cell's quadratic fitted to `exact`, at its points.
    fit: [f64; 9],
    /// The interpolated sun at the cell's points.
    values: [f64; 9],
    /// Whether the cell's points disagree about the sun.
    mixed: bool,
}

impl CellSunGather {
    fn new(rad: &Radiosity, cell: u32, subs: &[DVec3], exact: Vec<f64>, point_sun: &[f64]) -> Self {
        CellSunGather {
            fit: rad.cell_fit(cell, subs, &exact),
            mixed: rad.cell_sun_mixed(point_sun, cell),
            values: rad.cell_point_values(point_sun, cell),
            exact,
        }
    }

    /// `v`'s gather of the exact sun beyond the interpolated one (lux · π);
    /// `sub_weights` holds the viewers' samples' weights by sub-cell.
    fn excess(&self, v: &Viewer, sub_weights: &[(u8, f32)]) -> f64 {
        let view = &v.view;
        let dot = |m: &[f32; 9]| dot9(m, &self.fit);
        let sun = match &v.gather {
            CellGather::Near(w, _) => w.iter().zip(&self.exact).map(|(&w, &e)| w as f64 * e).sum(),
            CellGather::Moments(m) => dot(m),
            // A shadow or a patch of sun wholly inside the cell (its points
            // agree): the fitted quadratic, which keeps its flux; the
            // viewer's few samples in the cell would each stand for a long
            // piece of a step.
            CellGather::Samples if !self.mixed => dot(&view.shape),
            CellGather::Samples => sub_weights
                [view.first as usize..(view.first + view.count) as usize]
                .iter()
                .map(|&(s, w)| w as f64 * self.exact[s as usize])
                .sum(),
        };
        sun - dot9(&view.shape, &self.values)
    }
}

/// Σ m_j · v_j over a cell's (up to) nine points.
#[inline]
fn dot9(m: &[f32; 9], v: &[f64; 9]) -> f64 {
    m.iter().zip(v).map(|(&a, &b)| a as f64 * b).sum()
}
