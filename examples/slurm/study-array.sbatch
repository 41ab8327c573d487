#!/bin/bash
# A samara study as a Slurm job array: N shards of one study share one output folder.
# Shards are 0-based: --array=0-(N-1) runs shards 0/N ... (N-1)/N. Submit, then gather:
#
#   jid=$(sbatch --parsable --export=ALL,STUDY=studies/drop-footprint.toml,OUT=out/drops examples/slurm/study-array.sbatch)
#   sbatch --dependency=afterok:$jid --export=ALL,STUDY=studies/drop-footprint.toml,OUT=out/drops \
#          --wrap 'samara sweep "$STUDY" --out "$OUT" --summaries-only --resume'
#
# The gather step reruns nothing: every case is in the shards' part files, so it only merges
# them into $OUT/summaries.parquet (samara.load_study reads the parts directly, too).
#SBATCH --job-name=samara-study
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
STUDY=${STUDY:?set STUDY to the study file}
OUT=${OUT:?set OUT to the output folder}
SAMARA=${SAMARA:-samara}
# one thread per reserved CPU: the task never oversubscribes its allocation
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
exec "$SAMARA" sweep "$STUDY" --out "$OUT" --summaries-only \
    --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}"
