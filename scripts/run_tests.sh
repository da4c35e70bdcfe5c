#!/usr/bin/env bash
# Builds the engine and runs the whole test suite. On a fresh Debian 12 machine it first installs
# what is missing (apt-get, needs root or sudo). Usage: ./scripts/run_tests.sh [ctest args...]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure --no-tests=error "$@"
