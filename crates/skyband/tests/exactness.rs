//! The kernel's default settings against an independent reference on
//! random rooms (docs/validation.md, "Exact by default").
//!
//! The reference (`reference/`) never calls the kernel: it clips the
//! opening's outer face by the surface's plane and the horizon, subtracts
//! the central projections of the reveals and shading devices (polygon
//! Booleans), and integrates the sky over what is left, exactly for uniform
//! luminance (Lambert's polygon formula) and by adaptive subdivision with
//! exact cosine weights otherwise.
//!
//! Acceptance is that of CIE 171:2006: within 1 % of the reference or
//! 0.02 percentage points of daylight factor, whichever is larger, for
//! every case.

mod common;
mod reference;

use common::rooms::{Rng, Room};
use glam::{DMat3, DVec3};
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::SunPosition;

/// CIE 171:2006's acceptance: relative ...
const RELATIVE_TOLERANCE: f64 = 0.01;
/// ... or absolute, in percentage points of daylight factor.
const ABSOLUTE_TOLERANCE_PP: f64 = 0.02;
/// Random cases run in CI; `SKYBAND_EXACT_CASES` asks for more (the
/// ignored test below runs 5,000).
const CI_CASES: u64 = 300;

/// One of the sixteen standard skies (uniform, CIE traditional overcast,
/// the fifteen ISO 15469 general skies) with the sun anywhere above the
/// horizon.
fn random_sky(rng: &mut Rng) -> Sky {
    let sun = SunPosition::new(rng.range(2.0, 88.0), rng.range(0.0, 360.0));
    let model = match rng.below(17) {
        0 => SkyModel::Uniform,
        1 => SkyModel::CieOvercast,
        t => SkyModel::cie_general((t - 1) as u8, sun).unwrap(),
    };
    Sky::new(model, Normalisation::ZenithLuminance(1000.0), None).unwrap()
}

/// A random case: its description, the kernel's and the reference's
/// illuminance, and the horizontal illuminance of the sky.
struct Case {
    what: String,
    kernel_lux: f64,
    reference_lux: f64,
    horizontal_lux: f64,
}

impl Case {
    fn run(seed: u64) -> Case {
        let mut rng = Rng::new(seed);
        let room = Room::random(&mut rng);
        let sky = random_sky(&mut rng);
        let rho = if rng.chance(0.5) {
            0.0
        } else {
            rng.range(0.05, 0.5)
        };
        let mut b = common::lit(sky);
        b.ground_reflectance(rho);
        let m = Room::black(&mut b);
        room.add_to(&mut b, m);
        let lit = b.build().unwrap();
        let (p, n) = room.random_point(&mut rng);
        let (p, n) = (room.place(p), room.turn(n));
        let e = lit.illuminance(p, n);
        let (polygon, occluders) = room.opening_polygons();
        let opening = reference::Opening { polygon, occluders };
        let sky = lit.sky();
        let ground = lit.daylight.ground_luminance_cd_m2(rho);
        let r = reference::illuminance(p, n, &opening, &|w| sky.luminance_cd_m2(w), ground);
        Case {
            what: format!(
                "seed {seed}: {:?} room {:?}, wall {:.3} m, {} occluders, {} sky, ρg {rho:.2}, point {p} normal {n}",
                room.host,
                room.size,
                room.wall,
                room.occluders.len(),
                sky.model().name()
            ),
            kernel_lux: e.sky_lux,
            reference_lux: r.sky_lux + r.ground_lux,
            horizontal_lux: sky.horizontal_illuminance_lux(),
        }
    }

    /// The error as a fraction of what is allowed (1 = at the limit).
    fn error_ratio(&self) -> f64 {
        let diff = (self.kernel_lux - self.reference_lux).abs();
        let relative = diff / (RELATIVE_TOLERANCE * self.reference_lux.abs());
        let absolute = 100.0 * diff / self.horizontal_lux / ABSOLUTE_TOLERANCE_PP;
        relative.min(absolute)
    }
}

