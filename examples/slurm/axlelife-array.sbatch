#!/bin/bash
# One shard of a sharded axlelife run per array task (issue 10).
#
#   axlelife conditions profiles/routes/reference-hsr.yaml --out plan.json
#   sbatch --array=0-9 axlelife-array.sbatch          # 10 shards, task ids 0..9
#
# or use submit.sh, which also queues the merge. The array may start at any id (--array=1-10
# works: SLURM_ARRAY_TASK_MIN is subtracted); the shard count is SLURM_ARRAY_TASK_COUNT. A task
# that fails or is pre-empted can simply be re-run: entries already in the store are skipped.
#SBATCH --job-name=axlelife-shard
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=1G
#SBATCH --time=02:00:00
#SBATCH --output=axlelife-shard-%A_%a.out
#SBATCH --requeue
set -euo pipefail

AXLELIFE=${AXLELIFE:-axlelife}          # path of the binary (a test sets it)
PLAN=${PLAN:-plan.json}                 # written by `axlelife conditions`
STORE=${STORE:-axlelife-store}          # shared directory visible to every node
THREADS=${SLURM_CPUS_PER_TASK:-1}

: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=0-(N-1)}"
: "${SLURM_ARRAY_TASK_COUNT:?submit with sbatch --array=0-(N-1)}"

# --shard is left out: run-conditions reads SLURM_ARRAY_TASK_ID / _MIN / _STEP / _COUNT.
exec "$AXLELIFE" run-conditions "$PLAN" --store "$STORE" --threads "$THREADS"
