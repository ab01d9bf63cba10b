//! `[[grid]]`: named sensor grids, a rectangle at a height or a points file.

use glam::{DMat3, DVec3};
use skyband::analysis::{Grid, GridLayout};
use toml::Spanned;

use super::{Ctx, Result};
use crate::model_frame::Orientation;
use crate::schema::GridTable;

/// Default spacing of a rectangle grid, metres.
const DEFAULT_GRID_SPACING_M: f64 = 0.5;
/// Default margin of a rectangle grid from its edges (walls), metres (the
/// 0.5 m band EN 17037 leaves out of the reference plane).
const DEFAULT_GRID_MARGIN_M: f64 = 0.5;

impl Ctx<'_> {
    /// The `[[grid]]` tables; a rectangle lies in the horizontal plane of
    /// `orientation` (its x east, its y north, its height up).
    pub(super) fn grids(
        &self,
        tables: &[Spanned<GridTable>],
        orientation: &Orientation,
    ) -> Result<Vec<Grid>> {
        let mut grids: Vec<Grid> = Vec::new();
        for (i, table) in tables.iter().enumerate() {
            let key = format!("grid[{i}]");
            let t = table.get_ref();
            let name = t.name.get_ref().trim().to_string();
            if name.is_empty() {
                return Err(self.invalid(
                    &t.name.span(),
                    &format!("{key}.name"),
                    "a grid needs a non-empty name",
                ));
            }
            if grids.iter().any(|g| g.name == name) {
                return Err(self.invalid(
                    &t.name.span(),
                    &format!("{key}.name"),
                    format!("a grid named \"{name}\" is defined twice"),
                ));
            }
            let layout = match &t.points {
                Some(file) => self.points_layout(table, file, &key)?,
                None => self.rectangle_layout(table, &key, orientation)?,
            };
            let grid = Grid { name, layout };
            self.check_grid_size(table, &key, &grid)?;
            if grid.points().is_empty() {
                return Err(self.invalid(
                    &table.span(),
                    &key,
                    format!(
                        "grid \"{}\" has no points (the rectangle is smaller than its margins)",
                        grid.name
                    ),
                ));
            }
            grids.push(grid);
        }
        Ok(grids)
    }

    /// `points = "file.csv"`, with none of the rectangle's keys.
    fn points_layout(
        &self,
        table: &Spanned<GridTable>,
        file: &Spanned<String>,
        key: &str,
    ) -> Result<GridLayout> {
        let t = table.get_ref();
        for (present, k) in [
            (t.origin.is_some(), "origin"),
            (t.size.is_some(), "size"),
            (t.height.is_some(), "height"),
            (t.spacing.is_some(), "spacing"),
            (t.margin.is_some(), "margin"),
        ] {
            if present {
                return Err(self.invalid(
                    &table.span(),
                    &format!("{key}.{k}"),
                    "a grid is either a points file or a rectangle, not both",
                ));
            }
        }
        Ok(GridLayout::Points(
            self.grid_points(file, &format!("{key}.points"))?,
        ))
    }

    /// `origin`, `size`, `height`, `spacing`, `margin`.
    fn rectangle_layout(
        &self,
        table: &Spanned<GridTable>,
        key: &str,
        orientation: &Orientation,
    ) -> Result<GridLayout> {
        let t = table.get_ref();
        let need = |v: &Option<Spanned<[f64; 2]>>, k: &str| {
            v.as_ref().map(|x| (*x.get_ref(), x.span())).ok_or_else(|| {
                self.invalid(&table.span(), &format!("{key}.{k}"), "missing: a rectangle grid needs origin, size and height (or points = \"file.csv\")")
            })
        };
        let (origin, ospan) = need(&t.origin, "origin")?;
        let (size, sspan) = need(&t.size, "size")?;
        if !origin.iter().all(|v| v.is_finite()) {
            return Err(self.invalid(
                &ospan,
                &format!("{key}.origin"),
                "coordinates must be finite",
            ));
        }
        if !size.iter().all(|v| v.is_finite() && *v > 0.0) {
            return Err(self.invalid(
                &sspan,
                &format!("{key}.size"),
                "sizes must be positive lengths in metres",
            ));
        }
        let height = match &t.height {
            Some(h) => self.number(h, &format!("{key}.height"), |_| true, "a height in metres")?,
            None => {
                return Err(self.invalid(
                    &table.span(),
                    &format!("{key}.height"),
                    "missing: the height of the grid plane, metres",
                ))
            }
        };
        let spacing = match &t.spacing {
            Some(v) => self.number(
                v,
                &format!("{key}.spacing"),
                |x| x > 0.0,
                "a spacing in metres > 0",
            )?,
            None => DEFAULT_GRID_SPACING_M,
        };
        let margin = match &t.margin {
            Some(v) => self.number(
                v,
                &format!("{key}.margin"),
                |x| x >= 0.0,
                "a margin in metres ≥ 0",
            )?,
            None => DEFAULT_GRID_MARGIN_M,
        };
        Ok(GridLayout::Rectangle {
            origin,
            size,
            height_m: height,
            spacing_m: spacing,
            margin_m: margin,
            axes: DMat3::from_cols(orientation.east, orientation.north, orientation.up),
        })
    }

    /// Reads a grid's points file (CSV with x,y,z,nx,ny,nz; relative to the scene).
    pub(super) fn grid_points(
        &self,
        file: &Spanned<String>,
        key: &str,
    ) -> Result<Vec<(DVec3, DVec3)>> {
        let path = self.base_dir.join(file.get_ref());
        let text = self.guard.read_text(&path).map_err(|e| {
            self.invalid(
                &file.span(),
                key,
                format!("cannot read points file {}: {e}", path.display()),
            )
        })?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let bad = |line: usize, msg: String| {
            self.invalid(
                &file.span(),
                key,
                format!("{}:{}: {msg}", path.display(), line + 1),
            )
        };
        let Some((hl, header)) = lines.next() else {
            return Err(bad(0, "empty points file".into()));
        };
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut idx = [0usize; 6];
        for (k, name) in ["x", "y", "z", "nx", "ny", "nz"].iter().enumerate() {
            idx[k] = cols
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| bad(hl, format!("missing column `{name}` (need x,y,z,nx,ny,nz)")))?;
        }
        let mut pts = Vec::new();
        for (ln, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let mut v = [0.0; 6];
            for (k, &i) in idx.iter().enumerate() {
                let cell = cells.get(i).copied().unwrap_or("");
                v[k] = cell
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad(ln, format!("`{cell}` is not a finite number")))?;
            }
            let n = DVec3::new(v[3], v[4], v[5]);
            let n = skyband::geometry::unit_direction(n)
                .ok_or_else(|| bad(ln, "the normal (nx, ny, nz) is zero".into()))?;
            pts.push((DVec3::new(v[0], v[1], v[2]), n));
        }
        Ok(pts)
    }
}
