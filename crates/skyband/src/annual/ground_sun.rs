//! The sun on the lit ground as a viewer sees it directly, where a
//! shadow's edge crosses a ground cell (docs/annual.md, "The lit ground").
//!
//! The lit ground's exitance is bilinear between its nodes, and so would
//! be the direct sun in it: a shadow's edge smeared over a cell. A
//! single-instant evaluation puts the exact sun at each point it sees in
//! a cell a shadow's edge crosses (from what the sun casts onto the cell),
//! and refines its sample planes on that light. The hourly product cannot
//! refine per hour, so it spreads each of a viewer's ground samples over
//! the patch of ground the sample stands for (points about a part apart
//! across its plane's width and along its run, at most
//! [`Resolution::max_spread`] a side) and bins them into
//! [`Resolution::parts`]² parts of each ground cell. In an hour where a
//! shadow's edge crosses a cell (its corners disagree about the sun, or
//! what is cast onto it varies over it), the sun on each part (exact means
//! along lines through the rows of parts, `radiosity/sub_cells.rs`, for
//! the sensors; the sun at the parts' centres, from the casts, for the
//! node sides) replaces the bilinear sun of the cell, whatever the spacing
//! of the viewer's sample planes. The parts are small so that a viewer
//! that sees a cell only in part (through the edge of a window, which may
//! run along a shadow's edge) takes the sun of the part it sees. What the
//! sun casts onto a cell in an hour is found once for both tables.
//!
//! The viewers are the sensors and, with interreflection, the lit node
//! sides (their gathers of the ground are part of the light they reflect).

use std::collections::{BTreeMap, HashMap};

use glam::DVec3;
use rayon::prelude::*;

use super::sun_ray::SunRay;
use crate::bands::{SurfaceSample, GROUND_SAMPLE};
use crate::radiosity::ground_sun::GroundCast;
use crate::radiosity::transport::{GroundLookup, Transport};
use crate::Scene;

/// How finely a table of viewers takes the sun on the ground's cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Resolution {
    /// Parts per side of a cell.
    pub parts: usize,
    /// At most this many points per side of a sample's patch.
    pub max_spread: usize,
    /// Each part's exact mean sun (along lines through its row), or the sun
    /// at its centre.
    pub exact_means: bool,
    /// Whether a cell whose corners agree about the sun is looked at for a
    /// shadow, or a patch of sun, lying wholly inside it.
    pub shadows_inside: bool,
}

/// The sensors': 2 cm parts on the 0.6 m cells beside a 3 m room, where a
/// window's edge seen along a shadow's edge left 7 lux (1.4 %) of sun at a
/// ceiling point on eight parts a side, and 8 lux on sixteen.
pub const SENSOR_RESOLUTION: Resolution = Resolution {
    parts: 32,
    max_spread: 16,
    exact_means: true,
    shadows_inside: true,
};

/// The node sides': their error reaches the sensors only after another
/// reflection (eight parts at their centres moved no sensor of the test
/// room by more than 0.1 % from exact means), and there are many of them
/// (3882 over 1352 ground cells in the annual example): only the cells a
/// shadow's edge enters are looked at, as the corners' suns show.
pub const NODE_RESOLUTION: Resolution = Resolution {
    parts: 8,
    max_spread: 4,
    exact_means: false,
    shadows_inside: false,
};

/// Points per side of the patch a ground sample is spread over where its
/// centre is off the lit ground.
pub const SPREAD: usize = 4;

/// A ground cell some viewer sees.
#[derive(Clone, Debug, PartialEq)]
struct Cell {
    /// Its index in the ground's grid.
    grid: u32,
    /// The corners as positions in the lit node sides (`u32::MAX` for a
    /// corner that is not an unknown).
    corners: [u32; 4],
    /// The extent (x₀, x₁, y₀, y₁).
    bounds: (f64, f64, f64, f64),
}

