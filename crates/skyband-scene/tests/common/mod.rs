//! Helpers: scene and OBJ files in a temporary folder.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use glam::{DMat3, DQuat};

use skyband_scene::{load_scene, LoadedScene, SceneFileError};
use tempfile::TempDir;

/// A temporary folder holding a scene file `room.toml` and any other files.
pub struct Files {
    pub dir: TempDir,
}

impl Files {
    pub fn new(files: &[(&str, &str)]) -> Self {
        let dir = tempfile::tempdir().unwrap();
        for (name, text) in files {
            let path = dir.path().join(name);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).unwrap();
            }
            std::fs::write(path, text).unwrap();
        }
        Self { dir }
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    pub fn load(&self) -> Result<LoadedScene, SceneFileError> {
        load_scene(&self.path("room.toml"))
    }
}

/// Loads `scene` as `room.toml` next to `others`.
pub fn load(scene: &str, others: &[(&str, &str)]) -> Result<LoadedScene, SceneFileError> {
    let mut files = vec![("room.toml", scene)];
    files.extend_from_slice(others);
    Files::new(&files).load()
}

pub fn load_ok(scene: &str, others: &[(&str, &str)]) -> LoadedScene {
    match load(scene, others) {
        Ok(s) => s,
        Err(e) => panic!("unexpected error: {e}"),
    }
}

/// Loads a scene that must fail; returns the error and its message.
pub fn load_err(scene: &str, others: &[(&str, &str)]) -> (SceneFileError, String) {
    match load(scene, others) {
        Ok(_) => panic!("scene loaded but should have failed:\n{scene}"),
        Err(e) => {
            let msg = e.to_string();
            (e, msg)
        }
    }
}

/// 1-based line of the first occurrence of `needle` in `text`.
pub fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in the text"));
    text[..at].matches('\n').count() + 1
}

/// Asserts that `msg` contains every one of `parts`.
#[track_caller]
pub fn assert_mentions(msg: &str, parts: &[&str]) {
    for part in parts {
        assert!(msg.contains(part), "{msg:?}\ndoes not mention {part:?}");
    }
}

/// An error's file, line and key, with the message naming all three.
#[track_caller]
pub fn assert_located(e: &SceneFileError, msg: &str, line: usize, key: &str) {
    assert_eq!(e.file().file_name().unwrap(), "room.toml", "{msg}");
    assert_eq!(e.line(), Some(line), "{msg}");
    assert_eq!(e.key(), Some(key), "{msg}");
    assert_mentions(msg, &[&format!("room.toml:{line}"), key]);
}

pub const SKY: &str = "[sky]\nmodel = \"uniform\"\nzenith_luminance = 1000.0\n";

pub fn unit_square_obj(usemtl: Option<&str>) -> String {
    let mut s = String::from("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n");
    if let Some(m) = usemtl {
        s.push_str(&format!("usemtl {m}\n"));
    }
    s.push_str("f 1 2 3 4\n");
    s
}

pub fn has_vertex(scene: &skyband::Scene, p: [f64; 3]) -> bool {
    scene.triangles().iter().any(|t| {
        t.vertices.iter().any(|v| {
            v.to_array()
                .iter()
                .zip(p)
                .all(|(a, b)| (a - b).abs() < 1e-9)
        })
    })
}

pub fn scene_dir(files: &Files) -> &Path {
    files.dir.path()
}

/// SplitMix64, for reproducible random scenes.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    /// A rotation uniform over all orientations (Shoemake's quaternion).
    pub fn rotation(&mut self) -> DMat3 {
        let (u1, u2, u3) = (self.next(), self.next(), self.next());
        let tau = std::f64::consts::TAU;
        let q = DQuat::from_xyzw(
            (1.0 - u1).sqrt() * (tau * u2).sin(),
            (1.0 - u1).sqrt() * (tau * u2).cos(),
            u1.sqrt() * (tau * u3).sin(),
            u1.sqrt() * (tau * u3).cos(),
        );
        DMat3::from_quat(q.normalize())
    }
}
