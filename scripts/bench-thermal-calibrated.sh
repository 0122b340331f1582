#!/usr/bin/env bash
# Issue 23's Thermal targets (the 24 h midsummer day at 4800 target elements <= 4 s, at 1200 <= 1 s)
# measured against the issue's own code side by side: the issue timed the dense solver of 817b950 at
# 4.89 s for 1200 elements on a quiet machine, and this machine's speed moves by 1.5-2x from minute
# to minute. Each round runs 817b950's `bench -- 1200`, today's `bench -- 1200 4800`, and 817b950's
# again; the ratio of today's run CPU-s to the mean of the two bracketing dense runs, times 4.89 s,
# is today's time at the issue's quiet-machine speed (assuming both slow down alike when the host is
# busy; the absolute CPU-s are printed too). 817b950 is checked out as a git worktree under $T and
# its bench given the thread-CPU timer of today's `day.rs` (it timed the wall); nothing of the tree
# changes. Needs the git history (a clone, not an archive).
# Honours CARGO_TARGET_DIR, ROUNDS (default 5). Usage: scripts/bench-thermal-calibrated.sh
source "$(dirname "$0")/lib.sh"
ROUNDS="${ROUNDS:-5}"
ISSUE_COMMIT=817b950
ISSUE_QUIET_1200=4.89
OLD="$T/issue23-baseline"
git worktree prune
if [[ ! -d "$OLD" ]]; then
  git worktree add --detach "$OLD" "$ISSUE_COMMIT" > /dev/null
  # the benchmark's timer: thread CPU time (/proc/thread-self/schedstat) instead of the wall
  sed -i -e 's/std::time::Instant::now()/cpu_now()/g' \
    -e 's/\([a-z0-9_]*\)\.elapsed()\.as_secs_f64()/(cpu_now() - \1)/g' "$OLD/physics/thermal/examples/day.rs"
  cat >> "$OLD/physics/thermal/examples/day.rs" <<'EOF'

/// Thread CPU time, s.
pub fn cpu_now() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|x| x.parse::<f64>().ok()))
        .map_or(0.0, |ns| ns * 1e-9)
}
EOF
fi
(cd "$OLD" && CARGO_TARGET_DIR="$PWD/target" cargo build --release --quiet -p thermal-physics --example bench 2> /dev/null)
cargo build --release --quiet -p thermal-physics --example bench
old_run() { (cd "$OLD" && target/release/examples/bench 1200 | tail -1 | cut -d, -f4); }
new_run() { "$T/release/examples/bench" 1200 4800 | tail -2 | cut -d, -f4 | tr '\n' ' '; }
echo "round,dense_1200_before_s,dense_1200_after_s,today_1200_s,today_4800_s,today_1200_at_quiet_s,today_4800_at_quiet_s"
for r in $(seq "$ROUNDS"); do
  a=$(old_run)
  read -r n12 n48 <<< "$(new_run)"
  b=$(old_run)
  awk -v r="$r" -v a="$a" -v b="$b" -v n12="$n12" -v n48="$n48" -v q="$ISSUE_QUIET_1200" \
    'BEGIN { m = (a + b) / 2; printf "%d,%s,%s,%s,%s,%.2f,%.2f\n", r, a, b, n12, n48, n12 / m * q, n48 / m * q }'
done
