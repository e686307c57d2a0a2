#!/usr/bin/env bash
# The fuzz stage: builds the libFuzzer targets of tests/fuzz/ with clang (ASan + UBSan) and runs
# each for a bounded time on a temporary copy of its seed corpus (tests/fuzz/corpus/<target>/,
# which the run never changes). Prints the executions each target ran; exits non-zero if any
# target crashed, hung (-timeout), ran out of memory or leaked; the input that did it is kept in
# <build-dir>/fuzz-artifacts/<target>/ (reproduce: <build-dir>/bin/<target> <that file>).
# Needs clang and libclang-rt-14-dev (scripts/install-deps.sh).
# Usage: scripts/fuzz.sh [seconds-per-target, default 60] [build-dir, default build-fuzz]
# Environment: JOBS (build jobs, default nproc), FUZZ_TARGETS (a space-separated subset).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
build="${2:-build-fuzz}"
jobs="${JOBS:-$(nproc)}"
targets="${FUZZ_TARGETS:-fuzz_plugin_properties fuzz_archive_restore fuzz_json_inputs fuzz_narrow_phase fuzz_number_parser}"

cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="${CXX_FUZZ:-clang++}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHERTZMORPH_FUZZ=ON -DHERTZMORPH_BUILD_TESTS=OFF -DHERTZMORPH_BUILD_BENCH=OFF -DHERTZMORPH_LAMMPS=OFF >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" -j"$jobs" --target $targets

work="$(mktemp -d "${TMPDIR:-/tmp}/hertzmorph-fuzz.XXXXXX")"
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=0
summary=""
for target in $targets; do
  corpus="$work/$target"
  artifacts="$build/fuzz-artifacts/$target"
  mkdir -p "$corpus" "$artifacts"
  cp tests/fuzz/corpus/"$target"/* "$corpus"/
  dict=()
  if [ -f "tests/fuzz/$target.dict" ]; then dict=(-dict="tests/fuzz/$target.dict"); fi
  log="$work/$target.log"
  echo "== $target: ${seconds} s"
  status=0
  "$build/bin/$target" "$corpus" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1 || status=$?
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  [ -n "$runs" ] || runs="$(sed -n 's/^#\([0-9]*\).*DONE.*/\1/p' "$log" | tail -1)"
  if [ "$status" -ne 0 ]; then
    failed=1
    echo "   FAILED (exit $status); the end of its log:"
    tail -n 60 "$log" | sed 's/^/   | /'
    echo "   input kept in $artifacts/"
    summary+="$(printf '%-24s FAILED after %s executions' "$target" "${runs:-?}")"$'\n'
  else
    summary+="$(printf '%-24s ok, %s executions in %s s' "$target" "${runs:-?}" "$seconds")"$'\n'
  fi
done
echo
echo "fuzz summary:"
printf '%s' "$summary"
exit "$failed"
