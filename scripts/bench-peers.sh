#!/usr/bin/env bash
# aerostat side by side with two other co-simulation masters on the same packaged SSPs and steps:
#   ecos  - the C++ engine of the PyPI package ecospy (its `ecos simulate` CLI, --noCsv --noParallel)
#   fmpy  - fmpy's SSP loop `fmpy.ssp.simulation.simulate_ssp` (Python)
# Cases:
#   1. target/ssp/elevation-step.ssp (Controller + ElevationDrive), 0-1000 s, 10^6 steps of 1 ms;
#   2. target/ssp/aerostat-midsummer.ssp (7 FMUs), the 300 s sunrise window 1650-1950 s at 0.05 s; aerostat
#      also at its multirate settings (SolarArray and Tether 1 s, Thermal 20 s: the settings whose
#      agreement with single rate tests/tests/system.rs checks);
#   3. the full midsummer day as scripts/aerostat-midsummer.sh runs it (aerostat only).
# Every figure is a whole process (/usr/bin/time: wall, and CPU = user + sys), RUNS paired rounds (default 2,
# the tools alternating within a round); ratios are peer / aerostat of the medians. Installs fmpy and ecospy into
# the project venv .venv (tests/python/requirements.txt); ecospy's engine needs Debian's libtbb12, installed with
# apt-get when run as root (else reported as skipped, and the ecos rows say so).
# Honours CARGO_TARGET_DIR, RUNS. Usage: scripts/bench-peers.sh [--no-build]
source "$(dirname "$0")/lib.sh"
RUNS="${RUNS:-2}"
aerostat_build "$@"
aerostat_python
# fmpy and ecospy must be there even in an older venv
"$PY" -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

# ecos: the engine binary shipped in the wheel (installed without its executable bit)
ECOS_NOTE=""
if ! ldconfig -p | grep -q 'libtbb\.so\.12'; then
  if [[ "$(id -u)" == 0 ]]; then
    apt-get install -y -qq libtbb12 >/dev/null
  else
    ECOS_NOTE="skipped: libtbb12 missing and not root (apt-get install libtbb12)"
  fi
fi
ECOS_SRC="$("$PY" -c 'import ecospy, os; print(os.path.join(os.path.dirname(ecospy.__file__), "binaries", "ecos"))')"
ECOS="$OUT/ecos"
cp "$ECOS_SRC" "$ECOS"
chmod +x "$ECOS"
if [[ -z "$ECOS_NOTE" ]] && ! "$ECOS" --version >/dev/null 2>&1; then
  ECOS_NOTE="skipped: $ECOS_SRC does not run here"
fi
ECOSPY_VERSION="$("$PY" -c 'import importlib.metadata as m; print(m.version("ecospy"))')"
FMPY_VERSION="$("$PY" -c 'import importlib.metadata as m; print(m.version("fmpy"))')"

# fmpy's SSP loop needs the system's Boolean parameters as bools and the inputs initialised from the first row
# of an aerostat run (as tests/python/test_system.py does); the script runs one simulation and exits.
cat > "$OUT/fmpy_ssp.py" <<'PY'
import copy, csv, sys
import fmpy.ssp.simulation as fsim
from fmpy.ssp.ssd import read_ssd
ssp, start, stop, h, first_rows = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
row = next(csv.DictReader(open(first_rows)))
ssd = read_ssd(ssp)
bindings = ssd.system.parameterBindings
params = copy.deepcopy(bindings[0].parameterValues[0]) if bindings else None
if params is not None:
    for q in params.parameters:
        if q.type == "Boolean":
            q.value = str(q.value).strip().lower() in ("true", "1")
    template = next(q for q in params.parameters if q.type == "Real")
    for c in ssd.system.connections:
        q = copy.copy(template)
        q.name = f"{c.endElement}.{c.endConnector}"
        q.value = float(row[f"{c.startElement}.{c.startConnector}"])
        params.parameters.append(q)
orig = fsim.instantiate_fmu
def instantiate(component, *a, **k):
    orig(component, *a, **k)
    for con in component.connectors:
        con.value = fsim.get_value(component, con.name)
fsim.instantiate_fmu = instantiate
fsim.simulate_ssp(ssp, start_time=start, stop_time=stop, step_size=h, parameter_set=params)
PY

# measure NAME CMD...: one whole-process run, appends "wall cpu" to $OUT/NAME
measure() {
  local name="$1"; shift
  if /usr/bin/time -o "$OUT/time" -f "%e %U %S" "$@" >/dev/null 2>"$OUT/err.log"; then
    awk '{ printf "%s %.2f\n", $1, $2 + $3 }' "$OUT/time" >> "$OUT/$name"
  else
    echo "$name failed: $(tail -3 "$OUT/err.log")" >&2
  fi
}
# median / range of column C (1 wall, 2 cpu) of $OUT/NAME ("nan" when it has no runs)
median() {
  [[ -s "$OUT/$1" ]] || { echo nan; return; }
  sort -g -k"$2" "$OUT/$1" | awk -v c="$2" '{v[NR]=$c} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'
}
range() { sort -g -k"$2" "$OUT/$1" | awk -v c="$2" '{v[NR]=$c} END {printf "%s-%s", v[1], v[NR]}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "nan" || b == "nan" || b == 0) print "-"; else printf "%.2f", a / b }'; }

