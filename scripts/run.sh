#!/usr/bin/env bash
# Installs what is missing, builds trussplan in Release under build/ and runs it: with no
# arguments on the shipped NASA Langley 102-strut truss, otherwise as `trussplan ARGS...`.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"

if [ "$#" -eq 0 ]; then
  set -- info data/nasa-102.json
fi
exec build/trussplan "$@"
