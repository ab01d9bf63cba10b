//! Points per second of the band kernel (run: `cargo bench -p skyband --bench kernel`).
//!
//! * the CIE 171 case 5.11 room (2 × 1 m window) with a 16 × 16 work-plane
//!   grid at 0.85 m, under the CIE overcast and the CIE clear (type 12) skies;
//! * generated "city" scenes of about 1k, 10k, 100k and 1M triangles (a grid
//!   of boxes of varied heights), 64 points at street level and on façades,
//!   so that the cost's growth with scene size is visible.
//!
//! * the surface points an image of the `examples/fig8` exterior (1,008
//!   triangles) evaluates, at the default and the image band tolerance.
//!
//! * shadow rays (`Scene::transmittance_to_infinity`) from the city's
//!   points towards suns all over the sky: the ray–triangle test and the
//!   BVH walk that the direct sun, the sun patches and the annual hours use.
//!
//! All runs but the rays' use the rayon pool (all cores), as `skyband
//! points` does; the rays run on one thread.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::DVec3;
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::SunPosition;

fn overcast() -> Sky {
    Sky::new(
        SkyModel::cie_overcast(),
        Normalisation::ZenithLuminance(1000.0),
        None,
    )
    .unwrap()
}

fn room_grid() -> Vec<(DVec3, DVec3)> {
    let mut pts = Vec::new();
    for i in 0..16 {
        for j in 0..16 {
            let x = 0.125 + 0.25 * i as f64;
            let y = 0.125 + 0.25 * j as f64;
            pts.push((DVec3::new(x, y, 0.85), DVec3::Z));
        }
    }
    pts
}

fn city_points() -> Vec<(DVec3, DVec3)> {
    let mut pts = Vec::new();
    for k in 0..32 {
        // Street level in the 4 m gaps, and on façades facing the street.
        let x = 1.0 + (k % 8) as f64 * 1.5 - 6.0;
        let y = -0.5 * (k / 8) as f64;
        pts.push((DVec3::new(x, y, 0.0), DVec3::Z));
        pts.push((DVec3::new(2.0, x, 1.5 + (k % 5) as f64 * 2.0), -DVec3::X));
    }
    pts
}

fn bench_room(c: &mut Criterion) {
    let mut g = c.benchmark_group("room_5_11_grid");
    g.measurement_time(Duration::from_secs(5));
    let pts = room_grid();
    g.throughput(Throughput::Elements(pts.len() as u64));
    let sun = SunPosition::new(60.0, 180.0);
    let skies = [
        ("overcast", overcast()),
        (
            "clear_type12",
            Sky::new(
                SkyModel::cie_general(12, sun).unwrap(),
                Normalisation::ZenithLuminance(1000.0),
                None,
            )
            .unwrap(),
        ),
    ];
    for (name, sky) in skies {
        let mut b = common::lit(sky);
        common::room_5_11(&mut b, [1.0, 3.0, 1.0, 2.0]);
        let scene = b.build().unwrap();
        g.bench_function(name, |bench| {
            bench.iter(|| scene.illuminance_many(&pts, &|_| {}))
        });
    }
    g.finish();
}

fn bench_city(c: &mut Criterion) {
    let mut g = c.benchmark_group("city");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(8));
    let pts = city_points();
    g.throughput(Throughput::Elements(pts.len() as u64));
    for n in [9usize, 29, 91, 289] {
        let mut b = common::lit(overcast());
        common::block_city(&mut b, n);
        let scene = b.build().unwrap();
        let tris = scene.triangles().len();
        g.bench_function(format!("{tris}_triangles"), |bench| {
            bench.iter(|| scene.illuminance_many(&pts, &|_| {}))
        });
    }
    g.finish();
}

