#!/usr/bin/env bash
# The master's dispatch rate and its own CPU per task (issue 12, "Dispatch"): zdt1 (microsecond
# evaluations), population 100, 200 generations, served by two workers started apart from the
# master so that /usr/bin/time measures the master alone. The run directory is on /dev/shm when
# it exists (the checkpoints' fsyncs are then nearly free). Run it on a quiet machine; it prints
# the wall time, the evaluations a second and the master's CPU per task.
#   bench/dispatch.sh [BUILD_DIR] [TASKS_PER_SLOT]     (defaults: build, 16)
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
per_slot=${2:-16}
root=/tmp
[ -d /dev/shm ] && root=/dev/shm
work=$(mktemp -d "$root/longjump-dispatch.XXXXXX")
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
printf 'base_preset: "zdt1"\nservice { tasks_per_slot: %s }\n' "$per_slot" >"$work/config.textproto"
for _ in 1 2; do
  "$build/bin/longjump-worker" --connect "tcp://127.0.0.1:$port" --log-level warn \
    >>"$work/workers.log" 2>&1 &
  pids+=("$!")
done
/usr/bin/time -f '%U %S %M' -o "$work/time.txt" "$build/bin/longjump-master" \
  --config "$work/config.textproto" --population 100 --generations 200 --local-workers 0 \
  --bind "tcp://127.0.0.1:$port" --out "$work/run" --log-level warn >"$work/master.log" 2>&1
python3 - "$work/run/history.csv" "$work/time.txt" "$per_slot" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
user, system, rss_kb = open(sys.argv[2]).read().split()
evaluations = int(rows[-1]["evaluations"])
wall = float(rows[-1]["elapsed_s"])
cpu = float(user) + float(system)
print(f"tasks_per_slot {sys.argv[3]}: {evaluations} evaluations in {wall:.2f} s "
      f"({evaluations / wall:.0f}/s); master CPU {float(user):.2f} s user + {float(system):.2f} s "
      f"system = {1e3 * cpu / evaluations:.3f} ms a task; peak RSS {int(rss_kb) // 1024} MB")
PY
