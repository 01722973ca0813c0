#!/usr/bin/env bash
# Sets up (packages, configure, build) and runs the main scenario.
# Usage: scripts/demo.sh [CONFIG]    (default configs/stand.yaml; outputs in out/<config name>/)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
config="${1:-configs/stand.yaml}"
build/app/quadsim run "$config"
echo "demo: outputs in out/$(basename "${config%.*}")/" >&2
