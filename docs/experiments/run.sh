#!/usr/bin/env bash
# Reproduces the experiments of the paper's section V with `trlb bench`.
#
#   docs/experiments/run.sh [FIGURE...]      FIGURE in: primitive buffers highlevel pp60
#                                            dense-small extensions large lattice cuboids
#                                            anytime-1s anytime-10s scaling optimal dense
#                                            arms
#                                            (dense = dense_first dense_improve)
#                                            (default: all)
#
# Every figure writes docs/experiments/results/<figure>.jsonl (one JSON line per run; an
# interrupted run resumes where it stopped), <figure>.md (the summary table) and <figure>.svg
# (time, success rate and actions / n against n, one line per planner).
#
# Instances: the published TRLB arrangement pairs (0,1),(2,3),...,(8,9) of each cell, read from
# ../shared/benchmarks beside the checkout (the same ones the authors' Python code was
# measured on, see docs/reference-figures.md), planner seeds 0 and 1: 10 runs a cell. Lattice
# and the density-0.4 cuboids have no published files: they are generated (`trlb generate`
# specs). Runs use JOBS worker threads (default 2) and a per-run limit of LIMIT seconds
# (default 10; the paper used 300, the reference runs 60; `dense` 2: its runs stop at the first plan).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bench_root="${BENCHMARKS:-$root/../shared/benchmarks}/trlb"
out="$here/results"
jobs="${JOBS:-2}"
limit="${LIMIT:-10}"
target="${CARGO_TARGET_DIR:-$root/target}"
(cd "$root" && cargo build --release -q -p trlb-cli)
trlb="$target/release/trlb"
mkdir -p "$out"

cells() { # cells FAMILY DENSITY N... -> one folder per n
  local fam="$1" d="$2"; shift 2
  for n in "$@"; do echo "$bench_root/$fam/D=$d/n=$n"; done
}

bench() { # bench NAME PLANNERS SETS...
  local name="$1" planners="$2"; shift 2
  echo "== $name"
  "$trlb" bench "$@" --planners "$planners" --instances "${INSTANCES:-5}" --seeds 0,1 \
    --time-limit "$limit" --jobs "$jobs" --resume -o "$out/$name.jsonl" \
    --plot "$out/$name.svg" > "$out/$name.md"
  cat "$out/$name.md"
}

small() { cells disks 0.3 10 20 30 40; cells disks 0.5 10 20 30 40; }

anytime() { # anytime NAME LIMIT SETS...: auto against the configurations it is made of
  local name="$1" lim="$2"; shift 2
  echo "== $name"
  "$trlb" bench "$@" --planners auto,RBM-SP-BST+near+repair+fallback,RBM-SP-BST-PP+near+repair,RBM-SP-BST,TBM-SP-BST+near+repair \
    --instances "${INSTANCES:-5}" --seeds 0 --time-limit "$lim" --jobs "$jobs" --resume -o "$out/$name.jsonl" \
    --plot "$out/$name.svg" --anytime-plot "$out/$name-curves.svg" > "$out/$name.md"
  cat "$out/$name.md"
}

# `dense` (issue 27): dense tables of our generator and of uniform rejection placement, one
# function per table; each writes results/<table>.jsonl and .md and puts the table into
# docs/RESULTS.md between the markers `<!-- <table> begin -->` and `<!-- <table> end -->`
# (into_results). A new table is one more function and one more line in `dense`.
dense_sets=("discs:n=20,40,60,100:density=0.6" "discs:n=20,40,60,100:density=0.48:placement=uniform")
dense_members=RBM-SP-BST-PP+near+repair+room,RBM-SP-BST-PP+near+repair,RBM-SP-BST+near+repair,TBM-SP-BST+near+repair

into_results() { # into_results TABLE: RESULTS.md's block of TABLE becomes results/TABLE.md
  python3 - "$root/docs/RESULTS.md" "$1" "$out/$1.md" <<'PY'
import sys
path, name, table = sys.argv[1:]
text = open(path).read()
begin, end = f"<!-- {name} begin -->", f"<!-- {name} end -->"
if begin not in text or end not in text:
    sys.exit(f"{path}: no {begin} ... {end} block")
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
open(path, "w").write(head + begin + "\n" + open(table).read() + end + tail)
PY
}

