"""`skyband.sun_position(latitude, longitude, when)`: NREL SPA solar
position for a timezone-aware datetime, against the pvlib vectors of the
docs/formulas.md §5.4."""

from __future__ import annotations

import datetime as dt

import pytest

import skyband

UTC = dt.timezone.utc

# pvlib SPA vectors (docs/formulas.md §5.4): (when, latitude, longitude,
# geometric zenith, apparent zenith, azimuth), all with the sun well up.
SPA_VECTORS = [
    (dt.datetime(2020, 6, 21, 12, 0, tzinfo=UTC), 0.0, 0.0, 23.4409, 23.4336, 1.1005),
    (dt.datetime(2021, 3, 20, 6, 0, tzinfo=UTC), 35.6894, 139.6917, 56.9952, 56.9694, 242.0881),
    (dt.datetime(2022, 1, 14, 22, 0, tzinfo=UTC), -33.8688, 151.2093, 54.8537, 54.8299, 93.4192),
]


@pytest.mark.parametrize("when, lat, lon, zenith, apparent, azimuth", SPA_VECTORS)
def test_sun_position_matches_spa(when, lat, lon, zenith, apparent, azimuth):
    sun = skyband.sun_position(lat, lon, when)
    assert isinstance(sun, skyband.SunPosition)
    # Geometric or refraction-corrected, whichever the engine reports.
    assert min(abs(sun.zenith - zenith), abs(sun.zenith - apparent)) < 0.01
    assert sun.azimuth == pytest.approx(azimuth, abs=0.01)


def test_sun_position_takes_any_timezone():
    when, lat, lon = SPA_VECTORS[1][:3]
    tokyo = when.astimezone(dt.timezone(dt.timedelta(hours=9)))
    assert skyband.sun_position(lat, lon, tokyo) == skyband.sun_position(lat, lon, when)


def test_sun_position_refuses_naive_datetimes():
    with pytest.raises(skyband.InputError, match="timezone"):
        skyband.sun_position(51.5, 0.0, dt.datetime(2021, 6, 21, 12, 0))
