# Shared preamble of the scenario, benchmark and test scripts. Source it from a script in scripts/:
#
#   source "$(dirname "$0")/lib.sh"
#   aerostat_build "$@"      # cargo build --release -p aerostat-master + cargo xtask package, unless --no-build
#
# After sourcing: the working directory is the repository root, `set -euo pipefail` is on, and
#   T    the cargo target directory ($CARGO_TARGET_DIR, default target)
#   A    the aerostat master binary ($T/release/aerostat)
#   FMU  the packaged FMUs ($T/fmu)
# exist as variables, and results/ exists.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
T="${CARGO_TARGET_DIR:-target}"
A="$T/release/aerostat"
FMU="$T/fmu"
mkdir -p results

# Builds the master and packages every FMU and SSP, unless the first argument is --no-build.
aerostat_build() {
  if [[ "${1:-}" != "--no-build" ]]; then
    cargo build --release --quiet -p aerostat-master
    cargo xtask package >/dev/null
  fi
}

# The project's Python (the .venv that scripts/test-all.sh creates), made here if missing.
aerostat_python() {
  local py="${PYTHON:-.venv/bin/python}"
  if [[ ! -x "$py" ]]; then
    python3 -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
    py=.venv/bin/python
  fi
  PY="$py"
}
