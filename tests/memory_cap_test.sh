#!/usr/bin/env bash
# --max-memory caps the process's resident memory (README, "Budgets"): every long command, run
# under a range of small budgets, either finishes or stops (exit 20; 21 where a time limit is
# given), and neither its own report of peak resident memory nor /usr/bin/time's exceeds the
# budget by more than 10 % plus a fixed allowance for the program itself (its code and
# libraries: about 14 MiB resident before any engine runs).
# Usage: memory_cap_test.sh TRUSSPLAN DATA_DIR [BUDGET_MIB...]
set -uo pipefail
exe=$1
data=$2
shift 2
budgets=("$@")
if [ "${#budgets[@]}" -eq 0 ]; then budgets=(24 48 96 192); fi
allowance_kib=$((16 * 1024))
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

commands=(
  "enumerate $data/nasa-102.json --threads 2"
  "enumerate $data/nasa-102.json --threads 1 --first 0,0:T"
  "plan $data/nasa-102.json --cost time --method dp -o $work/p.json"
  "plan $data/nasa-102.json --cost translation --method astar -o $work/p.json"
  "plan --hexagon 3 --cost translation --time-limit 8 -o $work/p.json"
  "plan --hexagon 3 --cost rotation --method dp --time-limit 8 -o $work/p.json"
  "disassemble $data/nasa-102.json --cost translation -o $work/p.json"
  "repair $data/nasa-102.json --strut 17 --cost rotation -o $work/p.json"
  "score $data/nasa-102.json $data/rhombus-3x3.json --csv $work/s.csv"
  "compare $data/nasa-102.json --pareto rotation,translation"
)

failures=0
runs=0
for mib in "${budgets[@]}"; do
  cap_kib=$((mib * 1024 * 11 / 10 + allowance_kib))
  for command in "${commands[@]}"; do
    # shellcheck disable=SC2086  # the command is split into its words on purpose
    /usr/bin/time -f '%M' -o "$work/rss" "$exe" $command --max-memory "${mib}M" -q \
      >"$work/out" 2>"$work/err"
    rc=$?
    runs=$((runs + 1))
    rss_kib=$(tail -1 "$work/rss")
    # The command's own report ("N MiB resident at peak"), where it prints one, counts too.
    reported=$(grep -oE '[0-9.]+ MiB resident at peak' "$work/out" | head -1 | cut -d' ' -f1)
    if [ -n "$reported" ]; then
      reported_kib=$(awk -v m="$reported" 'BEGIN { printf "%d", m * 1024 }')
      if [ "$reported_kib" -gt "$rss_kib" ]; then rss_kib=$reported_kib; fi
    fi
    if [ "$rc" -ne 0 ] && [ "$rc" -ne 20 ] && [ "$rc" -ne 21 ]; then
      echo "FAIL ($mib MiB) trussplan $command: exit $rc: $(tail -1 "$work/err")"
      failures=$((failures + 1))
    elif [ "$rss_kib" -gt "$cap_kib" ]; then
      echo "FAIL ($mib MiB) trussplan $command: peak resident $((rss_kib / 1024)) MiB, more than $((cap_kib / 1024)) MiB (exit $rc)"
      failures=$((failures + 1))
    else
      echo "ok   ($mib MiB) trussplan $command: exit $rc, peak resident $((rss_kib / 1024)) MiB"
    fi
  done
done
echo "$((runs - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
