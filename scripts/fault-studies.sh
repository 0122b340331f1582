#!/usr/bin/env bash
# Fault studies the thesis never ran (README "Fault studies"): the fault-free midsummer day
# (examples/studies/faults-baseline.toml) and each examples/studies/faults-*.toml, whose events are
# in examples/scenarios/. Each study is one full-day case (03:30-20:50 UTC, ~5 CPU-s); results in
# results/studies/<name>/cases.csv, the comparison table on stdout and in results/fault-studies.md.
# Usage: scripts/fault-studies.sh [--no-build] [--table-only]
source "$(dirname "$0")/lib.sh"
aerostat_build "$@"
studies=(baseline fan-fails-at-noon elevation-motor-lost valve-stuck-closed valve-stuck-open tether-reel-in
  limit-baseline limit-fan-fails-at-noon)
[[ " $* " == *" --table-only "* ]] || for s in "${studies[@]}"; do
  AEROSTAT_FMU_DIR="$(cd "$FMU" && pwd)" "$A" study run "examples/studies/faults-$s.toml" --force --quiet --out "results/studies/faults-$s" >&2
done
python3 - "${studies[@]}" <<'PY' | tee results/fault-studies.md
import csv, sys
cols = [("pointing_error_max_deg", "pointing error max (°)", 3), ("pointing_error_rms_deg", "RMS (°)", 4),
        ("wheel_unloading_s", "wheel unloading (s)", 0), ("wheel_unloadings", "unloadings", 0),
        ("superpressure_min_pa", "super-pressure min (Pa)", 0), ("superpressure_max_pa", "max (Pa)", 0),
        ("superpressure_max_afternoon_pa", "max after 12:00 (Pa)", 0),
        ("azimuth_energy_mj", "azimuth energy (MJ)", 3), ("elevation_energy_mj", "elevation energy (MJ)", 3),
        ("array_energy_mwh", "array energy (MWh)", 3)]
print("| study | " + " | ".join(c[1] for c in cols) + " |")
print("|---|" + "---|" * len(cols))
for s in sys.argv[1:]:
    with open(f"results/studies/faults-{s}/cases.csv") as f:
        row = next(csv.DictReader(f))
    cells = []
    for k, _, d in cols:
        v = row.get(k, "")
        cells.append(f"{float(v):.{d}f}" if v not in ("", "NaN", "nan") else (row.get("error") or "—")[:60])
    print(f"| {s} | " + " | ".join(cells) + " |")
PY
