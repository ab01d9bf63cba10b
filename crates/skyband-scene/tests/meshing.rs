//! Meshing independence: the same surfaces cut into 1, 4 or 100 pieces, or
//! a wall ear-clipped around its window instead of given as four
//! rectangles, give the same interreflected light (docs/method.md,
//! "Meshing independence"). The elements are laid on the surfaces, not on
//! the triangles, so they are the same whatever the cut (the node counts
//! are compared exactly); what is left is the band quadrature of what each
//! node sees, whose sample planes follow the triangles' vertices.

mod common;

use common::*;
use glam::DVec3;

/// The allowance: half the accuracy target of the whole method (CIE 171's
/// 1 %, docs/validation.md "Accuracy targets"), the meshing independence
/// the method promises. Identical elements and runs split at cell and
/// shadow edges leave the band quadrature of what each node sees, which
/// follows the triangles' vertices: measured up to 0.11 % on the fixed
/// room, 0.15 % on random rooms under the sky and with sun, 0.14 % for a
/// wall ear-clipped against four rectangles (docs/validation.md "Any
/// meshing").
const RELATIVE: f64 = 5e-3;

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// A room: width, depth, height; the window's left, right, sill and head
/// on the south wall (y = 0); the overhang's depth.
#[derive(Clone, Copy, Debug)]
struct Room {
    size: [f64; 3],
    window: [f64; 4],
    overhang_m: f64,
}

impl Room {
    const FIXED: Room = Room {
        size: [5.0, 6.0, 3.0],
        window: [1.3, 3.7, 0.9, 2.3],
        overhang_m: 1.0,
    };

    fn random(rng: &mut Rng) -> Room {
        let (w, d, h) = (
            rng.range(3.0, 8.0),
            rng.range(3.0, 8.0),
            rng.range(2.5, 4.0),
        );
        let (x0, x1) = (rng.range(0.2, 0.45) * w, rng.range(0.55, 0.8) * w);
        let (z0, z1) = (rng.range(0.1, 0.4) * h, rng.range(0.6, 0.85) * h);
        Room {
            size: [w, d, h],
            window: [x0, x1, z0, z1],
            overhang_m: rng.range(0.3, 1.5),
        }
    }

    /// The surfaces as quads; the south wall as the four rectangles around
    /// the window.
    fn quads(&self) -> Vec<[DVec3; 4]> {
        let [w, _, h] = self.size;
        let [x0, x1, z0, z1] = self.window;
        let (lo, hi, zo) = (x0 - 0.3, x1 + 0.3, (z1 + 0.2).min(h - 0.05));
        let mut q = self.shell();
        q.extend([
            [v(0., 0., 0.), v(w, 0., 0.), v(w, 0., z0), v(0., 0., z0)],
            [v(0., 0., z1), v(w, 0., z1), v(w, 0., h), v(0., 0., h)],
            [v(0., 0., z0), v(x0, 0., z0), v(x0, 0., z1), v(0., 0., z1)],
            [v(x1, 0., z0), v(w, 0., z0), v(w, 0., z1), v(x1, 0., z1)],
        ]);
        q.push([
            v(lo, 0., zo),
            v(hi, 0., zo),
            v(hi, -self.overhang_m, zo),
            v(lo, -self.overhang_m, zo),
        ]);
        q
    }

    /// Floor, ceiling, and the north, west and east walls.
    fn shell(&self) -> Vec<[DVec3; 4]> {
        let [w, d, h] = self.size;
        vec![
            [v(0., 0., 0.), v(w, 0., 0.), v(w, d, 0.), v(0., d, 0.)],
            [v(0., 0., h), v(w, 0., h), v(w, d, h), v(0., d, h)],
            [v(0., d, 0.), v(w, d, 0.), v(w, d, h), v(0., d, h)],
            [v(0., 0., 0.), v(0., d, 0.), v(0., d, h), v(0., 0., h)],
            [v(w, 0., 0.), v(w, d, 0.), v(w, d, h), v(w, 0., h)],
        ]
    }

    /// The south wall ear-clipped around its window: eight triangles from
    /// the wall's corners to the window's.
    fn clipped_south_wall(&self) -> Vec<[DVec3; 3]> {
        let [w, _, h] = self.size;
        let [x0, x1, z0, z1] = self.window;
        let outer = [v(0., 0., 0.), v(w, 0., 0.), v(w, 0., h), v(0., 0., h)];
        let hole = [v(x0, 0., z0), v(x1, 0., z0), v(x1, 0., z1), v(x0, 0., z1)];
        (0..4)
            .flat_map(|k| {
                let (a, b, c, d) = (outer[k], outer[(k + 1) % 4], hole[k], hole[(k + 1) % 4]);
                [[a, b, d], [a, d, c]]
            })
            .collect()
    }

    fn points(&self) -> Vec<(DVec3, DVec3)> {
        let [w, d, h] = self.size;
        let [x0, x1, _, z1] = self.window;
        let zo = (z1 + 0.2).min(h - 0.05);
        vec![
            (v(0.5 * w, 0.5, 0.85), DVec3::Z),
            (v(0.5 * w, 0.4 * d, 0.85), DVec3::Z),
            (v(0.2 * w, 0.7 * d, 0.85), DVec3::Z),
            (v(0.8 * w, 0.9 * d, 0.85), DVec3::Z),
            (v(0.5 * w, 0.5 * d, h - 0.01), -DVec3::Z),
            (v(w - 0.01, 0.5 * d, 0.5 * h), -DVec3::X),
            (v(0.5 * w, d - 0.01, 0.5 * h), -DVec3::Y),
            (
                v(0.5 * (x0 + x1), -0.5 * self.overhang_m, zo - 0.01),
                -DVec3::Z,
            ),
            (v(0.5 * (x0 + x1), -0.01, 0.5), -DVec3::Y),
        ]
    }
}

