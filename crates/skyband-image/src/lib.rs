//! # skyband-image — image files for skyband
//!
//! What `skyband render` and `skyband sky` write, and what the Python
//! package writes the same way: Radiance HDR (RGBE), OpenEXR and PNG files
//! of the engine's images ([`skyband::render::Image`], RGB in cd/m²), with
//! their provenance (command line, sky, sun, camera) in the headers, written
//! atomically (a temporary sibling file renamed into place, so a failed
//! write never leaves half a file or touches an existing one).
//!
//! The crate depends on the engine only: it knows nothing of scene files
//! (the camera and render settings of a scene file's view come from
//! `skyband_scene::render_view`), the terminal or Python; errors are
//! [`ImageError`], naming the file.
//!
//! * [`encode`]: the file formats, how luminance maps to them, the encoders;
//! * [`provenance`]: the header lines ([`Provenance`], Radiance view lines);
//! * [`output`]: atomic writes, [`write_image`] and [`write_rendered`];
//! * [`target`]: where an output may go (regular files and new paths only,
//!   never an input of the run).
//!
//! ```no_run
//! use std::path::Path;
//! use skyband::render::{Camera, Exposure, Image, Projection};
//! use skyband_image::{write_image, Provenance};
//! use glam::DVec3;
//!
//! let camera = Camera::new(DVec3::new(0.0, -10.0, 2.0), DVec3::new(0.0, 0.0, 2.0), DVec3::Z,
//!                          60.0, 64, 48, Projection::Perspective)?;
//! let image = Image::new(64, 48); // an engine image, RGB in cd/m²
//! let prov = Provenance::new("my-program", "uniform sky", "no sun", Some(&camera));
//! let out = Path::new("view.hdr"); // or .exr (cd/m²) or .png (tone-mapped sRGB)
//! write_image(out, &image, None, Exposure::Auto, &prov, |_| {})?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod encode;
pub mod output;
pub mod provenance;
pub mod target;

use std::io;
use std::path::{Path, PathBuf};

pub use encode::{
    exr_bytes, hdr_bytes, png_bytes, rgbe, EncodeError, Format, WHITE_EFFICACY_LM_PER_W,
};
pub use output::{write_atomic, write_image, write_png_rgb8, write_rendered};
pub use provenance::{radiance_view, Provenance};
pub use target::{check_output, FileId, Refusal};

/// Why an image (or other output) file cannot be written. Every variant
/// names the file asked for (`path`), never the temporary file.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("{}: unknown image format (use a .png, .hdr or .exr file name)", path.display())]
    UnknownFormat { path: PathBuf },
    #[error("{}: cannot encode the image", path.display())]
    Encode {
        path: PathBuf,
        #[source]
        source: EncodeError,
    },
    /// The path may not be written (see [`target`]).
    #[error("refusing to write {}: {reason}", path.display())]
    Refused { path: PathBuf, reason: Refusal },
    #[error("cannot create {}", path.display())]
    Create {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    #[error("cannot write {}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    #[error("cannot replace {}", path.display())]
    Rename {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
}

impl ImageError {
    /// The file that was to be written.
    pub fn path(&self) -> &Path {
        match self {
            Self::UnknownFormat { path }
            | Self::Encode { path, .. }
            | Self::Refused { path, .. }
            | Self::Create { path, .. }
            | Self::Write { path, .. }
            | Self::Rename { path, .. } => path,
        }
    }

    /// The operating system's error, for the variants that have one.
    pub fn io_error(&self) -> Option<&io::Error> {
        match self {
            Self::Create { source, .. }
            | Self::Write { source, .. }
            | Self::Rename { source, .. } => Some(source),
            Self::UnknownFormat { .. } | Self::Encode { .. } | Self::Refused { .. } => None,
        }
    }
}
