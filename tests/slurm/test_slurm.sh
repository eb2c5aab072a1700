#!/bin/sh
# The sweep's Slurm backend on a real single-node cluster (tools/slurm-local.sh): a small sweep
# through sbatch gives the same per-trial results as the local backend, and an array task
# cancelled with scancel mid-run and resubmitted with --resume finishes with the same results.
# Usage: sh tests/slurm/test_slurm.sh BUILD_DIR [quick]   (quick: the first comparison alone)
set -eu
cd "$(dirname "$0")/../.."
SRC=$PWD
RLNAV=$(cd "${1:-build}" && pwd)/bin/rlnav
export RLNAV_SLURM_DIR=${RLNAV_SLURM_DIR:-/tmp/rlnav-slurm-test}
W=$(mktemp -d /tmp/rlnav_slurm_test.XXXXXX)
sh tools/slurm-local.sh start
export SLURM_CONF=$RLNAV_SLURM_DIR/slurm.conf
trap 'scancel -u "$(id -un)" 2>/dev/null || true; sh tools/slurm-local.sh stop' EXIT
fail() { echo "test_slurm: FAILED: $*" >&2; exit 1; }

# Bounded wait until none of our jobs is queued or running.
wait_idle() {
  i=0
  while [ -n "$(squeue -h -u "$(id -un)" 2>/dev/null)" ]; do
    i=$((i + 1))
    [ $i -gt "${1:-300}" ] && { squeue; fail "jobs still queued after ${1:-300} s"; }
    sleep 1
  done
}

# Per-trial results without the timing columns of episodes.csv (found by name in its header).
results() {
  for f in $(cd "$1" && find trials -name episodes.csv | sort); do
    echo "== $f"
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) t[i] = ($i == "wall_time_s" || $i == "cpu_time_s") }
             { s = ""; n = 0; for (i = 1; i <= NF; i++) if (!t[i]) s = s (n++ ? "," : "") $i; print s }' "$1/$f"
    cat "$1/$(dirname "$f")/train.csv"
  done
}

cat > "$W/small.yaml" <<SPEC
configs: [$SRC/experiments/paper/grid_improved_ddpg.yaml]
grid:
  agent.actor_lr: [1.0e-5, 3.0e-5]
  train.episodes: [30]
seeds: [0, 1]
slurm: {time: "00:10:00"}
SPEC
"$RLNAV" sweep "$W/small.yaml" --out "$W/local" --jobs 2 > "$W/local.log" 2>&1 || fail "local sweep (log $W/local.log)"
"$RLNAV" sweep "$W/small.yaml" --backend slurm --out "$W/slurm" --jobs 2 || fail "slurm submission"
wait_idle 300
"$RLNAV" sweep status "$W/slurm"
[ -f "$W/slurm/summary.md" ] || fail "the aggregation job wrote no summary.md"
results "$W/local" > "$W/local.txt"
results "$W/slurm" > "$W/slurm.txt"
[ -s "$W/local.txt" ] || fail "no local results"
cmp "$W/local.txt" "$W/slurm.txt" || fail "slurm and local results differ"
cmp "$W/local/summary.csv" "$W/slurm/summary.csv" || fail "slurm and local summaries differ"
echo "test_slurm: the Slurm sweep equals the local one"
if [ "${2:-}" = quick ]; then
  rm -rf "$W"
  echo "test_slurm: passed (quick)"
  exit 0
fi

# A task cancelled mid-run, then resubmitted with --resume.
cat > "$W/long.yaml" <<SPEC
configs: [$SRC/experiments/paper/grid_improved_ddpg.yaml]
grid:
  train.episodes: [200]
  train.checkpoint_interval_s: [0]
