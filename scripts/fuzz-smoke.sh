#!/usr/bin/env bash
# Short fuzzing run of every libFuzzer target in a build (the test command's
# fuzz step). Usage: scripts/fuzz-smoke.sh BUILD_DIR [SECONDS_PER_TARGET]
#   BUILD_DIR  a build configured with `cmake --preset fuzz` (targets in BUILD_DIR/fuzz)
#   SECONDS    time budget per target, default 20 (env GYRO_FUZZ_SECONDS too)
# Each target fuzz_<name> starts from a copy of fuzz/corpus/<name>/ in a
# temporary directory (the repository is never modified). Prints one line per
# target; exits non-zero when a target crashes, leaks, trips a sanitizer or
# breaks an invariant, and then keeps the reproducer and the log in
# BUILD_DIR/fuzz-failures/.
set -euo pipefail

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: $0 BUILD_DIR [SECONDS_PER_TARGET]" >&2
  exit 2
fi
build_dir=$1
seconds=${2:-${GYRO_FUZZ_SECONDS:-20}}
repo=$(cd "$(dirname "$0")/.." && pwd)
fuzz_dir="$build_dir/fuzz"

shopt -s nullglob
targets=()
for f in "$fuzz_dir"/fuzz_*; do
  if [ -f "$f" ] && [ -x "$f" ]; then targets+=("$f"); fi
done
if [ ${#targets[@]} -eq 0 ]; then
  echo "fuzz-smoke: no fuzz_* executables in $fuzz_dir (build with: cmake --preset fuzz && cmake --build --preset fuzz)" >&2
  exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/gyro-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
for exe in "${targets[@]}"; do
  name=$(basename "$exe")
  corpus_name=${name#fuzz_}
  corpus="$work/$name/corpus"
  artifacts="$work/$name/artifacts/"
  mkdir -p "$corpus" "$artifacts"
  seeds="$repo/fuzz/corpus/$corpus_name"
  nseeds=0
  if [ -d "$seeds" ]; then
    cp -R "$seeds"/. "$corpus"/
    nseeds=$(find "$corpus" -type f | wc -l)
  fi
  log="$work/$name/log.txt"
  status=0
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=1024 -print_final_stats=1 \
      -artifact_prefix="$artifacts" "$corpus" >"$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  ncorpus=$(find "$corpus" -type f | wc -l)
  if [ "$status" -eq 0 ]; then
    printf 'fuzz-smoke: %-24s ok    %ss, %s runs, corpus %s -> %s\n' "$name" "$seconds" "${runs:-?}" "$nseeds" "$ncorpus"
  else
    failures=$((failures + 1))
    keep="$build_dir/fuzz-failures/$name"
    mkdir -p "$keep"
    cp "$log" "$keep/"
    cp -R "$artifacts"/. "$keep/" 2>/dev/null || true
    printf 'fuzz-smoke: %-24s FAIL  exit %s; log and reproducer in %s\n' "$name" "$status" "$keep"
    grep -m 5 -E 'ERROR|SUMMARY|runtime error|deadly signal' "$log" | sed 's/^/    /' || true
  fi
done

if [ "$failures" -ne 0 ]; then
  echo "fuzz-smoke: $failures of ${#targets[@]} targets failed" >&2
  exit 1
fi
echo "fuzz-smoke: all ${#targets[@]} targets passed"
