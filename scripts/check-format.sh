#!/usr/bin/env bash
# Checks that every C++ file of the repository is formatted as .clang-format says (the
# whole tree, so a changed file is checked whatever the history it came with). With
# --fix, formats them in place instead.
#   scripts/check-format.sh [--fix]
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=$(command -v clang-format-14 || command -v clang-format)
mapfile -t files < <(git ls-files '*.cpp' '*.h')
if [ "${1:-}" = --fix ]; then
  "$clang_format" -i "${files[@]}"
  exit 0
fi
report=$(mktemp)
trap 'rm -f "$report"' EXIT
if ! "$clang_format" --dry-run --Werror "${files[@]}" 2>"$report"; then
  grep -E "^[^ ].*: error:" "$report" | sed 's/:[0-9]*:[0-9]*: error: .*//' | sort -u | head -50 >&2
  echo "check-format: these files are not formatted as .clang-format says; scripts/check-format.sh --fix formats them" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
