//! The mean sun over each sub-cell of an element cell's regular split
//! (docs/annual.md, "Sun patches on surfaces").
//!
//! A cell whose sun a shadow's edge crosses is split into
//! [`CELL_SUN_SUBSAMPLES`]² equal parts (a parallelogram into a grid, a
//! triangle into up- and down-triangles, in the order of
//! [`super::Radiosity::cell_sub_points`]). A patch of sun narrower than a
//! part, sampled at the parts' centres, gains or loses whole parts: on a
//! 1.3 m cell a 15 cm strip of sun came out 11 % short. Instead the sun is
//! integrated exactly along [`CELL_SUN_LINES_PER_PART`] lines through each
//! row (or column) of parts, from its pieces between the casts' edges, and
//! each part takes the mean over its stretches of the lines: exact along
//! the lines, a midpoint rule across them. A strip whose lines meet
//! different suns has an edge running along them, where that midpoint rule
//! is coarse (a 15 cm strip of sun along a floor's rows came out 6 % too
//! bright): it takes [`CELL_SUN_LINES_ALONG_EDGE`] lines.

use glam::DVec3;

use super::CELL_SUN_SUBSAMPLES;

/// Lines through each row of parallelogram parts (each column of triangle
/// parts) along which the sun is integrated exactly.
pub const CELL_SUN_LINES_PER_PART: usize = 2;
/// Lines through a strip where the first ones met different suns (an edge
/// of the sun runs along them: a window's sill cast onto a floor whose
/// cells are aligned with the wall): the midpoint rule across them is
/// within 1/32 of a part's width there.
pub const CELL_SUN_LINES_ALONG_EDGE: usize = 16;

/// The sun's pieces along a segment: `pieces(from, to, piece)` calls
/// `piece(λ₀, τ)` for each stretch of constant transmittance τ in order, λ₀
/// where it starts (0 for the first; each ends where the next starts, the
/// last at 1).
pub type Pieces<'a> = dyn FnMut(DVec3, DVec3, &mut dyn FnMut(f64, f64)) + 'a;

/// The mean transmittance of the sun over each part of the cell with corner
/// `o` and sides `u`, `v` (a parallelogram when `quad`, else the triangle
/// x + y ≤ 1) split `n` parts a side (an element cell's
/// [`CELL_SUN_SUBSAMPLES`]), in the parts' order.
pub fn mean_sun(frame: (DVec3, DVec3, DVec3, bool), n: usize, pieces: &mut Pieces<'_>) -> Vec<f64> {
    // n² parts either way: n(n+1)/2 up- and n(n−1)/2 down-triangles.
    let parts = n * n;
    let mut work = StripWork::default();
    // Per strip, its lines' sums and the suns they all met (None where the
    // lines differ).
    let strips: Vec<(Vec<LineSum>, Option<Vec<f64>>)> = (0..n)
        .map(|strip| {
            let same = strip_lines(frame, n, strip, CELL_SUN_LINES_PER_PART, pieces, &mut work);
            (work.sums.clone(), same.then(|| work.first.clone()))
        })
        .collect();
    let (mut num, mut den) = (vec![0.0; parts], vec![0.0; parts]);
    for (strip, (sums, seen)) in strips.iter().enumerate() {
        // An edge of the sun along the lines shows as lines of a strip, or
        // of two strips side by side, that meet different suns: there the
        // strip takes more lines.
        let differs = |other: Option<usize>| {
            other
                .and_then(|k| strips.get(k))
                .is_some_and(|s| s.1 != *seen)
        };
        let fine = seen.is_none() || differs(strip.checked_sub(1)) || differs(Some(strip + 1));
        let sums = if fine {
            strip_lines(
                frame,
                n,
                strip,
                CELL_SUN_LINES_ALONG_EDGE,
                pieces,
                &mut work,
            );
            &work.sums
        } else {
            sums
        };
        for &(part, a, b) in sums {
            num[part] += a;
            den[part] += b;
        }
    }
    num.iter()
        .zip(&den)
        .map(|(&a, &b)| if b > 0.0 { a / b } else { 0.0 })
        .collect()
}

/// One stretch of a line in a part: (part, ∫ τ, length).
type LineSum = (usize, f64, f64);

/// Buffers of one strip's lines.
#[derive(Default)]
struct StripWork {
    stretches: Vec<(f64, f64, usize)>,
    sun: Vec<(f64, f64)>,
    first: Vec<f64>,
    /// Every stretch of every line.
    sums: Vec<LineSum>,
}

