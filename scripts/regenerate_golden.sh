#!/usr/bin/env bash
# Regenerates the golden logs of tests/golden/cases.txt (all, or the named cases).
# Usage: scripts/regenerate_golden.sh [-b BUILD_DIR] [CASE ...]
# Builds quadsim in BUILD_DIR (default build), runs each case and copies its log to
# tests/golden/<case>.csv. Review the diff and say in the commit why the logs changed.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
if [[ "${1:-}" == "-b" ]]; then build="$2"; shift 2; fi
cmake --build "$build" --target quadsim -j1 >/dev/null
wanted=("$@")
found=0
while read -r name config args; do
  [[ -z "$name" || "$name" == \#* ]] && continue
  if (( ${#wanted[@]} )) && [[ ! " ${wanted[*]} " == *" $name "* ]]; then continue; fi
  out="$(mktemp -d)"
  # shellcheck disable=SC2086  # args are words by design
  "$build/app/quadsim" run "$config" --out "$out" --quiet $args >/dev/null
  cp "$out/log.csv" "tests/golden/$name.csv"
  rm -rf "$out"
  echo "tests/golden/$name.csv: $(( $(wc -l < "tests/golden/$name.csv") - 1 )) rows from $config $args"
  found=$((found + 1))
done < tests/golden/cases.txt
if (( found == 0 )); then echo "no such golden case: ${wanted[*]}" >&2; exit 2; fi
