//! `[orientation]`: a scene written in any frame, with its up and north
//! stated, gives what the same scene written in the sky's frame gives. The
//! sky, the sun and the ground turn with the model, so a rotation of the
//! whole scene about any axis changes no result (the exact-by-default
//! promise: within 1e-4 relative or 1e-4 percentage points).

mod common;

use common::*;
use glam::{DMat3, DVec3};
use skyband::Illuminance;
use skyband_scene::LoadedScene;

/// The promise: results agree to 1e-4 of their value, or to 1e-4
/// percentage points of daylight factor (1e-6 of the sky's horizontal
/// illuminance), whichever is looser.
const RELATIVE: f64 = 1e-4;
const ABSOLUTE_PP: f64 = 1e-4;

/// A room on the ground (w × d × h) with a window in its south wall, an
/// overhang above the window and a fin beside it, as polygons.
struct Room {
    quads: Vec<[DVec3; 4]>,
    points: Vec<(DVec3, DVec3)>,
}

impl Room {
    fn random(rng: &mut Rng) -> Room {
        let (w, d, h) = (
            rng.range(3.0, 8.0),
            rng.range(3.0, 8.0),
            rng.range(2.5, 4.0),
        );
        let (x0, x1) = (rng.range(0.3, 0.45) * w, rng.range(0.55, 0.8) * w);
        let (z0, z1) = (rng.range(0.3, 1.0), rng.range(1.8, h - 0.2));
        let v = DVec3::new;
        let quad = |a: DVec3, b: DVec3, c: DVec3, e: DVec3| [a, b, c, e];
        let mut quads = vec![
            quad(v(0., 0., 0.), v(w, 0., 0.), v(w, d, 0.), v(0., d, 0.)),
            quad(v(0., 0., h), v(w, 0., h), v(w, d, h), v(0., d, h)),
            quad(v(0., d, 0.), v(w, d, 0.), v(w, d, h), v(0., d, h)),
            quad(v(0., 0., 0.), v(0., d, 0.), v(0., d, h), v(0., 0., h)),
            quad(v(w, 0., 0.), v(w, d, 0.), v(w, d, h), v(w, 0., h)),
            // The south wall (y = 0) around its window.
            quad(v(0., 0., 0.), v(w, 0., 0.), v(w, 0., z0), v(0., 0., z0)),
            quad(v(0., 0., z1), v(w, 0., z1), v(w, 0., h), v(0., 0., h)),
            quad(v(0., 0., z0), v(x0, 0., z0), v(x0, 0., z1), v(0., 0., z1)),
            quad(v(x1, 0., z0), v(w, 0., z0), v(w, 0., z1), v(x1, 0., z1)),
        ];
        let depth = rng.range(0.3, 1.2);
        let above = z1 + rng.range(0.0, 0.3);
        quads.push(quad(
            v(x0 - 0.2, 0., above),
            v(x1 + 0.2, 0., above),
            v(x1 + 0.2, -depth, above),
            v(x0 - 0.2, -depth, above),
        ));
        let fin = x1 + rng.range(0.05, 0.5);
        quads.push(quad(
            v(fin, 0., z0 - 0.2),
            v(fin, -depth, z0 - 0.2),
            v(fin, -depth, above),
            v(fin, 0., above),
        ));
        let mut points = Vec::new();
        for _ in 0..3 {
            let (x, y) = (rng.range(0.01, w - 0.01), rng.range(0.01, d - 0.01));
            points.push((v(x, y, rng.range(0.0, 1.0)), DVec3::Z));
            points.push((v(x, y, h - 0.001), -DVec3::Z));
            let z = rng.range(0.05, h - 0.05);
            points.push((v(w - 0.001, y, z), -DVec3::X));
            points.push((v(x, 0.01, z0 - 0.05), DVec3::Y));
        }
        // On the façade below the window, looking out.
        points.push((v(0.5 * (x0 + x1), -0.001, 0.5 * z0), -DVec3::Y));
        Room { quads, points }
    }
}

fn vec3(v: DVec3) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}

/// How a case is lit and computed.
#[derive(Clone, Copy)]
struct Light {
    /// CIE general sky type, 1..=16.
    sky_type: u32,
    /// The sun's altitude and azimuth, degrees.
    sun: (f64, f64),
    /// Direct normal illuminance of the sun, lux (0: none).
    direct_normal_lux: f64,
    interreflection: bool,
}

