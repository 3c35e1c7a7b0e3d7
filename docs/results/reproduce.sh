#!/usr/bin/env bash
# Reproduces docs/results/: the paper's two cases (Yokota et al., docs/results/README.md), each run
# with its preset and seed 1 on this machine's cores, then its report (which simulates the selected
# solutions again) and the PNG figures of the README.
#
#   docs/results/reproduce.sh [BUILD_DIR] [RUN_DIR]
#
# BUILD_DIR (default build) holds bin/longjump-master and bin/longjump-worker; RUN_DIR (default
# results/paper) receives the runs. A run already in RUN_DIR is resumed (--resume-if-present), so
# the script can be stopped with Ctrl-C and started again across sittings. GENERATIONS (default
# 200, the paper's) stops each run after that many generations; the archive after generation g
# does not depend on how many follow, so GENERATIONS=g reproduces a committed partial result, and
# a later run with a larger count continues it. WORKERS (default 2) local workers per run.
# CASES (default "paper-case1 paper-case2") picks the cases. A case whose run directory holds no
# checkpoint continues from the one committed in docs/results/<case>/checkpoints/, so each
# sitting adds generations to the committed run, if that run was made on this build's model (its
# archive's first row re-simulates to its objectives and to its committed row1.json; FRESH=1
# begins it again instead, in an empty RUN_DIR). SAND=rft
# runs the cases in the resistive-force pit (--sand rft) into docs/results/rft/<case> (RUN_DIR
# default results/paper-rft). The PNG figures need Debian's chromium (deploy/install-deps.sh
# installs it).
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$repo/build}"
sand="${SAND:-}"
runs="${2:-$repo/results/paper${sand:+-$sand}}"
sand_flags=()
[[ -z "$sand" ]] || sand_flags=(--sand "$sand")
generations="${GENERATIONS:-200}"
workers="${WORKERS:-2}"
cases="${CASES:-paper-case1 paper-case2}"
master="$build/bin/longjump-master"
[[ -x "$master" ]] || { echo "reproduce: no $master (build first: cmake --build --preset release)" >&2; exit 2; }

# A PNG of an SVG or HTML file, as headless chromium draws it at WIDTHxHEIGHT.
screenshot() {
  local page="$1" png="$2" size="$3"
  chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size="$size" \
    --screenshot="$png" "file://$page" >/dev/null 2>&1
  [[ -s "$png" ]] || { echo "reproduce: chromium drew nothing for $page" >&2; exit 1; }
}

# Whether the run in DIR (its archive.csv and config.textproto) was made on this build's model:
# its archive's first row must re-simulate to the objectives it states, and, where DIR holds
# row1.json (row 1's whole objectives.json when it was committed, its wall time left out), to
# every number of that too (first contact, end, particle-steps, contacts), which a change of the
# sand moves even where the objectives stay (a J1 set at first contact, J2 before it).
same_model() {
  local dir="$1" check status=0
  [[ -s "$dir/archive.csv" ]] || return 0  # no generation done yet: nothing to mix
  check="$(mktemp -d)"
  sed -n 2p "$dir/archive.csv" | awk -F, '{print $NF}' >"$check/genome"
  if ! "$build/bin/longjump-worker" simulate --config "$dir/config.textproto" \
    --genome "$check/genome" --out "$check/row1" >"$check/log" 2>&1; then
    echo "reproduce: row 1 of $dir/archive.csv no longer simulates on this build" \
      "($(tail -n 1 "$check/log")): it was made on another model" >&2
    status=1
  elif ! python3 - "$dir" "$check/row1/objectives.json" <<'PY'
import csv, json, math, os, sys
run, path = sys.argv[1], sys.argv[2]
row = next(csv.DictReader(open(os.path.join(run, "archive.csv"))))
got = json.load(open(path))
bad = [f"{k} {v!r} (archive {row[k]})" for k, v in got["objectives"].items()
       if not math.isclose(v, float(row[k]), rel_tol=1e-12, abs_tol=1e-12)]
committed = os.path.join(run, "row1.json")
if not bad and os.path.exists(committed):
    want = json.load(open(committed))
    got["counters"].pop("wall_s", None)
    bad = [f"{k} {got[k]!r} (committed {want[k]!r})" for k in want if got.get(k) != want[k]]
if bad:
    sys.exit(f"reproduce: row 1 of {run}/archive.csv re-simulates to " + ", ".join(bad) +
             " on this build: it was made on another model. Check out the commit that "
             "docs/results/README.md names, or begin again with FRESH=1 and an empty RUN_DIR.")
PY
  then
    status=1
  fi
  rm -rf "$check"
  return "$status"
}

# Row 1's objectives.json on this build, without its wall time, as DIR/row1.json.
record_row1() {
  local dir="$1" check
  check="$(mktemp -d)"
  sed -n 2p "$dir/archive.csv" | awk -F, '{print $NF}' >"$check/genome"
  "$build/bin/longjump-worker" simulate --config "$dir/config.textproto" \
    --genome "$check/genome" --out "$check/row1" >/dev/null
  python3 -c 'import json, sys
o = json.load(open(sys.argv[1])); o["counters"].pop("wall_s", None)
json.dump(o, open(sys.argv[2], "w"), indent=2); open(sys.argv[2], "a").write("\n")' \
    "$check/row1/objectives.json" "$dir/row1.json"
  rm -rf "$check"
}

for case in $cases; do
  run="$runs/$case"
  dest="$repo/docs/results/${sand:+$sand/}$case"
  # Only a run made on this build's model is continued (same_model), or the generations added
  # would mix two models. FRESH=1 begins the case again at generation 0, in an empty RUN_DIR.
  if [[ -d "$run/checkpoints" ]]; then
    if [[ -n "${FRESH:-}" ]]; then
      echo "reproduce: FRESH=1, but $run holds a run: move it aside first" >&2
      exit 1
    fi
    same_model "$run" || exit 1
  elif [[ -d "$dest/checkpoints" && -z "${FRESH:-}" ]]; then
    # A committed run is continued, not begun again: its newest checkpoint seeds a run directory
    # that holds none (a checkpoint holds the whole run: archive, history, failures, cache).
    same_model "$dest" || exit 1
    mkdir -p "$run/checkpoints"
    cp "$dest/checkpoints/"*.ckpt "$run/checkpoints/"
    echo "reproduce: $case continues from the committed checkpoint"
  fi
  "$master" --preset "$case" "${sand_flags[@]}" --seed 1 --generations "$generations" \
    --local-workers "$workers" --out "$run" --resume-if-present
  # A run that reached its generations has written its full report; one stopped sooner (Ctrl-C)
  # has the light one, so it is written here (the selected solutions simulated again).
  last="$(tail -n 1 "$run/history.csv" | cut -d, -f1)"
  [[ "$last" == "$generations" ]] || "$master" report "$run"
  mkdir -p "$dest/figures" "$dest/checkpoints"
  cp "$run/config.textproto" "$run/archive.csv" "$run/history.csv" "$run/report.html" "$dest/"
  record_row1 "$dest"
  rm -f "$dest/checkpoints/"*.ckpt
  checkpoints=("$run"/checkpoints/gen-*.ckpt)  # gen-NNNNNN: the glob sorts them by generation
  cp "${checkpoints[-1]}" "$dest/checkpoints/"
  for solution in "$run"/solutions/*/; do
    name="$(basename "$solution")"
    screenshot "$solution/landing_sequence.svg" "$dest/figures/$name-landing.png" 1400,560
  done
  screenshot "$run/report.html" "$dest/figures/report.png" 1200,2400
done
echo "reproduce: docs/results/ updated from $runs"
