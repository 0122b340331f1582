#!/usr/bin/env bash
# The annual-energy scenario (thesis 4.2, Fig 4.1): every day of 2026 at 6 km for a
# Sun-tracking and a vertical-facing spherical-cap array, days run in parallel.
#
#   scripts/annual-energy.sh [annual-energy args, e.g. --threads 2 --step 60 --days 80,172]
#
# Packages the FMUs and SSPs (cargo xtask package), builds the `annual-energy` tool
# (tools/annual-energy), and runs examples/annual-energy.ssd once per day through the aerostat
# master library on the packaged FMUs in $CARGO_TARGET_DIR/fmu (default target/fmu). Writes
# results/annual-energy.csv (day, date, peak power and daily energy of both arrays),
# results/annual-energy.md (annual totals, ratio, best/worst days, wall time) and
# results/annual-energy-energy.png, -peak-power.png, -ratio.png; prints the summary.
set -euo pipefail
cd "$(dirname "$0")/.."
T="${CARGO_TARGET_DIR:-target}"
cargo xtask package >/dev/null
cargo build --release --quiet -p annual-energy
"$T/release/annual-energy" --fmu-dir "$T/fmu" --out-dir results "$@"
