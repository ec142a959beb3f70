#!/usr/bin/env bash
# Fuzzing (issue 9): builds the libFuzzer targets in build-fuzz (clang, TL_FUZZ=ON: ASan +
# UBSan, a UBSan report is a crash), checks that every input of tests/fuzz/known_failures.txt
# still fails there, then runs each harness for FUZZ_SECONDS (default 60) on a scratch copy
# of its seed corpus (tests/fuzz/corpus/<harness>/, the built-in scenarios, and the found
# inputs of tests/fuzz/regressions/<harness>/ that are not known failures). Prints one line
# per harness with libFuzzer's count of executions. Exits 1 on any crash, sanitizer report,
# timeout, out-of-memory or contract violation (tests/fuzz/harness.h), and prints where the
# input that did it was saved. The committed corpus is never written.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${FUZZ_SECONDS:-60}
# libFuzzer's seed: fixed by default, so that CI replays the same input sequence (up to
# its time budget) and a found input is reproducible; FUZZ_SEED=0 draws a fresh one.
seed=${FUZZ_SEED:-1}
harnesses=(fuzz_scenario fuzz_inputs_csv fuzz_sweep_spec)
build=build-fuzz
run=$build/fuzz-run

# Build: only the fuzz targets and the libraries they link.
echo "== fuzz: building $build (clang 14, -fsanitize=fuzzer,address,undefined) =="
scripts/configure-fuzz.sh "$build"
cmake --build "$build" -j"$(nproc)" --target "${harnesses[@]}" >/dev/null

# Known failures: "harness/file [sanitizer|crash|timeout]" lines, comments after '#'.
known_of() {
  sed 's/#.*//' tests/fuzz/known_failures.txt | awk -v h="$1/" 'index($1, h) == 1 { print substr($1, length(h) + 1) }'
}

rm -rf "$run"
mkdir -p "$run/tmp"
export TMPDIR=$PWD/$run/tmp  # the base folder of fuzz_scenario and fuzz_sweep_spec for relative paths
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=0
summary=()
for h in "${harnesses[@]}"; do
  bin=$build/tests/fuzz/$h
  dir=$run/$h
  mkdir -p "$dir/corpus" "$dir/artifacts" "$dir/known"
  mapfile -t known < <(known_of "$h")
  declare -A is_known=()
  for f in "${known[@]}"; do [[ -n "$f" ]] && is_known[$f]=1; done

  # Every known failure must still fail under the sanitizers, within the run's time and
  # memory limits (a timeout is a failure): the list only shrinks.
  for f in "${known[@]}"; do
    [[ -n "$f" ]] || continue
    if "$bin" -rss_limit_mb=2048 -timeout=10 "tests/fuzz/regressions/$h/$f" >"$dir/known/$f.log" 2>&1; then
      echo "fuzz: $h: tests/fuzz/regressions/$h/$f now meets the contract: remove it from tests/fuzz/known_failures.txt"
      failed=1
    fi
  done

  # The scratch corpus: seeds, built-ins (scenario harness) and passing found inputs.
  cp tests/fuzz/corpus/"$h"/* "$dir/corpus/"
  [[ $h == fuzz_scenario ]] && for f in scenarios/*.yaml; do cp "$f" "$dir/corpus/builtin_$(basename "$f")"; done
  if [[ -d tests/fuzz/regressions/$h ]]; then
    for f in tests/fuzz/regressions/"$h"/*; do
      [[ -f $f ]] || continue
      [[ -n ${is_known[$(basename "$f")]:-} ]] || cp "$f" "$dir/corpus/regression_$(basename "$f")"
    done
  fi
  unset is_known
  dict=()
  [[ -f tests/fuzz/$h.dict ]] && dict=(-dict="tests/fuzz/$h.dict")

  # The run: one process, bounded time, memory and time per input.
  rc=0
  "$bin" -seed="$seed" -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$dir/artifacts/" "${dict[@]}" "$dir/corpus" >"$dir/log" 2>&1 || rc=$?
  runs=$(grep -oE 'Done [0-9]+ runs in [0-9]+ second' "$dir/log" | tail -1 | awk '{ print $2, $5 }' || true)
  if [[ $rc -eq 0 && -n $runs ]]; then
    summary+=("$h: ${runs% *} executions in ${runs#* } s, no crash")
  else
    failed=1
    execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$dir/log" | grep -oE '[0-9]+$' || echo "?")
    artifact=$(ls -1 "$dir"/artifacts/* 2>/dev/null | head -1 || true)
    what=$(grep -m1 -E 'CONTRACT VIOLATION|runtime error|ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)' "$dir/log" | cut -c1-300 || true)
    summary+=("$h: FAILED after ${execs} executions (exit $rc): ${what:-see the log}")
    summary+=("  input: ${artifact:-none saved}   log: $dir/log")
  fi
done

echo "== fuzz: ${secs} s per harness =="
printf '%s\n' "${summary[@]}"
exit "$failed"
