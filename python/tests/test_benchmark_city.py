"""The generated city of the speed benchmarks (python/benchmarks/make_city.py):
its triangle count from its recipe, its points outside every box, and a
scene that loads and gives each point some sky and less than the open site.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import skyband

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    tomllib = pytest.importorskip("tomli")

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import make_city  # noqa: E402

BLOCKS = 4


def test_the_generated_city_is_what_its_recipe_says(tmp_path):
    triangles = make_city.write(str(tmp_path), BLOCKS)
    boxes = make_city.city_boxes(BLOCKS)
    # Per block: its body, five fins on each of four facades, and a
    # balcony in each balcony bay of each facade on every storey but the
    # ground floor.
    per_block = [
        1 + 4 * (make_city.BAYS + 1)
        + 4 * len(make_city.BALCONY_BAYS) * (make_city.storeys(i, j) - 1)
        for i in range(BLOCKS)
        for j in range(BLOCKS)
    ]
    assert len(boxes) == sum(per_block)
    assert triangles == 12 * len(boxes)

    pts = np.loadtxt(tmp_path / "points.csv", delimiter=",", skiprows=1)
    assert pts.shape == (20, 6)
    for p in pts[:, :3]:
        for _, (lo, hi) in boxes:
            inside = all(lo[k] < p[k] < hi[k] for k in range(3))
            assert not inside, f"{p} inside the box {lo}..{hi}"

    scene = skyband.load_scene(tmp_path / "city.toml")
    r = scene.illuminance(pts[:, :3], pts[:, 3:])
    # The open site: the overcast sky's 7 pi / 9 Lz plus, for a tilted
    # point, at most the ground's pi L_g (docs/formulas.md).
    sky_open = 7.0 * math.pi / 9.0 * 1000.0
    with open(tmp_path / "city.toml", "rb") as f:
        rho_g = tomllib.load(f)["ground"]["reflectance"]
    bound = sky_open * (1.0 + rho_g)
    assert np.all(r["total_lux"] > 0.0)
    assert np.all(r["total_lux"] < bound)
    assert np.all(r["interreflected_lux"] == 0.0)

