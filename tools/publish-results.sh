#!/bin/sh
# Writes the measured results that docs/results/ shows, with the commands that measure them.
#   sh tools/publish-results.sh paper      rlnav reproduce paper (defaults) -> docs/results/paper/
#   sh tools/publish-results.sh physics    rlnav reproduce physics (defaults) -> docs/results/physics/
#   sh tools/publish-results.sh robustness rlnav reproduce robustness (defaults) -> docs/results/robustness/
#   sh tools/publish-results.sh bench      rlnav_bench (3 repetitions, medians) -> docs/results/bench.txt
# Needs a Release build in build/ (sh tools/run-main.sh, or cmake and cmake --build).
set -eu
cd "$(dirname "$0")/.."
# publish KIND FILE...: rlnav reproduce KIND with its defaults, then FILEs copied to docs/results/KIND/.
publish() {
  kind=$1
  shift
  ./build/bin/rlnav reproduce "$kind" --out "reproduce/$kind"
  mkdir -p "docs/results/$kind"
  for f in "$@"; do
    cp "reproduce/$kind/$f" "docs/results/$kind/$f"
  done
  echo "publish: docs/results/$kind/ from reproduce/$kind"
}
case "${1:-}" in
paper)
  publish paper report.md comparison.csv curves.png improved_ddpg_best.png summary.md
  ;;
physics)
  # The videos stay in reproduce/physics/ (megabytes); their last frames are published.
  publish physics report.md comparison.csv comparison_curves.csv learning_curves.png improved_ddpg_best_top.png \
    improved_ddpg_best_chase.png
  ;;
robustness)
  publish robustness report.md robustness.csv robustness_runs.csv robustness.png
  ;;
bench)
  ./build/bin/rlnav_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_out=docs/results/bench.json --benchmark_out_format=json | tee docs/results/bench.txt
  ;;
*)
  echo "usage: sh tools/publish-results.sh paper|physics|robustness|bench" >&2
  exit 2
  ;;
esac
