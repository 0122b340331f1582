#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: formatting, lints and docs, Rust unit and
# integration tests, packaging
# of all FMUs and SSPs, the `fmi` crate importer test (tests/fmi-crate, where libclang is
# available), the Python interop suite (fmpy, ecos, pythonfmu, pvlib) in a local venv, which
# prints the interop matrix (also written to results/interop-matrix.md), and the Python wheel
# installed into a fresh venv (scripts/test-wheel.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET="${CARGO_TARGET_DIR:-$PWD/target}"
# Each phase's heading carries the wall clock since the start, so a slow CI run shows where it went.
phase() { printf '== [%dm%02ds] %s\n' $((SECONDS / 60)) $((SECONDS % 60)) "$*"; }

# System libraries of two independent importers: ecos (PyPI ecospy) links Debian's libtbb12; the
# `fmi` crate's bindgen needs libclang (libclang-dev); the study report is opened in Debian's
# chromium (headless, driven by Playwright from PyPI). Installed when we can, else skipped plainly.
SKIPPED=()
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  missing=()
  dpkg -s libtbb12 >/dev/null 2>&1 || missing+=(libtbb12)
  dpkg -s libclang-dev >/dev/null 2>&1 || missing+=(libclang-dev)
  dpkg -s chromium >/dev/null 2>&1 || missing+=(chromium)
  # Cross platforms: mingw-w64 links the win64 FMUs and aerostat.exe, Wine runs them, llvm's
  # objdump/nm read the darwin64 Mach-O files.
  dpkg -s gcc-mingw-w64-x86-64 >/dev/null 2>&1 || missing+=(gcc-mingw-w64-x86-64)
  dpkg -s wine >/dev/null 2>&1 || missing+=(wine)
  dpkg -s llvm >/dev/null 2>&1 || missing+=(llvm)
  # aarch64-linux (FMI 3.0 only): Debian's cross linker (and C library) links the FMUs and the
  # master's runner, qemu-user runs them.
  dpkg -s gcc-aarch64-linux-gnu >/dev/null 2>&1 || missing+=(gcc-aarch64-linux-gnu)
  dpkg -s qemu-user >/dev/null 2>&1 || missing+=(qemu-user)
  if [ ${#missing[@]} -gt 0 ]; then
    phase "apt-get install ${missing[*]}"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null \
      || echo "!! apt-get install ${missing[*]} failed; the tests that need them are skipped"
  fi
else
  echo "!! not root or no apt-get: libtbb12, libclang-dev, chromium, mingw-w64, wine, llvm, gcc-aarch64-linux-gnu and qemu-user are not installed by this script"
fi
have_libclang() { ldconfig -p 2>/dev/null | grep -q 'libclang[-.0-9]*\.so' || compgen -G "/usr/lib/llvm-*/lib/libclang*.so*" >/dev/null; }

phase "cargo fmt --check, clippy (-D warnings), rustdoc (-D warnings)"
cargo fmt --all --check
cargo fmt --manifest-path tests/fmi-crate/Cargo.toml --all --check
cargo clippy --workspace --all-targets --quiet -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace --quiet

phase "cargo build (release): FMUs, master"
cargo build --release --workspace --quiet

phase "Python venv (.venv) with fmpy, ecospy, pythonfmu, pvlib, pytest, playwright, ziglang, cargo-zigbuild"
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt

phase "cross targets: win64 (mingw-w64), darwin64 (universal x86_64 + arm64, cargo-zigbuild), aarch64-linux (FMI 3.0)"
CROSS_TARGETS=(x86_64-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin aarch64-unknown-linux-gnu)
if command -v rustup >/dev/null; then
  rustup target add "${CROSS_TARGETS[@]}" >/dev/null 2>&1 \
    || echo "!! rustup target add ${CROSS_TARGETS[*]} failed: the platforms without their target are skipped"
fi
phase "cargo xtask package (linux64 and every platform whose toolchain is present)"
# CI variant: the darwin64 slices, which only have their structure checked here, are built
# unoptimised (xtask: AEROSTAT_DARWIN_UNOPTIMISED); the full command builds them as shipped.
if [ "${CI:-}" = true ]; then export AEROSTAT_DARWIN_UNOPTIMISED=1; fi
# cargo-zigbuild and zig (PyPI ziglang, run as `python3 -m ziglang`) come from .venv.
PATH="$PWD/.venv/bin:$PATH" cargo xtask package | tee "$TARGET/package.log" | { grep -v '^wrote ' || true; }
grep -q 'SKIPPED' "$TARGET/package.log" && SKIPPED+=("$(grep SKIPPED "$TARGET/package.log" | tr '\n' ' ')")
phase "cargo xtask package-system: the whole aerostat as one FMU (target/fmu-system/aerostat-{midsummer,gust,limit}.fmu)"
for s in midsummer gust limit; do
  cargo xtask package-system "examples/aerostat-$s.ssd" | { grep -v '^wrote ' || true; }
done
if command -v x86_64-w64-mingw32-gcc >/dev/null && rustup target list --installed 2>/dev/null | grep -q x86_64-pc-windows-gnu; then
  phase "aerostat.exe (the master for Windows, run under Wine by tests/python/test_platforms.py)"
  cargo build --release --quiet --target x86_64-pc-windows-gnu -p aerostat-master
else
  echo "!! SKIPPED: aerostat.exe (no mingw-w64 or no x86_64-pc-windows-gnu target)"
  SKIPPED+=("aerostat.exe and the Wine tests")
fi
command -v wine >/dev/null || SKIPPED+=("Wine tests of the win64 binaries (no wine)")
if command -v aarch64-linux-gnu-gcc >/dev/null && rustup target list --installed 2>/dev/null | grep -q aarch64-unknown-linux-gnu; then
  phase "run_ssd for aarch64-linux (the master's run loop, run under qemu-user by tests/python/test_fmi3.py)"
  CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc \
    cargo build --release --quiet --target aarch64-unknown-linux-gnu -p cosim-ssp --example run_ssd
else
  echo "!! SKIPPED: run_ssd for aarch64-linux (no aarch64-linux-gnu-gcc or no aarch64-unknown-linux-gnu target)"
  SKIPPED+=("aarch64-linux FMI 3.0 runs under qemu-user")
fi
command -v qemu-aarch64 >/dev/null || SKIPPED+=("aarch64-linux FMI 3.0 runs (no qemu-aarch64)")
# Release: the dependencies are those of the release build above (no second, debug build of them),
# and the heavy variants of the Thermal solver tests run.
phase "cargo test --release"
cargo test --workspace --release --quiet
phase "fuzz-fmu: 20 000 random FMI calls per FMU (0 deaths, 0 calls over 10 s of CPU or 60 s of wall time, 0 fatals)"
target/release/fuzz-fmu --fmu-dir target/fmu --calls 20000 --seed 1 --jobs 2 --hang-secs 10

phase "fmi crate (tests/fmi-crate): the seven FMUs (FMI 2.0) and their FMI 3.0 twins imported by rust-fmi against their reference CSVs"
if have_libclang; then
  AEROSTAT_TARGET_DIR="$TARGET" CARGO_TARGET_DIR="$TARGET/fmi-crate" \
    cargo test --release --quiet --manifest-path tests/fmi-crate/Cargo.toml
else
  echo "!! SKIPPED: libclang not found (Debian: apt-get install libclang-dev, as root); the fmi crate's bindgen needs it"
  SKIPPED+=("fmi crate importer test (no libclang)")
  rm -f "$TARGET/interop/fmi-crate.json" "$TARGET/interop/fmi-crate-fmi3.json"
fi

if ! .venv/bin/python -c "import ecospy" 2>/dev/null; then
  echo "!! ecospy cannot load (Debian's libtbb12 missing?): the ecos columns of the interop suite are skipped"
  SKIPPED+=("ecos interop tests (ecospy cannot load)")
fi
if ! command -v chromium >/dev/null; then
  echo "!! chromium not found: the study report's browser test is skipped"
  SKIPPED+=("study report in headless Chromium (no chromium)")
fi
phase "pytest"
.venv/bin/python -m pytest -q --durations=12 tests/python

phase "Python wheel: clippy of the PyO3 crate, maturin build, fresh venv, tests/wheel (README snippets, CLI CSV bit for bit, studies, notebook)"
cargo clippy -p aerostat-py --features python --all-targets --quiet -- -D warnings
scripts/test-wheel.sh --no-build

if [ ${#SKIPPED[@]} -gt 0 ]; then
  printf '!! skipped: %s\n' "${SKIPPED[@]}"
fi
phase "done"
