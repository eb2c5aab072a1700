#!/bin/sh
# rlnav built without rendering (-DRLNAV_RENDER=OFF), as on a cluster node without libOSMesa:
# it links no GL, trains both tiers, evaluates, runs a local sweep, and (with slurm) a Slurm
# sweep whose array tasks are this binary; film commands say what is missing (exit 2).
# Usage: sh tests/norender/test_norender.sh BUILD_DIR [slurm]
set -eu
cd "$(dirname "$0")/../.."
RLNAV=$(cd "$1" && pwd)/bin/rlnav
W=$(mktemp -d /tmp/rlnav_norender.XXXXXX)
fail() { echo "test_norender: FAILED: $*" >&2; exit 1; }
if ldd "$RLNAV" | grep -qi -e osmesa -e libGL; then fail "$RLNAV links GL: $(ldd "$RLNAV" | grep -i -e osmesa -e libGL)"; fi
"$RLNAV" run experiments/paper/grid_q_learning.yaml --set train.episodes=20 --out "$W/grid" --quiet > "$W/grid.log" 2>&1 ||
  { cat "$W/grid.log"; fail "grid run"; }
"$RLNAV" run experiments/paper/physics_improved_ddpg.yaml --set train.episodes=3 --set train.test_every=0 \
  --set train.keep_best=false --out "$W/physics" --quiet > "$W/physics.log" 2>&1 || { cat "$W/physics.log"; fail "physics run"; }
[ -f "$W/physics/summary.json" ] || fail "the physics run wrote no summary.json"
"$RLNAV" eval "$W/physics/checkpoint.bin" --episodes 2 --json > "$W/eval.json" || fail "eval"
grep -q '"episodes":2' "$W/eval.json" || fail "eval JSON: $(cat "$W/eval.json")"
set +e
"$RLNAV" render "$W/grid" --episode 20 --out "$W/x.mp4" > "$W/render.log" 2>&1
rc=$?
set -e
[ $rc -eq 2 ] || fail "render without rendering: exit $rc (expected 2)"
grep -q "without rendering" "$W/render.log" || fail "render's message: $(cat "$W/render.log")"
cat > "$W/spec.yaml" <<SPEC
configs: [$PWD/experiments/paper/grid_q_learning.yaml]
grid:
  train.episodes: [20, 30]
seeds: [0]
SPEC
"$RLNAV" sweep "$W/spec.yaml" --out "$W/sweep" --jobs 2 > "$W/sweep.log" 2>&1 || { cat "$W/sweep.log"; fail "local sweep"; }
[ -f "$W/sweep/summary.md" ] || fail "the sweep wrote no summary.md"
echo "test_norender: run, eval and a local sweep without rendering"
if [ "${2:-}" = slurm ]; then
  sh tests/slurm/test_slurm.sh "$1" quick || fail "the Slurm sweep without rendering"
fi
rm -rf "$W"
echo "test_norender: passed"