/// One viewer's samples in one cell: their gather weight per corner, and
/// per part `parts[first..last]` of the [`GroundSun`].
#[derive(Clone, Debug, PartialEq)]
struct View {
    viewer: u32,
    corners: [f64; 4],
    parts: (u32, u32),
}

/// The ground cells the viewers see (in the grid's order), and per cell
/// each viewer's sample weight in its parts.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundSun {
    viewers: usize,
    resolution: Resolution,
    cells: Vec<Cell>,
    /// Cell k's views are `views[view_start[k]..view_start[k + 1]]`, in the
    /// viewers' order.
    view_start: Vec<usize>,
    views: Vec<View>,
    /// (part, weight in lux per cd/m²).
    parts: Vec<(u16, f32)>,
    /// Viewer p's [`Self::bilinear_delta`] is
    /// `delta[delta_start[p]..delta_start[p + 1]]`.
    delta_start: Vec<usize>,
    delta: Vec<(u32, f64)>,
}

/// One viewer's samples in one cell before they are laid out: (viewer or
/// grid cell, corner weights, part weights).
type ViewerParts = (u32, [f64; 4], Vec<(u16, f32)>);

/// One viewer's samples of the lit ground binned into the parts of the
/// cells they fall in (per grid cell: its corner weights and parts), and its
/// [`GroundSun::bilinear_delta`] by node side (not yet by position among
/// the lit ones): what a [`GroundSun`] is made of, built where the
/// samples are at hand ([`crate::radiosity::transport::Transport::build`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GroundView {
    cells: Vec<ViewerParts>,
    delta: Vec<(u32, f64)>,
}

impl GroundSun {
    /// Nothing to correct (no lit ground).
    pub fn none(viewers: usize) -> GroundSun {
        GroundSun {
            viewers,
            resolution: NODE_RESOLUTION,
            cells: Vec::new(),
            view_start: vec![0],
            views: Vec::new(),
            parts: Vec::new(),
            delta_start: vec![0; viewers + 1],
            delta: Vec::new(),
        }
    }

