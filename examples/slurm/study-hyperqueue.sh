#!/bin/bash
# A samara study as a HyperQueue task array (hq submit --array): the same sharding as Slurm.
#
#   hq submit --array=0-3 --cpus=1 --env STUDY=studies/drop-footprint.toml --env OUT=out/drops \
#       --env SHARDS=4 examples/slurm/study-hyperqueue.sh
#   hq job wait last && samara sweep studies/drop-footprint.toml --out out/drops --summaries-only --resume
set -euo pipefail
STUDY=${STUDY:?set STUDY to the study file}
OUT=${OUT:?set OUT to the output folder}
SHARDS=${SHARDS:?set SHARDS to the array length N}
SAMARA=${SAMARA:-samara}
export RAYON_NUM_THREADS=${HQ_CPUS:-1}
exec "$SAMARA" sweep "$STUDY" --out "$OUT" --summaries-only --shard "${HQ_TASK_ID}/${SHARDS}"
