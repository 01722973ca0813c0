#!/usr/bin/env bash
# Sets up what the demo needs (packages, configure, the quadsim executable only:
# scripts/test.sh builds the rest) and runs the main job: the Laikago stands,
# then trots at 0.5 m/s for 10 s, with video, log, plots, report and summary.
# Usage: scripts/demo.sh [CONFIG]    (default configs/trot.yaml; outputs in out/<config name>/)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --demo
config="${1:-configs/trot.yaml}"
out="out/$(basename "${config%.*}")"
build/app/quadsim run "$config" --out "$out" --video "$out/video.mp4"
echo "demo: outputs in $out/ (report.html, video.mp4, log.csv, summary.json, plots)" >&2
