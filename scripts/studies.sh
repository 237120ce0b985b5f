#!/usr/bin/env bash
# The full-size studies: the tests labelled `study` (ctest preset `studies`), each the
# size its doc quotes and asserting the doc's figures — Enright's deformation test at
# 100^3 with 600 steps and Zalesak's sphere at 64^3 (docs/fluids.md). CI runs their
# reduced forms (the same tests as reduced.*, at FELT_TEST_SIZE=small); this runs them
# whole, about 6 minutes on 2 cores. With --table, then also the table of
# docs/fluids.md, every scheme at 100^3 (scripts/advection_study.sh, about 40 minutes).
#   scripts/studies.sh [--table]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset studies
if [ "${1:-}" = --table ]; then
  scripts/advection_study.sh 100
fi
