#!/usr/bin/env bash
# The mutation proof of the bound tests (docs/bound-tests.md): applies each deliberate bug of tests/mutations/
# (or the patches given as arguments) to a copy of the sources, builds, runs the bound-level and cut-level test
# executables, and prints one table row per mutation with the tests that failed, named as CTest lists them.
# An unpatched run comes first: every test must pass there, so what fails afterwards fails for the mutation.
#   scripts/mutation_check.sh                  all of tests/mutations/*.patch (~25 min on 2 cores)
#   scripts/mutation_check.sh tests/mutations/M1.patch
# LC_TIGHTNESS_CONFIGS (default here 20000 per case) and LC_STRESS_LIGHTS (250000) keep a run short; the
# tightness thresholds hold at any count (tests/bounds/tightness_thresholds.h).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${LC_MUTANT_DIR:-/tmp/lc-mutants}"
export LC_TIGHTNESS_CONFIGS="${LC_TIGHTNESS_CONFIGS:-20000}" LC_STRESS_LIGHTS="${LC_STRESS_LIGHTS:-250000}"
bound_tests="bounds/test_bounds bounds/test_bounds_host bounds/test_fast_bounds_portable"
cut_tests="cuts/test_cuts cuts/test_cuts_scenes integrator/test_integrator stress/test_stress_cuts"
patches=("$@")
[ ${#patches[@]} -gt 0 ] || patches=("$root"/tests/mutations/*.patch)

command -v patch > /dev/null || {
    echo "mutation_check.sh needs patch (apt-get install patch)" >&2
    exit 1
}
# A fresh copy of the sources and a fresh build: a build kept from an earlier run can hold objects newer than
# a copied source that changed since (tar keeps the times), and would test stale code.
rm -rf "$work/src" "$work/build"
mkdir -p "$work/src"
tar -C "$root" --exclude=./build --exclude=./.git -cf - . | tar -C "$work/src" -xf -
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLC_BUILD_TESTS=ON > /dev/null

# The failing tests of the given executables (gtest's full names, as CTest lists them), space-separated.
failing() {
    local out=""
    for t in "$@"; do
        out+=" $(cd "$work/src" && "$work/build/tests/$t" --gtest_brief=1 2>&1 |
            sed -n 's/^\[  FAILED  \] \([^ ,]*\).*/\1/p' | grep -v ' test' | sort -u | tr '\n' ' ')"
    done
    echo $out
}

build() {
    local targets=""
    for t in $bound_tests $cut_tests; do targets+=" $(basename "$t")"; done
    cmake --build "$work/build" --target $targets > "$work/build.log" 2>&1 || { cat "$work/build.log" >&2; exit 1; }
}

build
base="$(failing $bound_tests $cut_tests)"
if [ -n "$base" ]; then
    echo "unpatched sources already fail: $base" >&2
    exit 1
fi
echo "| mutation | bound-level tests that fail | cut-level tests that fail |"
echo "|---|---|---|"
for p in "${patches[@]}"; do
    name="$(basename "$p" .patch)"
    (cd "$work/src" && patch -p1 -s --no-backup-if-mismatch < "$p")
    build
    bound="$(failing $bound_tests)"
    cut="$(failing $cut_tests)"
    (cd "$work/src" && patch -p1 -R -s --no-backup-if-mismatch < "$p")
    echo "| $name | ${bound:-(none)} | ${cut:-(none)} |"
done
build
