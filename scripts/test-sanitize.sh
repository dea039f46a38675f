#!/usr/bin/env bash
# The sanitizer stage of the test command (scripts/test.sh calls it after the normal suite):
# builds burrow with AddressSanitizer + UndefinedBehaviorSanitizer (-DBURROW_SANITIZE=ON, -O1 -g,
# frame pointers kept, UBSan not recovering) into ./build-asan and runs the whole CTest suite there.
# Any sanitizer report fails the stage, also one from a `burrow` child process whose exit status a
# CLI test does not look at: reports go to build-asan/sanitizer-logs/, which must stay empty.
# Tests labelled `asan_slow` are left out of this run only (the LIGGGHTS round trip; docs/hardening.md).
# BURROW_SKIP_SANITIZE=1 skips the stage (for quick local runs; CI always runs it).
# Usage: bash scripts/test-sanitize.sh [extra ctest arguments, e.g. -R Scene]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${BURROW_SKIP_SANITIZE:-0}" = 1 ]; then
  echo "test-sanitize: skipped (BURROW_SKIP_SANITIZE=1)" >&2
  exit 0
fi
build=${BURROW_ASAN_DIR:-build-asan}
start=$SECONDS
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DBURROW_SANITIZE=ON -DBURROW_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)"
built=$SECONDS

logs="$PWD/$build/sanitizer-logs"
rm -rf "$logs"
mkdir -p "$logs"
# halt_on_error: the first report ends the process; detect_leaks: LeakSanitizer at exit;
# check_initialization_order/strict_init_order: static initialisation order bugs;
# detect_stack_use_after_return: stack addresses used after their function returned
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:log_path=$logs/asan"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$logs/ubsan"
export LSAN_OPTIONS="log_path=$logs/lsan"
status=0
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 1200 -LE asan_slow "$@" || status=$?

if compgen -G "$logs/*" >/dev/null; then
  echo "test-sanitize: sanitizer reports (in $logs):" >&2
  for f in "$logs"/*; do
    echo "--- $f" >&2
    cat "$f" >&2
  done
  status=1
fi
echo "test-sanitize: build $((built - start)) s, tests $((SECONDS - built)) s, status $status" >&2
exit $status
