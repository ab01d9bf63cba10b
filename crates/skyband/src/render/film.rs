//! The film: a floating-point RGB image in cd/m².
//!
//! Each channel is a luminance: a grey surface of reflectance ρ lit by
//! illuminance E shows ρE/π in all three; a surface of RGB reflectance
//! (ρr, ρg, ρb) shows (ρr, ρg, ρb)·E/π (the sky and the sun are white). The
//! luminance of a pixel is the Rec. ITU-R BT.709 weighting of its channels
//! ([`LUMINANCE_WEIGHTS`]), the weighting the engine uses for the luminous
//! reflectance of a coloured material, so that a grey pixel's luminance is
//! its channel value. Rows run top to bottom.
//!
//! ```toml
//! [materials.brick]
//! reflectance = [0.45, 0.25, 0.18]   # shows (0.45, 0.25, 0.18) · E/π cd/m²
//! ```

/// Rec. ITU-R BT.709 luminance weights of linear R, G, B (as
/// [`crate::geometry::Material::reflectance_luminous`]).
pub const LUMINANCE_WEIGHTS: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// An RGB image in cd/m², row-major from the top row.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 3]>,
}

impl Image {
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            pixels: vec![[0.0; 3]; width as usize * height as usize],
        }
    }

    #[inline]
    pub fn get(&self, x: u32, y: u32) -> [f32; 3] {
        self.pixels[(y * self.width + x) as usize]
    }

    /// Luminance of pixel (x, y), cd/m².
    #[inline]
    pub fn luminance(&self, x: u32, y: u32) -> f64 {
        luminance(self.get(x, y))
    }
}

/// Luminance of an RGB triple (cd/m²), Rec. 709 weights.
#[inline]
pub fn luminance(rgb: [f32; 3]) -> f64 {
    LUMINANCE_WEIGHTS[0] * rgb[0] as f64
        + LUMINANCE_WEIGHTS[1] * rgb[1] as f64
        + LUMINANCE_WEIGHTS[2] * rgb[2] as f64
}
