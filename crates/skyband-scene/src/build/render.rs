//! `[render]`: image settings for `skyband render`.

use skyband::render::Exposure;
use toml::Spanned;

use super::{Ctx, Result};
use crate::schema::{NumberOrWord, RenderTable};
use crate::RenderSpec;

/// Anti-aliasing samples per axis (`[render] samples`).
const RENDER_SAMPLES: std::ops::RangeInclusive<i64> = 1..=16;

impl Ctx<'_> {
    pub(super) fn render_table(&self, table: &Spanned<RenderTable>) -> Result<RenderSpec> {
        let t = table.get_ref();
        let samples = t
            .samples
            .as_ref()
            .map(|s| self.integer(s, "render.samples", RENDER_SAMPLES))
            .transpose()?
            .map(|s| s as u32);
        let tolerance = t
            .tolerance
            .as_ref()
            .map(|v| {
                self.number(
                    v,
                    "render.tolerance",
                    |x| x > 0.0 && x <= 1.0,
                    "a relative tolerance in (0, 1]",
                )
            })
            .transpose()?;
        let exposure = match &t.exposure {
            None => None,
            Some(e) => Some(match e.get_ref() {
                NumberOrWord::Word(w) if w == "auto" => Exposure::Auto,
                NumberOrWord::Number(k) => {
                    let k = Spanned::new(e.span(), *k);
                    Exposure::Fixed(self.number(
                        &k,
                        "render.exposure",
                        |k| k > 0.0,
                        "a factor k > 0 in 1/(cd/m²), or \"auto\"",
                    )?)
                }
                NumberOrWord::Word(w) => {
                    return Err(self.invalid(
                        &e.span(),
                        "render.exposure",
                        format!("unknown exposure {w:?} (expected a number k > 0 in 1/(cd/m²), or \"auto\")"),
                    ))
                }
            }),
        };
        let belt_thresholds = match &t.belt_thresholds {
            None => None,
            Some(v) => {
                let edges = v.get_ref().clone();
                skyband::analysis::Palette::new(edges.clone())
                    .map_err(|e| self.invalid(&v.span(), "render.belt_thresholds", e))?;
                Some(edges)
            }
        };
        Ok(RenderSpec {
            samples,
            exposure,
            tolerance,
            belts: t.belts,
            belt_thresholds,
        })
    }
}
