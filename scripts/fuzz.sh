#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS]: builds the libFuzzer targets of tests/fuzz/ with clang, ASan and UBSan
# under build-fuzz/ (portable, as the default build: every rule kernel is compiled, the
# processor's best runs)
# and runs each for SECONDS (default 60) on a copy of its seed corpus, so that the repository is
# not modified. Prints each target's executions; fails when any target found a crash, a sanitizer
# report or an input slower than 10 s, whose input is then kept in build-fuzz/artifacts/TARGET/.
# A crash found becomes a regression input: fix it, then add the input under
# tests/fuzz/regressions/TARGET/ (ctest replays it in the normal suite).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
targets=(truss_reader plan_checker cost_expression)

scripts/install-deps.sh
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS=-gline-tables-only -DTRUSSPLAN_FUZZ=ON -DTRUSSPLAN_SANITIZE=address,undefined \
  -DTRUSSPLAN_NATIVE=OFF -DTRUSSPLAN_BUILD_TESTS=OFF -DTRUSSPLAN_BUILD_BENCHMARKS=OFF
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for target in "${targets[@]}"; do
  corpus="$work/$target/corpus"
  artifacts="build-fuzz/artifacts/$target"
  mkdir -p "$corpus" "$artifacts"
  cp tests/fuzz/corpus/"$target"/* "$corpus"/
  options=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
           -artifact_prefix="$artifacts/")
  if [ "$target" != cost_expression ]; then options+=(-dict=tests/fuzz/json.dict); fi
  log="build-fuzz/fuzz-$target.log"
  if build-fuzz/tests/fuzz/fuzz_"$target" "${options[@]}" "$corpus" >"$log" 2>&1; then
    verdict="no crash"
  else
    verdict="FAILED: see $log and $artifacts/"
    failed+=("$target")
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  units=$(find "$corpus" -type f | wc -l)
  echo "fuzz $target: ${execs:-?} executions in ${seconds} s (${rate:-?}/s), corpus" \
    "$(find tests/fuzz/corpus/"$target" -type f | wc -l) seeds -> $units inputs, peak RSS" \
    "${rss:-?} MB: $verdict"
done
if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz: crashes in ${failed[*]}" >&2
  exit 1
fi
