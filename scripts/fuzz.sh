#!/usr/bin/env bash
# Builds the libFuzzer targets with clang + ASan + UBSan and runs each for a bounded time on
# its seed corpus (fuzz/corpus/<target>). Fails on any crash, sanitizer report or hang.
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET=60] [BUILD_DIR=build-fuzz]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
secs=${1:-60}
build=${2:-$root/build-fuzz}
bash "$root/scripts/install-deps.sh" --with-fuzz
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTORRT_BUILD_FUZZERS=ON \
  -DTORRT_SANITIZE=ON -DTORRT_BUILD_TESTS=OFF -DTORRT_BUILD_APPS=ON -DTORRT_WITH_OMPL=OFF -DTORRT_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" >/dev/null
cmake --build "$build" -j "$(nproc)" --target fuzz_map_loader fuzz_config fuzz_trajectory_csv fuzz_las_reader
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in fuzz_map_loader:map fuzz_config:config fuzz_trajectory_csv:trajectory fuzz_las_reader:las; do
  bin=${t%%:*}; corpus=${t##*:}
  work=$build/corpus-$corpus
  mkdir -p "$work" "$build/crashes"
  echo "fuzz: $bin for ${secs}s"
  "$build/fuzz/$bin" -seed=1 -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="$build/crashes/$bin-" -print_final_stats=1 "$work" "$root/fuzz/corpus/$corpus" 2>&1 | tail -n 4
done
echo "fuzz: no crashes"
