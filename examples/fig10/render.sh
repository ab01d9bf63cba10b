#!/usr/bin/env bash
# Fig. 10: daylight factors of the fig. 9 office drawn as colour belts over
# the shaded image ([render] belts = true: bands at 0.5, 1, 2, 3, 5, 10 %,
# contour lines, legend), (a) under the CIE overcast sky, (b) under a CIE
# clear sky, (c) under a clear sky with another sun position; and the
# work-plane grid of each as a top-view colour map. Writes out/fig10/.
# Pass e.g. `--width 240 --height 160` for a quicker preview.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p skyband-cli
mkdir -p out/fig10
for s in a b c; do
  ./target/release/skyband render "examples/fig10/$s.toml" -o "out/fig10/$s.png" "$@"
  ./target/release/skyband grid "examples/fig10/$s.toml" -o "out/fig10/$s-grid.csv"
done
