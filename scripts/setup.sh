#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages), configures and builds. Used by render.sh and test.sh.
#   scripts/setup.sh [preset]      preset: release (default), ci (warnings as errors), debug, asan
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"

packages=(g++ cmake ninja-build pkg-config zlib1g-dev libembree-dev libtbb-dev libopenimageio-dev
          libopencolorio-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev libassimp-dev libgtest-dev
          libopenvdb-dev libnanovdb-dev libboost-iostreams-dev)
# The sanitizer preset builds with clang (libFuzzer needs it); libclang-rt-14-dev holds the runtimes.
if [ "$preset" = asan ]; then packages+=(clang-14 libclang-rt-14-dev); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

jobs="$(nproc)"
# A build folder configured with another compiler (an older gcc asan build) cannot switch in place.
cache="build/$preset/CMakeCache.txt"
if [ "$preset" = asan ] && [ -f "$cache" ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++-14' "$cache"; then
  rm -rf "build/$preset/CMakeCache.txt" "build/$preset/CMakeFiles"
fi
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
