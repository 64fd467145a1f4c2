#!/bin/bash
# usage: bash .devwheels/job_bench.sh [WORLDS...]   (default 1024 2048 4096 8192)
# bench/train_throughput.py on the card: eager, then train.compile_update=true, each with --profile-update;
# results in $OUT/train_bench_{eager,compiled}.json and .log.
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
W=${*:-1024 2048 4096 8192}
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee $OUT/bench_card.txt
python3 bench/train_throughput.py --device cuda:0 --worlds $W --profile-update --out $OUT/train_bench_eager.json \
  > $OUT/train_bench_eager.log 2>&1; echo "eager rc=$?"
python3 bench/train_throughput.py --device cuda:0 --worlds 4096 --profile-update --out $OUT/train_bench_compiled.json \
  --overrides +experiment=ppo train.compile_update=true > $OUT/train_bench_compiled.log 2>&1; echo "compiled rc=$?"
for f in eager compiled; do echo "== $f"; grep -v -i deprecat $OUT/train_bench_$f.log | tail -n 40; done
