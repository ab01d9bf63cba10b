//! Where a run over a surface is split: the light seen along it is smooth
//! only between an element's cell edges and a shadow's edges, so a
//! quadrature is taken piece by piece between them (docs/method.md,
//! "Meshing independence").

use glam::DVec3;

use super::frame::LineDirections;
use super::kernel::shadow_edges;
use super::SurfaceLuminance;
use crate::Scene;

/// Most places a surface run is split at ([`RunSplits`]).
const MAX_RUN_SPLITS: usize = 128;

/// The tilts inside a run over a surface where the light seen is not
/// smooth: where it passes from one element cell into the next
/// ([`SurfaceLuminance::cell_edges`]) and where a shadow's edge crosses it
/// ([`SurfaceLuminance::surface_sun_transmittance`]). A quadrature over
/// each piece between them is then as accurate as over smooth light, and
/// does not depend on where the surface's triangles happen to end.
pub(crate) struct RunSplits {
    at: [f64; MAX_RUN_SPLITS],
    len: usize,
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
            at: [0.0; MAX_RUN_SPLITS],
            len: 0,
        };
        let (p0, p1) = (seen(a0).1, seen(a1).1);
        lum.cell_edges(triangle, p0, p1, &mut |l| {
            out.push(line.alpha_of(p0 + (p1 - p0) * l - origin));
        });
        out.at[..out.len].sort_by(f64::total_cmp);
        if !lum.has_surface_sun() {
            return out;
        }
        // Within each cell piece whose cell a shadow's edge crosses, the
        // edges along the run (probed and bisected on that piece alone, so
        // that every probe is in the cell).
        let sun = |alpha: f64| {
            let (w, q) = seen(alpha);
            lum.surface_sun_transmittance(scene, triangle, q, w)
        };
        let cells = out.len;
        let mut start = a0;
        for k in 0..=cells {
            let end = if k < cells {
                out.at[k].clamp(start, a1)
            } else {
                a1
            };
            if end > start && sun(0.5 * (start + end)).is_some() {
                shadow_edges(start, end, &sun, &mut |e| out.push(e));
            }
            start = end;
        }
        out.at[..out.len].sort_by(f64::total_cmp);
        out
    }

    fn push(&mut self, alpha: f64) {
        if self.len < MAX_RUN_SPLITS {
            self.at[self.len] = alpha;
            self.len += 1;
        }
    }

    /// Whether any split falls inside (a0, a1).
    pub(crate) fn cuts(&self, a0: f64, a1: f64) -> bool {
        self.at[..self.len].iter().any(|&e| e > a0 && e < a1)
    }

    /// Calls `f(b0, b1)` for each piece of [a0, a1] between the splits.
    pub(crate) fn pieces(&self, a0: f64, a1: f64, mut f: impl FnMut(f64, f64)) {
        let mut start = a0;
        for &e in &self.at[..self.len] {
            if e > start && e < a1 {
                f(start, e);
                start = e;
            }
        }
        f(start, a1);
    }
}
