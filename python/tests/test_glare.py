"""Scene.glare: the same numbers as `skyband glare`, and DGP and the
vertical eye illuminance against evalglare (Radiance's glare tool, from the
pyradiance package) run on skyband's own fisheye HDR, within 0.01 DGP."""

from __future__ import annotations

import csv
import os
import subprocess
from pathlib import Path

import pytest

import skyband

ROOM_OBJ = Path(__file__).resolve().parents[2] / "examples" / "room" / "room.obj"
#: Fisheye size of the tests: evalglare's advice is at least 800 pixels;
#: 400 keeps the test short and changes DGP by less than 0.003 here.
SIZE = 400
#: The agreement the comparison requires, DGP.
DGP_TOLERANCE = 0.01


def room(sky: str) -> dict:
    return {
        **(
            {"sky": {"model": "cie-overcast", "zenith_luminance": 9000.0}}
            if sky == "overcast"
            else {
                "sky": {"model": "cie-clear"},
                "sun": {"altitude": 30.0, "azimuth": 190.0, "direct_normal_illuminance": 70000.0},
            }
        ),
        "ground": {"reflectance": 0.2},
        "materials": {
            "floor": {"reflectance": 0.3},
            "ceiling": {"reflectance": 0.8},
            "wall": {"reflectance": 0.6},
            "window": {"kind": "opening"},
        },
        "mesh": [{"file": str(ROOM_OBJ)}],
        "view": [
            {"name": "desk", "position": [2.0, 2.5, 1.2], "direction": [0.0, -1.0, 0.0]},
            {"name": "side", "position": [3.0, 2.0, 1.2], "direction": [-1.0, 0.0, 0.0]},
            {"name": "back", "position": [2.0, 1.0, 1.2], "direction": [0.0, 1.0, 0.0]},
        ],
    }


def evalglare():
    pyradiance = pytest.importorskip("pyradiance")
    exe = Path(pyradiance.__file__).parent / "bin" / "evalglare"
    if not exe.exists():
        pytest.skip("pyradiance ships no evalglare binary here")
    return exe


def test_views_are_listed_and_bad_views_are_input_errors():
    scene = skyband.Scene.from_dict(room("overcast"))
    assert scene.view_names == ["desk", "side", "back"]
    with pytest.raises(skyband.InputError, match="no \\[\\[view\\]\\] named"):
        scene.glare("window")
    with pytest.raises(skyband.InputError, match="not both"):
        scene.glare("desk", position=[1, 1, 1], direction=[0, 1, 0])
    with pytest.raises(skyband.InputError, match="non-zero"):
        scene.glare(position=[1, 1, 1], direction=[0, 0, 0])
    with pytest.raises(skyband.InputError, match="size"):
        scene.glare("desk", size=0)
    bad = room("overcast")
    bad["view"][1]["name"] = "desk"
    with pytest.raises(skyband.SceneError, match="unique"):
        skyband.Scene.from_dict(bad)


def test_the_python_glare_is_the_command_lines(tmp_path, cli):
    path = tmp_path / "room.toml"
    path.write_text(skyband.scene_to_toml(room("sun")), encoding="utf-8")
    out = tmp_path / "glare.csv"
    subprocess.run(
        [cli, "--quiet", "glare", str(path), "--size", str(SIZE), "--view", "desk", "-o", str(out)],
        check=True,
    )
    row = next(csv.DictReader(out.open(encoding="utf-8")))
    g = skyband.load_scene(path).glare("desk", size=SIZE)
    assert float(row["dgp"]) == g["dgp"] and float(row["ev_lux"]) == g["ev_lux"]
    assert row["class"] == g["class"] and int(row["sources"]) == len(g["sources"])
    assert g["image"].shape == (SIZE, SIZE, 3)


@pytest.mark.parametrize("sky", ["overcast", "sun"])
def test_dgp_and_ev_agree_with_evalglare_on_skybands_fisheye(tmp_path, sky):
    exe = evalglare()
    scene = skyband.Scene.from_dict(room(sky))
    for name in scene.view_names:
        hdr = tmp_path / f"{sky}-{name}.hdr"
        g = scene.glare(name, size=SIZE, output=hdr)
        out = subprocess.run([str(exe), "-d", str(hdr)], capture_output=True, text=True, check=True)
        summary = [l for l in out.stdout.splitlines() if l.startswith("dgp,")][-1]
        values = [float(v) for v in summary.split(":")[1].split()]
        dgp, ev = values[0], values[2]
        # The HDR keeps 8 bits of mantissa (0.4 % per pixel): Ev to 1 %.
        assert g["ev_lux"] == pytest.approx(ev, rel=0.01), (sky, name)
        assert abs(g["dgp"] - dgp) <= DGP_TOLERANCE, (sky, name, g["dgp"], dgp)
