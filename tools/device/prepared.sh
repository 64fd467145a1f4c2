# Sourced by each job first: on a GPU machine where prep.sh has not run (a fresh machine, or the
# last unpack's call without prep.sh and cache.tar.xz carried), stop at once and say so, instead of
# compiling every kernel from nothing for minutes and running past the call's limit. (A CPU try of a
# job, on a machine without nvidia-smi, is not checked.)
if command -v nvidia-smi >/dev/null && [ ! -f "${HRL_SITE:-/root/hrl-site}/.prepared" ]; then
  echo "prep.sh has not run on this machine (no ${HRL_SITE:-/root/hrl-site}/.prepared): run 'bash .devwheels/prep.sh'" \
    "in this call or the one before, carrying .devwheels/prep.sh and .devwheels/cache.tar.xz" >&2
  exit 3
fi
