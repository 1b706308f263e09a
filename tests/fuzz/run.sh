#!/usr/bin/env bash
# run.sh BUILD_DIR SECONDS — runs the mesh-reader fuzzer from the seed corpus (and the regressions) for a
# bounded time. A crash is saved under BUILD_DIR/fuzz-crashes/ and fails the run; copy it into
# tests/fuzz/regressions/ (with the mesh extension the first byte selects) once fixed.
set -uo pipefail
b=$1 secs=$2
src=$(cd "$(dirname "$0")" && pwd)
work="$b/fuzz-corpus"
mkdir -p "$work" "$b/fuzz-crashes"
cp -n "$src"/corpus/* "$src"/regressions/* "$work"/ 2>/dev/null
"$b/tests/fuzz/fuzz_mesh" -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
  -artifact_prefix="$b/fuzz-crashes/" -print_final_stats=1 "$work" >"$b/fuzz.log" 2>&1
rc=$?
tail -15 "$b/fuzz.log"
if [ $rc != 0 ]; then
  echo "fuzz: FAILED (exit $rc); crash inputs in $b/fuzz-crashes/"
  exit 1
fi
echo "fuzz: ok"
