"""Errors are Python exceptions by kind; scene errors carry file, line and key."""

from __future__ import annotations

import errno
import pickle

import numpy as np
import pytest

import skyband
from skyband.sky import Blend, CIEClear, CIEGeneral, CIEOvercast, Uniform

from conftest import EXAMPLE_ROOM

SKY = {"model": "cie-overcast", "zenith_luminance": 8000.0}


def test_hierarchy():
    for cls in [skyband.SceneError, skyband.SkyError, skyband.InputError]:
        assert issubclass(cls, skyband.SkybandError) and issubclass(cls, ValueError)
    assert issubclass(skyband.SceneReadError, OSError)
    assert issubclass(skyband.SceneNotFoundError, FileNotFoundError)
    assert issubclass(skyband.SceneNotFoundError, skyband.SceneError)


def test_missing_scene_file(tmp_path):
    path = tmp_path / "gone.toml"
    with pytest.raises(FileNotFoundError) as info:
        skyband.load_scene(path)
    e = info.value
    assert isinstance(e, skyband.SceneNotFoundError)
    assert e.errno == errno.ENOENT and e.filename == str(path) and e.file == str(path)
    assert e.line is None and e.key is None
    assert str(e).startswith(f"{path}: cannot read scene file")


def test_unreadable_scene_file(tmp_path):
    with pytest.raises(skyband.SceneReadError) as info:
        skyband.load_scene(tmp_path)  # a folder
    assert isinstance(info.value, OSError)
    assert not isinstance(info.value, FileNotFoundError)


def test_empty_scene_file(tmp_path):
    path = tmp_path / "empty.toml"
    path.write_text("# nothing\n", encoding="utf-8")
    with pytest.raises(skyband.SceneError, match="empty scene file") as info:
        skyband.load_scene(path)
    assert info.value.file == str(path) and info.value.line is None


def test_unknown_key_in_a_file_names_file_line_and_key(tmp_path):
    path = tmp_path / "room.toml"
    path.write_text('[sky]\nmodel = "cie-overcast"\n\n[ground]\nreflectanse = 0.2\n', encoding="utf-8")
    with pytest.raises(skyband.SceneError) as info:
        skyband.load_scene(path)
    e = info.value
    assert (e.file, e.line, e.key) == (str(path), 5, "ground.reflectanse")
    assert str(e).startswith(f"{path}:5: ground.reflectanse: ")
    assert e.message == str(e)


def test_dict_errors_are_the_file_errors_without_lines(tmp_path):
    cases = [
        ({"sky": {"model": "cie-foggy"}}, "sky.model"),
        ({"sky": {**SKY, "zenith_lumnance": 1.0}}, "sky.zenith_lumnance"),
        ({"sky": SKY, "ground": {"reflectance": 1.5}}, "ground.reflectance"),
        ({"sky": SKY, "materials": {"my wall": {"reflectance": 2.0}}}, 'materials."my wall".reflectance'),
        ({"sky": SKY, "box": [{"min": [0, 0, 0], "max": [1, 1, 1], "material": "nope"}]}, "box[0].material"),
        ({"sky": {"model": "cie-general", "type": 12}}, "sky.model"),
        ({"ground": {"reflectance": 0.2}}, "sky"),
    ]
    for d, key in cases:
        with pytest.raises(skyband.SceneError) as from_dict:
            skyband.Scene.from_dict(d)
        e = from_dict.value
        assert (e.file, e.line) == ("<dict>", None)
        assert e.key == key, str(e)
        # The same scene as a file: the same key and message, plus a line.
        path = tmp_path / "scene.toml"
        path.write_text(skyband.scene_to_toml(d), encoding="utf-8")
        with pytest.raises(skyband.SceneError) as from_file:
            skyband.load_scene(path)
        f = from_file.value
        assert f.key == key and isinstance(f.line, int)
        assert str(f) == str(e).replace("<dict>", f"{path}:{f.line}", 1)


def test_dict_values_that_toml_cannot_hold():
    with pytest.raises(skyband.SceneError) as info:
        skyband.Scene.from_dict({"sky": {"model": object()}})
    assert info.value.key == "sky.model" and "cannot be written" in str(info.value)
    with pytest.raises(skyband.SceneError) as info:
        skyband.Scene.from_dict({"sky": SKY, "box": [{"min": [0, None, 0]}]})
    assert info.value.key == "box[0].min[1]"
    with pytest.raises(skyband.SceneError) as info:
        skyband.Scene.from_dict({"sky": SKY, "materials": {1: {}}})
    assert info.value.key == "materials"
    with pytest.raises(skyband.SceneError) as info:
        skyband.Scene.from_dict({"sky": {**SKY, "zenith_luminance": 10**30}})
    assert info.value.key == "sky.zenith_luminance"
    with pytest.raises(TypeError):
        skyband.Scene.from_dict([("sky", SKY)])
    # nan is valid TOML, and refused like in files.
    with pytest.raises(skyband.SceneError, match="not a finite number") as info:
        skyband.Scene.from_dict({"sky": {**SKY, "zenith_luminance": float("nan")}})
    assert info.value.key == "sky.zenith_luminance"


