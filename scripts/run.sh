#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds FELT and runs its default job
# (any arguments are passed to build/felt).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target felt_cli
exec build/felt "$@"
