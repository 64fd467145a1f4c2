#!/bin/bash
# usage: bash tools/device/job_commits.sh OLD [ROUNDS] [-- OVERRIDE...]   (after unpack.sh and prep.sh)
# Is a change faster or slower on the card? bench/train_throughput.py at this checkout and at commit
# OLD, one after the other on the same card, ROUNDS times (default 3), the order turned round each
# round (new, old; old, new; ...), so that the card's own drift shows between rounds instead of
# between commits, and neither commit always runs first (on an H200 on 2026-12-24 the first of six
# runs was the slowest, and both commits varied by up to 1.3x between rounds). Each run: 8,192
# worlds, 3 warm-up and 10 timed PPO iterations, on the candidate rough ground unless OVERRIDEs are
# given (they replace "+experiment=ppo sim.ground_contact=feet terrain.resolution=0.4"). OLD's tree
# comes from this checkout's git objects (git archive); its assets and clips are this checkout's.
# Back in $OUT: commits_card.txt, the table commits.md, and commits_runs.tar (each run's
# commits_<label>_r<round>.json and .log).
# DEVICE (default cuda:0) and WORLDS (8192) are for a CPU try; the old tree goes to $ROOT (/root)/at_OLD.
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
OLD=$1; shift; ROUNDS=3; if [ $# -gt 0 ] && [ "$1" != "--" ]; then ROUNDS=$1; shift; fi
[ "${1:-}" = "--" ] && shift; OVERRIDES=("$@")
[ ${#OVERRIDES[@]} -gt 0 ] || OVERRIDES=(+experiment=ppo sim.ground_contact=feet terrain.resolution=0.4)
git cat-file -e "$OLD^{commit}" 2>/dev/null || { echo "commit $OLD is not in this checkout's git objects"; exit 3; }
NEW=$(git rev-parse --short HEAD); OLD=$(git rev-parse --short "$OLD"); T=${ROOT:-/root}/at_$OLD
if [ ! -d "$T" ]; then
  mkdir -p "$T" && git archive "$OLD" humanoid_rl bench conf pyproject.toml | tar -x -C "$T"
  for d in assets clips pretrained; do [ -e "$T/$d" ] || ln -s "$PWD/$d" "$T/$d"; done
fi
export WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
{ nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader 2>/dev/null || echo "no GPU: ${DEVICE:-cuda:0}"; } | tee $OUT/commits_card.txt
for tree in "$PWD" "$T"; do   # each tree's runs import its own package
  (cd "$tree" && PYTHONPATH=/root/hrl-site:$tree python3 -c "import humanoid_rl; print('package:', humanoid_rl.__file__)") | tee -a $OUT/commits_card.txt
done
W=${ROOT:-/root}/commits_runs; rm -rf "$W"; mkdir -p "$W"
for r in $(seq 1 "$ROUNDS"); do
  pairs=("$NEW:$PWD" "$OLD:$T"); [ $((r % 2)) = 0 ] && pairs=("$OLD:$T" "$NEW:$PWD")
  for pair in "${pairs[@]}"; do
    label=${pair%%:*}; tree=${pair#*:}
    (cd "$tree" && PYTHONPATH=/root/hrl-site:$tree python3 bench/train_throughput.py --device ${DEVICE:-cuda:0} --worlds ${WORLDS:-8192} \
      --iterations 10 --warmup 3 --seconds 1 --overrides "${OVERRIDES[@]}" --out $W/commits_${label}_r$r.json) \
      > $W/commits_${label}_r$r.log 2>&1 || echo "$label round $r: exit $? (its log: commits_${label}_r$r.log)"
  done
done
python3 - "$W" "$NEW" "$OLD" "$ROUNDS" "$OUT" <<'PY'
import json, sys
from pathlib import Path
runs, new, old, rounds, out = Path(sys.argv[1]), sys.argv[2], sys.argv[3], int(sys.argv[4]), Path(sys.argv[5])
lines = ["| round | commit | collect s | update s | samples/s |", "| ---: | --- | ---: | ---: | ---: |"]
for r in range(1, rounds + 1):
    for label in (new, old) if r % 2 else (old, new):  # in the order they ran
        f = runs / f"commits_{label}_r{r}.json"
        if not f.is_file():
            lines.append(f"| {r} | {label} | (no result) | | |")
            continue
        row = json.loads(f.read_text())["rows"][0]
        lines.append(f"| {r} | {label} | {row['collect_s']:.3f} | {row['update_s']:.3f} | {row['samples_per_s']:,.0f} |")
(out / "commits.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
PY
tar -C "$W" -cf $OUT/commits_runs.tar .
