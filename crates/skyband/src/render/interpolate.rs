//! Diffuse illuminance for every image sample, by exact evaluation where it
//! matters and interpolation with an error test elsewhere.
//!
//! The band kernel costs milliseconds per point in a city scene, so it cannot
//! run for every sample of an image. Direct sun needs no such care (one
//! shadow ray per sample, in [`super::trace`]); what is interpolated is the
//! *diffuse* illuminance (sky, ground and interreflected light), which is
//! smooth over each plane of the scene between the edges of what it sees.
//!
//! The scheme is a quadtree over the image, decided separately for every
//! surface key (plane and material, [`super::trace::SurfaceKeys`]) present in
//! a cell, in the spirit of Radiance rpict's adaptive pixel sampling but with
//! the error measured, not guessed, and the value between nodes fitted on the
//! surface's own plane:
//!
//! 1. cells start [`COARSE_SPACING_PX`] pixels wide; for a key K in a cell
//!    the kernel runs exactly ("nodes") at the corners that show K, or, when
//!    none does, at the pixel of K nearest the cell's centre;
//! 2. check points are evaluated exactly too: the centre pixel (or the pixel
//!    of K nearest it), and in a cell not wholly on K (a corner or any pixel
//!    shows something else) the pixel of K farthest from K's nodes, where
//!    the fit reaches farthest. Each is predicted from the *other* nodes by
//!    the fit of step 3; within `tolerance · max(E, floor)` at every check
//!    point the cell is accepted for K, otherwise it is split in four (check
//!    points stay nodes: no evaluation is wasted), down to cells one pixel
//!    wide, whose corners are all nodes;
//! 3. the value at a sample of K is a moving least-squares fit, quadratic in
//!    the plane's own coordinates (so perspective costs nothing), of the
//!    nodes of K within [`FIT_RADIUS_CELLS`] cell widths of it (the width of
//!    the cell accepted there), weighted towards the nearest and reaching
//!    only nodes joined to the sample by a straight run of pixels of K (so a
//!    fit never reaches across an occluder, nor across a fin to the next bay
//!    of a wall). A small ridge keeps it well posed where the nodes lie
//!    along a strip: there it falls back smoothly to lower order;
//! 4. anti-aliasing samples are fitted the same way; a sample with no node
//!    of its key within reach (a sub-pixel feature) is evaluated exactly,
//!    once per pixel and key.
//!
//! A quadratic fit follows the rounded profile of a wall between two fins
//! over cells four pixels wide, where a bilinear interpolation needs nodes
//! every pixel or two. On the 480 × 320 fig8 exterior (overcast), against
//! the kernel run at every pixel: 20,264 evaluations, 0.39 % RMS and 0.6 %
//! of pixels off by more than 2 %, where the bilinear quadtree this replaced
//! needed 31,435 evaluations for 0.99 % RMS and 0.85 %.
//!
//! Every decision depends only on the samples, never on the order of
//! evaluation, and evaluations run in parallel in batches collected in a
//! fixed order: the result is the same bits at any thread count.
//!
//! ```toml
//! [render]
//! tolerance = 0.01     # relative error allowed at the check points (expert)
//! ```

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::DVec3;
use rayon::prelude::*;

use super::camera::Camera;
use super::trace::{Sample, SurfaceKeys, KEY_GROUND};

/// Width of the coarsest cells, pixels.
pub const COARSE_SPACING_PX: u32 = 16;
/// Reach of the fit, in widths of the cell accepted at the sample.
pub const FIT_RADIUS_CELLS: f64 = 1.5;
/// The error test's absolute floor, as a fraction of the unobstructed
/// horizontal sky illuminance: below 2 % of daylight, errors are judged
/// against that level instead (deep shadow would otherwise need exact
/// evaluation everywhere for invisible differences).
pub const FLOOR_FRACTION: f64 = 0.02;
/// Ridge on the fit's linear and quadratic coefficients, relative to the
/// total weight (coordinates scaled to the unit disc): negligible against
/// nodes spread over the disc, decisive along a one-pixel strip.
const RIDGE: f64 = 1e-5;
/// Softening of the inverse-square weight, in squared cell widths: the fit
/// follows the nearest node closely without being singular at it.
const WEIGHT_SOFTENING: f64 = 0.01;
/// Side of the squares nodes are filed in for the fit's search (pixels).
const BUCKET_PX: u32 = 8;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Cell {
    x0: u32,
    x1: u32,
    y0: u32,
    y1: u32,
}

