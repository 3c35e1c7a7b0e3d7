#!/usr/bin/env bash
# One task of longjump.sbatch (run by srun): task 0 is the master, the others are workers.
#   task.sh [MASTER FLAGS...]   task 0: the master, on LONGJUMP_OUT; other tasks: a worker
#   task.sh --worker            a worker only (workers.sbatch)
# The master binds tcp://0.0.0.0:LONGJUMP_PORT (default: a free port the kernel picks, so that
# runs whose masters share a node do not collide) and, once it holds the run directory's lock,
# writes `tcp://host:port` to LONGJUMP_OUT/endpoint (--endpoint-file); a worker waits for that
# file (up to LONGJUMP_WAIT_S, 600 s), connects to it, and stops when the file is gone or names
# another master. A second master on the same directory (a job submitted again while the first
# runs) is refused before it touches the file, so the live run keeps its workers.
# CURVE (README "Security"): before it writes the endpoint, the master task makes the run's keys
# in LONGJUMP_CURVE_DIR (default LONGJUMP_OUT/curve, on the shared filesystem, the user's alone):
# master/ and worker/, each a pair from `longjump-master keygen` (kept across requeues), and
# authorized/, the allow-list, holding worker/'s public key. Every worker uses that one pair, so
# another user of the cluster who can reach the port cannot join the run or read its traffic.
set -euo pipefail
: "${LONGJUMP_BIN:?}" "${LONGJUMP_OUT:?}"
endpoint_file=$LONGJUMP_OUT/endpoint
port=${LONGJUMP_PORT:-*}
curve=${LONGJUMP_CURVE_DIR:-$LONGJUMP_OUT/curve}
# shellcheck source=SCRIPTDIR/wait_for_exit.sh
source "$(dirname "${BASH_SOURCE[0]}")/wait_for_exit.sh"
# shellcheck source=SCRIPTDIR/run_complete.sh
source "$(dirname "${BASH_SOURCE[0]}")/run_complete.sh"

# Runs "$@" in the background and passes SIGTERM/SIGINT on (and sets `stopping`): this shell is
# the task Slurm signals, and it must outlive the program to clean up after it. USR1 (the
# endpoint watcher below: the master has ended) stops the program without `stopping`.
# `child` is global, and empty once the program has ended: a signal can come after (a job
# cancelled while this task cleans up) and its trap must not name a variable out of scope.
stopping=0
child=""
run_forwarding() {
  "$@" &
  child=$!
  local status=0
  trap 'stopping=1; [ -z "$child" ] || kill -TERM "$child" 2>/dev/null || true' TERM INT
  trap '[ -z "$child" ] || kill -TERM "$child" 2>/dev/null || true' USR1
  wait_for_exit "$child" && status=0 || status=$?
  child=""
  return "$status"
}

if [ "${1:-}" != "--worker" ] && [ "${SLURM_PROCID:-0}" -eq 0 ]; then
  (
    umask 077
    mkdir -p "$curve/authorized"
    for side in master worker; do
      [ -e "$curve/$side/secret.key" ] || "$LONGJUMP_BIN/longjump-master" keygen "$curve/$side"
    done
    cp "$curve/worker/public.key" "$curve/authorized/slurm-workers.key"
  )
  status=0
  run_forwarding "$LONGJUMP_BIN/longjump-master" --out "$LONGJUMP_OUT" --resume-if-present \
    --local-workers 0 --bind "tcp://0.0.0.0:$port" --endpoint-file "$endpoint_file" \
    --curve-secret-key "$curve/master/secret.key" --curve-authorized "$curve/authorized" \
    "$@" || status=$?
  # The master removes its file when it ends; one that was killed (a crash, the OOM killer)
  # could not, and no worker should wait for a master that is gone. A refused master (exit 2)
  # never wrote it: the file is the live run's.
  if [ "$status" -gt 128 ] && grep -q "^tcp://$(hostname):" "$endpoint_file" 2>/dev/null; then
    rm -f "$endpoint_file"
  fi
  exit "$status"
fi

# The endpoint file's first line, or nothing if it is gone. Read once for each decision: the
# master removes the file when it ends, at any moment between two reads.
endpoint_now() { head -n 1 "$endpoint_file" 2>/dev/null || true; }

# Waits (up to LONGJUMP_WAIT_S, 600 s) for the master's endpoint and sets `endpoint` to it;
# false if none came.
endpoint=""
wait_for_endpoint() {
  local waited=0
  until endpoint=$(endpoint_now) && [ -n "$endpoint" ]; do
    if [ "$waited" -ge "${LONGJUMP_WAIT_S:-600}" ]; then
      echo "longjump worker: no master endpoint in $endpoint_file after $waited s" >&2
      return 1
    fi
    sleep 2
    waited=$((waited + 2))
  done
}

# One worker for the master of the endpoint file. The file is removed once that master has
# ended, however it ended (done, checkpointed, crashed), and replaced by the next master of the
# run: the worker then stops too, rather than retrying its connection, and holding the job's
# CPUs, until the time limit. (A master that ends cleanly also sends Shutdown; one that crashed
# cannot.) `served` is the endpoint it served.
served=""
serve() {
  served=$endpoint
  (
    while [ "$(endpoint_now)" = "$served" ]; do sleep 5; done
    if [ -e "$endpoint_file" ]; then
      echo "longjump worker: $endpoint_file names another master: stopping to serve it" >&2
    else
      echo "longjump worker: $endpoint_file is gone (the master has ended): stopping" >&2
    fi
    kill -USR1 $$ 2>/dev/null || true
  ) &
  local watcher=$! status=0
  run_forwarding "$LONGJUMP_BIN/longjump-worker" --connect "$served" \
    --slots "${SLURM_CPUS_PER_TASK:-1}" \
    --curve-server-key "$curve/master/public.key" --curve-secret-key "$curve/worker/secret.key" ||
    status=$?
  kill "$watcher" 2>/dev/null || true
  return "$status"
}

if [ "${1:-}" = "--worker" ]; then
  # A worker of workers.sbatch outlives its master's checkpoints: the run's job is requeued at
  # its time limit and its master comes back with a new endpoint, which this worker waits for
  # and serves, until the run is complete or this task is stopped (its own time limit).
  while :; do
    wait_for_endpoint || exit 1
    status=0
    serve || status=$?
    if [ "$status" -ne 0 ] || [ "$stopping" -eq 1 ] || run_complete; then exit "$status"; fi
    echo "longjump worker: the master stopped before the end of the run: waiting for its return" >&2
  done
fi
# A worker task of the run's own job ends with its master: the requeued job starts its own. It
# serves on only if the file names another master (a previous job's, left by a crash, replaced
# by this job's). (Its master ending removes the file: read twice, once to see it is there and
# once to see what it names, the file could go in between, and the worker then waited 600 s for
# a master that had finished the run.)
while :; do
  wait_for_endpoint || exit 1
  status=0
  serve || status=$?
  now=$(endpoint_now)
  if [ "$status" -ne 0 ] || [ "$stopping" -eq 1 ] || [ -z "$now" ] || [ "$now" = "$served" ] ||
    run_complete; then
    exit "$status"
  fi
done