/// Integrates the sun along `lines` lines through strip `strip` (a row of
/// a parallelogram's parts, a column of a triangle's, `n` a side) into
/// `work.sums`; false when the lines met different sequences of
/// transmittance.
fn strip_lines(
    (o, u, v, quad): (DVec3, DVec3, DVec3, bool),
    n: usize,
    strip: usize,
    lines: usize,
    pieces: &mut Pieces<'_>,
    work: &mut StripWork,
) -> bool {
    work.sums.clear();
    let mut same = true;
    for l in 0..lines {
        let at = (strip as f64 + (l as f64 + 0.5) / lines as f64) / n as f64;
        work.stretches.clear();
        let (from, to) = if quad {
            // A line of constant y through row `strip`.
            work.stretches.extend((0..n).map(|i| {
                (
                    i as f64 / n as f64,
                    (i + 1) as f64 / n as f64,
                    strip * n + i,
                )
            }));
            (o + v * at, o + u + v * at)
        } else {
            // A line of constant x through column `strip`, from y = 0 to
            // 1 − x, in λ = y / (1 − x).
            triangle_column(n, strip, at, &mut work.stretches);
            (o + u * at, o + u * at + v * (1.0 - at))
        };
        let sun = &mut work.sun;
        sun.clear();
        pieces(from, to, &mut |start, tau| sun.push((start, tau)));
        if l == 0 {
            work.first.clear();
            work.first.extend(work.sun.iter().map(|s| s.1));
        } else if !work.sun.iter().map(|s| s.1).eq(work.first.iter().copied()) {
            same = false;
        }
        // A triangle's lines shorten towards its tip: each stretch counts
        // by its length, (1 − x) × its share of the line.
        let length = if quad { 1.0 } else { 1.0 - at };
        accumulate(&work.stretches, &work.sun, length, &mut work.sums);
    }
    same
}

/// The corners of part `index` of the cell with corner `o` and sides `u`,
/// `v` (a parallelogram when `quad`), in order around it, and how many
/// there are (4, or 3 for a triangle's part).
pub fn part_corners(
    (o, u, v, quad): (DVec3, DVec3, DVec3, bool),
    index: usize,
) -> ([DVec3; 4], usize) {
    let n = CELL_SUN_SUBSAMPLES;
    let at = |a: usize, b: usize| o + u * (a as f64 / n as f64) + v * (b as f64 / n as f64);
    if quad {
        let (a, b) = (index % n, index / n);
        return ([at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)], 4);
    }
    // Row a starts at a·(2n − a): up-triangle (a, b) at 2b, down at 2b + 1.
    let mut a = 0;
    while a + 1 < n && (a + 1) * (2 * n - a - 1) <= index {
        a += 1;
    }
    let k = index - a * (2 * n - a);
    let b = k / 2;
    if k.is_multiple_of(2) {
        ([at(a, b), at(a + 1, b), at(a, b + 1), at(a, b + 1)], 3)
    } else {
        (
            [at(a + 1, b), at(a + 1, b + 1), at(a, b + 1), at(a, b + 1)],
            3,
        )
    }
}

/// The parts that the line x = `x` (in column `a`, a ∈ [a/n, (a+1)/n))
/// crosses in a triangle cell of `n` parts a side, as (λ₀, λ₁, part) with
/// λ = y / (1 − x): in each square [a, a+1] × [b, b+1] (in units of 1/n)
/// the up-triangle (a, b) below the diagonal, the down-triangle above it.
fn triangle_column(n: usize, a: usize, x: f64, out: &mut Vec<(f64, f64, usize)>) {
    let nf = n as f64;
    let length = 1.0 - x;
    let lambda = |y: f64| (y / length).clamp(0.0, 1.0);
    let row_start = a * (2 * n - a);
    let fx = x * nf - a as f64;
    for b in 0..n - a {
        let (lo, split, hi) = (
            b as f64 / nf,
            (b as f64 + 1.0 - fx) / nf,
            (b + 1) as f64 / nf,
        );
        out.push((lambda(lo), lambda(split), row_start + 2 * b));
        if a + b + 1 < n {
            out.push((lambda(split), lambda(hi), row_start + 2 * b + 1));
        }
    }
}

