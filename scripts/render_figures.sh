#!/usr/bin/env bash
# Renders the thesis's frame strips (Figs. 3.10-3.13: pronk, pace, gallop, trot)
# as PNG strips OUT_DIR/<gait>.png, side view, one gait cycle
# in steady state at quarter-cycle steps (cycle = stance 0.3 s / duty factor).
# A gait whose config is missing is skipped with a note. Also renders the
# standing drop (configs/stand.yaml) as a check that needs no locomotion.
# Usage: scripts/render_figures.sh OUT_DIR [build dir, default build]
# (OUT_DIR relative to the working directory; nothing else is written)
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: scripts/render_figures.sh OUT_DIR [BUILD_DIR]" >&2
  exit 2
fi
out_dir=$(realpath -m "$1")
cd "$(dirname "$0")/.."
quadsim="$(realpath -m "${2:-build}")/app/quadsim"
mkdir -p "$out_dir"
export MESA_SHADER_CACHE_DISABLE=true

side_view=(--set video.camera.azimuth_deg=-90 --set video.camera.elevation_deg=8
           --set video.camera.distance_m=1.6)

# name, config, times (s)
figures=(
  "stand configs/stand.yaml 0 0.15 0.3 1.0"
  "pronk configs/pronk.yaml 4.0 4.094 4.188 4.281"
  "pace configs/pace.yaml 4.0 4.125 4.25 4.375"
  "gallop configs/gallop.yaml 4.0 4.103 4.205 4.308"
  "trot configs/trot.yaml 4.0 4.125 4.25 4.375"
)
for f in "${figures[@]}"; do
  read -r name config times <<< "$f"
  if [ ! -f "$config" ]; then
    echo "render_figures: skipped $name: $config is not there yet" >&2
    continue
  fi
  # shellcheck disable=SC2086
  "$quadsim" render-figures "$config" --strip "$out_dir/$name.png" --times $times "${side_view[@]}"
done
