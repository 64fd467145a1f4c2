#!/bin/bash
# usage: bash .devwheels/unpack.sh K N   (from the project root on the target, one transfer per part)
# Collects part K of N of the staged packages; with the last part, checks and unpacks them all into
# $HRL_SITE (default /root/hrl-site), which then goes on PYTHONPATH. Part 1 starts afresh.
set -eu
K=$1; N=$2; D=$(cd "$(dirname "$0")" && pwd); P=${HRL_PARTS:-/root/hrl-parts}; S=${HRL_SITE:-/root/hrl-site}
[ "$K" = 1 ] && rm -rf "$P" "$S"
mkdir -p "$P"; cp "$D/s$K"/* "$P"/; touch "$P/.part$K"
for i in $(seq 1 "$K"); do [ -f "$P/.part$i" ] || { echo "part $i missing: a new machine; start again at part 1"; exit 3; }; done
if [ "$K" = "$N" ]; then
  cd "$P"; cat site.part.* > site.tar.xz; sha256sum -c site.sha256 >/dev/null || { echo "checksum failed"; exit 4; }
  mkdir -p "$S"; xz -dc -T0 site.tar.xz | tar -C "$S" -xf -; rm -f site.part.* site.tar.xz
  echo "unpacked into $S"
else echo "part $K of $N in place; send part $((K + 1)) now"; fi
