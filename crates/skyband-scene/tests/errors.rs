//! Bad input: every error names the file, the line and the key.

mod common;

use common::*;
use skyband_scene::SceneFileError;

const WALL: &str = "[materials.wall]\nreflectance = 0.5\n";

// ----- the scene file itself ---------------------------------------------------

#[test]
fn missing_scene_file() {
    let files = Files::new(&[]);
    let path = files.path("nowhere.toml");
    let e = skyband_scene::load_scene(&path).unwrap_err();
    assert!(matches!(e, SceneFileError::Read { .. }), "{e:?}");
    assert_mentions(&e.to_string(), &["nowhere.toml", "cannot read scene file"]);
    assert_eq!(e.line(), None);
}

#[test]
fn empty_scene_file() {
    for text in ["", "\n\n", "# only a comment\n"] {
        let (e, msg) = load_err(text, &[]);
        assert!(matches!(e, SceneFileError::Empty { .. }), "{e:?}");
        assert_mentions(&msg, &["room.toml", "empty scene file"]);
    }
}

#[test]
fn missing_sky_table() {
    let text = format!("{WALL}[ground]\nreflectance = 0.2\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(&e, &msg, 1, "sky");
    assert_mentions(&msg, &["missing [sky]"]);
}

#[test]
fn malformed_toml() {
    let text = format!("{SKY}[materials.wall]\nreflectance = 0.5\ncolour = 'red\n");
    let (e, msg) = load_err(&text, &[]);
    assert!(matches!(e, SceneFileError::Syntax { .. }), "{e:?}");
    let line = line_of(&text, "colour");
    assert_eq!(e.line(), Some(line));
    assert_mentions(&msg, &[&format!("room.toml:{line}:"), "malformed TOML"]);

    let text = "[sky]\nmodel = \"uniform\"\n[sky]\nmodel = \"uniform\"\n";
    let (e, msg) = load_err(text, &[]);
    assert_eq!(e.line(), Some(3), "{msg}");
    assert_mentions(&msg, &["room.toml:3:", "duplicate key"]);
}

#[test]
fn unknown_keys_in_every_table() {
    let base = format!(
        "{SKY}[sun]\naltitude = 30\nazimuth = 180\n{WALL}[[mesh]]\nfile = \"a.obj\"\nmaterial = \"wall\"\n\
         [[mesh]]\nfile = \"a.obj\"\nmaterial = \"wall\"\n[camera]\nposition = [0, 0, 1]\nlook_at = [0, 1, 1]\n"
    );
    let obj = unit_square_obj(None);
    let cases: Vec<(String, &str, &str)> = vec![
        // (scene text, marker of the bad line, key path)
        (format!("{base}[grids]\nspacing = 1\n"), "[grids]", "grids"),
        (base.replace("zenith_luminance", "zenith_lum"), "zenith_lum", "sky.zenith_lum"),
        (base.replace("azimuth = 180", "azimuth = 180\nelevation = 3"), "elevation", "sun.elevation"),
        (base.replace("reflectance = 0.5", "reflectance = 0.5\ncolour = 1"), "colour", "materials.wall.colour"),
        (
            // the second [[mesh]] only
            {
                let at = base.rfind("material = \"wall\"").unwrap();
                format!("{}material = \"wall\"\nrotate = 90{}", &base[..at], &base[at + 17..])
            },
            "rotate =",
            "mesh[1].rotate",
        ),
        (base.replace("look_at", "fov_h = 3\nlook_at"), "fov_h", "camera.fov_h"),
        (format!("{base}[settings]\nthreads = 4\n"), "threads", "settings.threads"),
        (format!("{base}[ground]\nalbedo = 0.2\n"), "albedo", "ground.albedo"),
        (
            "[sky]\nmodel = \"blend\"\nweight = 0.5\nzenith_luminance = 1\n[sky.first]\nmodel = \"uniform\"\n\
             [sky.second]\nmodel = \"uniform\"\nzenith_luminance = 4\n"
                .to_owned(),
            "zenith_luminance = 4",
            "sky.second.zenith_luminance",
        ),
        (
            format!("{base}[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\nmaterial = \"wall\"\nnormal = [0,0,1]\n"),
            "normal =",
            "polygon[0].normal",
        ),
    ];
    for (text, marker, key) in cases {
        let (e, msg) = load_err(&text, &[("a.obj", &obj)]);
        assert!(matches!(e, SceneFileError::Invalid { .. }), "{e:?}");
        assert_located(&e, &msg, line_of(&text, marker), key);
        assert_mentions(&msg, &["unknown key"]);
    }
}

#[test]
fn wrong_types() {
    let cases: Vec<(String, &str, &str, &str)> = vec![
        (format!("{SKY}[materials.wall]\nreflectance = \"high\"\n"), "\"high\"", "materials.wall.reflectance", "number"),
        (format!("{SKY}{WALL}[[mesh]]\nfile = 5\n"), "file = 5", "mesh[0].file", "string"),
        (
            format!("{SKY}{WALL}[[mesh]]\nfile = \"a.obj\"\ntranslate = [1, 2]\n"),
            "translate",
            "mesh[0].translate",
            "length",
        ),
        ("[sky]\nmodel = 3\n".to_owned(), "model", "sky.model", "string"),
        (format!("{SKY}[settings]\ninterreflection = \"yes\"\n"), "interreflection", "settings.interreflection", "bool"),
        (format!("{SKY}[camera]\nposition = [0, 0, 1]\nlook_at = [0, 1, 1]\nwidth = 1.5\n"), "width", "camera.width", "i64"),
        (format!("mesh = 5\n{SKY}"), "mesh = 5", "mesh", "sequence"),
        (
            format!("{SKY}{WALL}[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,\"y\",0]]\nmaterial = \"wall\"\n"),
            "vertices",
            "polygon[0].vertices[2][1]",
            "f64",
        ),
    ];
    for (text, marker, key, what) in cases {
        let (e, msg) = load_err(&text, &[]);
        assert_located(&e, &msg, line_of(&text, marker), key);
        assert_mentions(&msg, &["invalid", what]);
    }
}

#[test]
fn missing_required_keys() {
    let text = "[sky]\nzenith_luminance = 100\n";
    let (e, msg) = load_err(text, &[]);
    assert_located(&e, &msg, 1, "sky");
    assert_mentions(&msg, &["missing key `model`"]);

    let text = format!("{SKY}{WALL}[[mesh]]\nfile = \"a.obj\"\n[[mesh]]\nmaterial = \"wall\"\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(&e, &msg, line_of(&text, "[[mesh]]\nmaterial"), "mesh[1]");
    assert_mentions(&msg, &["missing key `file`"]);
}

// ----- sky and sun ---------------------------------------------------------------

#[test]
fn unknown_sky_model() {
    let text = "# a room\n[sky]\nmodel = \"cie-foggy\"\n";
    let (e, msg) = load_err(text, &[]);
    assert_eq!(
        msg,
        "room.toml:3: sky.model: unknown sky model \"cie-foggy\" \
         (expected one of: uniform, cie-overcast, cie-clear, cie-general, blend, perez)"
            .replace("room.toml", &e.file().display().to_string())
    );
    assert_located(&e, &msg, 3, "sky.model");
}

#[test]
fn unknown_ground_model() {
    let text = format!("{SKY}[ground]\nreflectance = 0.2\nmodel = \"flat\"\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(&e, &msg, 6, "ground.model");
    assert_mentions(&msg, &["unknown ground model \"flat\"", "lit, uniform"]);
}

#[test]
fn both_zenith_luminance_and_horizontal_illuminance() {
    let text =
        "[sky]\nmodel = \"uniform\"\nzenith_luminance = 1000\nhorizontal_illuminance = 20000\n";
    let (e, msg) = load_err(text, &[]);
    assert_located(&e, &msg, 4, "sky.horizontal_illuminance");
    assert_mentions(&msg, &["not both"]);
}

#[test]
fn sky_without_a_level_and_without_sun() {
    let text = "\n[sky]\nmodel = \"cie-overcast\"\n";
    let (e, msg) = load_err(text, &[]);
    assert_located(&e, &msg, 2, "sky");
    assert_mentions(
        &msg,
        &["zenith_luminance", "horizontal_illuminance", "[sun]"],
    );
}

#[test]
fn cie_clear_without_sun() {
    let text = "[sky]\nmodel = \"cie-clear\"\nzenith_luminance = 5000\n";
    let (e, msg) = load_err(text, &[]);
    assert_located(&e, &msg, 2, "sky.model");
    assert_mentions(&msg, &["cie-clear", "[sun]"]);

    // Also inside a blend.
    let text = "[sky]\nmodel = \"blend\"\nweight = 0.5\nzenith_luminance = 5000\n\
                [sky.first]\nmodel = \"uniform\"\n[sky.second]\nmodel = \"cie-clear\"\n";
    let (e, msg) = load_err(text, &[]);
    assert_located(&e, &msg, 8, "sky.second.model");
}

#[test]
fn invalid_sky_type() {
    let sun = "[sun]\naltitude = 30\nazimuth = 180\n";
    for bad in ["0", "17", "-3"] {
        let text = format!("[sky]\nmodel = \"cie-general\"\ntype = {bad}\n{sun}");
        let (e, msg) = load_err(&text, &[]);
        assert_located(&e, &msg, 3, "sky.type");
        assert_mentions(&msg, &["invalid sky type", bad, "1..=16"]);
    }
    let text = format!("[sky]\nmodel = \"cie-general\"\n{sun}");
    let (e, msg) = load_err(&text, &[]);
    assert_located(&e, &msg, 1, "sky.type");
    assert_mentions(&msg, &["missing"]);

    let text = format!("[sky]\nmodel = \"cie-overcast\"\ntype = 12\n{sun}");
    let (e, msg) = load_err(&text, &[]);
    assert_located(&e, &msg, 3, "sky.type");
    assert_mentions(&msg, &["only to model = \"cie-general\""]);
}

#[test]
fn blend_needs_its_parts() {
    let text = "[sky]\nmodel = \"blend\"\nzenith_luminance = 1\n[sky.first]\nmodel = \"uniform\"\n\
                [sky.second]\nmodel = \"uniform\"\n";
    let (e, msg) = load_err(text, &[]);
    assert_located(&e, &msg, 1, "sky.weight");
    let text = "[sky]\nmodel = \"blend\"\nweight = 1.5\nzenith_luminance = 1\n[sky.first]\nmodel = \"uniform\"\n\
                [sky.second]\nmodel = \"uniform\"\n";
    let (e, msg) = load_err(text, &[]);
    assert_located(&e, &msg, 3, "sky.weight");
    let text =
        "[sky]\nmodel = \"uniform\"\nzenith_luminance = 1\n[sky.first]\nmodel = \"uniform\"\n";
    let (e, msg) = load_err(text, &[]);
    assert_located(&e, &msg, 4, "sky.first");
}

#[test]
fn sky_and_sun_numbers_out_of_range() {
    let cases = [
        ("[sky]\nmodel = \"uniform\"\nzenith_luminance = -5\n", 3, "sky.zenith_luminance"),
        ("[sky]\nmodel = \"uniform\"\nhorizontal_illuminance = nan\n", 3, "sky.horizontal_illuminance"),
        ("[sky]\nmodel = \"uniform\"\nzenith_luminance = 1\n[sun]\naltitude = 95\nazimuth = 0\n", 5, "sun.altitude"),
        ("[sky]\nmodel = \"uniform\"\nzenith_luminance = 1\n[sun]\naltitude = 5\nazimuth = inf\n", 6, "sun.azimuth"),
        (
            "[sky]\nmodel = \"uniform\"\nzenith_luminance = 1\n[sun]\naltitude = 5\nazimuth = 0\ndirect_normal_illuminance = -1\n",
            7,
            "sun.direct_normal_illuminance",
        ),
    ];
    for (text, line, key) in cases {
        let (e, msg) = load_err(text, &[]);
        assert_located(&e, &msg, line, key);
    }
}

// ----- materials -----------------------------------------------------------------

#[test]
fn reflectance_outside_0_1() {
    for (value, bad) in [
        ("1.5", "1.5"),
        ("-0.1", "-0.1"),
        ("[0.5, 1.2, 0.5]", "1.2"),
        ("nan", "NaN"),
    ] {
        let text = format!("{SKY}\n[materials.wall]\nreflectance = {value}\n");
        let (e, msg) = load_err(&text, &[]);
        assert_located(
            &e,
            &msg,
            line_of(&text, "reflectance ="),
            "materials.wall.reflectance",
        );
        assert_mentions(&msg, &[bad, "outside [0, 1]"]);
    }
    let text = format!("{SKY}[materials.wall]\nreflectance = [0.5, 0.5]\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(
        &e,
        &msg,
        line_of(&text, "reflectance ="),
        "materials.wall.reflectance",
    );
    let text = format!("{SKY}[ground]\nreflectance = 2\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(
        &e,
        &msg,
        line_of(&text, "reflectance ="),
        "ground.reflectance",
    );
}

#[test]
fn glass_without_transmittance() {
    let text = format!("{SKY}[materials.pane]\nkind = \"glass\"\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(
        &e,
        &msg,
        line_of(&text, "[materials.pane]"),
        "materials.pane.transmittance",
    );
    assert_mentions(&msg, &["glass", "transmittance"]);

    let text = format!("{SKY}[materials.pane]\nkind = \"glass\"\ntransmittance = 0\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(
        &e,
        &msg,
        line_of(&text, "transmittance"),
        "materials.pane.transmittance",
    );
}

#[test]
fn other_material_mistakes() {
    let cases = [
        (
            format!("{SKY}[materials.wall]\nkind = \"metal\"\nreflectance = 0.5\n"),
            "kind",
            "materials.wall.kind",
            "unknown material kind",
        ),
        (
            format!("{SKY}[materials.wall]\ntransmittance = 0.5\nreflectance = 0.5\n"),
            "transmittance",
            "materials.wall.transmittance",
            "only glass",
        ),
        (
            format!("{SKY}[materials.wall]\nkind = \"opaque\"\n"),
            "[materials.wall]",
            "materials.wall.reflectance",
            "missing",
        ),
        (
            format!("{SKY}[materials.hole]\nkind = \"opening\"\nreflectance = 0.5\n"),
            "reflectance",
            "materials.hole.reflectance",
            "hole",
        ),
        (
            format!("{SKY}[materials.\"my wall\"]\nreflectance = 7\n"),
            "reflectance",
            "materials.\"my wall\".reflectance",
            "outside",
        ),
    ];
    for (text, marker, key, what) in cases {
        let (e, msg) = load_err(&text, &[]);
        assert_located(&e, &msg, line_of(&text, marker), key);
        assert_mentions(&msg, &[what]);
    }
}

#[test]
fn unknown_material_from_material_key() {
    let obj = unit_square_obj(None);
    let cases = [
        (format!("{SKY}{WALL}[[mesh]]\nfile = \"a.obj\"\nmaterial = \"wal\"\n"), "mesh[0].material"),
        (
            format!("{SKY}{WALL}[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\nmaterial = \"wal\"\n"),
            "polygon[0].material",
        ),
        (format!("{SKY}{WALL}[[box]]\nmin = [0,0,0]\nmax = [1,1,1]\nmaterial = \"wal\"\n"), "box[0].material"),
    ];
    for (text, key) in cases {
        let (e, msg) = load_err(&text, &[("a.obj", &obj)]);
        assert_located(&e, &msg, line_of(&text, "material = \"wal\""), key);
        assert_mentions(&msg, &["unknown material \"wal\"", "defined: wall"]);
    }
}

// ----- OBJ files ------------------------------------------------------------------

#[test]
fn missing_obj_file() {
    let text = format!("{SKY}{WALL}[[mesh]]\nfile = \"room.obj\"\nmaterial = \"wall\"\n[[mesh]]\nfile = \"sub/gone.obj\"\n");
    let files = Files::new(&[("room.toml", &text), ("room.obj", &unit_square_obj(None))]);
    let e = files.load().unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, SceneFileError::ObjRead { .. }), "{e:?}");
    assert_located(
        &e,
        &msg,
        line_of(&text, "file = \"sub/gone.obj\""),
        "mesh[1].file",
    );
    let resolved = files.path("sub/gone.obj");
    assert_eq!(e.obj_file(), Some(resolved.as_path()));
    assert_mentions(
        &msg,
        &[&resolved.display().to_string(), "cannot read OBJ file"],
    );
}

#[test]
fn unknown_material_from_usemtl() {
    let text = format!("{SKY}{WALL}[[mesh]]\nfile = \"room.obj\"\nmaterial = \"wall\"\n");
    // Without an mtllib, and with one that does not define the name (an
    // MTL that defines it gives the material its Kd: see tests/imports.rs).
    for mtllib in ["mtllib room.mtl\n", ""] {
        let obj = format!("{mtllib}v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl wall\nf 1 2 3\nusemtl glas\nf 1 3 2\n");
        let files = Files::new(&[
            ("room.toml", &text),
            ("room.obj", &obj),
            ("room.mtl", "newmtl glass\nKd 1 1 1\n"),
        ]);
        let e = files.load().unwrap_err();
        let msg = e.to_string();
        let usemtl_line = line_of(&obj, "usemtl glas");
        assert_eq!(e.obj_line(), Some(usemtl_line), "{msg}");
        assert_located(&e, &msg, line_of(&text, "file ="), "mesh[0].file");
        assert_mentions(
            &msg,
            &[
                &format!("room.obj:{usemtl_line}:"),
                "unknown material \"glas\"",
                "usemtl",
            ],
        );
    }
}

#[test]
fn unused_usemtl_is_not_an_error() {
    let text = format!("{SKY}{WALL}[[mesh]]\nfile = \"room.obj\"\n");
    let obj = "usemtl nothing_uses_me\nusemtl wall\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let loaded = load_ok(&text, &[("room.obj", obj)]);
    assert_eq!(loaded.scene.triangles().len(), 1);
}

#[test]
fn faces_without_usemtl_need_a_default_material() {
    let text = format!("{SKY}{WALL}[[mesh]]\nfile = \"room.obj\"\n");
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl wall\nf 1 2 3\ng other\n";
    load_ok(&text, &[("room.obj", obj)]);
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl wall\nf 1 2 3\n";
    let (e, msg) = load_err(&text, &[("room.obj", obj)]);
    assert_eq!(e.obj_line(), Some(4), "{msg}");
    assert_located(&e, &msg, line_of(&text, "[[mesh]]"), "mesh[0].material");
    assert_mentions(&msg, &["room.obj:4:", "no usemtl"]);
}

#[test]
fn non_finite_coordinates_in_obj() {
    let text = format!("{SKY}{WALL}[[mesh]]\nfile = \"bad.obj\"\nmaterial = \"wall\"\n");
    for (vertex, what) in [
        ("v 1 nan 0", "NaN"),
        ("v 1 0 inf", "inf"),
        ("v 1e400 0 0", "inf"),
    ] {
        let obj = format!("# header\nv 0 0 0\nv 1 0 0\n{vertex}\nf 1 2 3\n");
        let (e, msg) = load_err(&text, &[("bad.obj", &obj)]);
        assert!(matches!(e, SceneFileError::Obj { .. }), "{e:?}");
        assert_eq!(e.obj_line(), Some(4), "{msg}");
        assert_located(&e, &msg, line_of(&text, "file ="), "mesh[0].file");
        assert_mentions(&msg, &["bad.obj:4:", "non-finite", what]);
    }
}

#[test]
fn malformed_obj_lines() {
    let text = format!("{SKY}{WALL}[[mesh]]\nfile = \"bad.obj\"\nmaterial = \"wall\"\n");
    for (obj, line, what) in [
        ("v 0 0 0\nv 1 0\n", 2, "2 numbers"),
        ("v 0 0 0\nv 1 x 0\n", 2, "not a number"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, "out of range"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", 4, "out of range"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", 4, "out of range"),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 three\n",
            4,
            "vertex index",
        ),
    ] {
        let (e, msg) = load_err(&text, &[("bad.obj", obj)]);
        assert_eq!(e.obj_line(), Some(line), "{msg}");
        assert_mentions(
            &msg,
            &[
                &format!("bad.obj:{line}:"),
                what,
                "mesh[0].file",
                "room.toml:",
            ],
        );
    }
}

