#!/usr/bin/env bash
# Random FMI 2.0 calls against every packaged FMU (tools/fuzz-fmu): deaths, hangs (a call over
# 10 s of CPU, or 60 s of wall time), fmi2Fatal and fmi2OK reads of NaN must all be 0 (exit
# status 1 otherwise). A progress line per FMU every minute on stderr.
#   scripts/fuzz-fmus.sh                 short run, 20 000 calls per FMU (CI)
#   CALLS=1000000 SEED=2026 scripts/fuzz-fmus.sh   the full run of BENCHMARKS.md
set -euo pipefail
cd "$(dirname "$0")/.."
CALLS=${CALLS:-20000}
SEED=${SEED:-1}
JOBS=${JOBS:-2}
cargo xtask package >/dev/null
cargo build --release --quiet -p fuzz-fmu
target/release/fuzz-fmu --fmu-dir target/fmu --calls "$CALLS" --seed "$SEED" --jobs "$JOBS"
