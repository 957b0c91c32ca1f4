#!/usr/bin/env bash
# Checks every #include "..." of the tree against the layout's dependency rule and exits
# non-zero naming each file:line that points upwards or sideways. Usage: check-layout.sh [ROOT]
#
# The rule (each library may include itself and those listed; see common/CMakeLists.txt):
#   base    -> (nothing)          nn   -> base           plan -> base
#   config  -> base               sim  -> base config
#   rl      -> base config sim nn proto
#   agents  -> base config sim nn plan rl proto
#   net     -> base config sim nn plan rl agents proto
#   learner, worker -> every common library and proto, never each other
#   bench   -> all of the above;  tools -> all of the above and bench
#   python  -> all of the above and bench, never tools (the Python module)
#   tests/<library>/ -> what <library> may include, <library> itself and its own folder;
#   tests/system/, tests/fuzz/ -> everything tools may include, and their own folder.
# Also: no source file sits directly in common/.
set -uo pipefail
root=${1:-"$(cd "$(dirname "$0")/.." && pwd)"}
cd "$root" || exit 2

declare -A allowed=(
  [base]=""
  [config]="base"
  [sim]="base config"
  [nn]="base"
  [plan]="base"
  [rl]="base config sim nn proto"
  [agents]="base config sim nn plan rl proto"
  [net]="base config sim nn plan rl agents proto"
  [learner]="base config sim nn plan rl agents net proto"
  [worker]="base config sim nn plan rl agents net proto"
  [bench]="base config sim nn plan rl agents net proto learner worker"
  [tools]="base config sim nn plan rl agents net proto learner worker bench"
  [python]="base config sim nn plan rl agents net proto learner worker bench"
  [proto]=""
)
allowed[system]="${allowed[tools]} tools"
allowed[fuzz]="${allowed[system]}"

failures=0
for f in common/*.h common/*.cc; do
  if [ -e "$f" ]; then
    echo "check-layout: $f: a source file directly in common/ (each belongs to one library folder)" >&2
    failures=$((failures + 1))
  fi
done

rules=$(for lib in "${!allowed[@]}"; do echo "$lib=${allowed[$lib]}"; done)
# One pass over every include line: file:line:text -> a violation line per bad include.
violations=$(
  find common learner worker tools bench proto python tests -type f \( -name '*.h' -o -name '*.cc' \) \
    2>/dev/null | sort | xargs -r grep -nHE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' |
    awk -v rules="$rules" '
      BEGIN {
        n = split(rules, lines, "\n")
        for (i = 1; i <= n; i++) {
          eq = index(lines[i], "="); lib = substr(lines[i], 1, eq - 1)
          known[lib] = 1; may[lib] = " " substr(lines[i], eq + 1) " "
        }
      }
      # The library a file belongs to (tests/<lib>/ checks as <lib>), or "" outside the rule.
      function file_lib(f,   p) {
        split(f, p, "/")
        if (p[1] == "common") return (length(p) >= 3) ? p[2] : ""
        if (p[1] == "tests") return (length(p) >= 3) ? p[2] : ""
        return p[1]
      }
      # The library an include names: "common/sim/world.h" -> sim, "wire.pb.h" -> proto.
      function include_lib(inc,   p) {
        if (inc ~ /\.pb\.h$/) return "proto"
        split(inc, p, "/")
        if (p[1] == "common" && length(p) >= 3) return p[2]
        if (p[1] == "tests" && length(p) >= 3) return "tests/" p[2]
        if (p[1] == "learner" || p[1] == "worker" || p[1] == "tools" || p[1] == "bench" ||
            p[1] == "python") return p[1]
        return "?"
      }
      {
        file = $0; sub(/:.*/, "", file)
        rest = substr($0, length(file) + 2); line = rest; sub(/:.*/, "", line)
        inc = rest; sub(/^[^"]*"/, "", inc); sub(/".*/, "", inc)
        lib = file_lib(file)
        if (lib == "") next
        if (!(lib in known)) { print file ":" line ": folder \"" lib "\" is not in the rule"; next }
        target = include_lib(inc)
        if (target == "?") {
          print file ":" line ": includes \"" inc "\", which names no library"
        } else if (target ~ /^tests\//) {
          if (!(file ~ /^tests\// && target == "tests/" lib))
            print file ":" line ": includes \"" inc "\", a helper of another test folder"
        } else if (target != lib && index(may[lib], " " target " ") == 0) {
          print file ":" line ": " lib " may not include " target " (\"" inc "\"); " lib \
                " may use:" (may[lib] == "  " ? " nothing" : may[lib])
        }
      }'
)
if [ -n "$violations" ]; then
  sed 's/^/check-layout: /' <<<"$violations" >&2
  failures=$((failures + $(wc -l <<<"$violations")))
fi

if [ "$failures" -gt 0 ]; then
  echo "check-layout: $failures violation(s) of the dependency rule" >&2
  exit 1
fi
echo "check-layout: every #include follows the rule"
