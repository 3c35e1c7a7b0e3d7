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
# archive's first row re-simulates to its objectives; FRESH=1 begins it again instead). SAND=rft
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

for case in $cases; do
  run="$runs/$case"
  dest="$repo/docs/results/${sand:+$sand/}$case"
  # A committed run is continued, not begun again: its newest checkpoint seeds a run directory
  # that holds none (a checkpoint holds the whole run: archive, history, failures, cache).
  # Only a run made on this build's model is continued: the committed archive's first row must
  # re-simulate to the objectives it states, or the generations added would mix two models.
  # FRESH=1 begins such a case again at generation 0.
  if [[ ! -d "$run/checkpoints" && -d "$dest/checkpoints" && -z "${FRESH:-}" ]]; then
    check="$(mktemp -d)"
    sed -n 2p "$dest/archive.csv" | awk -F, '{print $NF}' >"$check/genome"
    "$build/bin/longjump-worker" simulate --config "$dest/config.textproto" \
      --genome "$check/genome" --out "$check/row1" >/dev/null
    if ! python3 - "$dest/archive.csv" "$check/row1/objectives.json" <<'PY'
import csv, json, math, sys
row = next(csv.DictReader(open(sys.argv[1])))
got = json.load(open(sys.argv[2]))["objectives"]
bad = [f"{k} {got[k]!r} (archive {row[k]})" for k in got
       if not math.isclose(got[k], float(row[k]), rel_tol=1e-12, abs_tol=1e-12)]
if bad:
    sys.exit("reproduce: the committed archive's row 1 re-simulates to " + ", ".join(bad) +
             " on this build: it was made on another model. Check out the commit that "
             "docs/results/README.md names, or begin again with FRESH=1.")
PY
    then
      rm -rf "$check"
      exit 1
    fi
    rm -rf "$check"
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
