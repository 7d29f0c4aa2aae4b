#!/usr/bin/env bash
# Installs what is missing, builds trussplan in Release under build/ and runs it: with no
# arguments it plans the shipped NASA Langley 102-strut truss (minimum rotation, plan file
# nasa-102-plan.json), otherwise runs `trussplan ARGS...`.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
# Only the command (and the viewer page it serves): scripts/test.sh builds the tests and benches.
cmake --build build -j "$(nproc)" --target trussplan

if [ "$#" -eq 0 ]; then
  set -- plan data/nasa-102.json --cost rotation -o nasa-102-plan.json
fi
exec build/trussplan "$@"
