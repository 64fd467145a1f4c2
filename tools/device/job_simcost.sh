#!/bin/bash
# usage: bash .devwheels/job_simcost.sh [WORLDS...]   (default 4096 8192)
# bench/sim_throughput.py on the card, captured, box soles vs 2 x 2 sole studs, back to back;
# results in $OUT/sim_{box,studs}.json (logs in /root).
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
W=${*:-4096 8192}
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache PYTHONUNBUFFERED=1
STUDS='robot.sole_spheres={grid:[2,2],radius:0.015,below:0.004}'
python3 bench/sim_throughput.py --device cuda:0 --worlds $W --seconds 3 --capture on --out $OUT/sim_box.json --overrides robot.sole_spheres=null > /root/sim_box.log 2>&1; echo "box rc=$?"
python3 bench/sim_throughput.py --device cuda:0 --worlds $W --seconds 3 --capture on --out $OUT/sim_studs.json --overrides "$STUDS" > /root/sim_studs.log 2>&1; echo "studs rc=$?"
for f in box studs; do echo "== $f"; grep -v -i deprecat /root/sim_$f.log | tail -n 8; done
