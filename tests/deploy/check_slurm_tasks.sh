#!/usr/bin/env bash
# deploy/slurm/task.sh without Slurm: a master task and two worker tasks (one started as task 1,
# one as `--worker`, both before the master, so they wait for its endpoint file) run a small
# zdt1 run; SIGTERM to the tasks (what the sbatch script's USR1 trap has Slurm send) makes the
# master checkpoint and remove the endpoint; the same task command again resumes to the end. The
# tasks speak CURVE with the keys the master task makes (the workers' key let in, the secret
# keys mode 0600) and keep across the restart.
#   check_slurm_tasks.sh BIN_DIR
set -euo pipefail
task=$(cd "$(dirname "$0")/../../deploy/slurm" && pwd)/task.sh
export LONGJUMP_BIN=$1
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
export LONGJUMP_OUT=$tmp/run LONGJUMP_WAIT_S=60
# A free port: the kernel's choice for an ephemeral bind, released at once.
LONGJUMP_PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("",0)); print(s.getsockname()[1])')
export LONGJUMP_PORT
run=(--preset zdt1 --population 20 --generations 60 --seed 5)
mkdir -p "$LONGJUMP_OUT"

fail() { echo "check_slurm_tasks: $*"; for f in "$tmp"/*.log; do echo "== $f"; tail -n 20 "$f"; done; exit 1; }
# Waits up to $1 s for "$2" (a command) to succeed.
wait_for() { local t=$1; shift; for ((i = 0; i < t * 10; i++)); do "$@" && return 0; sleep 0.1; done; return 1; }
reached() { grep -Eq '^generation ([5-9]|[1-9][0-9])/' "$tmp/master.log" 2>/dev/null; }

SLURM_PROCID=1 "$task" >"$tmp/worker1.log" 2>&1 &
w1=$!
SLURM_PROCID=0 "$task" --worker >"$tmp/worker2.log" 2>&1 &
w2=$!
sleep 1
SLURM_PROCID=0 "$task" "${run[@]}" --benchmark-delay-ms 20 >"$tmp/master.log" 2>&1 &
master=$!
wait_for 5 test -s "$LONGJUMP_OUT/endpoint" || fail "no endpoint file"
grep -qx "tcp://$(hostname):$LONGJUMP_PORT" "$LONGJUMP_OUT/endpoint" ||
  fail "endpoint is not tcp://host:port"
endpoint_before=$(cat "$LONGJUMP_OUT/endpoint")
# The same run submitted again while it runs (its job requeued and pending, taken for failed):
# the second master is refused by the run's lock before it touches the endpoint file, so the
# live run keeps its workers (on a port of its own, as on another node). (Before, the second
# task rewrote the file and removed it on its refusal, and every worker of the live run stopped.)
status=0
LONGJUMP_PORT='' SLURM_PROCID=0 "$task" "${run[@]}" >"$tmp/second.log" 2>&1 || status=$?
[ "$status" -eq 2 ] || fail "a second master on the live run's directory exited $status, not 2"
grep -q "is in use by another longjump-master" "$tmp/second.log" ||
  fail "the second master did not say the run is in use"
[ "$(cat "$LONGJUMP_OUT/endpoint" 2>/dev/null)" = "$endpoint_before" ] ||
  fail "the second master's task changed the live run's endpoint file"
sleep 6  # longer than the workers' watch of the file; the run (about 12 s) goes on
{ kill -0 "$w1" && kill -0 "$w2"; } 2>/dev/null || fail "a worker stopped for the second master"
grep -q "done: " "$tmp/master.log" && fail "the run ended before the workers were checked"
wait_for 60 reached || fail "the master did not reach generation 5"
# The job's time limit: its tasks get SIGTERM (not the workers.sbatch worker, w2: its own job).
kill -TERM "$master" "$w1"
status=0
wait "$master" || status=$?
[ "$status" -eq 0 ] || fail "the master task exited $status after SIGTERM"
grep -q "interrupted after" "$tmp/master.log" || fail "the master did not checkpoint"
[ ! -e "$LONGJUMP_OUT/endpoint" ] || fail "the endpoint file outlived the master"
wait "$w1" || fail "a worker task failed"
# The workers.sbatch worker waits for the requeued job's master.
wait_for 15 grep -q "waiting for its return" "$tmp/worker2.log" ||
  fail "the --worker task did not wait for its master's return"
kill -0 "$w2" 2>/dev/null || fail "the --worker task ended with its master's checkpoint"
curve=$LONGJUMP_OUT/curve
grep -q "CURVE: this endpoint is encrypted; 1 worker keys are authorized" "$tmp/master.log" ||
  fail "the master did not run with CURVE"
[ "$(grep -c "CURVE: let in a worker" "$tmp/master.log")" -ge 2 ] || fail "the workers were not let in by key"
for f in "$curve/master/secret.key" "$curve/worker/secret.key"; do
  [ "$(stat -c %a "$f")" = 600 ] || fail "$f is not mode 0600"
done
keys_before=$(cat "$curve"/*/secret.key)

