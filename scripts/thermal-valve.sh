#!/usr/bin/env bash
# Valve behaviour of 5.6 (5.2.6.2): the midsummer day with 13 000 kg helium, so the ballonet empties
# in the morning and refills in the evening, at internal steps of 60, 30 and 15 s; then the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-target}
cargo build --release --quiet -p aerostat-master
cargo run --release --quiet -p thermal-physics --example valve -- "${1:-1000}" "${2:-13000}"
A="$CARGO_TARGET_DIR/release/aerostat"
F=physics/thermal/results
for h in 60 30 15; do
  "$A" plot $F/thermal-valve-${h}s.csv --x time --y ballonet_air_mass --label "ballonet air, ${h} s step" --x-scale 0.000277778 \
    --xlabel "time (h UTC)" --ylabel "kg" --title "Ballonet air mass, 13 000 kg helium (empties and refills)" --output $F/thermal-valve-mass-${h}s.png
done
"$A" plot $F/thermal-valve-30s.csv --x time --y superpressure --label "super-pressure" --x-scale 0.000277778 \
  --xlabel "time (h UTC)" --ylabel "Pa" --title "Super-pressure, 13 000 kg helium (required 1430 Pa)" --output $F/thermal-valve-superpressure.png
"$A" plot $F/thermal-valve-30s.csv --x time --y valve_mass_flow --label "valve mass flow (into the ballonet)" --x-scale 0.000277778 \
  --xlabel "time (h UTC)" --ylabel "kg/s" --title "Valve flow, 13 000 kg helium" --output $F/thermal-valve-flow.png
