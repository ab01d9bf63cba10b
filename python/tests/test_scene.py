"""Scenes from files and dicts, and the illuminance query."""

from __future__ import annotations

import pickle
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import skyband
from skyband.sky import CIEOvercast

from conftest import EXAMPLE_ROOM, points_5_11, room_5_11, ticks_while

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    tomllib = pytest.importorskip("tomli")


def room_points(n: int = 40, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    points = rng.uniform([0.1, 0.1, 0.1], [3.9, 3.9, 2.9], size=(n, 3))
    normals = rng.normal(size=(n, 3))
    return points, normals


def results_equal(a: dict, b: dict) -> None:
    assert list(a) == list(b) == list(skyband.OUTPUT_COLUMNS)
    for k in a:
        assert a[k].dtype == np.float64
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_load_example_room():
    scene = skyband.load_scene(EXAMPLE_ROOM)
    assert scene.source == str(EXAMPLE_ROOM)
    assert scene.triangle_count == 18  # 10 quads, less the window
    assert sorted(scene.material_names) == ["ceiling", "floor", "wall", "window"]
    assert scene.warnings == []
    assert isinstance(scene.sky, CIEOvercast)
    assert scene.sky.zenith_luminance == 8000.0
    assert scene.horizontal_illuminance == pytest.approx(7 * np.pi / 9 * 8000.0)
    assert scene.sun is None and scene.direct_normal_illuminance is None
    assert scene.ground_reflectance == 0.2
    assert scene.interreflection is True  # examples/room sets it
    assert "zenith luminance 8000" in scene.sky_description
    cam = scene.camera
    assert cam == {
        "position": [3.6, 3.6, 1.6], "look_at": [1.5, 0.0, 1.2], "up": [0.0, 0.0, 1.0],
        "fov": 75.0, "width": 480, "height": 320, "projection": "perspective",
    }
    assert repr(scene).startswith("<skyband.Scene ") and "18 triangles" in repr(scene)
    # str and pathlib paths alike.
    assert skyband.load_scene(str(EXAMPLE_ROOM)).triangle_count == 18


def test_from_dict_gives_exactly_what_the_file_gives():
    file_scene = skyband.load_scene(EXAMPLE_ROOM)
    with open(EXAMPLE_ROOM, "rb") as f:
        d = tomllib.load(f)
    dict_scene = skyband.Scene.from_dict(d, base_dir=EXAMPLE_ROOM.parent)
    assert dict_scene.source == "<dict>"
    assert dict_scene.triangle_count == file_scene.triangle_count
    assert dict_scene.sky == file_scene.sky
    assert dict_scene.camera == file_scene.camera
    assert dict_scene.sky_description == file_scene.sky_description
    points, normals = room_points()
    results_equal(dict_scene.illuminance(points, normals), file_scene.illuminance(points, normals))


def test_from_dict_round_trips_through_a_file(tmp_path):
    # A dict scene, written with scene_to_toml and read as a file, is the same scene.
    d = room_5_11(
        [1.0, 3.0, 1.0, 2.0],
        sky={"model": "cie-general", "type": 12, "horizontal_illuminance": 25_000},
        sun={"altitude": 40.0, "azimuth": 170.0, "direct_normal_illuminance": 70_000.0},
        reflectance=0.5,
    )
    path = tmp_path / "room.toml"
    path.write_text(skyband.scene_to_toml(d), encoding="utf-8")
    a, b = skyband.Scene.from_dict(d), skyband.load_scene(path)
    pts = points_5_11()
    points = np.array([p for _, p, _ in pts])
    normals = np.array([n for _, _, n in pts])
    results_equal(a.illuminance(points, normals), b.illuminance(points, normals))
    # And parsing that file back gives the dict (numbers and all).
    assert tomllib.loads(path.read_text(encoding="utf-8")) == d


def test_from_dict_accepts_numpy_paths_and_none(tmp_path):
    obj = tmp_path / "quad.obj"
    obj.write_text("v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf 1 2 3 4\n", encoding="utf-8")
    d = {
        "sky": {"model": "cie-overcast", "zenith_luminance": np.float64(5000.0)},
        "sun": None,  # left out
        "materials": {"m": {"reflectance": np.float32(0.5)}},
        "mesh": [{"file": Path("quad.obj"), "material": "m", "scale": np.int64(2)}],
        "box": [{"min": np.array([5.0, 5.0, 0.0]), "max": (6, 6, 1), "material": "m"}],
    }
    scene = skyband.Scene.from_dict(d, base_dir=tmp_path)
    assert scene.triangle_count == 2 + 12
    assert scene.sun is None
    text = skyband.scene_to_toml(d)
    assert "sun" not in text and 'file = "quad.obj"' in text


def test_illuminance_shapes_and_broadcast():
    scene = skyband.load_scene(EXAMPLE_ROOM)
    points = np.array([[2.0, 1.0, 0.85], [2.0, 3.0, 0.85], [1.0, 2.0, 0.85]])
    a = scene.illuminance(points, [0.0, 0.0, 1.0])
    b = scene.illuminance(points, np.tile([0.0, 0.0, 1.0], (3, 1)))
    c = scene.illuminance(points.tolist(), np.tile([0, 0, 2], (3, 1)))  # ints, scaled: normalised
    results_equal(a, b)
    results_equal(a, c)
    for v in a.values():
        assert v.shape == (3,)
    # Fortran order and strided views read the same numbers.
    big = np.asfortranarray(np.hstack([points, points]))[:, :3]
    results_equal(scene.illuminance(big, [0, 0, 1]), a)
    # No points: empty columns.
    empty = scene.illuminance(np.zeros((0, 3)), np.zeros((0, 3)))
    assert all(v.shape == (0,) for v in empty.values())
    # The window side is brighter, the totals add up, DF is E/E_h.
    assert a["daylight_factor"][0] > a["daylight_factor"][1]
    np.testing.assert_array_equal(a["total_lux"], a["sky_lux"] + a["sun_lux"])
    np.testing.assert_allclose(a["daylight_factor"], 100 * a["sky_lux"] / scene.horizontal_illuminance, rtol=1e-15)


def test_results_do_not_depend_on_threads():
    scene = skyband.load_scene(EXAMPLE_ROOM)
    points, normals = room_points(300)
    one = scene.illuminance(points, normals, threads=1)
    results_equal(one, scene.illuminance(points, normals, threads=2))
    results_equal(one, scene.illuminance(points, normals))


def test_the_gil_is_released_during_computation():
    scene = skyband.load_scene(EXAMPLE_ROOM)
    points, normals = room_points(200)
    t0 = time.perf_counter()
    scene.illuminance(points, normals, threads=1)
    per_call = time.perf_counter() - t0
    # Enough points for about half a second of work on one thread.
    n = int(min(200_000, max(200, 200 * 0.5 / max(per_call, 1e-6))))
    points, normals = room_points(n, seed=2)
    ticks = ticks_while(lambda: scene.illuminance(points, normals, threads=1))
    # Holding the GIL, the worker would let this loop run once per chunk of
    # 1024 points at most.
    assert ticks > max(20, 3 * (n // 1024 + 1)), (ticks, n)


def test_sun_position_objects():
    sun = skyband.SunPosition(30.0, 90.0)
    assert (sun.altitude, sun.azimuth, sun.zenith) == (30.0, 90.0, 60.0)
    np.testing.assert_allclose(sun.direction, [np.cos(np.radians(30)), 0.0, 0.5], atol=1e-15)
    np.testing.assert_allclose(skyband.SunPosition(0.0, 180.0).direction, [0, -1, 0], atol=1e-15)
    alt, az = sun
    assert (alt, az) == (30.0, 90.0)
    assert sun == skyband.SunPosition(30.0, 90.0) and sun != skyband.SunPosition(30.0, 91.0)
    assert pickle.loads(pickle.dumps(sun)) == sun
    assert repr(sun) == "SunPosition(altitude=30.0, azimuth=90.0)"


def test_sun_from_the_scene():
    d = room_5_11([1, 3, 1, 2], sky={"model": "cie-clear"}, sun={"altitude": 50.0, "azimuth": 200.0})
    scene = skyband.Scene.from_dict(d)
    assert scene.sun == skyband.SunPosition(50.0, 200.0)
    assert scene.direct_normal_illuminance is None
    assert scene.sky.sun == scene.sun
    assert scene.sky.depends_on_sun


def test_warnings_from_dicts_name_no_lines():
    d = {
        "sky": {"model": "uniform", "zenith_luminance": 1.0},
        "materials": {"m": {"reflectance": 0.5}},
        "polygon": [{"vertices": [[0, 0, 1], [1, 0, 1], [2, 0, 1]], "material": "m"}],
    }
    scene = skyband.Scene.from_dict(d)
    assert scene.triangle_count == 0
    assert scene.warnings == ["<dict>: dropped 1 degenerate triangle (zero area): 1 in polygon[0]"]


def test_triangles():
    scene = skyband.load_scene(EXAMPLE_ROOM)
    t = scene.triangles
    assert t.shape == (18, 3, 3) and t.dtype == np.float64
    np.testing.assert_array_equal(t.reshape(-1, 3).min(axis=0), [0, 0, 0])
    np.testing.assert_array_equal(t.reshape(-1, 3).max(axis=0), [4, 4, 3])
    assert skyband.Scene.from_dict({"sky": {"model": "uniform", "zenith_luminance": 1}}).triangles.shape == (0, 3, 3)


def test_grid_matches_illuminance_and_its_summary(tmp_path):
    """Scene.grid gives what Scene.illuminance gives at the grid's points,
    and a summary computed from those values."""
    import numpy as np

    scene_text = """
[sky]
model = "uniform"
zenith_luminance = 1000.0

[[grid]]
name = "open"
origin = [0.0, 0.0]
size = [2.0, 1.0]
height = 0.0
spacing = 0.5
margin = 0.0
"""
    path = tmp_path / "g.toml"
    path.write_text(scene_text)
    scene = skyband.load_scene(path)
    assert scene.grid_names == ["open"]
    g = scene.grid("open")
    assert g["shape"] == (4, 2)
    # Open ground under a uniform sky: E = πL, DF = 100 % everywhere.
    np.testing.assert_allclose(g["daylight_factor"], 100.0, rtol=1e-9)
    direct = scene.illuminance(g["points"], g["normals"])
    for k in skyband.OUTPUT_COLUMNS:
        assert np.array_equal(direct[k], g[k])
    assert g["summary"]["min"] == g["summary"]["max"] == g["daylight_factor"][0]
    assert g["summary"]["share_at_or_above"][5.0] == 1.0
    with pytest.raises(skyband.InputError):
        scene.grid("nope")


def test_with_sky_equals_a_scene_loaded_with_that_sky():
    """A scene's geometry under another sky gives what a scene file with that
    sky and sun gives, bit for bit (the sky is an input of the evaluation,
    not part of the geometry), with and without interreflection."""
    from skyband.sky import CIEGeneral

    with open(EXAMPLE_ROOM, "rb") as f:
        d = tomllib.load(f)
    base = skyband.load_scene(EXAMPLE_ROOM)
    points, normals = room_points(12)
    points[:, 2] = np.minimum(points[:, 2], 2.5)
    for interreflection in (False, True):
        d["settings"] = {"interreflection": interreflection}
        d["sky"] = {"model": "cie-overcast", "zenith_luminance": 8000.0}
        d.pop("sun", None)
        start = skyband.Scene.from_dict(d, base_dir=EXAMPLE_ROOM.parent)
        sky = CIEGeneral(12, sun=(35.0, 200.0), zenith_luminance=6000.0)
        moved = start.with_sky(sky, direct_normal_illuminance=70000.0)
        d["sky"] = {"model": "cie-general", "type": 12, "zenith_luminance": 6000.0}
        d["sun"] = {"altitude": 35.0, "azimuth": 200.0, "direct_normal_illuminance": 70000.0}
        want = skyband.Scene.from_dict(d, base_dir=EXAMPLE_ROOM.parent)
        results_equal(moved.illuminance(points, normals), want.illuminance(points, normals))
        assert moved.sun == want.sun and moved.direct_normal_illuminance == 70000.0
        # The original scene keeps its sky.
        assert start.sky.name == "cie-overcast"
    assert base.with_sky(CIEOvercast(zenith_luminance=1.0)).triangle_count == base.triangle_count
    with pytest.raises(skyband.InputError):
        base.with_sky(CIEOvercast(zenith_luminance=1.0), direct_normal_illuminance=1000.0)


def test_a_scene_written_in_another_frame_gives_the_same_light():
    """[orientation]: the CIE 171 room turned about an oblique axis, with
    its up and north turned too, gives the upright room's results (to
    1e-4 relative or 1e-4 pp), and its triangles and grid points come
    back in the file's own coordinates."""
    rng = np.random.default_rng(3)
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    turn = q * np.sign(np.diag(r))
    if np.linalg.det(turn) < 0:
        turn[:, 0] = -turn[:, 0]
    upright = room_5_11([1, 3, 1, 2], sky={"model": "cie-overcast", "zenith_luminance": 8000.0},
                        material="wall", reflectance=0.5)
    upright["grid"] = [{"name": "plane", "origin": [0, 0], "size": [4, 4], "height": 0.85}]
    turned = dict(upright)
    turned["polygon"] = [
        {"vertices": [list(turn @ np.asarray(v, float)) for v in p["vertices"]], "material": p["material"]}
        for p in upright["polygon"]
    ]
    turned["orientation"] = {"up": list(turn[:, 2]), "north": list(turn[:, 1])}
    a, b = skyband.Scene.from_dict(upright), skyband.Scene.from_dict(turned)
    np.testing.assert_allclose(b.triangles, a.triangles @ turn.T, atol=1e-12)
    _, points, normals = zip(*points_5_11())
    points, normals = np.array(points), np.array(normals)
    ea = a.illuminance(points, normals)
    eb = b.illuminance(points @ turn.T, normals @ turn.T)
    dfa, dfb = ea["daylight_factor"], eb["daylight_factor"]
    assert (ea["interreflected_lux"] > 0).all()
    assert (np.abs(dfb - dfa) <= np.maximum(1e-4 * np.abs(dfa), 1e-4)).all(), (dfa, dfb)
    ga, gb = a.grid("plane"), b.grid("plane")
    np.testing.assert_allclose(gb["points"], ga["points"] @ turn.T, atol=1e-12)
    np.testing.assert_allclose(gb["normals"], ga["normals"] @ turn.T, atol=1e-12)
    np.testing.assert_allclose(gb["daylight_factor"], ga["daylight_factor"], rtol=1e-4, atol=1e-4)