/// A 96-point work-plane grid in a furnished room (282 triangles)
/// with interreflection, including the radiosity solve (scene build), which
/// is the bulk of it; target under 2 s on 2 cores.
fn bench_interior(c: &mut Criterion) {
    let mut g = c.benchmark_group("furnished_room");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(20));
    let pts = common::furnished_grid();
    let build = |interreflection: bool| {
        let mut b = common::lit(overcast());
        b.ground_reflectance(0.2);
        b.settings(skyband::Settings {
            interreflection,
            ..Default::default()
        });
        common::furnished_room(&mut b);
        b.build().unwrap()
    };
    g.bench_function("grid96_interreflection_total", |bench| {
        bench.iter(|| {
            let scene = build(true);
            scene.illuminance_many(&pts, &|_| {})
        })
    });
    let scene = build(true);
    g.bench_function("grid96_final_gather_only", |bench| {
        bench.iter(|| scene.illuminance_many(&pts, &|_| {}))
    });
    g.bench_function("radiosity_solve_only", |bench| bench.iter(|| build(true)));
    g.finish();
}

/// The points an image of the fig8 exterior evaluates (surface points seen
/// through a 24 × 16 grid of its camera's pixels), at the default band
/// tolerance and at the one images use.
fn bench_exterior(c: &mut Criterion) {
    use skyband::bands::BandSettings;
    use skyband::render::trace::{SurfaceKeys, Tracer};
    let mut b = common::lit(
        Sky::new(
            SkyModel::cie_overcast(),
            Normalisation::ZenithLuminance(6000.0),
            None,
        )
        .unwrap(),
    );
    b.ground_reflectance(0.25);
    common::fig8_exterior(&mut b);
    let scene = b.build().unwrap();
    let cam = common::fig8_camera(480, 320);
    let keys = SurfaceKeys::new(&scene.scene);
    let evaluator = scene.evaluator();
    let tracer = Tracer::new(&evaluator, &keys);
    let mut pts = Vec::new();
    for j in 0..16 {
        for i in 0..24 {
            let d = cam
                .ray(i as f64 * 20.0 + 10.0, j as f64 * 20.0 + 10.0)
                .unwrap();
            let s = tracer.trace(cam.position, d);
            if s.is_surface() {
                pts.push((s.point, s.normal));
            }
        }
    }
    let mut g = c.benchmark_group("fig8_exterior_points");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(10));
    g.throughput(Throughput::Elements(pts.len() as u64));
    for (name, bands) in [
        ("default_tolerance", BandSettings::default()),
        ("image_tolerance", BandSettings::default().for_images()),
    ] {
        g.bench_function(name, |bench| {
            bench.iter(|| {
                use rayon::prelude::*;
                pts.par_iter()
                    .map(|&(p, n)| scene.diffuse_with(p, n, bands).sky_lux)
                    .sum::<f64>()
            })
        });
    }
    g.finish();
}

/// Shadow rays in the block city of 10,092 triangles: from each city
/// point, towards 256 suns spread over the upper hemisphere (a golden-angle
/// spiral), one thread.
fn bench_rays(c: &mut Criterion) {
    let mut g = c.benchmark_group("shadow_rays");
    g.measurement_time(Duration::from_secs(5));
    let mut b = common::lit(overcast());
    common::block_city(&mut b, 29);
    let scene = b.build().unwrap();
    const SUNS: usize = 256;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let suns: Vec<DVec3> = (0..SUNS)
        .map(|k| {
            let z = (k as f64 + 0.5) / SUNS as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * k as f64;
            DVec3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect();
    let rays: Vec<(DVec3, DVec3)> = city_points()
        .iter()
        .flat_map(|&(p, n)| suns.iter().map(move |&d| (p + n * 1e-6, d)))
        .collect();
    g.throughput(Throughput::Elements(rays.len() as u64));
    g.bench_function("block_city_10092_triangles", |bench| {
        bench.iter(|| {
            rays.iter()
                .map(|&(o, d)| scene.scene.transmittance_to_infinity(o, d))
                .sum::<f64>()
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    bench_room,
    bench_city,
    bench_interior,
    bench_exterior,
    bench_rays
);
criterion_main!(benches);
