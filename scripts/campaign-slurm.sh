#!/bin/sh
# One shard of a campaign per task of a Slurm job array:
#   sbatch --array=1-16 scripts/campaign-slurm.sh SCENARIO N SEED OUTDIR MAP
# writes OUTDIR/shard-K.csv for task K of the array's M tasks; once every
# task has finished,
#   swim campaign-merge -o campaign.csv OUTDIR/shard-*.csv
# joins them (it refuses a missing, doubled or foreign shard). Give every
# task the same MAP (swim identify SCENARIO -o MAP first), so that none
# identifies it again. SWIM names the program (default: swim on PATH).
#SBATCH --job-name=swim-campaign
#SBATCH --cpus-per-task=2
#SBATCH --output=swim-campaign-%A_%a.log
set -eu
[ $# -eq 5 ] || { echo "usage: sbatch --array=1-M $0 SCENARIO N SEED OUTDIR MAP" >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?run it as a job array (sbatch --array=1-M)}"
: "${SLURM_ARRAY_TASK_COUNT:?run it as a job array (sbatch --array=1-M)}"
K=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
mkdir -p "$4"
exec "${SWIM:-swim}" campaign "$1" -n "$2" --seed "$3" --shard "$K/$SLURM_ARRAY_TASK_COUNT" \
    --map "$5" -q -o "$4/shard-$K.csv"
