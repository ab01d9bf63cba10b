#!/usr/bin/env bash
# Formatting, clippy and rustdoc, each with warnings as errors (run by CI
# before the tests; run it before every commit).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo (Rust) is required: see https://rustup.rs" >&2; exit 1; }
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy -D warnings"
cargo clippy --workspace --all-targets --release -- -D warnings
echo "== cargo doc -D warnings"
# The binary is left out: its doc comments are its --help text (with
# scene-file [tables] in brackets), and it has no library API to document.
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --exclude skyband-cli --no-deps --release
