"""Sky objects: construction, levels, vectorised luminance, repr and equality."""

from __future__ import annotations

import math

import numpy as np
import pytest

import skyband
from skyband.sky import Blend, CIEClear, CIEGeneral, CIEOvercast, Sky, Uniform


def test_classes():
    for cls in [Uniform, CIEOvercast, CIEClear, CIEGeneral, Blend]:
        assert issubclass(cls, Sky)
        assert cls.__module__ == "skyband.sky"
    with pytest.raises(TypeError):
        Sky()


def test_level_from_the_solar_altitude():
    # Krochmann–Seidl (gensky): Lz = 123 + 8600 sin αs cd/m² (docs/formulas.md §4.1).
    o = CIEOvercast(sun=(60.0, 180.0))
    assert o.zenith_luminance == pytest.approx(123 + 8600 * math.sin(math.radians(60.0)), rel=1e-12)
    assert o.sun == skyband.SunPosition(60.0, 180.0)
    assert o.has_level and not o.depends_on_sun
    # Clear sky at 45°: 1000 (1.376 · 2.45 − 1.81) + 380 cd/m² (gensky -ang 45 0 +s).
    c = CIEClear(skyband.SunPosition(45.0, 180.0))
    assert c.zenith_luminance == pytest.approx(1000 * (1.376 * 2.45 - 1.81) + 380, rel=1e-12)
    assert c.depends_on_sun


def test_distributions_without_a_level():
    o = CIEOvercast()
    assert not o.has_level and o.sun is None
    assert o.relative_luminance([0, 0, 1]) == 1.0
    np.testing.assert_allclose(o.relative_luminance([[1, 0, 1e-12]]), [1 / 3], rtol=1e-9)


def test_vectorised_shapes_and_normalisation():
    sky = CIEGeneral(12, sun=(40.0, 200.0), zenith_luminance=3000.0)
    dirs = np.random.default_rng(3).normal(size=(4, 5, 3))
    dirs[..., 2] = np.abs(dirs[..., 2])
    lum = sky.luminance(dirs)
    assert lum.shape == (4, 5) and lum.dtype == np.float64
    unit = dirs / np.linalg.norm(dirs, axis=-1, keepdims=True)
    np.testing.assert_allclose(sky.luminance(unit * 7.5), lum, rtol=1e-14)
    np.testing.assert_allclose(lum, 3000.0 * sky.relative_luminance(dirs), rtol=1e-15)
    assert sky.luminance([0, 0, 1]).shape == ()
    assert float(sky.luminance([0, 0, 1])) == 3000.0
    assert sky.luminance(np.zeros((0, 3))).shape == (0,)
    # A list of lists and integer arrays work too.
    assert sky.luminance([[0, 0, 1], [0, 0, 2]]).tolist() == [3000.0, 3000.0]


def test_sun_arguments_agree():
    a = CIEGeneral(type=12, sun=(60.0, 180.0), zenith_luminance=1.0)
    b = CIEGeneral(12, skyband.SunPosition(60.0, 180.0), zenith_luminance=1.0)
    assert a == b and a != CIEGeneral(12, (60.0, 181.0), zenith_luminance=1.0)
    assert a != CIEGeneral(12, (60.0, 180.0), zenith_luminance=2.0)
    assert a.type == 12 and a.name == "cie-general type 12"


def test_type_16_is_the_traditional_overcast_sky():
    g = CIEGeneral(16, zenith_luminance=500.0)
    assert g.type == 16 and g.name == "cie-overcast" and g.sun is None
    assert g.horizontal_illuminance() == CIEOvercast(zenith_luminance=500.0).horizontal_illuminance()
    assert repr(g) == "CIEGeneral(type=16, zenith_luminance=500.0)"


def test_blend():
    sun = (30.0, 120.0)
    b = Blend(CIEOvercast(), CIEGeneral(12, sun), 0.25, horizontal_illuminance=20_000.0)
    assert b.weight == 0.25
    assert isinstance(b.first, CIEOvercast) and isinstance(b.second, CIEGeneral)
    assert b.second.type == 12 and not b.first.has_level
    assert b.horizontal_illuminance() == 20_000.0
    d = np.array([[0.3, 0.2, 0.9], [0.0, -0.9, 0.1]])
    want = 0.75 * b.first.relative_luminance(d) + 0.25 * b.second.relative_luminance(d)
    np.testing.assert_allclose(b.relative_luminance(d), want, rtol=1e-14)


def test_reprs_rebuild_the_sky():
    skies = [
        Uniform(zenith_luminance=1000.0),
        CIEOvercast(zenith_luminance=8000.0),
        CIEOvercast(sun=(45.0, 100.0)),
        CIEClear((30.0, 200.0), zenith_luminance=2500.0),
        CIEGeneral(type=7, sun=(50.0, 10.0)),
        Blend(CIEOvercast(), CIEGeneral(type=12, sun=(60.0, 180.0)), 0.3, zenith_luminance=4000.0),
        CIEOvercast(),
    ]
    ns = {name: getattr(skyband.sky, name) for name in skyband.sky.__all__}
    ns["SunPosition"] = skyband.SunPosition
    for sky in skies:
        again = eval(repr(sky), ns)  # noqa: S307 - our own reprs
        assert again == sky, repr(sky)
