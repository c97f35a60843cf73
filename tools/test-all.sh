#!/usr/bin/env bash
# The whole test suite, as CI runs it: the release build and its tests, the same tests under
# AddressSanitizer + UndefinedBehaviorSanitizer, and a libFuzzer run of the scene parser
# (TANDEM_FUZZ_SECONDS, default 60; 0 skips it).
# Idempotent: build folders are reused.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${TANDEM_JOBS:-2}

# Each stage prints its name, and the time the previous one took (CI output shows where time goes).
stage_started=$SECONDS
stage() {
  [ -n "${stage_name:-}" ] && echo "== ${stage_name}: $((SECONDS - stage_started)) s"
  stage_name=$1
  stage_started=$SECONDS
  [ -n "$stage_name" ] && echo "== $stage_name"
  return 0
}

stage "release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

stage "sanitizer build (ASan + UBSan) and tests"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTANDEM_SANITIZE=ON -DTANDEM_BUILD_BENCHMARKS=OFF
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

# The scene-parser fuzzer, in one process. Its seeds are tools/fuzz/corpus (among them the
# inputs of the bugs it found) and the bundled scenes; a crash, a leak or an input that takes it
# past 4 GB fails the stage, and libFuzzer writes that input to build-fuzz/ (crash-*, leak-*,
# oom-*). The parser's size limits (docs/scene-format.md, "Limits") keep a run near 0.5 GB. The
# timeout ends a run wedged in libFuzzer's out-of-memory report (its heap profile of a multi-GB
# heap took more than 10 minutes here) instead of CI's time.
fuzz_seconds=${TANDEM_FUZZ_SECONDS:-60}
if [ "$fuzz_seconds" != "0" ]; then
  stage "scene-parser fuzzer (${fuzz_seconds} s)"
  CXX=clang++ cmake -S tools/fuzz -B build-fuzz
  cmake --build build-fuzz -j"$jobs"
  corpus=$(mktemp -d)
  trap 'rm -rf "$corpus"' EXIT
  cp tools/fuzz/corpus/* scenes/*.yaml "$corpus"/
  timeout -k 10 $((fuzz_seconds + 300)) \
    build-fuzz/scene_fuzzer -max_total_time="$fuzz_seconds" -rss_limit_mb=4096 -artifact_prefix=build-fuzz/ "$corpus"
fi
stage ""
echo "== all test stages passed in ${SECONDS} s"
