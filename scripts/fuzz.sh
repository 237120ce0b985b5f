#!/usr/bin/env bash
# Coverage-guided fuzzing with libFuzzer (clang, ASan, UBSan) of the script path and the
# OBJ, PLY and .vdb readers. Usage: scripts/fuzz.sh [seconds per target] [targets...]
# (default 300 s each; targets script obj ply vdb). The corpus grows in build-fuzz/corpus;
# crashes land in build-fuzz/crashes. Each run's totals are printed at the end; the
# figures in docs/reliability.md come from here. A crash found is fixed and its input
# added to tests/fuzz/corpus/<target>/, which ctest replays in every build.
set -euo pipefail
cd "$(dirname "$0")/.."
FELT_DEPS_FUZZ=1 scripts/install-deps.sh
seconds=${1:-300}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(script obj ply vdb)
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" $(printf -- '--target felt_fuzz_%s ' "${targets[@]}")
mkdir -p build-fuzz/crashes
declare -A max_len=([script]=4096 [obj]=8192 [ply]=8192 [vdb]=65536)
declare -A seeds=([script]="tests/fuzz/corpus/script tests/lang tests/errors"
                  [obj]="tests/fuzz/corpus/obj" [ply]="tests/fuzz/corpus/ply" [vdb]="tests/fuzz/corpus/vdb")
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp"
summary=""
for t in "${targets[@]}"; do
  corpus=build-fuzz/corpus/$t
  mkdir -p "$corpus"
  log=build-fuzz/fuzz-$t.log
  # -malloc_limit_mb: one allocation over 1 GiB is a finding, as is an RSS over 2 GiB.
  # OpenVDB 10 leaks about 0.5 MiB each time a corrupt tree makes it throw (see
  # tests/lsan.supp), so over thousands of corrupt inputs the .vdb target's RSS grows
  # without any one input being at fault: it runs in fork mode, restarted when it does.
  extra=()
  [ "$t" = vdb ] && extra=(-fork=1 -ignore_ooms=1)
  build-fuzz/tests/felt_fuzz_$t "$corpus" ${seeds[$t]} "${extra[@]}" -max_total_time="$seconds" -max_len="${max_len[$t]}" \
    -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 -close_fd_mask=3 \
    -artifact_prefix=build-fuzz/crashes/$t- >"$log" 2>&1 || echo "felt_fuzz_$t stopped: see $log" >&2
  # The last status line's "#N" is the executions so far (in fork mode too).
  runs=$(grep -oE '^#[0-9]+' "$log" | tail -1 | tr -d '#' || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
  summary+="$t: $runs executions in ${seconds} s, $cov, corpus $(ls "$corpus" | wc -l) inputs"$'\n'
done
printf '%s' "$summary"
ls build-fuzz/crashes
