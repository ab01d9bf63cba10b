#!/usr/bin/env bash
# Runs every test of the workspace (unit, integration, CIE 171 cases, CLI, doc tests).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo (Rust) is required: see https://rustup.rs" >&2; exit 1; }
cargo test --workspace --release
# The Python package: built as a wheel in a fresh virtual environment, with its pytest suite.
./scripts/test-python.sh
