//! Sensor grids, daylight-factor statistics, colour scales, grid maps and
//! colour belts over rendered images.
//!
//! ```toml
//! [[grid]]
//! name = "work-plane"
//! origin = [0.0, 0.0]      # x, y of one corner, metres
//! size = [4.0, 4.0]        # extent along x and y, metres
//! height = 0.85            # z of the plane, metres
//! spacing = 0.5            # metres
//! margin = 0.5             # keep this far from the rectangle's edges (walls)
//! ```

pub mod annual;
pub mod belts;
pub mod glare;
pub mod grid;
pub mod map;
pub mod palette;
pub mod stats;

pub use grid::{Grid, GridLayout};
pub use palette::{Palette, DEFAULT_DF_THRESHOLDS};
pub use stats::{GridSummary, DEFAULT_SHARE_THRESHOLDS};