seeds: [3, 4]
SPEC
"$RLNAV" sweep "$W/long.yaml" --out "$W/long_local" --jobs 2 > "$W/long_local.log" 2>&1 || fail "local sweep (log $W/long_local.log)"
"$RLNAV" sweep "$W/long.yaml" --backend slurm --out "$W/long_slurm" --jobs 1 || fail "slurm submission"
f="$W/long_slurm/trials/grid_improved_ddpg__episodes=200__checkpoint_interval_s=0/seed3/episodes.csv"
i=0
while [ "$(cat "$f" 2>/dev/null | wc -l)" -lt 30 ]; do
  i=$((i + 1)); [ $i -gt 600 ] && fail "the first trial did not start"; sleep 0.2
done
scancel -u "$(id -un)"
wait_idle 60
[ -f "$W/long_slurm/trials/grid_improved_ddpg__episodes=200__checkpoint_interval_s=0/seed3/summary.json" ] && fail "the cancelled trial finished anyway"
"$RLNAV" sweep status "$W/long_slurm"
"$RLNAV" sweep "$W/long.yaml" --backend slurm --out "$W/long_slurm" --resume --jobs 2 || fail "resubmission"
wait_idle 300
"$RLNAV" sweep status "$W/long_slurm"
results "$W/long_local" > "$W/a.txt"
results "$W/long_slurm" > "$W/b.txt"
cmp "$W/a.txt" "$W/b.txt" || fail "the cancelled and resubmitted sweep differs from the local one"
echo "test_slurm: a cancelled task resumed to the same results"

# The time-limit warning (#SBATCH --signal=B:USR1@...), sent by hand: the task checkpoints and
# requeues itself, and the requeued task finishes with the same results.
"$RLNAV" sweep "$W/long.yaml" --backend slurm --out "$W/warned" --jobs 1 || fail "slurm submission"
f="$W/warned/trials/grid_improved_ddpg__episodes=200__checkpoint_interval_s=0/seed3/episodes.csv"
i=0
while [ "$(cat "$f" 2>/dev/null | wc -l)" -lt 30 ]; do
  i=$((i + 1)); [ $i -gt 600 ] && fail "the first trial did not start"; sleep 0.2
done
job=$(squeue -h -u "$(id -un)" -n rlnav-sweep -t R -o %i | head -1)
scancel --batch --signal=USR1 "$job"
i=0
until grep -q "requeued" "$W"/warned/logs/*.out 2>/dev/null; do
  i=$((i + 1)); [ $i -gt 300 ] && fail "the warned task did not requeue itself"; sleep 0.2
done
# Slurm holds a requeued job for a while (its begin time); no need to wait for that here.
sleep 1
for j in $(squeue -h -u "$(id -un)" -n rlnav-sweep -t PD -o %i); do scontrol update JobId="$j" StartTime=now || true; done
wait_idle 300
results "$W/warned" > "$W/c.txt"
cmp "$W/a.txt" "$W/c.txt" || fail "the requeued sweep differs from the local one"
echo "test_slurm: a warned task checkpointed, requeued itself and finished with the same results"

# The paper's comparison on the cluster: `reproduce paper --backend slurm` submits the shipped
# sweep, waits for it and writes the same table as the local backend (CPU seconds aside).
"$RLNAV" reproduce paper --backend slurm --only q_learning --only improved_ddpg --seeds 2 --episodes 30 \
  --out "$W/rep_slurm" --jobs 2 > "$W/rep_slurm.log" 2>&1 || { cat "$W/rep_slurm.log"; fail "reproduce on slurm"; }
"$RLNAV" reproduce paper --only q_learning --only improved_ddpg --seeds 2 --episodes 30 \
  --out "$W/rep_local" --jobs 2 > "$W/rep_local.log" 2>&1 || { cat "$W/rep_local.log"; fail "reproduce locally"; }
[ -f "$W/rep_slurm/report.md" ] || fail "no report from the slurm backend"
cut -d, -f1-20 "$W/rep_local/comparison.csv" > "$W/rep_a.csv"
cut -d, -f1-20 "$W/rep_slurm/comparison.csv" > "$W/rep_b.csv"
cmp "$W/rep_a.csv" "$W/rep_b.csv" || fail "reproduce paper on slurm differs from the local one"
echo "test_slurm: reproduce paper on slurm gives the local table"
rm -rf "$W"
echo "test_slurm: passed"
