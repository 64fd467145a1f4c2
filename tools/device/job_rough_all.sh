#!/bin/bash
# usage: bash .devwheels/job_rough_all.sh   (after `unpack.sh K N` for every part but the last, N in .devwheels/N, on the same
# machine; the same command again on a warm machine goes on)
# The rough-ground issue's GPU work as one resumable job that fits calls of at most LIMIT seconds
# (default 570), most needed first: the last package part and prep; job_rough.sh's core and
# training rows (old and new default side by side); the from-scratch seeds 0, 1, 2 on the candidate
# (job_seeds.sh), each until its walking test passes or it has had CAP minutes of training
# (default 5), as much as the call's time leaves; then job_rough.sh's rows of each lever alone.
# A part done is not run again on the same machine.
# carry: .devwheels/sN (the last part) N unpack.sh prep.sh cache.tar.xz job_rough.sh job_seeds.sh job_rough_all.sh
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
LIMIT=${LIMIT:-570}; CAP=${CAP:-5}; D=.devwheels; N=$(cat $D/N)
left() { echo $((LIMIT - SECONDS)); }
if [ ! -f /root/hrl-site/.ready ]; then
  bash $D/unpack.sh $N $N && bash $D/prep.sh && touch /root/hrl-site/.ready || exit 3
fi
if [ ! -f /root/rough_core.done ]; then
  ROUGH_PARTS="core train" bash $D/job_rough.sh 2 && touch /root/rough_core.done
fi
for S in 0 1 2; do
  R=/root/runs/seed$S; mkdir -p $R
  [ -f $R/checkpoints/walking.pt ] && { echo "seed $S: walked in an earlier call"; continue; }
  used=$(cat $R/minutes_given 2>/dev/null || echo 0)
  min=$(python3 -c "print(round(min($CAP - $used, ($(left) - 90) / 60), 2))")
  python3 -c "import sys; sys.exit(0 if $min >= 0.75 else 1)" || { echo "seed $S: not run ($min min left for it)"; continue; }
  echo "seed $S: up to $min more minutes of training"
  python3 -c "print($used + $min)" > $R/minutes_given
  bash $D/job_seeds.sh $min $S -- sim.ground_contact=feet terrain.resolution=0.4
done
if [ ! -f /root/rough_levers.done ] && [ "$(left)" -gt 150 ]; then
  ROUGH_PARTS=levers bash $D/job_rough.sh 2 && touch /root/rough_levers.done
fi
