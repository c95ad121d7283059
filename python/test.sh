#!/usr/bin/env bash
# The Python package's tests, as CI runs them: `pip install .[test]` into a
# fresh virtual environment (outside the clone), then pytest (the CLI
# parity tests need target/release/hpopt: `cargo build --release` or
# `cargo test --release` first) and the Python example.
# Usage: python/test.sh [VENV_DIR]   (default: a new temporary folder)
set -euo pipefail
cd "$(dirname "$0")/.."
test -x target/release/hpopt || cargo build --release
venv="${1:-$(mktemp -d)/venv}"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet ".[test]"
HPOPT_CLI="$PWD/target/release/hpopt" "$venv/bin/python" -m pytest -q python/tests
out="$(mktemp -d)"
"$venv/bin/python" examples/python/five_link.py "$out"
"$venv/bin/python" examples/python/dask_tolerance.py local 400 3
