//! Scene geometry: triangles with materials, and the BVH that answers ray
//! queries (shadow rays, primary rays) and, through a front-to-back walk
//! with the ranges of [`plane_query`], sample-plane queries (which nodes and
//! triangles a plane tilted by δ about the point's X axis can cut).
//!
//! Surfaces are two-sided and winding is ignored (as in Radiance). Openings
//! are holes: triangles of an `opening` material are never stored.
//!
//! ```toml
//! [materials.wall]
//! reflectance = 0.5            # or [r, g, b]
//! [materials.pane]
//! kind = "glass"
//! transmittance = 0.8
//! ```

pub mod back_faces;
pub mod bvh;
pub mod closed;
pub mod direction;
pub mod edges;
pub mod glazing;
pub mod material;
pub mod mesh;
pub mod plane_query;

pub use back_faces::BackFaces;
pub use bvh::{Aabb, Bvh, FrontToBack, Node, RayHit};
pub use direction::unit_direction;
pub use material::{Material, MaterialId, MaterialKind};
pub use mesh::{Triangle, TriangleMesh};
