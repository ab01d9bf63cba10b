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
/// ([`SurfaceLuminance::cell_edges`]) and where a shadow's edge crosses it
/// ([`SurfaceLuminance::surface_sun_pieces`]), with the sun's transmittance
/// on each piece between them where the luminance knows it. A quadrature
/// over each piece is then as accurate as over smooth light, and does not
/// depend on where the surface's triangles happen to end.
pub(crate) struct RunSplits {
    /// (tilt, the sun's transmittance after it where known), by tilt.
    at: Vec<(f64, Option<f64>)>,
    /// The sun's transmittance at the run's start, where known.
    first: Option<f64>,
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
            sun_edges: Vec::new(),
        };
        let (p0, p1) = (seen(a0).1, seen(a1).1);
        // The cells' edges as fractions λ of the segment p0–p1 (the points
        // seen lie on it).
        let mut cuts = [0.0; MAX_RUN_CELL_EDGES];
        let mut n = 0;
        lum.cell_edges(triangle, p0, p1, &mut |l| {
            if n < MAX_RUN_CELL_EDGES {
                cuts[n] = l;
                n += 1;
            }
        });
        let cuts = &mut cuts[..n];
        cuts.sort_by(f64::total_cmp);
        let at = |l: f64| p0 + (p1 - p0) * l;
        let alpha = |l: f64| line.alpha_of(at(l) - origin);
        if !lum.has_surface_sun() {
            for &l in cuts.iter() {
                out.push(alpha(l), None);
            }
            return out;
        }
        // Within each cell piece, the pieces on which the sun is constant
        // (the cell's own shadow lines decide, so every edge is in the
        // cell); the first one's sun is that after the cell's edge.
        let mut start = 0.0;
        for k in 0..=n {
            let end = if k < n {
                cuts[k].clamp(start, 1.0)
            } else {
                1.0
            };
            let mut entry = None;
            if end > start {
                let (q0, q1) = (at(start), at(end));
                let towards = (0.5 * (q0 + q1) - origin).normalize();
                lum.surface_sun_pieces(scene, triangle, q0, q1, towards, &mut |l, sun, edge| {
                    if l == 0.0 {
                        entry = Some(sun);
                    } else {
                        out.push(alpha(start + (end - start) * l), Some(sun));
                    }
                    out.sun_edges.extend(edge);
                });
            }
            if k == 0 {
                out.first = entry;
            } else {
                out.push(alpha(cuts[k - 1]), entry);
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

    fn push(&mut self, alpha: f64, sun: Option<f64>) {
        self.at.push((alpha, sun));
    }

    fn sort(&mut self) {
        self.at.sort_by(|a, b| a.0.total_cmp(&b.0));
    }

    /// Whether any split falls inside (a0, a1).
    pub(crate) fn cuts(&self, a0: f64, a1: f64) -> bool {
        self.at.iter().any(|&(e, _)| e > a0 && e < a1)
    }

    /// Calls `f(b0, b1, sun)` for each piece of [a0, a1] between the
    /// splits, `sun` being the sun's transmittance on it where known (not
    /// where two splits fall at one tilt).
    pub(crate) fn pieces(&self, a0: f64, a1: f64, mut f: impl FnMut(f64, f64, Option<f64>)) {
        let mut start = a0;
        let mut sun = self.first;
        let mut last = f64::NEG_INFINITY;
        for &(e, after) in &self.at {
            if e >= a1 {
                break;
            }
            if e > start {
                f(start, e, sun);
                start = e;
                sun = after;
            } else if e == last {
                sun = None;
            } else {
                sun = after;
            }
            last = e;
        }
        f(start, a1, sun);
    }
}
