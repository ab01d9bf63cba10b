//! The checks every table uses: a number in its range, an integer in its
//! range, a finite point; errors and warnings that name the scene file's line.

use std::ops::Range;

use glam::DVec3;
use toml::Spanned;

use super::{Ctx, Result};
use crate::error::SceneFileError;
use crate::locate::line_of;
use crate::schema::Vec3;

impl Ctx<'_> {
    pub(super) fn line(&self, span: &Range<usize>) -> usize {
        line_of(self.text, span.start)
    }

    pub(super) fn invalid(
        &self,
        span: &Range<usize>,
        key: &str,
        message: impl Into<String>,
    ) -> SceneFileError {
        SceneFileError::Invalid {
            file: self.file.to_path_buf(),
            line: self.line(span),
            key: key.to_owned(),
            message: message.into(),
        }
    }

    pub(super) fn warn(&mut self, span: &Range<usize>, key: &str, message: impl std::fmt::Display) {
        let w = format!(
            "{}:{}: {key}: {message}",
            self.file.display(),
            self.line(span)
        );
        self.warnings.push(w);
    }

    /// A number that must be finite and pass `ok`; `expected` says the range.
    pub(super) fn number(
        &self,
        value: &Spanned<f64>,
        key: &str,
        ok: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<f64> {
        let v = *value.get_ref();
        if v.is_finite() && ok(v) {
            Ok(v)
        } else if v.is_finite() {
            Err(self.invalid(
                &value.span(),
                key,
                format!("{v} is out of range (expected {expected})"),
            ))
        } else {
            Err(self.invalid(
                &value.span(),
                key,
                format!("{v} is not a finite number (expected {expected})"),
            ))
        }
    }

    pub(super) fn integer(
        &self,
        value: &Spanned<i64>,
        key: &str,
        range: std::ops::RangeInclusive<i64>,
    ) -> Result<i64> {
        let v = *value.get_ref();
        if range.contains(&v) {
            Ok(v)
        } else {
            Err(self.invalid(
                &value.span(),
                key,
                format!(
                    "{v} is out of range (expected {}..={})",
                    range.start(),
                    range.end()
                ),
            ))
        }
    }

    pub(super) fn point(&self, value: &Spanned<Vec3>, key: &str) -> Result<DVec3> {
        let p = DVec3::from_array(*value.get_ref());
        if p.is_finite() {
            Ok(p)
        } else {
            Err(self.invalid(
                &value.span(),
                key,
                format!("non-finite coordinate in {:?}", value.get_ref()),
            ))
        }
    }
}
