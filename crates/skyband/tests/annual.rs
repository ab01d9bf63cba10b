//! Annual coefficients against single-instant runs: for a room with a
//! window (grey surfaces, so with interreflection the reflected sky and sun
//! matter) and an obstruction outside, the hourly product of the
//! sky-independent coefficients equals the band kernel run with that hour's
//! sky and sun, converged (finer bands than the defaults and planes told
//! apart by every boundary, for the sensor and the form factors alike, so
//! that the reference's own refinement error is well below the 1 % tested;
//! the same patches), to
//! within 1 % at every sensor (docs/annual.md), under all
//! fifteen ISO general skies and the CIE overcast sky, with and without
//! interreflection, and under Perez all-weather skies from overcast to clear
//! with their direct sun; the direct sun alone equals the kernel's sun part.

mod common;

use glam::DVec3;
use skyband::annual::{Coefficients, HourLight};
use skyband::sky::{Normalisation, Perez, PerezInput, Sky, SkyModel};
use skyband::sun::{Sun, SunPosition};
use skyband::{Daylight, Evaluator, Scene, Settings};

/// The CIE 171 room with its window and a wall outside.
fn scene() -> Scene {
    common::room_5_11_obstructed()
}

fn sensors() -> Vec<(DVec3, DVec3)> {
    let mut out: Vec<(DVec3, DVec3)> = common::points_5_11()
        .into_iter()
        .map(|(_, p, n)| (p, n))
        .collect();
    // A point on the outside façade and one on the ground in front.
    out.push((DVec3::new(2.0, -0.01, 1.5), -DVec3::Y));
    out.push((DVec3::new(2.0, -3.0, 0.0), DVec3::Z));
    out
}

/// Skies over the year: every ISO type and the overcast sky, suns in front,
/// beside and behind the façade.
fn hours() -> Vec<HourLight> {
    let mut out = Vec::new();
    for (k, t) in (1u8..=16).enumerate() {
        let sun = SunPosition::new(10.0 + 5.0 * (k % 12) as f64, 100.0 + 23.0 * k as f64);
        let model = SkyModel::cie_general(t, sun).unwrap();
        let sky = Sky::new(model, Normalisation::ZenithLuminance(5000.0), Some(sun)).unwrap();
        let direct = (7..=15).contains(&t).then_some(Sun {
            position: sun,
            direct_normal_illuminance_lux: 60_000.0,
        });
        out.push(HourLight {
            sky: Some(sky),
            sun: direct,
        });
    }
    // Perez all-weather skies, overcast to clear, with their direct sun.
    for (k, (dni, dhi)) in [(0.0, 120.0), (150.0, 250.0), (450.0, 180.0), (850.0, 90.0)]
        .into_iter()
        .enumerate()
    {
        let sun = SunPosition::new(20.0 + 12.0 * k as f64, 140.0 + 30.0 * k as f64);
        let input = PerezInput::Irradiance {
            direct_normal_w_m2: dni,
            diffuse_horizontal_w_m2: dhi,
        };
        let perez = Perez::new(sun, 80 + 60 * k as u16, input, Some(8.0)).unwrap();
        let direct = perez.direct_sun();
        out.push(HourLight {
            sky: Some(perez.sky().unwrap()),
            sun: (direct.direct_normal_illuminance_lux > 0.0).then_some(direct),
        });
    }
    out
}

/// Below this fraction of the global horizontal illuminance a difference
/// counts against the illuminance scale, not against the value.
const FLOOR: f64 = 1e-4;

