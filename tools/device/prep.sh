#!/bin/bash
# after slim.sh 2: Warp's ahead-of-time sm_90 kernels into /root/warpcache, import check, card.
set -eu
mkdir -p /root/warpcache; [ -f .devwheels/cache.tar.xz ] && tar -C /root/warpcache -xJf .devwheels/cache.tar.xz
export PYTHONPATH=/root/hrl-site:$PWD WARP_CACHE_PATH=/root/warpcache
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader
python3 -c "import warp, newton, torchrl, tensordict, hydra, hydra_plugins.hydra_joblib_launcher, humanoid_rl; warp.init(); print('ready:', warp.__version__, newton.__version__, torchrl.__version__)"
# pyproject's runtime dependencies this machine lacks (a warning; what the jobs import is checked above)
python3 - <<'PY'
import importlib.metadata as md, re, tomllib
def have(name):
    try: return md.version(name) is not None
    except md.PackageNotFoundError: return False
deps = tomllib.load(open("pyproject.toml", "rb"))["project"]["dependencies"]
missing = [d for d in deps if not have(re.match(r"[A-Za-z0-9_.-]+", d).group())]
print("not installed here:", ", ".join(missing) if missing else "none")
PY
