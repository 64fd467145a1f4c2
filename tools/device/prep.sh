#!/bin/bash
# usage: bash .devwheels/prep.sh   (after the last unpack.sh): Warp's ahead-of-time kernels into
# $WARP_CACHE_PATH (/root/warpcache), an import check of what the jobs use, the card.
set -eu
D=$(cd "$(dirname "$0")" && pwd); export WARP_CACHE_PATH=${WARP_CACHE_PATH:-/root/warpcache}
mkdir -p "$WARP_CACHE_PATH"; [ -f "$D/cache.tar.xz" ] && tar -C "$WARP_CACHE_PATH" -xJf "$D/cache.tar.xz"
export PYTHONPATH=${HRL_SITE:-/root/hrl-site}:$PWD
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
touch "${HRL_SITE:-/root/hrl-site}/.prepared"   # what the jobs check first (prepared.sh)
