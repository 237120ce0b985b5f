#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds FELT (release preset) and runs every test but
# the full-size studies (scripts/studies.sh runs those; docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
t0=$SECONDS
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
t1=$SECONDS
ctest --preset release -j "$(nproc)"
echo "test.sh: build $((t1 - t0)) s, tests $((SECONDS - t1)) s" >&2