impl Cell {
    fn size(&self) -> u32 {
        (self.x1 - self.x0).max(self.y1 - self.y0)
    }
    fn terminal(&self) -> bool {
        self.x1 - self.x0 <= 1 && self.y1 - self.y0 <= 1
    }
    fn mid(&self) -> (u32, u32) {
        ((self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2)
    }
    fn children(&self) -> Vec<Cell> {
        let (xm, ym) = self.mid();
        let xs: Vec<(u32, u32)> = if self.x1 - self.x0 >= 2 {
            vec![(self.x0, xm), (xm, self.x1)]
        } else {
            vec![(self.x0, self.x1)]
        };
        let ys: Vec<(u32, u32)> = if self.y1 - self.y0 >= 2 {
            vec![(self.y0, ym), (ym, self.y1)]
        } else {
            vec![(self.y0, self.y1)]
        };
        let mut out = Vec::with_capacity(4);
        for &(y0, y1) in &ys {
            for &(x0, x1) in &xs {
                out.push(Cell { x0, x1, y0, y1 });
            }
        }
        out
    }
    /// The child containing centre-coordinate position (cx, cy).
    fn child_at(&self, cx: f64, cy: f64) -> Cell {
        let (xm, ym) = self.mid();
        let (x0, x1) = if self.x1 - self.x0 < 2 {
            (self.x0, self.x1)
        } else if cx <= xm as f64 {
            (self.x0, xm)
        } else {
            (xm, self.x1)
        };
        let (y0, y1) = if self.y1 - self.y0 < 2 {
            (self.y0, self.y1)
        } else if cy <= ym as f64 {
            (self.y0, ym)
        } else {
            (ym, self.y1)
        };
        Cell { x0, x1, y0, y1 }
    }
    /// Corners in the order 00, 10, 01, 11.
    fn corners(&self) -> [(u32, u32); 4] {
        [
            (self.x0, self.y0),
            (self.x1, self.y0),
            (self.x0, self.y1),
            (self.x1, self.y1),
        ]
    }
}

/// What a cell evaluates for one key.
struct Plan {
    /// Its corners on the key, or a seed inside it.
    nodes: Vec<(u32, u32)>,
    /// Where the fit is tested.
    checks: Vec<(u32, u32)>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Decision {
    /// Fitted with the reach of this cell width (pixels).
    Accept(u32),
    Refine,
}

/// How many exact evaluations were made, by purpose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct InterpolationStats {
    /// Exact kernel evaluations in all.
    pub evaluations: usize,
    /// Of these, at samples no node could serve.
    pub orphans: usize,
}

/// Anti-aliasing samples of one pixel: its index and the range in the sample list.
#[derive(Clone, Copy, Debug)]
pub struct SubsampleRun {
    pub pixel: usize,
    pub start: usize,
    pub end: usize,
}

/// The diffuse illuminance problem of one image.
pub struct Diffuse<'a> {
    pub camera: &'a Camera,
    pub keys: &'a SurfaceKeys,
    /// Pixel-centre samples, row-major.
    pub centers: &'a [Sample],
    /// Anti-aliasing samples: image position and sample.
    pub subsamples: &'a [((f64, f64), Sample)],
    pub runs: &'a [SubsampleRun],
    pub tolerance: f64,
    pub floor_lux: f64,
}

/// Orthonormal axes of each key's plane (the fit's coordinates).
fn plane_axes(normal: DVec3) -> (DVec3, DVec3) {
    let a = if normal.x.abs() < 0.6 {
        DVec3::X
    } else {
        DVec3::Y
    };
    let e1 = normal.cross(a).normalize();
    (e1, normal.cross(e1))
}

struct State<'a, F: Fn(DVec3, DVec3) -> f64 + Sync> {
    d: &'a Diffuse<'a>,
    eval: &'a F,
    node: Vec<f64>,
    /// Nodes (pixel indices) filed by `BUCKET_PX` square, in evaluation order.
    buckets: Vec<Vec<u32>>,
    axes: Vec<(DVec3, DVec3)>,
    decisions: HashMap<(Cell, u32), Decision>,
    count: &'a AtomicUsize,
    progress: &'a (dyn Fn(usize) + Sync),
}

