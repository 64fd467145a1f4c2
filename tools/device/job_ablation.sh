#!/bin/bash
# usage: bash .devwheels/job_ablation.sh MINUTES CELL...   (CELL = algo:reward:seed, e.g. ppo:paper:0)
# The ablation at GPU size, a part at a time (docs/results.md): each cell's job trains into
# runs/sweeps/abl_gpu/<algo>_<reward>_s<seed> of this checkout for at most MINUTES
# (train.resume=auto: a carried runs/sweeps/abl_gpu, or the one a warm machine kept, continues its
# unfinished jobs), then runs its walking test; the sweep's results.md is rewritten over all the
# jobs there. Several CELLs train side by side on the card (one process each). Back in
# $OUT/abl_gpu.tar: the sweep directory without checkpoints and TensorBoard files, and each cell's
# training log; unpack every call's tar into one runs/sweeps/abl_gpu on the dev machine
# (tools/device/README.md). Each cell's last.pt comes back as $OUT/<algo>_<reward>_s<seed>_last.pt
# (a file of its own: one tar of them all would pass the 16 MiB a returned file may have); carried
# back as runs/sweeps/abl_gpu/<cell>/checkpoints/last.pt, it continues the cell on a new machine.
# DEVICE (default cuda) and EXTRA (more overrides) are for trying it on a CPU.
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
MIN=$1; shift
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
S=runs/sweeps/abl_gpu
for c in "$@"; do
  IFS=: read -r A R SEED <<< "$c"
  python3 -m humanoid_rl.train +experiment=ablation device=${DEVICE:-cuda} hydra.sweep.dir=$S train.resume=auto \
    train.max_iterations=300 train.max_minutes=$MIN train.progress=false algo=$A reward=$R seed=$SEED ${EXTRA:-} \
    > $OUT/abl_${A}_${R}_s$SEED.log 2>&1 &
done
wait
for c in "$@"; do
  IFS=: read -r A R SEED <<< "$c"
  echo "$c:"; grep -E "stopping at|walking test of|Error" $OUT/abl_${A}_${R}_s$SEED.log | tail -n 3
done
for c in "$@"; do
  IFS=: read -r A R SEED <<< "$c"
  cp $S/${A}_${R}_s$SEED/checkpoints/last.pt $OUT/${A}_${R}_s${SEED}_last.pt 2>/dev/null
done
tar -cf $OUT/abl_gpu.tar --exclude='*.pt' --exclude='tensorboard' $S -C $OUT $(cd $OUT && ls abl_*.log) && rm -f $OUT/abl_*.log
sed -n '/## Ablation/,/## Runs/p' $S/results.md
