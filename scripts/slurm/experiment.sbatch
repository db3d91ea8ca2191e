#!/bin/bash
# One shard of a dingdent experiment per array task (docs/deployment.md):
#
#   jid=$(sbatch --parsable --array=0-3 scripts/slurm/experiment.sbatch EXPERIMENT.yaml OUT)
#   sbatch --dependency=afterok:$jid scripts/slurm/merge.sbatch OUT 4
#
# Task K of N writes OUT/shard-K (its runs and shard.json). The array must start at 0:
# --shard is 0-based, like SLURM_ARRAY_TASK_ID, and dingdent refuses K >= N (exit 2). A shard
# exits 0 once it ran all its runs, failed ones included (the merge reports those), so
# afterok means "every shard finished". DINGDENT names the binary (default: dingdent on PATH).
#SBATCH --job-name=dingdent-shard
#SBATCH --cpus-per-task=1
#SBATCH --output=dingdent-shard-%A_%a.log
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 EXPERIMENT.yaml OUT" >&2
  exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-(N-1)}"
unset DISPLAY  # workers render nothing; the merge writes the tables
exec "${DINGDENT:-dingdent}" -q experiment "$1" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --output "$2/shard-$SLURM_ARRAY_TASK_ID"
