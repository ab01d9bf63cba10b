//! `skyband points` under a Perez sky, end to end: on open ground the sky
//! gives the diffuse horizontal illuminance of the efficacy model and the
//! sun its direct normal illuminance times sin(altitude), both computed
//! here by hand from the published coefficients.

use std::fs;
use std::process::Command;

const SCENE: &str = "[sky]
model = \"perez\"
direct_normal_irradiance = 600.0
diffuse_horizontal_irradiance = 120.0
day_of_year = 172
[sun]
altitude = 40.0
azimuth = 180.0
[ground]
reflectance = 0.0
";

#[test]
fn open_ground_under_a_perez_sky() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("perez.toml");
    fs::write(&scene, SCENE).unwrap();
    let pts = dir.path().join("p.csv");
    fs::write(&pts, "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n3,-2,0,0,0,1\n").unwrap();
    let out = dir.path().join("out.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_skyband"))
        .args([
            "points",
            scene.to_str().unwrap(),
            "--points",
            pts.to_str().unwrap(),
        ])
        .args(["-o", out.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    // Hand computation (Perez 1990 / 1993): Z = 50°, J = 172, W = 2 cm.
    let z = 50f64.to_radians();
    let m = 1.0 / (z.cos() + 0.15 * (93.885f64 - 50.0).powf(-1.253));
    let g = 2.0 * std::f64::consts::PI * 171.0 / 365.0;
    let e0 = 1.00011
        + 0.034221 * g.cos()
        + 0.00128 * g.sin()
        + 0.000719 * (2.0 * g).cos()
        + 0.000077 * (2.0 * g).sin();
    let kz3 = 1.041 * z.powi(3);
    let eps = (720.0 / 120.0 + kz3) / (1.0 + kz3);
    assert!((2.8..4.5).contains(&eps), "bin 6 expected, ε = {eps}");
    let delta = 120.0 * m / (1367.0 * e0);
    // Bin 6: diffuse 106.42, 3.83, −36.15, −28.83; direct 107.19, −1.25, −1.51, −26.73.
    let k_diffuse = 106.42 + 3.83 * 2.0 - 36.15 * z.cos() - 28.83 * delta.ln();
    let k_direct = 107.19 - 1.25 * 2.0 - 1.51 * (5.73 * z - 5.0).exp() - 26.73 * delta;
    let dv = 120.0 * k_diffuse;
    let sun = 600.0 * k_direct * 40f64.to_radians().sin();

    let text = fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    for line in lines {
        let row: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let (sky_lux, sun_lux) = (row[col("sky_lux")], row[col("sun_lux")]);
        // The band kernel on a sky with a circumsolar peak: 3.0e-6 measured.
        assert!((sky_lux / dv - 1.0).abs() < 1e-5, "sky {sky_lux} vs {dv}");
        assert!((sun_lux / sun - 1.0).abs() < 1e-6, "sun {sun_lux} vs {sun}");
        // The daylight factor is relative to the sky's own E_h = Dv.
        assert!((row[col("daylight_factor")] - 100.0 * sky_lux / dv).abs() < 0.01);
    }
}
