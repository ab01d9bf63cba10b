//! Occlusion culling along a sample line.
//!
//! While the BVH is walked front to back, each sample line keeps the union of
//! the opaque segments found so far as disjoint intervals of pseudo angle α,
//! each with an upper bound on the distance of what covers it. A node or
//! segment whose α range lies inside one interval and whose nearest point is
//! farther than that bound cannot be seen on that line and is skipped. This
//! keeps the cost of a point in a large scene close to the size of what it
//! sees rather than of the scene.

/// Adjacent covered intervals whose depth bounds are within this ratio are
/// kept as one, under the larger bound (a weaker but still valid bound; the
/// culling stays conservative).
const DEPTH_MERGE_RATIO: f64 = 1.25;

/// Opaque coverage of one sample line: disjoint intervals of pseudo angle,
/// each with an upper bound on the depth of the nearest opaque surface there.
#[derive(Clone, Debug, Default)]
pub struct Coverage {
    /// (lo, hi, depth bound), sorted and disjoint.
    spans: Vec<(f64, f64, f64)>,
    scratch: Vec<(f64, f64, f64)>,
}

impl Coverage {
    pub fn clear(&mut self) {
        self.spans.clear();
    }

    /// True when [lo, hi] is covered without gaps by intervals whose depth
    /// bounds are all at most `min_distance`.
    #[inline]
    pub fn hides(&self, lo: f64, hi: f64, min_distance: f64) -> bool {
        let mut k = self.spans.partition_point(|s| s.1 < lo);
        let mut reach = lo;
        while k < self.spans.len() {
            let (slo, shi, depth) = self.spans[k];
            if slo > reach || depth > min_distance {
                return false;
            }
            reach = shi;
            if reach >= hi {
                return true;
            }
            k += 1;
        }
        false
    }

    /// Adds an opaque piece covering [lo, hi] no deeper than `depth`.
    pub fn add(&mut self, lo: f64, hi: f64, depth: f64) {
        self.add_pieces(&[(lo, hi, depth)]);
    }

    /// Adds opaque pieces `(lo, hi, depth bound)`, sorted by `lo` and not
    /// overlapping, in one merge with the existing spans: where both cover,
    /// the smaller bound holds.
    pub fn add_pieces(&mut self, pieces: &[(f64, f64, f64)]) {
        let pieces = pieces.iter().filter(|p| p.1 > p.0);
        let mut pieces = pieces.peekable();
        let Some(&&(lo, _, _)) = pieces.peek() else {
            return;
        };
        let hi = pieces.clone().last().map_or(lo, |p| p.1);
        let a = self.spans.partition_point(|s| s.1 <= lo);
        let b = a + self.spans[a..].partition_point(|s| s.0 < hi);
        // Fast path: one piece already covered at least as near.
        if b == a + 1 && pieces.clone().count() == 1 {
            let (slo, shi, d) = self.spans[a];
            let (_, _, depth) = **pieces.peek().expect("one piece");
            if slo <= lo && shi >= hi && d <= depth {
                return;
            }
        }
        let out = &mut self.scratch;
        out.clear();
        // Neighbours whose bounds differ by less than DEPTH_MERGE_RATIO merge
        // under the larger bound (still an upper bound), which keeps the list
        // short where many pieces at slowly varying depth meet.
        let mut push = |span: (f64, f64, f64)| {
            if span.1 <= span.0 {
                return;
            }
            match out.last_mut() {
                Some(last)
                    if last.1 == span.0
                        && last.2.max(span.2) <= DEPTH_MERGE_RATIO * last.2.min(span.2) =>
                {
                    last.1 = span.1;
                    last.2 = last.2.max(span.2);
                }
                _ => out.push(span),
            }
        };
        // Sweep the union of the breakpoints of both lists over [min lo, max hi].
        let old = &self.spans[a..b];
        let (mut i, mut cursor) = (0usize, lo.min(old.first().map_or(lo, |s| s.0)));
        let end = hi.max(old.last().map_or(hi, |s| s.1));
        let mut piece = pieces.next();
        while cursor < end {
            // Skip what lies behind the cursor.
            while i < old.len() && old[i].1 <= cursor {
                i += 1;
            }
            while piece.is_some_and(|p| p.1 <= cursor) {
                piece = pieces.next();
            }
            let s = old.get(i).filter(|s| s.0 <= cursor);
            let p = piece.filter(|p| p.0 <= cursor);
            let next_start = |x: Option<f64>, y: Option<f64>| match (x, y) {
                (Some(x), Some(y)) => x.min(y),
                (Some(x), None) | (None, Some(x)) => x,
                (None, None) => end,
            };
            let (stop, depth) = match (s, p) {
                (Some(s), Some(p)) => (s.1.min(p.1), s.2.min(p.2)),
                (Some(s), None) => (s.1.min(piece.map_or(end, |p| p.0)), s.2),
                (None, Some(p)) => (p.1.min(old.get(i).map_or(end, |s| s.0)), p.2),
                (None, None) => {
                    // A hole: jump to whatever starts next.
                    cursor = next_start(old.get(i).map(|s| s.0), piece.map(|p| p.0));
                    continue;
                }
            };
            push((cursor, stop, depth));
            cursor = stop;
        }
        if b - a == out.len() {
            self.spans[a..b].copy_from_slice(out);
        } else {
            self.spans.splice(a..b, out.iter().copied());
        }
    }
}

