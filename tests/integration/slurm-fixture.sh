#!/usr/bin/env bash
# CTest fixture of the Slurm tests: `up` brings up the one-node cluster of
# deploy/slurm/local-cluster.sh (installing Slurm if it can), `down` takes down what `up` started.
# Where Slurm cannot be installed (no root, no package source), `up` records why in
# $STATE/unavailable and succeeds, and the tests skip with that message (ctest lists them as not
# run, never as passed); where Slurm is installed but does not come up, `up` fails, and so do the
# tests. With WHEELWEAR_REQUIRE_SLURM=1 (CI, whose machines can install it) a Slurm that cannot be
# installed fails `up` too, so that the Slurm tests are never skipped there unnoticed.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cluster=$here/../../deploy/slurm/local-cluster.sh
state=${WHEELWEAR_SLURM_TEST_STATE:?}
mkdir -p "$state"
case "${1:-}" in
  up)
    rm -f "$state/unavailable" "$state/started"
    if "$cluster" status >/dev/null 2>&1; then exit 0; fi  # someone else's cluster: leave it be
    if out=$("$cluster" up 2>&1); then
      touch "$state/started"
      exit 0
    fi
    echo "$out" >&2
    if command -v slurmctld >/dev/null && command -v sbatch >/dev/null; then exit 1; fi
    reason="Slurm could not be installed here: $(echo "$out" | tail -n 1)"
    if [ "${WHEELWEAR_REQUIRE_SLURM:-0}" = 1 ]; then
      echo "$reason (WHEELWEAR_REQUIRE_SLURM=1: the Slurm tests may not be skipped)" >&2
      exit 1
    fi
    echo "$reason" > "$state/unavailable"
    exit 0
    ;;
  down)
    if [ -f "$state/started" ]; then "$cluster" down; rm -f "$state/started"; fi
    ;;
  *) echo "usage: slurm-fixture.sh up|down" >&2; exit 2 ;;
esac
