//! `skyband glare` end to end: the scene's views or one given on the
//! command line, the CSV columns, the fisheye HDR evalglare reads, the
//! sources file, and bad input refused with nothing written.

use std::fs;
use std::path::Path;
use std::process::Command;

mod common;
use common::{repo, skyband};

/// The example room under a clear sky with the sun at 30° in the south,
/// with two views.
fn scene(dir: &Path, views: bool) -> String {
    let obj = repo().join("examples/room/room.obj");
    let mut text = format!(
        "[sky]\nmodel = \"cie-clear\"\n[sun]\naltitude = 30.0\nazimuth = 180.0\n\
         direct_normal_illuminance = 70000.0\n\
         [materials.floor]\nreflectance = 0.3\n[materials.ceiling]\nreflectance = 0.8\n\
         [materials.wall]\nreflectance = 0.6\n[materials.window]\nkind = \"opening\"\n\
         [[mesh]]\nfile = {:?}\n",
        obj.display().to_string()
    );
    if views {
        text.push_str(
            "[[view]]\nname = \"to window\"\nposition = [2.0, 2.5, 1.2]\ndirection = [0.0, -1.0, 0.0]\n\
             [[view]]\nname = \"away\"\nposition = [2.0, 1.0, 1.2]\ndirection = [0.0, 1.0, 0.0]\n",
        );
    }
    let p = dir.join(if views { "views.toml" } else { "plain.toml" });
    fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn glare_of_the_scenes_views_with_images_and_sources() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path(), true);
    let out = dir.path().join("g.csv");
    let src = dir.path().join("s.csv");
    let o = skyband(&[
        "--quiet",
        "glare",
        &s,
        "--size",
        "96",
        "-o",
        out.to_str().unwrap(),
        "--images",
        dir.path().to_str().unwrap(),
        "--sources",
        src.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = fs::read_to_string(&out).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "view,x,y,z,dx,dy,dz,dgp,class,ev_lux,sources"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2);
    let dgp = |r: usize| rows[r][7].parse::<f64>().unwrap();
    let ev = |r: usize| rows[r][9].parse::<f64>().unwrap();
    // Towards the sunlit window there is more light and more glare.
    assert!(ev(0) > ev(1) && dgp(0) > dgp(1), "{rows:?}");
    assert!((0.0..=1.0).contains(&dgp(0)));
    // Each view's fisheye, named by the view (made file-safe), with the
    // angular view evalglare needs in its header.
    let hdr = fs::read(dir.path().join("to_window.hdr")).unwrap();
    let head = String::from_utf8_lossy(&hdr[..hdr.len().min(600)]).into_owned();
    assert!(
        head.contains("-vta") && head.contains("-vh 180 -vv 180"),
        "{head}"
    );
    assert!(dir.path().join("away.hdr").exists());
    let sources = fs::read_to_string(&src).unwrap();
    let n: usize = rows[0][10].parse().unwrap();
    assert_eq!(
        sources
            .lines()
            .filter(|l| l.starts_with("to window,"))
            .count(),
        n
    );
}

#[test]
fn a_view_from_the_command_line_and_to_standard_output() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path(), false);
    let o = skyband(&[
        "glare",
        &s,
        "--size",
        "64",
        "--position",
        "2,-1,1.2",
        "--direction",
        "0,1,0",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.starts_with("view,x,y,z"), "{text}");
    assert!(text
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("view,2,-1,1.2,0,1,0,"));
}

#[test]
fn bad_glare_requests_are_refused_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let plain = scene(dir.path(), false);
    let views = scene(dir.path(), true);
    let out = dir.path().join("g.csv");
    let o_arg = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["glare", &plain, "-o", o_arg], "no [[view]] tables"),
        (
            vec!["glare", &views, "--view", "desk", "-o", o_arg],
            "no such [[view]]",
        ),
        (
            vec!["glare", &plain, "--position", "1,1,1", "-o", o_arg],
            "go together",
        ),
        (
            vec![
                "glare",
                &plain,
                "--position",
                "1,1",
                "--direction",
                "0,1,0",
                "-o",
                o_arg,
            ],
            "three numbers",
        ),
        (
            vec![
                "glare",
                &plain,
                "--position",
                "1,1,1",
                "--direction",
                "0,0,0",
                "-o",
                o_arg,
            ],
            "non-zero",
        ),
        (vec!["glare", &views, "-o", &views], "CSV file name"),
        (
            vec!["glare", &views, "--images", "/nonexistent/dir", "-o", o_arg],
            "not a folder",
        ),
    ];
    for (args, needle) in cases {
        let o = skyband(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    // A size above the pixel limit is refused before any work.
    let o = Command::new(env!("CARGO_BIN_EXE_skyband"))
        .args(["glare", &views, "--size", "5000", "-o", o_arg])
        .env("SKYBAND_MAX_PIXELS", "1000000")
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("SKYBAND_MAX_PIXELS"));
    // A view whose up is its line of sight: file, line and key.
    let bad = fs::read_to_string(&views).unwrap()
        + "[[view]]\nname = \"up\"\nposition = [1.0, 1.0, 1.0]\ndirection = [0.0, 0.0, 2.0]\n";
    let bad_path = dir.path().join("bad.toml");
    fs::write(&bad_path, &bad).unwrap();
    let o = skyband(&["glare", bad_path.to_str().unwrap(), "-o", o_arg]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.toml:") && err.contains("view[2].up"),
        "{err}"
    );
}

/// A view given on the command line in a Y-up file (north along −Z) takes
/// the file's up as its default `--up`, and sees what the same view sees in
/// the upright file.
#[test]
fn a_command_line_view_in_a_y_up_file_takes_the_files_up() {
    let dir = tempfile::tempdir().unwrap();
    let sky = "[sky]\nmodel = \"cie-clear\"\n[sun]\naltitude = 30.0\nazimuth = 200.0\n\
               direct_normal_illuminance = 70000.0\n";
    let run = |name: &str, extra: &str, position: &str, direction: &str| {
        let p = dir.path().join(name);
        fs::write(&p, format!("{sky}{extra}")).unwrap();
        let out = dir.path().join(format!("{name}.csv"));
        let mut args = vec!["--quiet", "glare", p.to_str().unwrap(), "--size", "64"];
        args.extend(["--position", position, "--direction", direction]);
        args.extend(["-o", out.to_str().unwrap()]);
        let o = skyband(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let csv = fs::read_to_string(&out).unwrap();
        let row: Vec<String> = csv
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(String::from)
            .collect();
        (
            row[7].parse::<f64>().unwrap(),
            row[9].parse::<f64>().unwrap(),
        )
    };
    let upright = run("upright.toml", "", "0,0,1.2", "0,1,0");
    let y_up = run(
        "y_up.toml",
        "[orientation]\nup = [0, 1, 0]\nnorth = [0, 0, -1]\n",
        "0,1.2,0",
        "0,0,-1",
    );
    assert!(upright.1 > 0.0);
    assert_eq!(upright, y_up, "(dgp, ev_lux) upright and Y up");
}
