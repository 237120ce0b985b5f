#!/usr/bin/env bash
# The advection study of docs/fluids.md: Enright's deformation test at 100^3 (600 steps,
# a cell per step at the top speed) and Zalesak's notched sphere at 100^3 (300 steps),
# for every scheme of lib/felt, with wall time and peak memory. About 40 minutes on 2 cores.
#   scripts/advection_study.sh [cells]
set -euo pipefail
cd "$(dirname "$0")/.."
cells=${1:-100}
cmake --preset release >/dev/null
cmake --build --preset release --target felt_cli
printf "%-12s %-34s %8s %8s %8s %8s %8s\n" flow method volume symdiff l2 seconds MiB
run() {  # flow, then --set arguments
  local flow=$1; shift
  local t
  t=$(mktemp)
  local out
  out=$(/usr/bin/time -f "%e %M" -o "$t" ./build/felt run examples/enright.felt --set flow="$flow" --set cells="$cells" "$@")
  local method volume symdiff l2
  method=$(echo "$out" | head -1 | sed 's/^[a-z]*, method //; s/, [0-9]*^3 cells//')
  volume=$(echo "$out" | awk '/^volume/ {print $2}')
  symdiff=$(echo "$out" | awk '/^symdiff/ {print $2}')
  l2=$(echo "$out" | awk '/^l2/ {print $2}')
  printf "%-12s %-34s %8.4f %8.4f %8.4f %8s %8.0f\n" "$flow" "$method" "$volume" "$symdiff" "$l2" "$(cut -d' ' -f1 "$t")" \
    "$(awk '{print $2 / 1024}' "$t")"
  rm -f "$t"
}
for m in sl maccormack bfecc selma; do run deformation --set method=$m; done
run deformation --set method=selma2 --set scheme=maccormack
run deformation --set method=selma2 --set scheme=bfecc
run deformation --set method=selma2 --set scheme=bfecc --set reset=0.5
run deformation --set method=selma2 --set scheme=bfecc --set reset=2
for m in sl maccormack selma; do run rotation --set method=$m --set steps=$((cells * 3)); done
run rotation --set method=selma2 --set steps=$((cells * 3))