fn compare(interreflection: bool) {
    let scene = scene();
    let settings = Settings {
        interreflection,
        ..Settings::default()
    };
    let points = sensors();
    let coefficients = Coefficients::compute(&scene, &points, &settings, &|_, _| {});
    let hours = hours();
    let results = coefficients.hourly(&scene, &hours, &|_| {});
    let converged = Settings {
        bands: common::converged_bands(),
        ..settings
    };
    let mut worst: f64 = 0.0;
    let (mut worst_case, mut over) = (String::new(), 0usize);
    for (h, light) in hours.iter().enumerate() {
        let daylight = Daylight::new(light.sky.clone().unwrap(), light.sun);
        let radiosity = converged.solve_interreflection(&scene, &daylight, &|_, _| {});
        let evaluator = Evaluator::new(&scene, &daylight)
            .with_bands(converged.bands)
            .with_interreflection(radiosity.as_ref());
        let eh = daylight.global_horizontal_illuminance_lux();
        for (p, &(pos, n)) in points.iter().enumerate() {
            let want = evaluator.illuminance(pos, n);
            let got = results.total_lux[p * hours.len() + h] as f64;
            let sun = results.direct_sun_lux[p * hours.len() + h] as f64;
            // 1 % of the value, with a floor of 1e-4 of the global
            // horizontal illuminance for points that get almost nothing, in
            // every hour, with sun or without. Where a shadow's edge crosses
            // an element cell or a cell of the lit ground, the
            // single-instant run takes the exact sun at every point it
            // gathers, the hourly product the sun of small parts of the
            // cell through each viewer's samples spread over the patches
            // they stand for (docs/annual.md, "Sun patches on surfaces",
            // "The lit ground"). Measured: within 0.82 % in the sunny hours
            // (the sun's patches inside the room on the default cells),
            // 0.10 % in the others; before the ground's parts, its patches
            // and the node sides' ground sun, 1.5 % (a ceiling point that
            // sees the window's upper edge lie along the building's shadow
            // on the ground), and 10.5 % before the viewers' kernels and
            // the sub-cells' means.
            let allowed = 0.01 * (want.total_lux.abs() + FLOOR * eh);
            let err = 0.01 * (got - want.total_lux).abs() / allowed;
            if err > worst {
                worst = err;
                worst_case = format!("hour {h} point {p} ({pos}): annual {got} vs {want:?}");
            }
            over += usize::from(err >= 0.01);
            assert!(
                (sun - want.sun_lux).abs() <= 1e-5 * want.sun_lux.max(1.0),
                "hour {h} point {p}: direct sun {sun} vs {}",
                want.sun_lux
            );
        }
    }
    eprintln!("interreflection {interreflection}: worst difference {worst:.2e} (relative, in units of 1 % of the value), {over} beyond: {worst_case}");
    assert!(worst < 0.01, "{over} cases beyond 1 %, worst {worst_case}");
}

#[test]
fn hourly_products_equal_single_instant_runs_without_interreflection() {
    compare(false);
}

#[test]
fn hourly_products_equal_single_instant_runs_with_interreflection() {
    compare(true);
}

/// The CIE 171 room with only its floor grey (ρ 0.5), the rest black, on a
/// black ground: the light reflected to a point is the floor's first
/// bounce.
fn floor_only_room() -> Scene {
    use skyband::geometry::Material;
    let mut b = Scene::builder();
    b.ground_reflectance(0.0);
    let floor = b.material(Material::opaque("floor", 0.5));
    let black = b.material(Material::opaque("black", 0.0));
    common::rect(&mut b, DVec3::ZERO, DVec3::new(4.0, 4.0, 0.0), floor);
    common::rect(
        &mut b,
        DVec3::new(0.0, 0.0, 3.0),
        DVec3::new(4.0, 4.0, 3.0),
        black,
    );
    common::rect(
        &mut b,
        DVec3::new(0.0, 4.0, 0.0),
        DVec3::new(4.0, 4.0, 3.0),
        black,
    );
    common::rect(&mut b, DVec3::ZERO, DVec3::new(0.0, 4.0, 3.0), black);
    common::rect(
        &mut b,
        DVec3::new(4.0, 0.0, 0.0),
        DVec3::new(4.0, 4.0, 3.0),
        black,
    );
    common::rect_with_hole(
        &mut b,
        (0, 2, 1),
        0.0,
        [0.0, 4.0, 0.0, 3.0],
        [1.0, 3.0, 1.0, 2.0],
        black,
    );
    b.build().unwrap()
}