    /// From each viewer's recorded samples; `lit` is the sorted list of
    /// lit node sides whose hourly direct sun the product computes. Each
    /// cell has `resolution.parts`² parts, and each sample's patch is
    /// spread over points about a part apart.
    pub fn new<'s>(
        t: &Transport,
        lit: &[usize],
        viewers: impl Iterator<Item = &'s [SurfaceSample]>,
        resolution: Resolution,
    ) -> GroundSun {
        let viewers: Vec<&[SurfaceSample]> = viewers.collect();
        let ground = t.ground_lookup();
        let views: Vec<GroundView> = viewers
            .par_iter()
            .map(|samples| GroundView::of(&ground, samples, resolution))
            .collect();
        Self::from_views(t, lit, views, resolution)
    }

    /// From each viewer's [`GroundView`] (made with `resolution`), laid
    /// out per grid cell in the viewers' order.
    pub fn from_views(
        t: &Transport,
        lit: &[usize],
        views: Vec<GroundView>,
        resolution: Resolution,
    ) -> GroundSun {
        let positions = LitPositions::new(lit, t.unknowns());
        let count = views.len();
        // Per grid cell, its views as (viewer, corner weights, parts).
        let mut table: BTreeMap<u32, Vec<ViewerParts>> = BTreeMap::new();
        let (mut delta_start, mut delta) = (vec![0], Vec::new());
        for (p, view) in views.into_iter().enumerate() {
            // Node sides in order are lit positions in order.
            delta.extend(
                view.delta
                    .into_iter()
                    .filter_map(|(side, w)| positions.of(side as usize).map(|k| (k, w))),
            );
            delta_start.push(delta.len());
            for (cell, corners, weights) in view.cells {
                table
                    .entry(cell)
                    .or_default()
                    .push((p as u32, corners, weights));
            }
        }
        let mut out = GroundSun {
            resolution,
            delta_start,
            delta,
            ..GroundSun::none(count)
        };
        for (cell, views) in table {
            out.cells.push(Self::cell(t, &positions, cell));
            for (viewer, corners, weights) in views {
                let first = out.parts.len() as u32;
                out.parts.extend(weights);
                out.views.push(View {
                    viewer,
                    corners,
                    parts: (first, out.parts.len() as u32),
                });
            }
            out.view_start.push(out.views.len());
        }
        out
    }

    /// A cell's corners from the grid itself, not from a point's weights:
    /// a point gives a corner it does not take (across a wall that cuts
    /// the cell, or not an unknown) as a placeholder of weight zero.
    fn cell(t: &Transport, lit: &LitPositions, cell: u32) -> Cell {
        let t = t.ground_lookup();
        Cell {
            grid: cell,
            corners: t
                .ground_cell_corners(cell)
                .map(|side| side.and_then(|side| lit.of(side)).unwrap_or(u32::MAX)),
            bounds: t.ground_cell_bounds(cell).expect("a lit ground"),
        }
    }

    /// The direct sun (lux) on each part of `cell` (part `i + n·j` at
    /// column i, row j of n a side); `None` where the sun is the same all
    /// over the cell (the bilinear sun holds): where the corners agree
    /// about the sun and what is cast onto the cell does not vary over it,
    /// as the single-instant solve decides it (docs/method.md, "The ground
    /// as it is lit"), or, for a table that does not look for shadows
    /// inside a cell ([`Resolution::shadows_inside`]), wherever the corners
    /// agree. The casts come from `hour`, shared with the other viewers'
    /// tables.
    fn part_sun(
        &self,
        scene: &Scene,
        sun: &SunRay,
        side_sun: &[f64],
        cell: &Cell,
        hour: &mut GroundHour,
    ) -> Option<Vec<f64>> {
        let corners = cell.corners.iter().filter(|&&k| k != u32::MAX);
        let lit = corners.clone().any(|&k| side_sun[k as usize] > 0.0);
        let shaded = corners.clone().any(|&k| side_sun[k as usize] == 0.0);
        let disagree = lit && shaded;
        if !(disagree || self.resolution.shadows_inside) {
            return None;
        }
        let cast = hour.casts.entry(cell.grid).or_insert_with(|| {
            GroundCast::of(scene, sun.direction(), cell.grid, cell.bounds, disagree)
        });
        let e = sun.unshadowed_lux(DVec3::Z);
        let cast = cast.as_ref()?;
        let n = self.resolution.parts;
        let means = match self.resolution.exact_means {
            true => cast.part_suns(scene, n),
            false => cast.part_centre_suns(scene, n),
        };
        Some(means.into_iter().map(|t| e * t).collect())
    }

    /// The illuminance (lux) to add to each viewer in an hour with `sun`,
    /// where the direct sun of the lit node sides is `side_sun` and the
    /// ground's reflectance `rho_g`. A cell costs what the sun casts onto it
    /// (once an hour for every table, [`GroundHour`]; the node sides'
    /// table looks only at the cells whose corners disagree), and only
    /// the cells a shadow's edge crosses cost their viewers' sums; each
    /// viewer's sum is taken over its cells in the grid's order (the same
    /// bits whatever the other viewers).
    pub fn corrections_lux(
        &self,
        scene: &Scene,
        (sun, side_sun): (&SunRay, &[f64]),
        rho_g: f64,
        hour: &mut GroundHour,
    ) -> Vec<f64> {
        let mut excess = vec![0.0; self.viewers];
        for (k, cell) in self.cells.iter().enumerate() {
            let Some(sun_on) = self.part_sun(scene, sun, side_sun, cell, hour) else {
                continue;
            };
            for v in &self.views[self.view_start[k]..self.view_start[k + 1]] {
                let exact: f64 = self.parts[v.parts.0 as usize..v.parts.1 as usize]
                    .iter()
                    .map(|&(k, w)| w as f64 * sun_on[k as usize])
                    .sum();
                let bilinear: f64 = (0..4)
                    .filter(|&k| cell.corners[k] != u32::MAX)
                    .map(|k| v.corners[k] * side_sun[cell.corners[k] as usize])
                    .sum();
                excess[v.viewer as usize] += exact - bilinear;
            }
        }
        let scale = rho_g / std::f64::consts::PI;
        excess.iter_mut().for_each(|x| *x *= scale);
        excess
    }

    /// Whether any viewer sees the lit ground.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Viewer `p`'s spread points' bilinear weights on the lit ground's
    /// node sides (by position among the lit ones) less its samples' own,
    /// sorted by node side: what the hourly sun on the ground nodes gives
    /// through the patches beyond what the gather row takes of it at the
    /// samples' points. The bilinear sun kinks at the cells' edges, where a
    /// shadow's edge is smeared over a cell; the gather row takes it at
    /// the points, the patches over their area, and the exact sun of
    /// [`Self::corrections_lux`] replaces the patches' (a ceiling point
    /// that sees a sunlit strip of ground through a window: 2 % low
    /// without this).
    pub fn bilinear_delta(&self, p: usize) -> &[(u32, f64)] {
        &self.delta[self.delta_start[p]..self.delta_start[p + 1]]
    }
}

