#!/usr/bin/env bash
# The annual example: builds skyband, writes a synthetic weather file
# (make_weather.py: not a real climate, see there) and computes a year of
# daylight on the room's work plane: out/annual/room.csv (DA, cDA, UDI,
# ASE hours, sun hours, mean lux per point), out/annual/room.json (sDA300/50%,
# ASE1000/250h, mean UDI, EN 17037 level), out/annual/room.npy (hourly lux)
# and the maps out/annual/room.work-plane.{da_300,ase_hours,udi_100_3000}.png.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p skyband-cli
mkdir -p out/annual
python3 examples/annual/make_weather.py out/annual/synthetic.epw
./target/release/skyband annual examples/annual/scene.toml --weather out/annual/synthetic.epw \
    -o out/annual/room.csv --hourly out/annual/room.npy
cat out/annual/room.json
