#!/usr/bin/env bash
# Install the build dependencies from Debian 12 and build the plugin and the harness (Release).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$(id -u)" = "0" ]; then SUDO=""; else SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  g++ cmake make libeigen3-dev catch2 libfmt-dev nlohmann-json3-dev libcli11-dev libbenchmark-dev \
  python3 python3-matplotlib >/dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
