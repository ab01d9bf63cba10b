//! The patch of surface a recorded sample stands for (docs/annual.md, "The
//! lit ground", "Sun patches on surfaces").
//!
//! A sample is a quadrature node on one sample plane's run: it stands for
//! the plane's width in tilt across, and for its share of the run along
//! it. The hourly product spreads a sample's weight over that patch where
//! the light it meets is a step (a shadow's edge): a few samples that
//! each counted as a point would put a whole plane's width of light on
//! one side of the edge or the other.
//!
//! Across, the patch runs between the neighbouring planes' lines at the
//! sample's tilt α, half the plane's width either side. Along, the run is
//! split into the nodes' shares by their weights (so that the patches
//! tile it and none reaches past the edge that ends the run: a window's
//! frame), and a node need not lie in the middle of its share.

use crate::math;
use glam::DVec3;

use super::frame::{Frame, LineDirections};
use super::integrate::LineIntegrator;

/// Where a direction of sight from the calculation point meets the surface
/// (`None` where it does not, looking away or along it).
pub(super) type Hit<'a> = dyn Fn(DVec3) -> Option<DVec3> + 'a;

/// The lines of one run's plane and of its neighbours at half its width,
/// or nothing where the samples' patches are not wanted (a single-instant
/// solve takes its samples as points).
pub(super) struct PatchLines<'a> {
    lines: Option<Lines<'a>>,
}

struct Lines<'a> {
    line: LineDirections,
    below: LineDirections,
    above: LineDirections,
    hit: &'a Hit<'a>,
}

/// One node's patch: its sides across the plane and along the run, and the
/// offset from the node's point to its centre ([`super::SurfaceSample`]'s
/// `spread` and `spread_centre`); zero where a side's ends miss the
/// surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Patch {
    pub spread: [DVec3; 2],
    pub centre: DVec3,
}

impl<'a> PatchLines<'a> {
    /// The plane of tilt `delta` and width `width` (in tilt) through
    /// `frame`'s point, on the surface that `hit` finds; with no `hit`, no
    /// patches (each node's is zero).
    pub(super) fn new(frame: &Frame, delta: f64, width: f64, hit: Option<&'a Hit<'a>>) -> Self {
        let dd = 0.5 * width;
        PatchLines {
            lines: hit.map(|hit| Lines {
                line: frame.line(delta),
                below: frame.line(delta - dd),
                above: frame.line(delta + dd),
                hit,
            }),
        }
    }

    /// Calls `node(α, weight, patch at point)` for each node of `rule` over
    /// [`alpha0`, `alpha1`], where `patch(point)` gives the node's patch
    /// about its point on the surface.
    pub(super) fn for_nodes(
        &self,
        rule: &LineIntegrator<'_>,
        alpha0: f64,
        alpha1: f64,
        mut node: impl FnMut(f64, f64, &dyn Fn(DVec3) -> Patch),
    ) {
        match &self.lines {
            Some(lines) => lines.for_nodes(rule, alpha0, alpha1, node),
            None => rule.for_nodes(alpha0, alpha1, |alpha, weight| {
                node(alpha, weight, &|_| Patch::NONE)
            }),
        }
    }
}

impl Patch {
    /// No patch: the sample is a point.
    const NONE: Patch = Patch {
        spread: [DVec3::ZERO; 2],
        centre: DVec3::ZERO,
    };
}

impl Lines<'_> {
    fn for_nodes(
        &self,
        rule: &LineIntegrator<'_>,
        alpha0: f64,
        alpha1: f64,
        mut node: impl FnMut(f64, f64, &dyn Fn(DVec3) -> Patch),
    ) {
        let end_at = |alpha: f64| {
            let (s, c) = math::sin_cos(alpha);
            (self.hit)(self.line.with([s, c]))
        };
        // The end of the share before each node's, carried along the run.
        let (mut lo, mut lo_end) = (alpha0, end_at(alpha0));
        rule.for_nodes(alpha0, alpha1, |alpha, weight| {
            let hi = lo + weight;
            let hi_end = end_at(hi);
            let along = (lo_end, hi_end);
            (lo, lo_end) = (hi, hi_end);
            let (sa, ca) = math::sin_cos(alpha);
            let across = (
                (self.hit)(self.below.with([sa, ca])),
                (self.hit)(self.above.with([sa, ca])),
            );
            let patch = |point: DVec3| {
                let side = |(p, q): (Option<DVec3>, Option<DVec3>)| match (p, q) {
                    (Some(p), Some(q)) => q - p,
                    _ => DVec3::ZERO,
                };
                let centre = match along {
                    (Some(p), Some(q)) => 0.5 * (p + q) - point,
                    _ => DVec3::ZERO,
                };
                Patch {
                    spread: [side(across), side(along)],
                    centre,
                }
            };
            node(alpha, weight, &patch);
        });
    }
}

/// Where the direction `d` from `origin` meets the plane of the triangle
/// with vertices `v` (`None` looking along it or away from it).
pub(super) fn plane_hit(origin: DVec3, v: &[DVec3; 3], d: DVec3) -> Option<DVec3> {
    let n = (v[1] - v[0]).cross(v[2] - v[0]);
    let denom = n.dot(d);
    let t = n.dot(v[0] - origin) / denom;
    (denom != 0.0 && t.is_finite() && t > 0.0).then(|| origin + d * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bands::gauss_rule;
    use crate::sky::{Normalisation, Sky, SkyModel};

    /// A point 1 m above the floor looking down a plane: the patches of
    /// its nodes tile the run along it (their sides sum to the run's
    /// length on the floor, each from where the last ended) and are as
    /// wide as the neighbouring planes' lines are apart.
    #[test]
    fn patches_tile_the_run() {
        let frame = Frame::at(DVec3::new(0.0, 0.0, 1.0), DVec3::NEG_Z);
        let floor = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let hit = |d: DVec3| plane_hit(frame.origin, &floor, d);
        let sky = Sky::new(
            SkyModel::cie_overcast(),
            Normalisation::ZenithLuminance(1.0),
            None,
        )
        .unwrap();
        let rule = LineIntegrator::new(&sky, gauss_rule(4));
        let (delta, width) = (1.3, 0.02);
        let lines = PatchLines::new(&frame, delta, width, Some(&hit));
        let line = frame.line(delta);
        let on = |alpha: f64| hit(line.at(alpha).0).unwrap();
        let (a0, a1) = (0.4, 1.2);
        let mut along = DVec3::ZERO;
        let mut last_end = on(a0);
        lines.for_nodes(&rule, a0, a1, |alpha, _, patch| {
            let point = on(alpha);
            let p = patch(point);
            let start = point + p.centre - 0.5 * p.spread[1];
            assert!((start - last_end).length() < 1e-12, "{start} vs {last_end}");
            last_end = point + p.centre + 0.5 * p.spread[1];
            along += p.spread[1];
            let (below, above) = (
                hit(frame.line(delta - 0.5 * width).at(alpha).0).unwrap(),
                hit(frame.line(delta + 0.5 * width).at(alpha).0).unwrap(),
            );
            assert!((p.spread[0] - (above - below)).length() < 1e-12);
        });
        assert!((along - (on(a1) - on(a0))).length() < 1e-12);
    }
}
