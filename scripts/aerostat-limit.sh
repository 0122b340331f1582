#!/usr/bin/env bash
# Limit condition (thesis 4.9, Figs 4.48-4.49): examples/aerostat-limit.ssd, the whole aerostat with
# the Controller's tether fixed at 27.47 deg South over midsummer, 03:30-20:30 UTC, multirate as
# scripts/aerostat-midsummer.sh. Writes results/aerostat-limit.{csv,md} and results/aerostat-limit-*.png.
# Honours CARGO_TARGET_DIR. Usage: scripts/aerostat-limit.sh [--no-build]
source "$(dirname "$0")/lib.sh"
aerostat_build "$@"
t0=$(date +%s.%N)
"$A" run examples/aerostat-limit.ssd --fmu-dir "$T/fmu" --step 0.05 --component-step SolarArray=1 \
  --component-step Tether=1 --component-step Thermal=20 --output-interval 1 --output results/aerostat-limit.csv \
  --summary results/aerostat-limit-stats.md > /dev/null
t1=$(date +%s.%N)
H=0.000277777778
X=(--x-scale $H --xlabel "time (h after 03:30 UTC)")
P() { "$A" plot "$@" > /dev/null; }
P results/aerostat-limit.csv --y Controller.pointing_error_deg --y Controller.azimuth_error_deg "${X[@]}" --ylabel "deg" --title "Limit condition (tether 27.47 deg S): pointing and azimuth error (cf. Fig 4.48)" -o results/aerostat-limit-error.png
P results/aerostat-limit.csv --y AzimuthDrive.wheel_speed --y-scale 9.5492966 "${X[@]}" --ylabel "wheel speed (rpm)" --title "Limit condition: azimuth actuators, reaction-wheel saturation and unloading (cf. Fig 4.49)" -o results/aerostat-limit-wheel.png
P results/aerostat-limit.csv --y AzimuthDrive.fan1_speed --y AzimuthDrive.fan2_speed --y-scale 9.5492966 "${X[@]}" --ylabel "fan speed (rpm)" --title "Limit condition: fans" -o results/aerostat-limit-fans.png
P results/aerostat-limit.csv --y Controller.azimuth_demand --y AzimuthDrive.azimuth --y-scale 57.2957795 "${X[@]}" --ylabel "deg" --title "Limit condition: azimuth demand and angle" -o results/aerostat-limit-azimuth.png
P results/aerostat-limit.csv --y SolarArray.total_power --y-scale 0.001 "${X[@]}" --ylabel "power (kW)" --title "Limit condition: array power" -o results/aerostat-limit-power.png
{
  echo "# aerostat-limit"
  echo
  echo "examples/aerostat-limit.ssd (7 FMUs; Controller tether fixed at 27.47° S), 03:30-20:30 UTC 21 June 2026; base step 0.05 s, Atmosphere 0.05 s, SolarArray/Tether 1 s, Thermal 20 s, Gauss-Seidel; rows every 1 s."
  echo "Wall time: $(printf '%.1f' "$(echo "$t1 - $t0" | bc)") s (incl. loading and CSV)."
  echo
  scripts/aerostat-summary.sh limit results/aerostat-limit.csv
  echo
  echo "Figures: results/aerostat-limit-{error,wheel,fans,azimuth,power}.png; min/max of every output: results/aerostat-limit-stats.md"
} > results/aerostat-limit.md
cat results/aerostat-limit.md
