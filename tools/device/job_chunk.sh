#!/bin/bash
# usage: bash .devwheels/job_chunk.sh NAME MINUTES [overrides...]
# Trains run /root/runs/NAME for MINUTES (resumes its last.pt; seeds it from .devwheels/ckpt/NAME_last.pt on a new machine).
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
NAME=$1; MIN=$2; shift 2
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
R=/root/runs/$NAME; mkdir -p $R/checkpoints
if [ ! -f $R/checkpoints/last.pt ] && [ -f .devwheels/ckpt/${NAME}_last.pt ]; then cp .devwheels/ckpt/${NAME}_last.pt $R/checkpoints/last.pt; echo "seeded $R from the carried checkpoint"; fi
(while true; do nvidia-smi --query-gpu=utilization.gpu,memory.used --format=csv,noheader >> $R/gpu.csv; sleep 30; done) &
MON=$!
python3 -m humanoid_rl.train +experiment=ppo device=cuda hydra.run.dir=$R train.resume=auto train.max_minutes=$MIN \
  train.early_stop.patience=0 train.progress=false "$@" > $OUT/${NAME}_stdout.log 2>&1
echo "train rc=$?"
kill $MON 2>/dev/null
awk -F'[ ,%]+' '{u+=$1; n++} END {if (n) printf "GPU utilization: mean %.0f%% over %d samples\n", u/n, n}' $R/gpu.csv
cp $R/checkpoints/last.pt $OUT/${NAME}_last.pt 2>/dev/null
cp $R/train.log $OUT/${NAME}_train.log 2>/dev/null
cp $R/checkpoints/walking.pt $OUT/${NAME}_walking.pt 2>/dev/null
grep -E "walking test|time to walk" $R/train.log | tail -n 8
ls $R/checkpoints
tail -n 4 $R/train.log 2>/dev/null
grep -v Deprecation $OUT/${NAME}_stdout.log | tail -n 5
