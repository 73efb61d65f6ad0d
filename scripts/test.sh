#!/usr/bin/env bash
# The test command (README): installs what is missing, configures with warnings as errors,
# builds, and runs the whole ctest suite. Real-map tests read $TORRT_DATA_DIR (default
# ../shared/maps beside the checkout) and are skipped with a message when it is absent.
#   bash scripts/test.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
jobs=$(nproc 2>/dev/null || echo 2)

bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTORRT_WARNINGS_AS_ERRORS=ON -DTORRT_BUILD_TESTS=ON
cmake --build "$build" -j "$jobs"
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 900
