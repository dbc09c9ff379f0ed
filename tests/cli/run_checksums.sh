#!/usr/bin/env bash
# Output checksums of a fixed set of runs, against the stored list: a refactoring that must not
# change what a run writes is checked by running this before and after.
#
#   tests/cli/run_checksums.sh [TAUEX_BINARY]            compare with tests/cli/run_checksums.txt
#   UPDATE=1 tests/cli/run_checksums.sh [TAUEX_BINARY]   rewrite the list
#
# The runs: `tauex run` on E1, E2, E3 × exp_tau_rrt_star, rf, mer, set, cov × seeds 1 and 2, with
# "budget": {"energy_max": 1500} and every other parameter at its default, one thread each by default
# (the files do not depend on the thread count). The files compared: trace.csv, trajectory.csv,
# events.jsonl and map.bt (summary.json and map.ot are left out: summary.json holds wall times,
# map.ot carries the same tree as map.bt). Environment: SCENES, ALGORITHMS, SEEDS (space
# separated) select a subset; JOBS (default 2) runs in parallel; THREADS (default 1) is each run's
# --threads. Takes about 5 minutes on 2 cores
# (COV runs its whole path, whatever the budget). The checksums hold for one build of one
# compiler on one CPU family: floating-point results may differ elsewhere, and a list written
# on another machine is compared there.
set -euo pipefail
export LC_ALL=C

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tauex=${1:-$root/build/release/bin/tauex}
list=$here/run_checksums.txt
scenes=${SCENES:-"E1 E2 E3"}
algorithms=${ALGORITHMS:-"exp_tau_rrt_star rf mer set cov"}
seeds=${SEEDS:-"1 2"}
jobs=${JOBS:-2}
threads=${THREADS:-1}
files="trace.csv trajectory.csv events.jsonl map.bt"

die() { echo "run_checksums.sh: $*" >&2; exit 1; }
[ -x "$tauex" ] || die "no tauex binary at $tauex (cmake --build build/release --target tauex)"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# one_run SCENE ALGORITHM SEED: run it and print "<sha256>  SCENE/ALGORITHM/SEED/FILE" per file.
one_run() {
  local scene=$1 algorithm=$2 seed=$3 dir=$work/$1/$2/$3
  mkdir -p "$dir"
  printf '{"scene": "%s", "algorithm": "%s", "seed": %s, "budget": {"energy_max": 1500}}\n' \
    "$scene" "$algorithm" "$seed" >"$dir/run.json"
  "$tauex" run "$dir/run.json" --out "$dir/out" --threads "$threads" --quiet >"$dir/log" 2>&1 ||
    { cat "$dir/log" >&2; die "$scene $algorithm seed $seed failed"; }
  for f in $files; do
    echo "$(sha256sum <"$dir/out/$f" | cut -d' ' -f1)  $scene/$algorithm/$seed/$f"
  done >"$dir/sums"
}
export -f one_run die
export tauex work files threads

for scene in $scenes; do
  for algorithm in $algorithms; do
    for seed in $seeds; do echo "$scene $algorithm $seed"; done
  done
done | xargs -P "$jobs" -L 1 bash -c 'one_run "$0" "$1" "$2"'

find "$work" -name sums -exec cat {} + | sort -k2 >"$work/all"
runs=$(($(wc -l <"$work/all") / 4))
if [ "${UPDATE:-0}" = 1 ]; then
  cp "$work/all" "$list"
  echo "run_checksums.sh: wrote $runs runs' checksums to $list"
  exit 0
fi
[ -f "$list" ] || die "no stored list $list (UPDATE=1 writes it)"
# Compare only the entries this selection ran.
join -j 2 -o 1.1,2.1,0 <(sort -k2 "$list") "$work/all" >"$work/joined"
[ "$(wc -l <"$work/joined")" -eq "$(wc -l <"$work/all")" ] ||
  die "some runs are not in $list: $(join -j 2 -v 2 <(sort -k2 "$list") "$work/all" | head -3)"
if awk '$1 != $2 {print "differs: " $3; bad = 1} END {exit bad}' "$work/joined"; then
  echo "run_checksums.sh: $runs runs, every file as stored"
else
  die "outputs differ from $list"
fi
