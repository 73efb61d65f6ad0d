#!/usr/bin/env bash
# Newcomer command (README): installs the Debian 12 packages, builds torrt, and runs the main
# job on the embedded default map: plan the paper's test case 1, then fly it in simulation.
# Results go to ./torrt_out/ (path.csv, trajectory.csv, plan.json, scene.ply, scene.html, flight.*,
# *.svg); open scene.html and flight.html in a browser.
#   bash scripts/setup.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
jobs=$(nproc 2>/dev/null || echo 2)

bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTORRT_BUILD_TESTS=OFF
cmake --build "$build" -j "$jobs"
out=${TORRT_OUT:-$root/torrt_out}
# Plan (and export the embedded map, so the flight can report its clearance), then fly.
"$build/apps/torrt_plan" --preset 1 --out "$out" --export-map "$out/campus.ply"
"$build/apps/torrt_fly" --trajectory "$out" --map "$out/campus.ply" --out "$out"
echo "done: see $out/ (open $out/scene.html and $out/flight.html in a browser)"
