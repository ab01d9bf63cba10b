#!/usr/bin/env bash
# Builds skyband and runs it on the example room (a 2 x 1 m window, CIE
# overcast sky, interreflection): a continuous-tone image (out/room.png) and
# the work-plane daylight factors with their colour map
# (out/room-grid.csv, out/room-grid.json, out/room-grid.work-plane.png).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo (Rust) is required: see https://rustup.rs" >&2; exit 1; }
cargo build --release -p skyband-cli
mkdir -p out
./target/release/skyband render examples/room/scene.toml -o out/room.png
./target/release/skyband grid examples/room/scene.toml -o out/room-grid.csv
cat out/room-grid.json
