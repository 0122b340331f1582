#!/usr/bin/env bash
# Builds and packages the FMUs, then runs a scenario with the aerostat master.
# Usage: scripts/run-scenario.sh [name] [extra aerostat args]   (default: elevation-step)
set -euo pipefail
cd "$(dirname "$0")/.."
name="${1:-elevation-step}"; shift || true
cargo xtask package >/dev/null
mkdir -p results
cargo run --release --quiet -p aerostat-master --bin aerostat -- \
  run "examples/$name.ssd" --step 0.01 --output "results/$name.csv" "$@"
echo "results/$name.csv"
