#!/usr/bin/env bash
# Formats the tree with clang-format and lints it with clang-tidy (.clang-tidy's check list).
#   deploy/format-and-lint.sh          format in place, then lint
#   deploy/format-and-lint.sh --check  fail if anything is unformatted (no changes), then lint
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cc' '*.h')
if [ "${1:-}" = "--check" ]; then
  clang-format --dry-run -Werror "${files[@]}"
else
  clang-format -i "${files[@]}"
fi
[ -f build/compile_commands.json ] || cmake -S . -B build >/dev/null
mapfile -t sources < <(git ls-files '*.cc')
clang-tidy -p build --quiet "${sources[@]}" 2>/dev/null | grep -E "warning:|error:" || true
