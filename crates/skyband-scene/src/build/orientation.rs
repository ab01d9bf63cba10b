//! `[orientation]`: the file's up and north ([`crate::model_frame`]).
//!
//! ```toml
//! [orientation]
//! up = [0.0, 1.0, 0.0]      # the zenith in the file's coordinates (default [0, 0, 1])
//! north = [0.0, 0.0, -1.0]  # north (default [0, 1, 0]); its part along up is dropped
//! ```

use glam::DVec3;
use toml::Spanned;

use super::{Ctx, Result};
use crate::model_frame::{Orientation, OrientationError};
use crate::schema::OrientationTable;

impl Ctx<'_> {
    pub(super) fn orientation(
        &self,
        table: Option<&Spanned<OrientationTable>>,
    ) -> Result<Orientation> {
        let Some(table) = table else {
            return Ok(Orientation::default());
        };
        let t = table.get_ref();
        let up = match &t.up {
            Some(v) => self.point(v, "orientation.up")?,
            None => DVec3::Z,
        };
        let north = match &t.north {
            Some(v) => self.point(v, "orientation.north")?,
            None => DVec3::Y,
        };
        Orientation::new(up, north).map_err(|e| {
            let (value, key) = match e {
                OrientationError::Up => (&t.up, "orientation.up"),
                OrientationError::North => (&t.north, "orientation.north"),
            };
            let span = value.as_ref().map_or(table.span(), |v| v.span());
            self.invalid(&span, key, e.to_string())
        })
    }
}
