#!/usr/bin/env bash
# Builds the engine and runs the main job: the default slope-impact case (Table 2 case 6 of the
# seed study at the coarse default lattice, docs/slope_impact.md), with its summary, plots and
# OpenVDB frames in out/case6. On a fresh Debian 12 machine it first installs what is missing
# (apt-get, needs root or sudo). Usage: ./scripts/run_main.sh [output dir, default out/case6]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target slope_impact
out="${1:-out/case6}"
./build/apps/slope_impact/slope_impact --case 6 --out "$out" --force
echo "main job done: see $out/ (summary.json, series.h5, force_time.png, side_view.png, front_depth.png, frames/)"
