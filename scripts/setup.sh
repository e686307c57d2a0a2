#!/usr/bin/env bash
# Install the dependencies from Debian 12 and build the plugin, the harness and the tests (Release).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
