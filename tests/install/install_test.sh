#!/usr/bin/env bash
# Installs a built quadsim into a temporary prefix and uses it as an outside
# project would (issue 23, item 4); every step that fails fails the test.
#   install_test.sh CMAKE BUILD_DIR SOURCE_DIR CXX [EXAMPLE_FLAGS]
#  1. cmake --install BUILD_DIR --prefix P;
#  2. examples/cpp configured and built out of tree with -DCMAKE_PREFIX_PATH=P, and stand_pd run
#     (no LD_LIBRARY_PATH: its RPATH finds P/lib), its exit status and log.csv checked;
#  3. P/bin/quadsim runs stand (its log byte-identical to stand_pd's), swing_leg and a short trot from P/share/quadsim, with no
#     QUADSIM_DATA_DIR, and the plots ran (summary.json's plots_error and figure_error empty);
#  4. the installed Python module (unsanitized builds) runs the stand from P alone, the CLI's bytes;
#  5. no installed file, binaries included, contains the source or build directory's path.
set -euo pipefail
cmake="$1" build="$2" source="$3" cxx="$4" flags="${5:-}"
tmp="$(mktemp -d /tmp/quadsim_install_test.XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
fail() { echo "install test: $*" >&2; exit 1; }
# Runs a step with its output in a log, shown only when it fails.
step() {
  local name="$1"; shift
  local log="$tmp/$name.log"
  local t0=$SECONDS
  "$@" > "$log" 2>&1 || { cat "$log" >&2; fail "$name failed: $*"; }
  echo "install test: $name ok ($((SECONDS - t0)) s)"
}
unset QUADSIM_DATA_DIR LD_LIBRARY_PATH
cd "$tmp"   # nothing may be found relative to the source tree

step install "$cmake" --install "$build" --prefix "$prefix"
for f in lib/libquadsim.so include/quadsim/simulation.h bin/quadsim share/quadsim/configs/stand.yaml \
         share/quadsim/robots/laikago/laikago.urdf share/quadsim/scripts/plot_locomotion.py \
         lib/cmake/quadsim/quadsimConfig.cmake lib/cmake/quadsim/quadsimConfigVersion.cmake \
         lib/cmake/quadsim/quadsimTargets.cmake; do
  [ -e "$prefix/$f" ] || fail "cmake --install put no $f in the prefix"
done
soname="$(readelf -d "$prefix/lib/libquadsim.so" | sed -n 's/.*Library soname: \[\(.*\)\].*/\1/p')"
[ -n "$soname" ] && [ -e "$prefix/lib/$soname" ] || fail "libquadsim.so has no SONAME, or no file of that name"

example_args=(-DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release)
if [ -n "$flags" ]; then example_args+=(-DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags"); fi
step example_configure "$cmake" -S "$source/examples/cpp" -B "$tmp/example" "${example_args[@]}"
step example_build "$cmake" --build "$tmp/example"
step stand_pd "$tmp/example/stand_pd" "$prefix/share/quadsim/configs/stand.yaml" "$tmp/stand_pd"
cat "$tmp/stand_pd.log"
# A header and 3 s of rows at the config's 100 Hz.
rows="$(wc -l < "$tmp/stand_pd/log.csv")"
[ "$rows" -ge 300 ] || fail "stand_pd's log.csv has $rows lines, expected 3 s at 100 Hz (301)"
grep -q '"controller"' "$tmp/stand_pd/summary.json" || fail "stand_pd wrote no summary.json"

# The plots and the swing-leg figure ran from P/share/quadsim: each KEY of
# DIR/summary.json is there and empty (no error).
check_plots() {
  python3 - "$@" <<'PY' || fail "$1: a plot or figure did not run"
import json, sys
summary = json.load(open(sys.argv[1] + "/summary.json"))
bad = {k: summary.get(k, "absent") for k in sys.argv[2:] if summary.get(k, "absent") != ""}
if bad:
    sys.exit(f"{sys.argv[1]}/summary.json: {bad}")
PY
}
data="$prefix/share/quadsim"
step quadsim_stand "$prefix/bin/quadsim" run "$data/configs/stand.yaml" --duration 3 --out "$tmp/stand"
# stand_pd is the built-in stand's law and gains written outside the tree: through the same loop, the same bytes.
cmp "$tmp/stand_pd/log.csv" "$tmp/stand/log.csv" > /dev/null \
  || fail "stand_pd's log.csv differs from the installed quadsim's stand (same law, gains and seed)"
step quadsim_swing_leg "$prefix/bin/quadsim" run "$data/configs/swing_leg.yaml" --out "$tmp/swing_leg"
check_plots "$tmp/swing_leg" plots_error figure_error
step quadsim_trot "$prefix/bin/quadsim" run "$data/configs/trot.yaml" --duration 1 --out "$tmp/trot"
check_plots "$tmp/trot" plots_error
ls "$tmp/trot"/*.png > /dev/null 2>&1 || fail "the installed trot wrote no plots"
# The installed Python module (not in a sanitized build, which has none): found
# by its install path alone, its data beside it, its log the CLI's.
if [ -z "$flags" ]; then
  site="$prefix/lib/python3/dist-packages"
  [ -e "$site/quadsim/__init__.py" ] || fail "cmake --install put no Python package in $site"
  step python_stand env -u PYTHONPATH PYTHONPATH="$site" /usr/bin/python3 -c \
    "import quadsim; quadsim.run('$data/configs/stand.yaml', set=['duration_s=3'], out='$tmp/py_stand')"
  cmp "$tmp/py_stand/log.csv" "$tmp/stand/log.csv" > /dev/null \
    || fail "the installed Python module's stand log differs from the installed quadsim's"
fi

# Binary files included (-a): a compiled-in path would show up as a string.
for dir in "$(realpath "$source")" "$(realpath "$build")"; do
  if hits="$(grep -rlaF "$dir" "$prefix")"; then fail "installed files name $dir: $hits"; fi
done
echo "install test: no installed file names $source or $build"
