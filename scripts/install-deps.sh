#!/usr/bin/env bash
# Installs the Debian 12 packages torrt needs to build and test. Idempotent: packages that are
# already installed are skipped, and nothing is downloaded when all are present.
# Usage: scripts/install-deps.sh [--with-fuzz]   (run as root, or with sudo available)
set -euo pipefail

pkgs=(build-essential cmake pkg-config clang-format libeigen3-dev libpcl-dev liboctomap-dev libceres-dev
      libsundials-dev libgtest-dev libgmock-dev libompl-dev libbenchmark-dev
      libproj-dev proj-data proj-bin nlohmann-json3-dev  # geo: CRS transforms, mission files
      chromium zlib1g-dev  # headless browser for test_viewer (scene.html); zlib reads its screenshots
      pybind11-dev python3-dev python3-numpy python3-pytest)  # the Python bindings and their tests
if [[ "${1:-}" == "--with-fuzz" ]]; then
  pkgs+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#pkgs[@]} packages already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
