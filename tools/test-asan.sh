#!/usr/bin/env bash
# Runs the unit tests of a build made with -DSTATEBENCH_SANITIZE=ON (`make test-asan`) under
# AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer, and prints how long they took.
# Any sanitizer report stops its program with a non-zero status, so the ctest run fails on it.
#
# usage: tools/test-asan.sh BUILD_DIR JOBS
#   BUILD_DIR  the sanitized build folder (build-asan from `make test-asan`)
#   JOBS       how many tests ctest runs at once
# The scenario.ci.* gates run too (they drive the sanitized statebench executable through every
# runner); STATEBENCH_ASAN_GATES=0 leaves them out.
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: tools/test-asan.sh BUILD_DIR JOBS" >&2
  exit 2
fi
build_dir=$1
jobs=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
supp="$here/sanitizer/lsan.supp"

if [ ! -f "$build_dir/CTestTestfile.cmake" ]; then
  echo "test-asan: $build_dir has no tests; build it with -DSTATEBENCH_SANITIZE=ON first" >&2
  exit 2
fi
if ! grep -q 'STATEBENCH_SANITIZE:BOOL=ON' "$build_dir/CMakeCache.txt"; then
  echo "test-asan: $build_dir was not configured with -DSTATEBENCH_SANITIZE=ON" >&2
  exit 2
fi

# abort_on_error: a report ends the program with SIGABRT, which ctest counts as a failure even
# where a test only checks that a child process exited non-zero.
# detect_stack_use_after_return, check_initialization_order, strict_init_order and
# strict_string_checks turn on the checks that are off by default.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:strict_string_checks=1:detect_odr_violation=2:symbolize=1"
# Leaks found inside third-party libraries are suppressed one by one in lsan.supp (each with why).
export LSAN_OPTIONS="suppressions=$supp:print_suppressions=0"
# Every UBSan check is already fatal (-fno-sanitize-recover=undefined); the stack says where.
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

exclude=()
if [ "${STATEBENCH_ASAN_GATES:-1}" = 0 ]; then
  exclude=(-E '^scenario\.ci\.')
fi

start=$(date +%s)
status=0
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" --timeout 1200 "${exclude[@]}" \
  || status=$?
elapsed=$(($(date +%s) - start))
echo "test-asan: ctest took ${elapsed} s with ${jobs} jobs (exit status ${status})"
exit "$status"