/// Adds to `sums` each part of `stretches` ((λ₀, λ₁, part), in order
/// along the line) with the integral of the transmittance over it and its
/// length, both in units of `length` per unit of λ, the transmittance
/// piecewise constant as `sun` ((λ₀, τ) in order, each to the next's start,
/// the last to 1).
fn accumulate(
    stretches: &[(f64, f64, usize)],
    sun: &[(f64, f64)],
    length: f64,
    sums: &mut Vec<LineSum>,
) {
    let mut k = 0;
    for &(a, b, part) in stretches {
        if b <= a {
            continue;
        }
        let mut num = 0.0;
        while k + 1 < sun.len() && sun[k + 1].0 <= a {
            k += 1;
        }
        let mut j = k;
        while j < sun.len() {
            let (start, tau) = sun[j];
            let end = sun.get(j + 1).map_or(1.0, |s| s.0);
            if start >= b {
                break;
            }
            num += tau * (end.min(b) - start.max(a)).max(0.0);
            j += 1;
        }
        sums.push((part, num * length, (b - a) * length));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every part's corners enclose the point that the split's index of
    /// the part names, and the parts' areas sum to the cell's.
    #[test]
    fn part_corners_tile_the_cell() {
        let (o, u, v) = (
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.5, 1.5, 0.0),
        );
        let n = CELL_SUN_SUBSAMPLES;
        for quad in [true, false] {
            let mut area = 0.0;
            for index in 0..n * n {
                let (c, k) = part_corners((o, u, v, quad), index);
                let centre = c[..k].iter().sum::<DVec3>() / k as f64;
                // The part's own index from its centre's coordinates.
                let d = centre - o;
                let det = u.x * v.y - u.y * v.x;
                let (x, y) = (
                    (d.x * v.y - d.y * v.x) / det * n as f64,
                    (u.x * d.y - u.y * d.x) / det * n as f64,
                );
                let (a, b) = (x as usize, y as usize);
                let want = if quad {
                    a + n * b
                } else {
                    a * (2 * n - a) + 2 * b + usize::from(x - a as f64 + y - b as f64 > 1.0)
                };
                assert_eq!(index, want, "quad {quad}");
                area += (1..k - 1)
                    .map(|i| 0.5 * (c[i] - c[0]).cross(c[i + 1] - c[0]).length())
                    .sum::<f64>();
            }
            let full = u.cross(v).length() * if quad { 1.0 } else { 0.5 };
            assert!(
                (area - full).abs() < 1e-12 * full,
                "quad {quad}: {area} vs {full}"
            );
        }
    }

    /// The lit fraction of each part under the half-plane "coordinate `k`
    /// < c", by a fine grid of 40 points across a part, for both layouts:
    /// exact where the cut crosses a parallelogram's lines (up to the
    /// grid's 1/40); elsewhere within the midpoint rule's error across the
    /// lines, half the spacing of the lines along an edge (a triangle part's diagonal is not
    /// along its lines, so there even a crossing cut leaves the lit length
    /// kinked across them).
    #[test]
    fn means_are_the_lit_fractions_of_the_parts() {
        let (o, u, v) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        let n = CELL_SUN_SUBSAMPLES;
        for quad in [true, false] {
            for k in [0usize, 1] {
                // The last, cutting a triangle's tip parts (column n − 1).
                for c in [0.137, 0.5, 0.8123, 14.5 / 15.0] {
                    let lit_at = |p: DVec3| if p[k] < c { 1.0 } else { 0.0 };
                    let mut pieces = |from: DVec3, to: DVec3, piece: &mut dyn FnMut(f64, f64)| {
                        let (a, b) = (from[k], to[k]);
                        let at = if (b - a).abs() > 1e-12 {
                            (c - a) / (b - a)
                        } else {
                            -1.0
                        };
                        piece(0.0, lit_at(from + (to - from) * 1e-9));
                        if at > 0.0 && at < 1.0 {
                            piece(at, lit_at(to - (to - from) * 1e-9));
                        }
                    };
                    let got = mean_sun((o, u, v, quad), n, &mut pieces);
                    let fine = 40 * n;
                    let (mut lit, mut all) = (vec![0.0; got.len()], vec![0.0; got.len()]);
                    for i in 0..fine {
                        for j in 0..fine {
                            let (x, y) = (
                                (i as f64 + 0.5) / fine as f64,
                                (j as f64 + 0.5) / fine as f64,
                            );
                            if !quad && x + y > 1.0 {
                                continue;
                            }
                            let (a, b) = ((x * n as f64) as usize, (y * n as f64) as usize);
                            let part = if quad {
                                a + n * b
                            } else {
                                let b = b.min(n - 1 - a);
                                let down = x * n as f64 - a as f64 + y * n as f64 - b as f64 > 1.0
                                    && a + b + 1 < n;
                                a * (2 * n - a) + 2 * b + usize::from(down)
                            };
                            all[part] += 1.0;
                            lit[part] += lit_at(DVec3::new(x, y, 0.0));
                        }
                    }
                    // Lines of constant y in a parallelogram, of constant x
                    // in a triangle.
                    let crossing = k == 0 && quad;
                    let tol = 1.0 / 40.0
                        + if crossing {
                            0.0
                        } else {
                            0.5 / CELL_SUN_LINES_ALONG_EDGE as f64
                        };
                    for (part, &g) in got.iter().enumerate() {
                        let want = lit[part] / all[part];
                        assert!(
                            (g - want).abs() <= tol,
                            "quad {quad} coordinate {k} c {c} part {part}: {g} vs {want}"
                        );
                    }
                }
            }
        }
    }
}
