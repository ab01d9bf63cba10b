//! Occlusion culling along a sample line.
//!
//! While the BVH is walked front to back, each sample line keeps the union of
//! the opaque segments found so far as disjoint intervals of pseudo angle α,
//! each with an upper bound on the distance of what covers it. A node or
//! segment whose α range lies inside one interval and whose nearest point is
//! farther than that bound cannot be seen on that line and is skipped. This
//! keeps the cost of a point in a large scene close to the size of what it
//! sees rather than of the scene.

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
        if hi <= lo {
            return;
        }
        let a = self.spans.partition_point(|s| s.1 <= lo);
        let b = self.spans.partition_point(|s| s.0 < hi);
        let out = &mut self.scratch;
        out.clear();
        // Pushes a span, coalescing it with the previous one when the bounds match.
        let mut push = |span: (f64, f64, f64)| match out.last_mut() {
            Some(last) if last.1 == span.0 && last.2 == span.2 => last.1 = span.1,
            _ => out.push(span),
        };
        let mut cursor = lo;
        for &(slo, shi, d) in &self.spans[a..b] {
            if slo > cursor {
                push((cursor, slo, depth));
            }
            if slo < lo {
                push((slo, lo, d));
            }
            push((slo.max(lo), shi.min(hi), d.min(depth)));
            if shi > hi {
                push((hi, shi, d));
            }
            cursor = shi;
        }
        if cursor < hi {
            push((cursor, hi, depth));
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
    fn distance_to_segment() {
        assert!((segment_min_distance([-1.0, 2.0], [1.0, 2.0]) - 2.0).abs() < 1e-15);
        assert!((segment_min_distance([1.0, 1.0], [2.0, 1.0]) - 2f64.sqrt()).abs() < 1e-15);
    }
}
