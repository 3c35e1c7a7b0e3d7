#!/usr/bin/env bash
# More workers for a running master (longjump.sbatch), as a job array: each element is one
# worker that reads the master's endpoint from the run directory and connects to it, with the
# run's CURVE keys (LONGJUMP_OUT/curve, made by the master's task).
#   LONGJUMP_OUT=results/slurm-1234 sbatch --array=1-8 deploy/slurm/workers.sbatch
# LONGJUMP_OUT must be the master's run directory (on the shared filesystem); submit from the
# repository root, or set LONGJUMP_HOME and LONGJUMP_BIN. A worker outlives the master's
# checkpoints (the run's job requeued at its time limit: it waits up to LONGJUMP_WAIT_S, 600 s,
# for the master's return), and leaves when the run is complete, or on its own time limit
# (SIGTERM: it finishes its evaluations first).
#SBATCH --job-name=longjump-workers
#SBATCH --array=1-4
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=12:00:00
#SBATCH --output=longjump-workers-%A_%a.out
set -euo pipefail

export LONGJUMP_HOME=${LONGJUMP_HOME:-${SLURM_SUBMIT_DIR:-$PWD}}
export LONGJUMP_BIN=${LONGJUMP_BIN:-$LONGJUMP_HOME/build/bin}
: "${LONGJUMP_OUT:?set LONGJUMP_OUT to the run directory of the master}"
export LONGJUMP_OUT
# --cpus-per-task again: srun of Slurm 22.05 does not inherit sbatch's (srun(1)).
exec srun --cpus-per-task="${SLURM_CPUS_PER_TASK:-1}" "$LONGJUMP_HOME/deploy/slurm/task.sh" --worker
