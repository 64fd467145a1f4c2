#!/bin/bash
# usage: bash tools/device/job_steer.sh NAME MINUTES SEED [overrides...]   (after unpack.sh and prep.sh)
# Fine-tunes the shipped steering policy (pretrained/steer_walk.pt: its actor and observation
# normalization, a fresh critic that learns alone for its first 20 iterations) on the steering run's
# config (docs/results.md: clip=family, commands relative to the heading all the way round, the
# candidate ground) as run /root/runs/NAME, for MINUTES through job_chunk.sh (the same command again
# goes on), an iter_*.pt every 50 iterations and the walking test during training every 50. Then
# `bash tools/device/job_course.sh NAME CHECKPOINT...` tests its checkpoints on both courses.
# INIT names another policy to start from (the shipped one of 2026-12-22 was made from the first
# steering policy: `git show 9a4ea44:pretrained/steer_walk.pt > steer_walk_2026-12-21.pt`).
set -u
. "$(dirname "$0")/prepared.sh"   # prep.sh has run here, or stop
NAME=$1; MIN=$2; SEED=$3; shift 3; INIT=${INIT:-pretrained/steer_walk.pt}
exec bash "$(dirname "$0")/job_chunk.sh" "$NAME" "$MIN" seed="$SEED" clip=family env.command.direction_frame=heading \
  'env.command.direction_range=[-3.1416,3.1416]' sim.ground_contact=feet terrain.resolution=0.4 \
  train.init_policy="$INIT" train.critic_warmup=20 train.checkpoint_every=50 \
  train.walk_test_every=50 "$@"