/// The scene file of `room` turned by `turn`, stating the turned up and
/// north (none when `turn` is the identity), under `light`.
fn scene_text(room: &Room, turn: DMat3, light: Light) -> String {
    let Light {
        sky_type,
        sun,
        direct_normal_lux,
        interreflection,
    } = light;
    let mut s = format!(
        "[sky]\nmodel = \"cie-general\"\ntype = {sky_type}\nzenith_luminance = 5000.0\n\
         [sun]\naltitude = {}\nazimuth = {}\ndirect_normal_illuminance = {direct_normal_lux:?}\n\
         [ground]\nreflectance = 0.2\n[materials.wall]\nreflectance = 0.5\n\
         [settings]\ninterreflection = {interreflection}\n",
        sun.0, sun.1
    );
    if turn != DMat3::IDENTITY {
        s += &format!(
            "[orientation]\nup = {}\nnorth = {}\n",
            vec3(turn * DVec3::Z),
            vec3(turn * DVec3::Y)
        );
    }
    for q in &room.quads {
        let vs: Vec<String> = q.iter().map(|&p| vec3(turn * p)).collect();
        s += &format!(
            "[[polygon]]\nmaterial = \"wall\"\nvertices = [{}]\n",
            vs.join(", ")
        );
    }
    s
}

fn results(loaded: &LoadedScene, points: &[(DVec3, DVec3)]) -> Vec<Illuminance> {
    let radiosity = loaded.solve_interreflection(&|_, _| {});
    loaded
        .evaluator(radiosity.as_ref())
        .illuminance_many(&loaded.frame.points(points), &|_| {})
}

/// How far `b` is from `a`, as a fraction of the allowance (≤ 1 passes),
/// for the diffuse daylight factor and for the total with the sun.
fn excess(a: &Illuminance, b: &Illuminance, sky_lux: f64) -> f64 {
    let df = (a.daylight_factor - b.daylight_factor).abs();
    let df_ratio = (df / (RELATIVE * a.daylight_factor.abs())).min(df / ABSOLUTE_PP);
    let total = (a.total_lux - b.total_lux).abs();
    let lux_floor = ABSOLUTE_PP / 100.0 * sky_lux;
    let total_ratio = (total / (RELATIVE * a.total_lux.abs())).min(total / lux_floor);
    df_ratio.max(total_ratio)
}

/// The worst excess over `cases` random rooms, each upright and turned by
/// a random rotation; `direct_normal_lux` of sun.
fn worst_over_turns(cases: usize, seed: u64, direct_normal_lux: f64, interreflection: bool) -> f64 {
    let mut rng = Rng(seed);
    let mut worst: f64 = 0.0;
    for case in 0..cases {
        let room = Room::random(&mut rng);
        let light = Light {
            sky_type: 1 + (rng.next() * 16.0) as u32 % 16,
            sun: (rng.range(5.0, 75.0), rng.range(0.0, 360.0)),
            direct_normal_lux,
            interreflection,
        };
        let upright = load_ok(&scene_text(&room, DMat3::IDENTITY, light), &[]);
        let sky_lux = upright.daylight.sky_horizontal_illuminance_lux();
        let want = results(&upright, &room.points);
        let turn = rng.rotation();
        let turned = load_ok(&scene_text(&room, turn, light), &[]);
        let turned_points: Vec<_> = room
            .points
            .iter()
            .map(|&(p, n)| (turn * p, turn * n))
            .collect();
        let got = results(&turned, &turned_points);
        for (k, (a, b)) in want.iter().zip(&got).enumerate() {
            let e = excess(a, b, sky_lux);
            worst = worst.max(e);
            assert!(
                e <= 1.0,
                "case {case}, point {k} {:?}, type {}, turned by {turn:?}: \
                 {b:?} against {a:?} upright",
                room.points[k],
                light.sky_type
            );
        }
    }
    worst
}

#[test]
fn a_room_turned_about_any_axis_with_its_sky_and_sun_gives_the_same_light() {
    let worst = worst_over_turns(24, 12, 60_000.0, false);
    println!("sky, ground and sun: worst difference {worst:.3} of the allowance");
}

/// With the interreflection, the lit ground and the sun patches they
/// reflect.
#[test]
fn the_same_holds_with_the_interreflection_and_the_lit_ground() {
    let worst = worst_over_turns(4, 99, 60_000.0, true);
    println!("with interreflection and sun: worst difference {worst:.3} of the allowance");
    let worst = worst_over_turns(2, 7, 0.0, true);
    println!("with interreflection, no direct sun: worst difference {worst:.3} of the allowance");
}

