#!/bin/bash
# usage: bash tools/device/job_course.sh NAME [CHECKPOINT...]   (after unpack.sh and prep.sh)
# The walking test (64 episodes, the paper's command) and the steering tests (conf/course/default
# and stop_and_go, COURSE_EPISODES (32) each) of run /root/runs/NAME's last.pt, best.pt and walking.pt
# (or the checkpoints given), all at once on the card. Prints one line per test; $OUT/NAME_course.json.
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
NAME=$1; shift
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
C=/root/runs/$NAME/checkpoints; S=/root/course/$NAME; mkdir -p $S
CKS="$*"; [ -n "$CKS" ] || CKS="$C/last.pt $C/best.pt $C/walking.pt"
for ck in $CKS; do
  [ -f $ck ] || continue; b=$(basename $ck .pt)
  python3 -m humanoid_rl.evaluate checkpoint=$ck device=cuda eval.episodes=64 eval.seed=1 eval.output=$S/${b}_walk > $S/${b}_walk.log 2>&1 &
  for course in default stop_and_go; do
    python3 -m humanoid_rl.evaluate checkpoint=$ck device=cuda eval.episodes=${COURSE_EPISODES:-32} eval.seed=1 eval.course=$course \
      eval.output=$S/${b}_$course > $S/${b}_$course.log 2>&1 &
  done
done
wait
python3 - "$S" "$OUT/${NAME}_course.json" <<'PY'
import json, sys, pathlib
S, out, rows = pathlib.Path(sys.argv[1]), sys.argv[2], {}
for f in sorted(S.glob("*/metrics.json")):
    m = json.loads(f.read_text()); rows[f.parent.name] = m
    g = lambda k: float("nan") if m.get(k) is None else m[k]  # noqa: E731
    print(f"{f.parent.name:<24} walking={m.get('walking')} fall={g('fall_rate'):.3f} vel={g('velocity_error'):.3f} "
          f"head={g('heading_error_deg'):.1f} turn_settle_s={m.get('mean_turn_settle_s')}")
json.dump(rows, open(out, "w"), indent=1)
PY
for l in $S/*.log; do grep -l -E "Error|Traceback" $l; done 2>/dev/null | head