impl<'a> Diffuse<'a> {
    fn width(&self) -> u32 {
        self.camera.width
    }
    fn height(&self) -> u32 {
        self.camera.height
    }

    /// Exact evaluation of every surface sample (the reference mode).
    pub fn exact<F: Fn(DVec3, DVec3) -> f64 + Sync>(
        &self,
        eval: &F,
        progress: &(dyn Fn(usize) + Sync),
    ) -> (Vec<f64>, Vec<f64>, InterpolationStats) {
        let one = |s: &Sample| {
            if s.is_surface() {
                let e = eval(s.point, s.normal);
                progress(1);
                e
            } else {
                0.0
            }
        };
        let c: Vec<f64> = self.centers.par_iter().map(one).collect();
        let s: Vec<f64> = self.subsamples.par_iter().map(|(_, s)| one(s)).collect();
        let evaluations = self
            .centers
            .iter()
            .chain(self.subsamples.iter().map(|(_, s)| s))
            .filter(|s| s.is_surface())
            .count();
        (
            c,
            s,
            InterpolationStats {
                evaluations,
                orphans: 0,
            },
        )
    }

    /// Diffuse illuminance at every pixel-centre sample and every
    /// anti-aliasing sample (0 where they see no surface), by the adaptive
    /// scheme of the module documentation. `progress` receives the number of
    /// kernel evaluations as they finish.
    pub fn interpolated<F: Fn(DVec3, DVec3) -> f64 + Sync>(
        &self,
        eval: &F,
        progress: &(dyn Fn(usize) + Sync),
    ) -> (Vec<f64>, Vec<f64>, InterpolationStats) {
        let count = AtomicUsize::new(0);
        let axes = self
            .keys
            .planes
            .iter()
            .map(|p| plane_axes(p.normal))
            .collect();
        let mut st = State {
            d: self,
            eval,
            node: vec![f64::NAN; self.centers.len()],
            buckets: vec![
                Vec::new();
                (self.width().div_ceil(BUCKET_PX) * self.height().div_ceil(BUCKET_PX))
                    as usize
            ],
            axes,
            decisions: HashMap::new(),
            count: &count,
            progress,
        };
        st.decide_all();
        let w = self.width();

        let centers: Vec<Option<f64>> = (0..self.centers.len())
            .into_par_iter()
            .map(|i| {
                let s = &self.centers[i];
                if !s.is_surface() {
                    return Some(0.0);
                }
                if !st.node[i].is_nan() {
                    return Some(st.node[i]);
                }
                let (x, y) = ((i as u32 % w) as f64 + 0.5, (i as u32 / w) as f64 + 0.5);
                st.lookup(x, y, s)
            })
            .collect();
        let subs: Vec<Option<f64>> = (0..self.subsamples.len())
            .into_par_iter()
            .map(|i| {
                let ((sx, sy), s) = &self.subsamples[i];
                if !s.is_surface() {
                    return Some(0.0);
                }
                st.lookup(*sx, *sy, s)
            })
            .collect();

        // Samples no node serves: exact, once per pixel and key.
        let mut orphans: Vec<(bool, usize)> = Vec::new();
        let mut orphan_of: HashMap<(usize, u32), usize> = HashMap::new();
        let mut center_source: Vec<Option<usize>> = vec![None; centers.len()];
        for (i, v) in centers.iter().enumerate() {
            if v.is_none() {
                center_source[i] = Some(orphans.len());
                orphans.push((true, i));
            }
        }
        let mut sub_source: Vec<Option<usize>> = vec![None; subs.len()];
        for run in self.runs {
            for i in run.start..run.end {
                if subs[i].is_some() {
                    continue;
                }
                let key = self.subsamples[i].1.key;
                let k = *orphan_of.entry((run.pixel, key)).or_insert_with(|| {
                    orphans.push((false, i));
                    orphans.len() - 1
                });
                sub_source[i] = Some(k);
            }
        }
        let orphan_values: Vec<f64> = orphans
            .par_iter()
            .map(|&(is_center, i)| {
                let s = if is_center {
                    &self.centers[i]
                } else {
                    &self.subsamples[i].1
                };
                let e = eval(s.point, s.normal);
                count.fetch_add(1, Ordering::Relaxed);
                progress(1);
                e
            })
            .collect();
        let centers: Vec<f64> = centers
            .iter()
            .zip(&center_source)
            .map(|(v, src)| v.unwrap_or_else(|| orphan_values[src.expect("orphan")]))
            .collect();
        let subs: Vec<f64> = subs
            .iter()
            .zip(&sub_source)
            .map(|(v, src)| v.unwrap_or_else(|| orphan_values[src.expect("orphan")]))
            .collect();
        let stats = InterpolationStats {
            evaluations: count.load(Ordering::Relaxed),
            orphans: orphans.len(),
        };
        (centers, subs, stats)
    }
}

