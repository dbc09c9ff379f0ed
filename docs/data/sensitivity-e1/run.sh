#!/usr/bin/env bash
# Sensitivity of each baseline's main parameter on E1: three values fixed before any run (the
# default and a factor 5 (RF's w_dist), 2 (SET's delta) or 4 (MER's entropy_samples) either
# side), seeds 1-10, the study's protocol otherwise. One study directory per value; table.py
# prints the table of docs/results.md. Usage: bash docs/data/sensitivity-e1/run.sh [TAUEX]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../../.."
tauex=${1:-build/release/bin/tauex}
here=docs/data/sensitivity-e1
run() {  # algorithm parameter value
  local d=$here/$1-$2-$3
  # E1's explorable volume as the default study computed it (the same 2000 scans), not redone
  mkdir -p "$d/explorable" && cp docs/data/study-default/explorable/E1.csv "$d/explorable/E1.csv"
  "$tauex" experiment exploration --out "$d" --algorithms "$1" --scenes E1 --seeds 1-10 \
    --params "$2=$3" --jobs 1
}
for v in 0.01 0.05 0.25; do run rf w_dist $v; done
for v in 0.5 1 2; do run set delta $v; done
for v in 250 1000 4000; do run mer_cspace entropy_samples $v; done
# the reference: EXP-tau-RRT* on the same seeds, every parameter at its default (its run files
# are those of the default study, docs/data/study-default)
d=$here/exp_tau_rrt_star-reference
mkdir -p "$d/explorable" && cp docs/data/study-default/explorable/E1.csv "$d/explorable/E1.csv"
"$tauex" experiment exploration --out "$d" --algorithms exp_tau_rrt_star --scenes E1 --seeds 1-10 \
  --jobs 1
/usr/bin/python3 $here/table.py
