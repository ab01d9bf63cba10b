//! Band layout and refinement settings, with presets for the three uses of
//! the kernel: exact results (the default), images, form factors and the
//! sky-independent coefficients of annual runs.

pub use super::plane::SignatureEdges;

/// Default base band count: with bisection this meets the 1 % / 0.02 pp
/// accuracy target of the CIE 171 cases (docs/validation.md).
pub const DEFAULT_BASE_BANDS: u32 = 32;
/// Default refinement depth.
pub const DEFAULT_MAX_DEPTH: u32 = 8;

/// A band whose planes see different things is bisected while its estimated
/// quadrature error exceeds this fraction of the illuminance scale (sky plus
/// ground light on a horizontal plane), pro rata to the band's share of the
/// hemisphere: the estimated total error stays below 1e-5 of that scale,
/// 0.001 percentage points of daylight factor.
pub const REFINE_TOLERANCE: f64 = 1e-5;

/// Refinement tolerance of the kernel evaluations of an image
/// ([`BandSettings::for_images`]). Measured at all 115,857 surface pixels of
/// the 480 × 320 fig8 exterior (overcast) against 3 × 10⁻³: 0.055 % RMS
/// (0.08 % of pixels beyond 0.5 %), and the image through the interpolation
/// stays at 0.39 % RMS from the kernel at every pixel with the same number
/// of nodes, for 19 % less kernel time. The default, 10⁻⁵, is set for
/// 0.001 pp daylight factors and needs about 2.5× the sample planes.
pub const IMAGE_REFINE_TOLERANCE: f64 = 1e-2;

/// Gauss–Legendre order per α piece of the light reflected by surfaces in
/// the image preset ([`BandSettings::for_images`]); exact results use
/// [`super::integrate::GL_ORDER_ALPHA`]. Measured on the fig. 9 office
/// with interreflection: at its 96 work-plane points the reflected light
/// moves by at most 0.16 % of the total (mean +0.007 %), and the
/// 480 × 320 image by 0.23 % RMS, well inside the image's 1 %
/// interpolation tolerance, for 19 % less render time
/// (docs/benchmarks.md, "Images").
pub const IMAGE_SURFACE_GL_ORDER: usize = 4;

/// The kernel runs that give form factors and direct light use this
/// fraction of the base bands (24 of the default 32): with the sun in the
/// CIE 171 room, against rows of 72 bands, 12 left points up to 7 % off,
/// 24 up to 3.6 % at a point near the window and most within 1 % (the rows'
/// quadrature does not refine on a sun patch's edge) ...
pub const FORM_FACTOR_BAND_FRACTION: f64 = 0.75;
/// Under direct sun, the rows use this fraction instead (48 of the default
/// 32 base bands): a sun patch on a surface is a sharp-edged source much
/// brighter than the sky, and its edges are no boundaries that tell the
/// rows' planes apart, so a band that holds one is not refined. Against
/// rows of 96 bands, the fig. 9 office's 96 work-plane points (CIE clear
/// sky and sun) were −0.21 % on average and −0.54 % at worst with 24 bands,
/// −0.05 % and −0.14 % with 48; a random room with a sun patch on its floor
/// differed by 0.61 % between its surfaces uncut and cut into four with 24,
/// 0.15 % with 48. Under the CIE overcast sky 24 bands are within 0.06 % of
/// 96 (docs/validation.md, "Any meshing").
pub const SUN_FORM_FACTOR_BAND_FRACTION: f64 = 1.5;
/// ... and this many fewer bisections (2 of the default 8). They carry the
/// interreflected part only; finer settings change the work-plane daylight
/// factors of the furnished office by less than 0.2 % ...
pub const FORM_FACTOR_DEPTH_REDUCTION: u32 = 6;
/// ... and this refinement tolerance (100 times [`REFINE_TOLERANCE`]): a
/// node's direct light and row feed its exitance, whose own discretisation
/// error is some 1e-3 (docs/validation.md, "Solids that touch or
/// overlap"), so bisecting a row's bands for 1e-5 buys nothing. Measured
/// against 1e-5: the 48 fig. 8 façade points move by at most 0.06 % (their
/// distance from a four-times-refined solution stays 0.16 %), the fig. 9
/// office's 96 points by less than 0.005 %, for about 20 % less solve time on
/// fig. 8 (docs/benchmarks.md, "Interreflection solve").
pub const FORM_FACTOR_REFINE_TOLERANCE: f64 = 1e-3;

/// The sensor runs of annual coefficients use this many times the base
/// bands ...
pub const COEFFICIENT_BAND_FACTOR: u32 = 2;
/// ... this many more bisections ...
pub const COEFFICIENT_EXTRA_DEPTH: u32 = 2;
/// ... and this fraction of the refinement tolerance: they are refined for a
/// reference sky but serve every hour's sky, and are paid for once a year.
pub const COEFFICIENT_TOLERANCE_FACTOR: f64 = 0.1;

