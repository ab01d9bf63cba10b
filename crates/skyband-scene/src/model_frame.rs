//! The file's coordinates and the engine's.
//!
//! The engine works in the sky's frame: X east, Y north, Z up, the ground
//! the plane z = 0 (docs/conventions.md). A file may state its own
//! orientation (`[orientation] up` and `north`: a Y-up OBJ from Blender or
//! Maya, a plan drawn with north at an angle); its geometry
//! is then turned into the sky's frame once, on load, and every query point,
//! normal, camera and view is turned the same way when it is asked. The
//! sky, the sun and the ground turn with the model: the scene the engine
//! sees is the same whatever frame the file was written in.
//!
//! Far from the origin (opt-in, [`crate::LoadOptions::local_frame`]) the
//! engine scene is also moved to a local origin ([`crate::local_frame`]).
//!
//! The engine's coordinates of a file point p are R·p − o, with R the
//! rotation whose rows are east, north and up written in the file's
//! coordinates, and o the local origin (engine frame). Without `[orientation]` R is the identity
//! and is skipped, so the engine sees the file's numbers bit for bit.

use glam::{DMat3, DVec3};

/// The orientation a file states: east, north and up as unit vectors in
/// the file's coordinates (a right-handed frame: east = north × up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orientation {
    pub east: DVec3,
    pub north: DVec3,
    pub up: DVec3,
}

impl Default for Orientation {
    /// The engine's own: X east, Y north, Z up.
    fn default() -> Self {
        Orientation {
            east: DVec3::X,
            north: DVec3::Y,
            up: DVec3::Z,
        }
    }
}

/// Why an `up` and a `north` make no orientation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OrientationError {
    #[error("up must be a non-zero, finite vector")]
    Up,
    #[error("north must be a non-zero, finite vector not parallel to up")]
    North,
}

/// The smallest sine of the angle between `north` and `up` accepted: below
/// it the horizontal part of `north` is lost to rounding.
const MIN_NORTH_UP_SINE: f64 = 1e-6;

impl Orientation {
    /// From `up` and `north` in the file's coordinates. `north` need not be
    /// perpendicular to `up`: its part along `up` is dropped.
    pub fn new(up: DVec3, north: DVec3) -> Result<Orientation, OrientationError> {
        let up = up.try_normalize().ok_or(OrientationError::Up)?;
        let north = north.try_normalize().ok_or(OrientationError::North)?;
        let horizontal = north - north.dot(up) * up;
        if horizontal.length() < MIN_NORTH_UP_SINE {
            return Err(OrientationError::North);
        }
        let north = horizontal.normalize();
        Ok(Orientation {
            east: north.cross(up),
            north,
            up,
        })
    }

    /// Whether this is the engine's own frame (exactly).
    pub fn is_default(&self) -> bool {
        *self == Orientation::default()
    }
}

/// How the file's coordinates map to the engine's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelFrame {
    /// File to engine: rows east, north, up; `None` for the identity.
    rotation: Option<DMat3>,
    /// The local origin, in the engine's frame.
    origin_m: DVec3,
    orientation: Orientation,
}

impl Default for ModelFrame {
    fn default() -> Self {
        ModelFrame::new(Orientation::default(), DVec3::ZERO)
    }
}

impl ModelFrame {
    /// The frame of `orientation`, with the engine scene moved by
    /// `origin_m` (engine frame) after turning.
    pub fn new(orientation: Orientation, origin_m: DVec3) -> ModelFrame {
        let rotation = (!orientation.is_default()).then(|| {
            DMat3::from_cols(orientation.east, orientation.north, orientation.up).transpose()
        });
        ModelFrame {
            rotation,
            origin_m,
            orientation,
        }
    }

    /// The orientation the file stated (the default without one).
    pub fn orientation(&self) -> Orientation {
        self.orientation
    }

    /// The local origin, in the engine's frame.
    pub fn origin_m(&self) -> DVec3 {
        self.origin_m
    }

    /// A direction of the file in the engine's frame (turned only).
    pub fn direction(&self, file: DVec3) -> DVec3 {
        match self.rotation {
            Some(r) => r * file,
            None => file,
        }
    }

