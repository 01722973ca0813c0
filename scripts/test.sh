#!/usr/bin/env bash
# Sets up (packages, configure, build) and runs the whole test suite.
# Usage: scripts/test.sh             (as root on a fresh machine)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900
