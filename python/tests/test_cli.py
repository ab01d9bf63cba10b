"""Python gives the command line's numbers, bit for bit: the same scene and
points through `skyband points` (CSV, shortest round-trip floats) and
through `Scene.illuminance`."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import skyband

from conftest import EXAMPLE_ROOM, points_5_11, room_5_11


def run_cli(cli: str, scene: Path, points_csv: Path, out: Path, *args: str) -> list[dict]:
    subprocess.run(
        [cli, "--quiet", *args, "points", str(scene), "--points", str(points_csv), "-o", str(out)],
        check=True,
        capture_output=True,
    )
    with open(out, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames
        rows = list(reader)
    assert header[-len(skyband.OUTPUT_COLUMNS):] == list(skyband.OUTPUT_COLUMNS)
    return rows


def read_points(path: Path) -> tuple[np.ndarray, np.ndarray]:
    with open(path, newline="", encoding="utf-8") as f:
        rows = [r for r in csv.DictReader(f)]
    points = np.array([[float(r[k]) for k in ("x", "y", "z")] for r in rows])
    normals = np.array([[float(r[k]) for k in ("nx", "ny", "nz")] for r in rows])
    return points, normals


def assert_same_bits(rows: list[dict], result: dict) -> None:
    assert len(rows) == len(result["sky_lux"])
    for name in skyband.OUTPUT_COLUMNS:
        cli = np.array([float(r[name]) for r in rows])  # float() is exact for Rust's shortest form
        py = result[name]
        mismatch = np.flatnonzero(cli.view(np.uint64) != py.view(np.uint64))
        assert mismatch.size == 0, f"{name}: rows {mismatch[:5]}: CLI {cli[mismatch[:5]]} vs Python {py[mismatch[:5]]}"


def test_example_room_points_equal_the_cli(cli, tmp_path, root):
    pts = root / "examples" / "room" / "points.csv"
    rows = run_cli(cli, EXAMPLE_ROOM, pts, tmp_path / "out.csv")
    points, normals = read_points(pts)
    assert_same_bits(rows, skyband.load_scene(EXAMPLE_ROOM).illuminance(points, normals))


def test_dict_scene_with_sun_equals_the_cli(cli, tmp_path):
    # CIE 171 case 5.11 geometry, reflecting walls, a clear sky and direct
    # sun; the case's points plus random ones with non-unit normals.
    d = room_5_11(
        [1.0, 3.0, 1.0, 2.0],
        sky={"model": "cie-general", "type": 13},
        sun={"altitude": 35.0, "azimuth": 165.0, "direct_normal_illuminance": 75_000.0},
        ground=0.25,
        reflectance=0.4,
    )
    scene_path = tmp_path / "case.toml"
    scene_path.write_text(skyband.scene_to_toml(d), encoding="utf-8")
    rng = np.random.default_rng(7)
    case = points_5_11()
    points = np.vstack([[p for _, p, _ in case], rng.uniform(0.05, 2.95, size=(60, 3)), [[2.0, 2.0, 0.85]]])
    normals = np.vstack([[n for _, _, n in case], rng.normal(size=(60, 3)) * 3.0, [[0.1, -0.7, 0.7]]])
    with open(tmp_path / "pts.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["label", "x", "y", "z", "nx", "ny", "nz"])
        for i, (p, n) in enumerate(zip(points, normals)):
            w.writerow([f"p{i}", *(repr(float(x)) for x in p), *(repr(float(x)) for x in n)])
    rows = run_cli(cli, scene_path, tmp_path / "pts.csv", tmp_path / "out.csv", "--threads", "2")
    assert [r["label"] for r in rows] == [f"p{i}" for i in range(len(points))]
    from_dict = skyband.Scene.from_dict(d).illuminance(points, normals)
    assert np.any(from_dict["sun_lux"] > 0) and np.any(from_dict["ground_lux"] > 0)
    assert_same_bits(rows, from_dict)
    assert_same_bits(rows, skyband.load_scene(scene_path).illuminance(points, normals, threads=1))


def test_scene_errors_read_like_the_cli(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[sky]\nmodel = "cie-overcast"\nzenith_lumnance = 8000.0\n', encoding="utf-8")
    pts = tmp_path / "p.csv"
    pts.write_text("x,y,z,nx,ny,nz\n0,0,0,0,0,1\n", encoding="utf-8")
    proc = subprocess.run(
        [cli, "--quiet", "points", str(bad), "--points", str(pts), "-o", str(tmp_path / "o.csv")],
        capture_output=True,
        text=True,
    )
    assert proc.returncode != 0
    with pytest.raises(skyband.SceneError) as info:
        skyband.load_scene(bad)
    assert proc.stderr.strip() == f"error: {info.value}"


def test_annual_matches_the_command_line(cli, tmp_path):
    """`Scene.annual` gives the hourly matrix of `skyband annual --hourly`,
    bit for bit, and the metrics of the command line follow from it."""
    from skyband import annual

    scene_path = tmp_path / "room.toml"
    obj = Path(__file__).resolve().parents[2] / "examples" / "room" / "room.obj"
    scene_path.write_text(
        '[sky]\nmodel = "cie-overcast"\nzenith_luminance = 8000.0\n'
        '[materials.floor]\nreflectance = 0.3\n[materials.wall]\nreflectance = 0.6\n'
        '[materials.ceiling]\nreflectance = 0.8\n[materials.window]\nkind = "opening"\n'
        f'[[mesh]]\nfile = {str(obj)!r}\n'.replace("'", '"'),
        encoding="utf-8",
    )
    epw = Path(__file__).resolve().parents[2] / "examples" / "annual" / "make_weather.py"
    weather = tmp_path / "w.epw"
    subprocess.run([sys.executable, str(epw), str(weather)], check=True)
    points = np.array([[2.0, 0.5, 0.76], [2.0, 3.5, 0.76]])
    pts_csv = tmp_path / "p.csv"
    pts_csv.write_text(
        "x,y,z,nx,ny,nz\n" + "".join(f"{x},{y},{z},0,0,1\n" for x, y, z in points),
        encoding="utf-8",
    )
    out, npy = tmp_path / "a.csv", tmp_path / "a.npy"
    subprocess.run(
        [cli, "--quiet", "annual", str(scene_path), "--weather", str(weather),
         "--points", str(pts_csv), "-o", str(out), "--hourly", str(npy)],
        check=True, capture_output=True,
    )
    result = skyband.load_scene(scene_path).annual(weather, points, [0.0, 0.0, 1.0])
    assert result["total_lux"].shape == (2, 8760) and result["total_lux"].dtype == np.float32
    np.testing.assert_array_equal(result["total_lux"], np.load(npy))
    with open(out, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    occupied = annual.occupied_hours()
    da = annual.da(result["total_lux"], occupied)
    np.testing.assert_allclose([float(r["da_300"]) for r in rows], da, rtol=0, atol=1e-9)
