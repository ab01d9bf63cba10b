"""skyband.cluster on a Dask LocalCluster of two worker processes: results
joined from chunks computed on other processes are the same bits as one
local call, for single-instant illuminance (with interreflection) and for
annual runs; files that differ on a worker are refused."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import skyband

distributed = pytest.importorskip("distributed")
import skyband.cluster as cluster  # noqa: E402  (after the skip)

ROOT = Path(__file__).resolve().parents[2]
ROOM = ROOT / "examples" / "room" / "scene.toml"
ANNUAL_SCENE = ROOT / "examples" / "annual" / "scene.toml"
MAKE_WEATHER = ROOT / "examples" / "annual" / "make_weather.py"


@pytest.fixture(scope="module")
def client():
    # Processes, not threads: the tasks and their results travel pickled,
    # and each worker loads the scene itself, as on a real cluster.
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as lc, distributed.Client(lc) as c:
        yield c


def work_plane(n: int) -> np.ndarray:
    """n points on the example room's 0.85 m work plane."""
    rng = np.random.default_rng(7)
    xy = rng.uniform(0.1, 3.9, size=(n, 2))
    return np.column_stack([xy, np.full(n, 0.85)])


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a).view(np.uint8)


def test_illuminance_on_a_cluster_is_the_same_bits_as_a_local_run(client):
    points = work_plane(150)
    local = skyband.load_scene(ROOM).illuminance(points, [0.0, 0.0, 1.0])
    assert local["interreflected_lux"].min() > 0.0, "the test must cover interreflection"
    for chunk in (1000, 37):
        far = cluster.illuminance(ROOM, points, [0.0, 0.0, 1.0], client=client, chunk_points=chunk)
        assert set(far) == set(skyband.OUTPUT_COLUMNS)
        for k in skyband.OUTPUT_COLUMNS:
            assert np.array_equal(bits(far[k]), bits(local[k])), (chunk, k)


def test_both_workers_take_part(client):
    with distributed.get_task_stream(client=client) as stream:
        cluster.illuminance(ROOM, work_plane(40), [0.0, 0.0, 1.0], client=client, chunk_points=2)
    assert len({task["worker"] for task in stream.data}) == 2


def test_annual_on_a_cluster_is_the_same_bits_as_a_local_run(client, tmp_path):
    weather = tmp_path / "w.epw"
    subprocess.run([sys.executable, str(MAKE_WEATHER), str(weather)], check=True)
    points = np.array([[0.5 + 0.5 * i, 1.0 + 0.4 * i, 0.76] for i in range(7)])
    local = skyband.load_scene(ANNUAL_SCENE).annual(weather, points, [0.0, 0.0, 1.0])
    far = cluster.annual(ANNUAL_SCENE, weather, points, [0.0, 0.0, 1.0], client=client, chunk_points=3)
    for k in ("total_lux", "direct_sun_lux", "diffuse_horizontal_lux"):
        assert far[k].shape == local[k].shape and far[k].dtype == local[k].dtype
        assert np.array_equal(bits(far[k]), bits(local[k])), k
    assert far["site"] == local["site"]
    assert np.nanmax(far["total_lux"]) > 0.0


def test_a_scene_dict_travels_with_the_tasks(client, tmp_path):
    d = {
        "sky": {"model": "cie-overcast", "zenith_luminance": 8000.0},
        "materials": {"grey": {"reflectance": 0.5}},
        "polygon": [
            {"vertices": [[-1, 2, 0], [5, 2, 0], [5, 2, 4], [-1, 2, 4]], "material": "grey"},
        ],
    }
    points = np.array([[x, 0.0, 0.0] for x in np.linspace(0, 4, 9)])
    local = skyband.Scene.from_dict(d).illuminance(points, [0.0, 0.0, 1.0])
    far = cluster.illuminance(d, points, [0.0, 0.0, 1.0], client=client, chunk_points=4)
    assert np.array_equal(bits(far["total_lux"]), bits(local["total_lux"]))


def test_a_file_that_differs_on_the_worker_is_refused(tmp_path):
    scene = tmp_path / "scene.toml"
    scene.write_text(ROOM.read_text(encoding="utf-8").replace(
        'file = "room.obj"', f'file = "{(ROOM.parent / "room.obj").as_posix()}"'
    ), encoding="utf-8")
    spec = cluster._Spec(scene, None)
    scene.write_text(scene.read_text(encoding="utf-8") + "\n# edited\n", encoding="utf-8")
    cluster._cached.clear()
    with pytest.raises(skyband.InputError, match="differs from the client's copy"):
        cluster._illuminance_task(spec, work_plane(2), np.array([[0.0, 0.0, 1.0]] * 2), None)


def test_bad_options_are_input_errors(client):
    for bad in (0, -3, 2.5, True):
        with pytest.raises(skyband.InputError, match="chunk_points"):
            cluster.illuminance(ROOM, work_plane(2), [0.0, 0.0, 1.0], client=client, chunk_points=bad)
    with pytest.raises(skyband.InputError, match="threads"):
        cluster.illuminance(ROOM, work_plane(2), [0.0, 0.0, 1.0], client=client, threads=0)
    with pytest.raises(skyband.InputError, match="cannot be read"):
        cluster.annual(ROOM, "/nonexistent/w.epw", work_plane(2), [0.0, 0.0, 1.0], client=client)
    with pytest.raises(skyband.InputError, match="shape"):
        cluster.illuminance(ROOM, np.zeros((2, 2)), [0.0, 0.0, 1.0], client=client)
