#!/bin/sh
# The main job: install what is missing, build (Release), regenerate the paper's comparison on
# the grid tier, then train the improved DDPG once on the physics Burger, evaluate it and film it.
set -eu
cd "$(dirname "$0")/.."
sh tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
./build/bin/rlnav reproduce paper --out reproduce/paper "$@"
echo "rlnav: the grid report is reproduce/paper/report.md (video: reproduce/paper/improved_ddpg_best.mp4)"
# One physics-tier run in a fresh folder (earlier runs are kept).
RUN="reproduce/physics_main/run-$(date +%Y%m%d-%H%M%S)"
./build/bin/rlnav run experiments/paper/physics_improved_ddpg.yaml --out "$RUN"
./build/bin/rlnav eval "$RUN/checkpoint.bin" --episodes 100 | tee "$RUN/eval_paper.txt"
./build/bin/rlnav eval "$RUN/checkpoint.bin" --episodes 100 --random-pairs | tee "$RUN/eval_random_pairs.txt"
./build/bin/rlnav render --checkpoint "$RUN/checkpoint.bin" --camera chase --lidar --out "$RUN/greedy_chase.mp4"
./build/bin/rlnav render --checkpoint "$RUN/checkpoint.bin" --lidar --out "$RUN/greedy_top.mp4"
echo "rlnav: the physics run is $RUN (evaluations eval_*.txt, videos greedy_chase.mp4 and greedy_top.mp4)"
