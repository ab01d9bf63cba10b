#!/usr/bin/env bash
# Renders Fig. 8 (a)-(c) into out/fig8/ (one `skyband render` per picture).
# The building has 1008 triangles; each image takes about a minute at 480 × 320
# with the current band kernel. Pass e.g. `--width 240 --height 160` for a preview.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p skyband-cli
mkdir -p out/fig8
for s in a_sun_ambient b_overcast c_clear_sun; do
  ./target/release/skyband render "examples/fig8/$s.toml" -o "out/fig8/$s.png" "$@"
done
