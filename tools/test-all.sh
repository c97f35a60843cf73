#!/usr/bin/env bash
# The whole test suite, as CI runs it: the release build and its tests, the same test programs
# linked against an AddressSanitizer + UndefinedBehaviorSanitizer build of the library, and
# libFuzzer runs of the scene parser and of the service's request parsing (TANDEM_FUZZ_SECONDS in
# all, default 60; 0 skips them).
# Idempotent: build folders are reused.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${TANDEM_JOBS:-2}
# The distance fields the tests build are cached in the build folder, not in the user's home.
export TANDEM_FIELD_CACHE="$PWD/build/field-cache"

# Each stage prints its name, and the time the previous one took (CI output shows where time goes).
stage_started=$SECONDS
stage() {
  [ -n "${stage_name:-}" ] && echo "== ${stage_name}: $((SECONDS - stage_started)) s"
  stage_name=$1
  stage_started=$SECONDS
  [ -n "$stage_name" ] && echo "== $stage_name"
  return 0
}

# One build folder for both stages: the test programs' objects compile once and link twice,
# against the library and against its sanitized twin (CMakeLists.txt, TANDEM_SANITIZED_TESTS).
# The sanitized library is UBSan without its alignment, null and pointer-overflow checks, which
# double the compile time of the numeric sources (TANDEM_SANITIZE_SKIP); ASan still stops null
# dereferences and every out-of-bounds access.
stage "release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTANDEM_SANITIZED_TESTS=ON \
  -DTANDEM_SANITIZE_SKIP=alignment,null,pointer-overflow
cmake --build build -j"$jobs"
# The sanitized programs are built in the next stage; until then ctest lists a placeholder
# `test_<module>_sanitized_NOT_BUILT` for each, which this stage leaves out.
ctest --test-dir build --output-on-failure -j"$jobs" -LE sanitized -E '_sanitized_NOT_BUILT$'

stage "sanitizer build (ASan + UBSan) and tests"
cmake --build build -j"$jobs" --target sanitized
# Left to the release stage: the long numeric runs (whole bundled plans with penalties, dense
# random-pose sweeps of mesh pairs, gain searches, the optimal timing of case 2, the sweeps that
# compare their rows with separate plans), the service's load test and the headless-browser
# report tests. Under the sanitizers each takes minutes or tens of seconds and runs only code
# that the shorter tests of the same modules also run here (the sweep's command line: its
# progress and draw-only tests).
sanitizer_skip='BundledScene[A-Za-z]*\.PenaltiesKeep|BundledRouteScene\.|MapWitness\.ConsistentOverRandomPoses|MeshProxyIsConservative'
sanitizer_skip+='|GainSearch\.|PaperCase2Optimal|ServiceLoad\.|ChromiumRender\.'
sanitizer_skip+='|FieldWorld\.Geb079CorridorPlans|MovingCovers\.PaperMeshesPlans'
sanitizer_skip+='|SweepCli\.(ARowIsWhat|AMapRowIsWhat|BothTimingsGiveARow|TheSameRowsWhateverJobsIs)'
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build --output-on-failure -j"$jobs" -L sanitized -E "$sanitizer_skip"

# The fuzzers, one after the other: the scene parser (seeds: tools/fuzz/corpus, among them the
# inputs of the bugs it found, and the bundled scenes) and the service's request parsing (seeds:
# tools/fuzz/requests). TANDEM_FUZZ_SECONDS (default 60) is split between them. A crash, a leak
# or an input that takes one past 4 GB fails the stage, and libFuzzer writes that input to
# build-fuzz/ (crash-*, leak-*, oom-*). The parser's size limits (docs/scene-format.md,
# "Limits") keep a run near 0.5 GB. The timeout ends a run wedged in libFuzzer's out-of-memory
# report (its heap profile of a multi-GB heap took more than 10 minutes here) instead of CI's time.
fuzz_seconds=${TANDEM_FUZZ_SECONDS:-60}
if [ "$fuzz_seconds" != "0" ]; then
  stage "fuzzers: scene parser and service requests (${fuzz_seconds} s in all)"
  CXX=clang++ cmake -S tools/fuzz -B build-fuzz
  cmake --build build-fuzz -j"$jobs"
  scene_corpus=$(mktemp -d)
  request_corpus=$(mktemp -d)
  trap 'rm -rf "$scene_corpus" "$request_corpus"' EXIT
  cp tools/fuzz/corpus/* scenes/*.yaml "$scene_corpus"/
  cp tools/fuzz/requests/* "$request_corpus"/
  half=$(( (fuzz_seconds + 1) / 2 ))
  timeout -k 10 $((half + 300)) \
    build-fuzz/scene_fuzzer -max_total_time="$half" -rss_limit_mb=4096 -artifact_prefix=build-fuzz/ "$scene_corpus"
  timeout -k 10 $((half + 300)) \
    build-fuzz/request_fuzzer -max_total_time="$half" -rss_limit_mb=4096 -artifact_prefix=build-fuzz/ "$request_corpus"
fi
stage ""
echo "== all test stages passed in ${SECONDS} s"