/// One hour's casts onto the ground cells that any viewer's table looked
/// at, by grid cell (`None` where the sun is the same all over one).
#[derive(Default)]
pub struct GroundHour {
    casts: HashMap<u32, Option<GroundCast>>,
}

impl GroundView {
    /// A viewer's recorded samples of the lit ground of `t`, spread over
    /// their patches and binned into the parts of the cells they fall in,
    /// with the bilinear weights of the cells' corners there (per grid
    /// cell, in the grid's order), and its [`GroundSun::bilinear_delta`]. Each sum is taken in the order the
    /// points come (stable sorts gather them by key).
    pub fn of(
        t: &GroundLookup<'_>,
        samples: &[SurfaceSample],
        resolution: Resolution,
    ) -> GroundView {
        let n = resolution.parts;
        // (cell, part, weight) per point, and each cell's corners' bilinear
        // weights summed over its points.
        let mut points: Vec<(u32, u16, f64)> = Vec::new();
        let mut corner_sums: HashMap<u32, [f64; 4]> = HashMap::new();
        // (node side, weight) per lit corner of each point, and of each
        // sample's own point (negative).
        let mut delta: Vec<(u32, f64)> = Vec::new();
        let add_delta = |delta: &mut Vec<(u32, f64)>, corners: Corners, w: f64| {
            for (side, b) in corners {
                if !t.is_inside(side) && b != 0.0 {
                    delta.push((side as u32, w * b));
                }
            }
        };
        for s in samples.iter().filter(|s| s.triangle == GROUND_SAMPLE) {
            let Some((own_corners, patch)) = patch_on_ground(t, s, resolution) else {
                continue;
            };
            add_delta(&mut delta, own_corners, -s.weight);
            for (q, cell, corners, w) in patch {
                add_delta(&mut delta, corners, w);
                let sums = corner_sums.entry(cell).or_default();
                for (a, (_, b)) in sums.iter_mut().zip(corners) {
                    *a += w * b;
                }
                let (x0, x1, y0, y1) = t.ground_cell_bounds(cell).expect("a lit ground");
                let part = |v: f64, lo: f64, hi: f64| {
                    (((v - lo) / (hi - lo) * n as f64) as usize).min(n - 1)
                };
                let k = (part(q.x, x0, x1) + n * part(q.y, y0, y1)) as u16;
                points.push((cell, k, w));
            }
        }
        points.sort_by_key(|p| (p.0, p.1));
        let mut cells = Vec::new();
        for group in points.chunk_by(|a, b| a.0 == b.0) {
            let parts = group
                .chunk_by(|a, b| a.1 == b.1)
                .map(|part| (part[0].1, part.iter().fold(0.0, |sum, p| sum + p.2) as f32))
                .collect();
            cells.push((group[0].0, corner_sums[&group[0].0], parts));
        }
        delta.sort_by_key(|d| d.0);
        let delta = delta
            .chunk_by(|a, b| a.0 == b.0)
            .map(|d| (d[0].0, d.iter().fold(0.0, |sum, e| sum + e.1)))
            .collect();
        GroundView { cells, delta }
    }
}

