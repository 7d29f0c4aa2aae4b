#!/usr/bin/env bash
# --time-limit S stops every long command within half a second of S (README, "Budgets"): each
# runs on an input that takes far longer than S, and must exit (0, or 21 for out of time) no
# later than S + 0.5 s of wall time, start-up, the report and the plan file included.
# Usage: time_limit_test.sh TRUSSPLAN DATA_DIR [SECONDS]
set -uo pipefail
exe=$1
data=$2
limit=${3:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

commands=(
  "enumerate --parallelogram 2x40 --threads 1"
  "enumerate --parallelogram 2x40 --threads 2"
  "enumerate --hexagon 3 --threads 2"
  "plan --hexagon 3 --cost translation -o $work/p.json"
  "plan --hexagon 3 --cost rotation --method dp -o $work/p.json"
  "plan --hexagon 4 --cost time -o $work/p.json"
  "plan $data/nasa-102.json --cost stability -o $work/p.json"
  "disassemble --hexagon 3 --cost translation -o $work/p.json"
  "disassemble --hexagon 7 --cost translation -o $work/p.json"
  "repair --hexagon 3 --strut 17 --cost translation -o $work/p.json"
  "score hexagon:3 --csv $work/s.csv"
  "compare --hexagon 3"
)

failures=0
runs=0
for command in "${commands[@]}"; do
  start=$(date +%s%N)
  # shellcheck disable=SC2086  # the command is split into its words on purpose
  "$exe" $command --time-limit "$limit" -q >"$work/out" 2>"$work/err"
  rc=$?
  elapsed_ms=$((($(date +%s%N) - start) / 1000000))
  runs=$((runs + 1))
  allowed_ms=$(awk -v s="$limit" 'BEGIN { printf "%d", (s + 0.5) * 1000 }')
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 21 ]; then
    echo "FAIL trussplan $command: exit $rc: $(tail -1 "$work/err")"
    failures=$((failures + 1))
  elif [ "$elapsed_ms" -gt "$allowed_ms" ]; then
    echo "FAIL trussplan $command: ${elapsed_ms} ms, more than ${allowed_ms} ms (exit $rc)"
    failures=$((failures + 1))
  else
    echo "ok   trussplan $command: exit $rc after ${elapsed_ms} ms"
  fi
done
echo "$((runs - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
