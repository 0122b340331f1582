#!/usr/bin/env bash
# Along-track gust at maximum solar elevation (issue 8; thesis 4.5.2, 4.9, Fig 4.50): examples/aerostat-gust.ssd,
# the whole aerostat from 11:37:25 UTC tracking in the mean wind, the dynamic Tether's 10.5 m/s gust peaking at
# solar noon (t = 1800 s) tilting the tether towards the Sun. Base step 0.05 s (Controller, drives), dynamic
# Tether 0.1 s, SolarArray 1 s, Thermal 20 s; one hour. Writes results/aerostat-gust.{csv,md,*.png}.
# Honours CARGO_TARGET_DIR. Usage: scripts/aerostat-gust.sh [--no-build]
source "$(dirname "$0")/lib.sh"
aerostat_build "$@"
t0=$(date +%s.%N)
"$A" run examples/aerostat-gust.ssd --fmu-dir "$T/fmu" --step 0.05 --component-step Tether=0.1 \
  --component-step SolarArray=1 --component-step Thermal=20 --output-interval 0.5 --output results/aerostat-gust.csv \
  --summary results/aerostat-gust-stats.md > /dev/null
t1=$(date +%s.%N)
# Sensitivity: the same gust with the thesis' baseline net lift (Table 2.1, 319.2 kN) at the start instead of the
# thermally trimmed one: lift_offset = Thermal.net_buoyancy at t = 0 - 319.2 kN.
B0=$(python3 -c "import csv; r=next(csv.DictReader(open('results/aerostat-gust.csv'))); print(float(r['Thermal.net_buoyancy']) - 319200.0)")
"$A" run examples/aerostat-gust.ssd --fmu-dir "$T/fmu" --step 0.05 --component-step Tether=0.1 \
  --component-step SolarArray=1 --component-step Thermal=20 --output-interval 0.5 --set Tether.lift_offset="$B0" \
  --output results/aerostat-gust-baseline-lift.csv > /dev/null
P() { "$A" plot "$@" > /dev/null; }
X=(--xlabel "time (s after 11:37:25 UTC; solar noon at 1800 s)")
P results/aerostat-gust.csv --y Controller.pointing_error_deg "${X[@]}" --ylabel "pointing error (deg)" --title "10.5 m/s gust at maximum solar elevation: pointing error (cf. Fig 4.50)" -o results/aerostat-gust-error.png
P results/aerostat-gust.csv --y Tether.inclination_deg --y Controller.tether_inclination --y-scale 1 "${X[@]}" --label "Tether top inclination (deg)" --label "Controller tether inclination (rad)" --ylabel "" --title "Gust: tether inclination" -o results/aerostat-gust-tether.png
P results/aerostat-gust-baseline-lift.csv --y Controller.pointing_error_deg "${X[@]}" --ylabel "pointing error (deg)" --title "Gust with the Table 2.1 net lift at the start: pointing error" -o results/aerostat-gust-baseline-lift-error.png
P results/aerostat-gust.csv --y Controller.azimuth_error_deg "${X[@]}" --ylabel "azimuth error (deg)" --title "Gust: azimuth tracking error" -o results/aerostat-gust-azimuth.png
P results/aerostat-gust.csv --y AzimuthDrive.wheel_speed --y-scale 9.5492966 "${X[@]}" --ylabel "wheel speed (rpm)" --title "Gust: reaction wheel" -o results/aerostat-gust-wheel.png
{
  echo "# aerostat-gust"
  echo
  echo "examples/aerostat-gust.ssd (7 FMUs, dynamic Tether), 11:37:25-12:37:25 UTC 21 June 2026, gust onset t = 1500 s, peak speed at solar noon (t = 1800 s); base step 0.05 s, Atmosphere 0.05 s, Tether 0.1 s, SolarArray 1 s, Thermal 20 s, Gauss-Seidel; rows every 0.5 s."
  echo "Wall time: $(printf '%.1f' "$(echo "$t1 - $t0" | bc)") s (incl. loading and CSV)."
  echo
  scripts/aerostat-summary.sh gust results/aerostat-gust.csv
  echo
  echo "### Sensitivity: Table 2.1 net lift (319.2 kN) at the start (Tether.lift_offset = $B0 N)"
  echo
  scripts/aerostat-summary.sh gust results/aerostat-gust-baseline-lift.csv
  echo
  echo "Figures: results/aerostat-gust-{error,tether,azimuth,wheel,baseline-lift-error}.png; min/max of every output: results/aerostat-gust-stats.md"
} > results/aerostat-gust.md
cat results/aerostat-gust.md
