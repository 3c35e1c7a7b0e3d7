#!/usr/bin/env bash
# A run on a Slurm cluster: task 0 runs the master, every other task a worker (task.sh).
#   cd longjump && sbatch --ntasks=9 --cpus-per-task=4 deploy/slurm/longjump.sbatch --preset paper-case1
# Arguments are the master's flags. Submit from the repository root (Slurm runs a copy of this
# file, so task.sh and build/bin are found from $SLURM_SUBMIT_DIR), or set LONGJUMP_HOME and
# LONGJUMP_BIN. The run goes to LONGJUMP_OUT (default results/slurm-<job id>, on the shared
# filesystem); its `endpoint` file tells workers where the master listens (LONGJUMP_PORT, default
# a free port),
# and its curve/ directory holds the run's CURVE keys, made by task 0 (task.sh; README "Security").
#
# Five minutes before the time limit Slurm sends USR1 to this script (--signal=B:USR1@300); it
# sends SIGTERM to the tasks, on which the master checkpoints and workers finish their
# evaluations, then requeues the job, which continues the run (--resume-if-present), as it does
# after a node failure (--requeue). More workers: deploy/slurm/workers.sbatch.
#SBATCH --job-name=longjump
#SBATCH --ntasks=5
#SBATCH --cpus-per-task=2
#SBATCH --time=12:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=longjump-%j.out
set -euo pipefail

export LONGJUMP_HOME=${LONGJUMP_HOME:-${SLURM_SUBMIT_DIR:-$PWD}}
export LONGJUMP_BIN=${LONGJUMP_BIN:-$LONGJUMP_HOME/build/bin}
export LONGJUMP_OUT=${LONGJUMP_OUT:-$LONGJUMP_HOME/results/slurm-${SLURM_JOB_ID:?not in a Slurm job}}
mkdir -p "$LONGJUMP_OUT"
# LONGJUMP_OUT/endpoint is written by the master once it holds the run's lock: one left by a
# crashed master is replaced then, and that of a live run (this job submitted twice) is never
# touched, since its master refuses the second one.

time_is_up=0
# shellcheck disable=SC2317  # reached through the trap
on_usr1() {
  time_is_up=1
  echo "longjump: time limit near: checkpointing (job $SLURM_JOB_ID)"
  # -s without --batch or --full signals the job's steps but not this script (scancel(1)).
  scancel --signal=TERM "$SLURM_JOB_ID"
}
trap on_usr1 USR1

# In the background, so that bash runs the trap at once instead of after srun returns. Each task
# gets its --cpus-per-task again: srun of Slurm 22.05 (Debian 12's) does not inherit sbatch's
# (srun(1), --cpus-per-task), and a worker runs that many evaluations at once (--slots).
srun --kill-on-bad-exit=0 --cpus-per-task="${SLURM_CPUS_PER_TASK:-1}" \
  "$LONGJUMP_HOME/deploy/slurm/task.sh" "$@" &
srun_pid=$!
# shellcheck source=SCRIPTDIR/wait_for_exit.sh
source "$LONGJUMP_HOME/deploy/slurm/wait_for_exit.sh"
wait_for_exit "$srun_pid" && status=0 || status=$?

# shellcheck source=SCRIPTDIR/run_complete.sh
source "$LONGJUMP_HOME/deploy/slurm/run_complete.sh"

if [ "$time_is_up" -eq 1 ] && ! run_complete; then
  echo "longjump: requeueing job $SLURM_JOB_ID to continue $LONGJUMP_OUT"
  scontrol requeue "$SLURM_JOB_ID"
fi
exit "$status"
