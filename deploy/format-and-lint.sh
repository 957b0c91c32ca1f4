#!/usr/bin/env bash
# Formats the tree with clang-format and lints it with clang-tidy (.clang-tidy's check list).
#   deploy/format-and-lint.sh                  format every file in place, then lint
#   deploy/format-and-lint.sh --check          CI (.ci/run): fail if any file is unformatted or
#                                              clang-tidy warns; changes nothing
#   deploy/format-and-lint.sh --check FILE...  the same on these files only
# Exits 1 naming each unformatted file and printing each warning; 0 when all is clean.
# clang-format covers every tracked and new C++ file (3 s). clang-tidy costs 1-20 CPU seconds
# a file (2026-12-18: common/base/status.cc 0.9 s, common/agents/eval_report.cc 7.2 s; 41
# files of the tree took over 11 CPU minutes), so the tree's 155 .cc files would take 40 CPU
# minutes or more, 20 minutes on 2 idle cores: too long for every CI run. So it covers the
# .cc files changed since LINT_BASE (a commit that every clone has, since a fresh clone has no
# other branch to compare with), those that include a changed header, and any new untracked
# ones. LINT_BASE=all lints everything. The base is the commit where the swarm work was linted
# (2026-12-24): clang-tidy over the 131 files changed since the base before it (the cluster
# work, whose 93 files' warnings were fixed on 2026-12-18), or including a changed header,
# took about 10 minutes of a CI run and its 6 warnings were fixed; files no change since
# 2026-12-18 touched were not linted again, so the base is not a claim that the whole tree is
# clean. clang-tidy reads the compile
# commands of build/ (deploy/build.sh writes them; generated headers such as wire.pb.h must
# exist), and a file outside them (a planted test file) is read as C++20 from the root. The
# root's .clang-format and .clang-tidy apply to every file named, wherever it lies.
set -euo pipefail
cd "$(dirname "$0")/.."
LINT_BASE=${LINT_BASE:-45140a36906e1420e2ef57dc9fb63eaeb6f5b5a2}
check=0
if [ "${1:-}" = "--check" ]; then
  check=1
  shift
fi
if [ $# -gt 0 ]; then
  format_files=("$@")
  lint_files=()
  for f in "$@"; do case "$f" in *.cc) lint_files+=("$f") ;; esac; done
else
  mapfile -t format_files < <(git ls-files '*.cc' '*.h'; git ls-files -o --exclude-standard '*.cc' '*.h')
  if [ "$LINT_BASE" = all ]; then
    mapfile -t lint_files < <(git ls-files '*.cc')
  else
    mapfile -t changed < <(git diff --name-only --diff-filter=d "$LINT_BASE" -- '*.cc' '*.h'
      git ls-files -o --exclude-standard '*.cc' '*.h')
    lint_files=()
    for f in "${changed[@]}"; do
      case "$f" in
        *.cc) lint_files+=("$f") ;;
        *.h) mapfile -t -O "${#lint_files[@]}" lint_files < <(git grep -l -F "#include \"$f\"" -- '*.cc' || true) ;;
      esac
    done
    mapfile -t lint_files < <(printf '%s\n' "${lint_files[@]}" | sort -u | grep -v '^$' || true)
  fi
fi

failed=0
if [ "$check" = 1 ]; then
  if ! clang-format --style="file:$PWD/.clang-format" --dry-run -Werror "${format_files[@]}"; then
    echo "format-and-lint: unformatted files (run deploy/format-and-lint.sh to format them)" >&2
    failed=1
  fi
else
  clang-format --style="file:$PWD/.clang-format" -i "${format_files[@]}"
fi

[ -f build/compile_commands.json ] || cmake -S . -B build >/dev/null
in_db=()
outside_db=()
for f in "${lint_files[@]}"; do
  [ -f "$f" ] || continue
  if grep -qF "\"file\": \"$(realpath "$f")\"" build/compile_commands.json; then
    in_db+=("$f")
  else
    outside_db+=("$f")
  fi
done
echo "format-and-lint: ${#format_files[@]} files format-checked; clang-tidy on ${#in_db[@]} + ${#outside_db[@]} files (base ${LINT_BASE:0:12})" >&2
reports=$(mktemp -d)
trap 'rm -rf "$reports"' EXIT
# One clang-tidy per core, four files each, each writing a report of its own (so no two
# processes interleave their lines in one file).
if [ ${#in_db[@]} -gt 0 ]; then
  printf '%s\0' "${in_db[@]}" | xargs -0 -n 4 -P "$(nproc)" sh -c \
    'clang-tidy --config-file=.clang-tidy -p build --quiet "$@" > "$(mktemp -p "$0")" 2>/dev/null || true' \
    "$reports"
fi
if [ ${#outside_db[@]} -gt 0 ]; then
  clang-tidy --config-file=.clang-tidy --quiet "${outside_db[@]}" -- -std=c++20 -I. -Ibuild/proto >"$reports/outside" 2>/dev/null || true
fi
report="$reports/all"
cat "$reports"/* > "$report.tmp" 2>/dev/null || true
mv "$report.tmp" "$report"
if grep -qE "(warning|error):" "$report"; then
  grep -E -A3 "(warning|error):" "$report" >&2
  echo "format-and-lint: clang-tidy found $(grep -cE "(warning|error):" "$report") problem(s)" >&2
  failed=1
fi
exit "$failed"
