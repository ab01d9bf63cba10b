//! The band kernel skips the back faces of closed shells
//! (`skyband::geometry::BackFaces`, docs/method.md, "Back faces of closed
//! shells"). Random towns of closed boxes (some stacked, some with fins
//! against them), points in the streets, on façades and roofs and in the
//! air: the kernel with and without the culling must agree within its own
//! refinement tolerance, and a point inside a box must still see nothing.

mod common;

use common::rooms::Rng;
use glam::DVec3;
use skyband::geometry::Material;
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::SunPosition;
use skyband::Settings;

/// A random town of `blocks` blocks: boxes as (min, max) corners, on the
/// ground or stacked.
fn town(rng: &mut Rng, blocks: usize) -> Vec<(DVec3, DVec3)> {
    let mut boxes: Vec<(DVec3, DVec3)> = Vec::new();
    for _ in 0..blocks {
        let lo = DVec3::new(rng.range(-20.0, 16.0), rng.range(-20.0, 16.0), 0.0);
        let size = DVec3::new(
            rng.range(2.0, 8.0),
            rng.range(2.0, 8.0),
            rng.range(3.0, 20.0),
        );
        let hi = lo + size;
        boxes.push((lo, hi));
        if rng.chance(0.3) {
            // A storey on top, set back or flush (edges shared with the one
            // below when flush).
            let inset = if rng.chance(0.5) { 0.0 } else { 0.5 };
            let top = DVec3::new(hi.x - inset, hi.y - inset, hi.z + rng.range(2.0, 6.0));
            boxes.push((DVec3::new(lo.x + inset, lo.y + inset, hi.z), top));
        }
        if rng.chance(0.4) {
            // A fin against the south face.
            let x = rng.range(lo.x, hi.x - 0.3);
            boxes.push((
                DVec3::new(x, lo.y - rng.range(0.3, 1.5), 0.0),
                DVec3::new(x + 0.3, lo.y, hi.z * rng.range(0.3, 1.0)),
            ));
        }
    }
    boxes
}

fn inside_any(boxes: &[(DVec3, DVec3)], p: DVec3) -> bool {
    boxes
        .iter()
        .any(|(lo, hi)| p.cmpge(*lo).all() && p.cmple(*hi).all())
}

/// Points outside every box: in the streets (up), on a box's face 1 mm
/// off (its outward normal), on a roof, and in the air (any normal).
fn points(rng: &mut Rng, boxes: &[(DVec3, DVec3)]) -> Vec<(DVec3, DVec3)> {
    let mut out = Vec::new();
    while out.len() < 10 {
        let k = out.len();
        let (p, n) = match k % 4 {
            0 => (
                DVec3::new(rng.range(-25.0, 25.0), rng.range(-25.0, 25.0), 0.0),
                DVec3::Z,
            ),
            1 | 2 => {
                let (lo, hi) = boxes[rng.below(boxes.len())];
                let axis = rng.below(if k % 4 == 1 { 2 } else { 3 });
                let up = axis == 2 || rng.chance(0.5);
                let mut p = DVec3::new(
                    rng.range(lo.x, hi.x),
                    rng.range(lo.y, hi.y),
                    rng.range(lo.z, hi.z),
                );
                let mut n = DVec3::ZERO;
                p[axis] = if up { hi[axis] } else { lo[axis] };
                n[axis] = if up { 1.0 } else { -1.0 };
                (p + 1e-3 * n, n)
            }
            _ => (
                DVec3::new(
                    rng.range(-25.0, 25.0),
                    rng.range(-25.0, 25.0),
                    rng.range(0.5, 30.0),
                ),
                rng.direction(),
            ),
        };
        if !inside_any(boxes, p) && p.z >= 0.0 {
            out.push((p, n));
        }
    }
    out
}

/// The town under `sky`, its back faces culled or not, with or without
/// interreflection.
fn scene(
    boxes: &[(DVec3, DVec3)],
    sky: Sky,
    culling: bool,
    interreflection: bool,
) -> common::lit::Lit {
    let mut b = common::lit(sky);
    b.ground_reflectance(0.2);
    let m = b.material(Material::opaque("block", 0.6));
    for &(lo, hi) in boxes {
        common::cuboid(&mut b, lo, hi, m);
    }
    let mut settings = Settings {
        interreflection,
        ..Settings::default()
    };
    settings.bands.back_face_culling = culling;
    b.settings(settings);
    b.build().unwrap()
}

