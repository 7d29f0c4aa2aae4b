#!/usr/bin/env bash
# The rule kernels side by side on the NASA truss (docs/performance.md, issue 14): three rounds,
# each running every kernel this processor has in turn, one thread. Prints one line per run:
# the forward and backward passes of `enumerate` and the wall time of the rotation and
# translation plans, in seconds. Optional argument: another trussplan binary to time first in
# each round (e.g. an older build), labelled "other".
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/trussplan
other=${1:-}
for round in 1 2 3; do
  for kernel in ${other:+other} baseline avx2 avx512; do
    cmd=$exe
    env=(env "TRUSSPLAN_KERNEL=$kernel")
    if [ "$kernel" = other ]; then cmd=$other; env=(env); fi
    if ! "${env[@]}" "$cmd" --version >/dev/null 2>&1; then continue; fi
    out=$("${env[@]}" "$cmd" enumerate data/nasa-102.json --threads 1 -q)
    forward=$(grep -oE "forward [0-9.]+" <<<"$out" | cut -d' ' -f2)
    backward=$(grep -oE "backward [0-9.]+" <<<"$out" | cut -d' ' -f2)
    timed() { { /usr/bin/time -f %e "${env[@]}" "$cmd" "$@" >/dev/null; } 2>&1; }
    rotation=$(timed plan data/nasa-102.json --cost rotation --threads 1 -q)
    translation=$(timed plan data/nasa-102.json --cost translation --threads 1 -q)
    echo "$kernel round $round: forward $forward backward $backward rotation $rotation translation $translation"
  done
done
