#!/usr/bin/env bash
# run.sh BUILD_DIR SECONDS — runs each libFuzzer target from its seed corpus (and the regressions) for a
# bounded time: fuzz_mesh (the mesh readers) for SECONDS, fuzz_model (the model reader, and segmenting with
# what it accepts) and fuzz_session (a labelling session reopened) for SECONDS / 2 each, fuzz_keys (the
# keystroke scripts, each key's name parsing back to it) for SECONDS / 4. A crash is saved
# under BUILD_DIR/fuzz-crashes/ and fails the run; once fixed, copy a mesh input into
# tests/fuzz/regressions/ (with the mesh extension the first byte selects), another target's input into
# its tests/fuzz/corpus-<name>/.
set -uo pipefail
b=$1 secs=$2
src=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$b/fuzz-corpus" "$b/fuzz-corpus-model" "$b/fuzz-corpus-session" "$b/fuzz-corpus-keys" "$b/fuzz-crashes"
cp -n "$src"/corpus/* "$src"/regressions/* "$b/fuzz-corpus"/ 2>/dev/null
cp -n "$src"/corpus-model/* "$b/fuzz-corpus-model"/ 2>/dev/null
cp -n "$src"/corpus-session/* "$b/fuzz-corpus-session"/ 2>/dev/null
cp -n "$src"/corpus-keys/* "$b/fuzz-corpus-keys"/ 2>/dev/null
failed=0
run() { # run TARGET SECONDS MAX_LEN TIMEOUT CORPUS
  "$b/tests/fuzz/$1" -max_total_time="$2" -rss_limit_mb=2048 -timeout="$4" -max_len="$3" \
    -artifact_prefix="$b/fuzz-crashes/$1-" -print_final_stats=1 "$5" >"$b/$1.log" 2>&1
  local rc=$?
  echo "-- $1"
  tail -6 "$b/$1.log"
  if [ $rc != 0 ]; then
    echo "fuzz: $1 FAILED (exit $rc); crash inputs in $b/fuzz-crashes/"
    failed=1
  fi
}
run fuzz_mesh "$secs" 65536 10 "$b/fuzz-corpus"
run fuzz_model "$(((secs + 1) / 2))" 131072 20 "$b/fuzz-corpus-model"
run fuzz_session "$(((secs + 1) / 2))" 8192 10 "$b/fuzz-corpus-session"
run fuzz_keys "$(((secs + 3) / 4))" 4096 10 "$b/fuzz-corpus-keys"
[ $failed = 0 ] && echo "fuzz: ok"
exit $failed
