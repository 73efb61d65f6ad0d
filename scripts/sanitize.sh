#!/usr/bin/env bash
# The whole ctest suite under AddressSanitizer + UndefinedBehaviorSanitizer (leak checking on),
# in its own build directory. Fails on any report.
#   bash scripts/sanitize.sh [BUILD_DIR=build-asan]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-asan}
jobs=$(nproc 2>/dev/null || echo 2)
bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTORRT_SANITIZE=ON -DTORRT_WARNINGS_AS_ERRORS=ON \
  -DTORRT_BUILD_TESTS=ON -DTORRT_BUILD_PYTHON=OFF >/dev/null  # an ASan extension cannot load into python3
cmake --build "$build" -j "$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0
export LSAN_OPTIONS=suppressions=$root/scripts/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 1500
