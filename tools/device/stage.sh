#!/bin/bash
# Prepare an offline GPU machine (no internet, files carried over in size-limited transfers) for this
# project. Run in the project's venv on a machine with internet (or a package mirror):
#
#   bash tools/device/stage.sh [--python 3.12] [--platform manylinux_2_28_x86_64] [--part-size 64M]
#                              [--arch 90] [--have "torch numpy ..."] [--skip "viser ..."] [--out .devwheels]
#
# It builds, in --out (git-ignored):
#   s1/ .. sN/      a wheelhouse of what the target lacks, unpacked, xz-compressed and cut into parts of at
#                   most --part-size: the runtime closure of humanoid_rl at the versions installed in this
#                   venv (tools/device/closure.py), minus --have (what the target has) and --skip (what
#                   the jobs don't import), as wheels for the target's --python and --platform;
#   cache.tar.xz    Warp's CUDA kernels for --arch (90: H100/H200, 89: L40/RTX 4090, 80: A100), compiled
#                   ahead of time on this machine (tools/device/aot.py), so the target skips a cold compile
#                   of about 150 s;
#   unpack.sh, prep.sh and the job scripts (tools/device/job_*.sh, with prepared.sh, their first check).
# On the target, from the project root, one transfer at a time (each carries one part):
#   bash .devwheels/unpack.sh K N      part K of N; the last one unpacks into $HRL_SITE (/root/hrl-site)
#   bash .devwheels/prep.sh            the kernel cache, an import check, the card
#   bash .devwheels/job_chunk.sh NAME MINUTES [overrides]   train in resumable, time-limited chunks
set -eu
PY=3.12; PLATFORMS="manylinux_2_28_x86_64 manylinux_2_27_x86_64 manylinux_2_17_x86_64 manylinux2014_x86_64"
PART=64M; ARCH=90; OUTD=.devwheels
HAVE="torch numpy scipy lxml pyyaml matplotlib tensorboard onnx absl-py etils"  # a stock CUDA torch image
# what training, evaluation and the benchmarks don't import: the viewer, the ONNX runtime, video
# encoding, and trimesh's optional extras (ray tracing, OpenGL, booleans, convex decomposition, 2-D paths)
SKIP="viser onnxruntime onnxscript imageio-ffmpeg embreex pyopengl glfw manifold3d vhacdx pycollada shapely rtree mapbox-earcut svg-path"
while [ $# -gt 0 ]; do
  case $1 in
    --python) PY=$2;; --platform) PLATFORMS=$2;; --part-size) PART=$2;; --arch) ARCH=$2;;
    --have) HAVE=$2;; --skip) SKIP=$2;; --out) OUTD=$2;;
    *) echo "stage.sh: unknown option '$1' (see the header)" >&2; exit 2;;
  esac; shift 2
done
HERE=$(cd "$(dirname "$0")" && pwd)
bytes=$(numfmt --from=iec "$PART") || { echo "stage.sh: --part-size '$PART' is not a size like 64M" >&2; exit 2; }
# a part travels with the project's files (the checkout) and the scripts: it leaves room for them,
# and 8 MiB for what the checkout gains before the parts are used (a shipped policy is about 2 MB)
tree=$(git ls-files -z | xargs -0 cat 2>/dev/null | wc -c)
piece=$((bytes - tree - 8 * 1024 * 1024))
[ "$piece" -gt 0 ] || { echo "stage.sh: --part-size $PART leaves no room beside the project's $tree bytes" >&2; exit 2; }
mkdir -p .git/info; grep -qxF "/$OUTD/" .git/info/exclude 2>/dev/null || echo "/$OUTD/" >> .git/info/exclude
rm -rf "$OUTD"; mkdir -p "$OUTD/dl" "$OUTD/site"

# 1. the wheelhouse: exact versions of this venv, as target wheels (a source-only package is built here)
python "$HERE/closure.py" humanoid_rl --python "$PY" --have $HAVE --skip $SKIP > "$OUTD/requirements.txt"
plat=(); for p in $PLATFORMS; do plat+=(--platform "$p"); done
while read -r req; do
  python -m pip download -q --no-deps --only-binary=:all: --python-version "$PY" --implementation cp \
    "${plat[@]}" -d "$OUTD/dl" "$req" 2>/dev/null \
  || python -m pip download -q --no-deps --only-binary=:all: --python-version "$PY" -d "$OUTD/dl" "$req" 2>/dev/null \
  || python -m pip wheel -q --no-deps -w "$OUTD/dl" "$req" \
  || { echo "stage.sh: no wheel for $req (Python $PY, $PLATFORMS)" >&2; exit 1; }
done < "$OUTD/requirements.txt"
echo "$(wc -l < "$OUTD/requirements.txt") distributions: $OUTD/requirements.txt"
(cd "$OUTD/dl" && for w in *.whl; do unzip -q -o "$w" -d ../site; done)
rm -rf "$OUTD/dl" "$OUTD/site/warp/bin/warp-clang.so"   # Warp's CPU compiler: the target runs CUDA kernels
# nor do the jobs import the packages' own test suites and examples, MuJoCo's experimental viewers,
# or the benchmark scripts torchrl installs beside itself
(cd "$OUTD/site" && rm -rf warp/tests warp/examples newton/tests newton/examples mujoco/experimental \
  benchmarks sota-implementations sota-check)
tar -C "$OUTD/site" -cf - . | xz -T0 -6 > "$OUTD/site.tar.xz"; rm -rf "$OUTD/site"
(cd "$OUTD" && sha256sum site.tar.xz > site.sha256 && split -b "$piece" -d -a 2 site.tar.xz site.part. && rm site.tar.xz)
n=0; for f in "$OUTD"/site.part.*; do n=$((n + 1)); mkdir -p "$OUTD/s$n"; mv "$f" "$OUTD/s$n/"; done
mv "$OUTD/site.sha256" "$OUTD/s$n/"; echo "$n" > "$OUTD/N"

# 2. Warp's kernels for the target's GPU, compiled ahead of time
WARP_CACHE_PATH=$PWD/$OUTD/cache python "$HERE/aot.py" --arch "$ARCH"
V=$(python -c 'import warp; print(warp.__version__)'); mkdir -p "$OUTD/cache_gpu/$V"
for d in "$OUTD"/cache/*/*/; do ls "$d" | grep -q cubin && cp -r "$d" "$OUTD/cache_gpu/$V/"; done
tar -C "$OUTD/cache_gpu" -cJf "$OUTD/cache.tar.xz" .; rm -rf "$OUTD/cache_gpu" "$OUTD/cache"

# 3. the scripts that run there
cp "$HERE"/unpack.sh "$HERE"/prep.sh "$HERE"/prepared.sh "$HERE"/job_*.sh "$OUTD/"
du -sh "$OUTD"/s* "$OUTD/cache.tar.xz"
echo "carry [\"$OUTD/s1\", \"$OUTD/unpack.sh\"] and run 'bash $OUTD/unpack.sh 1 $n', then s2 with '... 2 $n', ...;"
echo "the last part's transfer also carries $OUTD/prep.sh and $OUTD/cache.tar.xz: 'bash $OUTD/unpack.sh $n $n && bash $OUTD/prep.sh'"
