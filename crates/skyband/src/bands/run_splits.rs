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
    /// The splits, by tilt.
    at: Vec<Split>,
    /// The sun's transmittance at the run's start, where known.
    first_sun: Option<f64>,
    /// The element cell at the run's start, where known.
    first_cell: Option<u32>,
    /// The shadows' edges crossed, in order along the run.
    sun_edges: Vec<SunEdge>,
}

/// One split of a run ([`RunSplits`]).
#[derive(Clone, Copy, Debug)]
struct Split {
    /// Its tilt α (rad).
    alpha: f64,
    /// The sun's transmittance after it, where known.
    sun_after: Option<f64>,
    /// The element cell after it, where it is a cell's edge.
    cell_after: Option<u32>,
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
            first_sun: None,
            first_cell: None,
            sun_edges: Vec::new(),
        };
        let (p0, p1) = (seen(a0).1, seen(a1).1);
        let at = |l: f64| p0 + (p1 - p0) * l;
        let alpha = |l: f64| line.alpha_of(at(l) - origin);
        // The cells' edges as fractions λ of the segment p0–p1 (the points
        // seen lie on it, λ increasing), each with the cell it leads into;
        // their tilts kept in order against rounding, so that the last
        // cell named before a piece is the piece's.
        let mut first_cell = None;
        let mut last_edge_alpha = f64::NEG_INFINITY;
        let mut edge_alpha = |l: f64| {
            last_edge_alpha = alpha(l).max(last_edge_alpha);
            last_edge_alpha
        };
        if !lum.has_surface_sun() {
            let mut n = 0;
            lum.cell_pieces(triangle, p0, p1, &mut |l, cell| {
                if l == 0.0 {
                    first_cell = Some(cell);
                } else if n < MAX_RUN_CELL_EDGES {
                    out.push(edge_alpha(l), None, Some(cell));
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
                out.first_sun = entry;
            } else {
                out.push(edge_alpha(cuts[k - 1].0), entry, cell);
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

    fn push(&mut self, alpha: f64, sun_after: Option<f64>, cell_after: Option<u32>) {
        self.at.push(Split {
            alpha,
            sun_after,
            cell_after,
        });
    }

    fn sort(&mut self) {
        self.at.sort_by(|a, b| a.alpha.total_cmp(&b.alpha));
    }

    /// Whether any split falls inside (a0, a1).
    pub(crate) fn cuts(&self, a0: f64, a1: f64) -> bool {
        self.at.iter().any(|e| e.alpha > a0 && e.alpha < a1)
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
        let mut sun = self.first_sun;
        let mut cell = self.first_cell;
        let mut last = f64::NEG_INFINITY;
        for &Split {
            alpha: e,
            sun_after: after,
            cell_after,
        } in &self.at
        {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bands::frame::Frame;
    use crate::geometry::Material;

    /// A surface whose cells start at `CELLS` (λ along the segment given)
    /// and, with sun, whose second cell has a shadow's edge half-way along
    /// its part of the segment.
    struct Striped {
        sun: bool,
    }

    const CELLS: [(f64, u32); 3] = [(0.0, 7), (0.25, 8), (0.6, 9)];

    impl SurfaceLuminance for Striped {
        fn luminance_cd_m2(&self, _: &Scene, _: u32, _: DVec3, _: DVec3, _: Option<f64>) -> f64 {
            0.0
        }

        fn cell_pieces(&self, _: u32, _: DVec3, _: DVec3, piece: &mut dyn FnMut(f64, u32)) {
            for (l, cell) in CELLS {
                piece(l, cell);
            }
        }

        fn has_surface_sun(&self) -> bool {
            self.sun
        }

        fn surface_sun_pieces(
            &self,
            _: &Scene,
            _: u32,
            _: DVec3,
            _: DVec3,
            _: DVec3,
            cell: Option<u32>,
            piece: &mut dyn FnMut(f64, f64, Option<SunEdge>),
        ) {
            piece(0.0, 1.0, None);
            if cell == Some(8) {
                piece(
                    0.5,
                    0.0,
                    Some(SunEdge {
                        cell_side: 16,
                        edge: 0,
                    }),
                );
            }
        }
    }

    /// Every piece between the splits is given the cell that holds it,
    /// and with sun the sun on either side of the shadow's edge.
    #[test]
    fn each_piece_is_given_its_cell() {
        let mut b = Scene::builder();
        let m = b.material(Material::opaque("grey", 0.5));
        b.triangle([DVec3::ZERO, DVec3::X, DVec3::Y], m);
        let scene = b.build().unwrap();
        let frame = Frame::at(DVec3::ZERO, DVec3::Z);
        let line = frame.line(1.1);
        // A segment from A to B in the plane of the line, and where a
        // direction ω(α) meets it.
        let (xa, va) = (line.with([0.0, 1.0]), line.with([1.0, 0.0]));
        let (a, bq) = (2.0 * xa + 0.5 * va, -1.0 * xa + 3.0 * va);
        let seen = |alpha: f64| {
            let (w, _) = line.at(alpha);
            // a + λ (b − a) = r w: solve in the plane's (x, v) coordinates.
            let (d, e) = (bq - a, w);
            let (d2, e2) = ([d.dot(xa), d.dot(va)], [e.dot(xa), e.dot(va)]);
            let a2 = [a.dot(xa), a.dot(va)];
            let lambda = (e2[0] * a2[1] - e2[1] * a2[0]) / (d2[0] * e2[1] - d2[1] * e2[0]);
            (w, a + d * lambda)
        };
        let lambda_of = |alpha: f64| {
            let p = seen(alpha).1;
            (p - a).dot(bq - a) / (bq - a).length_squared()
        };
        let (a0, a1) = (line.alpha_of(a), line.alpha_of(bq));
        assert!(a0 < a1);
        for sun in [false, true] {
            let lum = Striped { sun };
            let splits = RunSplits::of(&lum, &scene, 0, frame.origin, &line, &seen, a0, a1);
            let mut pieces = Vec::new();
            splits.pieces(a0, a1, |b0, b1, sun, cell| pieces.push((b0, b1, sun, cell)));
            assert_eq!(pieces.len(), if sun { 4 } else { 3 }, "{pieces:?}");
            for &(b0, b1, piece_sun, cell) in &pieces {
                let l = lambda_of(0.5 * (b0 + b1));
                let want = CELLS.iter().rev().find(|c| c.0 <= l).map(|c| c.1);
                assert_eq!(cell, want, "sun {sun}: λ {l}");
                if sun {
                    // In cell 8 the shade starts half-way along its part.
                    let shade = cell == Some(8) && l > 0.25 + 0.5 * (0.6 - 0.25);
                    assert_eq!(piece_sun, Some(if shade { 0.0 } else { 1.0 }), "λ {l}");
                }
            }
        }
    }
}