def test_missing_obj_file(tmp_path):
    d = {"sky": SKY, "materials": {"m": {"reflectance": 0.5}}, "mesh": [{"file": "gone.obj", "material": "m"}]}
    with pytest.raises(skyband.SceneNotFoundError) as info:
        skyband.Scene.from_dict(d, base_dir=tmp_path)
    e = info.value
    assert e.key == "mesh[0].file" and e.file == "<dict>" and e.line is None
    assert e.obj_file == str(tmp_path / "gone.obj") and e.filename == e.obj_file


def test_bad_obj_file_names_its_line(tmp_path):
    (tmp_path / "bad.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 nan\nf 1 2 3\n", encoding="utf-8")
    d = {"sky": SKY, "materials": {"m": {"reflectance": 0.5}}, "mesh": [{"file": "bad.obj", "material": "m"}]}
    with pytest.raises(skyband.SceneError) as info:
        skyband.Scene.from_dict(d, base_dir=tmp_path)
    e = info.value
    assert e.obj_line == 3 and e.key == "mesh[0].file" and e.line is None
    assert "(mesh[0].file at <dict>)" in str(e)


def test_exceptions_pickle_with_their_attributes(tmp_path):
    with pytest.raises(skyband.SceneError) as info:
        skyband.Scene.from_dict({"sky": {"model": "cie-foggy"}})
    e = pickle.loads(pickle.dumps(info.value))
    assert type(e) is skyband.SceneError and e.key == "sky.model" and str(e) == str(info.value)


def test_bad_arrays():
    scene = skyband.load_scene(EXAMPLE_ROOM)
    ok = np.array([[1.0, 1.0, 1.0]])
    bad = [
        (np.zeros((2, 2)), ok, "points must have shape"),
        (np.zeros(3), [0, 0, 1], "points must have shape"),
        (np.zeros((2, 3, 3)), [0, 0, 1], "points must have shape"),
        (np.zeros((2, 3)), np.ones((3, 3)), "normals must have shape"),
        ([[0.0, np.nan, 0.0]], [0, 0, 1], r"points\[0\] = \[0.0, NaN, 0.0\] is not finite"),
        ([[0.0, 0.0, 0.0], [1, 1, 1]], [[0, 0, 1], [0, 0, 0]], r"normals\[1\] is the zero vector"),
        (ok, [[0, np.inf, 1]], "not finite"),
    ]
    for points, normals, match in bad:
        with pytest.raises(skyband.InputError, match=match):
            scene.illuminance(points, normals)
    with pytest.raises(skyband.InputError, match="threads"):
        scene.illuminance(ok, [0, 0, 1], threads=0)
    with pytest.raises(ValueError):  # numpy cannot make floats of these
        scene.illuminance([["a", "b", "c"]], [0, 0, 1])


def test_sky_errors():
    cases = [
        (lambda: CIEGeneral(type=0, sun=(30, 0)), "unknown CIE general sky type 0"),
        (lambda: CIEGeneral(type=300, sun=(30, 0)), "unknown CIE general sky type 300"),
        (lambda: CIEGeneral(type=12), "needs a sun"),
        (lambda: CIEOvercast(zenith_luminance=1.0, horizontal_illuminance=1.0), "at most one"),
        (lambda: Uniform(zenith_luminance=-5.0), "positive and finite"),
        (lambda: CIEOvercast(horizontal_illuminance=float("nan")), "positive and finite"),
        (lambda: CIEClear((-5.0, 0.0), zenith_luminance=1.0), "above the horizon"),
        (lambda: CIEClear((95.0, 0.0)), "not a valid position"),
        (lambda: Blend(Uniform(), CIEOvercast(), 1.5), "outside"),
        (lambda: Blend(Uniform(zenith_luminance=1.0), CIEOvercast(), 0.5), "takes no level"),
        (lambda: Blend(CIEClear((30, 0)), CIEClear((40, 0)), 0.5), "two different suns"),
        (lambda: CIEOvercast(sun=(-10.0, 0.0)), "above the horizon"),
        (lambda: CIEOvercast().luminance([0, 0, 1]), "no absolute level"),
        (lambda: CIEOvercast().horizontal_illuminance(), "no absolute level"),
        (lambda: CIEOvercast().zenith_luminance, "no absolute level"),
        (lambda: CIEOvercast(zenith_luminance=1.0).luminance([0, 0, 0]), "zero vector"),
        (lambda: CIEOvercast(zenith_luminance=1.0).luminance([[0, 0]]), "shape"),
    ]
    for make, match in cases:
        with pytest.raises(skyband.SkybandError, match=match):
            make()
    with pytest.raises(skyband.SkyError):
        CIEGeneral(type=12)
    with pytest.raises(skyband.InputError):
        CIEOvercast(zenith_luminance=1.0).luminance([[0, 0]])
    with pytest.raises(TypeError, match="sun must be"):
        CIEClear("noon")
