"""The plot extra: drawn with matplotlib's Agg backend into PNG files."""

from __future__ import annotations

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

import skyband  # noqa: E402
from skyband import plot  # noqa: E402
from skyband.sky import CIEGeneral, CIEOvercast  # noqa: E402

from conftest import EXAMPLE_ROOM  # noqa: E402


def test_fisheye_directions():
    d = plot.fisheye_directions(101)
    assert d.shape == (101, 101, 3)
    np.testing.assert_allclose(d[50, 50], [0, 0, 1], atol=1e-12)  # zenith at the centre
    assert d[2, 50, 1] > 0.99  # north at the top, near the horizon
    assert d[50, 2, 0] > 0.99  # seen looking up: east (+x) on the left
    assert np.isnan(d[0, 0]).all()  # outside the horizon circle
    finite = np.isfinite(d[..., 0])
    np.testing.assert_allclose(np.linalg.norm(d[finite], axis=-1), 1.0, rtol=1e-12)
    assert plot.fisheye_directions(101, east_left=False)[50, 2, 0] < -0.99  # a map: west on the left


def test_sky_fisheye(tmp_path):
    sky = CIEGeneral(12, sun=(40.0, 135.0), zenith_luminance=3000.0)
    fig, ax = plt.subplots()
    image = plot.sky_fisheye(sky, ax=ax, size=121, log=True)
    values = image.get_array()
    assert values.shape == (121, 121)
    out = tmp_path / "sky.png"
    fig.savefig(out)
    plt.close(fig)
    assert out.stat().st_size > 1000
    # A distribution without a level plots relative luminance.
    image = plot.sky_fisheye(CIEOvercast(), size=41, relative=True, colorbar=False)
    assert np.nanmax(image.get_array()) == pytest.approx(1.0, abs=0.01)
    plt.close("all")


def test_daylight_factor_map(tmp_path):
    scene = skyband.load_scene(EXAMPLE_ROOM)
    x, y = np.meshgrid(np.linspace(0.25, 3.75, 8), np.linspace(0.25, 3.75, 8))
    pts = np.stack([x, y, np.full_like(x, 0.85)], axis=-1).reshape(-1, 3)
    df = scene.illuminance(pts, [0, 0, 1])["daylight_factor"].reshape(x.shape)
    mesh = plot.daylight_factor_map(x, y, df)
    out = tmp_path / "df.png"
    mesh.axes.figure.savefig(out)
    assert out.stat().st_size > 1000
    # Scattered points work too.
    plot.daylight_factor_map(x.ravel(), y.ravel(), df.ravel(), levels=None)
    with pytest.raises(ValueError, match="same shape"):
        plot.daylight_factor_map(x, y, df.ravel())
    plt.close("all")
