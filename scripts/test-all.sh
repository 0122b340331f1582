#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: Rust unit and integration tests, packaging
# of all FMUs and SSPs, and the Python interop suite (fmpy, pythonfmu, pvlib) in a local venv.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo build (release): FMUs, master"
cargo build --release --workspace --quiet
echo "== cargo xtask package"
cargo xtask package
echo "== cargo test"
cargo test --workspace --quiet
echo "== fuzz-fmu: 20 000 random FMI calls per FMU (0 deaths, hangs, fatals)"
target/release/fuzz-fmu --fmu-dir target/fmu --calls 20000 --seed 1 --jobs 2

echo "== Python venv (.venv) with fmpy, pythonfmu, pvlib, pytest"
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
echo "== pytest"
.venv/bin/python -m pytest -q tests/python
