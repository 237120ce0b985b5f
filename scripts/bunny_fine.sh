#!/usr/bin/env bash
# Issue 16's target: the bunny cloud with its finest layer at cell 0.01 (2000 x 2000 x 1600
# cells, 6.4e9; the 0.1 default has 6.4e6), built on sparse caches and rendered at
# 1280x960, with its wall time and peak memory (docs/benchmarks.md, docs/gallery.md).
#   scripts/bunny_fine.sh [CELL]     (default 0.01: about 10 minutes and 5.5 GB on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
CELL=${1:-0.01}
cmake --preset release >/dev/null
cmake --build --preset release --target felt_cli
out=docs/images/bunny_cloud_cell${CELL/./}.png
# FELT_MEMORY_LIMIT makes the 16 GB budget a hard limit: a cache that would not fit is an
# error, not swap.
FELT_MEMORY_LIMIT=16G /usr/bin/time -f "wall %e s, peak resident %M KiB" \
  ./build/felt run examples/bunny_cloud.felt --set cell="$CELL" --set width=1280 --set height=960 -o "$out"
