#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 (build/asan, the sanitizer preset), replays fuzz/regressions/, then
# fuzzes the scene parser, the scene loader and the PLY reader for about [seconds] in total (default 60: 2/5 each
# to the parser and the loader, 1/5 to the PLY reader, whose coverage saturates sooner).
# Exits non-zero when a regression input crashes or libFuzzer finds a crash, leak, timeout or out-of-memory.
#   scripts/fuzz.sh [seconds]
# The grown corpus and any crash inputs stay in build/asan/work/<target>/ (the repository is not written).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
seconds="${1:-60}"
case "$seconds" in
  '' | *[!0-9]*) echo "usage: scripts/fuzz.sh [seconds]" >&2; exit 2 ;;
esac

source "$root/scripts/common.sh"
install_missing fuzz "${project_packages[@]}" "${clang_packages[@]}"

# The fuzz targets live in the sanitizer build (preset asan: clang-14, ASan + UBSan, LC_FUZZ), so after
# `LC_PRESET=asan scripts/test.sh` only the three targets remain to be built.
build="$root/build/asan"
forget_non_clang_cache "$build"
cmake --preset asan >/dev/null
cmake --build "$build" --target fuzz_scene_parser fuzz_scene_loader fuzz_ply_reader -j "$(nproc)"

export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0

# 1. Every input that ever crashed a target must now run clean.
shopt -s nullglob
parser_regressions=("$root"/fuzz/regressions/parser/*.pbrt)
scene_regressions=("$root"/fuzz/regressions/scene/*.pbrt)
ply_regressions=("$root"/fuzz/regressions/ply/*.ply)
replay() {  # replay TARGET FILES...
  local target="$1"
  shift
  [ $# -gt 0 ] || return 0
  if "$build/fuzz/$target" -runs=1 "$@" >"$build/replay-$target.log" 2>&1; then
    echo "fuzz: $target: $# regression input(s) ran clean"
  else
    echo "fuzz: $target: a regression input crashes again; see $build/replay-$target.log" >&2
    tail -n 40 "$build/replay-$target.log" >&2
    status=1
  fi
}
replay fuzz_scene_parser "${parser_regressions[@]}"
replay fuzz_scene_loader "${scene_regressions[@]}" "${parser_regressions[@]}"
replay fuzz_ply_reader "${ply_regressions[@]}"

# 2. Fuzz each target for its share of the time, on a fresh copy of the seed corpus.
run_fuzzer() {  # run_fuzzer TARGET SECONDS SEED_FOLDER SEED_EXTENSION DICTIONARY
  local target="$1" secs="$2" seeds="$3" ext="$4" dict="$5"
  local work="$build/work/$target"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp "$seeds"/*."$ext" "$work/corpus/"
  local rc=0
  # -max_len 8192 fits every seed and the loader's 8 KB input cap; -timeout is per input.
  "$build/fuzz/$target" "$work/corpus" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
      -malloc_limit_mb=1024 -max_len=8192 -dict="$dict" -print_final_stats=1 \
      -artifact_prefix="$work/artifacts/" >"$work/log.txt" 2>&1 || rc=$?
  local execs rate cov ft findings
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -n 1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/log.txt" | tail -n 1)"
  cov="$(grep -o 'cov: [0-9]*' "$work/log.txt" | tail -n 1 | cut -d' ' -f2)"
  ft="$(grep -o 'ft: [0-9]*' "$work/log.txt" | tail -n 1 | cut -d' ' -f2)"
  findings="$(find "$work/artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
              -o -name 'oom-*' \) | wc -l)"
  echo "fuzz: $target: ${execs:-0} executions in ${secs} s (${rate:-0} exec/s), cov ${cov:-?} ft ${ft:-?}," \
       "crashes found: $findings"
  if [ "$rc" -ne 0 ] || [ "$findings" -ne 0 ]; then
    echo "fuzz: $target: libFuzzer exited with $rc; log $work/log.txt, inputs in $work/artifacts/" >&2
    grep -m 1 -A 12 'ERROR:\|what():' "$work/log.txt" >&2 || tail -n 20 "$work/log.txt" >&2
    status=1
  fi
}
ply_secs=$(( seconds / 5 ))
parser_secs=$(( (seconds - ply_secs + 1) / 2 ))
loader_secs=$(( seconds - ply_secs - parser_secs ))
[ "$parser_secs" -gt 0 ] && run_fuzzer fuzz_scene_parser "$parser_secs" "$root/fuzz/corpus" pbrt "$root/fuzz/pbrt.dict"
[ "$loader_secs" -gt 0 ] && run_fuzzer fuzz_scene_loader "$loader_secs" "$root/fuzz/corpus" pbrt "$root/fuzz/pbrt.dict"
[ "$ply_secs" -gt 0 ] && run_fuzzer fuzz_ply_reader "$ply_secs" "$root/fuzz/corpus/ply" ply "$root/fuzz/ply.dict"

exit "$status"