/// Each node side's position among the lit ones (`u32::MAX` where it is
/// not lit).
struct LitPositions(Vec<u32>);

impl LitPositions {
    /// From the sorted lit node sides of `unknowns`.
    fn new(lit: &[usize], unknowns: usize) -> Self {
        let mut at = vec![u32::MAX; unknowns];
        for (k, &side) in lit.iter().enumerate() {
            at[side] = k as u32;
        }
        LitPositions(at)
    }

    /// Node side `side`'s position among the lit ones.
    fn of(&self, side: usize) -> Option<u32> {
        self.0.get(side).copied().filter(|&k| k != u32::MAX)
    }
}

/// A point of a sample's patch on the lit ground: (point, cell, the cell's
/// corners (node side, bilinear weight) there, share of the weight).
type PatchPoint = (DVec3, u32, Corners, f64);

/// A ground cell's corners at a point: (node side, bilinear weight).
type Corners = [(usize, f64); 4];

/// The corners' bilinear weights at sample `s`'s own point (what its
/// gather row takes), and the points of its patch that lie on the lit
/// ground, each with its cell, the cell's corners' bilinear weights there,
/// and its share of the sample's weight (the points off the lit ground
/// give theirs to the rest: the gather row took the whole sample off the
/// far ground); `None` where the sample's own point is off the lit ground
/// (the row left it in the far ground), the point alone where no point of
/// its patch is on it.
fn patch_on_ground(
    t: &GroundLookup<'_>,
    s: &SurfaceSample,
    resolution: Resolution,
) -> Option<(Corners, Vec<PatchPoint>)> {
    let (cell, corners) = t.ground_cell(s.point.x, s.point.y)?;
    let at = |i: usize, k: usize| (i as f64 + 0.5) / k as f64 - 0.5;
    let (ku, kv) = spread_counts(t, s, resolution.parts, resolution.max_spread);
    let mut points: Vec<PatchPoint> = (0..ku * kv)
        .filter_map(|i| {
            let (u, v) = (at(i % ku, ku), at(i / ku, kv));
            let q = s.point + s.spread_centre + u * s.spread[0] + v * s.spread[1];
            let (cell, corners) = t.ground_cell(q.x, q.y)?;
            Some((q, cell, corners, 0.0))
        })
        .collect();
    if points.is_empty() {
        points.push((s.point, cell, corners, 0.0));
    }
    let w = s.weight / points.len() as f64;
    for p in &mut points {
        p.3 = w;
    }
    Some((corners, points))
}

/// Points across and along a ground sample's patch: about one per part of
/// the cell at its centre, of `parts` a side (at least one, at most
/// `max_spread`; [`SPREAD`] off the lit ground).
fn spread_counts(
    t: &GroundLookup<'_>,
    s: &SurfaceSample,
    parts: usize,
    max_spread: usize,
) -> (usize, usize) {
    let centre = s.point + s.spread_centre;
    let Some(part_m) = t
        .ground_cell(centre.x, centre.y)
        .and_then(|(cell, _)| t.ground_cell_bounds(cell))
        .map(|(x0, x1, y0, y1)| (x1 - x0).min(y1 - y0) / parts as f64)
    else {
        return (SPREAD.min(max_spread), SPREAD.min(max_spread));
    };
    let count = |side: DVec3| ((side.length() / part_m).ceil() as usize).clamp(1, max_spread);
    (count(s.spread[0]), count(s.spread[1]))
}