/// A Y-up frame (Blender's OBJ export, glTF's) with north along −Z, so
/// east is +X.
const Y_UP: &str = "[orientation]\nup = [0, 1, 0]\nnorth = [0, 0, -1]\n";

#[test]
fn a_y_up_file_places_its_grid_camera_and_views_in_its_own_frame() {
    let body = "[materials.wall]\nreflectance = 0.5\n\
                [[grid]]\nname = \"plane\"\norigin = [0, 0]\nsize = [2, 1]\nheight = 0.8\n\
                spacing = 0.5\nmargin = 0.25\n\
                [camera]\nposition = [5, 2, 5]\nlook_at = [0, 1, 0]\n\
                [[view]]\nname = \"eye\"\nposition = [1, 1.2, -1]\ndirection = [1, 0, 0]\n";
    let upright = load_ok(&format!("{SKY}{body}"), &[]);
    let y_up = load_ok(&format!("{SKY}{Y_UP}{body}"), &[]);
    // The rectangle lies in the file's horizontal plane, at its height.
    let (a, b) = (upright.grids[0].points(), y_up.grids[0].points());
    assert_eq!(a.len(), b.len());
    for ((pa, na), (pb, nb)) in a.iter().zip(&b) {
        assert_eq!((*pb, *nb), (DVec3::new(pa.x, pa.z, -pa.y), DVec3::Y));
        // Turned into the engine's frame they are the upright grid's points.
        let (pe, ne) = (y_up.frame.point(*pb), y_up.frame.direction(*nb));
        assert!((pe - *pa).length() < 1e-15 && (ne - *na).length() < 1e-15);
    }
    // The camera's and the view's up default to the file's up.
    assert_eq!(y_up.camera.unwrap().up, [0.0, 1.0, 0.0]);
    assert_eq!(upright.camera.unwrap().up, [0.0, 0.0, 1.0]);
    assert_eq!(y_up.views[0].view.up, DVec3::Y);
}

#[test]
fn a_y_up_box_stands_on_its_ground_and_comes_back_in_its_coordinates() {
    let body = "[materials.wall]\nreflectance = 0.5\n\
                [[box]]\nmin = [0, 0, -3]\nmax = [2, 3, 0]\nmaterial = \"wall\"\n";
    let y_up = load_ok(&format!("{SKY}{Y_UP}{body}"), &[]);
    // The box's lowest face is on the ground plane z = 0 of the engine.
    let lowest = y_up
        .scene
        .triangles()
        .iter()
        .flat_map(|t| t.vertices)
        .map(|v| v.z)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(lowest, 0.0);
    for t in y_up.scene.triangles() {
        for v in t.vertices {
            let file = y_up.frame.point_to_file(v);
            assert!(file.y >= 0.0 && file.z <= 0.0, "{file}");
        }
    }
    // A point on its roof, facing the file's up, sees the whole sky.
    let roof = y_up.frame.points(&[(DVec3::new(1.0, 3.0, -1.5), DVec3::Y)]);
    let e = y_up.evaluator(None).illuminance(roof[0].0, roof[0].1);
    assert!(
        (e.sky_lux / (std::f64::consts::PI * 1000.0) - 1.0).abs() < 1e-9,
        "{e:?}"
    );
}

#[test]
fn a_bad_orientation_is_an_error_naming_its_line_and_key() {
    for (table, key, words) in [
        (
            "[orientation]\nup = [0, 0, 0]\n",
            "orientation.up",
            "non-zero",
        ),
        (
            "[orientation]\nup = [0, 1, 0]\nnorth = [0, 2, 0]\n",
            "orientation.north",
            "parallel",
        ),
        (
            "[orientation]\nnorth = [0, 0, 1]\n",
            "orientation.north",
            "parallel",
        ),
        (
            "[orientation]\nup = [0, inf, 0]\n",
            "orientation.up",
            "non-finite",
        ),
    ] {
        let text = format!("{SKY}{table}");
        let (e, msg) = load_err(&text, &[]);
        let line = table.lines().count() + SKY.lines().count();
        assert_located(&e, &msg, line, key);
        assert_mentions(&msg, &[words]);
    }
    let (_, msg) = load_err(&format!("{SKY}[orientation]\nzenith = [0, 1, 0]\n"), &[]);
    assert_mentions(&msg, &["unknown key", "zenith"]);
}
