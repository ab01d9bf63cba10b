#!/usr/bin/env bash
# Builds the Python package `skyband` (python/, crates/skyband-py) as a wheel
# in a fresh virtual environment, installs it there and runs its pytest suite,
# including the bit-for-bit comparison with the `skyband` command line (built
# here too) and the example script.
#
#   scripts/test-python.sh            # PYTHON=python3.12 to choose the interpreter
#   KEEP_VENV=1 scripts/test-python.sh    # keep the environment (path printed)
#
# Needs cargo and Python 3.9+ with venv; pip fetches maturin, numpy, pytest
# and matplotlib (python/requirements-*.txt). Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

command -v cargo >/dev/null || { echo "cargo (Rust) is required: see https://rustup.rs" >&2; exit 1; }
PYTHON=${PYTHON:-python3}
command -v "$PYTHON" >/dev/null || { echo "$PYTHON not found (set PYTHON=...)" >&2; exit 1; }
"$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 9))' \
    || { echo "Python 3.9 or later is required, $PYTHON is $("$PYTHON" --version 2>&1)" >&2; exit 1; }

venv=$(mktemp -d "${TMPDIR:-/tmp}/skyband-test-venv.XXXXXX")
if [ "${KEEP_VENV:-0}" = 1 ]; then
    echo "virtual environment: $venv"
else
    trap 'rm -rf "$venv"' EXIT
fi
echo "== fresh virtual environment ($("$PYTHON" --version 2>&1))"
"$PYTHON" -m venv "$venv"
py="$venv/bin/python"
pip() { "$py" -m pip --disable-pip-version-check --no-input "$@"; }
pip install --quiet -r python/requirements-test.txt
if ! pip install --quiet -r python/requirements-plot.txt; then
    echo "warning: matplotlib could not be installed: the plot tests will be skipped" >&2
fi

echo "== the command line (for the bit-for-bit comparison)"
# SKYBAND_CLI: an up-to-date release binary the caller built (scripts/test.sh
# passes the one `cargo test --release` built); otherwise build it here.
if [ -n "${SKYBAND_CLI:-}" ] && [ -x "$SKYBAND_CLI" ]; then
    echo "using $SKYBAND_CLI"
else
    cargo build --release -p skyband-cli
    target_dir=$(cargo metadata --format-version 1 --no-deps \
        | "$py" -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
    SKYBAND_CLI="$target_dir/release/skyband"
fi
export SKYBAND_CLI SKYBAND_REQUIRE_CLI=1

echo "== the wheel"
wheels="$venv/wheels"
(cd python && "$venv/bin/maturin" build --release --interpreter "$py" --out "$wheels")
pip install --quiet --no-deps --force-reinstall "$wheels"/skyband-*.whl

echo "== pytest"
# Run from the tests folder with the venv's pytest (not `python -m pytest`,
# which would put python/ on sys.path and import the source tree): the
# tests must import the installed wheel, and conftest checks that they do.
export SKYBAND_EXPECT_INSTALLED=1
cd "$root/python"
"$venv/bin/pytest" -p no:cacheprovider -q -rs tests "$@"
