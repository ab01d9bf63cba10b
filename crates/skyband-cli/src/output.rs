//! Writing output files atomically: into a temporary file in the target's
//! directory, renamed into place only when complete (the `skyband-image`
//! crate does it, for the Python package too).

pub use skyband_image::{write_atomic, write_png_rgb8};
