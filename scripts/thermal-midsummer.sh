#!/usr/bin/env bash
# Thermal studies and the 5.6 midsummer daily profile (benchmark: wall time of the 24 h run).
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-target}
cargo xtask package >/dev/null
cargo build --release --quiet -p aerostat-master
mkdir -p physics/thermal/results
CSV=physics/thermal/results/thermal-midsummer.csv
/usr/bin/time -f "%e s wall, %M kB max RSS" "$CARGO_TARGET_DIR/release/aerostat" run examples/thermal-midsummer.ssd \
  --fmu-dir "$CARGO_TARGET_DIR/fmu" --stop 86400 --step 60 --output "$CSV" --output-interval 300 "$@"
python3 - <<'PY'
import csv
r = list(csv.DictReader(open("physics/thermal/results/thermal-midsummer.csv")))
col = lambda k: [float(x["Thermal." + k]) for x in r]
tg, sp, cm = col("gas_temperature"), col("superpressure"), col("cell_temperature_max")
print(f"gas temperature {min(tg):.2f} .. {max(tg):.2f} K (swing {max(tg)-min(tg):.2f} K)")
print(f"super-pressure {min(sp):.1f} .. {max(sp):.1f} Pa; max cell temperature {max(cm):.2f} K")
print(f"final energy residual (relative) {r[-1]['Thermal.energy_residual_relative']}")
PY
# figures of the day (cf. Figs 5.9-5.12), hours on the x axis
A="$CARGO_TARGET_DIR/release/aerostat"
H=0.000277778
F=physics/thermal/results
"$A" plot "$CSV" --x time --y Thermal.gas_temperature --y Thermal.envelope_temperature_max --y Thermal.envelope_temperature_min \
  --label "mean helium" --label "max envelope" --label "min envelope" --x-scale $H --xlabel "time (h UTC)" --ylabel "temperature (K)" \
  --title "Helium and envelope temperatures, midsummer (cf. Fig 5.9)" --output $F/thermal-midsummer-gas-temperature.png
"$A" plot "$CSV" --x time --y Thermal.cell_temperature_max --y Thermal.cell_temperature_min \
  --label "max cell" --label "min cell" --x-scale $H --xlabel "time (h UTC)" --ylabel "temperature (K)" \
  --title "Solar-array cell temperatures (cf. Fig 5.10)" --output $F/thermal-midsummer-cell-temperature.png
"$A" plot "$CSV" --x time --y Thermal.superpressure --label "super-pressure" --x-scale $H --xlabel "time (h UTC)" --ylabel "Pa" \
  --title "Helium super-pressure (cf. Fig 5.11)" --output $F/thermal-midsummer-superpressure.png
"$A" plot "$CSV" --x time --y Thermal.ballonet_volume --label "ballonet volume" --x-scale $H --xlabel "time (h UTC)" --ylabel "m3" \
  --title "Ballonet air volume" --output $F/thermal-midsummer-ballonet-volume.png
"$A" plot "$CSV" --x time --y Thermal.electrical_power --label "electrical power" --y-scale 0.001 --x-scale $H --xlabel "time (h UTC)" --ylabel "kW" \
  --title "Solar-array electrical power (cf. Fig 5.12)" --output $F/thermal-midsummer-power.png
echo "figures: $F/thermal-midsummer-{gas-temperature,cell-temperature,superpressure,ballonet-volume,power}.png"
