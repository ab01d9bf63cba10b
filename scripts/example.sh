#!/usr/bin/env bash
# Builds skyband and runs it on the example room: illuminance and daylight
# factors at points (out/room-points.csv).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo (Rust) is required: see https://rustup.rs" >&2; exit 1; }
cargo build --release -p skyband-cli
mkdir -p out
./target/release/skyband points examples/room/scene.toml --points examples/room/points.csv -o out/room-points.csv
column -s, -t < out/room-points.csv 2>/dev/null || cat out/room-points.csv
