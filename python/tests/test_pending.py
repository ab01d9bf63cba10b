"""Tests of what the engine does not have yet: they run as soon as the
binding exposes it (crates/skyband-py binds it when the engine has it).

* `skyband.sun_position(latitude, longitude, when)`: SPA solar position;
* `Scene.grid(name)`: the daylight factors of a `[[grid]]`.
"""

from __future__ import annotations

import datetime as dt

import pytest

import skyband

needs_sun_position = pytest.mark.skipif(
    not hasattr(skyband, "sun_position"), reason="skyband.sun_position is not bound yet (engine: sun/position.rs)"
)
needs_grid = pytest.mark.skipif(
    not hasattr(skyband.Scene, "grid"), reason="Scene.grid is not bound yet (engine: analysis/)"
)

UTC = dt.timezone.utc

# pvlib SPA vectors (reference sheet §5): (when, latitude, longitude,
# geometric zenith, apparent zenith, azimuth), all with the sun well up.
SPA_VECTORS = [
    (dt.datetime(2020, 6, 21, 12, 0, tzinfo=UTC), 0.0, 0.0, 23.4409, 23.4336, 1.1005),
    (dt.datetime(2021, 3, 20, 6, 0, tzinfo=UTC), 35.6894, 139.6917, 56.9952, 56.9694, 242.0881),
    (dt.datetime(2022, 1, 14, 22, 0, tzinfo=UTC), -33.8688, 151.2093, 54.8537, 54.8299, 93.4192),
]


@needs_sun_position
@pytest.mark.parametrize("when, lat, lon, zenith, apparent, azimuth", SPA_VECTORS)
def test_sun_position_matches_spa(when, lat, lon, zenith, apparent, azimuth):
    sun = skyband.sun_position(lat, lon, when)
    assert isinstance(sun, skyband.SunPosition)
    # Geometric or refraction-corrected, whichever the engine reports.
    assert min(abs(sun.zenith - zenith), abs(sun.zenith - apparent)) < 0.01
    assert sun.azimuth == pytest.approx(azimuth, abs=0.01)


@needs_sun_position
def test_sun_position_takes_any_timezone():
    when, lat, lon = SPA_VECTORS[1][:3]
    tokyo = when.astimezone(dt.timezone(dt.timedelta(hours=9)))
    assert skyband.sun_position(lat, lon, tokyo) == skyband.sun_position(lat, lon, when)


@needs_sun_position
def test_sun_position_refuses_naive_datetimes():
    with pytest.raises(skyband.InputError, match="timezone"):
        skyband.sun_position(51.5, 0.0, dt.datetime(2021, 6, 21, 12, 0))


@needs_grid
def test_grid_daylight_factors():  # pragma: no cover - pending
    pytest.skip("no example scene with a [[grid]] yet")
