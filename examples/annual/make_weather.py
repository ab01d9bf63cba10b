#!/usr/bin/env python3
"""Writes a synthetic EnergyPlus weather file (EPW) for the annual example.

Not a real climate: a site at 48.1° N, 11.6° E (UTC+1), whose direct and
diffuse irradiance come from the Haurwitz clear-sky model scaled by a
deterministic day-to-day and hour-to-hour cloud cover, so that the year has
clear, overcast and intermediate skies. No package ships an EPW that the
tests could rely on, so the example makes its own and says so.

    python3 examples/annual/make_weather.py out/annual/synthetic.epw
"""

import math
import sys

LATITUDE, LONGITUDE, TIME_ZONE, ELEVATION = 48.1, 11.6, 1.0, 520.0
DAYS = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31]


def sun_altitude_sin(day_of_year: int, solar_hour: float) -> float:
    """Sine of the solar altitude (Cooper's declination, no equation of time)."""
    decl = math.radians(23.45) * math.sin(2 * math.pi * (284 + day_of_year) / 365)
    hour_angle = math.radians(15.0 * (solar_hour - 12.0))
    lat = math.radians(LATITUDE)
    return math.sin(lat) * math.sin(decl) + math.cos(lat) * math.cos(decl) * math.cos(hour_angle)


def cloud_cover(day: int, hour: int) -> float:
    """A repeatable cloud fraction in [0, 1]."""
    x = math.sin(day * 12.9898 + hour * 0.7) * 43758.5453
    slow = 0.5 + 0.5 * math.sin(day * 0.37) * math.cos(day * 0.11)
    return min(1.0, max(0.0, 0.6 * slow + 0.4 * (x - math.floor(x))))


def main(path: str) -> None:
    lines = [
        f"LOCATION,Synthetic,BY,DEU,synthetic,000000,{LATITUDE},{LONGITUDE},{TIME_ZONE},{ELEVATION}",
        "DESIGN CONDITIONS,0",
        "TYPICAL/EXTREME PERIODS,0",
        "GROUND TEMPERATURES,0",
        "HOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0",
        "COMMENTS 1,synthetic weather for the skyband annual example (not a real climate)",
        "COMMENTS 2,",
        "DATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31",
    ]
    day = 0
    for month, days in enumerate(DAYS, start=1):
        for d in range(1, days + 1):
            day += 1
            for hour in range(1, 25):
                # The middle of the hour ending at `hour`, in solar time.
                solar = hour - 0.5 + (LONGITUDE - 15.0 * TIME_ZONE) / 15.0
                s = sun_altitude_sin(day, solar)
                ghi = dni = dhi = 0.0
                if s > 0.01:
                    clear_ghi = 1098.0 * s * math.exp(-0.057 / s)  # Haurwitz
                    c = cloud_cover(day, hour)
                    dni = max(0.0, (1.0 - c) ** 2 * 0.75 * clear_ghi / s * 0.9)
                    dhi = max(1.0, clear_ghi * (0.12 + 0.5 * c) * (1.0 - 0.4 * c))
                    ghi = dhi + dni * s
                dew = 4.0 + 8.0 * math.sin(2 * math.pi * (day - 110) / 365)
                lines.append(
                    f"2021,{month},{d},{hour},60,?9?9?9?9E0?9?9?9?9?9?9?9?9?9?9?9?9?9?9?9*9*9?9*9*9,"
                    f"{dew + 5:.1f},{dew:.1f},70,95000,0,1415,300,{ghi:.0f},{dni:.0f},{dhi:.0f},"
                    f"999999,999999,999999,9999,180,2.0,5,3,16.0,77777,9,999999999,10,0.1,0,88,0.2,0.0,1.0"
                )
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "synthetic.epw")
