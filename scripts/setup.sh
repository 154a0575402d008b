#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages), configures and builds. Used by render.sh and test.sh.
#   scripts/setup.sh [preset]      preset: release (default), ci (warnings as errors), debug, asan
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"

source scripts/common.sh
packages=("${project_packages[@]}")
if [ "$preset" = asan ]; then packages+=("${clang_packages[@]}"); fi
install_missing setup "${packages[@]}"

jobs="$(nproc)"
if [ "$preset" = asan ]; then forget_non_clang_cache "build/$preset"; fi
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
