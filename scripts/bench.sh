#!/usr/bin/env bash
# Benchmarks (not timed tests): master overhead per FMU step and scenario wall times.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo xtask package >/dev/null
cargo build --release --quiet -p aerostat-master
A=target/release/aerostat
echo "## master overhead, elevation-step (2 FMUs), 200 000 macro steps"
$A bench examples/elevation-step.ssd --steps 200000 --algorithm gauss-seidel
$A bench examples/elevation-step.ssd --steps 200000 --algorithm jacobi
echo "## elevation-step scenario wall time (150 s at 0.01 s, CSV of all outputs), 5 runs"
mkdir -p results
for i in 1 2 3 4 5; do
  /usr/bin/time -f "%e s wall, %M kB max RSS" $A run examples/elevation-step.ssd --step 0.01 --output results/bench-elevation-step.csv 2>&1 | grep wall | tail -1
done