/// Runs `count` random cases from `first`; panics with every failing case.
fn random_rooms(first: u64, count: u64) {
    let mut failures = Vec::new();
    let mut worst = (0.0f64, String::new());
    for seed in first..first + count {
        let case = Case::run(seed);
        let ratio = case.error_ratio();
        assert!(ratio.is_finite(), "{}: not finite", case.what);
        let line = format!(
            "{}: kernel {:.6} lux, reference {:.6} lux ({:.3} of the allowance)",
            case.what, case.kernel_lux, case.reference_lux, ratio
        );
        if ratio > worst.0 {
            worst = (ratio, line.clone());
        }
        if ratio > 1.0 {
            failures.push(line);
        }
    }
    println!("worst of {count}: {}", worst.1);
    assert!(
        failures.is_empty(),
        "{} of {count} cases outside max(1 %, 0.02 pp):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn default_settings_match_the_reference_in_random_rooms() {
    let count = std::env::var("SKYBAND_EXACT_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(CI_CASES);
    random_rooms(0, count);
}

/// The large run whose worst case the docs report:
/// `cargo test --release -p skyband --test exactness -- --ignored`.
#[test]
#[ignore]
fn default_settings_match_the_reference_in_5000_random_rooms() {
    random_rooms(1_000_000, 5_000);
}

#[test]
fn reference_checks_itself_against_closed_forms() {
    reference::self_check_all();
}

/// The same scene turned about the vertical by any angle, with the sky
/// turned too, gives the same daylight factor within 1e-4 relative or
/// 1e-4 pp. On horizontal surfaces the sample planes' axis stays the
/// world's X, so the turn changes how every edge meets the planes.
#[test]
fn results_do_not_depend_on_the_scene_orientation() {
    const RELATIVE: f64 = 1e-4;
    const ABSOLUTE_PP: f64 = 1e-4;
    let mut rng = Rng::new(77);
    let mut worst: f64 = 0.0;
    for case in 0..24 {
        let room = Room::random(&mut rng);
        let (p, n) = room.random_point(&mut rng);
        let sun = SunPosition::new(rng.range(5.0, 80.0), rng.range(0.0, 360.0));
        let sky_type = 1 + rng.below(15) as u8;
        let turns = [0.0, rng.range(0.0, 360.0), 1.0, 30.0, 90.0];
        let mut first = None;
        for turn_deg in turns {
            // Turning the scene anticlockwise (seen from above) by θ turns
            // the sun's azimuth (clockwise from north) back by θ.
            let turned = SunPosition::new(sun.altitude_deg, sun.azimuth_deg - turn_deg);
            let model = SkyModel::cie_general(sky_type, turned).unwrap();
            let sky = Sky::new(model, Normalisation::ZenithLuminance(1000.0), None).unwrap();
            let rot = DMat3::from_rotation_z(turn_deg.to_radians());
            let mut b = common::lit(sky);
            b.ground_reflectance(0.2);
            let m = Room::black(&mut b);
            let place = |q: DVec3| rot * room.place(q);
            for quad in room.shell.iter().chain(&room.occluders) {
                let q = quad.map(place);
                b.triangle([q[0], q[1], q[2]], m);
                b.triangle([q[0], q[2], q[3]], m);
            }
            let lit = b.build().unwrap();
            let e = lit.illuminance(place(p), rot * room.turn(n));
            let df = e.daylight_factor;
            match first {
                None => first = Some(df),
                Some(df0) => {
                    let diff: f64 = (df - df0).abs();
                    let ratio = (diff / (RELATIVE * df0.abs())).min(diff / ABSOLUTE_PP);
                    worst = worst.max(ratio);
                    assert!(
                        ratio <= 1.0,
                        "case {case}, turned {turn_deg}°: DF {df} against {df0} unturned"
                    );
                }
            }
        }
    }
    println!("worst rotation difference: {worst:.3} of the allowance");
}

/// Along a line across a plain floor the kernel's result is a smooth
/// function of the point: each value lies within 0.2 % (median) and 1 %
/// (90th percentile) of the median of its 5 neighbours (itself and two on
/// each side), as a smooth function sampled every 2 cm does.
#[test]
fn results_are_smooth_along_a_line_across_the_floor() {
    let mut rng = Rng::new(5);
    for _ in 0..4 {
        let room = loop {
            let r = Room::random(&mut rng);
            if r.size.x > 4.0 {
                break r;
            }
        };
        let sky = Sky::new(
            SkyModel::CieOvercast,
            Normalisation::ZenithLuminance(1000.0),
            None,
        )
        .unwrap();
        let mut b = common::lit(sky);
        b.ground_reflectance(0.2);
        let m = Room::black(&mut b);
        room.add_to(&mut b, m);
        let lit = b.build().unwrap();
        let y = rng.range(0.3, room.size.y - 0.3);
        let points: Vec<(DVec3, DVec3)> = (0..200)
            .map(|k| {
                let x = 0.02 + (room.size.x - 0.04) * k as f64 / 199.0;
                (room.place(DVec3::new(x, y, 0.0)), DVec3::Z)
            })
            .collect();
        let values: Vec<f64> = lit
            .illuminance_many(&points, &|_| {})
            .iter()
            .map(|e| e.sky_lux)
            .collect();
        let mut deviations: Vec<f64> = values
            .windows(5)
            .map(|w| {
                let mut s = w.to_vec();
                s.sort_by(f64::total_cmp);
                let median = s[2];
                (w[2] - median).abs() / median.abs().max(1e-300)
            })
            .collect();
        deviations.sort_by(f64::total_cmp);
        let median = deviations[deviations.len() / 2];
        let p90 = deviations[deviations.len() * 9 / 10];
        assert!(
            median <= 0.002 && p90 <= 0.01,
            "room {:?}: deviation median {median}, 90th percentile {p90}",
            room.size
        );
    }
}

/// Daylight factors of the kernel and of the reference at `p` (normal up)
/// in `room` under `sky`, with a black ground.
fn both(room: &Room, sky: Sky, p: DVec3) -> Case {
    let mut b = common::lit(sky);
    b.ground_reflectance(0.0);
    let m = Room::black(&mut b);
    room.add_to(&mut b, m);
    let lit = b.build().unwrap();
    let p = room.place(p);
    let e = lit.illuminance(p, DVec3::Z);
    let (polygon, occluders) = room.opening_polygons();
    let sky = lit.sky();
    let r = reference::illuminance(
        p,
        DVec3::Z,
        &reference::Opening { polygon, occluders },
        &|w| sky.luminance_cd_m2(w),
        0.0,
    );
    Case {
        what: format!("{} sky, point {p}", sky.model().name()),
        kernel_lux: e.sky_lux,
        reference_lux: r.sky_lux,
        horizontal_lux: sky.horizontal_illuminance_lux(),
    }
}

/// The sixteen standard skies with the sun at 40° altitude, azimuth 160°.
fn sixteen_skies() -> Vec<Sky> {
    let sun = SunPosition::new(40.0, 160.0);
    let mut models = vec![SkyModel::Uniform, SkyModel::CieOvercast];
    models.extend((1..=15).map(|t| SkyModel::cie_general(t, sun).unwrap()));
    models
        .into_iter()
        .map(|m| Sky::new(m, Normalisation::ZenithLuminance(1000.0), None).unwrap())
        .collect()
}

/// A work-plane point 0.25 m from a 2 × 1.5 m window, 5 cm below and
/// above its sill (room 4 × 6 × 3 m, black), and floor points under a
/// window with an overhang whose front edge runs parallel to the façade,
/// turned 0°, 1° and 30° about the vertical: the cases where refinement
/// used to miss what changes inside a band.
#[test]
fn sills_and_overhangs_seen_edge_on_under_every_sky() {
    let size = DVec3::new(4.0, 6.0, 3.0);
    let hole = [1.0, 3.0, 0.9, 2.4];
    let mut failures = Vec::new();
    for turn_deg in [0.0f64, 1.0, 30.0] {
        let plain = Room::facade_with(size, hole, None, turn_deg.to_radians());
        let shaded = Room::facade_with(size, hole, Some((2.45, 0.8, 0.5)), turn_deg.to_radians());
        for sky in sixteen_skies() {
            let mut cases = vec![
                both(&plain, sky.clone(), DVec3::new(2.0, 0.25, 0.85)),
                both(&plain, sky.clone(), DVec3::new(2.0, 0.25, 0.95)),
            ];
            for (x, y) in [(2.0, 0.25), (2.4, 3.0)] {
                cases.push(both(&shaded, sky.clone(), DVec3::new(x, y, 0.0)));
                cases.push(both(&shaded, sky.clone(), DVec3::new(x, y, 0.85)));
            }
            for c in cases {
                if c.error_ratio() > 1.0 {
                    failures.push(format!(
                        "turned {turn_deg}°, {}: kernel {} lux, reference {} lux",
                        c.what, c.kernel_lux, c.reference_lux
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
