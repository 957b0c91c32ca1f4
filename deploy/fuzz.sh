#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with Debian's clang into build-fuzz/ and runs
# each for SECONDS (default 10), starting from its seed corpus tests/fuzz/corpus/<target>/.
# Prints one JSON line per target: {"target": ..., "execs": ..., "crashes": ...}, and exits
# non-zero when any target crashed (the crashing input is kept in build-fuzz/artifacts/; add
# it to the target's corpus with the fix). Usage: deploy/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-10}
shift || true
bash deploy/install-deps.sh --fuzz > /dev/null
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" > /dev/null
cmake --build build-fuzz -j "${JOBS:-$(nproc)}" > build-fuzz/build.log 2>&1 ||
  { tail -n 30 build-fuzz/build.log >&2; exit 2; }

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in tests/fuzz/*_fuzz.cc; do targets+=("$(basename "$f" .cc)"); done
fi
failed=0
for target in "${targets[@]}"; do
  seeds=tests/fuzz/corpus/$target
  work=build-fuzz/corpus/$target  # what the fuzzer finds; the seeds stay untouched
  artifacts=build-fuzz/artifacts/$target
  mkdir -p "$seeds" "$work" "$artifacts"
  log=build-fuzz/$target.log
  set +e
  "build-fuzz/$target" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$artifacts/" "$work" "$seeds" > "$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
  crashes=$(find "$artifacts" -type f | wc -l)
  if [ "$rc" -ne 0 ] && [ "$crashes" -eq 0 ]; then crashes=1; fi
  echo "{\"target\": \"$target\", \"execs\": ${execs:-0}, \"crashes\": $crashes}"
  if [ "$crashes" -gt 0 ]; then
    failed=1
    grep -m 5 -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" >&2 || tail -n 20 "$log" >&2
  fi
done
exit "$failed"
