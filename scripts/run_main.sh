#!/usr/bin/env bash
# Builds the engine and runs the main job: the default scene, with its outputs and plots in out/.
# On a fresh Debian 12 machine it first installs what is missing (apt-get, needs root or sudo).
# Usage: ./scripts/run_main.sh [output dir, default out/demo]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target simulate
out="${1:-out/demo}"
./build/apps/simulate/simulate --scene data/scenes/demo_inclined_channel.toml --out "$out" --force
echo "main job done: see $out/ (series.h5, profile.h5, series.png, profile.png)"
