#!/bin/bash
# usage: bash tools/device/job_seeds.sh MINUTES SEED... [-- overrides...]   (after unpack.sh and prep.sh)
# From-scratch PPO on the defaults, one seed after another on the card, each until the walking test
# (64 episodes, every 50 iterations) first passes or MINUTES of training: the time to walk of each
# seed. train.resume=auto: the same call on a warm machine continues a seed that ran out of time.
# Returns each seed's train.log and walking.pt; prints the walking-test lines.
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
MIN=$1; shift; SEEDS=(); while [ $# -gt 0 ] && [ "$1" != "--" ]; do SEEDS+=("$1"); shift; done; [ $# -gt 0 ] && shift
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee $OUT/card.txt
for S in "${SEEDS[@]}"; do
  R=/root/runs/seed$S
  python3 -m humanoid_rl.train +experiment=ppo device=cuda seed=$S hydra.run.dir=$R train.resume=auto \
    train.max_minutes=$MIN train.walk_test_every=50 train.stop_after_walking=0 train.early_stop.patience=0 \
    train.progress=false "$@" > /root/seed${S}_stdout.log 2>&1
  echo "seed $S: train rc=$?"
  cp $R/train.log $OUT/seed${S}_train.log 2>/dev/null
  cp $R/checkpoints/walking.pt $OUT/seed${S}_walking.pt 2>/dev/null
  grep -E "walking test|time to walk|invalid" $R/train.log | tail -n 6
  python3 -c "
from humanoid_rl.evaluation.figures import read_scalars
s = read_scalars('$R'); last = lambda k: s[k][1][-1] if k in s else float('nan')
print('seed $S: iterations', int(s['train/frames'][0][-1]), 'invalid resets', int(last('health/invalid_resets')),
      'skipped updates', int(last('health/skipped_updates')), 'mean env-steps/s %.0f' % s['perf/env_steps_per_s'][1].mean())
" 2>&1 | tail -n 1
  grep -v -i deprecat /root/seed${S}_stdout.log | grep -i -E "error|Traceback" | tail -n 5
done
