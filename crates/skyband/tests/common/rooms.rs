//! Random rooms with one opening and its shading devices, for the property
//! tests of the kernel's exactness: the same geometry as triangles for the
//! engine and as polygons for an independent reference (the opening's outer
//! face, and every surface that can cut the view through it).
//!
//! The room is the box [0, w] × [0, d] × [0, h] before it is turned. The
//! opening is either in the façade y = 0 (a wall of thickness `wall`
//! reaching to y = −wall, so its reveals are four rectangles) with an
//! optional overhang above and fins beside it outside, or in the roof
//! z = h (its upstand reaching to z = h + wall) with an optional shade
//! panel above. The whole room is then turned about the vertical through
//! the origin and shifted: every wall is the façade for some turn.

use glam::{DMat3, DVec3};
use skyband::geometry::{Material, MaterialId};
use skyband::SceneBuilder;

/// A small deterministic generator (SplitMix64), so a failing case is
/// named by its seed.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// A uniformly distributed unit vector.
    pub fn direction(&mut self) -> DVec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f64::consts::TAU);
        let r = (1.0 - z * z).max(0.0).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

/// Where the opening is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Host {
    Facade,
    Roof,
}

/// A random room: its polygons in the room's own frame, before the turn.
#[derive(Clone, Debug)]
pub struct Room {
    pub size: DVec3,
    pub host: Host,
    /// Opening: [u0, u1] × [v0, v1] in the host plane (x, z for the façade;
    /// x, y for the roof).
    pub hole: [f64; 4],
    /// Thickness of the host (reveal depth), m.
    pub wall: f64,
    /// The room's surfaces other than the host, and the host around the hole.
    pub shell: Vec<[DVec3; 4]>,
    /// Reveals, shading devices: everything that can cut the view through
    /// the opening.
    pub occluders: Vec<[DVec3; 4]>,
    /// The opening's outer face.
    pub opening: [DVec3; 4],
    /// The turn about the vertical and the shift applied to everything.
    pub turn_rad: f64,
    pub shift: DVec3,
}

/// A rectangle from its corner and two edge vectors.
fn quad(o: DVec3, u: DVec3, v: DVec3) -> [DVec3; 4] {
    [o, o + u, o + u + v, o + v]
}

