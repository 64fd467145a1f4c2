#!/bin/bash
# usage: bash tools/device/job_rough.sh [SECONDS]   (after unpack.sh and prep.sh; about 7 minutes on an H100)
# The rough-ground levers of sim.ground_contact, terrain.resolution and sim.substeps, each in a process
# of its own (GPU memory per row is then comparable), one after another on the same card:
#   the simulation core (bench/sim_throughput.py, captured) for the default (every shape on a
#   0.1 m heightfield) and the candidate (feet only, 0.4 m) at 4,096 / 8,192 / 16,384 worlds, each of
#   the levers alone at 8,192 (part "extra": also the studs alone, and 3 substeps);
#   then training throughput (bench/train_throughput.py) at 8,192 worlds, old and new.
# ROUGH_PARTS (default "core levers train"; any of "core levers extra train") picks the parts to run.
# Results: $OUT/rough_sim.jsonl (one JSON object a variant), $OUT/rough_train_*.json and the logs.
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
S=${1:-3}
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
OLD="sim.ground_contact=all terrain.resolution=0.1"   # the default config
NEW="sim.ground_contact=feet terrain.resolution=0.4"  # the candidate
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee $OUT/card.txt
sim() {  # NAME WORLDS... -- OVERRIDES...
  local name=$1; shift; local w=(); while [ "$1" != "--" ]; do w+=("$1"); shift; done; shift
  timeout 150 python3 bench/sim_throughput.py --device cuda:0 --worlds "${w[@]}" --seconds "$S" --capture on \
    --out /root/sim_$name.json --overrides "$@" > /root/sim_$name.log 2>&1
  echo "$name rc=$?"
  python3 -c "import json,sys; d=json.load(open('/root/sim_$name.json')); d['name']='$name'; print(json.dumps(d))" >> $OUT/rough_sim.jsonl 2>/dev/null \
    || tail -n 5 /root/sim_$name.log
}
train() {  # NAME OVERRIDES...: training throughput at 8,192 worlds
  local name=$1; shift
  timeout 150 python3 bench/train_throughput.py --device cuda:0 --worlds 8192 --out $OUT/rough_train_$name.json \
    --overrides +experiment=ppo "$@" > /root/train_$name.log 2>&1
  echo "train $name rc=$?"
}
PARTS=${ROUGH_PARTS:-core levers train}  # any of them, in this order
has() { case " $PARTS " in *" $1 "*) return 0;; esac; return 1; }
if has core; then
  sim old 4096 8192 16384 -- $OLD
  sim new 4096 8192 16384 -- $NEW
fi
if has levers; then  # each lever alone
  sim all_r04 8192 -- sim.ground_contact=all terrain.resolution=0.4
  sim feet_r01 8192 -- sim.ground_contact=feet terrain.resolution=0.1
  sim new_buf 8192 -- $NEW sim.nconmax=64 sim.njmax=128  # contact buffers sized for feet-only contact
fi
if has extra; then  # two more levers: the studs alone, 3 substeps
  sim studs_r04 8192 -- sim.ground_contact=studs terrain.resolution=0.4
  sim feet_sub3 8192 -- $NEW sim.substeps=3
fi
if has train; then
  train old $OLD
  train new $NEW
fi
cat /root/sim_*.log /root/train_*.log 2>/dev/null | grep -v -i deprecat > $OUT/rough_logs.txt
python3 - <<'PY'
import json, os
print(f"{'variant':>12} {'worlds':>7} {'env-steps/s':>12} {'GPU MB':>8} {'syncs':>5}")
sims = os.environ["OUT"] + "/rough_sim.jsonl"
for line in open(sims) if os.path.exists(sims) else []:
    d = json.loads(line)
    for r in d["rows"]:
        print(f"{d['name']:>12} {r['worlds']:7d} {r['env_steps_per_s']:12,.0f} {r.get('gpu_mem_mb', 0):8.0f} {r.get('torch_host_syncs_in_5_steps')}")
for name in ("old", "new"):
    try:
        d = json.load(open(f"{os.environ['OUT']}/rough_train_{name}.json"))
    except OSError:
        continue
    for r in d.get("rows", []):
        print(f"train {name:>8} {r['worlds']:6d} samples/s {r['samples_per_s']:10,.0f} collect {r['collect_s']:.3f} s update {r['update_s']:.3f} s core {r.get('sim_env_steps_per_s', 0):10,.0f}")
PY
