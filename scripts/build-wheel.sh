#!/usr/bin/env bash
# Builds the Python wheel of the `aerostat` package: the release `aerostat` binary and the
# packaged FMUs and SSPs (cargo xtask package) copied into python/aerostat/data/, the extension
# module aerostat._aerostat (PyO3, abi3) built by maturin, installed from PyPI into .venv.
# Writes $T/wheels/aerostat-*.whl and prints its size and contents.
# Usage: scripts/build-wheel.sh [--no-build]   (--no-build: take the binary, FMUs and SSPs as built)
source "$(dirname "$0")/lib.sh"
aerostat_build "$@"
aerostat_python
"$PY" -m pip install --quiet --disable-pip-version-check "maturin>=1.7,<2"
DATA=python/aerostat/data
rm -rf "$DATA"
mkdir -p "$DATA/fmu" "$DATA/ssp" "$DATA/bin"
cp "$FMU"/*.fmu "$DATA/fmu/"
# The wheel runs on linux64: its .ssp copies keep the linux64 binaries of their FMUs only (each
# .ssp repeats its FMUs; with every platform the 14 would be 133 MB). The FMUs in data/fmu keep
# every platform the packaging built, for users who take them to another tool or machine.
"$PY" - "$T/ssp" "$DATA/ssp" >&2 <<'PYEOF'
import io, pathlib, sys, zipfile

src, dst = map(pathlib.Path, sys.argv[1:])

def linux_only(fmu_bytes):
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(fmu_bytes)) as fz, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as oz:
        for item in fz.infolist():
            if item.filename.startswith("binaries/") and not item.filename.startswith("binaries/linux64/"):
                continue
            oz.writestr(item, fz.read(item))
    return out.getvalue()

for ssp in sorted(src.glob("*.ssp")):
    with zipfile.ZipFile(ssp) as z, zipfile.ZipFile(dst / ssp.name, "w", zipfile.ZIP_DEFLATED) as o:
        for item in z.infolist():
            data = z.read(item)
            o.writestr(item, linux_only(data) if item.filename.endswith(".fmu") else data)
PYEOF
install -m 755 "$A" "$DATA/bin/aerostat"
rm -f "$T"/wheels/aerostat-*.whl
# maturin finds the workspace's target dir itself; the wheel goes to $T/wheels.
"$(dirname "$PY")/maturin" build --release --quiet -m python/Cargo.toml --out "$T/wheels" >&2
WHEEL="$(ls "$T"/wheels/aerostat-*.whl)"
"$PY" - "$WHEEL" >&2 <<'PYEOF'
import sys, zipfile, collections
w = sys.argv[1]
z = zipfile.ZipFile(w)
import os
groups = collections.OrderedDict()
for i in z.infolist():
    parts = i.filename.split("/")
    key = "/".join(parts[:3]) if parts[:2] == ["aerostat", "data"] else "/".join(parts[:2]) if len(parts) > 1 else parts[0]
    n, c, u = groups.get(key, (0, 0, 0))
    groups[key] = (n + 1, c + i.compress_size, u + i.file_size)
print(f"{w}: {os.path.getsize(w) / 1e6:.1f} MB")
for k, (n, c, u) in groups.items():
    print(f"  {k:<40} {n:>3} files {c / 1e6:8.2f} MB compressed {u / 1e6:8.2f} MB")
PYEOF
echo "$WHEEL"
