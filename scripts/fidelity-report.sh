#!/usr/bin/env bash
# Radiation-model fidelity report: the thesis' model against the exact one, side by side.
#
#   scripts/fidelity-report.sh [--no-build] [--quick] [--reuse]   # writes results/fidelity.md (+ runs in results/fidelity/)
#
# --reuse keeps the runs already in results/fidelity/ (only missing ones are made).
#
# "thesis" = SolarArray.diffuse_model=0 (eq A.17, clipped cosine term), Atmosphere.airmass_model=0 (eq 2.42
# sea-level airmass, Sun set at true elevation 0), Thermal.diffuse_clipping=true, Controller.sun_min_elevation=0;
# "exact" = the defaults (isotropic view factors; slant path from 6 km, beam to the horizon dip, scaled by the
# visible solar disc; tracking while the upper limb is above the 6 km horizon).
# Sections: Table 3.1 (examples/solar-midsummer.ssd), the annual study (examples/annual-energy.ssd, 365 days;
# --quick: 4 days), the coupled midsummer day (examples/aerostat-midsummer.ssd, 03:30-21:40 UTC so that the
# 6 km sunset is inside), sunrise/sunset from 6 km, the reflected-irradiance albedo and the gust bound.
# Honours CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
T="${CARGO_TARGET_DIR:-target}"
BUILD=1; DAYS=(); REUSE=0
for a in "$@"; do
  case "$a" in
    --no-build) BUILD=0 ;;
    --quick) DAYS=(--days 80,172,266,355) ;;
    --reuse) REUSE=1 ;;
  esac
done
# true if the run producing $1 must be made
need() { [[ $REUSE == 0 || ! -s "$1" ]]; }
if [[ $BUILD == 1 ]]; then
  cargo xtask package >/dev/null
  cargo build --release --quiet -p aerostat-master -p annual-energy
  cargo build --release --quiet -p solar-array-fmu --example fidelity
  cargo build --release --quiet -p atmosphere --example sun_from_altitude
  cargo build --release --quiet -p tether --example gust_bound
fi
A="$T/release/aerostat"
OUT=results/fidelity
mkdir -p "$OUT"
THESIS_SETS=(--set SolarArray.diffuse_model=0 --set Atmosphere.airmass_model=0 --set Thermal.diffuse_clipping=true --set Controller.sun_min_elevation=0)
EXACT_SETS=(--set SolarArray.diffuse_model=1 --set Atmosphere.airmass_model=1)
RATES=(--step 0.05 --component-step SolarArray=1 --component-step Tether=1 --component-step Thermal=20)

echo "Table 3.1 ..." >&2
TABLE31=$(cargo run --release --quiet -p solar-array-fmu --example fidelity -- --fmu-dir "$T/fmu")

echo "annual study ..." >&2
need "$OUT/annual-thesis/annual-energy.md" && "$T/release/annual-energy" --fmu-dir "$T/fmu" --out-dir "$OUT/annual-thesis" "${DAYS[@]}" \
  --set Tracking.diffuse_model=0 --set Vertical.diffuse_model=0 --set Atmosphere.airmass_model=0 >/dev/null
need "$OUT/annual-exact/annual-energy.md" && "$T/release/annual-energy" --fmu-dir "$T/fmu" --out-dir "$OUT/annual-exact" "${DAYS[@]}" \
  --set Tracking.diffuse_model=1 --set Vertical.diffuse_model=1 --set Atmosphere.airmass_model=1 >/dev/null

echo "coupled midsummer day (two runs) ..." >&2
need "$OUT/midsummer-thesis.csv" && "$A" run examples/aerostat-midsummer.ssd --fmu-dir "$T/fmu" "${RATES[@]}" --stop 65400 "${THESIS_SETS[@]}" \
  --output-interval 5 --output "$OUT/midsummer-thesis.csv" >/dev/null
need "$OUT/midsummer-exact.csv" && "$A" run examples/aerostat-midsummer.ssd --fmu-dir "$T/fmu" "${RATES[@]}" --stop 65400 "${EXACT_SETS[@]}" \
  --output-interval 5 --output "$OUT/midsummer-exact.csv" >/dev/null

