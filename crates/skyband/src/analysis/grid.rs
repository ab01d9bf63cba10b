//! Sensor grids: a rectangle of points at a height, or explicit points.

use glam::{DMat3, DVec3};

/// Where a grid's points are.
#[derive(Clone, Debug, PartialEq)]
pub enum GridLayout {
    /// Points on a regular lattice over a horizontal rectangle, facing up.
    Rectangle {
        /// One corner (x, y), metres.
        origin: [f64; 2],
        /// Extent along x and y, metres.
        size: [f64; 2],
        height_m: f64,
        spacing_m: f64,
        /// Points keep at least this distance from the rectangle's edges.
        margin_m: f64,
        /// The directions of the rectangle's x, y and height in the points'
        /// frame, as columns: the identity when the rectangle's frame is the
        /// points' (east, north, up), another rotation when the points are
        /// in a model's own frame.
        axes: DMat3,
    },
    /// Explicit points with normals.
    Points(Vec<(DVec3, DVec3)>),
}

/// A named sensor grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub name: String,
    pub layout: GridLayout,
}

impl Grid {
    /// The calculation points (position, unit normal), row by row (y outer, x inner).
    pub fn points(&self) -> Vec<(DVec3, DVec3)> {
        match &self.layout {
            GridLayout::Points(p) => p.clone(),
            GridLayout::Rectangle {
                origin,
                size,
                height_m,
                spacing_m,
                margin_m,
                axes,
            } => {
                let xs = cells(origin[0], size[0], *spacing_m, *margin_m);
                let ys = cells(origin[1], size[1], *spacing_m, *margin_m);
                // The identity is skipped so that its points are the exact numbers.
                let turn = |v: DVec3| {
                    if *axes == DMat3::IDENTITY {
                        v
                    } else {
                        *axes * v
                    }
                };
                let mut out = Vec::with_capacity(xs.len() * ys.len());
                for &y in &ys {
                    for &x in &xs {
                        out.push((turn(DVec3::new(x, y, *height_m)), turn(DVec3::Z)));
                    }
                }
                out
            }
        }
    }

    /// Lattice size (columns, rows) of a rectangle grid.
    pub fn shape(&self) -> Option<(usize, usize)> {
        match &self.layout {
            GridLayout::Rectangle {
                origin,
                size,
                spacing_m,
                margin_m,
                ..
            } => Some((
                cells(origin[0], size[0], *spacing_m, *margin_m).len(),
                cells(origin[1], size[1], *spacing_m, *margin_m).len(),
            )),
            GridLayout::Points(_) => None,
        }
    }
}

/// Cell centres along one side: the usable length `length − 2·margin` is cut
/// into ⌈usable / spacing⌉ equal cells (exactly `spacing` wide when it divides
/// the usable length, otherwise a little narrower); the points sit at the cell
/// centres, so none lies on a wall.
fn cells(start: f64, length: f64, spacing: f64, margin: f64) -> Vec<f64> {
    let usable = length - 2.0 * margin;
    if usable.is_nan() || spacing.is_nan() || usable <= 0.0 || spacing <= 0.0 {
        return Vec::new();
    }
    let n = (usable / spacing - 1e-9).ceil().max(1.0) as usize;
    let step = usable / n as f64;
    (0..n)
        .map(|i| start + margin + (i as f64 + 0.5) * step)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_points_sit_at_cell_centres_inside_the_margin() {
        let g = Grid {
            name: "wp".into(),
            layout: GridLayout::Rectangle {
                origin: [0.0, 0.0],
                size: [4.0, 3.0],
                height_m: 0.85,
                spacing_m: 0.5,
                margin_m: 0.5,
                axes: DMat3::IDENTITY,
            },
        };
        let pts = g.points();
        assert_eq!(g.shape(), Some((6, 4)));
        assert_eq!(pts.len(), 24);
        assert!((pts[0].0 - DVec3::new(0.75, 0.75, 0.85)).length() < 1e-12);
        assert!((pts[23].0 - DVec3::new(3.25, 2.25, 0.85)).length() < 1e-12);
        // Too small for any point once the margins are taken.
        let tiny = Grid {
            name: "t".into(),
            layout: GridLayout::Rectangle {
                origin: [0.0, 0.0],
                size: [0.8, 0.8],
                height_m: 0.0,
                spacing_m: 0.5,
                margin_m: 0.5,
                axes: DMat3::IDENTITY,
            },
        };
        assert!(tiny.points().is_empty());
    }
}
