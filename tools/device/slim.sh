#!/bin/bash
# usage: bash .devwheels/slim.sh K 2   (K=1: part 1; K=2: part 2, then unpack into /root/hrl-site)
set -eu
K=$1; P=/root/hrl-parts; S=/root/hrl-site
[ "$K" = 1 ] && rm -rf "$P" "$S"
mkdir -p "$P"; cp .devwheels/s$K/* "$P"/; touch "$P/.part$K"
for i in $(seq 1 "$K"); do [ -f "$P/.part$i" ] || { echo "part $i missing: new machine, start at part 1"; exit 3; }; done
if [ "$K" = 2 ]; then
  cd "$P"; cat site.part.00 site.part.01 > site.tar.xz; sha256sum -c site.sha256 >/dev/null || { echo checksum failed; exit 4; }
  mkdir -p "$S"; xz -dc -T0 site.tar.xz | tar -C "$S" -xf -; rm -f site.part.* site.tar.xz
  echo "unpacked into $S"
else echo "part 1 in place; send part 2 now"; fi
