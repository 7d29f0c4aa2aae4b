#!/usr/bin/env bash
# Builds trussplan and its whole test suite with AddressSanitizer and UndefinedBehaviorSanitizer
# (clang, -march=native as in the normal build) under build-asan/ and runs every test there,
# including the end-to-end runs of the sanitized `trussplan` binary. Any sanitizer report (a
# memory error, a leak, undefined behaviour) makes its test fail, and so this script.
# docs/reliability.md has the measured time.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
start=$(date +%s)
cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS=-gline-tables-only -DTRUSSPLAN_SANITIZE=address,undefined \
  -DTRUSSPLAN_BUILD_BENCHMARKS=OFF
cmake --build build-asan -j "$(nproc)"
built=$(date +%s)

# halt_on_error: the first report ends the process with a failing exit code (ASan 1, LSan 23;
# UBSan cannot recover at all, -fno-sanitize-recover=all), which the tests see as a failure.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# scripts/lsan.supp: fontconfig's process-lifetime configuration (the charts' fonts), not ours.
export LSAN_OPTIONS="report_objects=1:print_suppressions=0:suppressions=$PWD/scripts/lsan.supp"
ctest --test-dir build-asan --output-on-failure -j2
done_at=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((done_at - built)) s"
