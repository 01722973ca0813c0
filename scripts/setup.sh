#!/usr/bin/env bash
# Installs the Debian packages quadsim needs (only the missing ones, quietly),
# then configures and builds it in Release under build/.
# Usage: scripts/setup.sh            everything: quadsim, the Python module, every test (scripts/test.sh)
#        scripts/setup.sh --demo     only what scripts/demo.sh runs: the packages to build and run quadsim,
#                                    and the quadsim executable (no tests, no Python module, no browser)
# As root, or as a user with sudo: it elevates only to install.
set -euo pipefail
cd "$(dirname "$0")/.."
demo=0
if [ "${1:-}" = "--demo" ]; then demo=1; fi

packages=(
  build-essential cmake pkg-config git
  libbullet-dev libeigen3-dev coinor-libipopt-dev liburdfdom-dev libassimp-dev
  libosmesa6-dev libfreetype-dev fonts-dejavu-core libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libpng-dev catch2
  ffmpeg python3 python3-matplotlib python3-numpy
  pybind11-dev python3-pybind11   # the Python module (app/python/): cmake configures it in every tree
  libjs-three   # the run report's 3D replay (three.js r111, copied beside report.html)
  libtcmalloc-minimal4   # the quadsim executable's allocator (app/CMakeLists.txt)
)
# Only the tests need these (scripts/test.sh); the demo leaves them out.
test_packages=(
  python3-pytest   # the Python module's tests (tests/python/)
  chromium   # the report's browser tests (tests/report/)
  clang libclang-rt-14-dev llvm   # the fuzzers (scripts/test.sh): Debian's clang, its libFuzzer, llvm-symbolizer
  slurmctld slurmd slurm-client munge   # the Slurm sweep backend's test: scripts/slurm_cluster.sh runs a private cluster
)
if [ "$demo" -eq 0 ]; then packages+=("${test_packages[@]}"); fi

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
# The demo builds the executable alone; the Python module and the tests are the rest (scripts/test.sh).
targets=()
if [ "$demo" -eq 1 ]; then targets=(--target quadsim); fi
if ! cmake --build build -j "$(nproc)" "${targets[@]}" > build/build.log 2>&1; then
  grep -E "error|Error" -A3 build/build.log >&2 || tail -40 build/build.log >&2
  exit 1
fi
echo "setup: built build/app/quadsim$([ "$demo" -eq 1 ] || echo ', the Python module and the tests')" >&2