ES="$T/ssp/elevation-step.ssp"
MS="$T/ssp/aerostat-midsummer.ssp"
MULTI=(--component-step SolarArray=1 --component-step Tether=1 --component-step Thermal=20)
# first rows (initialised outputs) for fmpy's inputs
"$A" run "$ES" --start 0 --stop 0.001 --step 0.001 --output "$OUT/es0.csv" >/dev/null
"$A" run "$MS" --start 1650 --stop 1650.05 --step 0.05 --output "$OUT/ms0.csv" >/dev/null
for r in $(seq "$RUNS"); do
  echo "round $r/$RUNS" >&2
  measure es-aerostat "$A" run "$ES" --start 0 --stop 1000 --step 0.001 --output-interval 1000 --output "$OUT/es.csv"
  [[ -z "$ECOS_NOTE" ]] && measure es-ecos "$ECOS" simulate --path "$ES" --startTime 0 --stopTime 1000 --stepSize 0.001 --noCsv --noParallel -l err
  measure es-fmpy "$PY" "$OUT/fmpy_ssp.py" "$ES" 0 1000 0.001 "$OUT/es0.csv"
  measure ms-aerostat "$A" run "$MS" --start 1650 --stop 1950 --step 0.05 --output-interval 300 --output "$OUT/ms.csv"
  measure ms-aerostat-multi "$A" run "$MS" --start 1650 --stop 1950 --step 0.05 "${MULTI[@]}" --output-interval 300 --output "$OUT/msm.csv"
  [[ -z "$ECOS_NOTE" ]] && measure ms-ecos "$ECOS" simulate --path "$MS" --startTime 1650 --stopTime 1950 --stepSize 0.05 --noCsv --noParallel -l err
  measure ms-fmpy "$PY" "$OUT/fmpy_ssp.py" "$MS" 1650 1950 0.05 "$OUT/ms0.csv"
done
measure day-aerostat "$A" run examples/aerostat-midsummer.ssd --fmu-dir "$T/fmu" --step 0.05 "${MULTI[@]}" \
  --output-interval 1 --output "$OUT/day.csv"

# ecos reads parameter bindings on components only: say where the midsummer SSP has them
PARAM_NOTE=$("$PY" - "$MS" <<'PY'
import sys, zipfile, xml.etree.ElementTree as ET
ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
root = ET.fromstring(zipfile.ZipFile(sys.argv[1]).read("SystemStructure.ssd"))
system = root.find("ssd:System", ns)
on_system = system.find("ssd:ParameterBindings", ns) is not None
on_components = any(c.find("ssd:ParameterBindings", ns) is not None for c in system.iter("{%s}Component" % ns["ssd"]))
print("parameter bindings on the components" if on_components and not on_system else
      "parameter bindings on the system element: ecos applies none of them (it runs the FMUs' defaults)" if on_system and not on_components else
      "parameter bindings on the system and on components")
PY
)

row() { # case tool file [note when not run]
  local a="$1-aerostat" f="$3"
  if [[ ! -s "$OUT/$f" ]]; then echo "| $1 | $2 | ${4:-not run} | | | |"; return; fi
  local w c
  w=$(median "$f" 1); c=$(median "$f" 2)
  echo "| $1 | $2 | $w ($(range "$f" 1)) | $c ($(range "$f" 2)) | $(ratio "$w" "$(median "$a" 1)") | $(ratio "$c" "$(median "$a" 2)") |"
}
load=$(cut -d' ' -f1-3 /proc/loadavg)
echo
echo "$(date +%F), $RUNS paired rounds, load average $load; ecospy $ECOSPY_VERSION, fmpy $FMPY_VERSION; midsummer SSP: $PARAM_NOTE"
echo
echo "| case | tool | wall s, median (range) | CPU s (user+sys), median (range) | wall / aerostat | CPU / aerostat |"
echo "|---|---|---|---|---|---|"
row es "aerostat" es-aerostat
row es "ecos --noCsv --noParallel" es-ecos "$ECOS_NOTE"
row es "fmpy simulate_ssp" es-fmpy
row ms "aerostat, single rate 0.05 s" ms-aerostat
row ms "aerostat, multirate (SolarArray/Tether 1 s, Thermal 20 s)" ms-aerostat-multi
row ms "ecos --noCsv --noParallel, 0.05 s" ms-ecos "$ECOS_NOTE"
row ms "fmpy simulate_ssp, 0.05 s" ms-fmpy
echo
echo "es: elevation-step.ssp, 0-1000 s, 10^6 steps of 1 ms. ms: aerostat-midsummer.ssp, 1650-1950 s (6000 steps of 0.05 s). Ratios against aerostat single rate; multirate against it:"
echo "ms against aerostat multirate: ecos wall $(ratio "$(median ms-ecos 1)" "$(median ms-aerostat-multi 1)"), CPU $(ratio "$(median ms-ecos 2)" "$(median ms-aerostat-multi 2)"); fmpy wall $(ratio "$(median ms-fmpy 1)" "$(median ms-aerostat-multi 1)"), CPU $(ratio "$(median ms-fmpy 2)" "$(median ms-aerostat-multi 2)")"
read -r dw dc < "$OUT/day-aerostat" || { dw=nan; dc=nan; }
echo "full midsummer day as scripts/aerostat-midsummer.sh runs it (aerostat-midsummer.ssd, 1 224 000 base steps, CSV every 1 s): $dw s wall, **$dc CPU-s**"
