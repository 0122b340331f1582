#!/usr/bin/env bash
# Builds and packages the FMUs, then runs a scenario with the aerostat master and plots it.
# Usage: scripts/run-scenario.sh [name] [extra aerostat run args]   (default: elevation-step)
name="${1:-elevation-step}"; shift || true
source "$(dirname "$0")/lib.sh"
aerostat_build
$A run "examples/$name.ssd" --fmu-dir "$FMU" --step 0.01 --output "results/$name.csv" "$@"
case "$name" in
  elevation-step)
    $A plot "results/$name.csv" --y Controller.elevation_error_deg --label "elevation error" \
      --title "90 deg elevation step, 48 V saturation (thesis Fig 4.18)" --xlabel "time (s)" --ylabel "error (deg)" \
      --output "results/$name.png"
    python3 - "results/$name.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
t = [float(r["time"]) for r in rows]
e = [float(r["Controller.elevation_error_deg"]) for r in rows]
v = [float(r["Controller.elevation_voltage"]) for r in rows]
last = max(i for i, x in enumerate(e) if abs(x) > 1.81)
print(f"settling time to within 1.81 deg: {t[last + 1]:.2f} s; largest overshoot: {max(0.0, -min(e)):.2e} deg; "
      f"peak command {max(v):.1f} V; final error {e[-1]:.2e} deg")
PY
    ;;
esac
