# shellcheck shell=bash
# Sourced by longjump.sbatch and task.sh. wait_for_exit PID: waits until the background job PID
# has ended, through any number of trapped signals, and returns its exit status.
# A `wait` that a trap interrupts returns 128 + the signal, not the job's status, so the loop
# waits again while the job lives; and if the job ended in the moment between such a `wait` and
# `kill -0`, its own status is still to be had from one more `wait` (127 once it has been had:
# then the 128 + signal was the job's own exit by a signal).
wait_for_exit() {
  local pid=$1 status=0 again=0
  while :; do
    wait "$pid" && status=0 || status=$?
    kill -0 "$pid" 2>/dev/null || break  # a trap ended `wait`, not the job
  done
  if [ "$status" -gt 128 ]; then
    wait "$pid" 2>/dev/null || again=$?
    [ "$again" -eq 127 ] || status=$again
  fi
  return "$status"
}
