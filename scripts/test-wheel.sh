#!/usr/bin/env bash
# Builds the wheel (scripts/build-wheel.sh), installs it into a fresh venv ($T/wheel-venv, made
# anew each time) with pandas, matplotlib, nbclient, ipykernel, fmpy, tqdm, ipywidgets and dask from PyPI,
# and runs tests/wheel there: the README's Python snippets verbatim, runs against the CLI's CSV
# bit for bit, studies, errors and the notebook examples/notebooks/midsummer.ipynb.
# Usage: scripts/test-wheel.sh [--no-build]   (--no-build: binary, FMUs and SSPs already built)
source "$(dirname "$0")/lib.sh"
WHEEL="$(scripts/build-wheel.sh "$@" | tail -n 1)"
VENV="$(cd "$T" && pwd)/wheel-venv"
rm -rf "$VENV"
python3 -m venv "$VENV"
"$VENV/bin/pip" install --quiet --disable-pip-version-check "$WHEEL" \
  pandas matplotlib nbclient nbformat ipykernel tqdm ipywidgets "fmpy==0.3.32" "dask[distributed]>=2024.1" "pytest>=8"
# Outside the source tree, so that `import aerostat` can only be the installed wheel.
cd tests/wheel
"$VENV/bin/python" -m pytest -q -p no:cacheprovider .
