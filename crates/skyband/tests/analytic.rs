//! The kernel against closed forms it did not produce (docs/formulas.md §1, §6, §11;
//! docs/validation.md, "Closed forms").

use std::f64::consts::PI;

use glam::DVec3;
use skyband::geometry::Material;

mod common;
use skyband::sky::{Normalisation, Sky, SkyModel};

fn sky(model: SkyModel) -> Sky {
    Sky::new(model, Normalisation::ZenithLuminance(1000.0), None).unwrap()
}

fn open_scene(model: SkyModel, ground: f64) -> common::Lit {
    let mut b = common::lit(sky(model));
    b.ground_reflectance(ground);
    b.build().unwrap()
}

fn tilted_normal(beta_deg: f64) -> DVec3 {
    let b = beta_deg.to_radians();
    // Tilted towards the south; any azimuth gives the same for these skies.
    DVec3::new(0.0, -b.sin(), b.cos())
}

#[test]
fn unobstructed_horizontal_illuminance() {
    let e = open_scene(SkyModel::uniform(), 0.0).illuminance(DVec3::ZERO, DVec3::Z);
    assert!(
        (e.sky_lux - PI * 1000.0).abs() < 1e-9 * PI * 1000.0,
        "{e:?}"
    );
    let e = open_scene(SkyModel::cie_overcast(), 0.0).illuminance(DVec3::ZERO, DVec3::Z);
    let exact = 7.0 * PI / 9.0 * 1000.0;
    assert!(
        (e.sky_lux - exact).abs() < 1e-7 * exact,
        "{} vs {exact}",
        e.sky_lux
    );
    assert!((e.daylight_factor - 100.0).abs() < 1e-5);
}

/// docs/formulas.md §1.2, table of E(β)/E_h (sky only, no ground light).
#[test]
fn tilted_planes_match_the_sheet_table() {
    let betas = [
        0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 150.0, 180.0,
    ];
    let overcast = [
        1.0, 0.97431, 0.90320, 0.79747, 0.66943, 0.53171, 0.39618, 0.27289, 0.16943, 0.09036,
        0.03718, 0.0,
    ];
    let uniform = [
        1.0, 0.98296, 0.93301, 0.85355, 0.75, 0.62941, 0.5, 0.37059, 0.25, 0.14645, 0.06699, 0.0,
    ];
    for (model, table) in [
        (SkyModel::cie_overcast(), overcast),
        (SkyModel::uniform(), uniform),
    ] {
        let scene = open_scene(model.clone(), 0.0);
        let eh = scene.sky().horizontal_illuminance_lux();
        for (beta, want) in betas.iter().zip(table) {
            let e = scene.illuminance(DVec3::ZERO, tilted_normal(*beta));
            let got = e.sky_lux / eh;
            assert!(
                (got - want).abs() < 1e-5,
                "{model:?} β={beta}: {got} vs {want}"
            );
            assert!(e.ground_lux == 0.0);
        }
    }
}

/// Ground light on a plane tilted β: ρ_g E_gh (1 − cos β)/2 (docs/formulas.md §11, [PVLIB-GD]).
#[test]
fn ground_light_on_tilted_planes() {
    let rho = 0.3;
    for model in [SkyModel::uniform(), SkyModel::cie_overcast()] {
        let scene = open_scene(model, rho);
        let eh = scene.sky().horizontal_illuminance_lux();
        for beta in [0.0, 30.0, 90.0, 135.0, 180.0] {
            let e = scene.illuminance(DVec3::ZERO, tilted_normal(beta));
            let want = rho * eh * (1.0 - beta.to_radians().cos()) / 2.0;
            assert!(
                (e.ground_lux - want).abs() < 1e-9 * eh,
                "β={beta}: {} vs {want}",
                e.ground_lux
            );
        }
    }
}

/// A horizontal point next to an infinite wall (a horizon of angle θ on one
/// side): uniform sky → E = πL (1 + cos θ)/2... for a vertical wall at distance
/// d and height h (θ = atan(h/d)), the sky lost is the configuration factor of
/// an infinite strip: (1 − cos θ)/2 of the hemisphere — here with θ the
/// elevation of the wall top, lost fraction = (1 − cos(90° − θ))/2 = (1 − sin θ)/2.
#[test]
fn infinite_wall_blocks_its_configuration_factor() {
    let mut b = common::lit(sky(SkyModel::uniform()));
    let wall = b.material(Material::opaque("wall", 0.0));
    let (d, h, w) = (2.0, 3.0, 1e5);
    let q = [
        DVec3::new(-w, d, 0.0),
        DVec3::new(w, d, 0.0),
        DVec3::new(w, d, h),
        DVec3::new(-w, d, h),
    ];
    b.triangle([q[0], q[1], q[2]], wall);
    b.triangle([q[0], q[2], q[3]], wall);
    let scene = b.build().unwrap();
    let e = scene.illuminance(DVec3::ZERO, DVec3::Z);
    // Unblocked: sky beyond the wall top plus the open half: the wall subtends
    // elevations 0..θ on the north half; the blocked share of πL is (1 − cos(θ'))/2
    // with θ' the wall's angular height seen from the zenith side: 1/2 (1 − d/√(d²+h²)).
    let blocked = 0.5 * (1.0 - d / (d * d + h * h).sqrt());
    let want = PI * 1000.0 * (1.0 - blocked);
    assert!(
        (e.sky_lux - want).abs() < 2e-4 * want,
        "{} vs {want}",
        e.sky_lux
    );
}
