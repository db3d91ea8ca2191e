#!/bin/bash
# The merge after an experiment's (or a batch's) shards (docs/deployment.md):
#
#   sbatch --dependency=afterok:$jid scripts/slurm/merge.sbatch OUT N
#
# Combines OUT/shard-0 .. OUT/shard-(N-1) into OUT/merged: the tables one unsharded run
# writes. Every shard is named, so a missing one is an error naming it (exit 2).
#SBATCH --job-name=dingdent-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=dingdent-merge-%j.log
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: sbatch --dependency=afterok:JOBID $0 OUT N" >&2
  exit 2
fi
shards=()
for ((k = 0; k < $2; k++)); do shards+=("$1/shard-$k"); done
unset DISPLAY
exec "${DINGDENT:-dingdent}" -q merge "${shards[@]}" --output "$1/merged"
