#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds FELT and runs its default job (any arguments
# are passed to build/felt). The default job's image goes to out/ (ignored by git), so
# running this leaves the checkout clean; `scripts/run.sh -o cloud.exr` writes elsewhere.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target felt_cli
# Options alone (no subcommand) run the default job: its image goes to out/ unless -o is
# among them. A subcommand writes where its script or its options say.
default_job=1
for arg in "$@"; do
  case "$arg" in
    -o | --output | -o?* | --output=* | demo | run | check | farm | assemble | help) default_job=0 ;;
  esac
done
if [ "$default_job" = 1 ]; then
  mkdir -p out
  exec build/felt -o out/pyroclastic_sphere.png "$@"
fi
exec build/felt "$@"