/// Patches of sun on the floor seen from the ceiling and a side wall, the
/// sky all but dark: the hourly product equals the converged
/// single-instant run within 1 % at every point (docs/annual.md, "Sun
/// patches on surfaces").
///
/// * A strip 15 cm wide along the window wall (the sun at 45° from 261°,
///   nearly along the façade), narrower than the floor's cells, its long
///   edges along their rows; the points' samples in the cells are few.
///   Before the viewers' kernels and the sub-cells' means the hourly
///   product was 1–94 % off (−63 % at one ceiling point, +56 % at a wall
///   point); measured now within 0.07 %.
/// * The window's patch at 40° from 238° over cells of two sizes: the
///   samples of the points at the back passed over some of its cells
///   (−28 % and −40 % at two points), and a shaded cell beside a coarser
///   one carried negative sun at the points that follow the coarser edge
///   (−1.4 % at the rest); measured now within 0.14 %.
#[test]
fn patches_of_sun_on_the_floor_are_reflected_as_single_instant_runs() {
    let scene = floor_only_room();
    let points: Vec<(DVec3, DVec3)> = (0..8)
        .map(|i| (DVec3::new(2.0, 0.25 + 0.5 * i as f64, 3.0), -DVec3::Z))
        .chain((0..4).map(|i| (DVec3::new(0.0, 0.5 + i as f64, 1.5), DVec3::X)))
        .collect();
    let settings = Settings::default();
    let coefficients = Coefficients::compute(&scene, &points, &settings, &|_, _| {});
    let converged = Settings {
        bands: common::converged_bands(),
        ..settings
    };
    for (altitude, azimuth) in [(45.0, 261.0), (40.0, 238.0)] {
        let sun = SunPosition::new(altitude, azimuth);
        let model = SkyModel::cie_general(8, sun).unwrap();
        let sky = Sky::new(model, Normalisation::ZenithLuminance(1e-3), Some(sun)).unwrap();
        let direct = Sun {
            position: sun,
            direct_normal_illuminance_lux: 60_000.0,
        };
        let light = HourLight {
            sky: Some(sky.clone()),
            sun: Some(direct),
        };
        let (total, _) = coefficients.hour(&scene, &light);
        let daylight = Daylight::new(sky, Some(direct));
        let radiosity = converged.solve_interreflection(&scene, &daylight, &|_, _| {});
        let evaluator = Evaluator::new(&scene, &daylight)
            .with_bands(converged.bands)
            .with_interreflection(radiosity.as_ref());
        for (p, &(pos, n)) in points.iter().enumerate() {
            let want = evaluator.illuminance(pos, n);
            assert!(
                want.interreflected_lux > 10.0,
                "point {p}: the patch is seen"
            );
            let got = total[p] as f64;
            assert!(
                (got - want.total_lux).abs() <= 0.01 * want.total_lux,
                "sun {altitude}/{azimuth}, point {p} ({pos}): annual {got} vs {want:?}"
            );
        }
    }
}

/// A night hour, and an hour with neither sky nor sun, give nothing.
#[test]
fn dark_hours_give_zero() {
    let scene = scene();
    let points = sensors();
    let c = Coefficients::compute(&scene, &points, &Settings::default(), &|_, _| {});
    let (total, sun) = c.hour(&scene, &HourLight::default());
    assert!(total.iter().chain(&sun).all(|&x| x == 0.0));
}

/// Sensors computed in chunks against one [`SurfaceViews`] (as the workers
/// of a cluster compute them) and joined are the same bits as all of them
/// at once, for coefficients and hourly results, with interreflection.
#[test]
fn sensors_computed_in_chunks_are_the_same_bits_as_all_at_once() {
    use skyband::annual::SurfaceViews;
    let scene = scene();
    let points = sensors();
    let settings = Settings {
        interreflection: true,
        ..Settings::default()
    };
    let hours = hours();
    let whole = Coefficients::compute(&scene, &points, &settings, &|_, _| {}).hourly(
        &scene,
        &hours,
        &|_| {},
    );
    let surfaces = SurfaceViews::compute(&scene, &settings, &|_, _| {});
    let (mut total, mut sun) = (Vec::new(), Vec::new());
    for chunk in points.chunks(3) {
        let part = Coefficients::for_sensors(&surfaces, &scene, chunk, &settings, &|_, _| {})
            .hourly(&scene, &hours, &|_| {});
        total.extend(part.total_lux);
        sun.extend(part.direct_sun_lux);
    }
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert!(whole.total_lux.iter().any(|&x| x > 0.0));
    assert_eq!(bits(&whole.total_lux), bits(&total));
    assert_eq!(bits(&whole.direct_sun_lux), bits(&sun));
}

/// The hourly product takes its daylit hours in blocks; an hour's result
/// is the same bits in any block as alone, with dark hours between and the
/// hours in reverse order (other blocks), with interreflection.
#[test]
fn an_hour_is_the_same_bits_alone_as_in_any_block() {
    let scene = scene();
    let points = sensors();
    let settings = Settings {
        interreflection: true,
        ..Settings::default()
    };
    let mut hours = hours();
    hours.insert(3, HourLight::default());
    hours.insert(11, HourLight::default());
    let c = Coefficients::compute(&scene, &points, &settings, &|_, _| {});
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let check = |hours: &[HourLight]| {
        let all = c.hourly(&scene, hours, &|_| {});
        let nh = hours.len();
        for (h, light) in hours.iter().enumerate() {
            let (total, sun) = c.hour(&scene, light);
            let column = |v: &[f32]| (0..points.len()).map(|p| v[p * nh + h]).collect::<Vec<_>>();
            assert_eq!(bits(&total), bits(&column(&all.total_lux)), "hour {h}");
            assert_eq!(bits(&sun), bits(&column(&all.direct_sun_lux)), "hour {h}");
        }
    };
    check(&hours);
    hours.reverse();
    check(&hours);
}
