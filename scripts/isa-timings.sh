#!/usr/bin/env bash
# The headline figure of every table in docs/performance.md under each rule kernel this
# processor runs, alternating the kernels within each round so that they share the machine's
# state (issue 14). Prints a Markdown table of the least wall time (seconds) over the rounds.
# Usage: scripts/isa-timings.sh [ROUNDS] [TRUSSPLAN]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-2}
exe=${2:-build/trussplan}
data=data
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# name | command (run with -q); "forward"/"backward" rows read enumerate's own phase times.
cases=(
  "enumerate, forward pass, 1 thread|enumerate $data/nasa-102.json --threads 1"
  "enumerate, backward pass, 1 thread|enumerate $data/nasa-102.json --threads 1"
  "enumerate, forward pass, 2 threads|enumerate $data/nasa-102.json --threads 2"
  "plan rotation (A*), end to end|plan $data/nasa-102.json --cost rotation --threads 1 -o $work/p.json"
  "plan translation (A*), end to end|plan $data/nasa-102.json --cost translation --threads 1 -o $work/p.json"
  "plan time (A*), end to end|plan $data/nasa-102.json --cost time --threads 1 -o $work/p.json"
  "plan energy (DP), end to end|plan $data/nasa-102.json --cost energy --threads 1 -o $work/p.json"
  "disassemble translation|disassemble $data/nasa-102.json --cost translation -o $work/p.json"
  "repair strut 17, rotation|repair $data/nasa-102.json --strut 17 --cost rotation -o $work/p.json"
  "score trimmed:2:0-6 (7 candidates), 2 threads|score trimmed:2:0-6 --csv $work/s.csv"
  "compare rhombus-3x3, all terms|compare $data/rhombus-3x3.json --terms all"
  "enumerate --triangle 6 (81 bits, 2 words), forward pass, 1 thread|enumerate --triangle 6 --threads 1"
  "enumerate --triangle 6 (81 bits, 2 words), backward pass, 1 thread|enumerate --triangle 6 --threads 1"
  "plan --hexagon 3 rotation (A*)|plan --hexagon 3 --cost rotation -o $work/p.json"
  "plan --hexagon 3 translation (A*)|plan --hexagon 3 --cost translation -o $work/p.json"
  "plan --hexagon 4 rotation (A*)|plan --hexagon 4 --cost rotation -o $work/p.json"
)

kernels=()
for kernel in avx512 avx2 baseline; do
  if TRUSSPLAN_KERNEL=$kernel "$exe" --version >/dev/null 2>&1; then kernels+=("$kernel"); fi
done

declare -A best
for ((round = 1; round <= rounds; ++round)); do
  for entry in "${cases[@]}"; do
    name=${entry%%|*}
    command=${entry#*|}
    for kernel in "${kernels[@]}"; do
      start=$(date +%s%N)
      # shellcheck disable=SC2086  # the command is split into its words on purpose
      TRUSSPLAN_KERNEL=$kernel "$exe" $command -q >"$work/out" 2>/dev/null || true
      seconds=$(awk -v ns=$(($(date +%s%N) - start)) 'BEGIN { printf "%.3f", ns / 1e9 }')
      case $name in
        *forward*) seconds=$(grep -oE "forward [0-9.]+" "$work/out" | cut -d' ' -f2) ;;
        *backward*) seconds=$(grep -oE "backward [0-9.]+" "$work/out" | cut -d' ' -f2) ;;
      esac
      key="$name|$kernel"
      if [ -z "${best[$key]:-}" ] || awk -v a="$seconds" -v b="${best[$key]}" 'BEGIN { exit !(a < b) }'; then
        best[$key]=$seconds
      fi
    done
  done
done

printf '| NASA truss unless named |'; for kernel in "${kernels[@]}"; do printf ' %s |' "$kernel"; done; echo
printf '|---|'; for _ in "${kernels[@]}"; do printf -- '---|'; done; echo
for entry in "${cases[@]}"; do
  name=${entry%%|*}
  printf '| %s |' "$name"
  for kernel in "${kernels[@]}"; do printf ' %s |' "${best[$name|$kernel]}"; done
  echo
done
echo "(least of $rounds rounds, seconds; $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'))"
