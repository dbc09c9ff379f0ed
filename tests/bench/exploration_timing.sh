#!/usr/bin/env bash
# Exploration run timing from the command line (issue 15). Prints one JSON object.
#
#   tests/bench/exploration_timing.sh [TAUEX_BINARY]     default: build/release/bin/tauex
#
# 1. `e1`: one E1 run of exp_tau_rrt_star (seed 1, defaults, to its natural stop) through
#    `tauex run`, with every optimisation off ("dynamics": "simbody", "prune_gain": false: the
#    reference path) and on (the defaults: fast dynamics, pruned gain search), on 1 and on 2
#    threads, one after the other in this script: wall and CPU time (user + system), peak
#    resident memory (GNU time), stop reason, explored volume, energy, iterations. Motion
#    certificates are not a run parameter, so both cases have them; BM_ExplorationRunE1 in
#    bench_exploration compares them off and on.
# 2. `slice` (SLICE=1, the default): a 24-run slice of the chapter-5 study, every algorithm × E1–E3
#    for seed 1 (`tauex experiment exploration --seeds 1 --jobs JOBS`, default 2), its wall time
#    and the projection for the whole 1200-run study (50 seeds) at the same rate.
#
# Environment: CASES (default "off:1 on:1 off:2 on:2", each "off|on:THREADS"), SLICE (1),
# JOBS (2), KEEP=1 to keep the output directories. The machine is shared: look at `load` (the
# 1-minute load average before and after) before trusting the wall times; CPU times are steadier.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tauex=${1:-$root/build/release/bin/tauex}
cases=${CASES:-"off:1 on:1 off:2 on:2"}
slice=${SLICE:-1}
jobs=${JOBS:-2}

die() { echo "exploration_timing.sh: $*" >&2; exit 1; }
[ -x "$tauex" ] || die "no tauex binary at $tauex (cmake --build build/release --target tauex)"
[ -x /usr/bin/time ] || die "GNU time (/usr/bin/time) is not installed"
command -v python3 >/dev/null || die "python3 is not installed"

work=$(mktemp -d)
cleanup() { [ "${KEEP:-0}" = 1 ] && echo "kept $work" >&2 || rm -rf "$work"; }
trap cleanup EXIT

load() { cut -d' ' -f1 /proc/loadavg; }

# run_case NAME off|on THREADS: one tauex run, its summary and resource use as JSON.
run_case() {
  local name=$1 mode=$2 threads=$3 params
  if [ "$mode" = off ]; then
    params='{"dynamics": "simbody", "prune_gain": false}'
  else
    params='{}'
  fi
  echo "{\"scene\": \"E1\", \"algorithm\": \"exp_tau_rrt_star\", \"seed\": 1, \"params\": $params}" \
    >"$work/$name.json"
  local before
  before=$(load)
  /usr/bin/time -f '%e %U %S %M' -o "$work/$name.time" \
    "$tauex" run "$work/$name.json" --out "$work/$name" --threads "$threads" --quiet >/dev/null
  python3 - "$work/$name" "$work/$name.time" "$mode" "$threads" "$before" "$(load)" <<'EOF'
import json, sys
out, timing, mode, threads, before, after = sys.argv[1:]
wall, user, system, rss_kb = open(timing).read().split()[-4:]
s = json.load(open(out + "/summary.json"))
print(json.dumps({
    "optimisations": mode, "threads": int(threads), "wall_s": float(wall),
    "cpu_s": round(float(user) + float(system), 2), "peak_rss_mb": round(int(rss_kb) / 1024, 1),
    "stop_reason": s["stop_reason"], "explored_m3": s["volumes"]["explored"],
    "energy": s["energy"], "steps": s["steps"], "load_before": float(before),
    "load_after": float(after)}))
EOF
}

results=()
for c in $cases; do
  mode=${c%%:*}
  threads=${c##*:}
  echo "E1 run, optimisations $mode, $threads thread(s)" >&2
  results+=("$(run_case "e1_${mode}_$threads" "$mode" "$threads")")
done

slice_json=null
if [ "$slice" = 1 ]; then
  echo "24-run slice of the study (seed 1, $jobs jobs)" >&2
  before=$(load)
  start=$(date +%s.%N)
  "$tauex" experiment exploration --out "$work/slice" --seeds 1 --jobs "$jobs" --quiet >/dev/null
  end=$(date +%s.%N)
  runs=$(find "$work/slice/runs" -name '*.csv' | wc -l)
  slice_json=$(python3 -c "
import json, sys
wall = $end - $start
print(json.dumps({'runs': $runs, 'jobs': $jobs, 'wall_s': round(wall, 1),
                  'projected_1200_runs_h': round(wall * 1200 / max(1, $runs) / 3600, 2),
                  'load_before': $before, 'load_after': $(load)}))")
fi

python3 - "$slice_json" "${results[@]}" <<'EOF'
import json, sys
slice_json, *cases = sys.argv[1:]
print(json.dumps({"e1": [json.loads(c) for c in cases], "slice": json.loads(slice_json)},
                 indent=2))
EOF
