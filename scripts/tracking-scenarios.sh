#!/usr/bin/env bash
# Mean-wind tracking scenario (thesis 4.9, Figs 4.46-4.47): sunrise acquisition and a day of tracking
# with the tether fixed at 15.25 deg South. Writes results/tracking-mean-wind.{csv,png}.
# Honours CARGO_TARGET_DIR. Usage: scripts/tracking-scenarios.sh [--no-build]
source "$(dirname "$0")/lib.sh"
aerostat_build "$@"
"$A" run examples/tracking-mean-wind.ssd --fmu-dir "$T/fmu" --step 0.05 --output-interval 1 --output results/tracking-mean-wind.csv
H=0.000277777778
"$A" plot results/tracking-mean-wind.csv --y Controller.pointing_error_deg --x-scale $H --xlabel "time (h after 03:30 UTC)" --ylabel "pointing error (deg)" --title "Mean-wind tracking (tether 15.25 deg South), midsummer (Fig 4.47)" -o results/tracking-mean-wind-error.png
"$A" plot results/tracking-mean-wind.csv --y SolarArray.total_power --y-scale 0.001 --x-scale $H --xlabel "time (h after 03:30 UTC)" --ylabel "array power (kW)" --title "Mean-wind tracking: array power" -o results/tracking-mean-wind-power.png
"$A" plot results/tracking-mean-wind.csv --y Controller.azimuth_demand --y AzimuthDrive.azimuth --y Controller.elevation_demand_used --y ElevationDrive.angle --y-scale 57.2957795 --x-scale $H --xlabel "time (h after 03:30 UTC)" --ylabel "deg" --title "Mean-wind tracking: sunrise step response, demands and actuation angles (Fig 4.46)" -o results/tracking-mean-wind-angles.png
