//! Where a run over a surface is split: the light seen along it is smooth
//! only between an element's cell edges and a shadow's edges, so a
//! quadrature is taken piece by piece between them (docs/method.md,
//! "Meshing independence").

use glam::DVec3;

use super::frame::LineDirections;
use super::{SunEdge, SurfaceLuminance};
use crate::Scene;

/// Most cell edges along a surface run ([`RunSplits`]).
const MAX_RUN_CELL_EDGES: usize = 128;

/// The tilts inside a run over a surface where the light seen is not
/// smooth: where it passes from one element cell into the next
/// ([`SurfaceLuminance::cell_pieces`]) and where a shadow's edge crosses it
/// ([`SurfaceLuminance::surface_sun_pieces`]), with the sun's transmittance
/// and the element cell on each piece between them where the luminance
/// knows them. A quadrature over each piece is then as accurate as over
/// smooth light, and does not depend on where the surface's triangles
/// happen to end.
pub(crate) struct RunSplits {
    /// By tilt: each split's tilt, the sun's transmittance after it where
    /// known, and the element cell after it where it is a cell's edge.
    at: Vec<(f64, Option<f64>, Option<u32>)>,
    /// The sun's transmittance at the run's start, where known.
    first: Option<f64>,
    /// The element cell at the run's start, where known.
    first_cell: Option<u32>,
    /// The shadows' edges crossed, in order along the run.
    sun_edges: Vec<SunEdge>,
}

impl RunSplits {
    /// The splits of the run over `triangle` from α = `a0` to `a1`, whose
    /// point seen at α is `seen(α)` = (direction, point), from `origin` in
    /// the plane of `line`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn of(
        lum: &dyn SurfaceLuminance,
        scene: &Scene,
        triangle: u32,
        origin: DVec3,
        line: &LineDirections,
        seen: &dyn Fn(f64) -> (DVec3, DVec3),
        a0: f64,
        a1: f64,
    ) -> RunSplits {
        let mut out = RunSplits {
            at: Vec::new(),
            first: None,
            first_cell: None,
            sun_edges: Vec::new(),
        };
        let (p0, p1) = (seen(a0).1, seen(a1).1);
        let at = |l: f64| p0 + (p1 - p0) * l;
        let alpha = |l: f64| line.alpha_of(at(l) - origin);
        // The cells' edges as fractions λ of the segment p0–p1 (the points
        // seen lie on it, λ increasing), each with the cell it leads into.
        let mut first_cell = None;
        if !lum.has_surface_sun() {
            let mut n = 0;
            lum.cell_pieces(triangle, p0, p1, &mut |l, cell| {
                if l == 0.0 {
                    first_cell = Some(cell);
                } else if n < MAX_RUN_CELL_EDGES {
                    out.push(alpha(l), None, Some(cell));
                    n += 1;
                }
            });
            out.first_cell = first_cell;
            return out;
        }
        let mut cuts = Vec::new();
        lum.cell_pieces(triangle, p0, p1, &mut |l, cell| {
            if l == 0.0 {
                first_cell = Some(cell);
            } else if cuts.len() < MAX_RUN_CELL_EDGES {
                cuts.push((l, cell));
            }
        });
        out.first_cell = first_cell;
        let n = cuts.len();
        // Within each cell piece, the pieces on which the sun is constant
        // (the cell's own shadow lines decide, so every edge is in the
        // cell); the first one's sun is that after the cell's edge.
        let mut start = 0.0;
        for k in 0..=n {
            let end = if k < n {
                cuts[k].0.clamp(start, 1.0)
            } else {
                1.0
            };
            let cell = if k == 0 {
                out.first_cell
            } else {
                Some(cuts[k - 1].1)
            };
            let mut entry = None;
            if end > start {
                let (q0, q1) = (at(start), at(end));
                let towards = (0.5 * (q0 + q1) - origin).normalize();
                let mut piece = |l: f64, sun: f64, edge: Option<SunEdge>| {
                    if l == 0.0 {
                        entry = Some(sun);
                    } else {
                        out.push(alpha(start + (end - start) * l), Some(sun), None);
                    }
                    out.sun_edges.extend(edge);
                };
                lum.surface_sun_pieces(scene, triangle, q0, q1, towards, cell, &mut piece);
            }
            if k == 0 {
                out.first = entry;
            } else {
                out.push(alpha(cuts[k - 1].0), entry, cell);
            }
            start = end;
        }
        out.sort();
        out
    }

    /// The shadows' edges the run crosses, in order along it.
    pub(crate) fn sun_edges(&self) -> &[SunEdge] {
        &self.sun_edges
    }

    fn push(&mut self, alpha: f64, sun: Option<f64>, cell: Option<u32>) {
        self.at.push((alpha, sun, cell));
    }

    fn sort(&mut self) {
        self.at.sort_by(|a, b| a.0.total_cmp(&b.0));
    }

    /// Whether any split falls inside (a0, a1).
    pub(crate) fn cuts(&self, a0: f64, a1: f64) -> bool {
        self.at.iter().any(|&(e, _, _)| e > a0 && e < a1)
    }

    /// Calls `f(b0, b1, sun, cell)` for each piece of [a0, a1] between the
    /// splits, `sun` being the sun's transmittance on it where known (not
    /// where two splits fall at one tilt) and `cell` its element cell where
    /// known (the cell after the last cell's edge before it: cell edges at
    /// one tilt keep their order along the run).
    pub(crate) fn pieces(
        &self,
        a0: f64,
        a1: f64,
        mut f: impl FnMut(f64, f64, Option<f64>, Option<u32>),
    ) {
        let mut start = a0;
        let mut sun = self.first;
        let mut cell = self.first_cell;
        let mut last = f64::NEG_INFINITY;
        for &(e, after, cell_after) in &self.at {
            if e >= a1 {
                break;
            }
            if e > start {
                f(start, e, sun, cell);
                start = e;
                sun = after;
            } else if e == last {
                sun = None;
            } else {
                sun = after;
            }
            if cell_after.is_some() {
                cell = cell_after;
            }
            last = e;
        }
        f(start, a1, sun, cell);
    }
}
