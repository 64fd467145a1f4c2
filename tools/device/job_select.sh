#!/bin/bash
# usage: bash .devwheels/job_select.sh NAME N [extra checkpoints...]
# Walking tests (seed 1 / 64 episodes and seed 0 / 32 episodes, GPU) of last.pt, best.pt and the last N iter_*.pt, in parallel.
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
NAME=$1; N=$2; shift 2
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
C=/root/runs/$NAME/checkpoints; S=/root/sel/$NAME; mkdir -p $S
CKS="$(ls $C/iter_*.pt 2>/dev/null | tail -n $N) $C/last.pt $C/best.pt $*"
for ck in $CKS; do
  [ -f $ck ] || continue; b=$(basename $ck .pt)
  python3 -m humanoid_rl.evaluate checkpoint=$ck device=cuda eval.episodes=64 eval.seed=1 eval.output=$S/${b}_s1 > $S/${b}_s1.log 2>&1 &
  python3 -m humanoid_rl.evaluate checkpoint=$ck device=cuda eval.episodes=32 eval.seed=0 eval.output=$S/${b}_s0 > $S/${b}_s0.log 2>&1 &
done
wait
python3 - "$S" > $OUT/${NAME}_select.txt <<'PY'
import json, sys, pathlib
S = pathlib.Path(sys.argv[1])
print(f"{'checkpoint':<22}{'seed/ep':>8}{'walk':>6}{'fall':>7}{'vel':>7}{'cyc':>7}{'head':>7}{'surv':>7}")
for f in sorted(S.glob("*_s[01]/metrics.json")):
    m = json.loads(f.read_text()); name = f.parent.name
    g = lambda k: float("nan") if m.get(k) is None else m[k]
    print(f"{name[:-3]:<22}{name[-2:]+'/'+str(m.get('episodes','?')):>8}{str(m['walking'])[0]:>6}{g('fall_rate'):7.3f}{g('velocity_error'):7.3f}"
          f"{g('cycle_velocity_error'):7.3f}{g('heading_error_deg'):7.1f}{g('mean_survival_s'):7.1f}")
PY
cat $OUT/${NAME}_select.txt
tar -C $S -cf $OUT/${NAME}_sel.tar $(cd $S && ls -d *_s[01]) 2>/dev/null
ls $S/*.log | head -2; for l in $S/*.log; do grep -l -i "error\|Traceback" $l; done 2>/dev/null | head