/// A small town and a sky, from `seed`.
fn small_town(seed: u64) -> (Rng, Vec<(DVec3, DVec3)>, Sky) {
    let mut rng = Rng::new(seed);
    let blocks = rng.below(6) + 5;
    let boxes = town(&mut rng, blocks);
    let sky = random_sky(&mut rng);
    (rng, boxes, sky)
}

fn random_sky(rng: &mut Rng) -> Sky {
    let sun = SunPosition::new(rng.range(5.0, 80.0), rng.range(0.0, 360.0));
    let model = SkyModel::cie_general(1 + rng.below(15) as u8, sun).unwrap();
    Sky::new(model, Normalisation::ZenithLuminance(5000.0), None).unwrap()
}

#[test]
fn culling_back_faces_changes_nothing_beyond_the_tolerance() {
    let (mut hidden, mut met) = (0usize, 0usize);
    // Twelve small towns, and two of 60 blocks (over 512 triangles: the
    // occlusion culling is on there too).
    for seed in 0..14 {
        let mut rng = Rng::new(seed);
        let large = seed >= 12;
        let blocks = if large { 60 } else { rng.below(6) + 5 };
        let boxes = town(&mut rng, blocks);
        let sky = random_sky(&mut rng);
        let (on, off) = (
            scene(&boxes, sky.clone(), true, false),
            scene(&boxes, sky.clone(), false, false),
        );
        assert_eq!(on.scene.triangles().len() >= 512, large);
        let eh = sky.horizontal_illuminance_lux();
        for (p, n) in points(&mut rng, &boxes) {
            let (a, b) = (on.illuminance(p, n), off.illuminance(p, n));
            // The planes are chosen alike, so without occlusion culling the
            // two see the same surfaces on the same planes: they agree far
            // within the kernel's tolerance (1e-5 of E_h), and a hundredth
            // of it is asked (measured: up to 7e-9 of E_h). With occlusion
            // culling, what the coverage hides depends on what was drawn
            // before and the refinement may differ: both stay within the
            // tolerance.
            let allowed = if large { 1e-5 } else { 1e-7 };
            let diff = (a.sky_lux - b.sky_lux).abs();
            assert!(diff <= allowed * eh, "seed {seed} {p} {n}: {a:?} vs {b:?}");
            for (i, t) in on.scene.triangles().iter().enumerate() {
                met += 1;
                hidden += usize::from(on.scene.back_faces().hidden_from(i as u32, t, p));
            }
        }
    }
    // The towns exercise the culling: a box seen from outside turns about
    // half of its faces away.
    assert!(hidden * 3 > met, "{hidden} of {met} hidden");
}

#[test]
fn a_point_inside_a_closed_box_still_sees_nothing() {
    let (_, boxes, sky) = small_town(99);
    let on = scene(&boxes, sky, true, false);
    for &(lo, hi) in &boxes {
        let c = 0.5 * (lo + hi);
        for n in [
            DVec3::Z,
            -DVec3::Z,
            DVec3::X,
            DVec3::new(0.3, -0.5, 0.8).normalize(),
        ] {
            let e = on.illuminance(c, n);
            assert_eq!((e.sky_lux, e.ground_lux), (0.0, 0.0), "{c} {n}");
        }
    }
}

/// With interreflection the form-factor runs skip the back faces too; the
/// totals agree within the form-factor preset's refinement tolerance
/// (1e-3 of the scale).
#[test]
fn culling_back_faces_keeps_the_interreflection() {
    let (mut rng, boxes, sky) = small_town(7);
    let (on, off) = (
        scene(&boxes, sky.clone(), true, true),
        scene(&boxes, sky.clone(), false, true),
    );
    let eh = sky.horizontal_illuminance_lux();
    for (p, n) in points(&mut rng, &boxes) {
        let (a, b) = (on.illuminance(p, n), off.illuminance(p, n));
        let diff = (a.sky_lux - b.sky_lux).abs();
        assert!(diff <= 1e-3 * eh, "{p} {n}: {a:?} vs {b:?}");
    }
}
