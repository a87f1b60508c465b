#!/bin/sh
# Runs every suite under AddressSanitizer + UndefinedBehaviorSanitizer, then the suites that
# use threads (those that create a thread pool) under ThreadSanitizer.
set -u
cd "$(dirname "$0")/.." || exit 1
asan="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# tests/cli/test_tables_emit.sh compiles a program against the sanitized liblutra.a: it needs the flags
export LT_TEST_SAN="$asan"
echo "== ASan + UBSan: every suite"
make --no-print-directory -j2 BUILD=build/asan SAN="$asan" OPT=-O1 WERROR=0 test || exit 1
echo "== TSan: the suites that use the thread pool"
tsan_tests=""
for f in $(grep -l -E 'lt_pool_create|lt_pool_for|threads' tests/core/test_*.c); do
  tsan_tests="$tsan_tests build/tsan/tests/$(basename "$f" .c)"
done
make --no-print-directory -j2 BUILD=build/tsan SAN="-fsanitize=thread" OPT=-O1 WERROR=0 $tsan_tests || exit 1
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" sh tests/run.sh "" $tsan_tests