echo "whole-system gust (300 s rise as in the scenario, 24.4 s rise as Table 4.2 implies) ..." >&2
GUST_RUN=(--step 0.05 --component-step Tether=0.1 --component-step SolarArray=1 --component-step Thermal=20 --output-interval 0.5)
need "$OUT/gust-300s.csv" && "$A" run examples/aerostat-gust.ssd --fmu-dir "$T/fmu" "${GUST_RUN[@]}" --output "$OUT/gust-300s.csv" >/dev/null
need "$OUT/gust-24s.csv" && "$A" run examples/aerostat-gust.ssd --fmu-dir "$T/fmu" "${GUST_RUN[@]}" \
  --set Tether.gust_rise=24.4 --set Tether.gust_fall=24.4 --set Tether.gust_onset=1775.6 --output "$OUT/gust-24s.csv" >/dev/null

echo "sunrise/sunset, gust bound ..." >&2
SUN=$(cargo run --release --quiet -p atmosphere --example sun_from_altitude)
GUST=$(cargo run --release --quiet -p tether --example gust_bound)
ALBEDO=$(cargo test --release --quiet -p atmosphere --lib effective_albedo -- --nocapture 2>&1 | grep "effective albedo" || true)

python3 - "$OUT" "$TABLE31" "$SUN" "$GUST" "$ALBEDO" > results/fidelity.md <<'PY'
import csv, sys, re
out, table31, sun, gust, albedo = sys.argv[1:6]
START = 3.5 * 3600

