#!/usr/bin/env bash
# Sets up (packages, configure, build) and runs the whole test suite twice, in
# the Release build and under AddressSanitizer + UBSan, then runs the libFuzzer
# harnesses 60 s each. The sanitized suite and the fuzzers share one clang tree
# (build-asan, also instrumented for libFuzzer): one build instead of two, and
# clang compiles the sanitized code 25 % faster than g++. See docs/design/reliability.md.
# Usage: scripts/test.sh             (as root on a fresh machine)
#   QUADSIM_FUZZ_SECONDS=N    seconds per fuzzer (default 60; 0 skips fuzzing)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs="$(nproc)"
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
step() { echo "test: $1 ($(date +%T), ${SECONDS} s in)" >&2; }

step "Release suite"
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 900

# configure_build DIR CMAKE_ARGS...: configures and builds DIR, quiet unless it fails.
configure_build() {
  local dir="$1"; shift
  mkdir -p "$dir"
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@" > "$dir/configure.log" 2>&1 \
    || { cat "$dir/configure.log" >&2; exit 1; }
  if ! cmake --build "$dir" -j "$jobs" > "$dir/build.log" 2>&1; then
    grep -E "error|Error" -A3 "$dir/build.log" >&2 || tail -40 "$dir/build.log" >&2
    exit 1
  fi
}

# Sanitizer reports fail the test that triggers them; leaks inside third-party
# libraries only are suppressed (each entry justified in the file).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

step "ASan + UBSan + libFuzzer build (clang)"
# A tree configured by g++ (before the two trees became one) is started afresh.
if [ -f build-asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang' build-asan/CMakeCache.txt; then
  rm -rf build-asan
fi
CC=clang CXX=clang++ configure_build build-asan -DQUADSIM_FUZZ=ON
step "ASan + UBSan suite"
# All but the tracking study (the "tracking: ..." cases, issue 12's figures):
# it reruns the same controller for 15 s per gait and speed, which takes no code
# path the other closed-loop tests do not, and under ASan it is 8 of the
# suite's 26 CPU minutes. The Release pass runs it. Nor the figures_* tests: they
# check the docs' figures, which are the Release build's (scripts/regenerate_figures.py),
# and a push at the limit is a chaotic outcome another compiler's rounding may flip.
# Nor the install test (label install): it reinstalls and reruns, uninstrumented code
# paths aside, what the sanitized suite runs in place. The Python module is not
# built in this tree (an instrumented module cannot load into Debian's python3).
# Nor two kinds of long rerun whose code paths shorter sanitized cases take:
# "every shipped locomotion config runs on the A1 and the PyBullet Laikago"
# (28 runs; the robots' stand, trot and turn cases load and walk both robots
# under ASan) and the 20 s walks on the kalman estimate (the 3 s realistic
# determinism case runs the same sensors, filter and motors). Together they
# were about 330 of the sanitized suite's 1790 CPU seconds.
asan_excluded='^tracking: |^figures_|^every shipped locomotion config runs on |^trot on the kalman estimate .* walks 20 s'
ctest --test-dir build-asan --output-on-failure -j "$jobs" --timeout 1800 -E "$asan_excluded" -LE install

fuzz_seconds="${QUADSIM_FUZZ_SECONDS:-60}"
if [ "$fuzz_seconds" -gt 0 ]; then
  step "fuzzers, ${fuzz_seconds} s each"
  tests/fuzz/run.sh build-asan "$fuzz_seconds"
fi
step "all passed"
