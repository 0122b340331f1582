#!/usr/bin/env bash
# Key figures of the whole-aerostat scenarios, computed from their CSVs (Python stdlib only):
#   scripts/aerostat-summary.sh midsummer results/aerostat-midsummer.csv [results/aerostat-midsummer-uncoupled.csv] > summary.md
#   scripts/aerostat-summary.sh limit     results/aerostat-limit.csv
#   scripts/aerostat-summary.sh gust      results/aerostat-gust.csv
# START_UTC (seconds after midnight UTC of t = 0) defaults to the scenario's start time.
set -euo pipefail
exec python3 - "$@" <<'PY'
import csv, math, sys

kind, paths = sys.argv[1], sys.argv[2:]
START = {"midsummer": 3.5 * 3600, "limit": 3.5 * 3600, "gust": 11 * 3600 + 37 * 60 + 25}[kind]
TOL = 1.81  # deg, the tracking tolerance of 4.4 / Fig 4.50

def load(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        cols = {h: [] for h in head}
        for row in r:
            for h, v in zip(head, row):
                cols[h].append(float(v))
    return cols

def utc(t):
    s = round(START + t)
    return f"{s // 3600:02d}:{s // 60 % 60:02d}:{s % 60:02d}"

def integral(t, y):
    return sum(0.5 * (y[i] + y[i + 1]) * (t[i + 1] - t[i]) for i in range(len(t) - 1))

def tracking_figures(c):
    t, e, act = c["time"], c["Controller.pointing_error_deg"], c["Controller.tracking_active"]
    i0 = next(i for i, a in enumerate(act) if a > 0.5)
    ia = next(i for i in range(i0, len(t)) if e[i] < TOL)
    iend = max(i for i, a in enumerate(act) if a > 0.5)
    i10 = next(i for i in range(ia, len(t)) if t[i] >= t[ia] + 600)
    imax = max(range(i10, iend + 1), key=lambda i: e[i])
    over = [i for i in range(i10, iend + 1) if e[i] > TOL]
    out = [
        ("tracking starts (Sun above the horizon)", f"{utc(t[i0])} UTC (t = {t[i0]:.0f} s), pointing error {e[i0]:.1f}°"),
        ("Sun acquired (pointing error < 1.81°)", f"{utc(t[ia])} UTC, {t[ia] - t[i0]:.0f} s after tracking starts"),
        ("maximum pointing error, 10 min after acquisition to sunset", f"**{e[imax]:.3f}°** at {utc(t[imax])} UTC"),
        ("time above 1.81° after acquisition + 10 min", f"{len(over) * (t[1] - t[0]):.0f} s" + (f" ({utc(t[over[0]])}–{utc(t[over[-1]])} UTC)" if over else "")),
    ]
    az, w = c["Controller.azimuth_error_deg"], c["AzimuthDrive.wheel_speed"]
    iaz = max(range(i10, iend + 1), key=lambda i: abs(az[i]))
    out.append(("maximum azimuth error after acquisition + 10 min", f"{abs(az[iaz]):.3f}° at {utc(t[iaz])} UTC"))
    rpm = 60 / (2 * math.pi)
    iw = max(range(len(t)), key=lambda i: abs(w[i]))
    out.append(("peak reaction-wheel speed", f"{abs(w[iw]) * rpm:.1f} rpm at {utc(t[iw])} UTC"))
    n = c["AzimuthDrive.unload_count"]
    ups = [i for i in range(1, len(t)) if n[i] > n[i - 1]]
    out.append(("wheel unloadings", f"**{int(n[-1])}**" + (f", {utc(t[ups[0]])}–{utc(t[ups[-1]])} UTC" if ups else "")))
    out.append(("azimuth actuator energy", f"{c['AzimuthDrive.energy'][-1] / 1e6:.2f} MJ"))
    return out

def energy_figures(c, unc):
    t = c["time"]
    rows = []
    e_sa = integral(t, c["SolarArray.total_power"]) / 3.6e6
    rows.append(("daily array energy, SolarArray (with thermal coupling: Thermal's mean cell temperature)", f"**{e_sa:.1f} kWh**"))
    rows.append(("peak array power, SolarArray", f"{max(c['SolarArray.total_power']) / 1e3:.1f} kW"))
    if "Thermal.electrical_power" in c:
        e_th = integral(t, c["Thermal.electrical_power"]) / 3.6e6
        rows.append(("daily converted energy, Thermal (eq 5.42 on the flux the cover glass transmits)", f"{e_th:.1f} kWh (SolarArray / Thermal = {e_sa / e_th:.4f})"))
    if unc is not None:
        e_u = integral(unc["time"], unc["SolarArray.total_power"]) / 3.6e6
        rows.append(("daily array energy without thermal coupling (cells at 298.15 K; aerostat-midsummer-uncoupled)", f"**{e_u:.1f} kWh** (coupled / uncoupled = {e_sa / e_u:.4f})"))
    if "Thermal.superpressure" in c:
        sp = c["Thermal.superpressure"]
        rows.append(("super-pressure range", f"**{min(sp):.1f} … {max(sp):.1f} Pa** (min at {utc(t[sp.index(min(sp))])}, max at {utc(t[sp.index(max(sp))])} UTC)"))
        cm = c["Thermal.cell_temperature_max"]
        im = cm.index(max(cm))
        rows.append(("maximum cell temperature", f"**{cm[im]:.2f} K ({cm[im] - 273.15:.2f} °C)** at {utc(t[im])} UTC; mean-cell max {max(c['Thermal.cell_temperature_mean']):.2f} K"))
        tg = c["Thermal.gas_temperature"]
        rows.append(("helium temperature range", f"{min(tg):.2f} … {max(tg):.2f} K"))
        nb = c["Thermal.net_buoyancy"]
        rows.append(("Thermal net buoyancy (eq 5.69) range", f"{min(nb) / 1e3:.1f} … {max(nb) / 1e3:.1f} kN"))
    ti = c["Tether.inclination_deg"]
    rows.append(("tether top inclination range", f"{min(ti):.3f} … {max(ti):.3f}°; top tension {min(c['Tether.tension_top']) / 1e3:.1f} … {max(c['Tether.tension_top']) / 1e3:.1f} kN"))
    return rows

def gust_figures(c):
    t, e = c["time"], c["Controller.pointing_error_deg"]
    onset = 1500.0
    inc = c["Tether.inclination_deg"]
    ii = max(range(len(t)), key=lambda i: inc[i])
    ip = max(range(len(t)), key=lambda i: e[i] if t[i] >= onset else -1)
    pre = max(e[i] for i in range(len(t)) if 600 <= t[i] < onset)
    over = [i for i in range(len(t)) if t[i] >= onset and e[i] > TOL]
    rows = [("tether inclination before the gust / peak", f"{inc[0]:.3f}° / **{inc[ii]:.3f}° at t = {t[ii]:.0f} s** ({utc(t[ii])} UTC, {t[ii] - 1800:+.0f} s from solar noon)"),
            ("pointing error before the gust (600 s to onset), max", f"{pre:.3f}°"),
            ("peak pointing error in the gust", f"**{e[ip]:.3f}° at t = {t[ip]:.1f} s** ({utc(t[ip])} UTC, {t[ip] - onset:.0f} s after onset)")]
    if over:
        i1, i2 = over[0], over[-1]
        back = t[i2 + 1] if i2 + 1 < len(t) else float("nan")
        rows.append(("pointing error above 1.81°", f"from t = {t[i1]:.1f} s to {t[i2]:.1f} s"))
        rows.append(("time back within 1.81°", f"**t = {back:.1f} s: {back - t[i1]:.1f} s after first exceeding it, {back - t[ip]:.1f} s after the peak, {back - onset:.0f} s after the gust onset**"))
    else:
        rows.append(("time back within 1.81°", "**never left** (pointing error stayed below 1.81°)"))
    az = c["Controller.azimuth_error_deg"]
    rows.append(("peak azimuth error in the gust", f"{max(abs(az[i]) for i in range(len(t)) if t[i] >= onset):.3f}°"))
    w = c["AzimuthDrive.wheel_speed"]
    rows.append(("peak wheel speed / unloadings", f"{max(abs(x) for x in w) * 60 / (2 * math.pi):.1f} rpm / {int(c['AzimuthDrive.unload_count'][-1])}"))
    rows.append(("peak tether top tension", f"{max(c['Tether.tension_top']) / 1e3:.1f} kN"))
    return rows

c = load(paths[0])
if kind in ("midsummer", "limit"):
    rows = tracking_figures(c) + energy_figures(c, load(paths[1]) if len(paths) > 1 else None)
else:
    rows = gust_figures(c)
print(f"## Key figures ({paths[0]}, {len(c['time'])} rows, every {c['time'][1] - c['time'][0]:g} s)\n")
print("| quantity | value |\n|---|---|")
for k, v in rows:
    print(f"| {k} | {v} |")
PY
