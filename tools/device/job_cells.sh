#!/bin/bash
# usage: bash tools/device/job_cells.sh MINUTES K CELL...   (after unpack.sh and prep.sh)
# The cells of the Table 2 ablation, of the w_I line search and of a robot's seeds at GPU size, K side by
# side on the card and the rest queued behind them (xargs -P K): a cell starts as soon as one ends, with
# the minutes left of this call's MINUTES. CELL is
#   abl:ALGO:REWARD:SEED   (e.g. abl:ppo:paper:2)  into runs/sweeps/abl_gpu/<algo>_<reward>_s<seed>
#   w:W_I:SEED             (e.g. w:0.3:0)          into runs/sweeps/line_gpu/w<w_I>_s<seed>
#   robot:ROBOT:SEED[:V]   (e.g. robot:g1:1)       PPO on the paper's reward for conf/robot/<ROBOT>.yaml, the
#                          walking test every 50 iterations at the middle of the clip's trained speeds
#                          (its command_speed), 30 degrees left, into runs/sweeps/robots_gpu/<robot>_s<seed>;
#                          V, a variant: a conf/randomization/ name (robot:g1:0:sim2real) or a conf/clip/
#                          name (robot:humanoid16:0:deepmimic_walk), into <robot>_<V>_s<seed>
# Each trains with train.resume=auto to train.max_iterations=300 (a cell that has them is skipped),
# then runs its walking test; the same call again on a warm machine, or with the sweep directories
# and their last.pt files carried to a new one, goes on. Back in $OUT: abl_gpu.tar, line_gpu.tar and
# robots_gpu.tar (the sweep directories without checkpoints and TensorBoard files; each call's output of
# a cell is its stdout_HHMMSS.log), policies.tar (each cell's tested best.pt as a policy-only checkpoint,
# runs/sweeps/<sweep>/<cell>/best_policy.pt, about 1.5 MB each, for `python -m humanoid_rl.evaluate
# checkpoint=... device=cpu` here) and <cell>_last.pt for each cell that trained in the call (at most
# 5, the unfinished first), to put back as runs/sweeps/<sweep>/<cell>/checkpoints/last.pt. EXTRA is
# more overrides for every cell; unset, it is the cheaper rough ground that docs/results.md's GPU
# tables were made on
# ("sim.ground_contact=feet terrain.resolution=0.4"); EXTRA= (empty) trains on the paper's default
# ground, which takes more GPU memory a run. MARGIN (3) is the minutes of MINUTES a cell does not train:
# its start, which train.max_minutes does not count (up to 1.7 minutes for a G1 among four starting at
# once on a fresh machine), its walking test (about 0.5) and the packing (about 0.5); with 1.5, a call of
# four G1 and T1 runs on 2026-12-24 ran past its 10 minutes before packing. DEVICE (default cuda) and
# ITERS (300) are for a CPU try.
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
if [ "${1:-}" = "--one" ]; then   # one cell, run by the queue below
  set -f   # no globbing of the overrides (eval.command=[...])
  IFS=: read -r KIND A B C <<< "$2"
  LEFT=$(python3 -c "import time; print(round(($DEADLINE - time.time()) / 60 - $MARGIN, 2))")
  if [ "$KIND" = abl ]; then
    S=runs/sweeps/abl_gpu; NAME=${A}_${B}_s$C
    ARGS="+experiment=ablation algo=$A reward=$B seed=$C"
  elif [ "$KIND" = robot ]; then
    S=runs/sweeps/robots_gpu; NAME=${A}${C:+_$C}_s$B; V=""
    if [ -n "$C" ] && [ -f conf/randomization/$C.yaml ]; then V="randomization=$C"
    elif [ -n "$C" ] && [ -f conf/clip/$C.yaml ]; then V="clip=$C"
    elif [ -n "$C" ]; then echo "$2: no conf/randomization/$C.yaml or conf/clip/$C.yaml"; exit 0; fi
    # the walking test at the middle of the clip's trained speeds, 30 degrees left (the paper's c for 0.8-1.2 m/s)
    CMD=$(python3 -c "import math, sys; from humanoid_rl.config import compose_config
lo, hi = compose_config(sys.argv[1:])['clip']['command_speed']; v = (lo + hi) / 2
print(f'[{v * math.cos(math.pi / 6):.4f},{v * math.sin(math.pi / 6):.4f}]')" robot=$A $V)
    ARGS="+experiment=ppo robot=$A seed=$B $V eval.command=$CMD train.walk_test_every=50 train.evaluate=true hydra.run.dir=$S/$NAME"
  else
    S=runs/sweeps/line_gpu; NAME=w${A}_s$B
    ARGS="+experiment=ppo_line_search reward.w_imitation=$A seed=$B hydra.sweep.subdir=w\${reward.w_imitation}_s\${seed} hydra.launcher.n_jobs=1"
  fi
  if grep -q "iter $ITERS/$ITERS" $S/$NAME/train.log 2>/dev/null; then echo "$NAME: has its $ITERS iterations"; exit 0; fi
  if python3 -c "import sys; sys.exit(float('$LEFT') >= 1)"; then echo "$NAME: not started ($LEFT minutes left)"; exit 0; fi
  echo "$NAME: starting with $LEFT minutes, extra overrides: ${EXTRA:-none}"; mkdir -p $S/$NAME; L=$S/$NAME/stdout_$(date +%H%M%S).log
  # shellcheck disable=SC2086
  python3 -m humanoid_rl.train $ARGS device=${DEVICE:-cuda} hydra.sweep.dir=$S train.resume=auto \
    train.max_iterations=$ITERS train.max_minutes=$LEFT train.progress=false ${EXTRA:-} > $L 2>&1
  echo "$NAME: $(grep -E "stopping at|walking test of|Error" $L | tail -n 2 | tr '\n' ' ')"
  exit 0
fi
MIN=$1; K=$2; shift 2
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
# MINUTES from CALL_START (seconds since the epoch, `CALL_START=$(date +%s)` first on the call's command
# line) when it is set, so that what ran before the job in the same call (prep.sh) counts; else from now
export DEADLINE=$(python3 -c "import time; print(${CALL_START:-time.time()} + 60 * $MIN)") MARGIN=${MARGIN:-3} ITERS=${ITERS:-300}
EXTRA=${EXTRA-sim.ground_contact=feet terrain.resolution=0.4}
SWEEPS="abl_gpu line_gpu robots_gpu"   # where the three kinds of cell train (runs/sweeps/<sweep>)
export DEVICE EXTRA SWEEPS
START=$(mktemp); printf '%s\n' "$@" | xargs -P "$K" -I{} bash "$0" --one {}
# the last.pt of each cell that trained in this call, the unfinished first (at most 5): a finished
# cell's lets it go on past its cap later (ITERS=450)
n=0
for pass in unfinished finished; do
  for d in $(for s in $SWEEPS; do echo runs/sweeps/$s/*/; done); do
    [ "$d/checkpoints/last.pt" -nt "$START" ] || continue
    if grep -q "iter $ITERS/$ITERS" "$d/train.log" 2>/dev/null; then [ $pass = finished ] || continue
    else [ $pass = unfinished ] || continue; fi
    [ $n -lt 5 ] && cp "$d/checkpoints/last.pt" "$OUT/$(basename "$d")_last.pt" && n=$((n + 1))
  done
done
rm -f "$START"
# each cell's tested policy, policy-only (the walking test after each chunk ran on its best.pt)
python3 - <<'PY'
import os
from pathlib import Path
from humanoid_rl.agents.checkpoint import save_policy_checkpoint
for sweep in os.environ["SWEEPS"].split():
    for best in sorted(Path("runs/sweeps", sweep).glob("*/checkpoints/best.pt")):
        if (best.parents[1] / "eval" / "metrics.json").is_file():
            save_policy_checkpoint(best, best.parents[1] / "best_policy.pt")
PY
find runs/sweeps -name best_policy.pt | tar -cf $OUT/policies.tar -T -
for s in $SWEEPS; do
  [ -d runs/sweeps/$s ] || continue
  python3 -m humanoid_rl.results runs/sweeps/$s > /dev/null 2>&1
  tar -cf $OUT/$s.tar --exclude='*.pt' --exclude='tensorboard' runs/sweeps/$s
  grep -E "^\|" runs/sweeps/$s/results.md | head -n 14
done
