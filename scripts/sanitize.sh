#!/usr/bin/env bash
# CI's sanitizer pass: the unit tests (CTest label "unit") built in build-fuzz, the same
# clang 14 build as scripts/fuzz.sh (-O2 -g, AddressSanitizer + UndefinedBehaviorSanitizer
# with -fno-sanitize-recover=all, libFuzzer's coverage), so one instrumented build serves
# both. Builds the unit tests and the tetherland binary test_cli drives; fuzz.sh builds its
# harnesses on the same libraries.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-fuzz
scripts/configure-fuzz.sh "$build"

# The unit tests' targets, as CTest lists them (a test is named after its executable).
mapfile -t units < <(ctest --test-dir "$build" -N -L unit | awk '/Test +#[0-9]+:/ { print $3 }')
echo "== sanitizers: building ${#units[@]} unit tests in $build =="
cmake --build "$build" -j"$(nproc)" --target tetherland "${units[@]}" >/dev/null
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -L unit
