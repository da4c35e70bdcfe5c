#!/usr/bin/env bash
# Builds the engine and runs the main job: Table 2 case 6 of the seed study, coarse grained x2
# (503 + 2904 spheres of 0.04 / 0.024 m, the same volumes and v_fines; packing read from
# data/packings), dx = 1 cm (the scene's; at 2 cm the load is 4-5x lower: docs/accuracy_cost.md),
# Young x 3e-2, 10 s (Table 1), with its summary, series, plots and OpenVDB frames in
# out/slope_case6. docs/slope_impact.md: what the coarse graining changes, and the paper's grain
# size (--grain-scale 1), which takes hours here. On a fresh Debian 12 machine it first installs
# what is missing (apt-get, needs root or sudo). Usage: ./scripts/run_main.sh [output dir]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target slope_impact
out="${1:-out/slope_case6}"
./build/apps/slope_impact/slope_impact --case 6 --grain-scale 2 --out "$out" --force
echo "main job done: see $out/ (summary.json, series.h5, force_time.png, side_view.png, front_depth.png, frames/)"
