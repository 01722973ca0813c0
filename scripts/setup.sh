#!/usr/bin/env bash
# Installs the Debian packages quadsim needs (only the missing ones, quietly),
# then configures and builds it in Release under build/.
# Usage: scripts/setup.sh            (as root, or as a user with sudo: it elevates only to install)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libbullet-dev libeigen3-dev coinor-libipopt-dev liburdfdom-dev libassimp-dev
  libosmesa6-dev libfreetype-dev fonts-dejavu-core libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libpng-dev catch2
  ffmpeg python3 python3-matplotlib python3-numpy
  pybind11-dev python3-pybind11 python3-pytest   # the Python module (app/python/) and its tests (tests/python/)
  libjs-three chromium   # the run report's 3D replay (three.js r111, copied beside report.html) and its browser tests
  clang libclang-rt-14-dev llvm   # the fuzzers (scripts/test.sh): Debian's clang, its libFuzzer, llvm-symbolizer
  slurmctld slurmd slurm-client munge   # the Slurm sweep backend's test: scripts/slurm_cluster.sh runs a private cluster
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  # Root installs directly (a fresh Debian has no sudo); anyone else through sudo.
  as_root=()
  if [ "$(id -u)" -ne 0 ]; then
    if ! command -v sudo > /dev/null; then
      echo "setup: missing Debian packages: ${missing[*]}" >&2
      echo "setup: run this script as root (it uses apt-get), or install them yourself." >&2
      exit 1
    fi
    as_root=(sudo)
  fi
  echo "setup: installing ${missing[*]}" >&2
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
fi

mkdir -p build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build/configure.log 2>&1 || { cat build/configure.log >&2; exit 1; }
if ! cmake --build build -j "$(nproc)" > build/build.log 2>&1; then
  grep -E "error|Error" -A3 build/build.log >&2 || tail -40 build/build.log >&2
  exit 1
fi
echo "setup: built build/app/quadsim" >&2