impl<F: Fn(DVec3, DVec3) -> f64 + Sync> State<'_, F> {
    fn idx(&self, x: u32, y: u32) -> usize {
        (y * self.d.width() + x) as usize
    }

    fn key_at(&self, x: u32, y: u32) -> u32 {
        self.d.centers[self.idx(x, y)].key
    }

    /// Evaluates the listed pixel nodes not yet known (in parallel).
    fn evaluate(&mut self, mut pixels: Vec<usize>) {
        pixels.retain(|&i| self.node[i].is_nan());
        pixels.sort_unstable();
        pixels.dedup();
        let centers = self.d.centers;
        let eval = self.eval;
        let count = self.count;
        let progress = self.progress;
        let values: Vec<f64> = pixels
            .par_iter()
            .map(|&i| {
                let s = &centers[i];
                let e = eval(s.point, s.normal);
                count.fetch_add(1, Ordering::Relaxed);
                progress(1);
                e
            })
            .collect();
        let (w, bw) = (self.d.width(), self.d.width().div_ceil(BUCKET_PX));
        for (i, e) in pixels.into_iter().zip(values) {
            self.node[i] = e;
            let (x, y) = (i as u32 % w, i as u32 / w);
            self.buckets[((y / BUCKET_PX) * bw + x / BUCKET_PX) as usize].push(i as u32);
        }
    }

    /// Surface keys shown in the cell (pixel centres on or inside its
    /// bounds, and the anti-aliasing samples of those pixels), sorted.
    fn keys_in(&self, c: &Cell, sub_keys: &HashMap<usize, Vec<u32>>) -> Vec<u32> {
        let mut keys = Vec::new();
        for y in c.y0..=c.y1 {
            for x in c.x0..=c.x1 {
                let i = self.idx(x, y);
                let k = self.d.centers[i].key;
                if k >= KEY_GROUND {
                    keys.push(k);
                }
                if let Some(extra) = sub_keys.get(&i) {
                    keys.extend_from_slice(extra);
                }
            }
        }
        keys.sort_unstable();
        keys.dedup();
        keys
    }

    /// The pixel of key `k` in the cell nearest its centre, other than
    /// `exclude` (ties to the lowest index).
    fn nearest_centre(&self, c: &Cell, k: u32, exclude: &[(u32, u32)]) -> Option<(u32, u32)> {
        let (xm, ym) = c.mid();
        let mut best: Option<(u64, usize)> = None;
        for y in c.y0..=c.y1 {
            for x in c.x0..=c.x1 {
                if self.key_at(x, y) != k || exclude.contains(&(x, y)) {
                    continue;
                }
                let d = (x as i64 - xm as i64).pow(2) + (y as i64 - ym as i64).pow(2);
                let cand = (d as u64, self.idx(x, y));
                if best.is_none_or(|b| cand < b) {
                    best = Some(cand);
                }
            }
        }
        best.map(|(_, i)| (i as u32 % self.d.width(), i as u32 / self.d.width()))
    }

    /// The pixel of key `k` in the cell farthest from `from` (ties to the
    /// lowest index), other than those listed.
    fn farthest(&self, c: &Cell, k: u32, from: &[(u32, u32)]) -> Option<(u32, u32)> {
        let mut best: Option<(u64, std::cmp::Reverse<usize>)> = None;
        for y in c.y0..=c.y1 {
            for x in c.x0..=c.x1 {
                if self.key_at(x, y) != k || from.contains(&(x, y)) {
                    continue;
                }
                let d = from
                    .iter()
                    .map(|&(a, b)| {
                        ((x as i64 - a as i64).pow(2) + (y as i64 - b as i64).pow(2)) as u64
                    })
                    .min()
                    .unwrap_or(0);
                let cand = (d, std::cmp::Reverse(self.idx(x, y)));
                if best.is_none_or(|b| cand > b) {
                    best = Some(cand);
                }
            }
        }
        best.map(|(_, std::cmp::Reverse(i))| (i as u32 % self.d.width(), i as u32 / self.d.width()))
    }

    /// Nodes of the cell for key `k` (its corners on `k`, else a seed) and
    /// its check points.
    fn plan(&self, c: &Cell, k: u32) -> Plan {
        let mut nodes: Vec<(u32, u32)> = c
            .corners()
            .into_iter()
            .filter(|&(x, y)| self.key_at(x, y) == k)
            .collect();
        nodes.dedup();
        let corners_on = nodes.len();
        if nodes.is_empty() {
            nodes.extend(self.nearest_centre(c, k, &[]));
        }
        let mut checks = Vec::new();
        if nodes.is_empty() || c.terminal() {
            return Plan { nodes, checks };
        }
        checks.extend(self.nearest_centre(c, k, &nodes));
        let whole =
            corners_on == 4 && (c.y0..=c.y1).all(|y| (c.x0..=c.x1).all(|x| self.key_at(x, y) == k));
        if !whole {
            let mut taken = nodes.clone();
            taken.extend_from_slice(&checks);
            checks.extend(self.farthest(c, k, &taken));
        }
        Plan { nodes, checks }
    }

    fn decide_all(&mut self) {
        let (w, h) = (self.d.width(), self.d.height());
        let mut sub_keys: HashMap<usize, Vec<u32>> = HashMap::new();
        for run in self.d.runs {
            let mut ks: Vec<u32> = self.d.subsamples[run.start..run.end]
                .iter()
                .map(|(_, s)| s.key)
                .filter(|&k| k >= KEY_GROUND)
                .collect();
            ks.sort_unstable();
            ks.dedup();
            if !ks.is_empty() {
                sub_keys.insert(run.pixel, ks);
            }
        }
        let s0 = COARSE_SPACING_PX;
        let mut work: Vec<(Cell, u32)> = Vec::new();
        let nx = ((w - 1).div_ceil(s0)).max(1);
        let ny = ((h - 1).div_ceil(s0)).max(1);
        for cy in 0..ny {
            for cx in 0..nx {
                let c = Cell {
                    x0: cx * s0,
                    x1: (cx * s0 + s0).min(w - 1),
                    y0: cy * s0,
                    y1: (cy * s0 + s0).min(h - 1),
                };
                for k in self.keys_in(&c, &sub_keys) {
                    work.push((c, k));
                }
            }
        }
        while !work.is_empty() {
            // Phase A: nodes and check points, evaluated in one batch.
            let plans: Vec<Plan> = work.par_iter().map(|(c, k)| self.plan(c, *k)).collect();
            let need: Vec<usize> = plans
                .iter()
                .flat_map(|p| p.nodes.iter().chain(p.checks.iter()))
                .map(|&(x, y)| self.idx(x, y))
                .collect();
            self.evaluate(need);
            // Phase B: each check point predicted from the other nodes.
            let decisions: Vec<Decision> = work
                .par_iter()
                .zip(&plans)
                .map(|((c, k), Plan { nodes, checks })| {
                    if nodes.is_empty() || c.terminal() || checks.is_empty() {
                        return Decision::Accept(c.size().max(1));
                    }
                    let reach = c.size().max(1);
                    let pass = checks.iter().all(|&(x, y)| {
                        let i = self.idx(x, y);
                        let exact = self.node[i];
                        let s = &self.d.centers[i];
                        let pred = self.fit(x as f64, y as f64, s.point, *k, reach, Some(i));
                        let tol = self.d.tolerance * exact.abs().max(self.d.floor_lux);
                        pred.is_some_and(|p| (exact - p).abs() <= tol)
                    });
                    if pass {
                        Decision::Accept(reach)
                    } else {
                        Decision::Refine
                    }
                })
                .collect();
            let mut next = Vec::new();
            for ((c, k), decision) in work.iter().zip(decisions) {
                self.decisions.insert((*c, *k), decision);
                if decision == Decision::Refine {
                    for child in c.children() {
                        if self.keys_in(&child, &sub_keys).contains(k) {
                            next.push((child, *k));
                        }
                    }
                }
            }
            next.sort_unstable_by_key(|(c, k)| (c.y0, c.x0, c.y1, c.x1, *k));
            next.dedup();
            work = next;
        }
    }

    /// The fitted diffuse illuminance of sample `s` at image position
    /// (sx, sy), or `None` if no node serves it.
    fn lookup(&self, sx: f64, sy: f64, s: &Sample) -> Option<f64> {
        let (w, h) = (self.d.width(), self.d.height());
        let cx = (sx - 0.5).clamp(0.0, (w - 1) as f64);
        let cy = (sy - 0.5).clamp(0.0, (h - 1) as f64);
        let s0 = COARSE_SPACING_PX;
        let nx = ((w - 1).div_ceil(s0)).max(1);
        let ny = ((h - 1).div_ceil(s0)).max(1);
        let gx = ((cx / s0 as f64) as u32).min(nx - 1);
        let gy = ((cy / s0 as f64) as u32).min(ny - 1);
        let mut cell = Cell {
            x0: gx * s0,
            x1: (gx * s0 + s0).min(w - 1),
            y0: gy * s0,
            y1: (gy * s0 + s0).min(h - 1),
        };
        loop {
            match self.decisions.get(&(cell, s.key))? {
                Decision::Refine => cell = cell.child_at(cx, cy),
                Decision::Accept(reach) => {
                    return self.fit(cx, cy, s.point, s.key, *reach, None);
                }
            }
        }
    }

    /// Whether the straight run of pixels from (x0, y0) to the node (x1, y1)
    /// shows key `k` all the way (end points excluded).
    fn joined(&self, x0: i64, y0: i64, x1: i64, y1: i64, k: u32) -> bool {
        let (dx, dy) = ((x1 - x0).abs(), (y1 - y0).abs());
        let n = dx.max(dy);
        for j in 1..n {
            let x = x0 + ((x1 - x0) * j + n / 2 * (x1 - x0).signum()) / n;
            let y = y0 + ((y1 - y0) * j + n / 2 * (y1 - y0).signum()) / n;
            if self.key_at(x as u32, y as u32) != k {
                return false;
            }
        }
        true
    }

    /// Moving least-squares fit of key `k`'s nodes around centre position
    /// (cx, cy) (pixel units, pixel centres at integers) whose surface point
    /// is `p`, with reach `FIT_RADIUS_CELLS · reach` pixels, leaving out
    /// node `skip`; `None` if no node is within reach.
    fn fit(
        &self,
        cx: f64,
        cy: f64,
        p: DVec3,
        k: u32,
        reach: u32,
        skip: Option<usize>,
    ) -> Option<f64> {
        let (w, h) = (self.d.width() as i64, self.d.height() as i64);
        let radius = FIT_RADIUS_CELLS * reach as f64;
        let r = radius.ceil() as i64;
        let px = (cx.round() as i64).clamp(0, w - 1);
        let py = (cy.round() as i64).clamp(0, h - 1);
        let (e1, e2) = self.axes[k as usize];
        // (u, v, value, weight) of the nodes within reach.
        let mut pts: Vec<(f64, f64, f64, f64)> = Vec::new();
        let mut scale: f64 = 0.0;
        let (bs, bw) = (BUCKET_PX as i64, self.d.width().div_ceil(BUCKET_PX) as i64);
        let (bx0, bx1) = ((px - r).max(0) / bs, (px + r).min(w - 1) / bs);
        let (by0, by1) = ((py - r).max(0) / bs, (py + r).min(h - 1) / bs);
        for bucket in (by0..=by1).flat_map(|by| (bx0..=bx1).map(move |bx| (by * bw + bx) as usize))
        {
            for &node in &self.buckets[bucket] {
                let i = node as usize;
                if Some(i) == skip {
                    continue;
                }
                let (x, y) = (i as i64 % w, i as i64 / w);
                let s = &self.d.centers[i];
                if s.key != k {
                    continue;
                }
                let (ddx, ddy) = (x as f64 - cx, y as f64 - cy);
                let d2 = (ddx * ddx + ddy * ddy) / (radius * radius);
                if d2 >= 1.0 {
                    continue;
                }
                if !self.joined(px, py, x, y, k) {
                    continue;
                }
                let q = s.point - p;
                let (u, v) = (q.dot(e1), q.dot(e2));
                scale = scale.max(u.abs()).max(v.abs());
                let taper = (1.0 - d2) * (1.0 - d2);
                let weight = taper / (d2 * FIT_RADIUS_CELLS * FIT_RADIUS_CELLS + WEIGHT_SOFTENING);
                pts.push((u, v, self.node[i], weight));
            }
        }
        if pts.is_empty() {
            return None;
        }
        if pts.len() == 1 || scale == 0.0 {
            return Some(pts[0].2);
        }
        // Normal equations of the quadratic 1, u, v, u², uv, v².
        let mut a = [[0.0f64; 6]; 6];
        let mut b = [0.0f64; 6];
        let mut wsum = 0.0;
        for &(u, v, e, wt) in &pts {
            let (u, v) = (u / scale, v / scale);
            let phi = [1.0, u, v, u * u, u * v, v * v];
            for r in 0..6 {
                for c in 0..6 {
                    a[r][c] += wt * phi[r] * phi[c];
                }
                b[r] += wt * phi[r] * e;
            }
            wsum += wt;
        }
        for (r, row) in a.iter_mut().enumerate().skip(1) {
            row[r] += RIDGE * wsum;
        }
        let c0 = solve6(a, b)?;
        Some(c0.max(0.0))
    }
}

