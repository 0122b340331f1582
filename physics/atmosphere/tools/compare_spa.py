#!/usr/bin/env python3
"""Compare this crate's PSA Sun position with NREL SPA (pvlib.solarposition.spa_python).

Usage (from the workspace root, with pvlib in a private venv):
    python3 -m venv /tmp/venv-atm && /tmp/venv-atm/bin/pip install pvlib
    /tmp/venv-atm/bin/python physics/atmosphere/tools/compare_spa.py [YEAR LAT LON ALG ALT_M]

ALG: 2020 (PSA, default), 2001 (PSA 2001 coefficients), psac (corrected PSA), spa (this
crate's NREL SPA, full evaluation), spa-interp (SPA through `Environment`, as the FMU).

Hourly samples over the whole year; only hours with the Sun up (SPA true
elevation > 0) count. Compares topocentric *true* zenith (pvlib's `zenith`,
no refraction — PSA has none) and azimuth. Prints max/RMS errors in degrees.
Nothing generated here is used as a test oracle.
"""
import io
import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pvlib

year = int(sys.argv[1]) if len(sys.argv) > 1 else 2026
lat = float(sys.argv[2]) if len(sys.argv) > 2 else 50.93
lon = float(sys.argv[3]) if len(sys.argv) > 3 else -1.40
coeffs = sys.argv[4] if len(sys.argv) > 4 else "2020"
alt = float(sys.argv[5]) if len(sys.argv) > 5 else 0.0
# Delta T = TT - UT1: about 69.2 s in 2025-2026 (IERS Bulletin A); pvlib default is 67 s.
delta_t = float(os.environ.get("DELTA_T", "69.2"))

env = dict(os.environ)
env.setdefault("CARGO_TARGET_DIR", "/work/target-atmosphere")
out = subprocess.run(
    ["cargo", "run", "-q", "--release", "-p", "atmosphere", "--example", "sun_table", "--",
     str(year), str(lat), str(lon), coeffs, str(alt), str(delta_t)],
    check=True, capture_output=True, text=True, env=env).stdout
psa = pd.read_csv(io.StringIO(out))
times = pd.to_datetime(psa["unix_s"].round().astype("int64"), unit="s", utc=True)
spa = pvlib.solarposition.spa_python(times, lat, lon, altitude=alt, delta_t=delta_t)
up = (spa["elevation"].values > 0)
dz = psa["zenith_deg"].values - spa["zenith"].values
da = (psa["azimuth_deg"].values - spa["azimuth"].values + 180.0) % 360.0 - 180.0
# angular separation of the two Sun vectors
def vec(z, a):
    z, a = np.radians(z), np.radians(a)
    return np.stack([np.sin(z) * np.cos(a), np.sin(z) * np.sin(a), np.cos(z)], axis=1)
sep = np.degrees(np.arccos(np.clip(np.sum(vec(psa["zenith_deg"].values, psa["azimuth_deg"].values)
                                       * vec(spa["zenith"].values, spa["azimuth"].values), axis=1), -1, 1)))
print(f"{coeffs} vs NREL SPA (pvlib {pvlib.__version__}, delta_t={delta_t} s), "
      f"{year}, lat {lat}, lon {lon}: {up.sum()} hourly samples with the Sun up")
print(f"  zenith   max |err| = {np.abs(dz[up]).max():.3g} deg, rms = {np.sqrt(np.mean(dz[up]**2)):.3g} deg")
print(f"  azimuth  max |err| = {np.abs(da[up]).max():.3g} deg, rms = {np.sqrt(np.mean(da[up]**2)):.3g} deg")
print(f"  azimuth x sin(zenith) max |err| = {np.abs(da[up] * np.sin(np.radians(spa['zenith'].values[up]))).max():.3g} deg")
print(f"  angular separation max = {sep[up].max():.3g} deg")