// ----- inline geometry ------------------------------------------------------------

#[test]
fn non_finite_inline_coordinates() {
    let text = format!("{SKY}{WALL}[[polygon]]\nvertices = [\n  [0, 0, 0],\n  [1, 0, 0],\n  [0, nan, 0],\n]\nmaterial = \"wall\"\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(
        &e,
        &msg,
        line_of(&text, "[0, nan, 0]"),
        "polygon[0].vertices[2]",
    );
    assert_mentions(&msg, &["non-finite"]);

    let text =
        format!("{SKY}{WALL}[[box]]\nmin = [0, -inf, 0]\nmax = [1, 1, 1]\nmaterial = \"wall\"\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(&e, &msg, line_of(&text, "min ="), "box[0].min");

    let text = format!(
        "{SKY}{WALL}[[mesh]]\nfile = \"a.obj\"\nmaterial = \"wall\"\ntranslate = [0, 0, nan]\n"
    );
    let (e, msg) = load_err(&text, &[("a.obj", &unit_square_obj(None))]);
    assert_located(&e, &msg, line_of(&text, "translate"), "mesh[0].translate");
}

#[test]
fn bad_inline_shapes() {
    let cases = [
        (
            "vertices = [[0,0,0],[1,0,0]]",
            "polygon[0].vertices",
            "at least 3",
        ),
        (
            "vertices = [[0,0,0],[1,0,0],[1,1,0],[0,1,0.5]]",
            "polygon[0].vertices[3]",
            "not planar",
        ),
        (
            "vertices = [[0,0,0],[2,0,0],[1,0.5,0],[2,2,0],[0,2,0]]",
            "polygon[0].vertices[2]",
            "not convex",
        ),
    ];
    for (vertices, key, what) in cases {
        let text = format!("{SKY}{WALL}[[polygon]]\n{vertices}\nmaterial = \"wall\"\n");
        let (e, msg) = load_err(&text, &[]);
        assert_located(&e, &msg, line_of(&text, "vertices"), key);
        assert_mentions(&msg, &[what]);
    }
    let text =
        format!("{SKY}{WALL}[[box]]\nmin = [0, 0, 0]\nmax = [1, 0, 1]\nmaterial = \"wall\"\n");
    let (e, msg) = load_err(&text, &[]);
    assert_located(&e, &msg, line_of(&text, "max ="), "box[0].max");
    assert_mentions(&msg, &["must exceed min"]);
}

#[test]
fn bad_mesh_transforms() {
    let obj = unit_square_obj(None);
    for (line, key) in [
        ("scale = 0", "mesh[0].scale"),
        ("scale = -2", "mesh[0].scale"),
        ("rotate_z = inf", "mesh[0].rotate_z"),
    ] {
        let text = format!("{SKY}{WALL}[[mesh]]\nfile = \"a.obj\"\nmaterial = \"wall\"\n{line}\n");
        let (e, msg) = load_err(&text, &[("a.obj", &obj)]);
        assert_located(&e, &msg, line_of(&text, line), key);
    }
}

// ----- settings and camera -----------------------------------------------------------

#[test]
fn bad_settings_and_camera() {
    let cam = "[camera]\nposition = [0, 0, 1]\nlook_at = [0, 5, 1]\n";
    let cases = [
        (
            format!("{SKY}[settings]\nbands = 0\n"),
            "bands",
            "settings.bands",
        ),
        (
            format!("{SKY}[settings]\nrefinement_depth = -1\n"),
            "refinement_depth",
            "settings.refinement_depth",
        ),
        (format!("{SKY}{cam}fov = 180\n"), "fov", "camera.fov"),
        (
            format!("{SKY}{cam}projection = \"fisheye\"\nfov = 400\n"),
            "fov",
            "camera.fov",
        ),
        (
            format!("{SKY}{cam}projection = \"orthographic\"\n"),
            "projection",
            "camera.projection",
        ),
        (format!("{SKY}{cam}width = 0\n"), "width", "camera.width"),
        (format!("{SKY}{cam}up = [0, 2, 0]\n"), "up =", "camera.up"),
        (
            format!("{SKY}[camera]\nposition = [0, 0, 1]\nlook_at = [0, 0, 1]\n"),
            "look_at",
            "camera.look_at",
        ),
        (
            format!("{SKY}[camera]\nposition = [0, 0, 9]\nlook_at = [0, 0, 1]\n"),
            "[camera]",
            "camera.up",
        ),
    ];
    for (text, marker, key) in cases {
        let (e, msg) = load_err(&text, &[]);
        assert_located(&e, &msg, line_of(&text, marker), key);
    }
}

// ----- engine errors are wrapped with the table's line ----------------------------------

#[test]
fn engine_sky_errors_name_the_sky_table() {
    // A sun-dependent sky with the sun below the horizon: the engine refuses it.
    let text = "# clear night\n[sky]\nmodel = \"cie-clear\"\nzenith_luminance = 10\n[sun]\naltitude = -5\nazimuth = 90\n";
    let (e, msg) = load_err(text, &[]);
    assert!(matches!(e, SceneFileError::Sky { .. }), "{e:?}");
    assert_located(&e, &msg, 2, "sky");
    assert_mentions(&msg, &["horizon"]);
}

#[test]
fn sun_below_the_horizon_with_direct_light_is_a_warning() {
    let text = "[sky]\nmodel = \"cie-overcast\"\nzenith_luminance = 100\n\
                [sun]\naltitude = -5\nazimuth = 4\ndirect_normal_illuminance = 1000\n";
    let loaded = load_ok(text, &[]);
    assert_eq!(loaded.warnings.len(), 1);
    assert_mentions(
        &loaded.warnings[0],
        &["room.toml:5", "sun.altitude", "below the horizon"],
    );
}
