#!/bin/bash
# Enumerate the conditions, submit the shards as a job array and the merge as a dependent job.
#
#   examples/slurm/submit.sh SHARDS ROUTE.yaml [ROUTE.yaml…]
#
# Environment: AXLELIFE (binary), PLAN, STORE, OUT as in the two sbatch scripts; run it in a
# directory on the shared filesystem (the tasks run in the submit directory).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
shards=${1:?usage: submit.sh SHARDS ROUTE.yaml…}
shift
export AXLELIFE=${AXLELIFE:-axlelife} PLAN=${PLAN:-plan.json} STORE=${STORE:-axlelife-store} OUT=${OUT:-reports}

"$AXLELIFE" conditions "$@" --out "$PLAN"
mkdir -p "$STORE"
array=$(sbatch --parsable --export=ALL --array="0-$((shards - 1))" "$here/axlelife-array.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --export=ALL --dependency="afterok:$array" "$here/merge.sbatch")
echo "shards: job $array (array 0-$((shards - 1))), merge: job $merge"
