#!/usr/bin/env bash
# Whole-aerostat speed:
#  1. the full midsummer day (examples/aerostat-midsummer.ssd, 7 FMUs, 03:30-20:50 UTC) with the scenario's
#     multirate steps (base 0.05 s: Atmosphere, Controller, drives; SolarArray and static Tether 1 s; Thermal 20 s),
#     CSV every 5 s, Gauss-Seidel, and the same with 2 Jacobi threads;
#  2. aerostat against fmpy's SSP loop on the same system, window and single step (target/ssp/aerostat-midsummer.ssp,
#     sunrise window 1650-1950 s, h = 0.05 s, Jacobi), both timed by one Python process in one run.
# Prints markdown rows for BENCHMARKS.md. Honours CARGO_TARGET_DIR; PYTHON (default .venv/bin/python, created as
# scripts/test-all.sh does if missing). Usage: scripts/bench-system.sh [--no-build]
source "$(dirname "$0")/lib.sh"
aerostat_build "$@"
aerostat_python
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
RATES=(--step 0.05 --component-step SolarArray=1 --component-step Tether=1 --component-step Thermal=20 --output-interval 5)
wall() { /usr/bin/time -f "%e %M" "$@" 2>&1 >/dev/null | tail -1; }
read -r w1 m1 < <(wall "$A" run examples/aerostat-midsummer.ssd --fmu-dir "$T/fmu" "${RATES[@]}" --output "$OUT/day.csv")
read -r w2 m2 < <(wall "$A" run examples/aerostat-midsummer.ssd --fmu-dir "$T/fmu" "${RATES[@]}" --algorithm jacobi --threads 2 --output "$OUT/day-j.csv")
load=$(cut -d' ' -f1-3 /proc/loadavg)
echo "| $(date +%F) | full midsummer day, 7 FMUs, 1 224 000 base steps of 0.05 s (SolarArray/Tether 1 s, Thermal 20 s), CSV every 5 s, Gauss-Seidel | ${w1} s wall, $((m1 / 1024)) MB max RSS (load $load) |"
echo "| $(date +%F) | same, Jacobi, 2 threads | ${w2} s wall, $((m2 / 1024)) MB max RSS |"
CARGO_TARGET_DIR="$T" "$PY" - "$A" "$T/ssp/aerostat-midsummer.ssp" "$OUT" <<'PY'
import copy, csv, os, subprocess, sys, time
import fmpy.ssp.simulation as fsim
from fmpy.ssp.ssd import read_ssd
aerostat, ssp, out = sys.argv[1:4]
start, stop, h = 1650.0, 1950.0, 0.05
t0 = time.perf_counter()
subprocess.run([aerostat, "run", ssp, "--start", str(start), "--stop", str(stop), "--step", str(h), "--algorithm", "jacobi",
                "--output", f"{out}/w.csv"], check=True, capture_output=True)
t_aero = time.perf_counter() - t0
rows = list(csv.DictReader(open(f"{out}/w.csv")))
ssd = read_ssd(ssp)
sys.path.insert(0, "tests/python")
import interop   # the component bindings as fmpy's parameter_set, typed
params = interop.parameter_set(ssd, {f"{c.endElement}.{c.endConnector}": float(rows[0][f"{c.startElement}.{c.startConnector}"])
                                     for c in ssd.system.connections})   # initialized inputs, as tests/python/test_system.py
orig = fsim.instantiate_fmu
def inst(component, *a, **k):
    orig(component, *a, **k)
    for con in component.connectors:
        con.value = fsim.get_value(component, con.name)
fsim.instantiate_fmu = inst
t0 = time.perf_counter()
fsim.simulate_ssp(ssp, start_time=start, stop_time=stop, step_size=h, parameter_set=params)
t_fmpy = time.perf_counter() - t0
n = int(round((stop - start) / h))
print(f"| {time.strftime('%F')} | aerostat vs fmpy SSP loop, aerostat-midsummer.ssp (7 FMUs, Thermal 300 elements), {start:g}-{stop:g} s, "
      f"single step h = {h} s ({n} steps), Jacobi, same process run | aerostat {t_aero:.2f} s, fmpy {t_fmpy:.2f} s wall: "
      f"fmpy / aerostat = {t_fmpy / t_aero:.1f} |")
PY
