#!/usr/bin/env bash
# Renders Fig. 7 (a)-(e) into out/fig7/ (one `skyband render` per picture).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p skyband-cli
mkdir -p out/fig7
for s in a_sun b_uniform c_overcast d_clear e_clear_sun; do
  ./target/release/skyband render "examples/fig7/$s.toml" -o "out/fig7/$s.png" "$@"
done
./target/release/skyband sky examples/fig7/e_clear_sun.toml -o out/fig7/sky_clear.png
