#!/bin/sh
# Writes the measured results that docs/results/ shows, with the commands that measure them.
#   sh tools/publish-results.sh paper      rlnav reproduce paper (defaults) -> docs/results/paper/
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
bench)
  ./build/bin/rlnav_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_out=docs/results/bench.json --benchmark_out_format=json | tee docs/results/bench.txt
  ;;
*)
  echo "usage: sh tools/publish-results.sh paper|bench" >&2
  exit 2
  ;;
esac
