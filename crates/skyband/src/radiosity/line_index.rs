//! Counting the sorted lines of a base grid at or below a coordinate
//! (`radiosity/patches.rs`, `BaseGrid`): every lookup of a point's base
//! cell needs it, and a façade cut by its fins has hundreds of lines.
//!
//! A bucket table over [0, 1] with m buckets, m the number of lines:
//! bucket b = ⌊x·m⌋ (clamped to the table) stores how many lines have
//! ⌊l·m⌋ < b. Rounding is monotone, so each of those lines is at or below
//! x, and each line of a later bucket is above it; the count ends with a
//! binary search among the lines of x's own bucket. The same count as a
//! binary search over all the lines (which was 3 % of an exterior image's
//! time), for any x, NaN included.

/// The bucket table of one sorted list of lines.
#[derive(Clone, Debug, Default)]
pub(crate) struct LineIndex {
    /// Per bucket b (and one past the last), how many lines lie in the
    /// buckets before it.
    before_bucket: Vec<u32>,
}

impl LineIndex {
    /// The table of `lines` (sorted).
    pub(crate) fn new(lines: &[f64]) -> LineIndex {
        let m = lines.len().max(1);
        let mut before_bucket = vec![0u32; m + 1];
        let mut k = 0;
        for (b, slot) in before_bucket.iter_mut().enumerate() {
            while k < lines.len() && Self::bucket(lines[k], m) < b {
                k += 1;
            }
            *slot = k as u32;
        }
        LineIndex { before_bucket }
    }

    /// ⌊x·m⌋ clamped to [0, m − 1] (0 for NaN).
    #[inline]
    fn bucket(x: f64, m: usize) -> usize {
        ((x * m as f64) as isize).clamp(0, m as isize - 1) as usize
    }

    /// How many of `lines` (those the table was made of) are ≤ x.
    #[inline]
    pub(crate) fn count_at_or_below(&self, lines: &[f64], x: f64) -> usize {
        let m = self.before_bucket.len() - 1;
        let b = Self::bucket(x, m);
        let (start, end) = (
            self.before_bucket[b] as usize,
            self.before_bucket[b + 1] as usize,
        );
        start + lines[start..end].partition_point(|&l| l <= x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bucket table counts the lines at or below x as a binary search
    /// does, for uneven lines, at the lines themselves, between them and
    /// outside [0, 1].
    #[test]
    fn a_line_index_counts_as_a_binary_search() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut rnd = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in [1, 2, 3, 7, 40, 300] {
            let mut lines: Vec<f64> = (0..n).map(|_| rnd().powi(3)).collect();
            // 0.5 + 1e-17 rounds to 0.5: a line given twice.
            lines.extend([0.0, 1.0, 0.5, 0.5 + 1e-17, 1.0 / 3.0]);
            lines.sort_by(f64::total_cmp);
            let index = LineIndex::new(&lines);
            let mut probes: Vec<f64> = (0..2000).map(|_| 1.2 * rnd() - 0.1).collect();
            probes.extend(lines.iter().flat_map(|&l| [l, l.next_up(), l.next_down()]));
            probes.push(f64::NAN);
            for p in probes {
                assert_eq!(
                    index.count_at_or_below(&lines, p),
                    lines.partition_point(|&l| l <= p),
                    "n = {n}, x = {p}"
                );
            }
        }
    }
}
