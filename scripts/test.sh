#!/usr/bin/env bash
# Runs every test of the workspace (unit, integration, CIE 171 cases, CLI, doc tests).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo (Rust) is required: see https://rustup.rs" >&2; exit 1; }
cargo test --workspace --release
# The Python package: built as a wheel in a fresh virtual environment, with its pytest suite.
# The command line it compares against is the binary the tests above built
# (building it again alone would recompile its dependencies with other features).
target_dir=$(cargo metadata --format-version 1 --no-deps \
    | "${PYTHON:-python3}" -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
SKYBAND_CLI="$target_dir/release/skyband" ./scripts/test-python.sh
