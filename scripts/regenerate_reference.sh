#!/bin/sh
# Rewrites the generated reference, docs/reference/{config,summary,log,cli}.md,
# from `quadsim schema TOPIC` (app/cli/schema_doc.h); tests/app/reference_test.cc
# checks that the committed pages are current.
# Usage: scripts/regenerate_reference.sh [path/to/quadsim]   (default build/app/quadsim)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
quadsim=${1:-$root/build/app/quadsim}
[ -x "$quadsim" ] || { echo "regenerate_reference.sh: $quadsim is not built (cmake --build build --target quadsim)" >&2; exit 2; }
for topic in config summary log cli; do
  # Written whole or not at all: a failing command leaves the committed page as it was.
  "$quadsim" schema "$topic" > "$root/docs/reference/$topic.md.tmp" || { rm -f "$root/docs/reference/$topic.md.tmp"; exit 1; }
  mv "$root/docs/reference/$topic.md.tmp" "$root/docs/reference/$topic.md"
  echo "docs/reference/$topic.md"
done
