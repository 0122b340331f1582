#!/usr/bin/env bash
# Study-runner benchmarks (BENCHMARKS.md "Studies"). Needs `cargo build --release -p aerostat-master
# -p annual-energy`, `cargo xtask package`, and for the Dask rows a Python with dask[distributed]
# ($PYTHON, default .venv/bin/python). Usage: examples/studies/bench.sh [annual|scaling|overhead|memory]...
set -euo pipefail
cd "$(dirname "$0")/../.."
T="${CARGO_TARGET_DIR:-target}"
A="$T/release/aerostat"
PY="${PYTHON:-.venv/bin/python}"
OUT="${BENCH_OUT:-/tmp/aerostat-study-bench}"
mkdir -p "$OUT"
tm() { /usr/bin/time -f "%e s wall, %U s user, %M kB max RSS" "$@"; }
for what in "${@:-annual scaling overhead memory}"; do
  case "$what" in
    annual) # paired runs: tools/annual-energy vs the annual study, 2 threads each, twice
      for i in 1 2; do
        echo "annual-energy tool:"; tm "$T/release/annual-energy" --threads 2 --out-dir "$OUT/ae" 2>&1 | tail -1
        echo "annual study:"; tm "$A" study run examples/studies/annual-energy.toml --out "$OUT/annual" --force --jobs 2 --quiet 2>&1 | grep -E "wall|case time"
      done ;;
    scaling) # CPU-bound cases with 1 and 2 worker threads (paired, alternating), then the machine's own
      # ceiling: the same work as two independent single-thread processes side by side (each runs the
      # first half of the cases), so that what the runner loses can be told from what the cores share.
      S="${SCALING_STUDY:-examples/studies/table-5.5.toml}"; N="${SCALING_CASES:-8}"
      for j in 1 2 2 1; do
        echo "$(basename "$S") x$N, --jobs $j:"; tm "$A" study run "$S" --out "$OUT/scal-$j" --force --jobs "$j" --max-cases "$N" --quiet 2>&1 | grep -E "^[0-9.]+ s wall"
      done
      echo "two independent processes of $((N / 2)) cases each, side by side:"
      tm bash -c "'$A' study run '$S' --out '$OUT/scal-p1' --force --jobs 1 --max-cases $((N / 2)) --quiet >/dev/null & '$A' study run '$S' --out '$OUT/scal-p2' --force --jobs 1 --max-cases $((N / 2)) --quiet >/dev/null; wait" 2>&1 | grep -E "^[0-9.]+ s wall" ;;
    overhead) # per-case overhead: 200 one-step cases, embedded (1 thread) and Dask (LocalCluster, 1 worker)
      echo "embedded:"; tm "$A" study run examples/studies/bench-tiny.toml --out "$OUT/tiny-e" --force --jobs 1 --max-cases 200 --quiet 2>&1 | grep -E "wall|case time"
      echo "dask LocalCluster, 1 worker:"; PYTHONPATH=python AEROSTAT="$A" tm "$PY" -m aerostat.study run examples/studies/bench-tiny.toml --workers 1 --out "$OUT/tiny-d" --force --max-cases 200 --quiet 2>&1 | grep -E "wall|case time" ;;
    memory) # max RSS against the number of cases (results streamed to disk, not held)
      for n in ${MEMORY_CASES:-100 1000 10000}; do
        echo "bench-tiny, $n cases:"; tm "$A" study run examples/studies/bench-tiny.toml --out "$OUT/mem-$n" --force --jobs 2 --max-cases "$n" --quiet 2>&1 | grep -E "^[0-9.]+ s wall"
      done ;;
  esac
done
