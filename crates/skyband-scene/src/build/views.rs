//! `[[view]]`: eye positions and lines of sight for `skyband glare`.
//!
//! ```toml
//! [[view]]
//! name = "desk"
//! position = [2.0, 1.5, 1.2]     # the eye, metres
//! direction = [0.0, -1.0, 0.0]   # the line of sight
//! up = [0.0, 0.0, 1.0]           # optional (default: the file's up, +Z)
//! ```

use glam::DVec3;
use toml::Spanned;

use super::{Ctx, Result};
use crate::schema::ViewTable;
use crate::ViewSpec;
use skyband::analysis::glare::{GlareView, GlareViewError};

impl Ctx<'_> {
    /// The `[[view]]` tables; `up` defaults to the file's (`default_up`).
    pub(super) fn views(
        &self,
        tables: &[Spanned<ViewTable>],
        default_up: DVec3,
    ) -> Result<Vec<ViewSpec>> {
        let mut out: Vec<ViewSpec> = Vec::with_capacity(tables.len());
        for (i, table) in tables.iter().enumerate() {
            let t = table.get_ref();
            let key = |k: &str| format!("view[{i}].{k}");
            let name = t.name.get_ref().clone();
            if name.is_empty() || out.iter().any(|v| v.name == name) {
                return Err(self.invalid(
                    &t.name.span(),
                    &key("name"),
                    format!("view names must be non-empty and unique: {name:?}"),
                ));
            }
            let position = self.point(&t.position, &key("position"))?;
            let direction = self.point(&t.direction, &key("direction"))?;
            let up = match &t.up {
                Some(u) => self.point(u, &key("up"))?,
                None => default_up,
            };
            let view = GlareView::new(position, direction, up).map_err(|e| {
                let (span, k) = match e {
                    GlareViewError::Direction => (t.direction.span(), "direction"),
                    GlareViewError::Position => (t.position.span(), "position"),
                    GlareViewError::Up => (t.up.as_ref().map_or(table.span(), |u| u.span()), "up"),
                };
                self.invalid(&span, &key(k), e.to_string())
            })?;
            out.push(ViewSpec { name, view });
        }
        Ok(out)
    }
}