/// Distance from the origin to the segment q0–q1 (plane coordinates).
#[inline]
pub fn segment_min_distance(q0: [f64; 2], q1: [f64; 2]) -> f64 {
    let d = [q1[0] - q0[0], q1[1] - q0[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (-(q0[0] * d[0] + q0[1] * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (x, y) = (q0[0] + t * d[0], q0[1] + t * d[1]);
    (x * x + y * y).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverage_merges_and_hides() {
        let mut c = Coverage::default();
        c.add(0.2, 0.5, 3.0);
        c.add(0.7, 0.9, 2.0);
        assert!(c.hides(0.3, 0.4, 3.5));
        assert!(!c.hides(0.3, 0.4, 2.5), "nearer than the cover");
        assert!(!c.hides(0.4, 0.8, 10.0), "straddles a hole");
        c.add(0.5, 0.7, 1.0);
        assert!(c.hides(0.25, 0.85, 3.0));
        assert!(
            !c.hides(0.25, 0.85, 2.5),
            "part of it is only known to be nearer than 3"
        );
        assert!(c.hides(0.55, 0.65, 1.0));
        assert!(!c.hides(0.1, 0.3, 9.0));
        // A nearer piece over a far one lowers the bound where they overlap.
        c.add(0.0, 1.0, 0.5);
        assert!(c.hides(0.0, 1.0, 0.5));
    }

    #[test]
    fn hiding_is_sound_against_the_pieces_added() {
        // Whatever is reported hidden must be covered, at every α of the
        // query, by some added piece no deeper than the query's distance.
        let mut seed = 0x2545_F491_4F6C_DD1Du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200 {
            let mut c = Coverage::default();
            let mut added: Vec<(f64, f64, f64)> = Vec::new();
            for _ in 0..12 {
                let lo = 2.0 * rnd();
                let mut pieces = Vec::new();
                let mut x = lo;
                for _ in 0..1 + (rnd() * 4.0) as usize {
                    let y = (x + 0.3 * rnd()).min(2.0);
                    pieces.push((x, y, 1.0 + 9.0 * rnd()));
                    x = y;
                }
                c.add_pieces(&pieces);
                added.extend(pieces);
            }
            for _ in 0..50 {
                let lo = 2.0 * rnd();
                let hi = (lo + 0.5 * rnd()).min(2.0);
                let dist = 1.0 + 12.0 * rnd();
                if !c.hides(lo, hi, dist) {
                    continue;
                }
                for k in 0..=100 {
                    let a = lo + (hi - lo) * k as f64 / 100.0;
                    assert!(
                        added.iter().any(|&(l, h, d)| l <= a && a <= h && d <= dist),
                        "α = {a} reported hidden at distance {dist} but not covered"
                    );
                }
            }
        }
    }

    #[test]
    fn distance_to_segment() {
        assert!((segment_min_distance([-1.0, 2.0], [1.0, 2.0]) - 2.0).abs() < 1e-15);
        assert!((segment_min_distance([1.0, 1.0], [2.0, 1.0]) - 2f64.sqrt()).abs() < 1e-15);
    }
}