dense_first() { # first plans: auto with planner seeds 0..2, its members alone with seed 0
  local name=dense-first
  echo "== $name"
  for run in "auto 0..3" "$dense_members 0"; do
    set -- $run
    "$trlb" bench "${dense_sets[@]}" --planners "$1" --seeds "$2" --instances "${INSTANCES:-20}" \
      --first-plan --time-limit "${LIMIT:-2}" --jobs "$jobs" --resume -q -o "$out/$name.jsonl" > /dev/null
  done
  python3 "$here/first.py" "$out/$name.jsonl" | tee "$out/$name.md"
  into_results "$name"
}

dense() { dense_first; dense_improve; }

dense_improve() { # issue 27 item 2: auto's improvement phase on dense tables, one job so
  # times do not compete: actions per object at 1 s (read from the trace) and 10 s,
  # improvements by step, anytime curves (anytime.py); D=0.5 n=60 shared pairs at 1 s.
  echo "== dense_improve"
  "$trlb" bench "discs:n=60:density=0.6" --planners auto --instances "${INSTANCES:-20}" --seeds 0 \
    --time-limit "$limit" --jobs 1 --resume -q -o "$out/dense-improve-n60.jsonl" > /dev/null
  "$trlb" bench "discs:n=100:density=0.6" --planners auto --instances "${INSTANCES_100:-10}" --seeds 0 \
    --time-limit "$limit" --jobs 1 --resume -q -o "$out/dense-improve-n100.jsonl" > /dev/null
  "$trlb" bench $(cells disks 0.5 60) --planners auto --instances 10 --seeds 0 --time-limit 1 \
    --jobs 1 --resume -q -o "$out/dense-improve-d05.jsonl" > /dev/null
  python3 "$here/anytime.py" "$out/dense-improve-n60.jsonl" "$out/dense-improve-n100.jsonl" \
    "$out/dense-improve-d05.jsonl" | tee "$out/dense-improve.md"
}

# `arms` (issue 30): two arms in the two-sided setting (`trlb generate --arms two-sided:o=O`,
# table height 1000 mm), o in {0, 0.5, 1} x discs at density {0.2, 0.3, 0.4} x n {10, 20, 40,
# 100}, instance seeds 0..ARMS_SEEDS-1 (default 10); `auto` planning for the makespan (its
# statistics carry the same plan's makespan under the naive baselines) with ARMS_LIMIT seconds
# (default 1), planner seed 7; at o = 1 the same instances for one arm (the spec's table
# without --arms, home at arm 0's) give the single-arm execution time of auto's plan.
# (instances in ARMS_DIR, default target/arms-instances). arms.py makes the table, written into docs/RESULTS.md's `arms` block with the load average.
arms() {
  local name=arms dir="${ARMS_DIR:-$target/arms-instances}" seeds="${ARMS_SEEDS:-10}" sets=() single=()
  echo "== $name"
  for o in 1 0.5 0; do for d in 0.2 0.3 0.4; do for n in 10 20 40 100; do
    local at="$dir/o=$o/d=$d/n=$n"
    mkdir -p "$(dirname "$at")" "$dir/single/d=$d"
    [ -d "$at" ] || "$trlb" generate "discs:n=$n:density=$d:height=1000" --arms "two-sided:o=$o" \
      --count "$seeds" -o "$at"
    sets+=("$at")
    if [ "$o" = 1 ]; then
      at="$dir/single/d=$d/n=$n"
      [ -d "$at" ] || "$trlb" generate "discs:n=$n:density=$d:height=1000:width=1000" \
        --count "$seeds" -o "$at"
      single+=("$at")
    fi
  done; done; done
  local load; load="$(cut -d' ' -f1-3 /proc/loadavg)"
  local common=(--planners auto --seeds 7 --time-limit "${ARMS_LIMIT:-1}" --unit mm --jobs "$jobs" --resume -q)
  # Exit 3 is a run recorded as an error (a plan that cannot be scheduled): counted unsolved.
  "$trlb" bench "${sets[@]}" "${common[@]}" --objective makespan -o "$out/$name.jsonl" > /dev/null || [ $? -eq 3 ]
  "$trlb" bench "${single[@]}" "${common[@]}" --home 0,500 -o "$out/$name-single.jsonl" > /dev/null || [ $? -eq 3 ]
  { python3 "$here/arms.py" "$out/$name.jsonl" "$out/$name-single.jsonl"
    echo
    echo "Load average when the sweep started: $load (\`/proc/loadavg\`, $(nproc) cores), $jobs jobs."
  } | tee "$out/$name.md"
  into_results "$name"
}

