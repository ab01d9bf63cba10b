//! Seconds per image of `skyband render` (run: `cargo bench -p skyband --bench render`).
//!
//! A 480 × 320 anti-aliased image (default settings: 4 × 4 samples at edges,
//! the default interpolation tolerance) under the CIE overcast sky, and
//! under the CIE clear sky with direct sun, of two exteriors of about 1,000
//! triangles:
//!
//! * `block_city`: 81 plain boxes (972 triangles) seen from a corner, about
//!   5,000 kernel evaluations an image;
//! * `fig8`: the building of `examples/fig8` (1,008 triangles, read from its
//!   OBJ file), a façade of fins and slabs every few pixels, with trees:
//!   about 20,000 evaluations, each some 3–4× dearer than the city's.
//!
//! All cores (the rayon pool). Each image runs the band kernel at thousands
//! of points, so a run takes as long as that many kernel evaluations on the
//! scene (see the `kernel` bench); criterion's flat sampling runs each image
//! once per sample (`fig8` takes about ten minutes a case).

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use skyband::render::{render, Camera, RenderSettings};
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::{Sun, SunPosition};
use skyband::SceneBuilder;

/// The two skies of each exterior: overcast, and clear with its sun.
fn skies() -> [(&'static str, Sky, Option<Sun>); 2] {
    let sun = SunPosition::new(42.0, 200.0);
    [
        (
            "overcast",
            Sky::new(
                SkyModel::cie_overcast(),
                Normalisation::ZenithLuminance(6000.0),
                None,
            )
            .expect("sky"),
            None,
        ),
        (
            "clear_with_sun",
            Sky::new(SkyModel::cie_clear(sun), Normalisation::SolarAltitude, None).expect("sky"),
            Some(Sun {
                position: sun,
                direct_normal_illuminance_lux: 80_000.0,
            }),
        ),
    ]
}

fn bench_exterior(
    c: &mut Criterion,
    group: &str,
    triangles: usize,
    build: &dyn Fn(&mut SceneBuilder),
    cam: &Camera,
) {
    let mut g = c.benchmark_group(group);
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(1));
    g.measurement_time(Duration::from_secs(60));
    for (name, sky, sun) in skies() {
        let mut b = common::lit(sky);
        b.ground_reflectance(0.25);
        b.sun(sun);
        build(&mut b);
        let scene = b.build().expect("valid scene");
        assert_eq!(scene.triangles().len(), triangles);
        g.bench_function(name, |bench| {
            bench.iter(|| {
                render(
                    &scene.evaluator(),
                    cam,
                    &RenderSettings::default(),
                    &|_, _| {},
                )
                .expect("render")
            })
        });
    }
    g.finish();
}

fn bench_render(c: &mut Criterion) {
    bench_exterior(
        c,
        "render_480x320_block_city_972_triangles",
        972,
        &|b| common::block_city(b, 9),
        &common::block_city_camera(480, 320),
    );
    bench_exterior(
        c,
        "render_480x320_fig8_1008_triangles",
        1008,
        &common::fig8_exterior,
        &common::fig8_camera(480, 320),
    );
}

criterion_group!(benches, bench_render);
criterion_main!(benches);
