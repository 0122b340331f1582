#!/usr/bin/env bash
# Whole aerostat over midsummer (thesis 4.9, 5.6, Figs 4.46-4.47, 5.9-5.12): the seven FMUs of
# examples/aerostat-midsummer.ssd from 03:30 UTC to 20:50 UTC, before sunrise (03:35:00) to after sunset (20:39:50) at 6 km, multirate (Controller and drives 0.05 s,
# Atmosphere 0.05 s, static Tether and SolarArray 1 s, Thermal 20 s), and the same day without thermal coupling
# (examples/aerostat-midsummer-uncoupled.ssd, cells at 298.15 K). Writes results/aerostat-midsummer*.{csv,png}
# and results/aerostat-midsummer.md (key figures computed from the CSVs by scripts/aerostat-summary.sh).
# Honours CARGO_TARGET_DIR. Usage: scripts/aerostat-midsummer.sh [--no-build]
source "$(dirname "$0")/lib.sh"
aerostat_build "$@"
RATES=(--step 0.05 --component-step SolarArray=1 --component-step Tether=1)
t0=$(date +%s.%N)
"$A" run examples/aerostat-midsummer.ssd --fmu-dir "$T/fmu" "${RATES[@]}" --component-step Thermal=20 \
  --output-interval 1 --output results/aerostat-midsummer.csv --summary results/aerostat-midsummer-stats.md > /dev/null
t1=$(date +%s.%N)
"$A" run examples/aerostat-midsummer-uncoupled.ssd --fmu-dir "$T/fmu" "${RATES[@]}" \
  --output-interval 5 --output results/aerostat-midsummer-uncoupled.csv > /dev/null
t2=$(date +%s.%N)
H=0.000277777778
X=(--x-scale $H --xlabel "time (h after 03:30 UTC)")
P() { "$A" plot "$@" > /dev/null; }
P results/aerostat-midsummer.csv --y Controller.pointing_error_deg "${X[@]}" --ylabel "pointing error (deg)" --title "Midsummer, whole aerostat: pointing error (cf. Fig 4.47)" -o results/aerostat-midsummer-error.png
P results/aerostat-midsummer.csv --y Controller.azimuth_demand --y AzimuthDrive.azimuth --y Controller.elevation_demand_used --y ElevationDrive.angle --y-scale 57.2957795 "${X[@]}" --ylabel "deg" --title "Midsummer: sunrise step response, demands and actuation angles (cf. Fig 4.46)" -o results/aerostat-midsummer-angles.png
P results/aerostat-midsummer.csv --y SolarArray.total_power --y Thermal.electrical_power --label "SolarArray" --label "Thermal (eq 5.42)" --y-scale 0.001 "${X[@]}" --ylabel "power (kW)" --title "Midsummer: array power with thermal coupling (cf. Fig 5.12)" -o results/aerostat-midsummer-power.png
P results/aerostat-midsummer.csv --y Thermal.superpressure "${X[@]}" --ylabel "super-pressure (Pa)" --title "Midsummer: gas super-pressure (cf. Fig 5.11)" -o results/aerostat-midsummer-superpressure.png
P results/aerostat-midsummer.csv --y Thermal.gas_temperature --y Thermal.ballonet_temperature --y Thermal.cell_temperature_max --y Thermal.cell_temperature_mean --y Thermal.envelope_temperature_max "${X[@]}" --ylabel "temperature (K)" --title "Midsummer: gas, ballonet, cell and envelope temperatures (cf. Figs 5.9, 5.10)" -o results/aerostat-midsummer-temperatures.png
P results/aerostat-midsummer.csv --y Tether.inclination_deg "${X[@]}" --ylabel "inclination (deg)" --title "Midsummer: tether top inclination (net lift from Thermal)" -o results/aerostat-midsummer-tether.png
P results/aerostat-midsummer.csv --y AzimuthDrive.wheel_speed --y-scale 9.5492966 "${X[@]}" --ylabel "wheel speed (rpm)" --title "Midsummer: reaction wheel" -o results/aerostat-midsummer-wheel.png
{
  echo "# aerostat-midsummer"
  echo
  echo "examples/aerostat-midsummer.ssd (7 FMUs), 03:30-20:50 UTC 21 June 2026 (sunrise 03:35:00, sunset 20:39:50 at 6 km); base step 0.05 s, Atmosphere 0.05 s, SolarArray/Tether 1 s, Thermal 20 s, Gauss-Seidel; rows every 1 s (uncoupled run every 5 s)."
  echo "Wall time: coupled $(printf '%.1f' "$(echo "$t1 - $t0" | bc)") s, uncoupled $(printf '%.1f' "$(echo "$t2 - $t1" | bc)") s (incl. loading and CSV)."
  echo
  scripts/aerostat-summary.sh midsummer results/aerostat-midsummer.csv results/aerostat-midsummer-uncoupled.csv
  echo
  echo "Figures: results/aerostat-midsummer-{error,angles,power,superpressure,temperatures,tether,wheel}.png; min/max of every output: results/aerostat-midsummer-stats.md"
} > results/aerostat-midsummer.md
cat results/aerostat-midsummer.md
