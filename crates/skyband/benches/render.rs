//! Seconds per image of `skyband render` (run: `cargo bench -p skyband --bench render`).
//!
//! A 480 × 320 anti-aliased image (default settings: 4 × 4 samples at edges,
//! interpolation tolerance 1 %) of the 1,008-triangle building exterior of
//! `examples/fig8` (read from its OBJ file), under the CIE overcast sky, and
//! under the CIE clear sky with direct sun. All cores (the rayon pool).
//!
//! Each image runs the band kernel at a few thousand points, so a run takes
//! as long as that many kernel evaluations on this scene (see the `kernel`
//! bench); criterion's flat sampling runs each image once per sample.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use skyband::render::{render, RenderSettings};
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::{Sun, SunPosition};
use skyband::Scene;

fn exterior(sky: Sky, sun: Option<Sun>) -> Scene {
    let mut b = Scene::builder(sky);
    b.ground_reflectance(0.25).sun(sun);
    common::fig8_exterior(&mut b);
    b.build().expect("valid scene")
}

fn bench_render(c: &mut Criterion) {
    let sun = SunPosition::new(42.0, 200.0);
    let cases = [
        (
            "overcast",
            exterior(
                Sky::new(
                    SkyModel::cie_overcast(),
                    Normalisation::ZenithLuminance(6000.0),
                    None,
                )
                .expect("sky"),
                None,
            ),
        ),
        (
            "clear_with_sun",
            exterior(
                Sky::new(SkyModel::cie_clear(sun), Normalisation::SolarAltitude, None)
                    .expect("sky"),
                Some(Sun {
                    position: sun,
                    direct_normal_illuminance_lux: 80_000.0,
                }),
            ),
        ),
    ];
    let cam = common::fig8_camera(480, 320);
    let mut g = c.benchmark_group("render_480x320_exterior_1008_triangles");
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(1));
    g.measurement_time(Duration::from_secs(60));
    for (name, scene) in &cases {
        assert_eq!(scene.triangles().len(), 1008);
        g.bench_function(*name, |bench| {
            bench.iter(|| {
                render(scene, &cam, &RenderSettings::default(), &|_, _| {}).expect("render")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_render);
criterion_main!(benches);
