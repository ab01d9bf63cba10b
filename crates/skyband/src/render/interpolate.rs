//! Diffuse illuminance for every image sample, by exact evaluation where it
//! matters and interpolation with an error test elsewhere.
//!
//! The band kernel costs milliseconds per point in a city scene, so it cannot
//! run for every sample of an image. Direct sun needs no such care (one
//! shadow ray per sample, in [`super::trace`]); what is interpolated is the
//! *diffuse* illuminance (sky, ground and, later, interreflected light —
//! `Illuminance::sky_lux`), which is continuous over each plane of the scene.
//!
//! The scheme is a quadtree over the image, decided separately for every
//! surface key (plane and material, [`super::trace::SurfaceKeys`]) present in a
//! cell, in the spirit of Radiance rpict's adaptive pixel sampling (`-ps`,
//! `-pt`) but with the error measured, not guessed:
//!
//! 1. cells start [`COARSE_SPACING_PX`] pixels wide; their corners are pixel
//!    centres, where the kernel is run exactly ("nodes");
//! 2. for a key K in a cell, check points are evaluated exactly and compared
//!    with the interpolation from the corners on K: the centre pixel (or,
//!    when it shows something else, the pixel of K nearest the centre), and
//!    in a cell where some corners show other surfaces also the pixel of K
//!    farthest from K's corners, where extrapolation reaches farthest.
//!    Within `tolerance · max(E, floor)` at every check point the cell is
//!    accepted for K, otherwise it is split in four (check points become
//!    corners of the children or stay nodes, so no evaluation is wasted),
//!    down to cells one pixel wide, whose corners are all nodes;
//! 3. the interpolation is bilinear in screen space over E/z and 1/z (z the
//!    view depth), which is exact for illuminance varying linearly over a
//!    plane seen in perspective; an accepted cell whose centre is a node
//!    of K interpolates on the four triangles through it instead. Corners
//!    that show another surface are filled by extrapolation from those on
//!    K: with three, the parallelogram rule; with two on an edge, linearly
//!    through the node one cell farther out when it shows K (else copied);
//!    with two on a diagonal, their mean; with one, the same along each axis;
//! 4. a key that no corner of a cell shows (a sliver, a small face) has the
//!    cell split while it is wider than [`ORPHAN_SPACING_PX`], then takes the
//!    node of K nearest the cell's centre as its value; samples left with no
//!    node of their key (sub-pixel features seen only by anti-aliasing
//!    samples) are evaluated exactly.
//!
//! With the default tolerance the rendered luminance stays within about
//! 0.3–0.6 % RMS of evaluating the kernel at every sample, for 5–15 % of the
//! evaluations (tests `render.rs` and `render_accuracy.rs`).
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

use super::camera::{Camera, Projection};
use super::trace::{Sample, SurfaceKeys, KEY_GROUND};

/// Width of the coarsest cells, pixels.
pub const COARSE_SPACING_PX: u32 = 32;
/// Cells this narrow are not split for a failed check (pixels); at 1 the
/// refinement goes down to cells whose corners are adjacent pixels.
pub const MIN_SPACING_PX: u32 = 1;
/// A key no corner shows: split the cell while it is wider than this, then
/// use one exact node inside it (pixels).
pub const ORPHAN_SPACING_PX: u32 = 4;
/// The error test's absolute floor, as a fraction of the unobstructed
/// horizontal sky illuminance: below 2 % of daylight, errors are judged
/// against that level instead (deep shadow would otherwise need exact
/// evaluation everywhere for invisible differences).
pub const FLOOR_FRACTION: f64 = 0.02;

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

#[derive(Clone, Copy, Debug, PartialEq)]
enum Decision {
    Accept,
    /// The value of one node (pixel index) for the whole cell.
    Constant(usize),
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

struct State<'a, F: Fn(DVec3, DVec3) -> f64 + Sync> {
    d: &'a Diffuse<'a>,
    eval: &'a F,
    node: Vec<f64>,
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
        let mut st = State {
            d: self,
            eval,
            node: vec![f64::NAN; self.centers.len()],
            decisions: HashMap::new(),
            count: &count,
            progress,
        };
        st.decide_all();
        // Which samples need an exact evaluation of their own?
        let w = self.width();
        let mut orphans: Vec<usize> = Vec::new();
        let mut orphan_of: HashMap<(usize, u32), usize> = HashMap::new();
        let mut sub_source: Vec<Option<usize>> = vec![None; self.subsamples.len()];
        for run in self.runs {
            for (i, ((sx, sy), s)) in self.subsamples[run.start..run.end]
                .iter()
                .enumerate()
                .map(|(j, v)| (run.start + j, v))
            {
                if !s.is_surface() || st.lookup(*sx, *sy, s.key).is_some() {
                    continue;
                }
                let k = *orphan_of.entry((run.pixel, s.key)).or_insert_with(|| {
                    orphans.push(i);
                    i
                });
                sub_source[i] = Some(k);
            }
        }
        let orphan_values: Vec<f64> = orphans
            .par_iter()
            .map(|&i| {
                let s = &self.subsamples[i].1;
                let e = eval(s.point, s.normal);
                count.fetch_add(1, Ordering::Relaxed);
                progress(1);
                e
            })
            .collect();
        let orphan_value: HashMap<usize, f64> =
            orphans.iter().copied().zip(orphan_values).collect();