rm -f "$tmp/master.log"
SLURM_PROCID=0 "$task" "${run[@]}" >"$tmp/master.log" 2>&1 &
master=$!
SLURM_PROCID=1 "$task" >"$tmp/worker1.log" 2>&1 &
# Not archive.csv: the master writes it after every generation.
wait_for 60 grep -q "done: " "$tmp/master.log" || fail "the resumed run did not finish"
wait "$master" || fail "the resumed master failed"
grep -q "resuming from" "$tmp/master.log" || fail "the second master did not resume"
grep -q "done: 60 generations" "$tmp/master.log" || fail "the resumed run did not finish"
[ "$(cat "$curve"/*/secret.key)" = "$keys_before" ] || fail "the restart made new keys"
# The workers.sbatch worker served the resumed master and ends with the complete run.
wait_for 30 bash -c "! kill -0 $w2 2>/dev/null" || fail "the --worker task outlived the run"
wait "$w2" || fail "the --worker task failed"
[ "$(grep -c "joined master" "$tmp/worker2.log")" -ge 2 ] ||
  fail "the --worker task did not serve the resumed master"

# A master that crashes (SIGKILL) cannot send Shutdown: its task removes the endpoint, and the
# worker tasks then stop within seconds instead of retrying until the job's time limit.
export LONGJUMP_OUT=$tmp/crashed
mkdir -p "$LONGJUMP_OUT"
unset LONGJUMP_PORT  # a free port of the kernel's choice, named in the endpoint file
rm -f "$tmp/master.log"  # the finished run's: `reached` must not read it before the new one starts
SLURM_PROCID=0 "$task" "${run[@]}" --benchmark-delay-ms 5 >"$tmp/master.log" 2>&1 &
master=$!
SLURM_PROCID=1 "$task" >"$tmp/worker1.log" 2>&1 &
w1=$!
wait_for 60 reached || fail "the third master did not reach generation 5"
grep -Eqx "tcp://$(hostname):[0-9]+" "$LONGJUMP_OUT/endpoint" ||
  fail "the endpoint of a master on a free port is not tcp://host:port"
pkill -KILL -P "$master" -x longjump-master || fail "no longjump-master under the master task"
status=0
wait "$master" || status=$?
[ "$status" -ne 0 ] || fail "the master task of a killed master exited 0"
[ ! -e "$LONGJUMP_OUT/endpoint" ] || fail "the endpoint file outlived the killed master"
wait_for 30 bash -c "! kill -0 $w1 2>/dev/null" ||
  fail "the worker task still runs 30 s after its master was killed"
grep -q "is gone (the master has ended): stopping" "$tmp/worker1.log" ||
  fail "the worker task did not say why it stopped"
echo "slurm tasks: ok"
