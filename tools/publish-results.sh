#!/bin/sh
# Writes the measured results that docs/results/ shows, with the commands that measure them.
#   sh tools/publish-results.sh paper      rlnav reproduce paper (defaults) -> docs/results/paper/
#   sh tools/publish-results.sh physics    rlnav reproduce physics (defaults) -> docs/results/physics/
#   sh tools/publish-results.sh bench      rlnav_bench (3 repetitions, medians) -> docs/results/bench.txt
# Needs a Release build in build/ (sh tools/run-main.sh, or cmake and cmake --build).
set -eu
cd "$(dirname "$0")/.."
case "${1:-}" in
paper)
  ./build/bin/rlnav reproduce paper --out reproduce/paper
  mkdir -p docs/results/paper
  for f in report.md comparison.csv curves.png improved_ddpg_best.png summary.md; do
    cp "reproduce/paper/$f" "docs/results/paper/$f"
  done
  echo "publish: docs/results/paper/ from reproduce/paper"
  ;;
physics)
  # The videos stay in reproduce/physics/ (megabytes); their last frames are published.
  ./build/bin/rlnav reproduce physics --out reproduce/physics
  mkdir -p docs/results/physics
  for f in report.md comparison.csv comparison_curves.csv learning_curves.png improved_ddpg_best_top.png \
    improved_ddpg_best_chase.png; do
    cp "reproduce/physics/$f" "docs/results/physics/$f"
  done
  echo "publish: docs/results/physics/ from reproduce/physics"
  ;;
bench)
  ./build/bin/rlnav_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_out=docs/results/bench.json --benchmark_out_format=json | tee docs/results/bench.txt
  ;;
*)
  echo "usage: sh tools/publish-results.sh paper|physics|bench" >&2
  exit 2
  ;;
esac