        let centers: Vec<f64> = (0..self.centers.len())
            .into_par_iter()
            .map(|i| {
                let s = &self.centers[i];
                if !s.is_surface() {
                    return 0.0;
                }
                if !st.node[i].is_nan() {
                    return st.node[i];
                }
                let (x, y) = ((i as u32 % w) as f64 + 0.5, (i as u32 / w) as f64 + 0.5);
                st.lookup(x, y, s.key).unwrap_or(0.0)
            })
            .collect();
        let subs: Vec<f64> = (0..self.subsamples.len())
            .into_par_iter()
            .map(|i| {
                let ((sx, sy), s) = &self.subsamples[i];
                if !s.is_surface() {
                    return 0.0;
                }
                match sub_source[i] {
                    Some(k) => orphan_value[&k],
                    None => st.lookup(*sx, *sy, s.key).unwrap_or(0.0),
                }
            })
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
        for (i, e) in pixels.into_iter().zip(values) {
            self.node[i] = e;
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

    /// The check point of key `k` in the cell: its centre pixel if that
    /// shows `k`, else the pixel of `k` nearest the centre that is not a
    /// corner.
    fn check_point(&self, c: &Cell, k: u32) -> Option<(u32, u32)> {
        let (xm, ym) = c.mid();
        let corners = c.corners();
        if !corners.contains(&(xm, ym)) && self.key_at(xm, ym) == k {
            return Some((xm, ym));
        }
        self.representative(c, k)
            .map(|i| (i as u32 % self.d.width(), i as u32 / self.d.width()))
            .filter(|p| !corners.contains(p))
    }

    /// The pixel of key `k` in the cell farthest from the corners that show
    /// `k` (ties to the lowest index): where extrapolation errs most.
    fn farthest(&self, c: &Cell, k: u32) -> Option<(u32, u32)> {
        let on: Vec<(u32, u32)> = c
            .corners()
            .into_iter()
            .filter(|&(x, y)| self.key_at(x, y) == k)
            .collect();
        let mut best: Option<(u64, std::cmp::Reverse<usize>)> = None;
        for y in c.y0..=c.y1 {
            for x in c.x0..=c.x1 {
                if self.key_at(x, y) != k || on.contains(&(x, y)) {
                    continue;
                }
                let d = on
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

    /// The pixel of key `k` in the cell, not a corner, nearest its centre
    /// (ties to the lowest index).
    fn representative(&self, c: &Cell, k: u32) -> Option<usize> {
        let (xm, ym) = c.mid();
        let corners = c.corners();
        let mut best: Option<(u64, usize)> = None;
        for y in c.y0..=c.y1 {
            for x in c.x0..=c.x1 {
                if self.key_at(x, y) != k || corners.contains(&(x, y)) {
                    continue;
                }
                let d = (x as i64 - xm as i64).pow(2) + (y as i64 - ym as i64).pow(2);
                let cand = (d as u64, self.idx(x, y));
                if best.is_none_or(|b| cand < b) {
                    best = Some(cand);
                }
            }
        }
        best.map(|b| b.1)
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
            // Phase A: the corners on each key and the check points.
            let mut need = Vec::new();
            let mut checks: Vec<Vec<(u32, u32)>> = Vec::with_capacity(work.len());
            for (c, k) in &work {
                let mut present = 0;
                for (x, y) in c.corners() {
                    if self.key_at(x, y) == *k {
                        need.push(self.idx(x, y));
                        present += 1;
                    }
                }
                let mut check = Vec::new();
                if present > 0 && !c.terminal() {
                    check.extend(self.check_point(c, *k));
                    if present < 4 {
                        // Where the extrapolation reaches farthest.
                        check.extend(self.farthest(c, *k).filter(|p| !check.contains(p)));
                    }
                }
                for &(x, y) in &check {
                    need.push(self.idx(x, y));
                }
                checks.push(check);
            }
            self.evaluate(need);
            // Phase B: decide, and collect the next level's work.
            let mut next = Vec::new();
            let mut constants = Vec::new();
            for ((c, k), check) in work.iter().zip(checks) {
                let present = c
                    .corners()
                    .iter()
                    .filter(|(x, y)| self.key_at(*x, *y) == *k)
                    .count();
                let decision = if c.terminal() {
                    Decision::Accept
                } else if present == 0 {
                    if c.size() > ORPHAN_SPACING_PX {
                        Decision::Refine
                    } else {
                        match self.representative(c, *k) {
                            Some(p) => {
                                constants.push(p);
                                Decision::Constant(p)
                            }
                            None => Decision::Accept,
                        }
                    }
                } else if !check.is_empty() {
                    let pass = check.iter().all(|&(x, y)| {
                        let exact = self.node[self.idx(x, y)];
                        let pred = self
                            .interpolate(c, *k, x as f64, y as f64, false)
                            .unwrap_or(f64::NAN);
                        let tol = self.d.tolerance * exact.abs().max(self.d.floor_lux);
                        (exact - pred).abs() <= tol
                    });
                    if pass || c.size() <= MIN_SPACING_PX {
                        Decision::Accept
                    } else {
                        Decision::Refine
                    }
                } else {
                    Decision::Accept
                };
                self.decisions.insert((*c, *k), decision);
                if decision == Decision::Refine {
                    for child in c.children() {
                        if self.keys_in(&child, &sub_keys).contains(k) {
                            next.push((child, *k));
                        }
                    }
                }
            }
            self.evaluate(constants);
            next.sort_unstable_by_key(|(c, k)| (c.y0, c.x0, c.y1, c.x1, *k));
            next.dedup();
            work = next;
        }
    }

    /// The diffuse illuminance of key `k` at image position (sx, sy), or
    /// `None` if no node serves it.
    fn lookup(&self, sx: f64, sy: f64, k: u32) -> Option<f64> {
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
            match self.decisions.get(&(cell, k))? {
                Decision::Refine => cell = cell.child_at(cx, cy),
                Decision::Constant(p) => return Some(self.node[*p]),
                Decision::Accept => return self.interpolate(&cell, k, cx, cy, true),
            }
        }
    }

    /// The value of key `k` extrapolated from the node at `from` (value
    /// `e`) to the pixel `to`: linearly through the node as far beyond `from`
    /// on the other side, if that pixel is a node of `k`, else constant.
    /// Held within [0, 2e].
    fn extrapolate(&self, k: u32, from: (u32, u32), to: (u32, u32), e: f64) -> f64 {
        let bx = 2 * from.0 as i64 - to.0 as i64;
        let by = 2 * from.1 as i64 - to.1 as i64;
        if bx < 0 || by < 0 || bx >= self.d.width() as i64 || by >= self.d.height() as i64 {
            return e;
        }
        let i = self.idx(bx as u32, by as u32);
        if self.d.centers[i].key != k || self.node[i].is_nan() {
            return e;
        }
        (2.0 * e - self.node[i]).clamp(0.0, 2.0 * e)
    }

    /// Interpolation of key `k` in cell `c` at centre coordinates (cx, cy)
    /// from the corners on `k` (see the module documentation); with
    /// `use_centre`, through the cell's centre node too where it is known
    /// (a fan of four triangles instead of the bilinear patch).
    fn interpolate(&self, c: &Cell, k: u32, cx: f64, cy: f64, use_centre: bool) -> Option<f64> {
        let corners = c.corners();
        let mut present = [false; 4];
        let mut e = [0.0f64; 4];
        let mut r = [1.0f64; 4];
        let perspective = self.d.camera.projection == Projection::Perspective;
        let mut exact_r = perspective;
        for (j, &(x, y)) in corners.iter().enumerate() {
            let i = self.idx(x, y);
            let s = &self.d.centers[i];
            if s.key == k && !self.node[i].is_nan() {
                present[j] = true;
                e[j] = self.node[i];
                if perspective {
                    r[j] = 1.0 / s.t;
                }
            } else if perspective {
                let dir = self.d.camera.ray(x as f64 + 0.5, y as f64 + 0.5);
                match dir.and_then(|d| {
                    self.d.keys.planes[k as usize].intersect(self.d.camera.position, d)
                }) {
                    Some(t) => r[j] = 1.0 / t,
                    None => exact_r = false,
                }
            }
        }
        let n = present.iter().filter(|p| **p).count();
        if n == 0 {
            return None;
        }
        if !exact_r {
            r = [1.0; 4];
        }
        // q = E/z at the corners; fill the missing ones.
        let mut q = [0.0f64; 4];
        for j in 0..4 {
            if present[j] {
                q[j] = e[j] * r[j];
            }
        }
        // Neighbours of corner j along x and along y, and its diagonal.
        const ALONG_X: [usize; 4] = [1, 0, 3, 2];
        const ALONG_Y: [usize; 4] = [2, 3, 0, 1];
        const DIAG: [usize; 4] = [3, 2, 1, 0];
        match n {
            4 => {}
            3 => {
                let m = (0..4).find(|&j| !present[j]).expect("one missing");
                let (a, b, d) = (ALONG_X[m], ALONG_Y[m], DIAG[m]);
                q[m] = q[a] + q[b] - q[d];
                if !exact_r {
                    r[m] = 1.0;
                }
            }
            2 => {
                let p: Vec<usize> = (0..4).filter(|&j| present[j]).collect();
                if DIAG[p[0]] == p[1] {
                    let mean = 0.5 * (e[p[0]] + e[p[1]]);
                    for j in 0..4 {
                        if !present[j] {
                            q[j] = mean * r[j];
                        }
                    }
                } else {
                    let along_x = ALONG_X[p[0]] == p[1];
                    for j in 0..4 {
                        if !present[j] {
                            let src = if along_x { ALONG_Y[j] } else { ALONG_X[j] };
                            q[j] = self.extrapolate(k, corners[src], corners[j], e[src]) * r[j];
                        }
                    }
                }
            }
            _ => {
                let p = (0..4).find(|&j| present[j]).expect("one present");
                let (ax, ay, d) = (ALONG_X[p], ALONG_Y[p], DIAG[p]);
                let ex = self.extrapolate(k, corners[p], corners[ax], e[p]);
                let ey = self.extrapolate(k, corners[p], corners[ay], e[p]);
                q[ax] = ex * r[ax];
                q[ay] = ey * r[ay];
                q[d] = (ex + ey - e[p]).max(0.0) * r[d];
            }
        }
        let (xm, ym) = c.mid();
        let centre = self.idx(xm, ym);
        let fan = use_centre
            && xm > c.x0
            && xm < c.x1
            && ym > c.y0
            && ym < c.y1
            && self.d.centers[centre].key == k
            && !self.node[centre].is_nan();
        let (num, den) = if fan {
            // The triangle (centre, corner a, corner b) that holds the point.
            let (mx, my) = (xm as f64, ym as f64);
            let pos = |j: usize| -> (f64, f64) {
                let (x, y) = corners[j];
                (x as f64, y as f64)
            };
            let rm = if perspective && exact_r {
                1.0 / self.d.centers[centre].t
            } else {
                1.0
            };
            let qm = self.node[centre] * rm;
            let mut best = (f64::NEG_INFINITY, 0.0, 0.0);
            for (a, b) in [(0usize, 1usize), (1, 3), (3, 2), (2, 0)] {
                let (ax, ay) = pos(a);
                let (bx, by) = pos(b);
                let det = (ax - mx) * (by - my) - (bx - mx) * (ay - my);
                if det == 0.0 {
                    continue;
                }
                let la = ((cx - mx) * (by - my) - (bx - mx) * (cy - my)) / det;
                let lb = ((ax - mx) * (cy - my) - (cx - mx) * (ay - my)) / det;
                let lm = 1.0 - la - lb;
                let worst = la.min(lb).min(lm);
                if worst > best.0 {
                    best = (
                        worst,
                        lm * qm + la * q[a] + lb * q[b],
                        lm * rm + la * r[a] + lb * r[b],
                    );
                }
            }
            (best.1, best.2)
        } else {
            let u = if c.x1 > c.x0 {
                ((cx - c.x0 as f64) / (c.x1 - c.x0) as f64).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let v = if c.y1 > c.y0 {
                ((cy - c.y0 as f64) / (c.y1 - c.y0) as f64).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let wts = [(1.0 - u) * (1.0 - v), u * (1.0 - v), (1.0 - u) * v, u * v];
            let (mut num, mut den) = (0.0, 0.0);
            for j in 0..4 {
                num += wts[j] * q[j];
                den += wts[j] * r[j];
            }
            (num, den)
        };
        if den <= 0.0 || !den.is_finite() {
            return None;
        }
        Some((num / den).max(0.0))
    }
}
