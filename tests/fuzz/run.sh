#!/usr/bin/env bash
# Runs each libFuzzer harness for a bounded time, seeded from the shipped files and
# the regressions, and fails if any finds a crash, hang, leak or sanitizer report.
# Usage: tests/fuzz/run.sh BUILD_DIR [SECONDS_EACH] [HARNESS...]
#   BUILD_DIR: a tree configured with -DQUADSIM_FUZZ=ON (clang), fuzz_* built.
#   SECONDS_EACH: default 60. HARNESS: scenario, robot, gait, criterion (default all).
#   QUADSIM_FUZZ_JOBS: fuzzers run side by side (default: the number of cores).
# A failing input is left in BUILD_DIR/fuzz-artifacts/; copy it to
# tests/fuzz/regressions/<harness>/ once fixed, so ctest replays it.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(cd "$here/../.." && pwd)"
build="$(cd "$1" && pwd)"
seconds="${2:-60}"
shift $(( $# < 2 ? $# : 2 ))
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scenario robot gait criterion)

# Per-input limits: a hang or a runaway allocation is a finding, not a stall.
timeout_s=20
rss_limit_mb=2048
max_len=65536

seed() {  # seed HARNESS DIR: the shipped inputs for HARNESS, into DIR
  case "$1" in
    scenario) cp "$src"/configs/*.yaml "$2"/ ;;
    gait) cp "$src"/configs/gaits/*.yaml "$2"/ ;;
    robot)
      # Robot YAML, the separator, then its URDF (the harness writes it as robot.urdf).
      for yaml in "$src"/robots/*/*.yaml; do
        urdf="$(dirname "$yaml")/$(sed -nE 's/^urdf:[[:space:]]*([^#[:space:]]+).*/\1/p' "$yaml")"
        { sed -E 's/^urdf:[[:space:]]*[^#[:space:]]+/urdf: robot.urdf/' "$yaml"; printf '#@@URDF@@\n'; cat "$urdf"; } \
          > "$2/$(basename "$yaml")"
      done ;;
    criterion)
      # One criterion per line of criterion_seeds.txt, each its own input.
      n=0
      while IFS= read -r line; do printf '%s' "$line" > "$2/seed-$n"; n=$((n + 1)); done < "$here/criterion_seeds.txt" ;;
  esac
  if [ -d "$here/regressions/$1" ]; then cp "$here/regressions/$1"/* "$2"/ 2>/dev/null || true; fi
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export LSAN_OPTIONS="suppressions=$src/tests/sanitizer/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Each fuzzer is one process on one core: run as many side by side as there
# are cores (QUADSIM_FUZZ_JOBS), each still for its full SECONDS_EACH.
jobs="${QUADSIM_FUZZ_JOBS:-$(nproc)}"
run_one() {  # run_one HARNESS: its log in BUILD_DIR/fuzz-HARNESS.log, its exit status in .status
  local h="$1" corpus="$build/fuzz-corpus/$1" artifacts="$build/fuzz-artifacts"
  local log="$build/fuzz-$h.log"
  mkdir -p "$corpus" "$artifacts"
  seed "$h" "$corpus"
  echo "fuzz: $h for ${seconds} s (log $log)" >&2
  local rc=0
  "$build/tests/fuzz/fuzz_$h" "$corpus" -dict="$here/$h.dict" -max_total_time="$seconds" \
      -timeout="$timeout_s" -rss_limit_mb="$rss_limit_mb" -max_len="$max_len" \
      -artifact_prefix="$artifacts/$h-" -print_final_stats=1 > "$log" 2>&1 || rc=$?
  echo "$rc" > "$build/fuzz-$h.status"
}
for h in "${harnesses[@]}"; do
  rm -f "$build/fuzz-$h.status"
  run_one "$h" &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
done
wait
status=0
for h in "${harnesses[@]}"; do
  log="$build/fuzz-$h.log"
  if [ "$(cat "$build/fuzz-$h.status" 2>/dev/null || echo 1)" = 0 ]; then
    # The last status line (execs, cov, ft, corpus) and the execution rate.
    echo "fuzz: $h passed" >&2
    grep -E '^#[0-9]+' "$log" | tail -1 >&2
    grep -E 'stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" >&2
  else
    echo "fuzz: $h FAILED; the input is in $build/fuzz-artifacts/" >&2
    grep -vE '^#[0-9]+' "$log" | tail -60 >&2
    status=1
  fi
done
exit $status
