//! The size checks of a scene load: triangles, grid points, camera pixels
//! and interreflection cells against [`crate::limits`], each refused with
//! the file, line and key it comes from before the memory is allocated.

use skyband::analysis::{Grid, GridLayout};
use toml::Spanned;

use super::{Ctx, Result};
use crate::limits::{rectangle_points, PATCHES, PIXELS};
use crate::schema::{CameraTable, GridTable, SceneFile};

impl Ctx<'_> {
    /// The triangles of the `[[polygon]]`s and `[[box]]`es (12 each), before
    /// any is made.
    pub(super) fn check_primitive_sizes(&self, f: &SceneFile) -> Result<()> {
        let boxes = 12.0 * f.boxes.len() as f64;
        let polygons: f64 = f
            .polygon
            .iter()
            .map(|p| p.get_ref().vertices.get_ref().len().saturating_sub(2) as f64)
            .sum();
        let at = f
            .boxes
            .first()
            .map(|b| ("box[0]", b.span()))
            .or(f.polygon.first().map(|p| ("polygon[0]", p.span())));
        match at {
            Some((key, span)) => self
                .guard
                .add_triangles(boxes + polygons, "its [[polygon]] and [[box]] tables")
                .map_err(|m| self.invalid(&span, key, m)),
            None => Ok(()),
        }
    }

    /// The points of a grid, estimated from its rectangle before it is laid
    /// out, added to those of the grids before it.
    pub(super) fn check_grid_size(
        &self,
        table: &Spanned<GridTable>,
        key: &str,
        grid: &Grid,
    ) -> Result<()> {
        let n = match &grid.layout {
            GridLayout::Rectangle {
                size,
                spacing_m,
                margin_m,
                ..
            } => rectangle_points(*size, *spacing_m, *margin_m),
            GridLayout::Points(p) => p.len() as f64,
        };
        self.guard
            .add_points(n, &format!("grid \"{}\"", crate::echo::shorten(&grid.name)))
            .map_err(|m| self.invalid(&table.span(), key, m))
    }

    /// The pixels of the `[camera]` image.
    pub(super) fn check_pixels(
        &self,
        table: &Spanned<CameraTable>,
        width: u32,
        height: u32,
    ) -> Result<()> {
        let t = table.get_ref();
        let span = t
            .width
            .as_ref()
            .or(t.height.as_ref())
            .map_or(table.span(), |v| v.span());
        self.guard
            .limits
            .check(
                PIXELS,
                width as f64 * height as f64,
                &format!("the image of {width} × {height} has"),
            )
            .map_err(|m| self.invalid(&span, "camera.width", m))
    }

    /// The interreflection base cells an explicit `patch_size` asks for.
    pub(super) fn check_patches(&self, cells: f64, f: &SceneFile) -> Result<()> {
        let Some(size) = f
            .settings
            .as_ref()
            .and_then(|s| s.get_ref().patch_size.as_ref())
        else {
            return Ok(());
        };
        let interreflection = f
            .settings
            .as_ref()
            .and_then(|s| s.get_ref().interreflection)
            .unwrap_or(true);
        if !interreflection {
            return Ok(());
        }
        self.guard
            .limits
            .check(
                PATCHES,
                cells,
                &format!("patch_size = {} gives", size.get_ref()),
            )
            .map_err(|m| self.invalid(&size.span(), "settings.patch_size", m))
    }
}
