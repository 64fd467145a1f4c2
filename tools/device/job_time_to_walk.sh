#!/bin/bash
# usage: bash tools/device/job_time_to_walk.sh K MINUTES CAP CONFIG... [-- SEED...]   (after unpack.sh and prep.sh)
# bench/time_to_walk.py on the card: the named configs of bench/time_to_walk.yaml from scratch, K side
# by side, each until its walking test first passes or CAP iterations, at most MINUTES of a run's
# training loop in this call (train.max_minutes: its walking tests count too, the table's minutes only
# collecting and updating; on an H200 on 2026-12-24, 3.2 gave the baseline 2.33 minutes of training by
# iteration 164). The same call again on a warm machine continues the unfinished runs. Returns the
# table ($OUT/time_to_walk.md and .json), the card, and each run's train.log. The runs of each K have
# their own folder (/root/runs/ttw_kK), so a run made alone is never one finished side by side.
# WALL=M bounds the whole call to M minutes (--wall-minutes): with K=1 the runs go one after another,
# each starting only with time left to train, and the table comes back either way.
# EVERY=N tests every N iterations instead of 25 (--walk-test-every), to place the first pass more
# closely (a failing test ends early, and the table's minutes do not count tests); such runs have
# their own folder (/root/runs/ttw_kK_everyN), apart from those tested every 25.
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
K=$1; MIN=$2; CAP=$3; shift 3; CONFIGS=(); while [ $# -gt 0 ] && [ "$1" != "--" ]; do CONFIGS+=("$1"); shift; done
[ $# -gt 0 ] && shift; SEEDS=("$@"); [ ${#SEEDS[@]} -gt 0 ] || SEEDS=(0)
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
RUNS=/root/runs/ttw_k$K${EVERY:+_every$EVERY}
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee $OUT/card.txt
git rev-parse HEAD 2>/dev/null | tee $OUT/commit.txt
python3 bench/time_to_walk.py --configs bench/time_to_walk.yaml --only "${CONFIGS[@]}" --seeds "${SEEDS[@]}" \
  --device cuda --parallel "$K" --cap-iterations "$CAP" --call-minutes "$MIN" --runs "$RUNS" \
  --out $OUT/time_to_walk.md ${WALL:+--wall-minutes "$WALL"} ${EVERY:+--walk-test-every "$EVERY"}
for r in "$RUNS"/*/; do
  n=$(basename "$r"); cp "$r/train.log" "$OUT/ttw_${n}_train.log" 2>/dev/null
  grep -v -i deprecat "$r/stdout.log" 2>/dev/null | grep -E "Error|Traceback" | tail -n 3
done
