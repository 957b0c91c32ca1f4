#!/usr/bin/env bash
# deploy/format-and-lint.sh --check, on planted files: a clean, formatted file passes; a file
# with a clang-tidy warning (0 as a null pointer: modernize-use-nullptr) and an unformatted
# file each fail it, and the output names the fault. Skips (77) without clang-format/clang-tidy
# (deploy/install-deps.sh --lint installs them).
set -euo pipefail
src=${1:?usage: lint_test.sh SOURCE_DIR}
for tool in clang-format clang-tidy; do
  command -v "$tool" >/dev/null || { echo "SKIP: no $tool (deploy/install-deps.sh --lint)"; exit 77; }
done
lint="$src/deploy/format-and-lint.sh"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

cat >"$scratch/clean.cc" <<'CC'
// A clean file: formatted, and nothing for clang-tidy to say.
#include <string>

int Length(const std::string& text) {
  return static_cast<int>(text.size());
}
CC
out=$(bash "$lint" --check "$scratch/clean.cc" 2>&1) || { echo "FAIL: a clean file fails the lint:"; echo "$out"; exit 1; }
echo "ok: a clean file passes"

# expect_failure FILE EXPECTED: the lint must exit non-zero and its output name EXPECTED.
expect_failure() {
  local file=$1 expected=$2 out rc=0
  out=$(bash "$lint" --check "$file" 2>&1) || rc=$?
  if [ "$rc" -eq 0 ]; then
    echo "FAIL: $(basename "$file") passed the lint:"
    echo "$out"
    exit 1
  fi
  if ! grep -qF -- "$expected" <<<"$out"; then
    echo "FAIL: $(basename "$file"): the output does not name '$expected':"
    echo "$out"
    exit 1
  fi
  echo "ok: $(basename "$file") fails, naming $expected"
}

cat >"$scratch/null_zero.cc" <<'CC'
// A planted clang-tidy warning: 0 as a null pointer.
int* Nothing() {
  return 0;
}
CC
clang-format --style="file:$src/.clang-format" --dry-run -Werror "$scratch/null_zero.cc" ||
  { echo "FAIL: the planted warning's file must itself be formatted"; exit 1; }
expect_failure "$scratch/null_zero.cc" "modernize-use-nullptr"

printf 'int  Unformatted( ){return 1;}\n' >"$scratch/unformatted.cc"
expect_failure "$scratch/unformatted.cc" "unformatted"
echo "PASS: the lint fails on a planted warning and an unformatted file, and passes a clean one"
