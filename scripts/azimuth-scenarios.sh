#!/usr/bin/env bash
# Azimuth scenarios of thesis 4.8 through the packaged FMUs and the `aerostat` master:
#   pure torque (Fig 4.21 model), both thesis gains: midsummer limit-condition tracking and a 180° step;
#   fans + reaction wheel over the midsummer day from a 180° initial error.
# Writes results/azimuth-*.csv and results/azimuth-*.png. Honours CARGO_TARGET_DIR.
# Usage: scripts/azimuth-scenarios.sh [--no-build]
source "$(dirname "$0")/lib.sh"
aerostat_build "$@"
K1="--set Controller.azimuth_K0=13.75e6 --set Controller.azimuth_K1=75.5e6 --set Controller.torque_saturation=false"
K2="--set Controller.azimuth_K0=13e6 --set Controller.azimuth_K1=306e6 --set Controller.torque_saturation=true"
# 180° step: manual mode, demand 0, aerostat at -180° (a hair inside, so the shortest way is +).
STEP="--set Controller.pointing_mode=0 --set Controller.azimuth_demand_input=0 --set AzimuthDrive.initial_azimuth=-3.141592653"
run() { local name=$1; shift; "$A" run examples/azimuth-pure-torque.ssd --fmu-dir "$FMU" "$@" --output "results/$name.csv"; }
run azimuth-pure-torque-k1-tracking $K1 --step 0.1 --output-interval 10
run azimuth-pure-torque-k2-tracking $K2 --step 0.1 --output-interval 10
run azimuth-pure-torque-k1-step $K1 $STEP --stop 60 --step 0.01
run azimuth-pure-torque-k2-step $K2 $STEP --stop 300 --step 0.01
"$A" run examples/azimuth-fans-wheel.ssd --fmu-dir "$FMU" --step 0.05 --output-interval 1 --output results/azimuth-fans-wheel.csv

P() { "$A" plot "$@"; }
H=0.000277777778
P results/azimuth-pure-torque-k1-tracking.csv --y Controller.azimuth_error_deg --x-scale $H --xlabel "time (h after sunrise)" --ylabel "tracking error (deg)" --title "Pure torque, K = [13.75e6, 75.5e6]: tracking error, midsummer limit condition (Fig 4.22)" -o results/azimuth-pure-torque-k1-tracking.png
P results/azimuth-pure-torque-k2-tracking.csv --y Controller.azimuth_error_deg --x-scale $H --xlabel "time (h after sunrise)" --ylabel "tracking error (deg)" --title "Pure torque, K = [13e6, 306e6], 71.5 kN m: midsummer limit condition (Fig 4.27)" -o results/azimuth-pure-torque-k2-tracking.png
P results/azimuth-pure-torque-k1-step.csv --y Controller.azimuth_error_deg --xlabel "time (s)" --ylabel "error (deg)" --title "Pure torque, K = [13.75e6, 75.5e6]: 180 deg step (Fig 4.23)" -o results/azimuth-pure-torque-k1-step.png
P results/azimuth-pure-torque-k2-step.csv --y Controller.azimuth_error_deg --xlabel "time (s)" --ylabel "error (deg)" --title "Pure torque, K = [13e6, 306e6], 71.5 kN m: 180 deg step (Fig 4.28)" -o results/azimuth-pure-torque-k2-step.png
P results/azimuth-fans-wheel.csv --y Controller.azimuth_error_deg --y Controller.pointing_error_deg --x-scale $H --xlabel "time (h after sunrise)" --ylabel "deg" --title "Fans + wheel: azimuth in the midsummer limit condition from 180 deg (Figs 4.37-4.38)" -o results/azimuth-fans-wheel-error.png
P results/azimuth-fans-wheel.csv --y AzimuthDrive.wheel_speed --y-scale 9.5492966 --x-scale $H --xlabel "time (h after sunrise)" --ylabel "wheel speed (rpm)" --title "Fans + wheel: reaction wheel (Fig 4.42)" -o results/azimuth-fans-wheel-wheel.png
P results/azimuth-fans-wheel.csv --y AzimuthDrive.fan1_speed --y AzimuthDrive.fan2_speed --y-scale 9.5492966 --x-scale $H --xlabel "time (h after sunrise)" --ylabel "fan speed (rpm)" --title "Fans + wheel: fans (Fig 4.43)" -o results/azimuth-fans-wheel-fans.png
echo "wrote results/azimuth-*.csv, results/azimuth-*.png"
