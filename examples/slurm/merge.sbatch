#!/bin/bash
# Merge step of a sharded axlelife run: submitted by submit.sh with
# --dependency=afterok:<array job id>, so it starts when every shard succeeded. Exits 2 (and
# lists the missing condition ids) when the store is incomplete.
#SBATCH --job-name=axlelife-merge
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=axlelife-merge-%j.out
set -euo pipefail

AXLELIFE=${AXLELIFE:-axlelife}
PLAN=${PLAN:-plan.json}
STORE=${STORE:-axlelife-store}
OUT=${OUT:-reports}

exec "$AXLELIFE" merge "$PLAN" --store "$STORE" --out "$OUT" --threads "${SLURM_CPUS_PER_TASK:-1}"
