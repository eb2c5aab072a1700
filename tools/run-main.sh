#!/bin/sh
# The main job: install what is missing, build (Release), and regenerate the paper's comparison.
set -eu
cd "$(dirname "$0")/.."
sh tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
./build/bin/rlnav reproduce paper --out reproduce/paper "$@"
echo "rlnav: the report is reproduce/paper/report.md (video: reproduce/paper/improved_ddpg_best.mp4)"