def load(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        cols = {h: [] for h in head}
        for row in r:
            for h, v in zip(head, row):
                try:
                    cols[h].append(float(v))
                except ValueError:
                    cols[h].append(float("nan"))
    return cols

def hm(t):
    s = int(round(t + START))
    return f"{s // 3600:02d}:{(s // 60) % 60:02d}"

def annual(path):
    txt = open(path + "/annual-energy.md").read()
    m = re.search(r"\| (annual energy|total energy over the \d+ days) \| \*\*([\d.]+) MWh\*\* \| \*\*([\d.]+) MWh\*\* \| \*\*([\d.]+)\*\*", txt)
    n = re.search(r"^(\d+) days of", txt, re.M)
    p = re.search(r"largest peak power \| ([\d.]+) kW[^|]*\| ([\d.]+) kW", txt)
    g = m.groups()
    return (n.group(1) if n else "365", g[1], g[2], g[3]), p.groups()

def day(path):
    c = load(path)
    t = c["time"]
    def rng(name):
        v = [x for x in c[name] if x == x]
        i, j = v.index(min(v)), v.index(max(v))
        return min(v), hm(t[i]), max(v), hm(t[j])
    p = c["SolarArray.total_power"]
    jumps = max(abs(p[k + 12] - p[k]) for k in range(len(p) - 12))  # 60 s at 5 s rows
    e = sum(0.5 * (t[k + 1] - t[k]) * (p[k] + p[k + 1]) for k in range(len(t) - 1)) / 3.6e6
    return {k: rng(n) for k, n in [("sp", "Thermal.superpressure"), ("tg", "Thermal.gas_temperature"),
                                   ("tc", "Thermal.cell_temperature_max"), ("pw", "SolarArray.total_power")]}, jumps, e

print("# Fidelity report: the thesis' radiation model against the exact one\n")
print("Made by `scripts/fidelity-report.sh`. **thesis** = eq A.17 diffuse model (`SolarArray.diffuse_model = 0`, "
      "`Thermal.diffuse_clipping = true`), eq 2.42 sea-level airmass (`Atmosphere.airmass_model = 0`, Sun set at true "
      "elevation 0, `Controller.sun_min_elevation = 0`); **exact** = the defaults: isotropic view factors (eq 3.12 unclipped) and the "
      "slant-path airmass from 6 km (beam to the horizon dip, scaled by the visible solar disc; tracking while the upper "
      "limb is above the 6 km horizon). Albedo 0.2 in both. Nothing is fitted.\n")
print("## Table 3.1 (21 June 2026, 6 km, perfect tracking with a constant elevation error, 60 s)\n")
print(table31 + "\n")
print("## Annual study (thesis 4.2, Fig 4.1: Sun-tracking vs vertical-facing cap)\n")
(nt, tt, vt, rt), (tp, vp) = annual(out + "/annual-thesis")
(nx, tx, vx, rx), (xp, xv) = annual(out + "/annual-exact")
print("| model | days | tracking MWh | vertical MWh | ratio | largest peak tracking / vertical kW |")
print("|---|---|---|---|---|---|")
print(f"| thesis | {nt} | {tt} | {vt} | {rt} | {tp} / {vp} |")
print(f"| exact | {nx} | {tx} | {vx} | {rx} | {xp} / {xv} |\n")
print("## Coupled midsummer day (examples/aerostat-midsummer.ssd, 7 FMUs, 03:30-21:40 UTC)\n")
rows = []
for name in ["thesis", "exact"]:
    r, j, e = day(f"{out}/midsummer-{name}.csv")
    rows.append((name, r, j, e))
print("Thermal computes its own absorbed and converted power with the same diffuse law as the SolarArray "
      "(`solar::diffuse::element_irradiance`): A.17's clipping (`Thermal.diffuse_clipping = true`) in the thesis run, the exact "
      "view factors in the exact run; the Sun model (sunrise/sunset from 6 km) differs between the runs as well.\n")
print("| model | super-pressure min (time) / max (time), Pa | gas temperature min / max, K | max cell temperature, K | array energy, kWh | largest power change in 60 s, kW |")
print("|---|---|---|---|---|---|")
for name, r, j, e in rows:
    sp, tg, tc = r["sp"], r["tg"], r["tc"]
    print(f"| {name} | {sp[0]:.0f} ({sp[1]}) / {sp[2]:.0f} ({sp[3]}) | {tg[0]:.2f} ({tg[1]}) / {tg[2]:.2f} ({tg[3]}) | {tc[2]:.1f} ({tc[3]}) | {e:.0f} | {j/1e3:.1f} |")
print()
print("## Sunrise and sunset from 6 km (21 June 2026, 50.93° N 1.40° W)\n")
print(sun + "\n")
print("## Reflected irradiance\n")
print("Midsummer noon at 6 km (Table 5.4 conditions): " + (albedo.strip() or "(run `cargo test -p atmosphere --lib effective_albedo -- --nocapture`)") +
      ". The thesis' I_R = 17.42 W/m² corresponds to that effective albedo; `Atmosphere.albedo` and `Atmosphere.multiple_reflection` set the term.\n")
print("## Gust response (Fig 4.50, Table 4.2)\n")
print(gust + "\n")
print("Whole system (examples/aerostat-gust.ssd, 7 FMUs, exact radiation model; gust peak at solar noon):\n")
print("| gust (10.5 m/s, 1 − cos) | largest pointing error, deg | largest tether-top inclination rate (1 s), °/s | largest azimuth / elevation actuation rate (1 s), °/s | inclination range, deg |")
print("|---|---|---|---|---|")
import math
for label, f in [("300 s rise and fall (scenario)", "gust-300s"), ("24.4 s rise and fall (Table 4.2's rate, inertia-free reading)", "gust-24s")]:
    c = load(f"{out}/{f}.csv")
    t = c["time"]
    def rate(name, scale=1.0):
        v = c.get(name)
        if v is None:
            return float("nan")
        return max(abs(v[k + 2] - v[k]) / (t[k + 2] - t[k]) for k in range(len(v) - 2)) * scale
    inc = c["Tether.inclination_deg"]
    pe = max(x for x in c["Controller.pointing_error_deg"] if x == x)
    print(f"| {label} | {pe:.2f} | {rate('Tether.inclination_deg'):.3f} | {rate('AzimuthDrive.azimuth', 180 / math.pi):.3f} / {rate('ElevationDrive.angle', 180 / math.pi):.3f} | {min(inc):.2f}–{max(inc):.2f} |")
print()
PY
cat results/fidelity.md