impl Room {
    pub fn random(rng: &mut Rng) -> Room {
        let size = DVec3::new(
            rng.range(2.0, 10.0),
            rng.range(2.0, 10.0),
            rng.range(2.4, 5.0),
        );
        let host = if rng.chance(0.75) {
            Host::Facade
        } else {
            Host::Roof
        };
        let wall = if rng.chance(0.3) {
            0.0
        } else {
            rng.range(0.02, 0.5)
        };
        let (uspan, vspan) = match host {
            Host::Facade => (size.x, size.z),
            Host::Roof => (size.x, size.y),
        };
        let (w, hh) = (rng.range(0.2, uspan * 0.9), rng.range(0.2, vspan * 0.8));
        let u0 = rng.range(0.05, uspan - w - 0.05);
        let v0 = rng.range(0.05, vspan - hh - 0.05);
        let hole = [u0, u0 + w, v0, v0 + hh];
        let mut room = Room {
            size,
            host,
            hole,
            wall,
            shell: Vec::new(),
            occluders: Vec::new(),
            opening: [DVec3::ZERO; 4],
            turn_rad: rng.range(0.0, std::f64::consts::TAU),
            shift: DVec3::new(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0), 0.0),
        };
        match host {
            Host::Facade => room.facade(rng),
            Host::Roof => room.roof(rng),
        }
        room
    }

    /// A façade room with a thin wall and an optional overhang
    /// (height of its underside, depth, and how far it reaches past each
    /// jamb), turned by `turn_rad` about the vertical.
    pub fn facade_with(
        size: DVec3,
        hole: [f64; 4],
        overhang: Option<(f64, f64, f64)>,
        turn_rad: f64,
    ) -> Room {
        let mut room = Room {
            size,
            host: Host::Facade,
            hole,
            wall: 0.0,
            shell: Vec::new(),
            occluders: Vec::new(),
            opening: [DVec3::ZERO; 4],
            turn_rad,
            shift: DVec3::ZERO,
        };
        room.facade_walls();
        if let Some((z, depth, reach)) = overhang {
            room.overhang(z, depth, hole[0] - reach, hole[1] + reach);
        }
        room
    }

    /// The box's faces except the host, and the host with its hole.
    fn shell_except(&mut self, host: Host) {
        let s = self.size;
        let (x, y, z) = (DVec3::X * s.x, DVec3::Y * s.y, DVec3::Z * s.z);
        self.shell.push(quad(DVec3::ZERO, x, y)); // floor
        if host != Host::Roof {
            self.shell.push(quad(z, x, y));
        }
        if host != Host::Facade {
            self.shell.push(quad(DVec3::ZERO, x, z));
        }
        self.shell.push(quad(y, x, z));
        self.shell.push(quad(DVec3::ZERO, y, z));
        self.shell.push(quad(x, y, z));
    }

    /// Strips of the rectangle [0, a] × [0, b] around `hole`, mapped by `at`.
    fn strips(&mut self, a: f64, b: f64, at: impl Fn(f64, f64) -> DVec3) {
        let [u0, u1, v0, v1] = self.hole;
        for [a0, a1, b0, b1] in [
            [0.0, a, 0.0, v0],
            [0.0, a, v1, b],
            [0.0, u0, v0, v1],
            [u1, a, v0, v1],
        ] {
            if a1 > a0 && b1 > b0 {
                self.shell
                    .push([at(a0, b0), at(a1, b0), at(a1, b1), at(a0, b1)]);
            }
        }
    }

    /// The façade's walls: the box, the façade around the hole, its
    /// reveals, and the opening's outer face.
    fn facade_walls(&mut self) {
        self.shell_except(Host::Facade);
        let s = self.size;
        self.strips(s.x, s.z, |u, v| DVec3::new(u, 0.0, v));
        let [u0, u1, v0, v1] = self.hole;
        let t = self.wall;
        let at = |u: f64, y: f64, v: f64| DVec3::new(u, y, v);
        if t > 0.0 {
            let dy = DVec3::new(0.0, -t, 0.0);
            self.occluders
                .push(quad(at(u0, 0.0, v0), DVec3::X * (u1 - u0), dy)); // sill
            self.occluders
                .push(quad(at(u0, 0.0, v1), DVec3::X * (u1 - u0), dy)); // head
            self.occluders
                .push(quad(at(u0, 0.0, v0), DVec3::Z * (v1 - v0), dy)); // jambs
            self.occluders
                .push(quad(at(u1, 0.0, v0), DVec3::Z * (v1 - v0), dy));
        }
        self.opening = [
            at(u0, -t, v0),
            at(u1, -t, v0),
            at(u1, -t, v1),
            at(u0, -t, v1),
        ];
    }

    /// A horizontal overhang on the façade's outer face at height `z`,
    /// over x ∈ [a, b], `depth` deep: its front edge parallel to the façade.
    fn overhang(&mut self, z: f64, depth: f64, a: f64, b: f64) {
        self.occluders.push(quad(
            DVec3::new(a, -self.wall, z),
            DVec3::X * (b - a),
            DVec3::new(0.0, -depth, 0.0),
        ));
    }

    fn facade(&mut self, rng: &mut Rng) {
        self.facade_walls();
        let [u0, u1, v0, v1] = self.hole;
        let t = self.wall;
        let at = |u: f64, y: f64, v: f64| DVec3::new(u, y, v);
        if rng.chance(0.6) {
            // Overhang: its front edge parallel to the façade.
            let depth = rng.range(0.1, 1.5);
            let z = v1
                + if rng.chance(0.3) {
                    0.0
                } else {
                    rng.range(0.0, 0.5)
                };
            let (e0, e1) = (rng.range(-0.2, 1.0), rng.range(-0.2, 1.0));
            let (a, b) = ((u0 - e0).max(-1.0), (u1 + e1).max(u0 - e0 + 0.05));
            self.overhang(z, depth, a, b);
        }
        if rng.chance(0.4) {
            // Fins on both sides.
            let depth = rng.range(0.1, 1.0);
            let (below, above) = (rng.range(-0.2, 0.5), rng.range(-0.2, 0.5));
            let (za, zb) = ((v0 - below).max(0.0), v1 + above);
            for x in [u0 - rng.range(0.0, 0.4), u1 + rng.range(0.0, 0.4)] {
                self.occluders.push(quad(
                    at(x, -t, za),
                    DVec3::Z * (zb - za),
                    DVec3::new(0.0, -depth, 0.0),
                ));
            }
        }
    }

    fn roof(&mut self, rng: &mut Rng) {
        self.shell_except(Host::Roof);
        let s = self.size;
        self.strips(s.x, s.y, |u, v| DVec3::new(u, v, s.z));
        let [u0, u1, v0, v1] = self.hole;
        let t = self.wall;
        let at = |u: f64, v: f64, z: f64| DVec3::new(u, v, z);
        if t > 0.0 {
            let dz = DVec3::Z * t;
            self.occluders
                .push(quad(at(u0, v0, s.z), DVec3::X * (u1 - u0), dz));
            self.occluders
                .push(quad(at(u0, v1, s.z), DVec3::X * (u1 - u0), dz));
            self.occluders
                .push(quad(at(u0, v0, s.z), DVec3::Y * (v1 - v0), dz));
            self.occluders
                .push(quad(at(u1, v0, s.z), DVec3::Y * (v1 - v0), dz));
        }
        let top = s.z + t;
        self.opening = [
            at(u0, v0, top),
            at(u1, v0, top),
            at(u1, v1, top),
            at(u0, v1, top),
        ];
        if rng.chance(0.5) {
            // A shade panel above, partly over the opening.
            let z = top + rng.range(0.05, 1.0);
            let (w, d) = (
                (u1 - u0) * rng.range(0.2, 1.2),
                (v1 - v0) * rng.range(0.2, 1.2),
            );
            let (a, b) = (rng.range(u0 - w, u1), rng.range(v0 - d, v1));
            self.occluders
                .push(quad(at(a, b, z), DVec3::X * w, DVec3::Y * d));
        }
    }

    /// The turn and shift as a map of points and of directions.
    pub fn place(&self, p: DVec3) -> DVec3 {
        DMat3::from_rotation_z(self.turn_rad) * p + self.shift
    }

    pub fn turn(&self, d: DVec3) -> DVec3 {
        DMat3::from_rotation_z(self.turn_rad) * d
    }

    /// Adds the room, turned and shifted, to the builder (black surfaces).
    pub fn add_to(&self, b: &mut SceneBuilder, m: MaterialId) {
        for q in self.shell.iter().chain(&self.occluders) {
            let q = q.map(|p| self.place(p));
            b.triangle([q[0], q[1], q[2]], m);
            b.triangle([q[0], q[2], q[3]], m);
        }
    }

    pub fn black(b: &mut SceneBuilder) -> MaterialId {
        b.material(Material::opaque("black", 0.0))
    }

    /// The opening's outer face and its occluders, turned and shifted.
    pub fn opening_polygons(&self) -> (Vec<DVec3>, Vec<Vec<DVec3>>) {
        let o = self.opening.iter().map(|&p| self.place(p)).collect();
        let occ = self
            .occluders
            .iter()
            .map(|q| q.iter().map(|&p| self.place(p)).collect())
            .collect();
        (o, occ)
    }

    /// A random calculation point in the room's frame (before the turn):
    /// anywhere inside, 1 cm from a wall, just below or above the sill or
    /// the head, or in the reveal; with any normal, the upward one, or one
    /// facing the opening.
    pub fn random_point(&self, rng: &mut Rng) -> (DVec3, DVec3) {
        let s = self.size;
        let [u0, u1, v0, v1] = self.hole;
        let near = [0.01, 0.05, rng.range(0.01, 0.3)][rng.below(3)];
        let mut p = DVec3::new(
            rng.range(0.01, s.x - 0.01),
            rng.range(0.01, s.y - 0.01),
            rng.range(0.01, s.z - 0.01),
        );
        match (self.host, rng.below(5)) {
            (_, 0) => {}
            (Host::Facade, 1) => {
                // Just below or above the sill or the head.
                let edge = if rng.chance(0.5) { v0 } else { v1 };
                p.z = (edge + if rng.chance(0.5) { near } else { -near }).clamp(0.01, s.z - 0.01);
                p.y = rng.range(0.01, 1.0_f64.min(s.y - 0.01));
            }
            (Host::Facade, 2) if self.wall > 0.03 => {
                // In the reveal.
                p.y = -rng.range(0.01, self.wall - 0.01);
                p.x = rng.range(u0 + 0.01, u1 - 0.01);
                p.z = rng.range(v0 + 0.01, v1 - 0.01);
            }
            (Host::Facade, 3) => p.y = near,
            (Host::Roof, 1) => p.z = s.z - near,
            (_, _) => {
                // 1 cm from a side wall.
                if rng.chance(0.5) {
                    p.x = 0.01
                } else {
                    p.x = s.x - 0.01
                }
            }
        }
        let n = match rng.below(3) {
            0 => DVec3::Z,
            1 => {
                let c = match self.host {
                    Host::Facade => DVec3::new(0.5 * (u0 + u1), -self.wall, 0.5 * (v0 + v1)),
                    Host::Roof => DVec3::new(0.5 * (u0 + u1), 0.5 * (v0 + v1), s.z),
                };
                (c - p).normalize()
            }
            _ => rng.direction(),
        };
        (p, n)
    }
}