/// Band layout and refinement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandSettings {
    /// Base bands over δ ∈ [0, π] (divided among the sky and ground regions).
    pub base_bands: u32,
    /// Most bisections of a base band.
    pub max_depth: u32,
    /// Skip geometry hidden behind nearer surfaces on each sample line. An
    /// optimisation: the visibility it finds is the same, but a plane may
    /// then see fewer edges, which can change refinement decisions, so the
    /// results agree within the refinement tolerance, not bit for bit.
    pub occlusion_culling: bool,
    /// Skip the triangles of closed shells that show the point their inward
    /// side ([`crate::geometry::BackFaces`]): they are never seen. Their
    /// tilt ranges still flag the gaps between planes as before, so the
    /// refinement is unchanged where occlusion culling is off.
    pub back_face_culling: bool,
    /// Estimated quadrature error allowed per band where its planes see
    /// different edges, as a fraction of the illuminance scale pro rata to
    /// the band's share of the hemisphere ([`REFINE_TOLERANCE`] by default).
    pub refine_tolerance: f64,
    /// Which transitions along a line tell neighbouring planes apart
    /// ([`SignatureEdges::AllBoundaries`] by default: planes that see
    /// different boundaries are split at their vertices however small the
    /// error estimate, docs/method.md, "Exact splits").
    pub signature_edges: SignatureEdges,
    /// Gauss–Legendre order per α piece of the light reflected by the
    /// surfaces seen ([`super::integrate::GL_ORDER_ALPHA`] by default).
    pub surface_order: usize,
}

impl Default for BandSettings {
    /// Exact results: the settings every number the user reads is computed with.
    fn default() -> Self {
        Self {
            base_bands: DEFAULT_BASE_BANDS,
            max_depth: DEFAULT_MAX_DEPTH,
            occlusion_culling: true,
            back_face_culling: true,
            refine_tolerance: REFINE_TOLERANCE,
            signature_edges: SignatureEdges::AllBoundaries,
            surface_order: super::integrate::GL_ORDER_ALPHA,
        }
    }
}

impl BandSettings {
    /// The preset of image pixels: these settings with the looser
    /// [`IMAGE_REFINE_TOLERANCE`], telling planes apart by the boundaries
    /// of open sky and ground only ([`SignatureEdges::OpenBoundaries`]),
    /// which keeps an image's kernel time where it was, and the reflected
    /// light integrated at [`IMAGE_SURFACE_GL_ORDER`].
    pub fn for_images(self) -> Self {
        Self {
            refine_tolerance: IMAGE_REFINE_TOLERANCE,
            signature_edges: SignatureEdges::OpenBoundaries,
            surface_order: IMAGE_SURFACE_GL_ORDER,
            ..self
        }
    }

    /// The preset of the form-factor and direct-light runs of
    /// interreflection: [`FORM_FACTOR_BAND_FRACTION`] of the base bands
    /// ([`SUN_FORM_FACTOR_BAND_FRACTION`] where the surfaces carry sun
    /// patches, `sun_patches`), [`FORM_FACTOR_DEPTH_REDUCTION`] fewer
    /// bisections and at least [`FORM_FACTOR_REFINE_TOLERANCE`].
    pub fn for_form_factors(self, sun_patches: bool) -> Self {
        let fraction = if sun_patches {
            SUN_FORM_FACTOR_BAND_FRACTION
        } else {
            FORM_FACTOR_BAND_FRACTION
        };
        Self {
            base_bands: ((self.base_bands as f64 * fraction).ceil() as u32).max(1),
            max_depth: self.max_depth.saturating_sub(FORM_FACTOR_DEPTH_REDUCTION),
            refine_tolerance: self.refine_tolerance.max(FORM_FACTOR_REFINE_TOLERANCE),
            ..self
        }
    }

    /// The preset of the sky-independent sensor runs of annual
    /// coefficients ([`COEFFICIENT_BAND_FACTOR`], [`COEFFICIENT_EXTRA_DEPTH`],
    /// [`COEFFICIENT_TOLERANCE_FACTOR`]): they are refined for a reference
    /// sky and must hold for every hour's sky.
    pub fn for_coefficients(self) -> Self {
        Self {
            base_bands: self.base_bands * COEFFICIENT_BAND_FACTOR,
            max_depth: self.max_depth + COEFFICIENT_EXTRA_DEPTH,
            refine_tolerance: self.refine_tolerance * COEFFICIENT_TOLERANCE_FACTOR,
            signature_edges: SignatureEdges::AllBoundaries,
            ..self
        }
    }
}