/// The first unknown of the symmetric positive definite system a·x = b
/// (Cholesky), or `None` if it is not positive definite.
fn solve6(a: [[f64; 6]; 6], b: [f64; 6]) -> Option<f64> {
    let mut l = [[0.0f64; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            let s = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if s <= 0.0 {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    let mut y = [0.0f64; 6];
    for i in 0..6 {
        y[i] = (b[i] - (0..i).map(|k| l[i][k] * y[k]).sum::<f64>()) / l[i][i];
    }
    let mut x = [0.0f64; 6];
    for i in (0..6).rev() {
        x[i] = (y[i] - (i + 1..6).map(|k| l[k][i] * x[k]).sum::<f64>()) / l[i][i];
    }
    Some(x[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_axes_are_orthonormal_and_in_the_plane() {
        for n in [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            DVec3::new(1.0, 2.0, -3.0).normalize(),
            DVec3::new(-0.7, 0.1, 0.7).normalize(),
        ] {
            let (e1, e2) = plane_axes(n);
            for (a, b) in [(e1, e1), (e2, e2)] {
                assert!((a.dot(b) - 1.0).abs() < 1e-12);
            }
            for (a, b) in [(e1, e2), (e1, n), (e2, n)] {
                assert!(a.dot(b).abs() < 1e-12);
            }
        }
    }

    /// Weighted least squares through nodes of an exact quadratic recovers
    /// its value at the origin (the ridge aside).
    #[test]
    fn quadratic_fit_reproduces_a_quadratic() {
        let f = |u: f64, v: f64| 3.0 + 0.5 * u - 0.25 * v + 0.8 * u * u - 0.3 * u * v + 0.6 * v * v;
        let mut a = [[0.0f64; 6]; 6];
        let mut b = [0.0f64; 6];
        for i in -2..=2 {
            for j in -2..=2 {
                let (u, v) = (i as f64 * 0.4 + 0.1, j as f64 * 0.4 - 0.05);
                let w = 1.0 / (1.0 + u * u + v * v);
                let phi = [1.0, u, v, u * u, u * v, v * v];
                for r in 0..6 {
                    for c in 0..6 {
                        a[r][c] += w * phi[r] * phi[c];
                    }
                    b[r] += w * phi[r] * f(u, v);
                }
            }
        }
        let c0 = solve6(a, b).expect("positive definite");
        assert!((c0 - f(0.0, 0.0)).abs() < 1e-12, "{c0}");
    }

    #[test]
    fn a_singular_system_is_refused() {
        // Every node at one place: only the constant is determined.
        let mut a = [[0.0f64; 6]; 6];
        for row in &mut a {
            for c in row.iter_mut() {
                *c = 1.0;
            }
        }
        assert!(solve6(a, [1.0; 6]).is_none());
    }
}
