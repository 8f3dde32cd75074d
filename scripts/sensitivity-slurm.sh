#!/usr/bin/env bash
# A sensitivity study of piezowing as a Slurm job array: each array task evaluates one shard
# of the design (rows [K*M/N, (K+1)*M/N) of M = N_base (D + 2)) and writes it atomically; a
# merge job, started when every task has succeeded, combines the shards into the same files
# as the unsharded run, byte for byte. A failed or killed task is rerun alone:
#     sbatch --array=K scripts/sensitivity-slurm.sh      (then the merge again)
#
# Submit (the merge runs after the whole array):
#     jid=$(sbatch --parsable scripts/sensitivity-slurm.sh)
#     sbatch --dependency=afterok:$jid --export=ALL,MERGE=1 scripts/sensitivity-slurm.sh
#
# Settings by environment (defaults in brackets): VARIANT [consistent], MODEL [single; or
# exact:64, modes:4: the model form of the tips], BASE_SAMPLES [65536], SEED [0], SHARDS [64,
# must equal the array size], SHARD_DIR [shards], OUT [data], PIEZOWING [piezowing].
# The exact wing's study of 10^5 samples (N = 131072, 1 703 936 rows; the cost per row on a
# 2-core machine is in the book's performance chapter) as 1024 tasks:
#     jid=$(MODEL=exact:64 BASE_SAMPLES=131072 SHARDS=1024 sbatch --parsable --array=0-1023 \
#         --time=04:00:00 scripts/sensitivity-slurm.sh)
#     MODEL=exact:64 BASE_SAMPLES=131072 SHARDS=1024 sbatch --dependency=afterok:$jid \
#         --export=ALL,MERGE=1 scripts/sensitivity-slurm.sh
#SBATCH --job-name=piezowing-sensitivity
#SBATCH --array=0-63
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail

VARIANT=${VARIANT:-consistent}
MODEL=${MODEL:-single}
BASE_SAMPLES=${BASE_SAMPLES:-65536}
SEED=${SEED:-0}
SHARDS=${SHARDS:-64}
SHARD_DIR=${SHARD_DIR:-shards}
OUT=${OUT:-data}
PIEZOWING=${PIEZOWING:-piezowing}
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
mkdir -p "$SHARD_DIR"
NAME=$VARIANT
[[ "$MODEL" == single ]] || NAME="$VARIANT-${MODEL//:/}"

common=(sensitivity --variant "$VARIANT" --model "$MODEL" --base-samples "$BASE_SAMPLES" --seed "$SEED")
if [[ "${MERGE:-0}" == 1 ]]; then
    files=()
    for ((k = 0; k < SHARDS; k++)); do
        files+=("$SHARD_DIR/$NAME-$k-of-$SHARDS.jsonl")
    done
    exec "$PIEZOWING" "${common[@]}" --merge "${files[@]}" --out "$OUT"
fi
k=${SLURM_ARRAY_TASK_ID:?run as an array job (sbatch), or set SLURM_ARRAY_TASK_ID}
exec "$PIEZOWING" "${common[@]}" --shard "$k/$SHARDS" \
    --shard-out "$SHARD_DIR/$NAME-$k-of-$SHARDS.jsonl"