run() {
  case "$1" in
    primitive) bench primitive RBM-SP-BST,TBM-SP-BST,RO-SP-BST $(small) ;;
    buffers) bench buffers RBM-SP-OS,RBM-OPT-OS $(small) ;;
    highlevel) bench highlevel RBM-SP-OS,RBM-SP-ST,RBM-SP-BST,RBM-SP-OS-PP $(small) ;;
    pp60) bench pp60 RBM-SP-BST,RBM-SP-BST-PP $(cells disks 0.5 10 20 40 60) ;;
    dense-small) bench dense-small RBM-SP-ST,RBM-SP-BST,RBM-SP-BST+near+repair+fallback $(cells disks 0.5 5 6 7 8) ;;
    extensions) bench extensions RBM-SP-BST,RBM-SP-BST+near,RBM-SP-BST+near+repair,RBM-SP-BST+near+repair+fallback,RBM-OPT-OS,RBM-OPT-OS+presample \
      $(cells disks 0.5 5 10 20 40 60 100) ;;
    large) bench large RBM-SP-BST $(cells disks 0.3 20 40 60 80 100 150 200) ;;
    lattice) INSTANCES=5 bench lattice RBM-SP-ST,RBM-SP-BST "lattice:n=3,6,9,12,15,20,25,30,35" ;;
    cuboids) bench cuboids RBM-SP-BST $(cells cuboids 0.3 10 20 30) \
      "rectangles:n=10,30,50:density=0.4:aspect=0.3" ;;
    anytime-1s) INSTANCES=10 anytime anytime-1s 1 $(cells disks 0.5 60) $(cells disks 0.3 100) "discs:n=1000:density=0.3" ;;
    dense_improve) dense_improve ;;
    anytime-10s) anytime anytime-10s 10 "discs:n=20,40,60,100:density=0.6" "dense-small:n=5,6,7,8:density=0.6" ;;
    scaling) # Issue 18: the default planner from 100 to 10,000 generated discs (instance seeds
      # 0..4, planner seed 0, one job so times do not compete), rectangles and mixed shapes at
      # 1000; fitted exponents (median and first plan) printed.
      echo "== scaling"
      "$trlb" bench "discs:n=100,300,1000,3000,10000:density=0.3" \
        "discs:n=100,300,1000,3000,10000:density=0.5" \
        "rectangles:n=1000:density=0.3" "rectangles:n=1000:density=0.5" \
        "mixed:n=1000:density=0.3" "mixed:n=1000:density=0.5" \
        --planners auto --instances 5 --seeds 0 --time-limit "$limit" --jobs 1 --resume -q \
        -o "$out/scaling.jsonl" --plot "$out/scaling.svg" > "$out/scaling.md"
      cat "$out/scaling.md" ;;
    optimal) # Issue 28: auto against the optimum among candidates (planner `optimal`) on small
      # generated discs, instance seeds 0..INSTANCES-1, then the shared TRLB cells of these
      # sizes (discs D=0.5 n=5,6,8,10,12; D=0.3 has n=10 only); planner seed 0; gap.py makes
      # the table (auto's 1 s figures are read from the 10 s run's improvement trace).
      echo "== optimal"
      "$trlb" bench "discs:n=5,6,8,10,12:density=0.3" "discs:n=5,6,8,10,12:density=0.5" \
        "discs:n=5,6,8,10,12:density=0.6" $(cells disks 0.5 5 6 8 10 12) $(cells disks 0.3 10) \
        --planners auto,optimal --instances "${INSTANCES:-10}" \
        --seeds 0 --time-limit "$limit" --jobs "$jobs" --resume -q -o "$out/optimal.jsonl" > "$out/optimal.md"
      python3 "$here/gap.py" "$out/optimal.jsonl" | tee "$out/optimal-gap.md" ;;
    dense) dense ;;
    dense_first) dense_first ;;
    arms) arms ;;
    *) echo "unknown figure $1" >&2; exit 2 ;;
  esac
}

if [ $# -eq 0 ]; then
  set -- primitive buffers highlevel pp60 dense-small extensions large lattice cuboids anytime-1s anytime-10s scaling optimal dense arms
fi
start=$(date +%s)
for f in "$@"; do run "$f"; done
echo "total wall time: $(( $(date +%s) - start )) s"