/// The sky, with or without the sun's direct light.
fn header(sun: bool) -> String {
    let direct = if sun {
        "direct_normal_illuminance = 60000.0\n"
    } else {
        ""
    };
    format!(
        "[sky]\nmodel = \"cie-general\"\ntype = 12\nzenith_luminance = 5000.0\n\
         [sun]\naltitude = 35.0\nazimuth = 200.0\n{direct}\
         [ground]\nreflectance = 0.2\n[materials.wall]\nreflectance = 0.6\n"
    )
}

fn polygon(corners: &[DVec3]) -> String {
    let vs: Vec<String> = corners
        .iter()
        .map(|p| format!("[{:?}, {:?}, {:?}]", p.x, p.y, p.z))
        .collect();
    format!(
        "[[polygon]]\nmaterial = \"wall\"\nvertices = [{}]\n",
        vs.join(", ")
    )
}

/// Every quad cut into n × n pieces, under the sky with or without sun.
fn cut(quads: &[[DVec3; 4]], n: usize, sun: bool) -> String {
    let mut s = header(sun);
    for q in quads {
        let at =
            |a: f64, b: f64| q[0] + (q[1] - q[0]) * (a / n as f64) + (q[3] - q[0]) * (b / n as f64);
        for i in 0..n {
            for j in 0..n {
                let (a, b) = (i as f64, j as f64);
                s += &polygon(&[
                    at(a, b),
                    at(a + 1.0, b),
                    at(a + 1.0, b + 1.0),
                    at(a, b + 1.0),
                ]);
            }
        }
    }
    s
}

/// Total illuminance at the room's points, and the interreflection's node
/// count.
fn solve(scene: &str, points: &[(DVec3, DVec3)]) -> (Vec<f64>, usize) {
    let loaded = load_ok(scene, &[]);
    let r = loaded.solve_interreflection(&|_, _| {});
    let nodes = r.as_ref().map_or(0, |r| r.node_count());
    let e = loaded
        .evaluator(r.as_ref())
        .illuminance_many(points, &|_| {});
    (e.iter().map(|e| e.total_lux).collect(), nodes)
}

#[track_caller]
fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    let worst = got
        .iter()
        .zip(want)
        .map(|(g, w)| (g - w).abs() / w.abs())
        .fold(0.0, f64::max);
    eprintln!("{what}: largest difference {:.3} %", 100.0 * worst);
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        let rel = (g - w).abs() / w.abs();
        assert!(
            rel <= RELATIVE,
            "{what}, point {k}: {g} against {w} lux ({:.3} %)",
            100.0 * rel
        );
    }
}

#[test]
fn surfaces_cut_into_4_and_100_pieces_give_the_uncut_results() {
    let room = Room::FIXED;
    let points = room.points();
    let (whole, nodes) = solve(&cut(&room.quads(), 1, true), &points);
    for n in [2, 10] {
        let (pieces, pieces_nodes) = solve(&cut(&room.quads(), n, true), &points);
        assert_eq!(pieces_nodes, nodes, "{n} × {n} pieces: other elements");
        assert_close(&format!("{n} × {n} pieces"), &pieces, &whole);
    }
}

/// Random rooms cut into four, under the sky (with the sun's direct
/// light, see the next test).
#[test]
fn random_rooms_cut_into_four_give_the_uncut_results() {
    random_rooms_cut_into_four(false);
}

/// The same with direct sun: the sun patches' reflected light is integrated
/// along runs split at the shadows' edges (docs/method.md, "Sun patches"),
/// not at wherever the triangles end.
#[test]
fn random_rooms_cut_into_four_give_the_uncut_results_in_sun() {
    random_rooms_cut_into_four(true);
}

fn random_rooms_cut_into_four(sun: bool) {
    let mut rng = Rng(0x6d65_7368);
    for case in 0..4 {
        let room = Room::random(&mut rng);
        let points = room.points();
        let (whole, nodes) = solve(&cut(&room.quads(), 1, sun), &points);
        let (pieces, pieces_nodes) = solve(&cut(&room.quads(), 2, sun), &points);
        assert_eq!(pieces_nodes, nodes, "room {case} {room:?}: other elements");
        assert_close(&format!("room {case} {room:?}"), &pieces, &whole);
    }
}

/// An exporter's triangulation of a wall with a window (slivers from the
/// wall's corners) against the same wall as four rectangles, which meet at
/// T-junctions: both are one region (`radiosity/junctions.rs`), so the
/// elements are the same and what is left is the band quadrature.
#[test]
fn a_wall_ear_clipped_around_its_window_gives_the_rectangles_results() {
    let mut rng = Rng(0x636c_6970);
    for case in 0..3 {
        let room = if case == 0 {
            Room::FIXED
        } else {
            Room::random(&mut rng)
        };
        let points = room.points();
        let (rectangles, _) = solve(&cut(&room.quads(), 1, true), &points);
        let mut clipped = cut(&room.shell(), 1, true);
        for t in room.clipped_south_wall() {
            clipped += &polygon(&t);
        }
        let q = room.quads();
        clipped += &polygon(&q[q.len() - 1]);
        let (got, _) = solve(&clipped, &points);
        assert_close(
            &format!("room {case} {room:?} ear-clipped"),
            &got,
            &rectangles,
        );
    }
}