    /// A direction of the engine's frame in the file's.
    pub fn direction_to_file(&self, engine: DVec3) -> DVec3 {
        match self.rotation {
            Some(r) => r.transpose() * engine,
            None => engine,
        }
    }

    /// A point of the file in the sky's axes (east, north, up) but not
    /// moved to the local origin: where a plan of the file is drawn.
    pub fn turned(&self, file: DVec3) -> DVec3 {
        self.direction(file)
    }

    /// A point of the file in the engine's frame.
    pub fn point(&self, file: DVec3) -> DVec3 {
        self.direction(file) - self.origin_m
    }

    /// A point of the engine's frame in the file's.
    pub fn point_to_file(&self, engine: DVec3) -> DVec3 {
        self.direction_to_file(engine + self.origin_m)
    }

    /// Points with their normals, from the file's frame to the engine's.
    pub fn points(&self, file: &[(DVec3, DVec3)]) -> Vec<(DVec3, DVec3)> {
        file.iter()
            .map(|&(p, n)| (self.point(p), self.direction(n)))
            .collect()
    }

    /// A camera given in the file's frame, in the engine's.
    pub fn camera(&self, file: &skyband::render::Camera) -> skyband::render::Camera {
        skyband::render::Camera {
            position: self.point(file.position),
            forward: self.direction(file.forward),
            right: self.direction(file.right),
            up: self.direction(file.up),
            ..*file
        }
    }

    /// A camera of the engine's frame, in the file's.
    pub fn camera_to_file(&self, engine: &skyband::render::Camera) -> skyband::render::Camera {
        skyband::render::Camera {
            position: self.point_to_file(engine.position),
            forward: self.direction_to_file(engine.forward),
            right: self.direction_to_file(engine.right),
            up: self.direction_to_file(engine.up),
            ..*engine
        }
    }

    /// A glare view given in the file's frame, in the engine's.
    pub fn view(
        &self,
        file: &skyband::analysis::glare::GlareView,
    ) -> skyband::analysis::glare::GlareView {
        skyband::analysis::glare::GlareView {
            position: self.point(file.position),
            direction: self.direction(file.direction),
            up: self.direction(file.up),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_y_up_frame_turns_its_up_and_north_onto_z_and_y() {
        // A Y-up frame (Blender's, glTF's) with north along −Z.
        let o = Orientation::new(DVec3::Y, -DVec3::Z).unwrap();
        assert_eq!(o.east, DVec3::X, "east = north × up");
        let f = ModelFrame::new(o, DVec3::new(1000.0, 0.0, 0.0));
        assert_eq!(f.direction(DVec3::Y), DVec3::Z);
        assert_eq!(f.direction(-DVec3::Z), DVec3::Y);
        let p = DVec3::new(1003.0, 2.0, -5.0);
        assert_eq!(f.point(p), DVec3::new(3.0, 5.0, 2.0));
        assert!((f.point_to_file(f.point(p)) - p).length() < 1e-12);
    }

    #[test]
    fn north_is_taken_in_the_plane_of_up_and_must_not_be_parallel_to_it() {
        let o = Orientation::new(DVec3::Z * 2.0, DVec3::new(0.0, 1.0, 5.0)).unwrap();
        assert_eq!(o.up, DVec3::Z);
        assert!((o.north - DVec3::Y).length() < 1e-15 && (o.east - DVec3::X).length() < 1e-15);
        let stated = Orientation::new(DVec3::Z, DVec3::Y).unwrap();
        assert!(stated.is_default(), "the default, stated, is the identity");
        assert_eq!(
            Orientation::new(DVec3::ZERO, DVec3::Y),
            Err(OrientationError::Up)
        );
        assert_eq!(
            Orientation::new(DVec3::Z, DVec3::new(1e-9, 0.0, 1.0)),
            Err(OrientationError::North)
        );
        assert_eq!(
            Orientation::new(DVec3::Z, DVec3::splat(f64::NAN)),
            Err(OrientationError::North)
        );
    }

    #[test]
    fn the_default_frame_keeps_every_bit() {
        let f = ModelFrame::default();
        let p = DVec3::new(-0.0, 1e-300, 3.7);
        assert_eq!(
            f.point(p).to_array().map(f64::to_bits),
            p.to_array().map(f64::to_bits)
        );
    }
}
