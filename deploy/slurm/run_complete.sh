# shellcheck shell=bash
# Sourced by longjump.sbatch and task.sh. run_complete: whether the run in LONGJUMP_OUT is done:
# history.csv has a row for each of its config's generations. (Not archive.csv: the master
# rewrites it after every generation, so it is there from the first one on.)
run_complete() {
  local wanted rows
  wanted=$(sed -n 's/^generations: *//p' "$LONGJUMP_OUT/config.textproto" 2>/dev/null)
  rows=$(($(wc -l <"$LONGJUMP_OUT/history.csv" 2>/dev/null || echo 1) - 1))
  [ -n "$wanted" ] && [ "$rows" -ge "$wanted" ]
}
