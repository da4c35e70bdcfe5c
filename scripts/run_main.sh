#!/usr/bin/env bash
# Builds the engine and runs the main job: the miniature slope-impact case (the coupled physics of
# the seed study on a short channel, ~1 minute; docs/slope_impact.md says why the Table 2 cases are
# not the default yet and how to run them), with its summary, plots and OpenVDB frames in
# out/slope_mini. On a fresh Debian 12 machine it first installs what is missing (apt-get, needs
# root or sudo). Usage: ./scripts/run_main.sh [output dir, default out/slope_mini]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target slope_impact
out="${1:-out/slope_mini}"
./build/apps/slope_impact/slope_impact --scene data/scenes/slope_impact_mini.toml --out "$out" --force
echo "main job done: see $out/ (summary.json, series.h5, force_time.png, side_view.png, front_depth.png, frames/)"
