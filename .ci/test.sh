#!/bin/sh
# The test command: builds and runs the whole suite in Release, then again
# under AddressSanitizer + UndefinedBehaviorSanitizer (clang, leaks checked).
# Last, the pipeline parser's libFuzzer target runs for a minute from its seed
# corpus (SLSDEM_FUZZ_SECONDS, 0 to skip). Build folders: build/ and
# build-asan/. Extra ctest arguments pass through (e.g. .ci/test.sh -L unit).
set -eu
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" "$@"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DSLSDEM_SANITIZE=ON \
  -DSLSDEM_BUILD_BENCH=OFF -DSLSDEM_FUZZ=ON >/dev/null
cmake --build build-asan -j"$jobs"
ctest --test-dir build-asan --output-on-failure -j"$jobs" -LE no-sanitize "$@"
fuzz_seconds=${SLSDEM_FUZZ_SECONDS:-60}
if [ "$fuzz_seconds" -gt 0 ]; then
  corpus=$(mktemp -d)
  cp tests/fuzz/corpus/* "$corpus/"
  if ! ASAN_OPTIONS=intercept_tls_get_addr=0 build-asan/tests/fuzz/pipeline_fuzz -max_total_time="$fuzz_seconds" -print_final_stats=1 \
    -artifact_prefix="$corpus/crash-" "$corpus" >"$corpus.log" 2>&1; then
    tail -n 60 "$corpus.log" >&2
    echo "fuzzing the pipeline parser found a failing input" >&2
    exit 1
  fi
  grep -E "stat::number_of_executed_units" "$corpus.log"
  rm -rf "$corpus" "$corpus.log"
fi
