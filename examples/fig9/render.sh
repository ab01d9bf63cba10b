#!/usr/bin/env bash
# Fig. 9: the furnished office under a clear sky with sun, with
# interreflection (the walls far from the window are lit by the light the
# room reflects). Writes out/fig9/office.png (the [camera] view) and
# out/fig9/grid.* (work-plane daylight factors: CSV, JSON summary, map).
# Pass e.g. `--width 240 --height 160` for a quicker preview.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p skyband-cli
mkdir -p out/fig9
./target/release/skyband render examples/fig9/scene.toml -o out/fig9/office.png "$@"
./target/release/skyband grid examples/fig9/scene.toml -o out/fig9/grid.csv
