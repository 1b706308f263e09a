#!/usr/bin/env bash
# test.sh — the whole test suite, as the README and CI run it: install dependencies, build, run the
# suite, run it again built with AddressSanitizer + UndefinedBehaviorSanitizer, run the mesh-reader fuzzer
# for a bounded time. Ends with one line "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh || exit 1
passed=0 failed=0 skipped=0
tally() { # tally BUILD_DIR: add meson's counts from the last run's JSON log
  local log="$1/meson-logs/testlog.json" p f s
  if [ ! -f "$log" ]; then failed=$((failed + 1)); return; fi
  p=$(grep -c '"result": "OK"' "$log"); f=$(grep -c -E '"result": "(FAIL|TIMEOUT|ERROR|UNEXPECTEDPASS)"' "$log")
  s=$(grep -c '"result": "SKIP"' "$log")
  passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + s))
}
build() { # build DIR MESON_ARGS...
  local dir=$1; shift
  if [ ! -f "$dir/build.ninja" ]; then meson setup "$dir" "$@" >"$dir.setup.log" 2>&1 || { cat "$dir.setup.log"; return 1; }; fi
  ninja -C "$dir" >"$dir.ninja.log" 2>&1 || { tail -50 "$dir.ninja.log"; return 1; }
}

echo "== build (release)"
if build build; then
  meson test -C build --print-errorlogs --num-processes 2; tally build
else failed=$((failed + 1)); fi

echo "== build (address,undefined sanitizers)"
# intercept_tls_get_addr=0: the __tls_get_addr interceptor of GCC 12's and clang 14's runtimes takes a
# dynamic TLS block that happens to start 16 bytes into a page for a pre-2.25 glibc header and reads a
# bogus range from it, and LeakSanitizer's tracer then dies at exit ("Tracer caught signal 11", seen in CI
# on a `label --headless` run). Leaks are still found: the blocks hang off the thread's DTV, which is scanned.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp
if build build-asan -Dbuildtype=debugoptimized -Db_sanitize=address,undefined -Db_lundef=false; then
  meson test -C build-asan --print-errorlogs --num-processes 2 --timeout-multiplier 4; tally build-asan
else failed=$((failed + 1)); fi

echo "== fuzz (libFuzzer: mesh readers ${FUZZ_SECONDS:-45} s; models, sessions half that each; key scripts a quarter)"
if CC=clang CXX=clang++ build build-fuzz -Dfuzz=true -Dbuildtype=debugoptimized -Db_sanitize=address,undefined -Db_lundef=false; then
  if bash tests/fuzz/run.sh build-fuzz "${FUZZ_SECONDS:-45}"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
else failed=$((failed + 1)); fi

echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" = 0 ]
