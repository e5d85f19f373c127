#!/bin/bash
# labanseg batch as a Slurm array job: task I of the array segments shard I of N of the library
# (labanseg reads SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT itself).
# Every task reads the library and writes into OUT on the same shared file system.
#
#   JOB=$(sbatch --parsable --export=ALL,LIBRARY=/shared/mocap/cmu,OUT=/shared/mocap/cmu.segments docs/batch/slurm_array.sh [OPTIONS...])
#   sbatch --dependency=afterany:$JOB --wrap "labanseg batch --merge /shared/mocap/cmu.segments"
#
# A task killed (preempted, out of time) and requeued resumes: takes whose outputs are up to
# date are not redone. Exit code 2 (some takes failed; each is in the shard's summary with its
# error) shows as FAILED in sacct with exit code 2:0.
#SBATCH --job-name=labanseg
#SBATCH --array=0-15
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --requeue
#SBATCH --output=labanseg_%A_%a.log
set -uo pipefail
LABANSEG="${LABANSEG:-labanseg}"
LIBRARY="${LIBRARY:?set LIBRARY to the folder (or manifest) of takes}"
OUT="${OUT:?set OUT to the output folder}"
exec "$LABANSEG" batch "$LIBRARY" --out "$OUT" --jobs 1 --threads "${SLURM_CPUS_PER_TASK:-2}" "$@"
